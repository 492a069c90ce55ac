"""lisa-acq: the spatial acquisition of LISA's inter-spacecraft laser links with in-field pointing.

Everything is in SI units (rad, s, W, m); ``URAD`` is one micro-radian in rad.

- ``fmu_path(name)``, ``system_path(name)``: the Co-Simulation FMUs and SSP systems this package
  carries (FMI 2.0, or FMI 3.0 with ``fmi_version=3``), files any FMI tool opens (fmpy, libcosim, OMSimulator).
- ``simulate(path, ...)``: the bundled fixed-step master on any FMU or system; the trace.
- ``container(system, out, ...)``: any system packed as one FMU that runs it at its own step
  inside each step of a slower host (``fmu_path("Arm")`` and its siblings are the packaged ones).
- ``run(system, ...)``: the complete two-way acquisition of every arm of a system, with its timeline.
- ``analytic``: the paper's analytical models (Eqs. P_fail, P_tot, multi_scan, gamma_low/high, 3parallel).
- ``campaign(model, ...)``: a single-scan Monte Carlo campaign of P_fail, locally or, with a
  ``dask.distributed.Client``, on a cluster; resumable through a results file shared with
  ``lisa-acq mc``.
"""

from . import _native, analytic
from ._campaign import Campaign, campaign
from ._errors import Error, FileError, FmuError, OptionError, ResultsError, SimulationError, SystemFileError
from ._files import fmu_path, system_path
from ._simulate import Acquisition, Arm, container, run, simulate

URAD = _native.URAD
__version__ = _native.__version__

__all__ = [
    "Acquisition",
    "Arm",
    "Campaign",
    "Error",
    "FileError",
    "FmuError",
    "OptionError",
    "ResultsError",
    "SimulationError",
    "SystemFileError",
    "URAD",
    "analytic",
    "campaign",
    "container",
    "fmu_path",
    "run",
    "simulate",
    "system_path",
]
