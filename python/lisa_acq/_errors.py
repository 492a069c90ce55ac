"""What lisa-acq raises: one class per thing that failed, all under ``lisa_acq.Error``.

The message names what was refused and why (the file, the component, the option); the class
says where to look. Classes that are also a bad argument or a failed file operation subclass
Python's ``ValueError`` or ``OSError`` as well, so code written against those catches them.
"""


class Error(Exception):
    """What lisa-acq refused or could not do, with the reason."""


class FmuError(Error):
    """An FMU: its archive, model description or binary is refused, or one of its calls failed."""


class SystemFileError(Error):
    """A system file (``.ssp``, ``.ssd``, ``.ssv``): its XML, a component, a connector or a connection."""


class OptionError(Error, ValueError):
    """An argument: an option out of its range, a setting naming no variable or a value it cannot take,
    or parameters the physics refuses."""


class ResultsError(Error):
    """A campaign's results file: another campaign's, locked by another process, lines that are no
    runs of it, runs missing, or a ledger already closed."""


class SimulationError(Error):
    """A run that cannot go on: its times, the coupling algorithm, a trace, a component that ended it."""


class FileError(Error, OSError):
    """A file that could not be read or written, or an output refused (it is an input, or named twice)."""


__all__ = ["Error", "FileError", "FmuError", "OptionError", "ResultsError", "SimulationError", "SystemFileError"]
