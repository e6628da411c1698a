"""The optimum against the dry friction F_T of the non-linear model
(:class:`FrictionSweep`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

import numpy as np

from quartercar.errors import ParameterError
from quartercar.optimize.optimum import Optimum, optimize
from quartercar.optimize.sweep import sweep
from quartercar.parallel import run_all
from quartercar.parameters.core import Params, Road
from quartercar.parameters.schema import check
from quartercar.response.base import ResponseModel
from quartercar.units import Result

#: ``factory(params)`` builds the response model of a case, e.g.
#: ``functools.partial(make_model, "nonlinear", settings=settings)``.
ModelFactory = Callable[[Params], ResponseModel]


@dataclass(frozen=True)
class OptimumTask:
    """One case of a study that builds a model per case (a friction force, a
    road realisation): its model factory and parameters, the roads and speeds
    to sweep and the weight set of the optimum."""

    factory: ModelFactory
    params: Params
    roads: tuple[Road, ...]
    speeds_kmh: tuple[float, ...]
    weights: tuple[float, float]


@dataclass(frozen=True, repr=False)
class FrictionSweep(Result):
    """Optimum gamma against the dry friction force F_T.

    Attributes
    ----------
    friction : numpy.ndarray
        F_T [N].
    roads : tuple of str
    speeds_kmh : tuple of float
        [km/h]
    weights : (float, float)
    gamma : numpy.ndarray
        Shape ``(n_friction, n_roads, n_speeds)``: NLP optimum [-].
    gamma_grid : numpy.ndarray
        Same shape: grid optimum [-].
    feasible : numpy.ndarray
        Same shape, bool.
    c1kr : float
        [N s/m], to convert gamma to c1.
    """

    friction: np.ndarray
    roads: tuple[str, ...]
    speeds_kmh: tuple[float, ...]
    weights: tuple[float, float]
    gamma: np.ndarray
    gamma_grid: np.ndarray
    feasible: np.ndarray
    c1kr: float

    def to_dict(self) -> dict[str, Any]:
        """The fields as a JSON-ready dict (SI units, speeds in km/h)."""
        return {
            "friction": self.friction.tolist(),
            "roads": list(self.roads),
            "speeds_kmh": list(self.speeds_kmh),
            "weights": list(self.weights),
            "gamma": self.gamma.tolist(),
            "gamma_grid": self.gamma_grid.tolist(),
            "feasible": self.feasible.tolist(),
            "c1kr": self.c1kr,
        }

    def plot(self, axes: Any = None) -> Any:
        """The figure of this result (:func:`quartercar.plotting.plot_friction_sweep`)."""
        from quartercar.plotting.design import plot_friction_sweep

        return plot_friction_sweep(self, axes)


def run_optimum_task(task: OptimumTask) -> tuple[list[Optimum], float]:
    """The optima of ``task`` (one per road and speed) and ``c1kr`` [N s/m]."""
    model = task.factory(task.params)
    res = sweep(model, roads=task.roads, speeds_kmh=task.speeds_kmh)
    return optimize(model, res, [task.weights], task.params.study.travel_limit), res.c1kr


def friction_sweep(
    factory: ModelFactory,
    params: Params,
    frictions: Sequence[float],
    weights: tuple[float, float] = (0.5, 0.5),
    roads: Sequence[Road] | None = None,
    speeds_kmh: Sequence[float] | None = None,
    executor: Executor | None = None,
) -> FrictionSweep:
    """Optimum gamma for each friction force F_T [N], road and speed.

    Parameters
    ----------
    factory : callable
        ``factory(params)`` returns the (non-linear) ResponseModel, e.g.
        ``functools.partial(make_model, "nonlinear")``; each case's params
        carry its ``nonlinear.friction``.
    params : Params
        The vehicle and the study (the gamma grid, the travel limit).
    frictions : sequence of float
        F_T values [N], non-negative.
    weights : (float, float)
    roads, speeds_kmh : optional
        Defaults from ``params.study``.
    executor : concurrent.futures.Executor, optional
        Runs the friction values in parallel (results do not depend on it).
    """
    f = np.asarray(frictions, dtype=float)
    if f.ndim != 1 or f.size == 0 or not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ParameterError(f"frictions must be non-negative finite forces [N], got {frictions!r}")
    (pair,) = check("study.weights", [weights])
    roads = tuple(roads or params.study.roads)
    speeds = (
        params.study.speeds_kmh if speeds_kmh is None else check("study.speeds_kmh", speeds_kmh)
    )
    tasks = [
        OptimumTask(factory, params.updated({"nonlinear.friction": float(x)}), roads, speeds, pair)
        for x in f
    ]
    outs = run_all(run_optimum_task, tasks, executor)
    shape = (f.size, len(roads), len(speeds))
    gamma = np.empty(shape)
    gamma_grid = np.empty(shape)
    feasible = np.empty(shape, dtype=bool)
    for i, (optima, _) in enumerate(outs):
        for o in optima:
            r = [x.name for x in roads].index(o.road)
            v = speeds.index(o.speed_kmh)
            gamma[i, r, v], gamma_grid[i, r, v], feasible[i, r, v] = (
                o.gamma,
                o.gamma_grid,
                o.feasible,
            )
    return FrictionSweep(
        f,
        tuple(r.name for r in roads),
        speeds,
        tuple(weights),
        gamma,
        gamma_grid,
        feasible,
        outs[0][1],
    )
