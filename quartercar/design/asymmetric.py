"""Asymmetric damper: optimum relative damping and rebound/compression ratio.

The paper's announced next stage, for the non-linear model: the damper's
slope is ``c1 kappa_c`` in compression and ``c1 kappa_r`` in rebound
(``compression_factor``, ``rebound_factor`` of
:class:`~quartercar.parameters.NonlinearParams`), and both ``gamma`` and the
ratio ``r = kappa_r / kappa_c`` are design variables.

Parameterisation
----------------
``kappa_c = 2 / (1 + r)``, ``kappa_r = 2 r / (1 + r)``: the mean of the two
slopes stays ``c1 = gamma c1kr`` (``c1kr`` of the linear model, as
everywhere), so ``gamma`` keeps its meaning and ``r = 1`` is the symmetric
damper of the paper. The NLP works in ``s = ln r`` (the ratio's bounds
``(0.25, 4)`` become a symmetric interval), and the grid is geometric in
``r``, so "one grid cell" is a step in ``gamma`` and a step in ``ln r``.

Objective
---------
The same Qz (eq. 8-12) for one road and speed, under the same travel
constraint ``6 sigma_uz <= r_zg``. Normalisation (``normalisation=``):

* ``"symmetric"`` (default): the constants of the symmetric damper's sweep
  over the gamma grid (``r = 1``), i.e. exactly those of the one-variable
  problem of :mod:`quartercar.optimize` for this case, so the two Qz are
  comparable and ``Qz(gamma, r = 1)`` is the paper's Qz;
* ``"domain"``: the same rule applied to the whole 2-D design domain
  (maxima and minimum over the ``(gamma, r)`` grid).

In both, the WP shifts ``min sigma_u`` run over every speed of the study
(``study.speeds_kmh``, from the symmetric sweeps at the other speeds), as the
paper defines them and as every other study computes them: Qz at one speed
depends on the speeds studied together.

Solution
--------
Ipopt (``casadi.nlpsol``) over ``(gamma, s)`` with exact gradients:
``d sigma / d gamma`` and ``d sigma / d s`` from one forward-AD run of the
compiled simulation (:class:`quartercar.response.timedomain.SigmaJet`), memoised per
point; limited-memory Hessian. It starts from the 2-D grid optimum and is
checked against it: within one grid cell and Qz not below the best grid Qz.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

import casadi as ca
import numpy as np

from quartercar.criteria import TRAVEL_FACTOR, Normalisation, normalisation, qz
from quartercar.errors import ParameterError, SolverError
from quartercar.fields import check
from quartercar.io import Checkpoint, raise_pending_interrupt, report
from quartercar.models.nonlinear import NONLINEAR_PARAMS
from quartercar.optimize.nlp import (
    IpoptSettings,
    agrees_with_grid,
    grid_start,
    resolve_travel_limit,
    solve_nlp,
)
from quartercar.parameters.core import Params, Road
from quartercar.parameters.settings import Settings
from quartercar.response.timedomain.callback import MemoisedSigma
from quartercar.response.timedomain.jet import JetDirection, SigmaJet
from quartercar.response.timedomain.run import simulate_sweep
from quartercar.results import NoFigureError, Result, text_table

_IC = NONLINEAR_PARAMS.index("compression_factor")


_IR = NONLINEAR_PARAMS.index("rebound_factor")


def damper_factors(ratio: Any) -> tuple[Any, Any]:
    """``(kappa_c, kappa_r) = (2 / (1 + r), 2 r / (1 + r))`` for ``r = kappa_r / kappa_c``."""
    return 2.0 / (1.0 + ratio), 2.0 * ratio / (1.0 + ratio)


def _slopes(c1: float, ratio: float) -> dict[str, float]:
    """Mean slope ``c1`` [N s/m], the factors and the compression and rebound slopes."""
    kc, kr = damper_factors(ratio)
    return {
        "kappa_c": float(kc),
        "kappa_r": float(kr),
        "c1": c1,
        "c1_compression": c1 * kc,
        "c1_rebound": c1 * kr,
    }


def _check_bounds(ratio_bounds: tuple[float, float]) -> tuple[float, float]:
    lo, hi = (float(v) for v in ratio_bounds)
    if not (0 < lo <= 1.0 <= hi < math.inf) or lo == hi:
        raise ParameterError(
            f"ratio_bounds must be (lo, hi) with 0 < lo <= 1 <= hi, lo < hi, got {ratio_bounds!r}"
        )
    return lo, hi


def _with_ratio(params: Params, ratio: float) -> Params:
    kc, kr = damper_factors(ratio)
    return params.updated(
        {"nonlinear.compression_factor": float(kc), "nonlinear.rebound_factor": float(kr)}
    )


@dataclass(frozen=True, repr=False)
class AsymmetricGrid(Result):
    """Sigma's of the non-linear model on a ``(gamma, r)`` grid for one road and speed.

    Attributes
    ----------
    gammas : numpy.ndarray
        Relative damping grid [-] (``c1 = gamma c1kr`` is the mean slope).
    ratios : numpy.ndarray
        Rebound/compression ratios ``r`` [-], geometric, holding 1.
    sigma : numpy.ndarray
        Shape ``(n_gamma, n_ratio, 3)``: sigma_a [m/s^2], sigma_F [N], sigma_uz [m].
    norm : Normalisation
        The constants of the chosen normalisation.
    qz : numpy.ndarray
        Qz [%] on the grid, shape ``(n_gamma, n_ratio)``.
    feasible : numpy.ndarray
        ``6 sigma_uz <= r_zg`` on the grid.
    road, speed_kmh, weights, travel_limit, normalisation, friction
        The case.
    """

    gammas: np.ndarray
    ratios: np.ndarray
    sigma: np.ndarray
    norm: Normalisation
    qz: np.ndarray
    feasible: np.ndarray
    road: str
    speed_kmh: float
    weights: tuple[float, float]
    travel_limit: float
    normalisation: str
    friction: float

    def reweighted(self, weights: tuple[float, float]) -> AsymmetricGrid:
        """The same grid with another weight set (Qz recomputed, no simulation)."""
        check("study.weights", [weights])
        w = (float(weights[0]), float(weights[1]))
        q = np.asarray(qz(self.sigma[:, :, 0], self.sigma[:, :, 1], self.norm, w))
        return replace(self, weights=w, qz=q)

    def best(self) -> tuple[int, int]:
        """Indices ``(i_gamma, i_ratio)`` of the best feasible grid point.

        If no point is feasible: the one with the smallest sigma_uz.
        """
        flat, _ = grid_start(self.qz, self.feasible, self.sigma[:, :, 2])
        i, j = np.unravel_index(flat, self.qz.shape)
        return int(i), int(j)

    def plot(self, ax: Any = None) -> Any:
        """The figure of this result (:func:`quartercar.plotting.plot_asymmetric`)."""
        from quartercar.plotting.base import figure_of
        from quartercar.plotting.design import plot_asymmetric

        return figure_of(plot_asymmetric(self, None, ax))


@dataclass(frozen=True, repr=False)
class AsymmetricOptimum(Result):
    """The optimum asymmetric damper for one road, speed and weight set.

    Attributes
    ----------
    gamma : float
        Optimum relative damping [-] (mean slope ``c1 = gamma c1kr``).
    ratio : float
        Optimum rebound/compression ratio ``r = kappa_r / kappa_c`` [-].
    kappa_c, kappa_r : float
        ``2/(1+r)``, ``2r/(1+r)`` [-].
    c1 : float
        Mean slope ``gamma c1kr`` [N s/m].
    c1_compression, c1_rebound : float
        ``kappa_c c1``, ``kappa_r c1`` [N s/m].
    Qz : float
        Objective at the optimum [%].
    gamma_grid, ratio_grid, Qz_grid : float
        Best feasible 2-D grid point and its Qz [%].
    gamma_symmetric, Qz_symmetric : float
        Best symmetric damper (``r = 1``) by the same NLP restricted to
        ``r = 1`` (started from the r = 1 grid column) [-], [%].
    feasible : bool
        Whether ``6 sigma_uz <= r_zg`` can be met on the grid.
    sigma_a, sigma_F, sigma_uz : float
        At the optimum [m/s^2], [N], [m].
    travel_margin : float
        ``r_zg - 6 sigma_uz`` [m].
    solver_status : str
    agrees_with_grid : bool
        Within one grid cell (a gamma step and a ``ln r`` step) of the grid
        optimum, and Qz not below the best grid Qz.
    road, speed_kmh, weights, friction, normalisation
        The case (speed in km/h, friction F_T in N).
    grid : AsymmetricGrid or None
        The grid it was found on (for the figure; not in :meth:`to_dict`).
    """

    road: str
    speed_kmh: float
    weights: tuple[float, float]
    gamma: float
    ratio: float
    kappa_c: float
    kappa_r: float
    c1: float
    c1_compression: float
    c1_rebound: float
    Qz: float
    gamma_grid: float
    ratio_grid: float
    Qz_grid: float
    gamma_symmetric: float
    Qz_symmetric: float
    feasible: bool
    sigma_a: float
    sigma_F: float
    sigma_uz: float
    travel_margin: float
    solver_status: str
    agrees_with_grid: bool
    friction: float
    normalisation: str
    grid: AsymmetricGrid | None = field(default=None, repr=False, compare=False)

    _hidden: ClassVar[tuple[str, ...]] = ("grid",)

    def _summary_head(self) -> list[str]:
        w = self.weights
        return [
            f"non-linear model, road {self.road}, {self.speed_kmh:g} km/h, weights "
            f"{w[0]:g}/{w[1]:g}, F_T = {self.friction:g} N "
            f"({'feasible' if self.feasible else 'INFEASIBLE'}; {self.solver_status})"
        ]

    def _summary_body(self) -> str:
        rows = [
            ["asymmetric (NLP)", round(self.gamma, 4), round(self.ratio, 4), self.c1_compression,
             self.c1_rebound, self.Qz],
            ["asymmetric (grid)", self.gamma_grid, self.ratio_grid, "", "", self.Qz_grid],
            ["symmetric (NLP)", round(self.gamma_symmetric, 4), 1.0, "", "", self.Qz_symmetric],
        ]  # fmt: skip
        heads = ["damper", "gamma", "r = kr/kc", "c1 comp N s/m", "c1 reb N s/m", "Qz %"]
        return text_table(heads, rows)

    def plot(self, ax: Any = None) -> Any:
        """Qz over the grid with this optimum marked (needs :attr:`grid`), on ``ax``.

        Raises
        ------
        NoFigureError
            Without the grid.
        """
        from quartercar.plotting.base import figure_of, new_figure
        from quartercar.plotting.design import plot_asymmetric

        if self.grid is None:
            raise NoFigureError("this AsymmetricOptimum has no grid to draw on")
        if ax is None:
            _, ax = new_figure(figsize=(6.5, 4.5))
        return figure_of(plot_asymmetric(self.grid, self, ax))


def _ratio_grid(ratio_bounds: tuple[float, float], n_ratio: int) -> np.ndarray:
    """Geometric grid over the bounds holding ``r = 1`` (``n_ratio`` odd if symmetric)."""
    lo, hi = _check_bounds(ratio_bounds)
    if isinstance(n_ratio, bool) or not isinstance(n_ratio, int) or n_ratio < 3:
        raise ParameterError(f"n_ratio must be an integer >= 3, got {n_ratio!r}")
    s = np.linspace(math.log(lo), math.log(hi), n_ratio)
    k = int(np.argmin(np.abs(s)))
    s[k] = 0.0  # exactly the symmetric damper
    return np.exp(s)


def _resolve(params: Params, travel_limit: float | None) -> tuple:
    if not isinstance(params, Params):
        raise ParameterError(f"params must be a quartercar Params, got {type(params).__name__}")
    return params.study, resolve_travel_limit(params.study, travel_limit)


def asymmetric_grid(
    params: Params,
    road: Road,
    speed_kmh: float,
    weights: tuple[float, float],
    ratio_bounds: tuple[float, float] = (0.25, 4.0),
    n_ratio: int = 9,
    *,
    travel_limit: float | None = None,
    normalisation_mode: str = "symmetric",
    settings: Settings | None = None,
    checkpoint: Checkpoint | None = None,
) -> AsymmetricGrid:
    """Sigma's and Qz of the non-linear model on the ``(gamma, r)`` grid.

    ``gamma`` on the grid of ``params.study``, ``r`` on ``n_ratio``
    geometric points over ``ratio_bounds`` (holding 1). One road
    realisation shared by every point (common random numbers). The
    numerical ``settings`` are those of :func:`quartercar.simulate`; the
    dry friction is the vehicle's. A ``checkpoint``
    (:class:`quartercar.io.Checkpoint`, whose inputs must be this call's)
    keeps each ``r`` column once simulated and takes those it holds.
    """
    study, r_zg = _resolve(params, travel_limit)
    if normalisation_mode not in ("symmetric", "domain"):
        raise ParameterError(
            f"normalisation must be 'symmetric' or 'domain', got {normalisation_mode!r}"
        )
    check("study.weights", [weights])
    gammas = np.asarray(study.gammas, dtype=float)
    ratios = _ratio_grid(ratio_bounds, n_ratio)
    f_t = float(params.nonlinear.friction)
    sigma = np.empty((gammas.size, ratios.size, 3))
    for j, r in enumerate(ratios):
        report(j, ratios.size, f"r = {r:.3g}")
        kept = None if checkpoint is None else checkpoint.load(f"ratio-{j}")
        if kept is not None:
            sigma[:, j] = kept["sigma"]
            continue
        sigma[:, j] = simulate_sweep(
            _with_ratio(params, float(r)),
            road,
            speed_kmh,
            gammas,
            model="nonlinear",
            settings=settings,
        )
        raise_pending_interrupt()  # one the compiled simulation swallowed
        if checkpoint is not None:
            checkpoint.save(f"ratio-{j}", {"sigma": sigma[:, j]})
    report(ratios.size, ratios.size, "grid done")
    k = int(np.flatnonzero(ratios == 1.0)[0])
    norm = _normalisation(
        sigma, k, _other_speeds(params, road, speed_kmh, gammas, settings), normalisation_mode
    )
    q = qz(sigma[:, :, 0], sigma[:, :, 1], norm, weights)
    return AsymmetricGrid(
        gammas=gammas,
        ratios=ratios,
        sigma=sigma,
        norm=norm,
        qz=np.asarray(q),
        feasible=TRAVEL_FACTOR * sigma[:, :, 2] <= r_zg,
        road=road.name,
        speed_kmh=float(speed_kmh),
        weights=(float(weights[0]), float(weights[1])),
        travel_limit=r_zg,
        normalisation=normalisation_mode,
        friction=f_t,
    )


def _other_speeds(
    params: Params,
    road: Road,
    speed_kmh: float,
    gammas: np.ndarray,
    settings: Settings | None,
) -> np.ndarray:
    """Sigma's of the symmetric damper at the study's other speeds, ``(n_other, n_gamma, 3)``."""
    others = [v for v in params.study.speeds_kmh if v != float(speed_kmh)]
    sym = _with_ratio(params, 1.0)
    out = [
        simulate_sweep(sym, road, v, gammas, model="nonlinear", settings=settings) for v in others
    ]
    return np.asarray(out, dtype=float).reshape(len(others), gammas.size, 3)


def _normalisation(sigma: np.ndarray, k: int, others: np.ndarray, mode: str) -> Normalisation:
    """Eq. 8-11 constants at this speed, the WP shifts over every speed of the study.

    ``sigma`` is the ``(n_gamma, n_ratio, 3)`` grid at this speed, ``k`` the
    column of ``r = 1`` and ``others`` the symmetric sweeps at the study's
    other speeds. The maxima are this speed's (of the ``r = 1`` column, or of
    the whole grid for ``"domain"``); the shifts ``min sigma_u`` also run over
    the other speeds (the paper's "minimum over all V"), as in
    :func:`quartercar.criteria.normalisation` of a sweep.
    """
    if mode == "symmetric":
        here_a, here_f = sigma[:, k, 0], sigma[:, k, 1]
    else:
        here_a, here_f = sigma[:, :, 0].ravel(), sigma[:, :, 1].ravel()
    (norm,) = normalisation(here_a[None, :], here_f[None, :])
    if others.shape[0] == 0:
        return norm
    rest = normalisation(others[:, :, 0], others[:, :, 1])[0]
    return replace(
        norm, shift_a=min(norm.shift_a, rest.shift_a), shift_F=min(norm.shift_F, rest.shift_F)
    )


class _AsymmetricSigma(MemoisedSigma):
    """``(gamma, s = ln r) -> sigma's`` with the 3x2 Jacobian by forward AD (memoised)."""

    n_x = 2

    def __init__(self, jet: SigmaJet) -> None:
        self._jet = jet
        MemoisedSigma.__init__(self, "sigma_asym")

    def compute(self, x: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
        gamma, s = x
        r = math.exp(s)
        p = self._jet.p.copy()
        p[_IC], p[_IR] = damper_factors(r)
        dp = np.zeros_like(p)
        dk = 2.0 * r / (1.0 + r) ** 2  # d kappa_r / ds = -d kappa_c / ds
        dp[_IC], dp[_IR] = -dk, dk
        sig, dg, ds, _ = self._jet.evaluate(gamma, JetDirection(dp), p=p)
        return sig, np.column_stack([dg, ds])


def _as_function(fn: _AsymmetricSigma) -> ca.Function:
    """``(x, p) -> sigma's`` (``p`` empty) over the callback, as the NLP driver takes it."""
    x = ca.MX.sym("x", 2)
    p = ca.MX.sym("p", 0)
    return ca.Function("sigma_asym_x", [x, p], [fn(x)], ["x", "p"], ["sigma"])


def _solve(
    fn: ca.Function,
    grid: AsymmetricGrid,
    bounds: tuple[list[float], list[float]],
    x0: list[float],
    objective: str,
    settings: IpoptSettings,
) -> tuple[np.ndarray, str]:
    """One solve of the shared NLP driver over ``(gamma, ln r)``."""
    return solve_nlp(
        fn,
        np.zeros(0),
        grid.norm,
        grid.weights,
        grid.travel_limit,
        bounds[0],
        bounds[1],
        x0,
        "limited-memory",
        settings,
        objective,
    )


def _symmetric_optimum(
    fn: ca.Function,
    cb: _AsymmetricSigma,
    grid: AsymmetricGrid,
    bounds: tuple,
    settings: IpoptSettings,
) -> tuple[float, float]:
    """``(gamma, Qz)`` of the best symmetric damper (r = 1) on the same normalisation."""
    k = int(np.flatnonzero(grid.ratios == 1.0)[0])
    if not grid.feasible[:, k].any():
        return math.nan, math.nan
    i_sym, _ = grid_start(grid.qz[:, k], grid.feasible[:, k], grid.sigma[:, k, 2])
    lbx, ubx = bounds
    x_sym, _ = _solve(
        fn, grid, ([lbx[0], 0.0], [ubx[0], 0.0]), [float(grid.gammas[i_sym]), 0.0], "qz", settings
    )
    sig = cb.values(x_sym)[0]
    return float(x_sym[0]), float(qz(sig[0], sig[1], grid.norm, grid.weights))


def optimize_asymmetric(
    params: Params,
    road: Road,
    speed_kmh: float,
    weights: tuple[float, float],
    ratio_bounds: tuple[float, float] = (0.25, 4.0),
    n_ratio: int = 9,
    *,
    travel_limit: float | None = None,
    normalisation_mode: str = "symmetric",
    settings: Settings | None = None,
    ipopt: IpoptSettings = IpoptSettings(),
    grid: AsymmetricGrid | None = None,
) -> tuple[AsymmetricOptimum, AsymmetricGrid]:
    """The optimum ``(gamma, r)`` of the non-linear model, and the 2-D grid that checks it.

    Parameters
    ----------
    params : Params
        The vehicle (its dry friction included) and the study (the gamma
        grid and bounds, the other speeds of the normalisation).
    road : Road
        A random road (realised over its ``length`` with its ``seed``).
    speed_kmh : float
        [km/h]
    weights : (float, float)
        ``(w_k, w_b)``.
    ratio_bounds : (float, float)
        Bounds of ``r = kappa_r / kappa_c`` [-], holding 1.
    n_ratio : int
        Points of the geometric ``r`` grid.
    travel_limit : float, optional
        ``r_zg`` [m] (default ``params.study.travel_limit``).
    normalisation_mode : {"symmetric", "domain"}
        See the module docstring.
    settings : Settings, optional
        The numerical settings of the simulations.
    ipopt : IpoptSettings
        Ipopt's settings.
    grid : AsymmetricGrid, optional
        A grid already computed with these arguments.

    Raises
    ------
    SolverError
        If Ipopt fails.
    """
    _, r_zg = _resolve(params, travel_limit)
    if grid is None:
        grid = asymmetric_grid(
            params, road, speed_kmh, weights, ratio_bounds, n_ratio,
            travel_limit=r_zg, normalisation_mode=normalisation_mode, settings=settings,
        )  # fmt: skip
    jet = SigmaJet(params, road, speed_kmh, model="nonlinear", settings=settings)
    cb = _AsymmetricSigma(jet)
    fn = _as_function(cb)
    g, r = grid.gammas, grid.ratios
    i, j = grid.best()
    feasible = bool(grid.feasible.any())
    objective = "qz" if feasible else "travel"
    lo, hi = _check_bounds(ratio_bounds)
    bounds = ([float(g[0]), math.log(lo)], [float(g[-1]), math.log(hi)])
    try:
        x, status = _solve(fn, grid, bounds, [float(g[i]), math.log(r[j])], objective, ipopt)
        if feasible:
            gamma_sym, qz_sym = _symmetric_optimum(fn, cb, grid, bounds, ipopt)
        else:
            gamma_sym, qz_sym = math.nan, math.nan
    except SolverError as exc:
        raise SolverError(
            f"{exc} (asymmetric damper, road {grid.road}, {speed_kmh:g} km/h); "
            f"grid optimum gamma = {g[i]:.3f}, r = {r[j]:.3f}"
        ) from None
    sig = cb.values(x)[0]
    q = float(qz(sig[0], sig[1], grid.norm, grid.weights))
    gamma, ratio = float(x[0]), math.exp(float(x[1]))
    dg = float(np.max(np.diff(g))) if g.size > 1 else 0.0
    ds = float(np.max(np.diff(np.log(r))))
    agrees = agrees_with_grid(
        [gamma, math.log(ratio)],
        [g[i], math.log(r[j])],
        [dg, ds],
        q,
        float(grid.qz[i, j]),
        feasible,
    )
    opt = AsymmetricOptimum(
        road=grid.road,
        speed_kmh=float(speed_kmh),
        weights=grid.weights,
        gamma=gamma,
        ratio=ratio,
        **_slopes(gamma * jet.c1kr, ratio),
        Qz=q,
        gamma_grid=float(g[i]),
        ratio_grid=float(r[j]),
        Qz_grid=float(grid.qz[i, j]),
        gamma_symmetric=gamma_sym,
        Qz_symmetric=qz_sym,
        feasible=feasible,
        sigma_a=float(sig[0]),
        sigma_F=float(sig[1]),
        sigma_uz=float(sig[2]),
        travel_margin=float(r_zg - TRAVEL_FACTOR * sig[2]),
        solver_status=status,
        agrees_with_grid=bool(agrees),
        friction=grid.friction,
        normalisation=grid.normalisation,
        grid=grid,
    )
    return opt, grid
