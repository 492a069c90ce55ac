//! How the components of an acquisition system are named, for spacecraft i and j (1 to 9):
//! `a<i>` is SC i's AttitudeControl, `m<i><j>` the IfpMirror of its transceiver facing SC j,
//! `c<i><j>` that transceiver's AcquisitionCamera and `l<i><j>` the FarFieldLink carrying SC i's
//! beam to SC j. The studies write their systems from these names, and the timeline, the studies
//! and the containers find the components by them, so they cannot disagree.

/// SC i's AttitudeControl.
pub fn attitude(i: u8) -> String {
    format!("a{i}")
}

/// The IfpMirror of SC i's transceiver facing SC j.
pub fn mirror(i: u8, j: u8) -> String {
    format!("m{i}{j}")
}

/// The AcquisitionCamera of SC i's transceiver facing SC j.
pub fn camera(i: u8, j: u8) -> String {
    format!("c{i}{j}")
}

/// The FarFieldLink carrying SC i's beam to SC j.
pub fn link(i: u8, j: u8) -> String {
    format!("l{i}{j}")
}

/// `component.variable`, as systems and `--set` address a variable.
pub fn variable(component: &str, variable: &str) -> String {
    format!("{component}.{variable}")
}

/// (i, j) of a mirror's name `m<i><j>`; `None` for any other name.
pub fn parse_mirror(name: &str) -> Option<(u8, u8)> {
    let digits = name.strip_prefix('m')?.as_bytes();
    match digits {
        [i @ b'1'..=b'9', j @ b'1'..=b'9'] => Some((i - b'0', j - b'0')),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_names_round_trip() {
        assert_eq!(parse_mirror(&mirror(2, 3)), Some((2, 3)));
        for other in ["m1", "m123", "a12", "mx2", "m02", "", "l12"] {
            assert_eq!(parse_mirror(other), None, "{other}");
        }
        assert_eq!(variable(&camera(2, 1), "detected"), "c21.detected");
    }
}
