//! The paper's LISA design of the scan, what every study starts from: the pointing uncertainty
//! sigma_uc and the scan region's confidence factor F as the IfpMirror FMU carries them (its
//! model description is the one source of its defaults), and the design rule for the track
//! width.

pub use acquisition::analytic::{design_track_width, DESIGN_PAIRS, DESIGN_P_FAIL};
use fmu_variables::ifp_mirror::Variables;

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
    fn the_design_is_the_papers() {
        assert_eq!(sigma_uc(), 14.5 * URAD);
        assert_eq!(confidence(), 3.44);
    }
}
