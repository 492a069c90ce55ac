"""What other tools export, through tests/foreign/aliases.c: value-reference aliases of every base
type, names with array brackets, ModelStructure with outputs missing and an empty InitialUnknowns;
systems written as libcosim's demo is (OSP step annotation, inline ssv: parameter bindings, a
second .ssd in the archive, an annotation nobody here reads); an FMI 1.0 description. lisa-acq
runs what fmpy (validate=False) and libcosim run, with the same numbers, warns once per FMU about
what it does not act on, and refuses under --strict, naming the rule and its section."""

import csv
import os
import re
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import FMU_DIR, FOREIGN, LISA_ACQ, ROOT, foreign_fmu

STEP = 0.125  # binary, so that time sums are exact in every master
SETS = {"u[1]": 2.0, "k": 0.75, "tag": "k"}


def lisa_acq(*args, env=None):
    return subprocess.run([LISA_ACQ, *args], capture_output=True, text=True, env=env)


def warnings_of(stderr):
    return [line for line in stderr.splitlines() if line.startswith("warning:")]


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def aliases(tmp_path_factory):
    return foreign_fmu(tmp_path_factory.mktemp("aliases"), "Aliases", "aliases.c", "aliases.xml")


def with_many_aliases(tmp_path, count):
    """aliases.xml with `count` more local names of x, and every output in Outputs: only the
    empty InitialUnknowns is left to warn about."""
    text = (FOREIGN / "aliases.xml").read_text()
    extra = "".join(f'<ScalarVariable name="bus.sig[{i}]" valueReference="1"><Real/></ScalarVariable>\n'
                    for i in range(1, count + 1))
    text = text.replace("  </ModelVariables>", extra + "  </ModelVariables>")
    outputs = "".join(f'<Unknown index="{i}"/>' for i in (3, 4, 5, 10, 11, 12, 13, 14, 15, 18, 19))
    text = re.sub(r"<Outputs>.*?</Outputs>", f"<Outputs>{outputs}</Outputs>", text, flags=re.S)
    path = tmp_path / "many.xml"
    path.write_text(text)
    return foreign_fmu(tmp_path, "Aliases", "aliases.c", path)


def test_aliases_of_every_type_run_as_in_fmpy(aliases, tmp_path):
    trace = tmp_path / "t.csv"
    sets = [f"--set=Aliases.{k}={v}" for k, v in SETS.items()]
    run = lisa_acq("simulate", str(aliases), "--trace", str(trace), *sets)
    assert run.returncode == 0, run.stderr
    ours = rows(trace)
    theirs = simulate_fmu(str(aliases), validate=False, fmi_type="CoSimulation", output_interval=STEP,
                          start_values=SETS)
    assert [float(r["time"]) for r in ours] == list(theirs["time"])
    # Every output name has its column, aliases included, and each equals fmpy's to the bit.
    for name in theirs.dtype.names[1:]:
        column = [r[f"Aliases.{name}"] for r in ours]
        expected = [repr(float(x)) if theirs.dtype[name].kind == "f" else str(int(x)) for x in theirs[name]]
        assert [repr(float(x)) for x in column] == [repr(float(x)) for x in expected], name
    assert ours[5]["Aliases.x"] == ours[5]["Aliases.y[1]"] != "0"
    assert ours[5]["Aliases.u_out"] == "2"
    assert ours[-1]["Aliases.label"] == ours[-1]["Aliases.label[1]"] == "k16"
    # One warning line for the FMU, naming both rules it breaks and their section.
    (line,) = warnings_of(run.stderr)
    assert "Aliases.fmu runs, although its modelDescription.xml breaks 2 rules of FMI 2.0" in line, line
    assert "ModelStructure/Outputs (section 2.2.8), 1 case: 'on' (index 14) is missing" in line, line
    assert "ModelStructure/InitialUnknowns (section 2.2.8), 6 cases, the first: 'u[1]' (index 1) is missing" in line


def test_strict_refuses_naming_the_rule_and_no_backtrace_unless_asked(aliases, tmp_path):
    env = dict(os.environ, RUST_BACKTRACE="1")
    run = lisa_acq("simulate", str(aliases), "--strict", "--trace", str(tmp_path / "t.csv"), env=env)
    assert run.returncode == 1, run.stderr
    assert "modelDescription.xml is refused" in run.stderr, run.stderr
    assert ("ModelStructure/InitialUnknowns must list exactly the outputs with initial approx or calculated"
            in run.stderr), run.stderr
    assert "(FMI 2.0 section 2.2.8): 6 cases, the first:" in run.stderr, run.stderr
    assert "backtrace" not in run.stderr.lower(), run.stderr
    assert not (tmp_path / "t.csv").exists()
    verbose = lisa_acq("-v", "simulate", str(aliases), "--strict", "--trace", str(tmp_path / "t.csv"))
    assert verbose.returncode == 1 and "backtrace" in verbose.stderr.lower(), verbose.stderr


def test_thousands_of_aliases_in_a_system_give_one_warning_line_per_fmu(tmp_path):
    fmu = with_many_aliases(tmp_path, 3000)
    ssp = tmp_path / "pair.ssp"
    write_ssp(ssp, fmu)
    trace = tmp_path / "t.csv"
    run = lisa_acq("simulate", str(ssp), "--trace", str(trace))
    assert run.returncode == 0, run.stderr
    (line,) = [w for w in warnings_of(run.stderr) if "Aliases.fmu" in w]
    assert "breaks 1 rule of FMI 2.0" in line and "ModelStructure/InitialUnknowns" in line, line
    assert len(line) < 600, line
    strict = lisa_acq("simulate", str(ssp), "--strict", "--trace", str(trace))
    assert strict.returncode == 1, strict.stderr
    assert "component 'a'" in strict.stderr and "ModelStructure/InitialUnknowns must list" in strict.stderr
    assert len(strict.stderr) < 2000, len(strict.stderr)


SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription name="pair" version="1.0"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations">
  <ssd:System name="pair">
    <ssd:Elements>
      <ssd:Component name="a" source="Aliases.fmu">
        <ssd:Connectors>
          <ssd:Connector name="y[1]" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="initialValues"><ssv:Parameters>
            <ssv:Parameter name="u[1]"><ssv:Real value="2"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
        <ssd:Annotations><ssc:Annotation type="com.example.layout"><x/></ssc:Annotation></ssd:Annotations>
      </ssd:Component>
      <ssd:Component name="b" source="Aliases.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u[1]" kind="input"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="initialValues"><ssv:Parameters>
            <ssv:Parameter name="k"><ssv:Real value="0.25"/></ssv:Parameter>
            <ssv:Parameter name="tag"><ssv:String value="b"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y[1]" endElement="b" endConnector="u[1]"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="2">
    <ssd:Annotations>
      <ssc:Annotation type="com.opensimulationplatform">
        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="0.125"/></osp:Algorithm>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"""


def write_ssp(path, fmu, ssd=SSD, second=True):
    """An .ssp as libcosim's demo is packed: the FMU beside SystemStructure.ssd, and a second
    description that is not the system."""
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("SystemStructure.ssd", ssd)
        if second:
            z.writestr("SystemStructure2.ssd", ssd.replace('name="pair"', 'name="other"'))
        z.write(fmu, "Aliases.fmu")


def test_a_system_written_as_libcosims_demo_runs_as_in_libcosim(aliases, tmp_path):
    ssp = tmp_path / "pair.ssp"
    write_ssp(ssp, aliases)
    trace = tmp_path / "t.csv"
    # No --step: the OSP annotation gives it, as libcosim reads it.
    run = lisa_acq("simulate", str(ssp), "--trace", str(trace))
    assert run.returncode == 0, run.stderr
    assert "in 16 steps of 0.125 s" in run.stdout, run.stdout
    warned = warnings_of(run.stderr)
    assert any("runs SystemStructure.ssd, the archive's system as SSP 1.0 names it; not run: SystemStructure2.ssd"
               in w for w in warned), warned
    assert any("annotations not understood, ignored: \"com.example.layout\" on component 'a'" in w
               for w in warned), warned
    # One warning line for the FMU, though two components use it.
    assert len([w for w in warned if "Aliases.fmu" in w]) == 1, warned
    ours = rows(trace)[1:]  # libcosim traces from the first step on
    theirs_path = tmp_path / "libcosim.csv"
    cosim = subprocess.run([sys.executable, str(ROOT / "tests" / "cosim_trace.py"), str(ssp), "16", str(theirs_path)],
                           capture_output=True, text=True, timeout=300)
    assert cosim.returncode == 0 and "LIBCOSIM" in cosim.stdout, cosim.stdout + cosim.stderr
    theirs = rows(theirs_path)
    assert len(theirs) == len(ours) == 16
    common = [c for c in theirs[0] if c in ours[0]]
    for name in ["b.x", "b.y[1]", "b.u_out", "b.n", "b.count[1]", "b.on", "b.flag[1]", "a.y[1]", "time"]:
        assert name in common, (name, list(theirs[0]))
    for name in common:
        a = np.array([float(r[name]) for r in ours])
        b = np.array([float(r[name]) for r in theirs])
        assert np.array_equal(a, b), (name, a, b)
    # The bindings took effect: b integrates a's ramp with its own gain, and keeps its tag.
    assert float(ours[-1]["b.x"]) > 0 and ours[-1]["b.label"] == "b16"


def description(tmp_path, old, new):
    path = tmp_path / "changed.xml"
    text = (FOREIGN / "aliases.xml").read_text()
    assert old in text
    path.write_text(text.replace(old, new))
    return foreign_fmu(tmp_path, "Aliases", "aliases.c", path)


LOCAL_ALIAS = '<ScalarVariable name="in.u[1]" valueReference="0"><Real/>'


def test_a_connection_into_two_names_of_one_input_is_refused(tmp_path):
    # An input aliased by a second input without a start value: against section 2.2.7 (an input
    # needs a start value), which FMI Library refuses and lisa-acq only warns about.
    fmu = description(tmp_path, LOCAL_ALIAS, '<ScalarVariable name="in.u[1]" valueReference="0" causality="input"><Real/>')
    ssd = SSD.replace(
        '<ssd:Connector name="u[1]" kind="input"><ssc:Real/></ssd:Connector>',
        '<ssd:Connector name="u[1]" kind="input"><ssc:Real/></ssd:Connector>'
        '<ssd:Connector name="in.u[1]" kind="input"><ssc:Real/></ssd:Connector>',
    ).replace(
        "</ssd:Connections>",
        '<ssd:Connection startElement="a" startConnector="y[1]" endElement="b" endConnector="in.u[1]"/>'
        "</ssd:Connections>",
    )
    ssp = tmp_path / "twice.ssp"
    write_ssp(ssp, fmu, ssd, second=False)
    run = lisa_acq("simulate", str(ssp), "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1, run.stderr
    assert "input b.in.u[1] is already set by connection a.y[1] -> b.u[1]" in run.stderr, run.stderr


def test_aliases_that_give_one_value_two_starts_are_refused(tmp_path):
    fmu = description(tmp_path, LOCAL_ALIAS,
                      '<ScalarVariable name="in.u[1]" valueReference="0" causality="input"><Real start="1"/>')
    run = lisa_acq("simulate", str(fmu), "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1, run.stderr
    assert ("aliases (one valueReference and base type) must not give different start values (FMI 2.0 section "
            "2.2.7): 1 case: Real value reference 0: 'u[1]' starts at 0, 'in.u[1]' at 1") in run.stderr, run.stderr


def test_a_connection_into_a_local_alias_is_refused(aliases, tmp_path):
    ssd = SSD.replace('name="u[1]" kind="input"', 'name="in.u[1]" kind="input"').replace(
        'endConnector="u[1]"', 'endConnector="in.u[1]"')
    ssp = tmp_path / "local.ssp"
    write_ssp(ssp, aliases, ssd, second=False)
    run = lisa_acq("simulate", str(ssp), "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1, run.stderr
    assert "connector b.in.u[1] is declared input, but the FMU's variable is Local" in run.stderr, run.stderr


def test_an_fmi1_fmu_is_named_as_such(tmp_path):
    fmu = tmp_path / "Old.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="1.0" modelName="Old" modelIdentifier="Old" guid="{old-1}"
    numberOfContinuousStates="0" numberOfEventIndicators="0">
  <ModelVariables><ScalarVariable name="y" valueReference="0" causality="output"><Real/></ScalarVariable></ModelVariables>
  <Implementation><CoSimulation_StandAlone><Capabilities/></CoSimulation_StandAlone></Implementation>
</fmiModelDescription>""")
    run = lisa_acq("simulate", str(fmu), "--step", "1", "--stop", "1", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 1, run.stderr
    assert 'fmiVersion="1.0": FMI 1.0 is not supported (this master imports FMI 2.0 Co-Simulation FMUs)' in run.stderr
    assert "readable" not in run.stderr, run.stderr


def test_python_simulate_warns_and_carries_the_warnings(aliases):
    import lisa_acq as la

    with pytest.warns(UserWarning, match="ModelStructure/InitialUnknowns"):
        out = la.simulate(aliases, frame=True)
    (line,) = out.attrs["lisa_acq"]["warnings"]
    assert "Aliases.fmu runs, although" in line, line
    assert list(out["Aliases.x"]) == list(out["Aliases.y[1]"])
    with pytest.raises(la.Error, match=r"section 2\.2\.8"):
        la.simulate(aliases, strict=True)


@pytest.mark.parametrize("path", ["arm.ssp", "constellation.ssp", "single_scan.ssp", "FarFieldLink.fmu",
                                  "AttitudeControl.fmu", "IfpMirror.fmu", "AcquisitionCamera.fmu"])
def test_our_own_fmus_and_systems_pass_strict_without_a_warning(path, tmp_path):
    run = lisa_acq("simulate", str(FMU_DIR / path), "--strict", "--stop", "0.2", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode == 0, run.stderr
    assert warnings_of(run.stderr) == [], run.stderr
