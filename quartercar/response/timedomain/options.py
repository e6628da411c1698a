"""The options of a time-domain simulation, in one place (:class:`SimulationOptions`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Any

from quartercar.errors import ParameterError
from quartercar.models.iso2631 import WEIGHTINGS
from quartercar.response.timedomain.graph import DEFAULT_DT, DEFAULT_SETTLE

__all__ = ["SimulationOptions", "resolve_options"]


def _number(name: str, value: Any, positive: bool, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{name} must be a number [{unit}], got {value!r}")
    ok = math.isfinite(value) and (value > 0 if positive else value >= 0)
    if not ok:
        kind = "positive" if positive else "non-negative"
        raise ParameterError(f"{name} must be a {kind} finite number [{unit}], got {value!r}")
    return float(value)


@dataclass(frozen=True)
class SimulationOptions:
    """How a time-domain run is set up; every simulating function takes one.

    Parameters
    ----------
    friction : float or None
        Dry friction ``F_T`` [N] of the non-linear model; ``None`` takes
        ``params.nonlinear.friction``, 0 switches friction off. Ignored by
        the linear model, which has none.
    dt : float
        RK4 step [s] (default 2 ms, justified by the step-halving test).
    length : float or None
        Road length [m] over which the statistics are taken; ``None`` takes
        the road's (``Road.length``, or the whole measured profile).
    settle : float
        Settling time [s] simulated before the statistics start.
    seed : int or None
        Seed of the random road realisation; ``None`` takes ``Road.seed``.
    weighting : {"none", "iso2631"}
        ``"iso2631"``: sigma_a is the ISO 2631-1 W_k-weighted body
        acceleration.
    """

    friction: float | None = None
    dt: float = DEFAULT_DT
    length: float | None = None
    settle: float = DEFAULT_SETTLE
    seed: int | None = None
    weighting: str = "none"

    def __post_init__(self) -> None:
        if self.friction is not None:
            object.__setattr__(self, "friction", _number("friction", self.friction, False, "N"))
        object.__setattr__(self, "dt", _number("dt", self.dt, True, "s"))
        if self.length is not None:
            object.__setattr__(self, "length", _number("length", self.length, True, "m"))
        object.__setattr__(self, "settle", _number("settle", self.settle, False, "s"))
        if self.seed is not None and (
            isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0
        ):
            raise ParameterError(f"seed must be a non-negative integer, got {self.seed!r}")
        if self.weighting not in WEIGHTINGS:
            raise ParameterError(
                f"weighting must be one of {', '.join(WEIGHTINGS)}, got {self.weighting!r}"
            )

    def to_dict(self) -> dict[str, Any]:
        """The options as a JSON-ready dict (SI units)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def resolve_options(options: SimulationOptions | None = None, **changes: Any) -> SimulationOptions:
    """``options`` (default: the defaults) with ``changes`` applied.

    A change of ``None`` keeps the option as it is, so flags that were not
    given can be passed straight through.

    Raises
    ------
    ParameterError
        For an option that does not exist (naming the valid ones) or a bad value.
    """
    base = options if options is not None else SimulationOptions()
    if not isinstance(base, SimulationOptions):
        raise ParameterError(f"options must be a SimulationOptions, got {type(base).__name__}")
    names = [f.name for f in fields(SimulationOptions)]
    bad = [k for k in changes if k not in names]
    if bad:
        raise ParameterError(
            f"unknown simulation option {bad[0]!r}; expected one of {', '.join(names)}"
        )
    given = {k: v for k, v in changes.items() if v is not None}
    return replace(base, **given) if given else base
