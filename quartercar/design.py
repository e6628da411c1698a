"""Design studies beyond the paper: Pareto fronts, friction sweeps, confidence.

Each study calls the same sweep and NLP as the paper's procedure
(:mod:`quartercar.optimize`) and returns a result object that states its
units; plotting functions import matplotlib lazily.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .errors import ParameterError
from .optimize import Optimum, SigmaModel, optimize, sweep
from .parallel import run_all
from .parameters import Params, Road, Study

__all__ = [
    "ParetoFront",
    "pareto_front",
    "plot_pareto",
    "FrictionSweep",
    "friction_sweep",
    "plot_friction_sweep",
    "OptimumSpread",
    "optimum_spread",
    "plot_spread",
]


@dataclass(frozen=True)
class ParetoFront:
    """sigma_a against sigma_F traced over gamma, with the optima of many weights.

    Attributes
    ----------
    model : str
    road : str
    speed_kmh : float
        [km/h]
    gammas : numpy.ndarray
        Relative damping [-] of the trace.
    sigma_a : numpy.ndarray
        [m/s^2] along the trace.
    sigma_F : numpy.ndarray
        [N] along the trace.
    optima : list of Optimum
        One per weight pair ``(w_k, 1 - w_k)``.
    """

    model: str
    road: str
    speed_kmh: float
    gammas: np.ndarray
    sigma_a: np.ndarray
    sigma_F: np.ndarray
    optima: list[Optimum]

    def record(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {
            "model": self.model,
            "road": self.road,
            "speed_kmh": self.speed_kmh,
            "gamma": self.gammas.tolist(),
            "sigma_a": self.sigma_a.tolist(),
            "sigma_F": self.sigma_F.tolist(),
            "optima": [o.record() for o in self.optima],
        }


def pareto_front(
    model: SigmaModel,
    params: Params,
    road: Road,
    speed_kmh: float,
    n_weights: int = 11,
    study: Study | None = None,
) -> ParetoFront:
    """The comfort-safety trade-off at one road and speed.

    Parameters
    ----------
    model : SigmaModel
    params : Params
    road : Road
    speed_kmh : float
        [km/h]
    n_weights : int
        Number of weight pairs ``w_k = 0 ... 1``, ``w_b = 1 - w_k``.
    study : Study, optional
        gamma grid (default ``params.study``).
    """
    if isinstance(n_weights, bool) or not isinstance(n_weights, int) or n_weights < 2:
        raise ParameterError(f"n_weights must be an integer >= 2, got {n_weights!r}")
    study = study or params.study
    res = sweep(model, params, roads=[road], speeds_kmh=[speed_kmh], study=study)
    wk = np.linspace(0.0, 1.0, n_weights)
    weights = [(float(a), float(1.0 - a)) for a in wk]
    optima = optimize(model, res, weights, study.travel_limit, params)
    s = res.sigma[0, 0]
    return ParetoFront(
        model.name, road.name, float(speed_kmh), res.gammas, s[:, 0], s[:, 1], optima
    )


def plot_pareto(fronts: Sequence[ParetoFront], ax: Any = None) -> Any:
    """sigma_F against sigma_a for each front, optima marked and labelled by w_k."""
    if ax is None:
        from .plotting import new_figure

        _, ax = new_figure(figsize=(6.5, 4.5))
    for front, style in zip(fronts, ("-", "--", "-.", ":") * 4, strict=False):
        (line,) = ax.plot(
            front.sigma_a,
            front.sigma_F,
            style,
            label=f"{front.model}, road {front.road}, {front.speed_kmh:g} km/h",
        )
        xs = [o.sigma_a for o in front.optima]
        ys = [o.sigma_F for o in front.optima]
        ax.plot(xs, ys, "o", color=line.get_color(), ms=4)
        for o, dy in ((front.optima[0], -12), (front.optima[-1], 6)):
            ax.annotate(
                f"$w_k$={o.weights[0]:g}",
                (o.sigma_a, o.sigma_F),
                fontsize=7,
                xytext=(6, dy),
                textcoords="offset points",
                color=line.get_color(),
            )
        for g_mark in (front.gammas[0], front.gammas[len(front.gammas) // 2], front.gammas[-1]):
            k = int(np.argmin(np.abs(front.gammas - g_mark)))
            ax.annotate(
                f"$\\gamma$={front.gammas[k]:.2f}",
                (front.sigma_a[k], front.sigma_F[k]),
                fontsize=7,
                xytext=(4, -10),
                textcoords="offset points",
                color="0.3",
            )
    ax.set_xlabel(r"$\sigma_a$ [m/s$^2$]")
    ax.set_ylabel(r"$\sigma_F$ [N]")
    ax.set_title("Comfort-safety trade-off over $\\gamma$ (dots: optima of $Q_z$)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return ax


ModelFactory = Callable[..., SigmaModel]


@dataclass(frozen=True)
class FrictionSweep:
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

    def record(self) -> dict[str, Any]:
        """JSON-ready dict."""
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


def _run_case(task: tuple) -> tuple[list[Optimum], float]:
    factory, params, kwargs, roads, speeds, study, weights = task
    model = factory(params, **kwargs)
    res = sweep(model, params, roads=roads, speeds_kmh=speeds, study=study)
    return optimize(model, res, [weights], study.travel_limit, params), res.c1kr


def friction_sweep(
    factory: ModelFactory,
    params: Params,
    frictions: Sequence[float],
    weights: tuple[float, float] = (0.5, 0.5),
    roads: Sequence[Road] | None = None,
    speeds_kmh: Sequence[float] | None = None,
    study: Study | None = None,
    executor: Executor | None = None,
) -> FrictionSweep:
    """Optimum gamma for each friction force F_T [N], road and speed.

    Parameters
    ----------
    factory : callable
        ``factory(params, friction=F_T)`` returns the (non-linear) SigmaModel,
        e.g. ``functools.partial(make_model, "nonlinear")``.
    params : Params
    frictions : sequence of float
        F_T values [N], non-negative.
    weights : (float, float)
    roads, speeds_kmh, study : optional
        Defaults from ``params.study``.
    executor : concurrent.futures.Executor, optional
        Runs the friction values in parallel (results do not depend on it).
    """
    f = np.asarray(frictions, dtype=float)
    if f.ndim != 1 or f.size == 0 or not np.all(np.isfinite(f)) or np.any(f < 0):
        raise ParameterError(f"frictions must be non-negative finite forces [N], got {frictions!r}")
    study = study or params.study
    Study(weights=(tuple(weights),))
    roads = tuple(roads or [params.road.with_class(r) for r in study.roads])
    speeds = tuple(float(v) for v in (speeds_kmh or study.speeds_kmh))
    tasks = [
        (factory, params, {"friction": float(x)}, roads, speeds, study, tuple(weights)) for x in f
    ]
    outs = run_all(_run_case, tasks, executor)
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


def plot_friction_sweep(fs: FrictionSweep, axes: Any = None) -> Any:
    """gamma* against F_T, one panel per road, one line per speed."""
    if axes is None:
        from .plotting import new_figure

        _, axes = new_figure(figsize=(4 * len(fs.roads), 3.6), ncols=len(fs.roads), sharey=True)
    axes = np.atleast_1d(axes)
    for r, (ax, road) in enumerate(zip(axes, fs.roads, strict=True)):
        for v, speed in enumerate(fs.speeds_kmh):
            ok = fs.feasible[:, r, v]
            (line,) = ax.plot(fs.friction, fs.gamma[:, r, v], "-", label=f"{speed:g} km/h")
            if not ok.all():
                ax.plot(fs.friction[~ok], fs.gamma[~ok, r, v], "x", color=line.get_color())
        ax.set_title(f"road {road}")
        ax.set_xlabel(r"dry friction $F_T$ [N]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(r"optimum $\gamma^*$ [-]")
    axes[-1].legend(fontsize=8, title=f"w = {fs.weights[0]:g}/{fs.weights[1]:g}")
    return axes


@dataclass(frozen=True)
class OptimumSpread:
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

    def record(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {
            k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in self.__dict__.items()
        }


def optimum_spread(
    factory: ModelFactory,
    params: Params,
    road: Road,
    speed_kmh: float,
    lengths: Sequence[float],
    n_realisations: int = 8,
    weights: tuple[float, float] = (0.5, 0.5),
    study: Study | None = None,
    executor: Executor | None = None,
    first_seed: int = 1,
) -> OptimumSpread:
    """Mean and 95 % intervals of gamma* over independent road realisations.

    Parameters
    ----------
    factory : callable
        ``factory(params, length=L)`` returns the SigmaModel for a road of
        length L [m] (the seed comes from ``road.seed``).
    lengths : sequence of float
        Road lengths [m].
    n_realisations : int
        Independent seeds ``first_seed ... first_seed + N - 1`` (>= 2).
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
    study = study or params.study
    tasks = []
    for length in ls:
        for k in range(n_realisations):
            rd = replace(road, seed=first_seed + k, length=float(length))
            tasks.append(
                (
                    factory,
                    replace(params, road=rd),
                    {"length": float(length)},
                    [rd],
                    [float(speed_kmh)],
                    study,
                    tuple(weights),
                )
            )
    outs = run_all(_run_case, tasks, executor)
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
    )


def plot_spread(spread: OptimumSpread, ax: Any = None) -> Any:
    """gamma* per realisation, mean and 95 % intervals against road length."""
    if ax is None:
        from .plotting import new_figure

        _, ax = new_figure(figsize=(6, 4))
    for j in range(spread.gammas.shape[1]):
        ax.plot(spread.lengths, spread.gammas[:, j], ".", color="0.6", ms=4)
    ax.plot(spread.lengths, spread.mean, "k-", label="mean")
    ax.fill_between(
        spread.lengths,
        spread.interval[:, 0],
        spread.interval[:, 1],
        alpha=0.2,
        label="95 % interval, one realisation",
    )
    ax.fill_between(
        spread.lengths,
        spread.ci_mean[:, 0],
        spread.ci_mean[:, 1],
        alpha=0.4,
        label="95 % CI of the mean",
    )
    ax.set_xscale("log")
    ax.set_xlabel("road length [m]")
    ax.set_ylabel(r"optimum $\gamma^*$ [-]")
    ax.set_title(
        f"road {spread.road}, {spread.speed_kmh:g} km/h, {spread.gammas.shape[1]} realisations"
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return ax
