//! `lisa-acq link`: the link budget and far-field figures of the FarFieldLink model on its
//! default parameters, beside the paper's values.

use far_field::FarField;
use far_field_link::FarFieldLink;
use fmi2_export::Model;
use fmu_variables::far_field_link::Variables;

/// One line of the report: quantity, ours, the paper's (if it states one), unit.
pub struct Row {
    pub quantity: &'static str,
    pub ours: f64,
    pub paper: Option<f64>,
    pub unit: &'static str,
}

/// Computes the report with the FarFieldLink model itself on the defaults of its description.
pub fn rows() -> anyhow::Result<Vec<Row>> {
    let mut v = Variables::default();
    let model = FarFieldLink::initialize(&v, 0.0).map_err(anyhow::Error::msg)?;
    model.calculate_values(&mut v, 0.0);
    let geometry = far_field_link::geometry(&v);
    let ff = FarField::new(geometry);
    let theta = 3.3e-6;
    let gaussian = (-2.0 * (theta / v.beam_radius).powi(2)).exp();
    let row = |quantity, ours, paper, unit| Row {
        quantity,
        ours,
        paper,
        unit,
    };
    Ok(vec![
        row(
            "clipped power fraction",
            100.0 * v.clipped_fraction,
            Some(8.0),
            "%",
        ),
        row(
            "far-field 1/e^2 half-angle",
            v.beam_radius * 1e6,
            Some(2.5),
            "urad",
        ),
        row(
            "far-field 1/e^2 radius at L",
            v.beam_radius * v.distance / 1e3,
            Some(12.5),
            "km",
        ),
        row("far-field HWHM", ff.hwhm() * 1e6, None, "urad"),
        row("first null", ff.first_null() * 1e6, None, "urad"),
        row("I/I0 at 3.3 urad", ff.intensity(theta), None, "1"),
        row(
            "I/I0 at 3.3 urad, Gaussian of same width",
            gaussian,
            None,
            "1",
        ),
        row("on-axis link loss", v.link_loss, Some(4.5e-10), "1"),
        row(
            "power at receive telescope (on axis)",
            v.telescope_peak_power * 1e12,
            Some(540.0),
            "pW",
        ),
        row(
            "P_max at acquisition sensor (on axis)",
            v.sensor_peak_power * 1e12,
            Some(22.0),
            "pW",
        ),
        row("one-way light time", v.light_time, Some(16.7), "s"),
    ])
}

pub fn print() -> anyhow::Result<()> {
    println!("FarFieldLink on its default (paper LISA) parameters; angles in urad on sky");
    println!(
        "{:<42} {:>14} {:>10}  unit",
        "quantity", "lisa-acq", "paper"
    );
    let number = |x: f64| {
        if x.abs() < 1e-3 {
            format!("{x:.4e}")
        } else {
            format!("{x:.4}")
        }
    };
    for r in rows()? {
        let paper = r.paper.map(number).unwrap_or_else(|| "-".into());
        println!(
            "{:<42} {:>14} {:>10}  {}",
            r.quantity,
            number(r.ours),
            paper,
            r.unit
        );
    }
    Ok(())
}
