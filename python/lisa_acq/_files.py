"""The FMUs and systems the package carries, under ``lisa_acq/data/``."""

from pathlib import Path

from ._errors import OptionError

FMUS = ("AttitudeControl", "IfpMirror", "FarFieldLink", "AcquisitionCamera")
SYSTEMS = ("arm", "constellation", "single_scan")

_DATA = Path(__file__).resolve().parent / "data"


def _file(name, names, suffix, kind):
    if name not in names:
        raise OptionError(f"no {kind} '{name}': the package carries {', '.join(names)}")
    path = _DATA / f"{name}{suffix}"
    if not path.is_file():
        raise FileNotFoundError(f"{path} is missing: the package was installed without its data; reinstall it")
    return path


def fmu_path(name):
    """The ``.fmu`` archive of model ``name``: "AttitudeControl", "IfpMirror", "FarFieldLink" or
    "AcquisitionCamera", as a :class:`pathlib.Path` that fmpy and libcosim open as it is."""
    return _file(name, FMUS, ".fmu", "FMU")


def system_path(name):
    """The ``.ssp`` system ``name``: "arm" (one two-way arm), "constellation" (three spacecraft,
    three arms) or "single_scan" (one scan, the exact model's system); each holds its FMUs."""
    return _file(name, SYSTEMS, ".ssp", "system")


def resolve_system(system):
    """A system given by name (see :func:`system_path`) or as a path."""
    if isinstance(system, str) and system in SYSTEMS:
        return system_path(system)
    path = Path(system)
    if not path.exists():
        raise FileNotFoundError(f"no system {system!r}: give one of {', '.join(SYSTEMS)} or a path")
    return path
