"""The optimum per road, speed and weight set: best feasible grid point and
Ipopt NLP, each checking the other (:class:`Optimum`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from quartercar.criteria import BOUND_TOL, TRAVEL_FACTOR, qz, travel_active
from quartercar.errors import SolverError
from quartercar.optimize.nlp import (
    IpoptSettings,
    agrees_with_grid,
    grid_start,
    interpolated_start,
    resolve_travel_limit,
    solve_nlp,
)
from quartercar.optimize.sweep import SweepResult
from quartercar.parallel import run_all
from quartercar.parameters.core import Study
from quartercar.response.base import ResponseModel
from quartercar.units import Result


@dataclass(frozen=True, repr=False)
class Optimum(Result):
    """The optimum damping for one road, speed and weight set.

    Attributes
    ----------
    road : str
    speed_kmh : float
        [km/h]
    weights : tuple of float
        ``(w_k, w_b)``.
    gamma : float
        NLP optimum of the relative damping [-] (or, if infeasible, the gamma
        that comes closest to meeting the travel constraint).
    gamma_grid : float
        Best feasible grid point [-] (closest grid point if infeasible).
    c1 : float
        ``gamma * c1kr`` [N s/m].
    Qz : float
        Objective at ``gamma`` [%].
    Qz_grid : float
        Objective at ``gamma_grid`` [%].
    feasible : bool
        Whether ``6 sigma_uz <= r_zg`` can be met in the gamma domain.
    sigma_a, sigma_F, sigma_uz : float
        Statistics at ``gamma`` [m/s^2], [N], [m].
    travel_margin : float
        ``r_zg - 6 sigma_uz`` at ``gamma`` [m] (negative: violated).
    solver_status : str
        Ipopt's return status.
    agrees_with_grid : bool
        NLP within one grid step of the grid optimum and not below its Qz.
    model : str
        ``"linear"`` or ``"nonlinear"``.
    friction : float
        Dry friction F_T [N] in the model (0 when off or linear).
    on_bound : bool
        The optimum lies on a bound of the gamma domain: the best damping may
        lie outside it (widen the domain to find it).
    """

    road: str
    speed_kmh: float
    weights: tuple[float, float]
    gamma: float
    gamma_grid: float
    c1: float
    Qz: float
    Qz_grid: float
    feasible: bool
    sigma_a: float
    sigma_F: float
    sigma_uz: float
    travel_margin: float
    solver_status: str
    agrees_with_grid: bool
    model: str = "linear"
    friction: float = 0.0
    on_bound: bool = False

    @property
    def has_friction(self) -> bool:
        """Whether the model includes dry friction (``F_T > 0``)."""
        return self.friction > 0

    @property
    def travel_limit(self) -> float:
        """``r_zg`` [m] of the optimisation."""
        return self.travel_margin + TRAVEL_FACTOR * self.sigma_uz

    @property
    def travel_active(self) -> bool:
        """Whether the travel limit decides this (feasible) optimum."""
        return self.feasible and travel_active(self.sigma_uz, self.travel_limit)

    def _extra(self) -> dict[str, Any]:
        return {"has_friction": self.has_friction, "travel_active": self.travel_active}


def optimize(
    model: ResponseModel,
    result: SweepResult,
    weights: Sequence[tuple[float, float]] | None = None,
    travel_limit: float | None = None,
    settings: IpoptSettings = IpoptSettings(),
) -> list[Optimum]:
    """Grid and NLP optimum for every road, speed and weight set of a sweep.

    Parameters
    ----------
    model : ResponseModel
        The model that produced ``result``.
    result : SweepResult
    weights : sequence of (w_k, w_b), optional
        Default: ``params.study.weights``.
    travel_limit : float, optional
        ``r_zg`` [m]; default ``params.study.travel_limit``.
    settings : IpoptSettings

    Returns
    -------
    list of Optimum
        Ordered by road, speed, weight set.

    Raises
    ------
    SolverError
        If Ipopt fails; the message gives its status and the grid optimum.
    """
    params = model.params
    weights = tuple(tuple(w) for w in (weights or params.study.weights))
    Study(weights=weights)  # validates the weight sets
    r_zg = resolve_travel_limit(params.study, travel_limit)
    cases = list(np.ndindex(len(result.roads), len(result.speeds_kmh)))
    executor = model.executor
    if executor is not None and len(cases) > 1:
        # the cases' NLPs run where the sweep ran, each on its own simulations
        worker = model.detached()
        tasks = [(worker, result, i, j, weights, r_zg, settings) for i, j in cases]
        parts = run_all(_case_task, tasks, executor)
    else:
        parts = [_case_optima(model, result, i, j, weights, r_zg, settings) for i, j in cases]
    return [o for part in parts for o in part]


def _case_task(task: tuple) -> list[Optimum]:
    return _case_optima(*task)


def _case_optima(
    model: ResponseModel,
    result: SweepResult,
    i: int,
    j: int,
    weights: tuple[tuple[float, float], ...],
    r_zg: float,
    settings: IpoptSettings,
) -> list[Optimum]:
    """The optima of road ``i`` at speed ``j`` of ``result``, one per weight set."""
    g = result.gammas
    step = float(np.max(np.diff(g))) if len(g) > 1 else 0.0
    bounds = (float(g[0]), float(g[-1]))
    road, v = result.roads[i], result.speeds_kmh[j]
    norm = result.normalisations(i)[j]
    s = result.sigma[i, j]
    fn, p, hess = model.function(road, v)
    jet = model.jet_function()
    warm = False
    if jet is None:  # a simulated model, once swept: a Hessian from the grid
        jet = model.case_jet_function(road, v)
        hess = "exact" if jet is not None else hess
        warm = jet is not None
    feasible_grid = TRAVEL_FACTOR * s[:, 2] <= r_zg
    out: list[Optimum] = []
    for w in weights:
        q_grid = qz(s[:, 0], s[:, 1], norm, w)
        k, objective = grid_start(q_grid, feasible_grid, s[:, 2])
        try:
            x, status = _solve(
                (fn, p, norm, w, r_zg, *bounds), g, s, k, objective, hess, settings, jet, warm
            )
        except SolverError as exc:
            raise SolverError(
                f"{exc} (road {road.name}, {v:g} km/h, weights {w}); "
                f"grid optimum gamma = {g[k]:.3f}"
            ) from None
        gamma = float(x[0])
        sig = np.asarray(fn(gamma, p)).ravel()
        q = float(qz(sig[0], sig[1], norm, w))
        margin = r_zg - TRAVEL_FACTOR * sig[2]
        feasible = objective == "qz"
        agrees = agrees_with_grid(gamma, g[k], step, q, float(q_grid[k]), feasible)
        out.append(
            Optimum(
                road=road.name,
                speed_kmh=v,
                weights=(float(w[0]), float(w[1])),
                gamma=gamma,
                gamma_grid=float(g[k]),
                c1=gamma * result.c1kr,
                Qz=q,
                Qz_grid=float(q_grid[k]),
                feasible=feasible,
                sigma_a=float(sig[0]),
                sigma_F=float(sig[1]),
                sigma_uz=float(sig[2]),
                travel_margin=float(margin),
                solver_status=status,
                agrees_with_grid=bool(agrees),
                model=result.model,
                friction=result.friction,
                on_bound=bool(min(gamma - bounds[0], bounds[1] - gamma) <= BOUND_TOL),
            )
        )
    return out


def _solve(
    problem: tuple,
    g: np.ndarray,
    s: np.ndarray,
    k: int,
    objective: str,
    hess: str,
    settings: IpoptSettings,
    jet: Any,
    warm: bool,
) -> tuple[np.ndarray, str]:
    """Ipopt for one case: warm from the interpolated start, else cold from the grid.

    ``problem`` is ``(fn, p, norm, weights, r_zg, gamma_min, gamma_max)`` of
    :func:`solve_nlp`. With ``warm`` (a simulated model's case jet: exact
    gradient, a Hessian from the grid) and an optimum more than a quarter grid
    step inside the domain, Ipopt starts warm next to it
    (:func:`interpolated_start`; where the travel limit is active around the
    grid optimum, with its multiplier estimated from the grid): a few Newton
    steps, one simulation each. Otherwise, or if that fails, it starts from
    the grid optimum as a cold interior-point solve.
    """
    case_jet = warm  # the jet is a simulated model's, its Hessian from the grid
    norm, w, r_zg, lo, hi = problem[2:]
    x0 = interpolated_start(g, s, k, norm, w, r_zg, objective)
    step = float(g[1] - g[0]) if len(g) > 1 else 0.0
    near = s[max(k - 1, 0) : k + 2, 2]
    inactive = TRAVEL_FACTOR * float(np.max(near)) < (1 - 1e-3) * r_zg
    warm = warm and objective == "qz" and min(x0 - lo, hi - x0) > 0.25 * step
    lam = 0.0
    if warm and not inactive and 0 < k < len(g) - 1:
        # travel limit active: its multiplier from the grid, -f' / g'
        q = qz(s[:, 0], s[:, 1], norm, w) / 100.0
        dq = (q[k + 1] - q[k - 1]) / (2 * step)
        dg = TRAVEL_FACTOR * (s[k + 1, 2] - s[k - 1, 2]) / (2 * step) / r_zg
        lam = float(dq / dg) if dg != 0 else 0.0
    if warm:
        try:
            return solve_nlp(
                *problem, x0, hess, settings, objective, jet, warm=True, lam_g0=max(lam, 0.0)
            )
        except SolverError:
            pass
    if case_jet:
        # the grid's Hessian is for Newton steps next to the optimum; a cold solve
        # (a rough grid, an optimum at a bound) takes Ipopt's own quasi-Newton one
        return solve_nlp(*problem, float(g[k]), "limited-memory", settings, objective, None)
    return solve_nlp(*problem, float(g[k]), hess, settings, objective, jet)
