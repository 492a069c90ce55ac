"""The importer on what FMI 2.0 allows and our own FMUs never use, through tests/foreign/features.c:
String and Enumeration variables (traced, connected, set with --set), a resources/ file, a state
derivative in ModelStructure, no DefaultExperiment, canHandleVariableCommunicationStepSize false,
Dependencies with dependenciesKind, and a simulation the FMU itself ends (fmi2Discard, then
fmi2Terminated). lisa-acq must run it as fmpy does."""

import csv

import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import FOREIGN, foreign_fmu
from test_import import lisa_acq


@pytest.fixture(scope="module")
def features(tmp_path_factory):
    fmu = foreign_fmu(tmp_path_factory.mktemp("features"), "Features", "features.c", "features.xml",
                      resources={"offset.txt": "100\n"})
    assert validate_fmu(str(fmu)) == []
    return fmu


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_a_simulation_the_fmu_ends_stops_cleanly_where_fmpy_stops(features, tmp_path):
    trace = tmp_path / "t.csv"
    run = lisa_acq("simulate", str(features), "--step", "0.25", "--stop", "10", "--trace", str(trace),
                   "--set", "Features.stop_at=3.6", "--set", "Features.prefix=k")
    assert run.returncode == 0, run.stderr
    assert "component 'Features' asked to end the simulation" in run.stdout, run.stdout
    ours = rows(trace)
    theirs = simulate_fmu(str(features), stop_time=10, output_interval=0.25, fmi_type="CoSimulation",
                          start_values={"stop_at": 3.6, "prefix": "k"})
    assert [float(r["time"]) for r in ours] == list(theirs["time"])
    for name in ["counter", "mode_out"]:
        assert [int(r[f"Features.{name}"]) for r in ours] == list(theirs[name]), name
    # Strings are traced: the prefix set, the counter with the resources/ offset.
    assert ours[-1]["Features.label"] == "k103"


def test_an_asynchronous_step_is_refused_naming_fmi2pending(tmp_path):
    fmu = foreign_fmu(tmp_path, "Features", "features.c", "features.xml", resources={"offset.txt": "0\n"},
                      defines=["FEATURES_PENDING"])
    run = lisa_acq("simulate", str(fmu), "--step", "0.25", "--stop", "1", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1, run.stderr
    assert "answered fmi2DoStep from t = 0 with fmi2Pending" in run.stderr, run.stderr
    assert "panicked" not in run.stderr


def test_an_fmu_that_needs_an_execution_tool_is_refused_before_loading(tmp_path):
    xml = tmp_path / "needs_tool.xml"
    text = (FOREIGN / "features.xml").read_text()
    xml.write_text(text.replace('<CoSimulation modelIdentifier="Features"',
                                '<CoSimulation modelIdentifier="Features" needsExecutionTool="true"'))
    fmu = foreign_fmu(tmp_path, "Features", "features.c", xml, resources={"offset.txt": "0\n"})
    run = lisa_acq("simulate", str(fmu), "--step", "0.25", "--stop", "1", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1 and "needs an execution tool, which this master cannot provide" in run.stderr, run.stderr


def test_without_a_default_experiment_the_step_and_stop_must_be_given(features, tmp_path):
    run = lisa_acq("simulate", str(features), "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1 and "no step size" in run.stderr and "give one (--step" in run.stderr, run.stderr


SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" name="pair" version="1.0">
  <ssd:System name="pair">
    <ssd:Elements>
      <ssd:Component name="a" source="resources/Features.fmu">
        <ssd:Connectors>
          <ssd:Connector name="label" kind="output"><ssc:String/></ssd:Connector>
          <ssd:Connector name="mode_out" kind="output"><ssc:Enumeration name="Mode"/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="b" source="resources/Features.fmu">
        <ssd:Connectors>
          <ssd:Connector name="text_in" kind="input"><ssc:String/></ssd:Connector>
          <ssd:Connector name="mode" kind="input"><ssc:Enumeration name="Mode"/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="label" endElement="b" endConnector="text_in"/>
      <ssd:Connection startElement="a" startConnector="mode_out" endElement="b" endConnector="mode"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="2"/>
</ssd:SystemStructureDescription>
"""


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss-seidel"])
def test_strings_and_enumerations_pass_through_connections(features, tmp_path, algorithm):
    (tmp_path / "resources").mkdir()
    (tmp_path / "resources" / "Features.fmu").write_bytes(features.read_bytes())
    ssd = tmp_path / "pair.ssd"
    ssd.write_text(SSD)
    trace = tmp_path / "t.csv"
    run = lisa_acq("simulate", str(ssd), "--step", "0.5", "--trace", str(trace), "--algorithm", algorithm,
                   "--set", "a.prefix=A:", "--set", "a.mode=3")
    assert run.returncode == 0, run.stderr
    last = rows(trace)[-1]
    assert last["a.label"] == "A:102" and last["a.mode_out"] == "3"
    # b sees a's label and mode: at the step's start with Jacobi, at its end with Gauss-Seidel.
    seen = "A:101" if algorithm == "jacobi" else "A:102"
    assert last["b.label"] == f"n={seen}102" and last["b.mode_out"] == "3", last
