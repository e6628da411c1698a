"""The numerical settings of a run (:class:`Settings`): the RK4 step, the
settling time and the comfort weighting; nothing physical and nothing of the
experiment lives here."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, ClassVar

from quartercar.errors import ParameterError
from quartercar.fields import check_fields

__all__ = ["DEFAULT_DT", "DEFAULT_SETTLE", "WEIGHTINGS", "Settings", "settings_or_default"]

#: Default integrator step [s] (justified by the step-halving convergence test).
DEFAULT_DT = 2e-3

#: Default settling time [s] simulated before the statistics of a random road start.
DEFAULT_SETTLE = 10.0

#: The comfort weightings of sigma_a: none, or ISO 2631-1 W_k.
WEIGHTINGS: tuple[str, ...] = ("none", "iso2631")


@dataclass(frozen=True)
class Settings:
    """How a response is computed; every model takes one.

    Parameters
    ----------
    dt : float
        RK4 step [s] of the time-domain models (default 2 ms).
    settle : float
        Settling time [s] simulated before the statistics start.
    weighting : {"none", "iso2631"}
        ``"iso2631"``: sigma_a is the ISO 2631-1 W_k-weighted body
        acceleration (spectral and time domain alike).
    """

    dt: float = DEFAULT_DT
    settle: float = DEFAULT_SETTLE
    weighting: str = "none"
    _section: ClassVar[str] = "settings"

    def __post_init__(self) -> None:
        check_fields(self)

    def to_dict(self) -> dict[str, Any]:
        """The settings as a JSON-ready dict (SI units)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def settings_or_default(settings: Settings | None) -> Settings:
    """``settings``, or the defaults for None.

    Raises
    ------
    ParameterError
        If ``settings`` is something else (naming what it is).
    """
    if settings is None:
        return Settings()
    if not isinstance(settings, Settings):
        raise ParameterError(f"settings must be a Settings, got {type(settings).__name__}")
    return settings
