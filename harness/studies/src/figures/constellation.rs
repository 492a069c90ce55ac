//! The acquisition time of one arm and of the constellation (paper section "Acquiring the
//! constellation"), by full-sequence Monte Carlo of `arm.ssp` and `constellation.ssp` at
//! 200 urad/s with the 50 mHz controller.

use super::{Comparison, Context, Figure, Unit};
use crate::design::PaperController;
use crate::error::Result;
use crate::sequence::{EstablishedTimes, FullSequence};
use master::Coupling;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// One system's campaign.
#[derive(Debug, Clone, Serialize)]
pub struct SystemTime {
    /// The system's file stem: "arm" or "constellation".
    pub system: String,
    /// Runs.
    pub runs: u64,
    /// The runs in which every arm was established.
    pub established: usize,
    /// Their mean acquisition time [s] ...
    pub mean: f64,
    /// ... and its standard error [s].
    pub standard_error: f64,
    /// The paper's time [s].
    pub paper: f64,
}

/// The constellation's acquisition time as data.
#[derive(Debug, Clone, Serialize)]
pub struct Constellation {
    /// One arm, then three in parallel.
    pub systems: Vec<SystemTime>,
    /// T_light on the FarFieldLink's defaults [s].
    pub light_time: f64,
    /// T_const = 3 T_light + 2 T_rd, T_rd the IfpMirror's re-pointing time [s].
    pub constant_time: f64,
}

/// Runs both full-sequence campaigns.
pub fn compute(c: &Context) -> Result<Constellation> {
    let o = c.options;
    let arm_runs = o.runs.unwrap_or(if o.quick { 40 } else { 1000 });
    let constellation_runs = o.runs.unwrap_or(if o.quick { 20 } else { 300 });
    let mut systems = Vec::new();
    for (name, runs, paper) in [
        ("arm", arm_runs, crate::paper::ARM_ACQUISITION_TIME),
        ("constellation", constellation_runs, crate::paper::PARALLEL_ACQUISITION_TIME),
    ] {
        let e = FullSequence {
            system: o.fmu_dir.join(format!("{name}.ssp")),
            fmu_dirs: Vec::new(),
            sigma_n: PaperController::Low.paper().rms,
            step: None,
            coupling: Coupling::default(),
            host: None,
        };
        let path = o.out.join("campaigns").join(format!("sequence-{name}-n{runs}-s{}.jsonl", o.seed));
        let times: EstablishedTimes = campaign::execute(&e, runs, o.seed, &path, o.threads)?;
        systems.push(SystemTime {
            system: name.into(),
            runs,
            established: times.established as usize,
            mean: times.mean(),
            standard_error: times.standard_error(),
            paper,
        });
    }
    let light_time = far_field_link_variables::Variables::default().geometry().light_time();
    let constant_time = 3.0 * light_time + 2.0 * ifp_mirror_variables::Variables::default().reorient_time;
    Ok(Constellation { systems, light_time, constant_time })
}

impl Figure for Constellation {
    fn file(&self) -> Option<&'static str> {
        None
    }

    /// Each system's mean time against the paper's.
    fn comparisons(&self) -> Vec<Comparison> {
        self.systems
            .iter()
            .map(|s| {
                let half = 1.96 * s.standard_error;
                Comparison::estimate(
                    format!("{}: mean acquisition time, full-sequence Monte Carlo", s.system),
                    s.paper,
                    (s.mean, s.mean - half, s.mean + half),
                    Unit::Seconds,
                    "the paper adds formulas (T_const + T_ms, T_const + H(3) T_1s) with T_light rounded to 16.7 s; \
                     ours is every run's measured time",
                )
            })
            .collect()
    }

    /// The report's section.
    fn markdown(&self, w: &mut String) {
        let _ = writeln!(w, "## Constellation acquisition time (full-sequence Monte Carlo, 200 urad/s, 50 mHz)\n");
        let _ = writeln!(
            w,
            "| system | runs | established | mean time [s] | standard error [s] | paper [s] |\n|---|---|---|---|---|---|"
        );
        for s in &self.systems {
            let _ = writeln!(
                w,
                "| {} | {} | {} | {:.2} | {:.2} | {} |",
                s.system, s.runs, s.established, s.mean, s.standard_error, s.paper
            );
        }
        let _ = writeln!(
            w,
            "\nThe paper's values are T_const + T_ms (one arm) and T_const + H(3) T_1s (three arms in parallel), \
             with T_const = 3 T_light + 2 T_rd = {} s (it rounds T_light to {} s; ours is {:.3} s, T_const {:.3} s).\n",
            crate::paper::CONSTELLATION_TIME,
            crate::paper::LINK.light_time,
            self.light_time,
            self.constant_time
        );
    }

    fn svg(&self, _: &Path) -> Result<()> {
        Ok(())
    }
}
