"""The Python package's build backend: maturin's, after one step of its own.

The wheel carries the four FMUs and the ``.ssp`` systems in ``lisa_acq/data/`` (FMI 2.0) and
``lisa_acq/data/fmi3/`` (FMI 3.0). They are the
archives ``lisa-acq package`` makes (the portable build, or the native libraries with a warning
where it cannot be made), so the step runs that command from this workspace before maturin builds
the extension module and packs ``lisa_acq/data/*``. Packing here, not in a cargo build script,
keeps ``cargo build`` of the workspace free of nested builds and of writes into the source tree.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import maturin
from maturin import (  # noqa: F401  (the rest of the PEP 517 interface, as maturin has it)
    build_sdist,
    get_requires_for_build_editable,
    get_requires_for_build_sdist,
    get_requires_for_build_wheel,
    prepare_metadata_for_build_editable,
    prepare_metadata_for_build_wheel,
)

_PACKAGE = Path(__file__).resolve().parents[1]
_WORKSPACE = _PACKAGE.parent


def _pack_data():
    data = _PACKAGE / "lisa_acq" / "data"
    if not (_WORKSPACE / "Cargo.toml").is_file() or not (_WORKSPACE / "modeldescriptions").is_dir():
        raise RuntimeError(f"{_PACKAGE} is not inside the lisa-acq workspace: the FMUs cannot be built")
    cargo = os.environ.get("CARGO", "cargo")
    # Built with the whole workspace's features, the executable is the one `cargo build --release
    # --workspace` made, so that after it nothing is compiled again (`-p lisa-acq` alone would
    # build another).
    build = [cargo, "build", "--release", "--locked", "--workspace", "--bin", "lisa-acq",
             "--message-format=json-render-diagnostics"]
    out = subprocess.run(build, cwd=_WORKSPACE, check=True, stdout=subprocess.PIPE, text=True).stdout
    artifacts = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    exes = {a["executable"] for a in artifacts if a.get("reason") == "compiler-artifact" and a.get("executable")
            and a["target"]["name"] == "lisa-acq"}
    if len(exes) != 1:
        raise RuntimeError(f"cargo build named {len(exes)} lisa-acq executables, not one")
    (exe,) = exes
    # The FMI 3.0 archives go to data/fmi3, package's default beside an --out; package's lines go
    # to stderr, where pip shows them with -v.
    subprocess.run([exe, "package", "--out", str(data)], cwd=_WORKSPACE, check=True, stdout=sys.stderr)


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    _pack_data()
    return maturin.build_wheel(wheel_directory, config_settings, metadata_directory)


def build_editable(wheel_directory, config_settings=None, metadata_directory=None):
    _pack_data()
    return maturin.build_editable(wheel_directory, config_settings, metadata_directory)
