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
    "OutputPathError",
    "NumericsError",
    "SimulationDivergedError",
    "SolverError",
    "WorkerLostError",
    "QuartercarWarning",
    "NoCompilerWarning",
]


class QuartercarError(Exception):
    """Base class of every error raised deliberately by quartercar."""


class ParameterError(QuartercarError, ValueError):
    """A parameter is missing, of the wrong type, or non-physical.

    The message names the parameter (or TOML key) and the expected form.

    Parameters
    ----------
    message : str
        The one-line message.
    path : str, optional
        The field's path (``vehicle.m1``, ``road.length``; see
        :mod:`quartercar.fields`) when one field is at fault, so
        that the command-line tool can name the flag that set it.
    """

    def __init__(self, message: str, path: str | None = None) -> None:
        super().__init__(message)
        self.path = path


class InputFileError(QuartercarError):
    """An input file is missing, unreadable or malformed (TOML, CSV)."""


class OutputPathError(QuartercarError):
    """An output path cannot be written: not a directory, or not creatable, or
    a file format that is not known."""


class NumericsError(QuartercarError):
    """A numerical computation failed (NaN, Inf, divergence)."""


class SimulationDivergedError(NumericsError):
    """A time-domain simulation produced a non-finite state.

    The message names the time step ``dt`` and suggests a smaller one.
    """


class SolverError(QuartercarError):
    """An optimiser (Ipopt) did not converge; the message gives its status."""


class WorkerLostError(QuartercarError):
    """A worker process died (killed, out of memory) more often than the pool
    may be rebuilt, or in an executor that quartercar cannot rebuild."""


class QuartercarWarning(UserWarning):
    """Base class of the warnings quartercar issues to its users.

    A result was computed but deserves a caveat (a bouncing wheel, a cache
    that could not be used, an input that overrides another). The
    command-line tool prints each as one line ``quartercar: warning: ...``.
    """


class NoCompilerWarning(QuartercarWarning):
    """No working C compiler: a Function runs in CasADi's (slower) virtual machine."""


# Errors raised inside Python callbacks that a C++ solver (Ipopt through
# CasADi) called: the solver only reports "NonIpopt_Exception_Thrown", so the
# callback records the real error here and the caller re-raises it.
_CALLBACK_ERRORS: list[BaseException] = []


def guarded(method):
    """Decorate a CasADi ``Callback.eval``: record any exception it raises."""

    def wrapper(self, *args, **kwargs):
        try:
            return method(self, *args, **kwargs)
        except BaseException as exc:
            _CALLBACK_ERRORS.append(exc)
            raise

    wrapper.__name__ = method.__name__
    wrapper.__doc__ = method.__doc__
    return wrapper


def clear_callback_errors() -> None:
    """Forget recorded callback errors (call before a solve)."""
    _CALLBACK_ERRORS.clear()


def raise_callback_error() -> None:
    """Re-raise the first error recorded in a callback since the last clear.

    An interrupt (KeyboardInterrupt, e.g. from SIGTERM) or a
    :class:`QuartercarError` (e.g. a diverging simulation naming ``dt``) then
    reaches the user as itself, not as an opaque solver failure.
    """
    if _CALLBACK_ERRORS:
        exc = _CALLBACK_ERRORS[0]
        _CALLBACK_ERRORS.clear()
        raise exc
