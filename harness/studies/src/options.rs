//! Every number an option of `lisa-acq` or a keyword of the Python package takes, and the range
//! it must lie in: one table ([`NUMBERS`]) that the command line's value parsers and the Python
//! functions both check against ([`check`], [`parse`]), so the two cannot disagree, and that the
//! tests of both enumerate. A range bounds the magnitude as well as the sign: a value beyond it
//! is refused naming the option before anything is written, never later by an FMU's parameter
//! range or a file name too long.

use crate::single_scan::InvalidOption;
use units::URAD;

/// The unit an option is written in on the command line; Python passes SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Unit {
    /// Seconds, or a number without unit: the same in both.
    Si(&'static str),
    /// Microradians (per second, for speeds) on the command line, radians in Python.
    Micro(&'static str),
}

impl Unit {
    /// SI per unit of the command line.
    pub fn scale(self) -> f64 {
        match self {
            Unit::Si(_) => 1.0,
            Unit::Micro(_) => URAD,
        }
    }

    /// The unit as the command line writes it (" urad", " s", or nothing).
    pub fn suffix(self) -> &'static str {
        match self {
            Unit::Si(s) | Unit::Micro(s) => s,
        }
    }
}

/// What values an option allows, in its command line's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Allowed {
    /// Any finite number.
    Finite,
    /// From `lo` to `hi`, both allowed.
    Between {
        /// The smallest allowed.
        lo: f64,
        /// The largest allowed.
        hi: f64,
    },
    /// A communication step: a whole positive number of nanoseconds (`master::step_ns`).
    Step,
    /// Within the range an IfpMirror parameter's model description gives (its value reference).
    Mirror(u32),
}

/// One number some command's option or some Python keyword takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number {
    /// Its name: the Python keyword, and the option `--name` with `-` for `_`.
    pub name: &'static str,
    /// The unit the command line writes it in.
    pub unit: Unit,
    /// The values allowed.
    pub allowed: Allowed,
    /// The `lisa-acq` commands taking it as `--name` (a list where the option is one).
    pub commands: &'static [&'static str],
    /// The functions of the Python extension (`lisa_acq._native`) taking it as `name=`.
    pub python: &'static [&'static str],
}

/// Angles as large as an FMU parameter can hold: the star tracker's noise and the scan radius
/// are bounded at 0.01 and 0.1 rad by their descriptions.
const MAX_ANGLE_URAD: f64 = 1e5;

/// Every number of every command and its Python twin.
pub const NUMBERS: &[Number] = &[
    Number {
        name: "duration",
        unit: Unit::Si(" s"),
        allowed: Allowed::Between { lo: 100.0, hi: 1e7 },
        commands: &["jitter"],
        python: &[],
    },
    Number {
        name: "sigma_n",
        unit: Unit::Micro(" urad"),
        allowed: Allowed::Between { lo: 1e-3, hi: 1e4 },
        commands: &["run", "analytic"],
        python: &["run", "analyse"],
    },
    Number {
        name: "trace_interval",
        unit: Unit::Si(" s"),
        allowed: Allowed::Between { lo: 1e-9, hi: 1e9 },
        commands: &["run", "simulate"],
        python: &["run", "simulate"],
    },
    Number {
        name: "step",
        unit: Unit::Si(" s"),
        allowed: Allowed::Step,
        commands: &["run", "simulate", "container", "bench"],
        python: &["run", "simulate"],
    },
    Number {
        name: "stop",
        unit: Unit::Si(" s"),
        allowed: Allowed::Finite,
        commands: &["run", "simulate"],
        python: &["run", "simulate"],
    },
    // A target below 1e-6 needs more runs than a campaign holds to be shown met.
    Number {
        name: "p_fail",
        unit: Unit::Si(""),
        allowed: Allowed::Between { lo: 1e-6, hi: 0.5 },
        commands: &["design"],
        python: &[],
    },
    Number {
        name: "confidence_level",
        unit: Unit::Si(""),
        allowed: Allowed::Between { lo: 0.5, hi: 0.999_999 },
        commands: &["design"],
        python: &[],
    },
    Number {
        name: "speeds",
        unit: Unit::Micro(" urad/s"),
        allowed: Allowed::Mirror(ifp_mirror_variables::vr::SCAN_SPEED),
        commands: &["design"],
        python: &[],
    },
    Number {
        name: "speed",
        unit: Unit::Micro(" urad/s"),
        allowed: Allowed::Mirror(ifp_mirror_variables::vr::SCAN_SPEED),
        commands: &["analytic", "mc"],
        python: &["analyse", "radius_of_detection", "check_campaign"],
    },
    Number {
        name: "at",
        unit: Unit::Micro(" urad/s"),
        allowed: Allowed::Mirror(ifp_mirror_variables::vr::SCAN_SPEED),
        commands: &["rd"],
        python: &[],
    },
    Number {
        name: "sigma_uc",
        unit: Unit::Micro(" urad"),
        allowed: Allowed::Mirror(ifp_mirror_variables::vr::SIGMA_UC),
        commands: &["design", "analytic", "mc"],
        python: &["analyse", "check_campaign"],
    },
    Number {
        name: "confidence",
        unit: Unit::Si(""),
        allowed: Allowed::Mirror(ifp_mirror_variables::vr::SCAN_CONFIDENCE),
        commands: &["design", "analytic", "mc"],
        python: &["analyse", "check_campaign"],
    },
    Number {
        name: "track_width",
        unit: Unit::Micro(" urad"),
        allowed: Allowed::Mirror(ifp_mirror_variables::vr::TRACK_WIDTH),
        commands: &["analytic", "mc"],
        python: &["analyse", "check_campaign"],
    },
    Number {
        name: "rd",
        unit: Unit::Micro(" urad"),
        allowed: Allowed::Between { lo: 1e-3, hi: MAX_ANGLE_URAD },
        commands: &["analytic"],
        python: &["analyse"],
    },
    Number {
        name: "sigma",
        unit: Unit::Micro(" urad"),
        allowed: Allowed::Between { lo: 1e-3, hi: 1e4 },
        commands: &["rd"],
        python: &[],
    },
    Number {
        name: "window_path",
        unit: Unit::Micro(" urad"),
        allowed: Allowed::Between { lo: 1e-3, hi: MAX_ANGLE_URAD },
        commands: &["rd"],
        python: &["radius_of_detection"],
    },
    // The robust set is an uncertainty of the jitter model, a hundredfold at most either way:
    // within what the AttitudeControl parameters it scales can take.
    Number {
        name: "sigma_n_range",
        unit: Unit::Si(""),
        allowed: Allowed::Between { lo: 0.01, hi: 100.0 },
        commands: &["design"],
        python: &[],
    },
    Number {
        name: "tau_range",
        unit: Unit::Si(""),
        allowed: Allowed::Between { lo: 0.01, hi: 100.0 },
        commands: &["design"],
        python: &[],
    },
    Number {
        name: "seconds",
        unit: Unit::Si(" s"),
        allowed: Allowed::Between { lo: 1.0, hi: 86_400.0 },
        commands: &["bench"],
        python: &[],
    },
    Number {
        name: "scale",
        unit: Unit::Si(""),
        allowed: Allowed::Between { lo: 1e-3, hi: 1000.0 },
        commands: &["bench"],
        python: &[],
    },
];

/// The entry of `name`. A name not in the table is a bug of the caller: it panics.
pub fn number(name: &str) -> &'static Number {
    NUMBERS
        .iter()
        .find(|n| n.name == name)
        .unwrap_or_else(|| panic!("option {name} is not in studies::options::NUMBERS"))
}

/// A number as a message writes it: as given, but never hundreds of digits long.
pub fn shown(x: f64) -> String {
    let (plain, short) = (x.to_string(), format!("{x:?}"));
    if short.len() < plain.len() { short } else { plain }
}

impl Number {
    /// Checks `x`, in the command line's unit; the reason says the allowed range.
    pub fn check_given(&self, x: f64) -> Result<f64, InvalidOption> {
        let u = self.unit.suffix();
        let refuse = |why: String| Err(InvalidOption { option: self.name, why });
        if !x.is_finite() {
            return refuse(format!("{}{u} is not a finite number", shown(x)));
        }
        let (lo, hi) = match self.allowed {
            Allowed::Finite => return Ok(x),
            Allowed::Step => {
                return match master::step_ns(x, master::StepSource::Given) {
                    Ok(_) => Ok(x),
                    Err(e) => refuse(e.to_string()),
                };
            }
            Allowed::Between { lo, hi } => (lo, hi),
            Allowed::Mirror(vr) => {
                let info = &ifp_mirror_variables::INTERFACE.table[vr as usize];
                let scale = self.unit.scale();
                (info.min / scale, info.max / scale)
            }
        };
        if !(lo..=hi).contains(&x) {
            // A bound converted from SI (1e-3 rad / 1e-6) is shown as the number it stands for.
            let tidy = |b: f64| format!("{b:.12e}").parse().unwrap_or(b);
            return refuse(format!("{}{u} lies outside [{}, {}]{u}", shown(x), shown(tidy(lo)), shown(tidy(hi))));
        }
        Ok(x)
    }

    /// Checks `x`, in SI (as Python gives it); returns it.
    pub fn check_si(&self, x: f64) -> Result<f64, InvalidOption> {
        let scale = self.unit.scale();
        self.check_given(x / scale).map(|_| x)
    }
}

/// Checks the value `x` (SI, as Python gives it) of the option `name`.
pub fn check(name: &str, x: f64) -> Result<f64, InvalidOption> {
    number(name).check_si(x)
}

/// Checks an optional value (SI) of the option `name`.
pub fn check_some(name: &str, x: Option<f64>) -> Result<Option<f64>, InvalidOption> {
    x.map(|x| check(name, x)).transpose()
}

/// Reads the command line's text of the option `name` (in its unit) and checks it.
pub fn parse(name: &str, text: &str) -> Result<f64, InvalidOption> {
    let n = number(name);
    match text.trim().parse::<f64>() {
        Ok(x) => n.check_given(x),
        Err(e) => Err(InvalidOption { option: n.name, why: format!("'{text}': {e}") }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values every script tries.
    const HOSTILE: [f64; 9] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, -1.0, 1e308, 1e100, 1e-300];

    #[test]
    fn every_number_refuses_non_finite_values_and_magnitudes_beyond_its_range() {
        for n in NUMBERS {
            for x in HOSTILE {
                let refused = n.check_given(x);
                let allowed = match n.allowed {
                    Allowed::Finite => x.is_finite(),
                    _ => false,
                };
                assert_eq!(refused.is_ok(), allowed, "{} = {x}: {refused:?}", n.name);
                if let Err(e) = refused {
                    assert_eq!(e.option, n.name);
                }
            }
        }
    }

    #[test]
    fn every_default_lies_in_its_range() {
        assert!(check("sigma_uc", crate::design::sigma_uc()).is_ok());
        assert!(check("confidence", crate::design::confidence()).is_ok());
        assert!(check("speed", 6.0 * URAD).is_ok() && check("trace_interval", 0.01).is_ok());
        for f in [0.5, 1.5, 2.0] {
            assert!(check("sigma_n_range", f).is_ok() && check("tau_range", f).is_ok());
        }
        let e = parse("sigma_n_range", "1e308").unwrap_err();
        assert_eq!(e.cli(), "--sigma-n-range: 1e308 lies outside [0.01, 100]");
        let e = parse("sigma_uc", "1e-300").unwrap_err();
        assert_eq!(e.cli(), "--sigma-uc: 1e-300 urad lies outside [0.01, 10000] urad");
    }
}
