"""The lisa-acq importer and system reader on files this project did not make: an FMU compiled
here from plain C against the standard headers, broken system descriptions and hostile
archives. Every problem must be refused with a message naming it."""

import csv
import shutil
import subprocess
import zipfile

import pytest
from fmpy import simulate_fmu

from conftest import LISA_ACQ, foreign_fmu



@pytest.fixture(scope="module")
def integrator(tmp_path_factory):
    return foreign_fmu(tmp_path_factory.mktemp("integrator"), "Integrator", "integrator.c", "modelDescription.xml")


def lisa_acq(*args):
    return subprocess.run([LISA_ACQ, *args], capture_output=True, text=True)


def last_row(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows[-1]


def test_a_foreign_fmu_simulates_in_lisa_acq_and_agrees_with_fmpy(integrator, tmp_path):
    trace = tmp_path / "t.csv"
    run = lisa_acq("simulate", str(integrator), "--set", "Integrator.u=3", "--trace", str(trace))
    assert run.returncode == 0, run.stderr
    row = last_row(trace)
    assert float(row["time"]) == pytest.approx(1.0)
    assert float(row["Integrator.x"]) == pytest.approx(6.0, rel=1e-12)
    assert float(row["Integrator.steps"]) == 10
    theirs = simulate_fmu(str(integrator), start_values={"u": 3.0}, output=["x"])
    assert theirs["x"][-1] == pytest.approx(float(row["Integrator.x"]), rel=1e-12)


SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" name="two" version="1.0">
  <ssd:System name="two">
    <ssd:Elements>
      <ssd:Component name="a" source="{source}">
        <ssd:Connectors><ssd:Connector name="{out}" kind="output"><ssc:{out_type}/></ssd:Connector></ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="b" source="{source}">
        <ssd:Connectors><ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector></ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>{connections}</ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1"/>
</ssd:SystemStructureDescription>
"""
LINK = '<ssd:Connection startElement="{src}" startConnector="{out}" endElement="{dst}" endConnector="u"/>'


def system(tmp_path, integrator, out="x", out_type="Real", src="a", dst="b", connect=True, source=None):
    """A bare .ssd beside resources/Integrator.fmu, which its components name relatively."""
    connections = LINK.format(src=src, out=out, dst=dst) if connect else ""
    (tmp_path / "resources").mkdir(exist_ok=True)
    shutil.copy(integrator, tmp_path / "resources" / "Integrator.fmu")
    path = tmp_path / "two.ssd"
    source = source or "resources/Integrator.fmu"
    path.write_text(SSD.format(source=source, out=out, out_type=out_type, connections=connections))
    return path


def test_a_chain_of_foreign_fmus_runs(integrator, tmp_path):
    trace = tmp_path / "t.csv"
    run = lisa_acq("simulate", str(system(tmp_path, integrator)), "--step", "0.1", "--trace", str(trace))
    assert run.returncode == 0, run.stderr
    row = last_row(trace)
    # a integrates u = 1 with k = 2; b integrates a's x (Jacobi: one step behind).
    assert float(row["a.x"]) == pytest.approx(2.0)
    assert float(row["b.x"]) == pytest.approx(2 * sum(2 * 0.1 * k for k in range(10)) * 0.1)


@pytest.mark.parametrize(
    "change, message",
    [
        (dict(out="y"), "Integrator has no variable 'y'"),
        (dict(out="x", out_type="Integer"), "connector a.x is declared Integer, but the FMU's variable is Real"),
        (dict(out="steps", out_type="Integer"), "type mismatch, Integer to Real"),
        (dict(dst="c"), "no component 'c'"),
        (dict(source="resources/Missing.fmu"), "FMU 'resources/Missing.fmu' is not in the system"),
    ],
)
def test_broken_systems_are_refused_with_the_reason(integrator, tmp_path, change, message):
    run = lisa_acq("simulate", str(system(tmp_path, integrator, **change)), "--step", "0.1", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode != 0
    assert message in run.stderr, run.stderr


def test_an_unconnected_input_keeps_its_start_value_and_is_said(integrator, tmp_path):
    """SSP 1.0 does not require an input connector to be connected."""
    trace = tmp_path / "t.csv"
    run = lisa_acq("simulate", str(system(tmp_path, integrator, connect=False)), "--step", "0.1", "--trace", str(trace))
    assert run.returncode == 0, run.stderr
    assert "input connectors without a connection keep their start values: b.u" in run.stderr, run.stderr
    row = last_row(trace)
    assert float(row["a.x"]) == pytest.approx(2.0) and float(row["b.x"]) == pytest.approx(float(row["a.x"]))


def test_values_for_outputs_and_unknown_variables_are_refused(integrator, tmp_path):
    run = lisa_acq("simulate", str(integrator), "--set", "Integrator.x=1", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode != 0 and "a Output variable cannot be given a value" in run.stderr, run.stderr
    run = lisa_acq("simulate", str(integrator), "--set", "Integrator.k=abc", "--trace", str(tmp_path / "t.csv"))
    assert run.returncode != 0 and "'abc' is not a Real" in run.stderr, run.stderr


def rebuilt(integrator, tmp_path, replace=None, add=None, drop=None):
    out = tmp_path / "bad.fmu"
    with zipfile.ZipFile(integrator) as src, zipfile.ZipFile(out, "w") as dst:
        for item in src.infolist():
            if item.filename == drop:
                continue
            data = src.read(item)
            if replace and item.filename in replace:
                data = replace[item.filename](data)
            dst.writestr(item, data)
        for name, data in (add or {}).items():
            dst.writestr(name, data)
    return out


@pytest.mark.parametrize(
    "kind, message",
    [
        ("escape", "would land outside the unpack directory"),
        ("no binary", "no binaries/linux64/Integrator.so"),
        ("bad xml", "modelDescription.xml"),
        ("inconsistent", "variable names must be unique (FMI 2.0 section 2.2.7): 1 case: 'k'"),
    ],
)
def test_hostile_or_broken_fmus_are_refused_before_loading(integrator, tmp_path, kind, message):
    md = "modelDescription.xml"
    fmu = {
        "escape": lambda: rebuilt(integrator, tmp_path, add={"../../escaped.txt": b"x"}),
        "no binary": lambda: rebuilt(integrator, tmp_path, drop="binaries/linux64/Integrator.so"),
        "bad xml": lambda: rebuilt(integrator, tmp_path, replace={md: lambda d: d[: len(d) // 2]}),
        "inconsistent": lambda: rebuilt(integrator, tmp_path, replace={md: lambda d: d.replace(b'name="u"', b'name="k"')}),
    }[kind]()
    run = lisa_acq("simulate", str(fmu), "--trace", str(tmp_path / "t.csv"))
    assert run.returncode != 0
    assert message in run.stderr, run.stderr
    assert not (tmp_path.parent / "escaped.txt").exists()


def test_gauss_seidel_passes_fresh_outputs_downstream(integrator, tmp_path):
    trace = tmp_path / "t.csv"
    run = lisa_acq("simulate", str(system(tmp_path, integrator)), "--step", "0.1", "--algorithm", "gauss-seidel",
                   "--trace", str(trace))
    assert run.returncode == 0, run.stderr
    # b steps after a and sees a's x at the end of each step: no lag.
    assert float(last_row(trace)["b.x"]) == pytest.approx(2 * sum(2 * 0.1 * k for k in range(1, 11)) * 0.1)


def test_parameters_from_an_ssv_file(integrator, tmp_path):
    (tmp_path / "a.ssv").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="a">'
        '<ssv:Parameters><ssv:Parameter name="k"><ssv:Real value="5"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>'
    )
    path = system(tmp_path, integrator)
    text = path.read_text().replace(
        "</ssd:Connectors>",
        '</ssd:Connectors><ssd:ParameterBindings><ssd:ParameterBinding source="a.ssv"/></ssd:ParameterBindings>',
        1,
    )
    path.write_text(text)
    trace = tmp_path / "t.csv"
    run = lisa_acq("simulate", str(path), "--step", "0.1", "--trace", str(trace))
    assert run.returncode == 0, run.stderr
    assert float(last_row(trace)["a.x"]) == pytest.approx(5.0)
