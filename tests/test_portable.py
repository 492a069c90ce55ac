"""The packaged FMUs load on old Linux systems: every binary in target/fmu (and inside each .ssp)
keeps to the manylinux2014 floor, read from its ELF file; the archives say so; and the portable
build behaves exactly as the native one."""

import io
import os
import re
import subprocess
import zipfile

import pytest

from conftest import FMU_DIR, LISA_ACQ, MODELS
from elf_floor import beyond_floor, highest, needs

FLOOR_STATEMENT = 'floor="manylinux2014" glibc="2.17"'


def binaries(archive, label=None):
    """(member name, bytes) of every shared library in an .fmu, or in the .fmu files of an .ssp,
    read in memory."""
    label = label or archive.name
    with zipfile.ZipFile(archive) as z:
        for name in z.namelist():
            if name.startswith("binaries/") and name.endswith(".so"):
                yield f"{label}:{name}", z.read(name)
            elif name.startswith("resources/") and name.endswith(".fmu"):
                yield from binaries(io.BytesIO(z.read(name)), f"{label}:{name}")


@pytest.mark.parametrize("archive", sorted(FMU_DIR.glob("*.fmu")) + sorted(FMU_DIR.glob("*.ssp")), ids=lambda p: p.name)
def test_every_packaged_binary_keeps_to_the_floor(archive):
    found = list(binaries(archive))
    assert found, f"{archive} holds no binary"
    for name, data in found:
        assert beyond_floor(data) == [], name
        versions, libraries = needs(data)
        assert "libc.so.6" in libraries and "GLIBC" in highest(versions), name


@pytest.mark.parametrize("model", MODELS)
def test_the_archive_states_the_floor(model):
    with zipfile.ZipFile(FMU_DIR / f"{model}.fmu") as z:
        assert FLOOR_STATEMENT in z.read("modelDescription.xml").decode()
        html = z.read("documentation/index.html").decode()
    assert "within the manylinux2014 floor" in html and "glibc 2.17 or newer" in html


def host_glibc():
    return tuple(int(n) for n in os.confstr("CS_GNU_LIBC_VERSION").split()[1].split("."))


def test_the_native_build_says_what_it_needs_and_traces_as_the_portable_one(tmp_path):
    native = tmp_path / "native"
    out = subprocess.run([LISA_ACQ, "package", "--native", "--out", str(native)], check=True,
                         capture_output=True, text=True)
    # The FMI 3.0 archives go beside the FMI 2.0 ones, not over target/fmu3.
    assert sorted(p.name for p in (native / "fmi3").iterdir()) == sorted(p.name for p in native.glob("*.fmu")) + \
        ["arm.ssp", "arm_open.ssp", "constellation.ssp", "constellation_open.ssp", "single_scan.ssp"]
    for model in MODELS:
        with zipfile.ZipFile(native / f"{model}.fmu") as z:
            data = z.read(f"binaries/linux64/{model}.so")
            xml = z.read("modelDescription.xml").decode()
        if host_glibc() > (2, 17) and beyond_floor(data):
            # The checker is not blind: a build linked on this newer glibc is caught, and the
            # archive states what it needs instead of the floor it misses.
            glibc = ".".join(map(str, highest(needs(data)[0])["GLIBC"]))
            assert re.search(f'floor="none" glibc="{re.escape(glibc)}"', xml), xml
            assert f"{model}.fmu is not portable" in out.stderr
        else:
            assert FLOOR_STATEMENT in xml
    traces = {}
    for build, directory in [("portable", FMU_DIR), ("native", native)]:
        traces[build] = tmp_path / f"{build}.csv"
        subprocess.run([LISA_ACQ, "simulate", str(directory / "arm.ssp"), "--stop", "25", "--trace", str(traces[build])],
                       check=True, capture_output=True)
    portable, native_trace = (traces[b].read_bytes() for b in ("portable", "native"))
    assert len(portable.splitlines()) > 10000
    assert portable == native_trace
