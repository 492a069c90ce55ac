//! The SSP 1.0 system structure descriptions of `systems/`: one arm, the three-arm
//! constellation and the single scan of the failure-probability campaigns, wired by the rules of
//! an IFP acquisition with the names of [`crate::naming`]. `lisa-acq systems` writes them; a test
//! checks the committed files are what this module writes, so edit this, not the files.

use crate::URAD;
use crate::naming::{attitude, camera, link, mirror};

/// The files of `systems/` and their text.
pub fn all() -> [(&'static str, String); 5] {
    const ARM: &str = "One arm: SC1 scans, SC2 waits.";
    const CONSTELLATION: &str =
        "Three arms acquired in parallel: each spacecraft scans on one transceiver and waits on the other.";
    const OPEN: &str = " Open: no AttitudeControl; each spacecraft's attitude a<i>.att_x, a<i>.att_y is an input \
                        of the system, for a host that simulates its own platform.";
    [
        ("arm.ssd", two_way("arm", ARM, &[1, 2], &[(1, 2)], false)),
        ("constellation.ssd", two_way("constellation", CONSTELLATION, &[1, 2, 3], &[(1, 2), (2, 3), (3, 1)], false)),
        ("single_scan.ssd", single_scan()),
        ("arm_open.ssd", two_way("arm_open", &format!("{ARM}{OPEN}"), &[1, 2], &[(1, 2)], true)),
        (
            "constellation_open.ssd",
            two_way(
                "constellation_open",
                &format!("{CONSTELLATION}{OPEN}"),
                &[1, 2, 3],
                &[(1, 2), (2, 3), (3, 1)],
                true,
            ),
        ),
    ]
}

/// The communication step the systems declare [s]: half the camera's 5 ms window.
pub const STEP: f64 = 0.0025;
/// Their stop time [s].
pub const STOP: f64 = 300.0;
/// The one name every component's parameter set carries. SSP 1.0 applies every
/// ParameterBinding of a component whatever its name (lisa-acq, libcosim); Ecos applies only the
/// sets whose name is given to its init, so one shared name lets it apply them all:
/// `sim.init(parameter_set="initialValues")`.
pub const PARAMETER_SET: &str = "initialValues";

/// True direction of SC j seen from SC i relative to SC i's nominal pointing [rad]: one draw
/// per direction inside the 3-sigma scan region (`lisa-acq run --seed` draws new ones).
pub fn direction(i: u8, j: u8) -> [f64; 2] {
    let urad = match (i, j) {
        (1, 2) => [12.0, -7.5],
        (2, 1) => [-9.0, 4.0],
        (2, 3) => [-17.5, 21.0],
        (3, 2) => [6.5, 11.0],
        (3, 1) => [3.0, 28.0],
        (1, 3) => [-14.0, -2.5],
        _ => [0.0, 0.0],
    };
    [urad[0] * URAD, urad[1] * URAD]
}

enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

struct Component {
    name: String,
    fmu: &'static str,
    /// (name, kind, type)
    connectors: Vec<(String, &'static str, &'static str)>,
    parameters: Vec<(&'static str, Value)>,
}

fn connectors(list: &[(&str, &'static str, &'static str)]) -> Vec<(String, &'static str, &'static str)> {
    list.iter().map(|&(n, k, t)| (n.to_string(), k, t)).collect()
}

impl Component {
    fn render(&self) -> String {
        let mut s = format!(
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}.fmu\">\n        <ssd:Connectors>\n",
            self.name, self.fmu
        );
        for (name, kind, ty) in &self.connectors {
            s += &format!("          <ssd:Connector name=\"{name}\" kind=\"{kind}\"><ssc:{ty}/></ssd:Connector>\n");
        }
        s += "        </ssd:Connectors>\n";
        if !self.parameters.is_empty() {
            s += &format!(
                "        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n              \
                 <ssv:ParameterSet version=\"1.0\" name=\"{PARAMETER_SET}\">\n                <ssv:Parameters>\n"
            );
            for (name, value) in &self.parameters {
                let (ty, text) = match value {
                    Value::Real(x) => ("Real", format!("{x:?}")),
                    Value::Integer(i) => ("Integer", i.to_string()),
                    Value::Boolean(b) => ("Boolean", b.to_string()),
                };
                s += &format!(
                    "                  <ssv:Parameter name=\"{name}\"><ssv:{ty} value=\"{text}\"/></ssv:Parameter>\n"
                );
            }
            s += "                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          \
                  </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n";
        }
        s + "      </ssd:Component>"
    }
}

/// Every spacecraft of `spacecraft` gets an AttitudeControl, and each of the `arms` (scanner,
/// waiter) a transceiver on both spacecraft, each seeing the other's beam through a link. An
/// `open` system has no AttitudeControl: the system's own inputs `a<i>.att_x`, `a<i>.att_y`
/// (the names of the closed system's attitudes) set spacecraft i's mirrors.
fn two_way(name: &str, description: &str, spacecraft: &[u8], arms: &[(u8, u8)], open: bool) -> String {
    let transceivers: Vec<(u8, u8)> = arms.iter().flat_map(|&(s, w)| [(s, w), (w, s)]).collect();
    let mut parts = Vec::new();
    let mut wires: Vec<(String, String, String, String)> = Vec::new();
    let mut connect = |a: &str, x: &str, b: &str, y: &str| wires.push((a.into(), x.into(), b.into(), y.into()));
    let mut inputs = Vec::new();
    for &i in spacecraft {
        if open {
            inputs.extend(["x", "y"].map(|axis| format!("{}.att_{axis}", attitude(i))));
            continue;
        }
        parts.push(Component {
            name: attitude(i),
            fmu: "AttitudeControl",
            connectors: connectors(&[("att_x", "output", "Real"), ("att_y", "output", "Real")]),
            parameters: vec![("seed", Value::Integer(100 + i64::from(i)))],
        });
    }
    for &(i, j) in &transceivers {
        let role = if arms.contains(&(i, j)) { 0 } else { 1 };
        parts.push(Component {
            name: mirror(i, j),
            fmu: "IfpMirror",
            connectors: connectors(&[
                ("att_x", "input", "Real"),
                ("att_y", "input", "Real"),
                ("detected", "input", "Boolean"),
                ("target_x", "input", "Real"),
                ("target_y", "input", "Real"),
                ("target_time", "input", "Real"),
                ("detection_time", "input", "Real"),
                ("point_x", "output", "Real"),
                ("point_y", "output", "Real"),
                ("point_time", "output", "Real"),
                ("pointed", "output", "Boolean"),
                ("scanning", "output", "Boolean"),
            ]),
            parameters: vec![
                ("role", Value::Integer(role)),
                ("seed", Value::Integer(10 * i64::from(i) + i64::from(j))),
            ],
        });
        parts.push(Component {
            name: camera(i, j),
            fmu: "AcquisitionCamera",
            connectors: connectors(&[
                ("sensor_power", "input", "Real"),
                ("spot_x", "input", "Real"),
                ("spot_y", "input", "Real"),
                ("spot_time", "input", "Real"),
                ("detected", "output", "Boolean"),
                ("centroid_x", "output", "Real"),
                ("centroid_y", "output", "Real"),
                ("centroid_time", "output", "Real"),
                ("detection_time", "output", "Real"),
                ("locked", "output", "Boolean"),
            ]),
            parameters: vec![("seed", Value::Integer(200 + 10 * i64::from(i) + i64::from(j)))],
        });
        let (rx, tx) = (direction(i, j), direction(j, i));
        parts.push(Component {
            name: link(i, j),
            fmu: "FarFieldLink",
            connectors: connectors(&[
                ("tx_point_x", "input", "Real"),
                ("tx_point_y", "input", "Real"),
                ("tx_point_time", "input", "Real"),
                ("rx_point_x", "input", "Real"),
                ("rx_point_y", "input", "Real"),
                ("rx_point_time", "input", "Real"),
                ("sensor_power", "output", "Real"),
                ("spot_x", "output", "Real"),
                ("spot_y", "output", "Real"),
                ("spot_time", "output", "Real"),
            ]),
            parameters: vec![
                ("rx_dir_x", Value::Real(rx[0])),
                ("rx_dir_y", Value::Real(rx[1])),
                ("tx_dir_x", Value::Real(tx[0])),
                ("tx_dir_y", Value::Real(tx[1])),
            ],
        });
        let (a, m, m_back, c, c_back, l) =
            (attitude(i), mirror(i, j), mirror(j, i), camera(i, j), camera(j, i), link(i, j));
        for axis in ["x", "y"] {
            // The system's own input has no element: its name is the attitude's whole path.
            match open {
                false => connect(&a, &format!("att_{axis}"), &m, &format!("att_{axis}")),
                true => connect("", &format!("{a}.att_{axis}"), &m, &format!("att_{axis}")),
            }
            connect(&m, &format!("point_{axis}"), &l, &format!("tx_point_{axis}"));
            connect(&m_back, &format!("point_{axis}"), &l, &format!("rx_point_{axis}"));
            connect(&l, &format!("spot_{axis}"), &c_back, &format!("spot_{axis}"));
            connect(&c, &format!("centroid_{axis}"), &m, &format!("target_{axis}"));
        }
        connect(&l, "sensor_power", &c_back, "sensor_power");
        connect(&c, "detected", &m, "detected");
        // Each measurement carries the time of the line of sight it was made against, and the
        // detection its time, so the re-pointing does not depend on the step or stepping order.
        connect(&m, "point_time", &l, "tx_point_time");
        connect(&m_back, "point_time", &l, "rx_point_time");
        connect(&l, "spot_time", &c_back, "spot_time");
        connect(&c, "centroid_time", &m, "target_time");
        connect(&c, "detection_time", &m, "detection_time");
    }
    finish(name, description, &inputs, &parts, &wires)
}

/// The single-scan system: SC1 scans toward SC2's camera.
pub struct SingleScan {
    /// SC1's AttitudeControl.
    pub attitude: String,
    /// SC1's scanning IfpMirror.
    pub mirror: String,
    /// The FarFieldLink of SC1's beam to SC2.
    pub link: String,
    /// SC2's AcquisitionCamera, facing SC1.
    pub camera: String,
}

impl SingleScan {
    /// Its components' names.
    pub fn names() -> SingleScan {
        SingleScan { attitude: attitude(1), mirror: mirror(1, 2), link: link(1, 2), camera: camera(2, 1) }
    }
}

/// One scan of SC1 toward SC2's camera, for failure-probability campaigns: no return leg, and
/// open loop, so no light time to step through.
fn single_scan() -> String {
    let rx = direction(1, 2);
    let n = SingleScan::names();
    let parts = [
        Component {
            name: n.attitude.clone(),
            fmu: "AttitudeControl",
            connectors: connectors(&[("att_x", "output", "Real"), ("att_y", "output", "Real")]),
            parameters: vec![("seed", Value::Integer(101))],
        },
        Component {
            name: n.mirror.clone(),
            fmu: "IfpMirror",
            connectors: connectors(&[
                ("att_x", "input", "Real"),
                ("att_y", "input", "Real"),
                ("point_x", "output", "Real"),
                ("point_y", "output", "Real"),
            ]),
            parameters: vec![("role", Value::Integer(0)), ("max_scans", Value::Integer(1))],
        },
        Component {
            name: n.link.clone(),
            fmu: "FarFieldLink",
            connectors: connectors(&[
                ("tx_point_x", "input", "Real"),
                ("tx_point_y", "input", "Real"),
                ("sensor_power", "output", "Real"),
                ("spot_x", "output", "Real"),
                ("spot_y", "output", "Real"),
            ]),
            parameters: vec![
                ("rx_dir_x", Value::Real(rx[0])),
                ("rx_dir_y", Value::Real(rx[1])),
                ("propagation_delay", Value::Boolean(false)),
            ],
        },
        Component {
            name: n.camera.clone(),
            fmu: "AcquisitionCamera",
            connectors: connectors(&[
                ("sensor_power", "input", "Real"),
                ("spot_x", "input", "Real"),
                ("spot_y", "input", "Real"),
                ("detected", "output", "Boolean"),
            ]),
            parameters: vec![("seed", Value::Integer(221))],
        },
    ];
    let SingleScan { attitude: a, mirror: m, link: l, camera: c } = n;
    let mut wires = Vec::new();
    for axis in ["x", "y"] {
        wires.push((a.clone(), format!("att_{axis}"), m.clone(), format!("att_{axis}")));
        wires.push((m.clone(), format!("point_{axis}"), l.clone(), format!("tx_point_{axis}")));
        wires.push((l.clone(), format!("spot_{axis}"), c.clone(), format!("spot_{axis}")));
    }
    wires.push((l, "sensor_power".into(), c, "sensor_power".into()));
    finish(
        "single_scan",
        "One scan of SC1 toward SC2's camera, for failure-probability campaigns.",
        &[],
        &parts,
        &wires,
    )
}

/// The system `name` of `parts` and `wires` (a wire from "" starts at the system's own input of
/// that name), with the system's Real inputs `inputs`.
fn finish(
    name: &str,
    description: &str,
    inputs: &[String],
    parts: &[Component],
    wires: &[(String, String, String, String)],
) -> String {
    let mut s = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription\n    \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"\n    \
         xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\"\n    \
         xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"\n    \
         xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\"\n    \
         name=\"{name}\" version=\"1.0\">\n  <!-- Generated by lisa-acq systems. {description} -->\n  \
         <ssd:System name=\"{name}\">\n"
    );
    if !inputs.is_empty() {
        s += "    <ssd:Connectors>\n";
        for input in inputs {
            s += &format!("      <ssd:Connector name=\"{input}\" kind=\"input\"><ssc:Real/></ssd:Connector>\n");
        }
        s += "    </ssd:Connectors>\n";
    }
    s += "    <ssd:Elements>\n";
    s += &parts.iter().map(Component::render).collect::<Vec<_>>().join("\n");
    s += "\n    </ssd:Elements>\n    <ssd:Connections>\n";
    s += &wires
        .iter()
        .map(|(a, x, b, y)| {
            let start = if a.is_empty() { String::new() } else { format!("startElement=\"{a}\" ") };
            format!("      <ssd:Connection {start}startConnector=\"{x}\" endElement=\"{b}\" endConnector=\"{y}\"/>")
        })
        .collect::<Vec<_>>()
        .join("\n");
    s += "\n    </ssd:Connections>\n  </ssd:System>\n";
    s += &format!(
        "  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"{STOP:?}\">\n    <ssd:Annotations>\n      \
         <ssc:Annotation type=\"com.opensimulationplatform\">\n        \
         <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize=\"{STEP:?}\"/></osp:Algorithm>\n      \
         </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n"
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_committed_systems_are_current() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../systems");
        for (file, text) in all() {
            let committed = std::fs::read_to_string(dir.join(file)).unwrap();
            assert!(committed == text, "systems/{file} is stale: run `lisa-acq systems --out systems`");
        }
    }
}
