//! The paper's LISA design of the scan, what every study starts from: the pointing uncertainty
//! sigma_uc and the scan region's confidence factor F as the IfpMirror FMU carries them (its
//! model description is the one source of its defaults), and the design rule for the track
//! width.

pub use acquisition::analytic::{design_track_width, DESIGN_PAIRS, DESIGN_P_FAIL};
use ifp_mirror_variables::Variables;
use std::fmt;

/// The paper's two attitude controllers (section "Spacecraft control").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Controller {
    /// The 50 mHz design.
    Low,
    /// The 250 mHz design.
    Mid,
}

impl Controller {
    /// Both, in the order of the FMU's parameter.
    pub const ALL: [Controller; 2] = [Controller::Low, Controller::Mid];

    /// The AttitudeControl FMU's `controller` parameter.
    pub fn fmu_value(self) -> i32 {
        match self {
            Controller::Low => 0,
            Controller::Mid => 1,
        }
    }

    /// What the paper states of its jitter.
    pub fn paper(self) -> &'static crate::paper::Jitter {
        &crate::paper::JITTER[self.fmu_value() as usize]
    }

    /// How the paper names it.
    pub fn name(self) -> &'static str {
        self.paper().controller
    }

    /// As the CLI and the Python package spell it ([`std::str::FromStr`]): "low" or "mid".
    pub fn key(self) -> &'static str {
        match self {
            Controller::Low => "low",
            Controller::Mid => "mid",
        }
    }
}

/// As the CLI and the Python package spell it: "low" (50 mHz) or "mid" (250 mHz).
impl std::str::FromStr for Controller {
    type Err = String;
    fn from_str(choice: &str) -> Result<Controller, String> {
        match choice {
            "low" => Ok(Controller::Low),
            "mid" => Ok(Controller::Mid),
            other => Err(format!("controller '{other}': expected 'low' (50 mHz) or 'mid' (250 mHz)")),
        }
    }
}

/// Written as the FMU's parameter, as campaign descriptions always have been.
impl serde::Serialize for Controller {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_i32(self.fmu_value())
    }
}

/// The FMU's parameter, as campaign file names carry it.
impl fmt::Display for Controller {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}", self.fmu_value())
    }
}

/// How the platform jitter enters a single-scan campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Jitter {
    /// The AttitudeControl jitter, continuous in time.
    #[serde(rename = "platform")]
    Platform,
    /// Constant during each pass, redrawn for the next (HSM only).
    #[serde(rename = "frozen")]
    Frozen,
    /// No jitter.
    #[serde(rename = "none")]
    Off,
}

impl Jitter {
    /// As campaign descriptions, file names and the CLI spell it.
    pub fn name(self) -> &'static str {
        match self {
            Jitter::Platform => "platform",
            Jitter::Frozen => "frozen",
            Jitter::Off => "none",
        }
    }
}

impl std::str::FromStr for Jitter {
    type Err = String;
    fn from_str(name: &str) -> Result<Jitter, String> {
        [Jitter::Platform, Jitter::Frozen, Jitter::Off]
            .into_iter()
            .find(|j| j.name() == name)
            .ok_or_else(|| format!("jitter '{name}': expected 'platform', 'frozen' or 'none'"))
    }
}

impl fmt::Display for Jitter {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The three models of a single scan's failure probability.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// The Hard Sphere Model: detection within R_d of the receiver.
    Hsm,
    /// The HSM seen through the camera's window integration.
    HsmCamera,
    /// The four FMUs stepped by the master.
    Exact,
}

impl Model {
    /// As campaign descriptions, file names and the CLI spell it.
    pub fn name(self) -> &'static str {
        match self {
            Model::Hsm => "hsm",
            Model::HsmCamera => "hsm-camera",
            Model::Exact => "exact",
        }
    }
}

impl std::str::FromStr for Model {
    type Err = String;
    fn from_str(name: &str) -> Result<Model, String> {
        [Model::Hsm, Model::HsmCamera, Model::Exact]
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| format!("model '{name}': expected 'hsm', 'hsm-camera' or 'exact'"))
    }
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The wider scan region of Fig. 7's second curve, R_uc = 4.40 sigma_uc for 4 sigma confidence
/// (section "Acquisition Requirements"): a design alternative the paper weighs, not a result.
pub const WIDER_CONFIDENCE: f64 = 4.40;

/// The pointing uncertainty sigma_uc per axis [rad] (14.5 urad).
pub fn sigma_uc() -> f64 {
    Variables::default().sigma_uc
}

/// The confidence factor F of the scan region R_uc = F sigma_uc (3.44).
pub fn confidence() -> f64 {
    Variables::default().scan_confidence
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::URAD;

    #[test]
    fn choices_keep_the_spelling_of_earlier_campaigns() {
        assert_eq!(serde_json::to_string(&Controller::Mid).unwrap(), "1");
        assert_eq!(serde_json::to_string(&Jitter::Off).unwrap(), "\"none\"");
        assert_eq!(serde_json::to_string(&Jitter::Platform).unwrap(), "\"platform\"");
        assert_eq!(Controller::Low.to_string(), "0");
        assert_eq!(Jitter::Off.to_string(), "none");
        assert_eq!(Model::HsmCamera.to_string(), "hsm-camera");
        assert_eq!(Controller::Mid.paper().rms, 1.4 * URAD);
        for m in [Model::Hsm, Model::HsmCamera, Model::Exact] {
            assert_eq!(m.name().parse::<Model>(), Ok(m));
        }
        for j in [Jitter::Platform, Jitter::Frozen, Jitter::Off] {
            assert_eq!(j.name().parse::<Jitter>(), Ok(j));
        }
        assert_eq!("mid".parse::<Controller>(), Ok(Controller::Mid));
        assert!("high".parse::<Controller>().unwrap_err().contains("'low'"));
        assert!("hsm2".parse::<Model>().unwrap_err().contains("'hsm-camera'"));
    }

    #[test]
    fn the_design_is_the_papers() {
        assert_eq!(sigma_uc(), 14.5 * URAD);
        assert_eq!(confidence(), 3.44);
    }
}
