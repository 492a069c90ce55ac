//! The paper's LISA design of the scan, what every study starts from: the pointing uncertainty
//! sigma_uc and the scan region's confidence factor F as the IfpMirror FMU carries them (its
//! model description is the one source of its defaults), and the design rule for the track
//! width.

pub use acquisition::analytic::{DESIGN_P_FAIL, DESIGN_PAIRS, design_track_width};

/// The paper's design rule ([`design_track_width`]) as a study applies it: where no track width
/// gives `DESIGN_P_FAIL` at `rd` and `sigma_n` [rad], an error naming both.
pub fn designed_track_width(rd: f64, sigma_n: f64) -> crate::Result<f64> {
    design_track_width(rd, sigma_n).ok_or_else(|| {
        crate::Error::Study(format!(
            "no track width gives the design's P_fail of {} % at R_d {} urad and sigma_n {} urad",
            100.0 * DESIGN_P_FAIL,
            rd / units::URAD,
            sigma_n / units::URAD
        ))
    })
}
use ifp_mirror_variables::Variables;
use std::fmt;

/// The paper's two attitude controllers (section "Spacecraft control").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PaperController {
    /// The 50 mHz design.
    Low,
    /// The 250 mHz design.
    Mid,
}

impl PaperController {
    /// Both, in the order of the FMU's parameter.
    pub const ALL: [PaperController; 2] = [PaperController::Low, PaperController::Mid];

    /// The AttitudeControl FMU's `controller` parameter.
    pub fn fmu_value(self) -> i32 {
        match self {
            PaperController::Low => 0,
            PaperController::Mid => 1,
        }
    }

    /// What the paper states of its jitter.
    pub fn paper(self) -> &'static crate::paper::JitterFigures {
        &crate::paper::JITTER[self.fmu_value() as usize]
    }

    /// How the paper names it.
    pub fn name(self) -> &'static str {
        self.paper().controller
    }
}

/// A choice of the studies that the CLI and Python spell by a key: every value, its key and a
/// line of help, so that both list, parse and refuse it the same way ([`std::str::FromStr`] of
/// each is [`Choice::from_key`]).
pub trait Choice: Copy + PartialEq + 'static {
    /// What is chosen, as messages name it.
    const WHAT: &'static str;
    /// Every value, in the order help lists them.
    const ALL: &'static [Self];
    /// How the CLI, Python, campaign descriptions and file names spell it.
    fn key(self) -> &'static str;
    /// What it means, in a few words.
    fn help(self) -> &'static str;
    /// The value spelled `key`, or a message naming the argument and listing every key.
    fn from_key(key: &str) -> Result<Self, String> {
        Self::ALL.iter().copied().find(|c| c.key() == key).ok_or_else(|| {
            let keys: Vec<String> = Self::ALL.iter().map(|c| format!("'{}' ({})", c.key(), c.help())).collect();
            format!("{} '{key}': expected {}", Self::WHAT, keys.join(", "))
        })
    }
}

macro_rules! choice_from_str {
    ($($choice:ty),*) => {$(
        impl std::str::FromStr for $choice {
            type Err = String;
            fn from_str(key: &str) -> Result<$choice, String> {
                <$choice as Choice>::from_key(key)
            }
        }
    )*};
}
choice_from_str!(PaperController, JitterMode, ScanModel);

impl Choice for PaperController {
    const WHAT: &'static str = "controller";
    const ALL: &'static [PaperController] = &PaperController::ALL;
    fn key(self) -> &'static str {
        match self {
            PaperController::Low => "low",
            PaperController::Mid => "mid",
        }
    }
    fn help(self) -> &'static str {
        match self {
            PaperController::Low => "the 50 mHz design",
            PaperController::Mid => "the 250 mHz design",
        }
    }
}

/// Written as the FMU's parameter, as campaign descriptions always have been.
impl serde::Serialize for PaperController {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_i32(self.fmu_value())
    }
}

/// How the platform jitter enters a single-scan campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum JitterMode {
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

impl Choice for JitterMode {
    const WHAT: &'static str = "jitter";
    const ALL: &'static [JitterMode] = &[JitterMode::Platform, JitterMode::Frozen, JitterMode::Off];
    fn key(self) -> &'static str {
        match self {
            JitterMode::Platform => "platform",
            JitterMode::Frozen => "frozen",
            JitterMode::Off => "none",
        }
    }
    fn help(self) -> &'static str {
        match self {
            JitterMode::Platform => "the AttitudeControl jitter",
            JitterMode::Frozen => "constant per pass, HSM only",
            JitterMode::Off => "no jitter",
        }
    }
}

impl fmt::Display for JitterMode {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.key())
    }
}

/// A platform jitter other than the modelled one, as a robust design assumes it might be: the
/// AttitudeControl jitter with its amplitude (sigma_n) and its correlation times (the inverse of
/// the controller's bandwidth) scaled, the same noises drawn (`attitude::JitterConfig::scaled`);
/// an amplitude of 0 is the no-jitter limit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JitterScale {
    /// The factor on sigma_n.
    pub sigma_n: f64,
    /// The factor on the correlation times.
    pub tau: f64,
}

impl JitterScale {
    /// The jitter as modelled.
    pub const NOMINAL: JitterScale = JitterScale { sigma_n: 1.0, tau: 1.0 };
    /// No jitter at all.
    pub const NONE: JitterScale = JitterScale { sigma_n: 0.0, tau: 1.0 };

    /// Whether this is the jitter as modelled.
    pub fn is_nominal(&self) -> bool {
        *self == JitterScale::NOMINAL
    }
}

impl fmt::Display for JitterScale {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match *self {
            JitterScale::NOMINAL => f.write_str("nominal"),
            JitterScale { sigma_n: 0.0, .. } => f.write_str("no jitter"),
            JitterScale { sigma_n, tau } => write!(f, "sigma_n x{sigma_n}, tau x{tau}"),
        }
    }
}

/// The three models of a single scan's failure probability.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ScanModel {
    /// The Hard Sphere Model: detection within R_d of the receiver.
    Hsm,
    /// The HSM seen through the camera's window integration.
    HsmCamera,
    /// The four FMUs stepped by the master.
    Exact,
}

impl Choice for ScanModel {
    const WHAT: &'static str = "model";
    const ALL: &'static [ScanModel] = &[ScanModel::Hsm, ScanModel::HsmCamera, ScanModel::Exact];
    fn key(self) -> &'static str {
        match self {
            ScanModel::Hsm => "hsm",
            ScanModel::HsmCamera => "hsm-camera",
            ScanModel::Exact => "exact",
        }
    }
    fn help(self) -> &'static str {
        match self {
            ScanModel::Hsm => "hard sphere of radius R_d",
            ScanModel::HsmCamera => "the HSM seen through the camera's window integration",
            ScanModel::Exact => "through the FMUs",
        }
    }
}

impl fmt::Display for ScanModel {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.key())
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
        assert_eq!(serde_json::to_string(&PaperController::Mid).unwrap(), "1");
        assert_eq!(serde_json::to_string(&JitterMode::Off).unwrap(), "\"none\"");
        assert_eq!(serde_json::to_string(&JitterMode::Platform).unwrap(), "\"platform\"");
        assert_eq!(JitterMode::Off.to_string(), "none");
        assert_eq!(ScanModel::HsmCamera.to_string(), "hsm-camera");
        assert_eq!(PaperController::Mid.paper().rms, 1.4 * URAD);
        for m in [ScanModel::Hsm, ScanModel::HsmCamera, ScanModel::Exact] {
            assert_eq!(m.key().parse::<ScanModel>(), Ok(m));
        }
        for j in [JitterMode::Platform, JitterMode::Frozen, JitterMode::Off] {
            assert_eq!(j.key().parse::<JitterMode>(), Ok(j));
        }
        assert_eq!("mid".parse::<PaperController>(), Ok(PaperController::Mid));
        assert!("high".parse::<PaperController>().unwrap_err().contains("'low'"));
        assert!("hsm2".parse::<ScanModel>().unwrap_err().contains("'hsm-camera'"));
    }

    #[test]
    fn the_design_is_the_papers() {
        assert_eq!(sigma_uc(), 14.5 * URAD);
        assert_eq!(confidence(), 3.44);
    }
}
