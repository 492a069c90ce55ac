"""Two threads on one instance of each of our FMUs, calling every pair of the FMI 2.0 entry points
at once, thousands of times each (tests/foreign/concurrency.c): every call either runs alone or is
refused with fmi2Error ("instance in use by another thread"); the heap is never corrupted, the
FMU states each thread owns survive, and the instance simulates afterwards. Before the export
layer's guard was made only on success, a refused call released the other thread's guard, and
fmi2GetFMUstate/fmi2FreeFMUstate on two threads aborted with "double free or corruption"."""

import subprocess
import zipfile

import fmpy
import pytest

from conftest import FOREIGN, MODELS, fmu_path
from fmpy import read_model_description

CALLS = 5000  # per thread and pair: 231 pairs, about 2.3 million calls per FMU


@pytest.fixture(scope="module")
def racer(tmp_path_factory):
    exe = tmp_path_factory.mktemp("racer") / "concurrency"
    headers = fmpy.__file__.rsplit("/", 1)[0] + "/c-code"
    subprocess.run(["gcc", "-O2", "-Wall", "-Werror", "-pthread", f"-I{headers}", str(FOREIGN / "concurrency.c"),
                    "-o", str(exe), "-ldl"], check=True)
    return exe


@pytest.mark.parametrize("model", MODELS)
def test_every_pair_of_entry_points_on_two_threads(racer, model, tmp_path):
    fmu = fmu_path(model)
    with zipfile.ZipFile(fmu) as z:
        z.extract(f"binaries/linux64/{model}.so", tmp_path)
    guid = read_model_description(str(fmu)).guid
    run = subprocess.run([str(racer), str(tmp_path / "binaries" / "linux64" / f"{model}.so"), guid, str(CALLS)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "CONCURRENCY pairs=231" in run.stdout, run.stdout
