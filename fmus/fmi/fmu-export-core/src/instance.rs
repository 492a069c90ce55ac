//! One FMU instance, whichever standard's ABI it was made by: the traits an ABI fills in (its
//! states, functions and logger), the serializable core (everything an FMU state snapshot
//! holds), the handle behind the C pointer with its busy guard, the registry of live handles,
//! and the logger.

use crate::{BaseType, Causality, Model, Variables};
use serde::{Deserialize, Serialize, de::DeserializeOwned};
use std::any::TypeId;
use std::cell::UnsafeCell;
use std::collections::{BTreeMap, HashSet};
use std::ffi::CString;
use std::fmt::Debug;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr::NonNull;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// A status as both standards number it (`fmi2Status`, `fmi3Status`: a C `int`/`enum` with the
/// same values for OK to Fatal).
pub type Status = i32;

/// The statuses, with the values of both `fmi2Status` and `fmi3Status`.
pub mod status {
    use super::Status;
    /// fmi2OK, fmi3OK.
    pub const OK: Status = 0;
    /// fmi2Warning, fmi3Warning.
    pub const WARNING: Status = 1;
    /// fmi2Discard, fmi3Discard.
    pub const DISCARD: Status = 2;
    /// fmi2Error, fmi3Error.
    pub const ERROR: Status = 3;
    /// fmi2Fatal, fmi3Fatal.
    pub const FATAL: Status = 4;
}

/// What a state of a standard's state machine means to the shared code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Instantiated, before initialization: start values may be set.
    Instantiated,
    /// FMI 3.0 Configuration Mode, entered from Instantiated: only structural parameters may be
    /// set.
    Configuration,
    /// Initialization Mode: exact start values and inputs may be set; outputs are computed.
    Initialization,
    /// Between steps (FMI 2.0 StepComplete, FMI 3.0 Step Mode): inputs and tunable parameters may
    /// be set, the outputs are those of the last step.
    Step,
    /// Any other state: nothing is computed or set.
    Other,
}

/// The states of one standard's Co-Simulation state machine.
pub trait StateMachine: Copy + Eq + Debug + Serialize + DeserializeOwned + Send + 'static {
    /// The state after instantiation and reset.
    const INSTANTIATED: Self;
    /// The state after a call failed with an error.
    const ERROR: Self;
    /// The state no call but freeing leaves.
    const FATAL: Self;
    /// What the state means to the shared code.
    fn phase(self) -> Phase;
    /// Whether a deserialized state may be in this state (one the layer really enters).
    fn restorable(self) -> bool;
}

/// One standard's functions, each with the states it may be called in.
pub trait CallKind: Copy + Eq + Debug + 'static {
    /// The states it is checked against.
    type State: StateMachine;
    /// The function's name in the standard, for messages.
    fn name(self) -> &'static str;
    /// Whether the standard allows this call in `state`.
    fn allowed_in(self, state: Self::State) -> bool;
}

/// Where an instance's messages go: the importer's logger, in its standard's form.
pub trait Log: Clone + 'static {
    /// Passes one message on.
    fn log(&self, status: Status, category: &str, message: &str);
}

/// What distinguishes one standard's ABI of an instance from the other's.
pub trait Abi: 'static {
    /// The standard, for messages: "FMI 2.0".
    const STANDARD: &'static str;
    /// First bytes of a state this ABI serializes.
    const STATE_MAGIC: &'static [u8; 8];
    /// Version of this ABI's serialized layout.
    const STATE_FORMAT: u32;
    /// The standard has arrays and structural parameters (FMI 3.0): the variables declared for
    /// it alone are part of its interface, and structural parameters are set in Configuration
    /// Mode only. Without (FMI 2.0), those variables do not exist and structural parameters are
    /// plain parameters.
    const ARRAYS: bool;
    /// The headers of the states other ABIs serialize, with their standard, so that one given to
    /// this ABI is refused naming where it came from.
    const FOREIGN_STATES: &'static [(&'static [u8; 8], &'static str)];
    /// The state machine.
    type State: StateMachine;
    /// The functions.
    type Call: CallKind<State = Self::State>;
    /// The importer's logger.
    type Logger: Log;
}

/// Everything that makes up the simulation state of an instance, with the model as `T`: the
/// live model ([`Live`]) or what an FMU state keeps of it ([`Saved`]).
#[derive(Clone, Serialize, Deserialize)]
pub struct Core<T, V, S> {
    /// Where the state machine is.
    pub state: S,
    /// The model time [s].
    pub time: f64,
    /// The start time of the experiment [s].
    pub start_time: f64,
    /// The stop time, if the importer gave one [s].
    pub stop_time: Option<f64>,
    /// The variables.
    pub vars: V,
    /// The model, once built from the parameters.
    pub model: Option<T>,
    /// A parameter changed since `model` was built.
    pub needs_initialize: bool,
    /// An input or parameter changed since the outputs were calculated.
    pub dirty: bool,
    /// The model ended the simulation.
    pub terminated: bool,
    /// How the last step ended (FMI 2.0's fmi2GetStatus).
    pub last_step_status: Status,
}

/// The core of an instance, with its live model.
pub type Live<M, S> = Core<M, <M as Model>::Variables, S>;

/// What fmi2GetFMUstate saves and fmi2SerializeFMUstate writes out: the core with the model's
/// [`Model::Saved`].
pub type Saved<M, S> = Core<<M as Model>::Saved, <M as Model>::Variables, S>;

impl<T, V, S: StateMachine> Core<T, V, S> {
    /// The core of a new (or reset) instance with these variables.
    pub fn new(vars: V) -> Self {
        Core {
            state: S::INSTANTIATED,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            vars,
            model: None,
            needs_initialize: true,
            dirty: true,
            terminated: false,
            last_step_status: status::OK,
        }
    }

    /// The same core with its model made into `U` (or `None` where it has none).
    fn with_model<U>(self, model: Option<U>) -> Core<U, V, S> {
        Core {
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            vars: self.vars,
            model,
            needs_initialize: self.needs_initialize,
            dirty: self.dirty,
            terminated: self.terminated,
            last_step_status: self.last_step_status,
        }
    }
}

impl<M: Model, S: StateMachine> Core<M, M::Variables, S> {
    /// Builds the model from the current parameters if they changed since it was last built.
    pub fn ensure_model(&mut self) -> Result<(), String> {
        if self.model.is_none() || self.needs_initialize {
            // The old model goes first: a container's holds FMU instances the new one replaces.
            self.model = None;
            self.model = Some(M::initialize(&self.vars, self.start_time).map_err(|e| e.to_string())?);
            self.needs_initialize = false;
            self.dirty = true;
        }
        Ok(())
    }

    /// Brings outputs and calculated parameters up to date before they are read.
    pub fn refresh(&mut self) -> Result<(), String> {
        match self.state.phase() {
            Phase::Initialization => self.ensure_model()?,
            Phase::Step => {}
            Phase::Instantiated | Phase::Configuration | Phase::Other => return Ok(()),
        }
        if self.dirty {
            if let Some(model) = &mut self.model {
                model.update(&mut self.vars, self.time).map_err(|e| e.to_string())?;
                finite(&self.vars)?;
            }
            self.dirty = false;
        }
        Ok(())
    }

    /// What an FMU state keeps of this core now.
    pub fn save(&mut self) -> Result<Saved<M, S>, String> {
        let saved = match &mut self.model {
            Some(m) => Some(m.save(&self.vars).map_err(|e| e.to_string())?),
            None => None,
        };
        Ok(Core {
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            vars: self.vars.clone(),
            model: saved,
            needs_initialize: self.needs_initialize,
            dirty: self.dirty,
            terminated: self.terminated,
            last_step_status: self.last_step_status,
        })
    }

    /// Makes this core the one `saved` describes; the live model is handed to
    /// [`Model::restore`], which may reuse it.
    pub fn restore(&mut self, saved: &Saved<M, S>) -> Result<(), String> {
        let live = self.model.take();
        let model = match &saved.model {
            Some(m) => Some(M::restore(live, m, &saved.vars, saved.start_time).map_err(|e| e.to_string())?),
            None => None,
        };
        *self = saved.clone().with_model(model);
        Ok(())
    }
}

/// Every Real the model computes (outputs, locals, calculated parameters, every value of an
/// array) is finite, or the call is an error naming the first that is not: a value the
/// description accepts for which the physics cannot be computed (a sensor power of 1e300 W gives
/// an infinite signal) must not pass on as a NaN with fmi2OK or fmi3OK. Inputs and parameters are
/// checked finite when they are set.
pub fn finite<V: Variables>(v: &V) -> Result<(), String> {
    let computed =
        v.interface().table.iter().filter(|i| {
            i.base_type == BaseType::Real && !matches!(i.causality, Causality::Input | Causality::Parameter)
        });
    for info in computed {
        let bad = if info.dimensions().is_empty() {
            Some(v.get_real(info.value_reference)).filter(|x| !x.is_finite())
        } else {
            v.get_real_array(info.value_reference).iter().copied().find(|x| !x.is_finite())
        };
        if let Some(x) = bad {
            return Err(format!(
                "{} came out {x} for the inputs and parameters given: the model cannot be computed there",
                info.name
            ));
        }
    }
    Ok(())
}

/// Categories the layer itself logs in; model descriptions must declare them.
pub const CATEGORY_ERROR: &str = "logStatusError";
/// The category of the function-call trace (debug logging).
pub const CATEGORY_CALLS: &str = "logCalls";
/// The category of warnings.
pub const CATEGORY_WARNING: &str = "logStatusWarning";

/// What an fmi2Component or fmi3Instance points to. The instance itself is reached only through
/// [`Handle::enter`], which lets one thread in at a time: the standards forbid concurrent calls on
/// one instance, and a second thread gets an error instead of a data race.
///
/// A handle is reached from a C pointer only through [`Handle::lease`], which finds it in this
/// library's registry of live handles first. `repr(C)` puts the tag first, where a copy of this
/// library that did not make the handle finds it.
#[repr(C)]
pub struct Handle<M: Model, A: Abi> {
    /// [`Handle::tag`] while the handle lives, 0 once freed: how another copy of this binary in
    /// the process recognises it (an importer that loads an FMU's binary more than once and
    /// calls one copy's functions on an instance another made; Ecos does).
    tag: AtomicU64,
    busy: AtomicBool,
    /// The logger, usable without entering the instance.
    pub logger: A::Logger,
    instance: UnsafeCell<Instance<M, A>>,
}

/// A handle this library handed out and has not released.
struct Registered {
    /// The handle's type, `Handle<M, A>`: one model's and one ABI's. Another model's handle (in
    /// the same library: a test binary, or a library exporting both ABIs) is not one of ours.
    kind: TypeId,
    /// The leases held now: the calls inside.
    leases: usize,
    /// The importer freed the instance; its memory goes when the last lease does.
    freed: bool,
}

/// The handles live in this library, by address. A static of the export core is one per shared
/// library (each FMU binary links its own copy), so a handle of another FMU's binary, whatever
/// its model or ABI, is simply absent; one freed is removed before its memory goes.
///
/// An address freed and then handed out again by the allocator for a new instance of the same
/// model names that new instance: a stale pointer then reaches a live instance of the right type,
/// which is wrong but not unsound.
static LIVE: Mutex<BTreeMap<usize, Registered>> = Mutex::new(BTreeMap::new());

fn live() -> MutexGuard<'static, BTreeMap<usize, Registered>> {
    // No code panics while holding the lock, so a poisoned map is still consistent.
    LIVE.lock().unwrap_or_else(PoisonError::into_inner)
}

/// The addresses of the handles this library freed last, a ring without heap memory (which an
/// unloaded library would leak): a pointer freed here is refused without reading it, though the
/// registry no longer knows it, and not taken for another copy's.
static FREED: Mutex<([usize; 256], usize)> = Mutex::new(([0; 256], 0));

fn freed() -> MutexGuard<'static, ([usize; 256], usize)> {
    FREED.lock().unwrap_or_else(PoisonError::into_inner)
}

/// The 8 bytes at `p`, read by the kernel (process_vm_readv on this process), so that an
/// address that is not mapped is refused instead of faulting: the tag of a pointer this library's
/// registry does not know is read only this way. Where the kernel refuses the call (a sandbox that
/// filters it), the bytes are read directly, as an importer's contract allows.
fn read_tag(p: *const u64) -> Option<u64> {
    let mut out = 0u64;
    let local = libc::iovec { iov_base: (&mut out as *mut u64).cast(), iov_len: 8 };
    let remote = libc::iovec { iov_base: p.cast_mut().cast(), iov_len: 8 };
    // SAFETY: `local` is 8 writable bytes of ours; the kernel checks `remote` and fails with
    // EFAULT where it is not readable, writing nothing.
    let n = unsafe { libc::process_vm_readv(libc::getpid(), &local, 1, &remote, 1, 0) };
    if n == 8 {
        return Some(out);
    }
    match std::io::Error::last_os_error().raw_os_error() {
        Some(libc::EPERM | libc::ENOSYS) if p.is_aligned() => {
            // SAFETY: the importer passes an instance this FMU's instantiation function returned
            // (the module's contract), through some copy of this binary: a Handle, its tag first.
            Some(unsafe { (*(p as *const AtomicU64)).load(Ordering::Acquire) })
        }
        _ => None,
    }
}

/// One call's hold on a live handle: while it exists the handle's memory stays, even if the
/// instance is freed meanwhile (by another thread); the last lease of a freed handle releases it.
pub struct Lease<M: Model, A: Abi> {
    handle: NonNull<Handle<M, A>>,
    /// Counted in this library's registry; else a handle another copy of the binary made,
    /// recognised by its tag, whose memory that copy's registry does not hold.
    registered: bool,
}

impl<M: Model, A: Abi> std::ops::Deref for Lease<M, A> {
    type Target = Handle<M, A>;
    fn deref(&self) -> &Handle<M, A> {
        // SAFETY: the registry counts this lease, and a handle is released only once its count
        // is zero, so the allocation made in `register` is alive.
        unsafe { self.handle.as_ref() }
    }
}

impl<M: Model, A: Abi> Drop for Lease<M, A> {
    fn drop(&mut self) {
        let key = self.handle.as_ptr() as usize;
        if !self.registered {
            // SAFETY: the handle's tag said it was live when this lease was taken, and the
            // importer's contract (one call at a time per instance, none after FreeInstance)
            // keeps it so; freed (tag 0) by this lease's FreeInstance, this is its release.
            let handle = unsafe { self.handle.as_ref() };
            if handle.tag.load(Ordering::Acquire) == 0 {
                // SAFETY: made by Box::into_raw in `register` of another copy of this binary,
                // whose allocator is the process's; freed once, here.
                let handle = unsafe { Box::from_raw(self.handle.as_ptr()) };
                let _ = catch_unwind(AssertUnwindSafe(|| drop(handle)));
            }
            return;
        }
        let last = {
            let mut live = live();
            let entry = live.get_mut(&key).expect("a leased handle is registered");
            entry.leases -= 1;
            let last = entry.leases == 0 && entry.freed;
            if last {
                live.remove(&key);
                let mut ring = freed();
                let at = ring.1;
                ring.0[at] = key;
                ring.1 = (at + 1) % ring.0.len();
                if live.is_empty() {
                    // An empty map keeps its root node; dropped, the library holds no memory
                    // once its last instance is gone, and an importer that unloads it leaks none.
                    *live = BTreeMap::new();
                }
            }
            last
        };
        if last {
            // SAFETY: the handle came from Box::into_raw in `register`; it is no longer in the
            // registry and this was its last lease, so nothing can reach it and this is its
            // only release.
            let handle = unsafe { Box::from_raw(self.handle.as_ptr()) };
            // A model's drop that panics must not unwind into the importer.
            let _ = catch_unwind(AssertUnwindSafe(|| drop(handle)));
        }
    }
}

/// Exclusive access to an instance for the duration of one call.
pub struct Entered<'a, M: Model, A: Abi> {
    handle: &'a Handle<M, A>,
}

impl<M: Model, A: Abi> std::ops::Deref for Entered<'_, M, A> {
    type Target = Instance<M, A>;
    fn deref(&self) -> &Instance<M, A> {
        // SAFETY: `busy` is held by this value, so no other reference to the instance exists.
        unsafe { &*self.handle.instance.get() }
    }
}

impl<M: Model, A: Abi> std::ops::DerefMut for Entered<'_, M, A> {
    fn deref_mut(&mut self) -> &mut Instance<M, A> {
        // SAFETY: as for Deref; `&mut self` makes this the only live reference.
        unsafe { &mut *self.handle.instance.get() }
    }
}

impl<M: Model, A: Abi> Drop for Entered<'_, M, A> {
    fn drop(&mut self) {
        self.handle.busy.store(false, Ordering::Release);
    }
}

impl<M: Model, A: Abi> Handle<M, A> {
    /// A new instance in the Instantiated state with these variables and resources, debug
    /// logging on or off in every category.
    pub fn new(logger: A::Logger, logging_on: bool, vars: M::Variables, resources: Option<std::path::PathBuf>) -> Self {
        Handle {
            tag: AtomicU64::new(Self::tag()),
            busy: AtomicBool::new(false),
            instance: UnsafeCell::new(Instance::new(logger.clone(), logging_on, vars, resources)),
            logger,
        }
    }

    /// The pointer the importer gets for this handle, recorded as live.
    pub fn register(self) -> *mut std::ffi::c_void {
        let p = Box::into_raw(Box::new(self));
        let entry = Registered { kind: TypeId::of::<Self>(), leases: 0, freed: false };
        live().insert(p as usize, entry);
        // The address is live again: no longer one freed.
        freed().0.iter_mut().filter(|a| **a == p as usize).for_each(|a| *a = 0);
        p.cast()
    }

    /// The tag of a live handle of this type: the same in every copy of one binary (a hash of
    /// the type's identity with fixed keys), another for another model or ABI.
    fn tag() -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::hash::DefaultHasher::new();
        TypeId::of::<Self>().hash(&mut h);
        h.finish() | 1
    }

    /// A lease on the handle behind a component pointer, or `None` for NULL, a pointer this
    /// library did not hand out, one of another model or ABI, or one freed. Nothing behind the
    /// pointer is read before the registry says it is a live handle of this type.
    pub fn lease(c: *mut std::ffi::c_void) -> Option<Lease<M, A>> {
        let handle: NonNull<Self> = NonNull::new(c.cast())?;
        {
            let mut live = live();
            if let Some(entry) = live.get_mut(&(c as usize)) {
                if entry.kind != TypeId::of::<Self>() || entry.freed {
                    return None;
                }
                entry.leases += 1;
                return Some(Lease { handle, registered: true });
            }
        }
        if freed().0.contains(&(c as usize)) {
            return None;
        }
        // Not one of this copy's: a handle another copy of this binary made, if its tag says so.
        let tag = read_tag(c.cast_const().cast())?;
        // Made only when it is one: a lease dropped reads its handle (an eager `then_some` did).
        if tag == Self::tag() { Some(Lease { handle, registered: false }) } else { None }
    }

    /// The instance, if no other thread is inside a call on it.
    pub fn enter(&self) -> Option<Entered<'_, M, A>> {
        // The guard is made only once the flag is ours: a guard made and dropped on a failed
        // attempt would clear the flag of the thread inside (an eager `bool::then_some` did, and
        // two threads then shared the instance).
        if self.busy.compare_exchange(false, true, Ordering::Acquire, Ordering::Relaxed).is_ok() {
            Some(Entered { handle: self })
        } else {
            None
        }
    }
}

impl<M: Model, A: Abi> Lease<M, A> {
    /// Frees the instance for every call from now on: no new lease is given, and the memory goes
    /// when the last lease held (this one, or that of a call still inside on another thread) is
    /// dropped. False if it was freed already (by another thread since this lease was taken).
    pub fn free(&self) -> bool {
        if !self.registered {
            return self.tag.swap(0, Ordering::AcqRel) != 0;
        }
        self.tag.store(0, Ordering::Release);
        let mut live = live();
        let entry = live.get_mut(&(self.handle.as_ptr() as usize)).expect("a leased handle is registered");
        !std::mem::replace(&mut entry.freed, true)
    }
}

/// An instance: its logger and debug categories, its core, and what the ABI handed out.
pub struct Instance<M: Model, A: Abi> {
    /// The importer's logger.
    pub logger: A::Logger,
    /// Debug logging switched on, per entry of `LOG_CATEGORIES`.
    categories: Vec<bool>,
    /// The simulation state.
    pub core: Live<M, A::State>,
    /// Where its resources are, as the importer gave them (kept for fmi2Reset and fmi3Reset,
    /// which make the variables anew).
    pub resources: Option<std::path::PathBuf>,
    /// Strings handed out by the last fmi2GetString or fmi3GetString, alive until the next call.
    pub returned_strings: Vec<CString>,
    /// The FMU states this instance handed out and has not freed: a pointer the importer passes
    /// back is used only if it is one of these.
    pub states: HashSet<usize>,
    /// A step longer than the model's `max_step` was warned about (once per instance).
    pub step_warned: bool,
    /// First time derivatives of the Real inputs at the current communication point, by value
    /// reference, as fmi2SetRealInputDerivatives set them for the next step (zero elsewhere, and
    /// always zero through FMI 3.0, which has no input derivatives).
    /// They are consumed by that step, so a master that stops setting them gets the zero-order
    /// hold, and are not part of the FMU state, which is taken at a communication point.
    pub input_rates: Vec<f64>,
}

impl<M: Model, A: Abi> Drop for Instance<M, A> {
    fn drop(&mut self) {
        // States the importer did not free go with their instance.
        crate::calls::free_states::<M, A>(&mut self.states);
    }
}

impl<M: Model, A: Abi> Instance<M, A> {
    fn new(logger: A::Logger, logging_on: bool, vars: M::Variables, resources: Option<std::path::PathBuf>) -> Self {
        let (categories, inputs) = (vars.interface().log_categories.len(), vars.interface().table.len());
        Instance {
            logger,
            categories: vec![logging_on; categories],
            core: Core::new(vars),
            resources,
            returned_strings: Vec::new(),
            states: HashSet::new(),
            step_warned: false,
            input_rates: vec![0.0; inputs],
        }
    }

    /// Makes the instance new again (fmi2Reset, fmi3Reset): the variables at their start values,
    /// from the same resources, and no model.
    pub fn reset(&mut self) -> Result<(), String> {
        // The old model goes first: a container's holds FMU instances.
        self.core.model = None;
        let vars = M::Variables::instantiate(self.resources.as_deref()).map_err(|e| e.to_string())?;
        self.core = Core::new(vars);
        Ok(())
    }

    /// Logs one message.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        self.logger.log(status, category, message);
    }

    /// Debug messages go out only for categories the importer switched on.
    pub fn debug(&self, message: impl FnOnce() -> String) {
        let known = &self.core.vars.interface().log_categories;
        let on = known.iter().zip(&self.categories).any(|(c, on)| *on && *c == CATEGORY_CALLS);
        if on {
            self.log(status::OK, CATEGORY_CALLS, &message());
        }
    }

    /// Logs an error of `call` and moves to the Error state, as fmi2Error and fmi3Error demand.
    pub fn fail(&mut self, call: A::Call, message: &str) -> Status {
        self.log(status::ERROR, CATEGORY_ERROR, &format!("{}: {message}", call.name()));
        if self.core.state != A::State::FATAL {
            self.core.state = A::State::ERROR;
        }
        status::ERROR
    }

    /// Switches debug logging in the named categories (all of them if none is named).
    pub fn set_debug_logging(&mut self, on: bool, names: &[String]) -> Result<(), String> {
        let known = &self.core.vars.interface().log_categories;
        if names.is_empty() {
            self.categories.iter_mut().for_each(|c| *c = on);
            return Ok(());
        }
        for n in names {
            if !known.iter().any(|k| k == n) {
                return Err(format!("unknown log category '{n}'; this FMU has {known:?}"));
            }
        }
        for (flag, c) in self.categories.iter_mut().zip(known.iter()) {
            if names.iter().any(|n| n == c) {
                *flag = on;
            }
        }
        Ok(())
    }
}

/// A C string of `s`, with interior NULs (which C cannot carry) replaced.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).expect("NULs were replaced")
}
