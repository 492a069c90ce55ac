//! FarFieldLink FMU: one direction of one arm.
//!
//! The transmitter's beam leaves along `tx_point`; the receiver sits at `rx_dir` in the
//! transmitter's frame, so the beam misses it by the emission offset
//! `offset = |rx_dir - tx_point(t)|`. The acquisition sensor sees, one light time later,
//!
//!   sensor_power(t) = P_max F(|rx_dir - tx_point(t - L/c)|)
//!
//! with F the truncated-Gaussian far-field profile and P_max the on-axis sensor power of the
//! power chain. The transmitter emits from the start time on, so nothing arrives during the first
//! light time. With `propagation_delay` false the delay is zero (for open-loop systems, where
//! only the pattern matters). The transmitter appears to the receiver at `spot = tx_dir - rx_point(t)`.
//!
//! With a master that passes input derivatives (`canInterpolateInputs`), the pointing follows
//! tx_point + d(tx_point)/dt (t - t_k) over each step, so the beam the receiver sees one light time
//! later is where the transmitter really pointed at any instant, not where it pointed at the
//! last communication point; without them it is held (a zero-order hold, up to gamma h off for a
//! beam scanning at gamma). The outputs' first derivatives (`maxOutputDerivativeOrder` 1) follow
//! from the same motion: d(sensor_power)/dt along the delayed path, d(spot)/dt = -d(rx_point)/dt.

#![warn(missing_docs)]
use far_field::{DelayLine, FarField, Geometry};
use far_field_link_variables::{Variables, vr};
use fmi2_export::{Model, ModelError, StepOutcome, input_rate as rate};
use serde::{Deserialize, Serialize};

/// The model's state between steps: the derived far field and power chain, and the emitted
/// pointing history the light-time delay reads.
#[derive(Clone, Serialize, Deserialize)]
pub struct FarFieldLink {
    geometry: Geometry,
    /// The calculated parameters, fixed once the parameters are.
    beam_radius: f64,
    telescope_peak_power: f64,
    sensor_peak_power: f64,
    /// The transmitter's pointing (x, y) and its rate as it left the transmitter.
    emitted: DelayLine,
    /// The rates of the pointing inputs over the last step (zero under a zero-order hold): the
    /// motion the outputs' derivatives assume until the master says otherwise.
    tx_rate: [f64; 2],
    rx_rate: [f64; 2],
    rx_time_rate: f64,
    /// Rebuilt from `geometry` after deserialization, shared between instances.
    #[serde(skip)]
    far_field: std::sync::OnceLock<FarField>,
}

impl FarFieldLink {
    fn far_field(&self) -> &FarField {
        self.far_field.get_or_init(|| FarField::new(self.geometry))
    }

    /// The sensor power of the beam emitted along `pointing` [W].
    fn power(&self, v: &Variables, pointing: [f64; 2]) -> f64 {
        self.sensor_peak_power * self.far_field().intensity((v.rx_dir_x - pointing[0]).hypot(v.rx_dir_y - pointing[1]))
    }

    /// The emitted pointing and its rate that reach the receiver at `time`; `None` during the
    /// first light time.
    fn arriving(&self, v: &Variables, time: f64) -> Option<([f64; 2], [f64; 2])> {
        self.emitted.delayed(time, ([v.tx_point_x, v.tx_point_y], self.tx_rate))
    }
}

impl Model for FarFieldLink {
    type Variables = Variables;
    fmi2_export::saved_as_copy!();

    fn initialize(v: &Variables, _start_time: f64) -> Result<Self, ModelError> {
        let geometry = v.geometry();
        geometry.check()?;
        let chain = v.power_chain();
        chain.check()?;
        let far_field = FarField::new(geometry);
        Ok(FarFieldLink {
            geometry,
            beam_radius: far_field.beam_radius(),
            telescope_peak_power: chain.telescope_peak_power(&geometry),
            sensor_peak_power: chain.sensor_peak_power(&geometry),
            emitted: DelayLine::new(if v.propagation_delay { geometry.light_time() } else { 0.0 }),
            tx_rate: [0.0; 2],
            rx_rate: [0.0; 2],
            rx_time_rate: 0.0,
            far_field: far_field.into(),
        })
    }

    fn calculate_values(&self, v: &mut Variables, time: f64) {
        let g = &self.geometry;
        v.beam_radius = self.beam_radius;
        v.clipped_fraction = g.clipped_fraction();
        v.link_loss = g.link_loss();
        v.light_time = self.geometry.light_time();
        v.telescope_peak_power = self.telescope_peak_power;
        v.sensor_peak_power = self.sensor_peak_power;

        v.offset = (v.rx_dir_x - v.tx_point_x).hypot(v.rx_dir_y - v.tx_point_y);
        // The transmitter emits from the start time on: nothing arrives before one light time.
        v.sensor_power = self.arriving(v, time).map_or(0.0, |(p, _)| self.power(v, p));
        v.spot_x = v.tx_dir_x - v.rx_point_x;
        v.spot_y = v.tx_dir_y - v.rx_point_y;
        // The spot is seen against the receiver's line of sight of that time.
        v.spot_time = v.rx_point_time;
    }

    fn do_step(&mut self, v: &mut Variables, rates: &[f64], time: f64, step: f64) -> Result<StepOutcome, ModelError> {
        self.tx_rate = [rate(rates, vr::TX_POINT_X), rate(rates, vr::TX_POINT_Y)];
        self.rx_rate = [rate(rates, vr::RX_POINT_X), rate(rates, vr::RX_POINT_Y)];
        self.rx_time_rate = rate(rates, vr::RX_POINT_TIME);
        // The pointing is what it is at the time it refers to: the step's start with a Jacobi
        // master, its end when the transmitter was stepped first (Gauss-Seidel).
        let from = if (time..=time + step).contains(&v.tx_point_time) { v.tx_point_time } else { time };
        self.emitted.record(from, [v.tx_point_x, v.tx_point_y], self.tx_rate);
        Ok(StepOutcome::Continue)
    }

    fn output_derivative(&self, v: &Variables, vr: u32, order: i32, time: f64) -> Option<f64> {
        if order != 1 {
            return None;
        }
        match vr {
            vr::SENSOR_POWER => Some(match self.arriving(v, time) {
                Some((p, dp)) if dp != [0.0; 2] => {
                    // Along the arriving path, over a span in which it moves a ten-thousandth of
                    // the beam radius: the profile is tabulated, so this is its local slope.
                    let dt = 1e-4 * self.beam_radius / dp[0].hypot(dp[1]);
                    let at = |s: f64| self.power(v, [p[0] + dp[0] * s, p[1] + dp[1] * s]);
                    (at(dt) - at(-dt)) / (2.0 * dt)
                }
                _ => 0.0,
            }),
            vr::OFFSET => {
                let miss = [v.rx_dir_x - v.tx_point_x, v.rx_dir_y - v.tx_point_y];
                let m = miss[0].hypot(miss[1]);
                Some(if m > 0.0 { -(miss[0] * self.tx_rate[0] + miss[1] * self.tx_rate[1]) / m } else { 0.0 })
            }
            vr::SPOT_X => Some(-self.rx_rate[0]),
            vr::SPOT_Y => Some(-self.rx_rate[1]),
            vr::SPOT_TIME => Some(self.rx_time_rate),
            _ => None,
        }
    }
}

fmi2_export::export_fmi2!(FarFieldLink);
fmi3_export::export_fmi3!(FarFieldLink);
