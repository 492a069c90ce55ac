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

use far_field::{DelayLine, FarField, Geometry};
use fmi2_export::{Model, StepOutcome};
use fmu_variables::far_field_link::Variables;
use serde::{Deserialize, Serialize};

#[derive(Clone, Serialize, Deserialize)]
pub struct FarFieldLink {
    geometry: Geometry,
    /// The calculated parameters, fixed once the parameters are.
    beam_radius: f64,
    telescope_peak_power: f64,
    sensor_peak_power: f64,
    /// The transmitter's pointing (x, y) as it left the transmitter.
    emitted: DelayLine<[f64; 2]>,
    /// Rebuilt from `geometry` after deserialization, shared between instances.
    #[serde(skip)]
    far_field: std::sync::OnceLock<FarField>,
}

impl FarFieldLink {
    fn far_field(&self) -> &FarField {
        self.far_field.get_or_init(|| FarField::new(self.geometry))
    }
}

impl Model for FarFieldLink {
    type Variables = Variables;

    fn initialize(v: &Variables, _start_time: f64) -> Result<Self, String> {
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
            far_field: far_field.into(),
        })
    }

    fn calculate_values(&self, v: &mut Variables, time: f64) {
        let ff = self.far_field();
        let g = &self.geometry;
        v.beam_radius = self.beam_radius;
        v.clipped_fraction = g.clipped_fraction();
        v.link_loss = g.link_loss();
        v.light_time = self.geometry.light_time();
        v.telescope_peak_power = self.telescope_peak_power;
        v.sensor_peak_power = self.sensor_peak_power;

        let miss = |p: [f64; 2]| (v.rx_dir_x - p[0]).hypot(v.rx_dir_y - p[1]);
        let now = [v.tx_point_x, v.tx_point_y];
        v.offset = miss(now);
        // The transmitter emits from the start time on: nothing arrives before one light time.
        v.sensor_power =
            self.emitted.delayed(time, now).map_or(0.0, |p| self.sensor_peak_power * ff.intensity(miss(p)));
        v.spot_x = v.tx_dir_x - v.rx_point_x;
        v.spot_y = v.tx_dir_y - v.rx_point_y;
        // The spot is seen against the receiver's line of sight of that time.
        v.spot_time = v.rx_point_time;
    }

    fn do_step(&mut self, v: &mut Variables, time: f64, step: f64) -> Result<StepOutcome, String> {
        // The pointing holds from the time it refers to: the step's start with a Jacobi master,
        // its end when the transmitter was stepped first (Gauss-Seidel).
        let from = if (time..=time + step).contains(&v.tx_point_time) { v.tx_point_time } else { time };
        self.emitted.record(from, [v.tx_point_x, v.tx_point_y]);
        Ok(StepOutcome::Continue)
    }
}

fmi2_export::export_fmi2!(FarFieldLink);
