"""The spread of the optimum over independent road realisations, with
Student-t intervals (:class:`OptimumSpread`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from quartercar.design.friction import (
    OPTIMUM_TASK_CODEC,
    ModelFactory,
    OptimumTask,
    run_optimum_task,
)
from quartercar.errors import ParameterError
from quartercar.fields import check
from quartercar.io import Checkpoint
from quartercar.parallel import run_kept
from quartercar.parameters.core import Params, Road
from quartercar.results import Result, text_table


@dataclass(frozen=True, repr=False)
class OptimumSpread(Result):
    """The optimum gamma over independent road realisations.

    Attributes
    ----------
    lengths : numpy.ndarray
        Road lengths [m].
    gammas : numpy.ndarray
        Shape ``(n_lengths, n_realisations)``: optimum per realisation [-].
    mean, std : numpy.ndarray
        Per length [-].
    ci_mean : numpy.ndarray
        Shape ``(n_lengths, 2)``: 95 % confidence interval of the mean.
    interval : numpy.ndarray
        Shape ``(n_lengths, 2)``: 95 % prediction interval of one
        realisation's optimum (``mean +- t s sqrt(1 + 1/N)``).
    gamma_min, gamma_max : float or None
        The study's gamma domain [-] (its bounds are drawn in the figure).
    """

    road: str
    speed_kmh: float
    weights: tuple[float, float]
    lengths: np.ndarray
    gammas: np.ndarray
    mean: np.ndarray
    std: np.ndarray
    ci_mean: np.ndarray
    interval: np.ndarray
    gamma_min: float | None = None
    gamma_max: float | None = None

    def table(self) -> list[dict[str, Any]]:
        """One row per road length: the mean and std of gamma*, both 95 % intervals."""
        return [
            {"lengths": float(length), "mean": float(m), "std": float(sd),
             "ci_mean": [float(lo), float(hi)], "interval": [float(a), float(b)]}
            for length, m, sd, (lo, hi), (a, b) in zip(
                self.lengths, self.mean, self.std, self.ci_mean, self.interval, strict=True
            )
        ]  # fmt: skip

    def _summary_head(self) -> list[str]:
        return [
            f"non-linear model, road {self.road}, {self.speed_kmh:g} km/h, "
            f"{self.gammas.shape[1]} realisations per length"
        ]

    def _summary_body(self) -> str:
        rows = [
            [r["lengths"], round(r["mean"], 4), r["std"], "{:.3f}..{:.3f}".format(*r["ci_mean"]),
             "{:.3f}..{:.3f}".format(*r["interval"])]
            for r in self.table()
        ]  # fmt: skip
        heads = ["length m", "mean gamma*", "std", "95% CI of mean", "95% one road"]
        return text_table(heads, rows)

    def plot(self, ax: Any = None) -> Any:
        """The figure of this result on ``ax`` (:func:`quartercar.plotting.plot_spread`)."""
        from quartercar.plotting.base import figure_of, new_figure
        from quartercar.plotting.design import plot_spread

        if ax is None:
            _, ax = new_figure(figsize=(6.5, 4.2))
        domain = None if self.gamma_min is None else (self.gamma_min, self.gamma_max)
        return figure_of(plot_spread(self, ax, domain=domain))


def optimum_spread(
    factory: ModelFactory,
    params: Params,
    road: Road,
    speed_kmh: float,
    lengths: Sequence[float],
    n_realisations: int = 8,
    weights: tuple[float, float] = (0.5, 0.5),
    executor: Executor | None = None,
    first_seed: int = 1,
    checkpoint: Checkpoint | None = None,
) -> OptimumSpread:
    """Mean and 95 % intervals of gamma* over independent road realisations.

    Parameters
    ----------
    factory : callable
        ``factory(params)`` returns the ResponseModel (e.g.
        ``functools.partial(make_model, "nonlinear")``); each realisation is
        ``road`` with its own length and seed.
    lengths : sequence of float
        Road lengths [m].
    n_realisations : int
        Independent seeds ``first_seed ... first_seed + N - 1`` (>= 2).
    params : Params
        The vehicle and the study (the gamma grid, the travel limit).
    road : Road
        The random road (class and band; its seed is replaced).
    speed_kmh : float
        Speed [km/h].
    weights : (float, float)
        ``(w_k, w_b)``, summing to 1.
    executor : concurrent.futures.Executor, optional
        Runs the realisations in parallel (results do not depend on it).
    first_seed : int
        Seed of the first realisation.
    checkpoint : quartercar.io.Checkpoint, optional
        Keeps each realisation's optimum as it is found, and takes those it
        holds (:func:`quartercar.parallel.run_kept`); its inputs must be this
        call's.
    """
    from scipy.stats import t as student_t

    if (
        isinstance(n_realisations, bool)
        or not isinstance(n_realisations, int)
        or (n_realisations < 2)
    ):
        raise ParameterError(f"n_realisations must be an integer >= 2, got {n_realisations!r}")
    ls = np.asarray(lengths, dtype=float)
    if ls.ndim != 1 or ls.size == 0 or not np.all(np.isfinite(ls)) or np.any(ls <= 0):
        raise ParameterError(f"lengths must be positive road lengths [m], got {lengths!r}")
    (pair,) = check("study.weights", [weights])
    speed = check("run.speed_kmh", speed_kmh)
    tasks = [
        OptimumTask(
            factory,
            params,
            (replace(road, seed=first_seed + k, length=float(length)),),
            (speed,),
            pair,
        )
        for length in ls
        for k in range(n_realisations)
    ]
    outs = run_kept(run_optimum_task, tasks, executor, checkpoint, OPTIMUM_TASK_CODEC)
    g = np.array([o[0][0].gamma for o in outs]).reshape(ls.size, n_realisations)
    mean = g.mean(axis=1)
    std = g.std(axis=1, ddof=1)
    tq = student_t.ppf(0.975, n_realisations - 1)
    half_mean = tq * std / math.sqrt(n_realisations)
    half_pred = tq * std * math.sqrt(1 + 1 / n_realisations)
    return OptimumSpread(
        road.name,
        float(speed_kmh),
        tuple(weights),
        ls,
        g,
        mean,
        std,
        np.stack([mean - half_mean, mean + half_mean], axis=1),
        np.stack([mean - half_pred, mean + half_pred], axis=1),
        gamma_min=float(params.study.gamma_min),
        gamma_max=float(params.study.gamma_max),
    )
