"""The four models as FMI 3.0 Co-Simulation FMUs, as a third-party FMI 3.0 importer sees them:
fmpy's validation, the archive, descriptions that say what the FMI 2.0 ones say, the defaults
simulated, and the same numbers as the FMI 2.0 FMUs at the same step."""

import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import MODELS, ROOT, fmu_path


def _same(a, b):
    """Equal, numbers as numbers (fmpy keeps start, min and max as the text the file has)."""
    if isinstance(a, str) and isinstance(b, str) and a != b:
        try:
            return float(a) == float(b)
        except ValueError:
            return False
    return a == b


@pytest.fixture(params=MODELS)
def model(request):
    return request.param


def test_validate_fmu_reports_no_problem(model):
    assert validate_fmu(str(fmu_path(model, 3))) == []


def test_archive_holds_the_binary_where_fmi_3_puts_it_and_the_license(model):
    with zipfile.ZipFile(fmu_path(model, 3)) as z:
        names = set(z.namelist())
        assert {"modelDescription.xml", f"binaries/x86_64-linux/{model}.so", "documentation/index.html",
                "documentation/licenses/license.txt"} <= names, names
        assert not any(n.startswith("binaries/linux64/") for n in names)
        assert z.read("documentation/licenses/license.txt").decode() == (ROOT / "LICENSE").read_text()
        assert "FMI 3.0 Co-Simulation, instantiation token" in z.read("documentation/index.html").decode()
    with zipfile.ZipFile(fmu_path(model, 2)) as two, zipfile.ZipFile(fmu_path(model, 3)) as three:
        assert two.read(f"binaries/linux64/{model}.so") == three.read(f"binaries/x86_64-linux/{model}.so")


def test_both_descriptions_name_the_same_variables_with_the_same_meaning(model):
    two = read_model_description(str(fmu_path(model, 2)))
    three = read_model_description(str(fmu_path(model, 3)))
    assert (three.fmiVersion, three.instantiationToken) == ("3.0", two.guid)
    assert (three.author, three.copyright, three.license) == (two.author, two.copyright, two.license)
    types = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String",
             "Enumeration": "Enumeration"}
    fields = ("name", "valueReference", "description", "causality", "variability", "initial", "start", "min", "max",
              "unit", "displayUnit")
    by_name = {v.name: v for v in three.modelVariables}
    for v in two.modelVariables:
        w = by_name.pop(v.name)
        assert w.type == types[v.type], v.name
        for f in fields:
            assert _same(getattr(w, f), getattr(v, f)), (v.name, f, getattr(w, f), getattr(v, f))
    # FMI 3.0 declares the independent variable FMI 2.0 leaves implicit.
    assert [(v.name, v.causality, v.unit) for v in by_name.values()] == [("time", "independent", "s")]
    base = ("kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor", "offset")
    units = lambda md: {u.name: (u.baseUnit and [getattr(u.baseUnit, a) for a in base],
                                 [(d.name, d.factor, d.offset) for d in u.displayUnits]) for u in md.unitDefinitions}
    assert {k: u for k, u in units(three).items() if k != "s" or "s" in units(two)} == units(two)
    outputs = lambda md: sorted(u.variable.valueReference for u in md.outputs)
    assert outputs(three) == outputs(two)
    cs2, cs3 = two.coSimulation, three.coSimulation
    # fmpy reads FMI 3.0's canGetAndSetFMUState into the FMI 2.0 spelling.
    assert cs3.canGetAndSetFMUstate and cs3.canSerializeFMUstate and not cs3.hasEventMode
    assert cs3.maxOutputDerivativeOrder == cs2.maxOutputDerivativeOrder
    experiment = lambda md: [getattr(md.defaultExperiment, a) for a in ("startTime", "stopTime", "stepSize", "tolerance")]
    assert all(_same(a, b) for a, b in zip(experiment(three), experiment(two)))


def test_the_defaults_simulate(model):
    path = str(fmu_path(model, 3))
    md = read_model_description(path)
    result = simulate_fmu(path, fmi_type="CoSimulation")
    assert result["time"][0] == float(md.defaultExperiment.startTime)
    assert abs(result["time"][-1] - float(md.defaultExperiment.stopTime)) < 1e-9
    for v in md.modelVariables:
        if v.causality == "output" and v.type == "Float64":
            assert np.isfinite(result[v.name]).all(), v.name


def test_fmi_3_gives_the_fmi_2_numbers_bit_for_bit(model):
    md = read_model_description(str(fmu_path(model, 2)))
    step = float(md.defaultExperiment.stepSize)
    stop = min(float(md.defaultExperiment.stopTime), 200 * step)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    run = lambda version: simulate_fmu(str(fmu_path(model, version)), fmi_type="CoSimulation", stop_time=stop,
                                       step_size=step, output_interval=step, output=outputs)
    two, three = run(2), run(3)
    assert len(two) == len(three) > 100
    np.testing.assert_array_equal(two["time"], three["time"])
    for name in outputs:
        np.testing.assert_array_equal(two[name], three[name], err_msg=name)


@pytest.mark.parametrize("system", ["arm", "constellation", "single_scan"])
def test_the_fmi_3_systems_hold_the_fmi_3_fmus(system, tmp_path):
    with zipfile.ZipFile(ROOT / "target" / "fmu3" / f"{system}.ssp") as ssp:
        two = zipfile.ZipFile(ROOT / "target" / "fmu" / f"{system}.ssp")
        assert ssp.read("SystemStructure.ssd") == two.read("SystemStructure.ssd")
        fmus = [n for n in ssp.namelist() if n.endswith(".fmu")]
        assert fmus and sorted(fmus) == sorted(n for n in two.namelist() if n.endswith(".fmu"))
        for name in fmus:
            model = name.removeprefix("resources/").removesuffix(".fmu")
            assert ssp.read(name) == fmu_path(model, 3).read_bytes(), name
