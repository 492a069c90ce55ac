//! `lisa-acq link`: the link budget and far-field figures of the FarFieldLink FMU on its default
//! parameters, read through its FMI interface, beside the paper's values.

use anyhow::{Context, Result};
use fmi2_import::{Instance, Library};
use model_description::ModelDescription;
use std::path::Path;

/// One line of the report: quantity, ours, the paper's (if it states one), unit.
pub struct Row {
    pub quantity: &'static str,
    pub ours: f64,
    pub paper: Option<f64>,
    pub unit: &'static str,
}

/// Time after which the first light has crossed a 5e9 m arm (16.7 s) [s].
const ARRIVED: f64 = 30.0;

/// Angle off the beam axis at which the physics notes compare the profile with a Gaussian [rad].
const PROFILE_CHECK_ANGLE: f64 = 3.3e-6;

/// Runs the FarFieldLink binary in `lib_dir` on its defaults and collects the report.
pub fn rows(lib_dir: &Path) -> Result<Vec<Row>> {
    let files = fmu_variables::MODELS
        .iter()
        .find(|m| m.model_identifier == "FarFieldLink")
        .context("FarFieldLink is not among the project's models")?;
    let md = ModelDescription::parse_checked(files.model_description)?;
    let vr = |name: &str| -> Result<u32> {
        Ok(md.variable(name).with_context(|| format!("FarFieldLink has no variable {name}"))?.value_reference)
    };
    let lib = std::sync::Arc::new(Library::open(&lib_dir.join(files.library)).map_err(anyhow::Error::msg)?);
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
    Ok(vec![
        row("clipped power fraction", 100.0 * clipped, Some(8.0), "%"),
        row("far-field 1/e^2 half-angle", beam_radius * 1e6, Some(2.5), "urad"),
        row("far-field 1/e^2 radius at L", beam_radius * distance / 1e3, Some(12.5), "km"),
        row("I/I0 at 3.3 urad off axis", off_axis / sensor, None, "1"),
        row("I/I0 at 3.3 urad, Gaussian of same width", gaussian, None, "1"),
        row("on-axis link loss", link_loss, Some(4.5e-10), "1"),
        row("power at receive telescope (on axis)", telescope * 1e12, Some(540.0), "pW"),
        row("P_max at acquisition sensor (on axis)", sensor * 1e12, Some(22.0), "pW"),
        row("one-way light time", light_time, Some(16.7), "s"),
    ])
}

pub fn print(lib_dir: &Path) -> Result<()> {
    println!("FarFieldLink FMU on its default (paper LISA) parameters; angles in urad on sky");
    println!("{:<42} {:>14} {:>10}  unit", "quantity", "lisa-acq", "paper");
    let number = |x: f64| {
        if x.abs() < 1e-3 {
            format!("{x:.4e}")
        } else {
            format!("{x:.4}")
        }
    };
    for r in rows(lib_dir)? {
        let paper = r.paper.map(number).unwrap_or_else(|| "-".into());
        println!("{:<42} {:>14} {:>10}  {}", r.quantity, number(r.ours), paper, r.unit);
    }
    Ok(())
}
