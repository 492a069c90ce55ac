"""What a Linux shared library asks of the system that loads it, read from its ELF file with
pyelftools (independently of the Rust reader `lisa-acq package` reports with), checked against
the manylinux2014 floor (PEP 599): glibc 2.17, GCC 4.8's libgcc_s, glibc's own libraries,
libgcc_s and the dynamic loader. For the FMU binaries and, later, any wheel's extension."""

import io

from elftools.elf.dynamic import DynamicSection
from elftools.elf.elffile import ELFFile
from elftools.elf.gnuversions import GNUVerNeedSection

FLOOR_VERSIONS = {"GLIBC": (2, 17), "GCC": (4, 8, 0)}
FLOOR_LIBRARIES = {"libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "librt.so.1", "libgcc_s.so.1",
                   "ld-linux-x86-64.so.2"}


def needs(data: bytes):
    """(symbol versions needed, DT_NEEDED libraries) of an ELF shared object."""
    elf = ELFFile(io.BytesIO(data))
    versions, libraries = set(), []
    for section in elf.iter_sections():
        if isinstance(section, GNUVerNeedSection):
            for _, auxiliaries in section.iter_versions():
                versions.update(aux.name for aux in auxiliaries)
        elif isinstance(section, DynamicSection):
            libraries += [tag.needed for tag in section.iter_tags("DT_NEEDED")]
    return versions, libraries


def highest(versions):
    """The highest version per prefix: {"GLIBC": (2, 14)}; unnumbered names map to None."""
    out = {}
    for name in versions:
        prefix, _, number = name.rpartition("_")
        try:
            value = tuple(int(n) for n in number.split("."))
        except ValueError:
            out[name] = None
            continue
        if prefix not in out or value > out[prefix]:
            out[prefix] = value
    return out


def beyond_floor(data: bytes):
    """Everything in the binary that the floor does not allow; empty when it loads on the floor."""
    versions, libraries = needs(data)
    beyond = []
    for prefix, value in highest(versions).items():
        if value is None or prefix not in FLOOR_VERSIONS or value > FLOOR_VERSIONS[prefix]:
            beyond.append(f"{prefix} {value}")
    beyond += [lib for lib in libraries if lib not in FLOOR_LIBRARIES]
    return beyond
