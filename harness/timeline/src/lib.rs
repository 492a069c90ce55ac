//! The timeline of an arm's two-way acquisition, watched in a running system: SC i's mirror
//! scans until SC j's camera is hit, SC j re-points at SC i, SC i's camera detects the return
//! beam and SC i re-points; the link is established once SC j's camera locks onto the beam SC i
//! sent after re-pointing, one light time later (paper, Sec. 2 and Fig. 1). The components are
//! found by their names ([`naming`]), so a study running a system and a container exposing an
//! arm's phases to its host read the same timeline from the same outputs.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod naming;

use master::{Observed, Result, System, Value, Variable};
use naming::{camera, mirror, parse_mirror, variable};
use serde::{Deserialize, Serialize};

/// Event times of one arm's acquisition [s]; `None` until the event.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Timeline {
    /// The receiver's camera detects the scanning beam.
    pub receiver_hit: Option<f64>,
    /// The receiver's mirror points at the scanner, T_rd after its detection.
    pub receiver_pointed: Option<f64>,
    /// The scanner's camera detects the receiver's beam.
    pub scanner_detects: Option<f64>,
    /// The scanner's mirror points at the receiver.
    pub scanner_pointed: Option<f64>,
    /// The receiver sees the beam the scanner sent after re-pointing, and locks: the link.
    pub established: Option<f64>,
}

/// One event of a [`Timeline`], in the order an acquisition passes them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    /// [`Timeline::receiver_hit`].
    ReceiverHit,
    /// [`Timeline::receiver_pointed`].
    ReceiverPointed,
    /// [`Timeline::scanner_detects`].
    ScannerDetects,
    /// [`Timeline::scanner_pointed`].
    ScannerPointed,
    /// [`Timeline::established`].
    Established,
}

impl Phase {
    /// Every phase, in the order of the acquisition.
    pub const ALL: [Phase; 5] =
        [Phase::ReceiverHit, Phase::ReceiverPointed, Phase::ScannerDetects, Phase::ScannerPointed, Phase::Established];

    /// Its name, the [`Timeline`] field's (as `lisa-acq run --summary` writes it).
    pub fn name(self) -> &'static str {
        match self {
            Phase::ReceiverHit => "receiver_hit",
            Phase::ReceiverPointed => "receiver_pointed",
            Phase::ScannerDetects => "scanner_detects",
            Phase::ScannerPointed => "scanner_pointed",
            Phase::Established => "established",
        }
    }

    /// What happens at it, as `lisa-acq run` prints it.
    pub fn said(self) -> &'static str {
        match self {
            Phase::ReceiverHit => "receiver hit by the scan",
            Phase::ReceiverPointed => "receiver re-pointed",
            Phase::ScannerDetects => "scanner detects return beam",
            Phase::ScannerPointed => "scanner re-pointed",
            Phase::Established => "link established",
        }
    }
}

impl Timeline {
    /// The time of `phase`, if it has happened.
    pub fn at(&self, phase: Phase) -> Option<f64> {
        match phase {
            Phase::ReceiverHit => self.receiver_hit,
            Phase::ReceiverPointed => self.receiver_pointed,
            Phase::ScannerDetects => self.scanner_detects,
            Phase::ScannerPointed => self.scanner_pointed,
            Phase::Established => self.established,
        }
    }

    /// The link state: 0 while searching, else the number (1 to 5) of the furthest phase of
    /// [`Phase::ALL`] that has happened. Phases may pass out of order (a scanner lying in the
    /// waiter's beam at its nominal pointing sees it before being found), so this is the
    /// furthest, not the count.
    pub fn link_state(&self) -> i32 {
        Phase::ALL.iter().rposition(|&p| self.at(p).is_some()).map_or(0, |k| k as i32 + 1)
    }

    /// Reads an arm's event outputs at the current point of a run and records each event the
    /// first time it is seen. The link counts as established at the first point, one light
    /// time [s] or more after the scanner re-pointed, at which the receiver's camera is locked.
    pub fn observe(&mut self, w: &Watch, m: &mut Observed, light_time: f64) -> Result<()> {
        // Each output is read only while its event is still to come: a container follows its
        // arms at every inner step, and every read is a call into an FMU.
        let first = |at: &mut Option<f64>, time: &Variable, m: &mut Observed| -> Result<()> {
            if at.is_none() {
                let t = m.real(time)?;
                *at = (t >= 0.0).then_some(t);
            }
            Ok(())
        };
        if self.receiver_hit.is_none() && m.boolean(&w.receiver_camera_detected)? {
            first(&mut self.receiver_hit, &w.receiver_camera_time, m)?;
        }
        first(&mut self.receiver_pointed, &w.receiver_mirror_pointed_time, m)?;
        first(&mut self.scanner_detects, &w.scanner_camera_time, m)?;
        first(&mut self.scanner_pointed, &w.scanner_mirror_pointed_time, m)?;
        let arrived = self.scanner_pointed.is_some_and(|p| m.time() >= p + light_time);
        if self.established.is_none() && arrived && m.boolean(&w.receiver_camera_locked)? {
            self.established = Some(m.time());
        }
        Ok(())
    }
}

/// The outputs an arm's timeline is read from: its receiver's camera and mirror (SC j's,
/// `c<j><i>`, `m<j><i>`) and its scanner's (`c<i><j>`, `m<i><j>`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Watch {
    /// `c<j><i>.detected`.
    pub receiver_camera_detected: Variable,
    /// `c<j><i>.detection_time`.
    pub receiver_camera_time: Variable,
    /// `c<j><i>.locked`.
    pub receiver_camera_locked: Variable,
    /// `m<j><i>.pointed_time`.
    pub receiver_mirror_pointed_time: Variable,
    /// `c<i><j>.detection_time`.
    pub scanner_camera_time: Variable,
    /// `m<i><j>.pointed_time`.
    pub scanner_mirror_pointed_time: Variable,
}

impl Watch {
    /// The outputs of the arm SC `scanner` to SC `waiter` in `system`; an error names the first
    /// one the system lacks.
    pub fn of(system: &System, scanner: u8, waiter: u8) -> Result<Watch> {
        let (i, j) = (scanner, waiter);
        let v = |component: String, name: &str| system.variable(&variable(&component, name));
        Ok(Watch {
            receiver_camera_detected: v(camera(j, i), "detected")?,
            receiver_camera_time: v(camera(j, i), "detection_time")?,
            receiver_camera_locked: v(camera(j, i), "locked")?,
            receiver_mirror_pointed_time: v(mirror(j, i), "pointed_time")?,
            scanner_camera_time: v(camera(i, j), "detection_time")?,
            scanner_mirror_pointed_time: v(mirror(i, j), "pointed_time")?,
        })
    }

    /// The same outputs, each taken through `f` (where another system stands for this one).
    pub fn map<E>(
        &self,
        mut f: impl FnMut(&Variable) -> std::result::Result<Variable, E>,
    ) -> std::result::Result<Watch, E> {
        Ok(Watch {
            receiver_camera_detected: f(&self.receiver_camera_detected)?,
            receiver_camera_time: f(&self.receiver_camera_time)?,
            receiver_camera_locked: f(&self.receiver_camera_locked)?,
            receiver_mirror_pointed_time: f(&self.receiver_mirror_pointed_time)?,
            scanner_camera_time: f(&self.scanner_camera_time)?,
            scanner_mirror_pointed_time: f(&self.scanner_mirror_pointed_time)?,
        })
    }
}

/// The arms of `system`, (scanner i, waiter j) for every scanning mirror `m<i><j>` (role 0), in
/// the system's order of components.
pub fn scanners(system: &System) -> Result<Vec<(u8, u8)>> {
    let mut arms = Vec::new();
    for c in &system.components {
        let Some((i, j)) = parse_mirror(&c.name) else { continue };
        if system.parameter(&variable(&c.name, "role"))? == Some(Value::Integer(0)) {
            arms.push((i, j));
        }
    }
    Ok(arms)
}

/// The light time of the beam a FarFieldLink `link` carries [s] (its distance over the speed of
/// light) as `system` is now configured: `l<i><j>` for SC i's beam to SC j, or where the link
/// is a container's, that container's name for it.
pub fn light_time(system: &System, link: &str) -> Result<f64> {
    let path = variable(link, "distance");
    match system.parameter(&path)? {
        Some(Value::Real(d)) => Ok(d / units::SPEED_OF_LIGHT),
        _ => Err(master::Error::Setting(format!("{path} has no Real value"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_phases_are_named_as_the_timeline_fields() {
        let t = Timeline {
            receiver_hit: Some(1.0),
            receiver_pointed: Some(2.0),
            scanner_detects: Some(3.0),
            scanner_pointed: Some(4.0),
            established: Some(5.0),
        };
        let json = serde_json::to_value(t).unwrap();
        for (k, p) in Phase::ALL.into_iter().enumerate() {
            assert_eq!(json[p.name()], serde_json::json!(k as f64 + 1.0), "{}", p.name());
            assert_eq!(t.at(p), Some(k as f64 + 1.0));
        }
        assert_eq!(json.as_object().unwrap().len(), Phase::ALL.len());
    }

    #[test]
    fn the_link_state_is_the_furthest_phase_reached() {
        let mut t = Timeline::default();
        assert_eq!(t.link_state(), 0);
        t.receiver_hit = Some(10.0);
        assert_eq!(t.link_state(), 1);
        // The scanner saw the waiter before the waiter re-pointed.
        t.scanner_detects = Some(11.0);
        assert_eq!(t.link_state(), 3);
        t.receiver_pointed = Some(12.0);
        t.scanner_pointed = Some(13.0);
        t.established = Some(14.0);
        assert_eq!(t.link_state(), 5);
    }
}
