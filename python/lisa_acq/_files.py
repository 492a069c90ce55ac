"""The FMUs and systems the package carries, under ``lisa_acq/data/`` (FMI 2.0) and
``lisa_acq/data/fmi3/`` (FMI 3.0: the same models from the same code)."""

from pathlib import Path

from ._errors import OptionError

FMUS = ("AttitudeControl", "IfpMirror", "FarFieldLink", "AcquisitionCamera")
CONTAINERS = ("Arm", "Constellation", "SingleScan", "ArmOpen", "ConstellationOpen")
SYSTEMS = ("arm", "constellation", "single_scan", "arm_open", "constellation_open")

_DATA = Path(__file__).resolve().parent / "data"
_FOLDERS = {2: _DATA, 3: _DATA / "fmi3"}


def _file(name, names, suffix, kind, fmi_version):
    if name not in names:
        raise OptionError(f"no {kind} '{name}': the package carries {', '.join(names)}")
    if fmi_version not in _FOLDERS:
        raise OptionError(f"fmi_version {fmi_version!r}: the package carries FMI 2 and 3")
    path = _FOLDERS[fmi_version] / f"{name}{suffix}"
    if not path.is_file():
        raise FileNotFoundError(f"{path} is missing: the package was installed without its data; reinstall it")
    return path


def fmu_path(name, fmi_version=2):
    """The ``.fmu`` archive of model ``name``: "AttitudeControl", "IfpMirror", "FarFieldLink" or
    "AcquisitionCamera", or of a system as a container ("Arm", "Constellation", "SingleScan",
    "ArmOpen", "ConstellationOpen": the system run at its own step inside each step of a slower
    host), as a
    :class:`pathlib.Path` that fmpy and libcosim open as it is; an FMI 2.0 Co-Simulation FMU, or
    with ``fmi_version=3`` the FMI 3.0 one."""
    return _file(name, FMUS + CONTAINERS, ".fmu", "FMU", fmi_version)


def system_path(name, fmi_version=2):
    """The ``.ssp`` system ``name``: "arm" (one two-way arm), "constellation" (three spacecraft,
    three arms), "single_scan" (one scan, the exact model's system), or "arm_open" and
    "constellation_open" (without AttitudeControl: each spacecraft's attitude ``a<i>.att_x``,
    ``a<i>.att_y`` an input of the system); each holds its FMUs, of FMI 2.0 or, with
    ``fmi_version=3``, of FMI 3.0."""
    return _file(name, SYSTEMS, ".ssp", "system", fmi_version)


def resolve_system(system):
    """A system given by name (see :func:`system_path`) or as a path."""
    if isinstance(system, str) and system in SYSTEMS:
        return system_path(system)
    path = Path(system)
    if not path.exists():
        raise FileNotFoundError(f"no system {system!r}: give one of {', '.join(SYSTEMS)} or a path")
    return path
