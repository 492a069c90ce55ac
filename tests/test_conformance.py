"""Every packaged FMU as a third-party importer sees it: archive layout, binary dependencies,
fmpy's validation and simulation, and libcosim's strict FMI Library parser."""

import subprocess
import sys
import zipfile

from fmpy.validation import validate_fmu
from fmpy import read_model_description, simulate_fmu

from conftest import ROOT, fmu_path

# What every Linux machine has; anything else would make the FMU fail to load elsewhere.
BASE_LIBRARIES = ("linux-vdso", "libc.so", "libm.so", "libgcc_s.so", "ld-linux", "libpthread.so", "libdl.so", "librt.so")


def test_archive_layout(fmu, tmp_path):
    md = read_model_description(str(fmu))
    identifier = md.coSimulation.modelIdentifier
    with zipfile.ZipFile(fmu) as z:
        names = set(z.namelist())
        assert {"modelDescription.xml", f"binaries/linux64/{identifier}.so", "documentation/index.html"} <= names
        assert not any(n.startswith("binaries/linux64/lib") for n in names)
        z.extract(f"binaries/linux64/{identifier}.so", tmp_path)
        html = z.read("documentation/index.html").decode()
    for v in md.modelVariables:
        assert f"<code>{v.name}</code>" in html, v.name
    ldd = subprocess.run(["ldd", str(tmp_path / "binaries" / "linux64" / f"{identifier}.so")], capture_output=True, text=True, check=True)
    for line in ldd.stdout.splitlines():
        lib = line.strip().split()[0].rsplit("/", 1)[-1]
        assert lib.startswith(BASE_LIBRARIES), f"{identifier}.so needs {lib}"


def test_validate_fmu_reports_no_problem(fmu):
    assert validate_fmu(str(fmu)) == []


def test_capabilities_are_what_the_layer_implements(fmu):
    cs = read_model_description(str(fmu)).coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canHandleVariableCommunicationStepSize
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    assert not cs.providesDirectionalDerivative
    # Derivatives where the motion within a step matters: the mirror's pointing into the link,
    # the link's power and spot into the camera (tests/test_derivatives.py).
    assert (cs.canInterpolateInputs, cs.maxOutputDerivativeOrder) == {
        "AttitudeControl": (False, 0), "IfpMirror": (False, 1), "FarFieldLink": (True, 1),
        "AcquisitionCamera": (True, 0)}[cs.modelIdentifier]


def test_default_experiment_simulates(fmu):
    md = read_model_description(str(fmu))
    result = simulate_fmu(str(fmu))
    assert result["time"][0] == float(md.defaultExperiment.startTime)
    assert abs(result["time"][-1] - float(md.defaultExperiment.stopTime)) < 1e-9
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    for name in outputs:
        assert all(abs(x) < float("inf") for x in result[name]), name


def libcosim_run(fmu):
    """Runs the default experiment in libcosim; returns (whether it ran, everything it logged)."""
    md = read_model_description(str(fmu), validate=False)
    experiment = md.defaultExperiment
    run = subprocess.run(
        [sys.executable, str(ROOT / "tests" / "cosim_run.py"), str(fmu), experiment.stopTime, experiment.stepSize],
        capture_output=True,
        text=True,
        timeout=300,
    )
    output = run.stdout + run.stderr
    assert run.returncode == 0, output
    noisy = [line for line in output.splitlines() if not line.startswith("LIBCOSIM")]
    return f"LIBCOSIM variables={len(md.modelVariables)} simulated=True" in output, noisy


def test_libcosim_loads_and_runs_silently(fmu):
    ran, noisy = libcosim_run(fmu)
    assert ran
    assert noisy == [], "libcosim logged:\n" + "\n".join(noisy)


def test_libcosim_check_hears_a_broken_description(tmp_path):
    """The silence above means something: a start value on a calculated output is reported."""
    broken = tmp_path / "Broken.fmu"
    with zipfile.ZipFile(fmu_path("FarFieldLink")) as src, zipfile.ZipFile(broken, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                data = data.replace(b'<Real unit="W" displayUnit="pW"/>', b'<Real unit="W" displayUnit="pW" start="1"/>', 1)
            dst.writestr(item, data)
    _, noisy = libcosim_run(broken)
    assert any("Start attribute is not allowed" in line for line in noisy), noisy


def test_declared_dependencies_hold(fmu, tmp_path):
    """ModelStructure/Outputs says which inputs each output depends on directly (FMI 2.0 section
    2.2.8): after a step, changing one input at a time moves only the outputs that list it."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmu))
    variables = md.modelVariables
    index = {v.name: i + 1 for i, v in enumerate(variables)}
    outputs = [u.variable for u in md.outputs]
    inputs = [v for v in variables if v.causality == "input"]
    # No `dependencies` attribute means: may depend on every input.
    listed = {u.variable.name: {index[d.name] for d in u.dependencies} if u.dependencies is not None
              else {index[v.name] for v in inputs} for u in md.outputs}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu), str(tmp_path / "x")),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="deps")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, float(md.defaultExperiment.stepSize))

    def read():
        values = {}
        for v in outputs:
            get = {"Real": s.getReal, "Integer": s.getInteger, "Boolean": s.getBoolean}[v.type]
            values[v.name] = get([v.valueReference])[0]
        return values

    before = read()
    for u in inputs:
        if u.type == "Real":
            old = s.getReal([u.valueReference])[0]
            s.setReal([u.valueReference], [old + 1e-6])
        else:
            old = s.getBoolean([u.valueReference])[0]
            s.setBoolean([u.valueReference], [not old])
        moved = {name for name, value in read().items() if value != before[name]}
        for name in moved:
            assert index[u.name] in listed[name], f"{name} moved with {u.name} but does not list it"
        (s.setReal if u.type == "Real" else s.setBoolean)([u.valueReference], [old])
    s.terminate()
    s.freeInstance()
