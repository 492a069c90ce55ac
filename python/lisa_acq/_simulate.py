"""The bundled master on any FMU or system, and the complete acquisition of a system."""

import json
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import _native
from ._errors import OptionError
from ._files import resolve_system
from ._tables import table


def _sets(values):
    """``{"component.variable": value}`` as the (path, value) pairs the master takes, each value a
    bool, int, float or str (numpy scalars as the Python values they hold)."""
    return [(name, value.item() if isinstance(value, np.generic) else value) for name, value in (values or {}).items()]


def _strings(value):
    if value is None:
        return []
    return [value] if isinstance(value, str) else list(value)


def _check_algorithm(algorithm):
    if algorithm not in ("jacobi", "gauss-seidel"):
        raise OptionError(f"algorithm {algorithm!r}: expected 'jacobi' or 'gauss-seidel'")


def simulate(
    path,
    stop=None,
    step=None,
    set=None,
    stop_when=None,
    *,
    fmu_dirs=(),
    trace_interval=None,
    algorithm="jacobi",
    input_derivatives=False,
    strict=False,
    frame=None,
):
    """Step any FMI 2.0 or FMI 3.0 Co-Simulation FMU (``.fmu``) or SSP system (``.ssp``, ``.ssd``) with the
    bundled fixed-step master and return the trace: "time" [s] and every output of every
    component (``component.variable``; a lone FMU's component is its model identifier).

    - ``stop``, ``step`` [s]: default the file's default experiment.
    - ``set``: ``{"component.variable": value}``, parameters and start values, checked against the
      model descriptions before any FMU is loaded.
    - ``stop_when``: a Boolean output, or several: the run ends at the first step after which all
      are true.
    - ``trace_interval`` [s]: one row every so many seconds (default every step).
    - ``algorithm``: "jacobi" (what libcosim, Ecos and fmpy do) or "gauss-seidel";
      ``input_derivatives``: pass output derivatives to the inputs.
    - ``strict``: refuse an FMU whose model description breaks any rule of its standard; by default
      only what would make the run wrong or unsafe is refused, and the rest is said as one
      warning per rule and FMU (``warnings.warn``, and ``attrs["lisa_acq"]["warnings"]``).

    Returns a dict of NumPy arrays, or a pandas DataFrame when pandas is installed (``frame``
    forces one or the other); the DataFrame's ``attrs["lisa_acq"]`` says how the run ended.
    """
    _check_algorithm(algorithm)
    columns, info = _native.simulate(
        Path(path),
        stop=stop,
        step=step,
        sets=_sets(set),
        stop_when=_strings(stop_when),
        fmu_dirs=[Path(d) for d in fmu_dirs],
        trace_interval=trace_interval,
        gauss_seidel=algorithm == "gauss-seidel",
        input_derivatives=input_derivatives,
        strict=strict,
    )
    for line in info["warnings"]:
        warnings.warn(line, stacklevel=2)
    out = table(columns, frame)
    if hasattr(out, "attrs"):
        out.attrs["lisa_acq"] = info
    return out


@dataclass(frozen=True)
class Arm:
    """One arm of a complete acquisition: SC ``scanner`` scans, SC ``waiter`` waits.

    ``receiver``: the waiter seen from the scanner, ``scanner_from_receiver``: the scanner seen
    from the waiter, each relative to the nominal pointing (x, y) [rad]. ``timeline`` [s]: when
    the receiver was hit by the scan ("receiver_hit"), was re-pointed ("receiver_pointed"), when
    the scanner detected the return beam ("scanner_detects") and was re-pointed
    ("scanner_pointed"), and when the link was established ("established"); None where it did
    not happen before the run ended.
    """

    scanner: int
    waiter: int
    receiver: np.ndarray
    scanner_from_receiver: np.ndarray
    timeline: dict


@dataclass(frozen=True)
class Acquisition:
    """A complete two-way acquisition, as ``lisa-acq run`` prints it.

    ``light_time`` T_light and ``reorient_time`` T_rd [s]; ``track_widths``: the track width D_t
    [rad] the design chose per mirror; ``established`` [s]: when the last arm was established
    (None if not all were); ``end`` [s]: the time the run reached; ``step`` [s]; ``parameters``:
    every parameter bound in the system as the run configured it (drawn directions and seeds,
    designed track widths, ``set``), by ``component.variable``: the start values that make another
    master, or the system's container (:func:`container`), run the same acquisition.
    """

    system: str
    seed: int
    step: float
    stop: float
    light_time: float
    reorient_time: float
    track_widths: dict
    arms: list
    established: object
    end: float
    parameters: dict


def container(system, out, *, fmi_version=2, model_identifier=None, step=None, set=None, fmu_dirs=(),
              algorithm="jacobi", input_derivatives=False, strict=False):
    """Pack ``system`` (a name of :func:`system_path` or a path to an ``.ssp``, or an ``.ssd`` with
    its FMUs) as one Co-Simulation FMU at ``out``, as ``lisa-acq container`` does: inside each
    step of its host it runs the system at ``step`` [s] (default the system's) with the master's
    ``algorithm`` and returns with the host's communication point reached. ``set`` binds
    parameters and input starts as in :func:`simulate`. Every component output is an output
    ``component.variable``, every unconnected input an input, every parameter a parameter; each arm
    of an acquisition system also shows its timeline (``arm<i><j>.<phase>``, ``.link_state``).

    Returns the path written; what the container does not expose is said as a warning each."""
    from ._files import fmu_path

    _check_algorithm(algorithm)
    _, _, left_out = _native.container(
        Path(resolve_system(system)),
        Path(out),
        Path(fmu_path("Arm")),
        fmi_version=fmi_version,
        model_identifier=model_identifier,
        step=step,
        sets=_sets(set),
        fmu_dirs=[Path(d) for d in fmu_dirs],
        gauss_seidel=algorithm == "gauss-seidel",
        input_derivatives=input_derivatives,
        strict=strict,
    )
    for line in left_out:
        warnings.warn(f"not exposed: {line}", stacklevel=2)
    return Path(out)


def run(
    system="constellation",
    seed=1,
    set=None,
    *,
    as_written=False,
    sigma_n=None,
    step=None,
    stop=None,
    algorithm="jacobi",
    input_derivatives=False,
    fmu_dirs=(),
    trace=None,
    trace_interval=0.01,
    plot=None,
    strict=False,
):
    """The complete two-way acquisition of every arm of ``system`` ("arm", "constellation" or a
    path): receivers drawn from the pointing uncertainty sigma_uc by ``seed``, the track width
    designed for an analytical P_fail of 4.55 % with jitter ``sigma_n`` [rad] (default the 50 mHz
    controller's 0.7 urad), stepped until every arm is established or ``stop`` [s] (default the
    system's, or 300 s). ``as_written``: run the file as it is, nothing drawn or designed.
    ``trace``: a CSV file for every output every ``trace_interval`` s; ``plot``: an SVG of the
    scans. ``strict``: refuse FMUs that break any rule of their standard (see :func:`simulate`).
    Returns an :class:`Acquisition`.
    """
    _check_algorithm(algorithm)
    text = _native.run(
        resolve_system(system),
        seed=seed,
        sets=_sets(set),
        fmu_dirs=[Path(d) for d in fmu_dirs],
        as_written=as_written,
        sigma_n=sigma_n,
        step=step,
        stop=stop,
        gauss_seidel=algorithm == "gauss-seidel",
        input_derivatives=input_derivatives,
        trace=None if trace is None else Path(trace),
        trace_interval=trace_interval,
        plot=None if plot is None else Path(plot),
        strict=strict,
    )
    r = json.loads(text)
    s = r["summary"]
    arms = [
        Arm(
            scanner=a["scanner"],
            waiter=a["waiter"],
            receiver=np.array(a["receiver"]),
            scanner_from_receiver=np.array(a["scanner_from_receiver"]),
            timeline=a["timeline"],
        )
        for a in s["arms"]
    ]
    return Acquisition(
        system=s["system"],
        seed=s["seed"],
        step=r["step"],
        stop=r["stop"],
        light_time=s["light_time"],
        reorient_time=s["reorient_time"],
        track_widths=r["track_widths"],
        arms=arms,
        established=r["established"],
        end=r["end"],
        parameters=s["parameters"],
    )
