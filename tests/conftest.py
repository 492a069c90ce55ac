"""Shared fixtures: the packaged FMUs under target/fmu, built by tests/run before pytest."""

import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
FMU_DIR = ROOT / "target" / "fmu"
MODELS = ["FarFieldLink"]


def fmu_path(model: str) -> pathlib.Path:
    path = FMU_DIR / f"{model}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run tests/run (it builds and packages the FMUs)")
    return path


@pytest.fixture(params=MODELS)
def fmu(request) -> pathlib.Path:
    return fmu_path(request.param)
