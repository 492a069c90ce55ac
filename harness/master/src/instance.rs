//! One instance of an FMU of either standard, behind the calls the master makes: the life cycle,
//! values of every type (arrays as flat vectors), rates, and a step whose outcome says, in the
//! same words for both standards, whether the FMU ended the simulation and when.

use crate::error::{Error, Result, fail};
use crate::ssp::Value;
use crate::system::Variable;
use crate::types::Type;
use fmi2_import::ffi::{status as fmi2_status, status_kind};

/// An instance, of FMI 2.0 or FMI 3.0.
pub enum Instance {
    /// An FMI 2.0 Co-Simulation instance.
    Fmi2(fmi2_import::Instance),
    /// An FMI 3.0 Co-Simulation instance, and the experiment's times, which FMI 3.0 gives when
    /// initialization mode is entered.
    Fmi3 {
        /// The instance.
        instance: fmi3_import::Instance,
        /// The start time [s].
        start: f64,
        /// The stop time [s], if there is one.
        stop: Option<f64>,
    },
}

/// The values of a numeric FMI 3.0 variable: `$get` into a buffer of `$t`, each as `$value`.
macro_rules! read_numbers {
    ($i:expr, $r:expr, $n:expr, $out:expr, $get:ident, $t:ty, $value:path) => {{
        let mut x: Vec<$t> = vec![Default::default(); $n];
        $i.$get($r, &mut x)?;
        $out.extend(x.into_iter().map($value));
    }};
}

/// `$set` of the values of a numeric FMI 3.0 variable, each a `$value`.
macro_rules! write_numbers {
    ($i:expr, $r:expr, $values:expr, $set:ident, $value:path, $wrong:expr) => {{
        let x = $values
            .iter()
            .map(|v| if let $value(x) = v { Ok(*x) } else { Err($wrong(v)) })
            .collect::<Result<Vec<_>>>()?;
        $i.$set($r, &x)?;
    }};
}

/// How a step ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// The step was taken; `warned` if the FMU returned a warning (its log then says why).
    Taken {
        /// The FMU returned fmi2Warning or fmi3Warning.
        warned: bool,
    },
    /// The FMU ended the simulation at this time (within the step).
    Ended {
        /// The time it reached [s].
        at: f64,
        /// How it said so, as its standard names it.
        signal: &'static str,
    },
}

impl Instance {
    /// Gives the start and stop time: fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        match self {
            Instance::Fmi2(i) => Ok(i.setup_experiment(start, stop)?),
            Instance::Fmi3 { start: s, stop: t, .. } => {
                (*s, *t) = (start, stop);
                Ok(())
            }
        }
    }

    /// Enters initialization mode.
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        match self {
            Instance::Fmi2(i) => Ok(i.enter_initialization_mode()?),
            Instance::Fmi3 { instance, start, stop } => Ok(instance.enter_initialization_mode(None, *start, *stop)?),
        }
    }

    /// Leaves initialization mode.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        match self {
            Instance::Fmi2(i) => Ok(i.exit_initialization_mode()?),
            Instance::Fmi3 { instance, .. } => Ok(instance.exit_initialization_mode()?),
        }
    }

    /// Ends the simulation of this instance (fmi2Terminate, fmi3Terminate): an error here is the
    /// run's, since the FMU may flush or check what it computed only now.
    pub fn terminate(&mut self) -> Result<()> {
        match self {
            Instance::Fmi2(i) => Ok(i.terminate()?),
            Instance::Fmi3 { instance, .. } => Ok(instance.terminate()?),
        }
    }

    /// Its FMU state now, serialized (get, serialize and free the state): what a container's
    /// own FMU state holds of each component.
    pub fn save_state(&mut self) -> Result<Vec<u8>> {
        macro_rules! save {
            ($i:expr) => {{
                let state = $i.get_state()?;
                let bytes = $i.serialize_state(&state);
                $i.free_state(state)?;
                Ok(bytes?)
            }};
        }
        match self {
            Instance::Fmi2(i) => save!(i),
            Instance::Fmi3 { instance, .. } => save!(instance),
        }
    }

    /// Puts the instance into a state [`Instance::save_state`] made (deserialize, set and free).
    pub fn restore_state(&mut self, bytes: &[u8]) -> Result<()> {
        macro_rules! restore {
            ($i:expr) => {{
                let state = $i.deserialize_state(bytes)?;
                let set = $i.set_state(&state);
                $i.free_state(state)?;
                Ok(set?)
            }};
        }
        match self {
            Instance::Fmi2(i) => restore!(i),
            Instance::Fmi3 { instance, .. } => restore!(instance),
        }
    }

    /// Resets the instance to its state after instantiation.
    pub fn reset(&mut self) -> Result<()> {
        match self {
            Instance::Fmi2(i) => Ok(i.reset()?),
            Instance::Fmi3 { instance, .. } => Ok(instance.reset()?),
        }
    }

    /// Reads Float64 (Real) values, one per reference of scalars.
    #[inline]
    pub fn get_float64(&mut self, vr: &[u32], out: &mut [f64]) -> Result<()> {
        match self {
            Instance::Fmi2(i) => Ok(i.get_real(vr, out)?),
            Instance::Fmi3 { instance, .. } => Ok(instance.get_float64(vr, out)?),
        }
    }

    /// Sets Float64 (Real) values, one per reference of scalars.
    #[inline]
    pub fn set_float64(&mut self, vr: &[u32], values: &[f64]) -> Result<()> {
        match self {
            Instance::Fmi2(i) => Ok(i.set_real(vr, values)?),
            Instance::Fmi3 { instance, .. } => Ok(instance.set_float64(vr, values)?),
        }
    }

    /// Appends the values of `v` (`v.len` of them; one for an element of an array, which is
    /// read whole) to `out`.
    pub fn read(&mut self, v: &Variable, out: &mut Vec<Value>) -> Result<()> {
        let from = out.len();
        self.read_all(v, out)?;
        if let Some(at) = v.element {
            let element = out.swap_remove(from + at as usize);
            out.truncate(from);
            out.push(element);
        }
        Ok(())
    }

    fn read_all(&mut self, v: &Variable, out: &mut Vec<Value>) -> Result<()> {
        let r = [v.value_reference];
        match self {
            Instance::Fmi2(i) => out.push(match v.base_type {
                Type::Float64 => {
                    let mut x = [0.0];
                    i.get_real(&r, &mut x).map(|_| Value::Real(x[0]))?
                }
                Type::Int32 | Type::Enumeration32 => {
                    let mut x = [0];
                    i.get_integer(&r, &mut x).map(|_| Value::Integer(x[0]))?
                }
                Type::Boolean => {
                    let mut x = [false];
                    i.get_boolean(&r, &mut x).map(|_| Value::Boolean(x[0]))?
                }
                Type::String => i.get_string(&r).map(|mut s| Value::String(s.remove(0)))?,
                t => fail!(Fmu, "FMI 2.0 has no {t:?} variables"),
            }),
            Instance::Fmi3 { instance: i, .. } => {
                let n = v.len as usize;
                match v.base_type {
                    Type::Float64 => read_numbers!(i, &r, n, out, get_float64, f64, Value::Real),
                    Type::Float32 => read_numbers!(i, &r, n, out, get_float32, f32, Value::Float32),
                    Type::Int8 => read_numbers!(i, &r, n, out, get_int8, i8, Value::Int8),
                    Type::UInt8 => read_numbers!(i, &r, n, out, get_uint8, u8, Value::UInt8),
                    Type::Int16 => read_numbers!(i, &r, n, out, get_int16, i16, Value::Int16),
                    Type::UInt16 => read_numbers!(i, &r, n, out, get_uint16, u16, Value::UInt16),
                    Type::Int32 | Type::Enumeration32 => read_numbers!(i, &r, n, out, get_int32, i32, Value::Integer),
                    Type::UInt32 => read_numbers!(i, &r, n, out, get_uint32, u32, Value::UInt32),
                    Type::Int64 | Type::Enumeration64 => read_numbers!(i, &r, n, out, get_int64, i64, Value::Int64),
                    Type::UInt64 => read_numbers!(i, &r, n, out, get_uint64, u64, Value::UInt64),
                    Type::Boolean => read_numbers!(i, &r, n, out, get_boolean, bool, Value::Boolean),
                    Type::String => out.extend(i.get_string(&r, n)?.into_iter().map(Value::String)),
                    Type::Binary => out.extend(i.get_binary(&r, n)?.into_iter().map(Value::Binary)),
                }
            }
        }
        Ok(())
    }

    /// Sets `v` to `values` (`v.len` of them, each of its type).
    pub fn write(&mut self, v: &Variable, values: &[Value]) -> Result<()> {
        if v.element.is_some() {
            // FMI 3.0 sets an array whole (section 2.2.6.2): one element would need the others.
            fail!(Setting, "an element of an array cannot be set alone; connect or set the whole array");
        }
        let r = [v.value_reference];
        let wrong = |value: &Value| {
            Error::Setting(format!("a {:?} value for a {:?} variable", value.natural_type(), v.base_type))
        };
        match self {
            Instance::Fmi2(i) => {
                let [value] = values else { fail!(Setting, "{} values for a scalar", values.len()) };
                match (v.base_type, value) {
                    (Type::Float64, Value::Real(x)) => i.set_real(&r, &[*x])?,
                    (Type::Int32 | Type::Enumeration32, Value::Integer(n)) => i.set_integer(&r, &[*n])?,
                    (Type::Boolean, Value::Boolean(b)) => i.set_boolean(&r, &[*b])?,
                    (Type::String, Value::String(s)) => i.set_string(&r, &[s])?,
                    _ => return Err(wrong(value)),
                }
            }
            Instance::Fmi3 { instance: i, .. } => {
                if values.len() != v.len as usize {
                    fail!(Setting, "{} values for a variable of {}", values.len(), v.len);
                }
                match v.base_type {
                    Type::Float64 => write_numbers!(i, &r, values, set_float64, Value::Real, wrong),
                    Type::Float32 => write_numbers!(i, &r, values, set_float32, Value::Float32, wrong),
                    Type::Int8 => write_numbers!(i, &r, values, set_int8, Value::Int8, wrong),
                    Type::UInt8 => write_numbers!(i, &r, values, set_uint8, Value::UInt8, wrong),
                    Type::Int16 => write_numbers!(i, &r, values, set_int16, Value::Int16, wrong),
                    Type::UInt16 => write_numbers!(i, &r, values, set_uint16, Value::UInt16, wrong),
                    Type::Int32 | Type::Enumeration32 => {
                        write_numbers!(i, &r, values, set_int32, Value::Integer, wrong)
                    }
                    Type::UInt32 => write_numbers!(i, &r, values, set_uint32, Value::UInt32, wrong),
                    Type::Int64 | Type::Enumeration64 => write_numbers!(i, &r, values, set_int64, Value::Int64, wrong),
                    Type::UInt64 => write_numbers!(i, &r, values, set_uint64, Value::UInt64, wrong),
                    Type::Boolean => write_numbers!(i, &r, values, set_boolean, Value::Boolean, wrong),
                    Type::String => {
                        let texts = values
                            .iter()
                            .map(|x| if let Value::String(s) = x { Ok(s.as_str()) } else { Err(wrong(x)) })
                            .collect::<Result<Vec<_>>>()?;
                        i.set_string(&r, &texts)?
                    }
                    Type::Binary => {
                        let bytes = values
                            .iter()
                            .map(|x| if let Value::Binary(b) = x { Ok(b.as_slice()) } else { Err(wrong(x)) })
                            .collect::<Result<Vec<_>>>()?;
                        i.set_binary(&r, &bytes)?
                    }
                }
            }
        }
        Ok(())
    }

    /// The first time derivative of a Float64 output now.
    pub fn output_rate(&mut self, vr: u32) -> Result<f64> {
        let mut x = [0.0];
        match self {
            Instance::Fmi2(i) => i.get_real_output_derivatives(&[vr], &[1], &mut x)?,
            Instance::Fmi3 { instance, .. } => instance.get_output_derivatives(&[vr], &[1], &mut x)?,
        }
        Ok(x[0])
    }

    /// Sets the first time derivative of a Float64 input for the next step.
    pub fn set_input_rate(&mut self, vr: u32, rate: f64) -> Result<()> {
        match self {
            Instance::Fmi2(i) => Ok(i.set_real_input_derivatives(&[vr], &[1], &[rate])?),
            // A connection carries rates only into an FMU that can interpolate inputs, which no
            // FMI 3.0 FMU declares (the standard dropped input derivatives).
            Instance::Fmi3 { .. } => fail!(Run, "FMI 3.0 has no input derivatives (vr {vr}, rate {rate})"),
        }
    }

    /// What the FMU logged since the last call, one line per message.
    pub fn take_log(&mut self) -> Vec<String> {
        match self {
            Instance::Fmi2(i) => i.take_log().into_iter().map(|m| m.message).collect(),
            Instance::Fmi3 { instance, .. } => instance.take_log().into_iter().map(|m| m.message).collect(),
        }
    }

    /// Steps from `t` by `h`. A component that discards the step must ask to terminate (this
    /// master cannot repeat a step with a smaller size); the time it reached is where the
    /// simulation ends. An FMI 3.0 component ends it with terminateSimulation, at its
    /// lastSuccessfulTime. An asynchronous step (fmi2Pending) is refused: the master passes no
    /// stepFinished callback, which tells an FMU to step synchronously. `name` is the
    /// component's, for messages.
    pub fn step(&mut self, name: &str, t: f64, h: f64) -> Result<Step> {
        match self {
            Instance::Fmi2(i) => {
                let s = match i.do_step(t, h) {
                    Err(e) if e.status == fmi2_status::PENDING => fail!(
                        Fmu,
                        "component '{name}' answered fmi2DoStep from t = {t} with fmi2Pending (an asynchronous \
                         step); this master steps synchronously and gives no stepFinished callback, so it cannot \
                         wait for the step to finish"
                    ),
                    other => other?,
                };
                if s != fmi2_status::DISCARD {
                    return Ok(Step::Taken { warned: s == fmi2_status::WARNING });
                }
                if !i.get_boolean_status(status_kind::TERMINATED)? {
                    fail!(
                        Fmu,
                        "component '{name}' discarded the step from t = {t} without asking to terminate; this \
                         master cannot repeat a step with a smaller size"
                    );
                }
                let reached = i.get_real_status(status_kind::LAST_SUCCESSFUL_TIME)?;
                Ok(Step::Ended {
                    at: reached_within(name, "fmi2LastSuccessfulTime", reached, t, h)?,
                    signal: "fmi2Terminated",
                })
            }
            Instance::Fmi3 { instance, .. } => {
                let s = instance.do_step(t, h)?;
                // Instantiated with eventModeUsed and earlyReturnAllowed false, an FMU may set
                // neither flag (FMI 3.0 section 4.2.2, fmi3DoStep).
                if s.event_handling_needed {
                    fail!(
                        Fmu,
                        "component '{name}' set eventHandlingNeeded in fmi3DoStep from t = {t}, although it was \
                         instantiated with eventModeUsed = false; this master has no event mode"
                    );
                }
                if s.early_return {
                    fail!(
                        Fmu,
                        "component '{name}' returned early from fmi3DoStep from t = {t}, although it was \
                         instantiated with earlyReturnAllowed = false"
                    );
                }
                if s.terminate_simulation {
                    return Ok(Step::Ended {
                        at: reached_within(name, "lastSuccessfulTime", s.last_successful_time, t, h)?,
                        signal: "terminateSimulation",
                    });
                }
                if s.status == fmi3_import::ffi::status::DISCARD {
                    fail!(
                        Fmu,
                        "component '{name}' discarded the step from t = {t} without asking to terminate; this \
                         master cannot repeat a step with a smaller size"
                    );
                }
                Ok(Step::Taken { warned: s.status == fmi3_import::ffi::status::WARNING })
            }
        }
    }
}

/// The time a component that ended the simulation says it reached, within the step from `t` by
/// `h` (clamped there, as a few ulps off is rounding); a time that is no number is refused, so
/// that a run is never reported as ending at NaN.
fn reached_within(name: &str, what: &str, reached: f64, t: f64, h: f64) -> Result<f64> {
    if !reached.is_finite() {
        fail!(
            Fmu,
            "component '{name}' ended the simulation in the step from t = {t} with {what} = {reached}, which is \
             not a time; the run did not complete"
        );
    }
    Ok(reached.clamp(t, t + h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_component_that_ends_the_run_at_no_time_fails_it() {
        let e = reached_within("c", "lastSuccessfulTime", f64::NAN, 1.0, 0.5).unwrap_err().to_string();
        assert!(e.contains("component 'c' ended the simulation in the step from t = 1 with lastSuccessfulTime = NaN"));
        assert!(reached_within("c", "lastSuccessfulTime", f64::INFINITY, 1.0, 0.5).is_err());
        assert_eq!(reached_within("c", "lastSuccessfulTime", 1.25, 1.0, 0.5).unwrap(), 1.25);
        assert_eq!(reached_within("c", "lastSuccessfulTime", 9.0, 1.0, 0.5).unwrap(), 1.5, "clamped to the step");
    }
}
