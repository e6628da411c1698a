"""Sigma model backed by time-domain simulation (for the sweep and the NLP).

:class:`SimulatedModel` gives :mod:`quartercar.optimize` what it needs from
the non-linear model (or from the linear one simulated, as a check): the
sigma's on the gamma grid, from :func:`quartercar.simulate.simulate_sweep`
(one road realisation per road and speed, shared by every gamma: common
random numbers), and a CasADi Function ``(gamma, p) -> sigma's`` for Ipopt
whose gradient is forward/reverse AD through the compiled simulation (Ipopt
then uses a limited-memory Hessian).

Cases (road, speed) of the sweep run on a ``concurrent.futures.Executor``
when one is given; results do not depend on it.
"""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import Executor
from typing import Any

import casadi as ca
import numpy as np

from .errors import NumericsError
from .parallel import run_all
from .parameters import Params, Road
from .simulate import sigma_function, simulate_sweep

__all__ = ["SimulatedModel"]


def _sweep_case(task: tuple) -> np.ndarray:
    params, road, speed, gammas, kwargs = task
    return simulate_sweep(params, road, speed, gammas, **kwargs)


def _workers(executor: Executor | None) -> int:
    """Worker count of an executor (1 without one; 2 if it does not say)."""
    if executor is None:
        return 1
    return int(getattr(executor, "_max_workers", 2))


class SimulatedModel:
    """Statistics by simulation.

    Parameters
    ----------
    params : Params
    model : str
        ``"nonlinear"`` or ``"linear"``.
    friction : float, optional
        Dry friction F_T [N] (non-linear model); default
        ``params.nonlinear.friction``.
    dt : float, optional
        Time step [s].
    length : float, optional
        Road length [m] (default ``params.road.length``).
    settle : float, optional
        Settling time [s] before the statistics.
    executor : concurrent.futures.Executor, optional
        Runs the (road, speed) cases of a sweep in parallel.
    """

    def __init__(
        self,
        params: Params,
        model: str = "nonlinear",
        friction: float | None = None,
        dt: float | None = None,
        length: float | None = None,
        settle: float | None = None,
        executor: Executor | None = None,
    ) -> None:
        self.params = params
        self.name = model
        self.friction = (
            None
            if model == "linear"
            else float(params.nonlinear.friction if friction is None else friction)
        )
        self.options: dict[str, Any] = {
            "model": model,
            "dt": dt,
            "length": length,
            "settle": settle,
        }
        if model == "nonlinear":
            self.options["friction"] = self.friction
        self.executor = executor
        self._functions: dict[tuple[Road, float], tuple[ca.Function, ca.Function]] = {}

    def grid(
        self, roads: Sequence[Road], speeds_kmh: Sequence[float], gammas: np.ndarray
    ) -> np.ndarray:
        """Sigma's, shape ``(n_roads, n_speeds, n_gamma, 3)``."""
        g = np.asarray(gammas, dtype=float)
        cases = [(r, float(v)) for r in roads for v in speeds_kmh]
        # with fewer cases than workers, split each case's gamma grid too
        # (each piece realises the same road: identical numbers either way)
        workers = _workers(self.executor)
        pieces = max(1, min(len(g), -(-2 * workers // len(cases)))) if workers > 1 else 1
        chunks = np.array_split(g, pieces)
        tasks = [(self.params, r, v, c, self.options) for r, v in cases for c in chunks]
        out = run_all(_sweep_case, tasks, self.executor)
        return np.concatenate(out).reshape(len(roads), len(speeds_kmh), len(g), 3)

    def function(self, road: Road, speed_kmh: float) -> tuple[ca.Function, np.ndarray, str]:
        """``(gamma, p) -> sigma's`` with the road bound (``p`` is empty)."""
        key = (road, float(speed_kmh))
        if key not in self._functions:
            fn = sigma_function(self.params, road, speed_kmh, **self.options)
            gamma = ca.MX.sym("gamma")
            p = ca.MX.sym("p", 0)
            wrapped = ca.Function(
                "sigma_of_gamma", [gamma, p], [fn(gamma)], ["gamma", "p"], ["sigma"]
            )
            # the Python callback must outlive every Function that calls it
            self._functions[key] = (fn, wrapped)
        return self._functions[key][1], np.zeros(0), "limited-memory"

    def check(self, sigmas: np.ndarray) -> np.ndarray:
        """Raise if any statistic is not finite."""
        if not np.all(np.isfinite(sigmas)):
            raise NumericsError("the simulation gave non-finite statistics; try a smaller dt")
        return sigmas
