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
    assert not cs.providesDirectionalDerivative and not cs.canInterpolateInputs
    assert cs.maxOutputDerivativeOrder == 0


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
                data = data.replace(b'<Real unit="W"/>', b'<Real unit="W" start="1"/>', 1)
            dst.writestr(item, data)
    _, noisy = libcosim_run(broken)
    assert any("Start attribute is not allowed" in line for line in noisy), noisy
