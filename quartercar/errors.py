"""The one exception hierarchy of quartercar.

Every error the package raises on purpose is a :class:`QuartercarError`. The
command-line tool maps these to exit status 2 and a one-line message; anything
else is an internal error (exit status 1).
"""

from __future__ import annotations

__all__ = [
    "QuartercarError",
    "ParameterError",
    "InputFileError",
    "NumericsError",
    "SimulationDivergedError",
    "SolverError",
    "NoCompilerWarning",
]


class QuartercarError(Exception):
    """Base class of every error raised deliberately by quartercar."""


class ParameterError(QuartercarError, ValueError):
    """A parameter is missing, of the wrong type, or non-physical.

    The message names the parameter (or TOML key) and the expected form.
    """


class InputFileError(QuartercarError):
    """An input file is missing, unreadable or malformed (TOML, CSV)."""


class NumericsError(QuartercarError):
    """A numerical computation failed (NaN, Inf, divergence)."""


class SimulationDivergedError(NumericsError):
    """A time-domain simulation produced a non-finite state.

    The message names the time step ``dt`` and suggests a smaller one.
    """


class SolverError(QuartercarError):
    """An optimiser (Ipopt) did not converge; the message gives its status."""


class NoCompilerWarning(UserWarning):
    """No working C compiler: a Function runs in CasADi's (slower) virtual machine."""
