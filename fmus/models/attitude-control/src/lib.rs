//! AttitudeControl FMU: the platform's inertial attitude jitter about two independent axes,
//! each a closed loop of the plant 1/(J s^2), the controller K(s) and a sampled star tracker
//! (see `attitude::jitter` for the equations). External torques enter as torque / J.

#![warn(missing_docs)]
use attitude::{Controller, Jitter};
use attitude_control_variables::Variables;
use fmi2_export::{Model, ModelError, StepOutcome};
use serde::{Deserialize, Serialize};

/// The model's state between steps: the two-axis jitter generator and the loop figures.
#[derive(Clone, Serialize, Deserialize)]
pub struct AttitudeControl {
    jitter: Jitter,
    inertia: f64,
    /// Loop figures of the controller: bandwidth [Hz], crossover [Hz], phase margin [rad].
    bandwidth: f64,
    crossover_frequency: f64,
    phase_margin: f64,
}

impl Model for AttitudeControl {
    type Variables = Variables;
    fmi2_export::saved_as_copy!();

    fn initialize(v: &Variables, start_time: f64) -> Result<Self, ModelError> {
        let config = v.jitter_config()?;
        let [bandwidth, crossover_frequency, phase_margin] = loop_figures(&config.controller)?;
        Ok(AttitudeControl {
            jitter: Jitter::new(&config, start_time)?,
            inertia: v.inertia,
            bandwidth,
            crossover_frequency,
            phase_margin,
        })
    }

    fn calculate_values(&self, v: &mut Variables, time: f64) {
        let [(att_x, rate_x), (att_y, rate_y)] = self.jitter.at(time);
        (v.att_x, v.rate_x, v.att_y, v.rate_y) = (att_x, rate_x, att_y, rate_y);
        v.bandwidth = self.bandwidth;
        v.crossover_frequency = self.crossover_frequency;
        v.phase_margin = self.phase_margin;
    }

    fn do_step(&mut self, v: &mut Variables, _rates: &[f64], time: f64, step: f64) -> Result<StepOutcome, ModelError> {
        self.jitter.set_external_acceleration(time, [v.torque_x / self.inertia, v.torque_y / self.inertia]);
        self.jitter.advance_to(time + step);
        Ok(StepOutcome::Continue)
    }
}

bounded_cache::bounded_cache! {
    /// The loop figures found so far, per controller: a handful of controllers per process is the
    /// rule, a sweep keeps the last ones.
    static FOUND: BoundedCache<Controller, [f64; 3]> = 16;
}

/// Bandwidth [Hz], crossover [Hz] and phase margin [rad] of the loop closed by `k`: searched
/// along the frequency response once per controller and process, since every run of a campaign
/// initializes the FMU again with the same controller.
fn loop_figures(k: &Controller) -> Result<[f64; 3], ModelError> {
    FOUND.get_or_try_insert_with(*k, |k| {
        let figure = |x: Option<f64>, what: &str| {
            x.ok_or_else(|| ModelError::from(format!("the loop has no {what} between 0.1 mHz and 100 Hz")))
        };
        Ok([
            figure(k.bandwidth(), "bandwidth")?,
            figure(k.crossover_frequency(), "crossover")?,
            figure(k.phase_margin(), "crossover")?,
        ])
    })
}

fmi2_export::export_fmi2!(AttitudeControl);
fmi3_export::export_fmi3!(AttitudeControl);
