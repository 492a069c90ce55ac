//! The link budget and far-field figures of the FarFieldLink FMU on its default parameters,
//! read through its FMI interface (the binary, not the Rust model), beside the paper's values.

use crate::error::{Error, Result};
use fmi2_import::{Instance, Library};
use model_description::ModelDescription;
use std::path::Path;
use units::URAD;

/// One line of the report: quantity, ours, the paper's (if it states one), unit.
pub struct Row {
    /// What it is.
    pub quantity: &'static str,
    /// Our value, in `unit`.
    pub ours: f64,
    /// The paper's, in `unit`, where it states one.
    pub paper: Option<f64>,
    /// The unit both are printed in.
    pub unit: &'static str,
}

/// Time after which the first light has crossed a 5e9 m arm (16.7 s) [s].
const ARRIVED: f64 = 30.0;

/// Angle off the beam axis at which the physics notes compare the profile with a Gaussian [rad].
const PROFILE_CHECK_ANGLE: f64 = 3.3e-6;

/// Runs the FarFieldLink binary in `lib_dir` on its defaults and collects the report.
pub fn rows(lib_dir: &Path) -> Result<Vec<Row>> {
    let md = ModelDescription::parse_checked(far_field_link_variables::MODEL_DESCRIPTION)
        .map_err(|e| Error::Study(format!("FarFieldLink's model description: {e}")))?;
    let vr = |name: &str| -> Result<u32> {
        md.variable(name)
            .map(|v| v.value_reference)
            .ok_or_else(|| Error::Study(format!("FarFieldLink has no variable {name}")))
    };
    let lib = std::sync::Arc::new(Library::open(&lib_dir.join(far_field_link_variables::LIBRARY))?);
    let read = |start: &[(u32, f64)], names: &[&str]| -> Result<Vec<f64>> {
        let mut i = Instance::new(lib.clone(), "link_report", &md.guid, "", false)?;
        i.setup_experiment(0.0, None)?;
        let (refs, values): (Vec<u32>, Vec<f64>) = start.iter().copied().unzip();
        i.set_real(&refs, &values)?;
        i.enter_initialization_mode()?;
        i.exit_initialization_mode()?;
        // The laser comes on at the start; read once its light has crossed the arm.
        i.do_step(0.0, ARRIVED)?;
        let refs = names.iter().map(|n| vr(n)).collect::<Result<Vec<_>>>()?;
        let mut out = vec![0.0; refs.len()];
        i.get_real(&refs, &mut out)?;
        Ok(out)
    };
    let names = [
        "clipped_fraction",
        "beam_radius",
        "distance",
        "link_loss",
        "telescope_peak_power",
        "sensor_peak_power",
        "light_time",
    ];
    let v = read(&[], &names)?;
    let [clipped, beam_radius, distance, link_loss, telescope, sensor, light_time] = v[..] else {
        unreachable!("one value per name")
    };
    let off_axis = read(&[(vr("rx_dir_x")?, PROFILE_CHECK_ANGLE)], &["sensor_power"])?[0];
    let gaussian = (-2.0 * (PROFILE_CHECK_ANGLE / beam_radius).powi(2)).exp();
    let row = |quantity, ours, paper, unit| Row { quantity, ours, paper, unit };
    // Angles in urad, powers in pW, distances in km at this edge.
    let (pw, km) = (1e12, 1e-3);
    let paper = crate::paper::LINK;
    Ok(vec![
        row("clipped power fraction", 100.0 * clipped, Some(100.0 * paper.clipped_fraction), "%"),
        row("far-field 1/e^2 half-angle", beam_radius / URAD, Some(paper.beam_radius / URAD), "urad"),
        row("far-field 1/e^2 radius at L", beam_radius * distance * km, Some(paper.beam_radius_at_receiver * km), "km"),
        row("I/I0 at 3.3 urad off axis", off_axis / sensor, None, "1"),
        row("I/I0 at 3.3 urad, Gaussian of same width", gaussian, None, "1"),
        row("on-axis link loss", link_loss, Some(paper.link_loss), "1"),
        row("power at receive telescope (on axis)", telescope * pw, Some(paper.telescope_peak_power * pw), "pW"),
        row("P_max at acquisition sensor (on axis)", sensor * pw, Some(paper.sensor_peak_power * pw), "pW"),
        row("one-way light time", light_time, Some(paper.light_time), "s"),
    ])
}
