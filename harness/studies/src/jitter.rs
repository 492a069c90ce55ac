//! The platform jitter of one attitude controller as the AttitudeControl FMU produces it,
//! imported and stepped by the master on its default parameters: RMS, PSD, auto-correlation and
//! its widths (paper section "Spacecraft control", Fig. 2).

use crate::design::PaperController;
use crate::error::{Error, Result};
use attitude_control_variables::Variables;
use master::{Flow, Jacobi, Master, Observer, System, Variable};
use std::path::Path;

/// Measured statistics of one controller's jitter.
#[derive(Clone, serde::Serialize)]
pub struct Statistics {
    /// RMS attitude per axis, sigma_n [rad].
    pub rms: [f64; 2],
    /// First zero of the auto-correlation, tau_0 [s].
    pub tau_0: f64,
    /// Lag at which the auto-correlation falls to one half, tau_1/2 [s].
    pub tau_half: f64,
    /// Correlation between the axes (independent by design: near zero).
    pub axis_correlation: f64,
    /// Power spectral density, averaged over the axes [rad^2/Hz].
    pub psd: spectral::Psd,
    /// Lag [s] and normalised auto-correlation, averaged over the axes.
    pub acf: Vec<(f64, f64)>,
    /// The open loop's crossover frequency [Hz].
    pub crossover: f64,
    /// The closed loop's bandwidth [Hz].
    pub bandwidth: f64,
}

impl Statistics {
    /// sigma_n: the RMS averaged over the axes [rad].
    pub fn sigma_n(&self) -> f64 {
        0.5 * (self.rms[0] + self.rms[1])
    }
}

/// Output sample rate of the analysed series [Hz]: resolves tau_1/2 of the mid controller.
pub const SAMPLE_RATE: f64 = 20.0;

/// The attitude after every step (not the initial point, which the controller has not moved yet).
struct Series {
    variables: [Variable; 2],
    samples: [Vec<f64>; 2],
}

impl Observer for Series {
    fn observe(&mut self, m: &mut master::Observed) -> master::Result<Flow> {
        if m.steps() > 0 {
            for (v, s) in self.variables.iter().zip(&mut self.samples) {
                s.push(m.real(v)?);
            }
        }
        Ok(Flow::Continue)
    }
}

/// Runs the jitter of `controller` for `duration` seconds.
pub fn measure(fmu: &Path, controller: PaperController, duration: f64, seed: i32) -> Result<Statistics> {
    let settings = [
        master::Setting::new("AttitudeControl", "controller", controller.fmu_value()),
        master::Setting::new("AttitudeControl", "seed", seed),
    ];
    let mut system = System::single(fmu, &settings, master::Conformance::Strict)?;
    let (vx, vy) = (system.variable("AttitudeControl.att_x")?, system.variable("AttitudeControl.att_y")?);
    let config = Variables { controller: controller.fmu_value(), ..Variables::default() }.jitter_config()?;
    let mut m = Master::new(&mut system, Jacobi::boxed(), 1.0 / SAMPLE_RATE)?;
    let n = m.stop_at(duration)? as usize;
    m.initialize()?;
    let mut series = Series { variables: [vx, vy], samples: [Vec::with_capacity(n), Vec::with_capacity(n)] };
    m.run_until(Some(duration), &mut [&mut series])?;
    let [x, y] = series.samples;
    let segment = (1 << 14).min(n);
    let (px, py) = (spectral::welch(&x, SAMPLE_RATE, segment), spectral::welch(&y, SAMPLE_RATE, segment));
    let psd = spectral::Psd {
        frequency: px.frequency,
        density: px.density.iter().zip(&py.density).map(|(a, b)| 0.5 * (a + b)).collect(),
    };
    let max_lag = (60.0 * SAMPLE_RATE) as usize;
    let (ax, ay) = (spectral::autocorrelation(&x, max_lag), spectral::autocorrelation(&y, max_lag));
    let acf: Vec<f64> = ax.iter().zip(&ay).map(|(a, b)| 0.5 * (a + b)).collect();
    let width = |level| {
        spectral::first_fall_to(&acf, SAMPLE_RATE, level)
            .ok_or_else(|| Error::Study("the auto-correlation never falls that far".into()))
    };
    Ok(Statistics {
        rms: [spectral::rms(&x), spectral::rms(&y)],
        tau_0: width(0.0)?,
        tau_half: width(0.5)?,
        axis_correlation: spectral::correlation(&x, &y),
        psd,
        acf: acf.iter().enumerate().map(|(i, &r)| (i as f64 / SAMPLE_RATE, r)).collect(),
        crossover: config.controller.crossover_frequency().unwrap_or(f64::NAN),
        bandwidth: config.controller.bandwidth().unwrap_or(f64::NAN),
    })
}
