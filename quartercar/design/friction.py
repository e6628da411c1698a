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
from quartercar.fields import check
from quartercar.io import Checkpoint
from quartercar.optimize.optimum import Optimum, optima_from_json, optima_json, optimize
from quartercar.optimize.sweep import sweep
from quartercar.parallel import run_kept
from quartercar.parameters.core import Params, Road
from quartercar.response.base import ResponseModel
from quartercar.results import Result, text_table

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
    gamma_min, gamma_max : float or None
        The study's gamma domain [-] (its bounds are drawn in the figure).
    on_bound : numpy.ndarray or None
        Same shape as ``gamma``, bool: the optimum lies on a bound of the
        gamma domain (:attr:`Optimum.on_bound`; the true one may lie beyond).
    """

    friction: np.ndarray
    roads: tuple[str, ...]
    speeds_kmh: tuple[float, ...]
    weights: tuple[float, float]
    gamma: np.ndarray
    gamma_grid: np.ndarray
    feasible: np.ndarray
    c1kr: float
    gamma_min: float | None = None
    gamma_max: float | None = None
    on_bound: np.ndarray | None = None

    def _bound(self, i: int, r: int, k: int) -> bool:
        return bool(self.on_bound is not None and self.on_bound[i, r, k])

    def table(self) -> list[dict[str, Any]]:
        """One row per friction, road and speed: the NLP and grid optimum, feasibility."""
        return [
            {"friction": float(f), "road": road, "speed_kmh": float(v),
             "gamma": float(self.gamma[i, r, k]), "gamma_grid": float(self.gamma_grid[i, r, k]),
             "feasible": bool(self.feasible[i, r, k]), "on_bound": self._bound(i, r, k)}
            for i, f in enumerate(self.friction)
            for r, road in enumerate(self.roads)
            for k, v in enumerate(self.speeds_kmh)
        ]  # fmt: skip

    def _summary_head(self) -> list[str]:
        w = self.weights
        return [f"optimum gamma* (Ipopt) against dry friction F_T, weights {w[0]:g}/{w[1]:g}"]

    def _summary_body(self) -> str:
        rows = []
        for i, f in enumerate(self.friction):
            for r, road in enumerate(self.roads):
                rows.append([f, road] + [self._cell(i, r, v) for v in range(len(self.speeds_kmh))])
        return text_table(["F_T N", "road", *[f"{v:g} km/h" for v in self.speeds_kmh]], rows)

    def _cell(self, i: int, r: int, v: int) -> Any:
        """One optimum of the table: gamma*, flagged when infeasible or on a bound."""
        g = float(self.gamma[i, r, v])
        if not self.feasible[i, r, v]:
            return f"{g:.3f} (infeasible)"
        return f"{g:.4f} (ON THE BOUND)" if self._bound(i, r, v) else round(g, 4)

    def _summary_notes(self) -> list[str]:
        if self.on_bound is None or not self.on_bound.any():
            return []
        lo, hi = self.gamma_min, self.gamma_max
        domain = "" if lo is None else f" [{lo:g}, {hi:g}]"
        return [
            f"{int(self.on_bound.sum())} optima lie ON THE BOUND of the gamma domain{domain}: "
            "the true optimum may lie beyond (widen --gamma-min/--gamma-max)"
        ]

    def plot(self, ax: Any = None) -> Any:
        """The figure of this result on one axes per road ``ax``
        (:func:`quartercar.plotting.plot_friction_sweep`)."""
        from quartercar.plotting.base import figure_of
        from quartercar.plotting.design import plot_friction_sweep

        domain = None if self.gamma_min is None else (self.gamma_min, self.gamma_max)
        if ax is None:
            from quartercar.plotting.base import new_figure

            n = len(self.roads)
            _, axes = new_figure(figsize=(4.2 * n, 3.8), ncols=n, sharey=True, squeeze=False)
            ax = axes[0]
        return figure_of(plot_friction_sweep(self, ax, domain=domain))


def run_optimum_task(task: OptimumTask) -> tuple[list[Optimum], float]:
    """The optima of ``task`` (one per road and speed) and ``c1kr`` [N s/m]."""
    model = task.factory(task.params)
    res = sweep(model, roads=task.roads, speeds_kmh=task.speeds_kmh)
    return list(optimize(model, res, [task.weights], task.params.study.travel_limit)), res.c1kr


def _encode(out: tuple[list[Optimum], float]) -> dict[str, np.ndarray]:
    return {"optima": np.array(optima_json(out[0])), "c1kr": np.array(out[1])}


def _decode(record: dict[str, np.ndarray]) -> tuple[list[Optimum], float]:
    return optima_from_json(str(record["optima"])), float(record["c1kr"])


#: How a :func:`run_optimum_task` result is kept in a checkpoint (exactly).
OPTIMUM_TASK_CODEC = (_encode, _decode)


def friction_sweep(
    factory: ModelFactory,
    params: Params,
    frictions: Sequence[float],
    weights: tuple[float, float] = (0.5, 0.5),
    roads: Sequence[Road] | None = None,
    speeds_kmh: Sequence[float] | None = None,
    executor: Executor | None = None,
    checkpoint: Checkpoint | None = None,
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
    checkpoint : quartercar.io.Checkpoint, optional
        Keeps each friction value's optima as they are found, and takes
        those it holds (:func:`quartercar.parallel.run_kept`); its inputs
        must be this call's.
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
    outs = run_kept(run_optimum_task, tasks, executor, checkpoint, OPTIMUM_TASK_CODEC)
    shape = (f.size, len(roads), len(speeds))
    gamma = np.empty(shape)
    gamma_grid = np.empty(shape)
    feasible = np.empty(shape, dtype=bool)
    on_bound = np.empty(shape, dtype=bool)
    for i, (optima, _) in enumerate(outs):
        for o in optima:
            r = [x.name for x in roads].index(o.road)
            v = speeds.index(o.speed_kmh)
            gamma[i, r, v], gamma_grid[i, r, v] = o.gamma, o.gamma_grid
            feasible[i, r, v], on_bound[i, r, v] = o.feasible, o.on_bound
    return FrictionSweep(
        f,
        tuple(r.name for r in roads),
        speeds,
        tuple(weights),
        gamma,
        gamma_grid,
        feasible,
        outs[0][1],
        gamma_min=float(params.study.gamma_min),
        gamma_max=float(params.study.gamma_max),
        on_bound=on_bound,
    )
