"""The optimum per road, speed and weight set: best feasible grid point and
Ipopt NLP, each checking the other (:class:`Optimum`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from quartercar.criteria import TRAVEL_FACTOR, qz
from quartercar.errors import SolverError
from quartercar.optimize.nlp import QZ_TOLERANCE, IpoptSettings, resolve_travel_limit, solve_nlp
from quartercar.optimize.sweep import SweepResult
from quartercar.parameters.core import Params, Study
from quartercar.response.base import ResponseModel


@dataclass(frozen=True)
class Optimum:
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
    friction: float | None = field(default=None)

    def record(self) -> dict[str, Any]:
        """A JSON-ready dict (SI units, speed in km/h)."""
        d = asdict(self)
        d["weights"] = list(self.weights)
        return d


def optimize(
    model: ResponseModel,
    result: SweepResult,
    weights: Sequence[tuple[float, float]] | None = None,
    travel_limit: float | None = None,
    params: Params | None = None,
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
    params : Params, optional
        Source of the defaults (the model's ``params`` if omitted).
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
    params = params or model.params  # type: ignore[attr-defined]
    weights = tuple(tuple(w) for w in (weights or params.study.weights))
    Study(weights=weights)  # validates the weight sets
    r_zg = resolve_travel_limit(params.study, travel_limit)
    g = result.gammas
    step = float(np.max(np.diff(g))) if len(g) > 1 else 0.0
    bounds = (float(g[0]), float(g[-1]))
    out: list[Optimum] = []
    for i, road in enumerate(result.roads):
        norms = result.normalisations(i)
        for j, v in enumerate(result.speeds_kmh):
            s = result.sigma[i, j]
            fn, p, hess = model.function(road, v)
            make_jet = getattr(model, "jet_function", None)
            jet = make_jet() if make_jet is not None else None
            feasible_grid = TRAVEL_FACTOR * s[:, 2] <= r_zg
            for w in weights:
                q_grid = qz(s[:, 0], s[:, 1], norms[j], w)
                if feasible_grid.any():
                    k = int(np.argmax(np.where(feasible_grid, q_grid, -np.inf)))
                    objective = "qz"
                else:
                    k = int(np.argmin(s[:, 2]))
                    objective = "travel"
                try:
                    gamma, status = solve_nlp(
                        fn,
                        p,
                        norms[j],
                        w,
                        r_zg,
                        bounds,
                        float(g[k]),
                        hess,
                        settings,
                        objective,
                        jet,
                    )
                except SolverError as exc:
                    raise SolverError(
                        f"{exc} (road {road.name}, {v:g} km/h, weights {w}); "
                        f"grid optimum gamma = {g[k]:.3f}"
                    ) from None
                sig = np.asarray(fn(gamma, p)).ravel()
                q = float(qz(sig[0], sig[1], norms[j], w))
                margin = r_zg - TRAVEL_FACTOR * sig[2]
                feasible = objective == "qz"
                agrees = abs(gamma - g[k]) <= step * (1 + 1e-9) and (
                    not feasible or q >= q_grid[k] - QZ_TOLERANCE
                )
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
                    )
                )
    return out
