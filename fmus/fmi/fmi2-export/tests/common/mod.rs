//! A small model exported with `export_fmi2!` into the test binary itself, and the importer bound
//! to those C functions: the export layer's tests drive it exactly as an importer drives an FMU,
//! through `fmi2-import` and the standard's function types, only without dlopen.
//!
//! MovingMean: `y = bias + gain * m`, with m the weighted mean of the input `u` over the last
//! steps (newer weigh more). Its history grows by one value a step and drops its older half,
//! memory and all, when it holds more than `window`, so the outputs depend on state the model
//! keeps between steps, and that state reallocates as it runs.

#![allow(dead_code)] // each test binary uses its part

use fmi2_export::{
    BaseType, Causality, Fmi3Role, Initial, Interface, Model, ModelError, Resources, StepOutcome, Variability,
    VariableInfo, Variables,
};
use fmi2_import::{Functions, Instance, Library};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, OnceLock};

/// The value references.
pub mod vr {
    /// Real parameter, fixed, in [0, 1].
    pub const GAIN: u32 = 0;
    /// Real parameter, tunable.
    pub const BIAS: u32 = 1;
    /// Real input.
    pub const U: u32 = 2;
    /// Real output.
    pub const Y: u32 = 3;
    /// Integer parameter, fixed, in [2, 64]: how many inputs the history holds at the most.
    pub const WINDOW: u32 = 4;
}

const fn variable(
    name: &'static str,
    value_reference: u32,
    base_type: BaseType,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    (min, max): (f64, f64),
) -> VariableInfo {
    VariableInfo {
        name: std::borrow::Cow::Borrowed(name),
        value_reference,
        base_type,
        causality,
        variability,
        initial,
        min,
        max,
        fmi3: Fmi3Role::Same,
    }
}

const ANY: (f64, f64) = (f64::NEG_INFINITY, f64::INFINITY);

#[derive(Clone, Serialize, Deserialize)]
pub struct Vars {
    gain: f64,
    bias: f64,
    u: f64,
    y: f64,
    window: i32,
}

impl Default for Vars {
    fn default() -> Self {
        Vars { gain: 1.0, bias: 0.0, u: 0.0, y: 0.0, window: 16 }
    }
}

impl Vars {
    /// The GUID (instantiation token).
    #[allow(dead_code)]
    pub const GUID: &'static str = "{5e0c7a2b-91d4-4f3e-8b6a-0d2f1c9e7a54}";
    /// Every variable, by value reference.
    #[allow(dead_code)]
    pub const TABLE: &'static [VariableInfo] = {
        use {BaseType::*, Causality::*, Variability::*};
        &[
            variable("gain", vr::GAIN, Real, Parameter, Fixed, Some(Initial::Exact), (0.0, 1.0)),
            variable("bias", vr::BIAS, Real, Parameter, Tunable, Some(Initial::Exact), ANY),
            variable("u", vr::U, Real, Input, Continuous, None, ANY),
            variable("y", vr::Y, Real, Output, Continuous, Some(Initial::Calculated), ANY),
            variable("window", vr::WINDOW, Integer, Parameter, Fixed, Some(Initial::Exact), (2.0, 64.0)),
        ]
    };
}

static INTERFACE: Interface = Interface {
    model_identifier: ::std::borrow::Cow::Borrowed("MovingMean"),
    guid: ::std::borrow::Cow::Borrowed(Vars::GUID),
    table: ::std::borrow::Cow::Borrowed(Vars::TABLE),
    log_categories: ::std::borrow::Cow::Borrowed(&[
        ::std::borrow::Cow::Borrowed("logStatusError"),
        ::std::borrow::Cow::Borrowed("logStatusWarning"),
        ::std::borrow::Cow::Borrowed("logCalls"),
    ]),
    can_interpolate_inputs: false,
    max_output_derivative_order: 0,
};

impl Variables for Vars {
    fn interface(&self) -> &Interface {
        &INTERFACE
    }
    fn instantiate(_: Resources) -> Result<Self, ModelError> {
        Ok(Self::default())
    }
    fn get_real(&self, r: u32) -> f64 {
        match r {
            vr::GAIN => self.gain,
            vr::BIAS => self.bias,
            vr::U => self.u,
            _ => self.y,
        }
    }
    fn set_real(&mut self, r: u32, x: f64) {
        match r {
            vr::GAIN => self.gain = x,
            vr::BIAS => self.bias = x,
            vr::U => self.u = x,
            _ => self.y = x,
        }
    }
    fn get_integer(&self, _: u32) -> i32 {
        self.window
    }
    fn set_integer(&mut self, _: u32, x: i32) {
        self.window = x
    }
    fn get_boolean(&self, r: u32) -> bool {
        unreachable!("MovingMean has no Boolean, the layer let {r} through")
    }
    fn set_boolean(&mut self, r: u32, _: bool) {
        unreachable!("MovingMean has no Boolean, the layer let {r} through")
    }
    fn get_string(&self, r: u32) -> &str {
        unreachable!("MovingMean has no String, the layer let {r} through")
    }
    fn set_string(&mut self, r: u32, _: String) {
        unreachable!("MovingMean has no String, the layer let {r} through")
    }
}

#[derive(Clone, Serialize, Deserialize)]
pub struct MovingMean {
    /// The inputs of the last steps, oldest first.
    history: Vec<f64>,
    window: usize,
}

impl Model for MovingMean {
    type Variables = Vars;
    fmi2_export::saved_as_copy!();
    fn initialize(v: &Vars, _: f64) -> Result<Self, ModelError> {
        Ok(MovingMean { history: Vec::new(), window: v.window as usize })
    }
    fn calculate_values(&self, v: &mut Vars, _: f64) {
        let weighted: f64 = self.history.iter().enumerate().map(|(k, x)| (k + 1) as f64 * x).sum();
        let n = self.history.len() as f64;
        v.y = v.bias + v.gain * if n > 0.0 { weighted / (n * (n + 1.0) / 2.0) } else { 0.0 };
    }
    fn do_step(&mut self, v: &mut Vars, _: &[f64], _: f64, _: f64) -> Result<StepOutcome, ModelError> {
        self.history.push(v.u);
        if self.history.len() > self.window {
            self.history.drain(..self.history.len() / 2);
            self.history.shrink_to_fit();
        }
        Ok(StepOutcome::Continue)
    }
}

fmi2_export::export_fmi2!(MovingMean);

pub const GUID: &str = Vars::GUID;

/// The importer bound to the C functions `export_fmi2!` wrote into this binary.
pub fn library() -> &'static Arc<Library> {
    static LIB: OnceLock<Arc<Library>> = OnceLock::new();
    LIB.get_or_init(|| {
        use fmi2_exports::*;
        let functions = Functions {
            get_types_platform: fmi2GetTypesPlatform,
            get_version: fmi2GetVersion,
            set_debug_logging: fmi2SetDebugLogging,
            instantiate: fmi2Instantiate,
            free_instance: fmi2FreeInstance,
            setup_experiment: fmi2SetupExperiment,
            enter_initialization_mode: fmi2EnterInitializationMode,
            exit_initialization_mode: fmi2ExitInitializationMode,
            terminate: fmi2Terminate,
            reset: fmi2Reset,
            get_real: fmi2GetReal,
            get_integer: fmi2GetInteger,
            get_boolean: fmi2GetBoolean,
            get_string: fmi2GetString,
            set_real: fmi2SetReal,
            set_integer: fmi2SetInteger,
            set_boolean: fmi2SetBoolean,
            set_string: fmi2SetString,
            get_fmu_state: fmi2GetFMUstate,
            set_fmu_state: fmi2SetFMUstate,
            free_fmu_state: fmi2FreeFMUstate,
            serialized_fmu_state_size: fmi2SerializedFMUstateSize,
            serialize_fmu_state: fmi2SerializeFMUstate,
            de_serialize_fmu_state: fmi2DeSerializeFMUstate,
            get_directional_derivative: fmi2GetDirectionalDerivative,
            set_real_input_derivatives: fmi2SetRealInputDerivatives,
            get_real_output_derivatives: fmi2GetRealOutputDerivatives,
            do_step: fmi2DoStep,
            cancel_step: fmi2CancelStep,
            get_status: fmi2GetStatus,
            get_real_status: fmi2GetRealStatus,
            get_integer_status: fmi2GetIntegerStatus,
            get_boolean_status: fmi2GetBooleanStatus,
            get_string_status: fmi2GetStringStatus,
        };
        // SAFETY: each is the export layer's function of that name, as an FMU binary exports it.
        Arc::new(unsafe { Library::linked(functions) })
    })
}

pub fn instance(name: &str) -> Instance {
    Instance::new(library().clone(), name, GUID, "file:///nonexistent", false).unwrap()
}

/// An instance in StepComplete at time 0, with the Reals `start` set before initialization.
pub fn initialized(name: &str, start: &[(u32, f64)]) -> Instance {
    let mut i = instance(name);
    i.setup_experiment(0.0, None).unwrap();
    let (refs, values): (Vec<u32>, Vec<f64>) = start.iter().copied().unzip();
    i.set_real(&refs, &values).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

/// What the instance logged since last asked, one message a line.
pub fn logged(i: &Instance) -> String {
    i.take_log().iter().map(|m| m.to_string()).collect::<Vec<_>>().join("\n")
}

pub fn real(i: &mut Instance, r: u32) -> f64 {
    let mut out = [0.0];
    i.get_real(&[r], &mut out).unwrap();
    out[0]
}
