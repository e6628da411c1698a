"""Optimum damping, found two ways: a grid sweep over gamma and an Ipopt NLP.

The sweep evaluates sigma_a, sigma_F and sigma_uz on the gamma grid for every
road and speed of a study (for the linear model by
:mod:`quartercar.spectral`, for the non-linear one by simulation). The
criteria of :mod:`quartercar.criteria` then give Qz on the grid; the best
feasible grid point is the *grid optimum*.

The NLP maximises the same Qz over the continuous gamma domain,

    max_gamma  Qz(gamma)   s.t.   6 sigma_uz(gamma) <= r_zg,
               gamma_min <= gamma <= gamma_max,

with the normalisation constants taken from the sweep, solved by Ipopt
through ``casadi.nlpsol`` with exact derivatives, started from the grid
optimum. Every NLP optimum is checked against the grid: it must lie within
one grid step of the grid optimum and its Qz must not fall below the best grid
Qz. A case where no gamma of the domain meets the travel constraint is
reported as infeasible, with the gamma that comes closest.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from typing import Any, Protocol

import casadi as ca
import numpy as np

from .criteria import TRAVEL_FACTOR, Normalisation, normalisation, qz
from .errors import ParameterError, SolverError, clear_callback_errors, raise_callback_error
from .models.linear import critical_damping, natural_frequencies
from .parameters import Params, Road, Study
from .spectral import (
    SPECTRAL_PARAMS,
    SpectralSettings,
    sigma_function,
    sigma_jet_function,
    spectral_params,
)

__all__ = [
    "IpoptSettings",
    "LinearSpectral",
    "SigmaModel",
    "SweepResult",
    "Optimum",
    "sweep",
    "optimize",
    "solve_nlp",
    "run_ipopt",
    "resolve_travel_limit",
    "make_model",
]

#: Tolerance [% of Qz] for "the NLP's Qz is not below the best grid Qz".
QZ_TOLERANCE = 1e-6


@dataclass(frozen=True)
class IpoptSettings:
    """Options passed to Ipopt (``casadi.nlpsol(..., "ipopt", opts)``).

    Parameters
    ----------
    tol : float
        Ipopt's convergence tolerance ``tol``.
    max_iter : int
        Iteration limit.
    print_level : int
        Ipopt's verbosity (0 silent, up to 12).
    hessian_approximation : str or None
        ``"exact"`` or ``"limited-memory"``; ``None`` lets the model choose
        (exact for the linear model, limited-memory for simulation).
    """

    tol: float = 1e-10
    max_iter: int = 100
    print_level: int = 0
    hessian_approximation: str | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.tol, (int, float)) and self.tol > 0):
            raise ParameterError(f"IpoptSettings.tol must be positive, got {self.tol!r}")
        if (
            isinstance(self.max_iter, bool)
            or not isinstance(self.max_iter, int)
            or (self.max_iter < 1)
        ):
            raise ParameterError(
                f"IpoptSettings.max_iter must be a positive integer, got {self.max_iter!r}"
            )
        if self.hessian_approximation not in (None, "exact", "limited-memory"):
            raise ParameterError(
                "IpoptSettings.hessian_approximation must be 'exact', 'limited-memory' or None"
            )

    def options(self, default_hessian: str) -> dict[str, Any]:
        """The ``opts`` dictionary given to ``casadi.nlpsol``."""
        return {
            "ipopt.tol": float(self.tol),
            "ipopt.max_iter": int(self.max_iter),
            "ipopt.print_level": int(self.print_level),
            "ipopt.hessian_approximation": self.hessian_approximation or default_hessian,
            "ipopt.bound_relax_factor": 0.0,
            "ipopt.sb": "yes",
            "print_time": False,
            "calc_lam_p": False,
        }


class SigmaModel(Protocol):
    """What the sweep and the NLP need from a model.

    ``name`` is ``"linear"`` or ``"nonlinear"``; ``grid`` returns the sigma's
    on a gamma grid; ``function`` returns a CasADi Function
    ``(gamma, p) -> [sigma_a, sigma_F, sigma_uz]`` with its numeric ``p`` for
    one road and speed, and the Hessian mode Ipopt should use.
    """

    name: str

    def grid(
        self, roads: Sequence[Road], speeds_kmh: Sequence[float], gammas: np.ndarray
    ) -> np.ndarray: ...

    def function(self, road: Road, speed_kmh: float) -> tuple[ca.Function, np.ndarray, str]: ...


class LinearSpectral:
    """The linear model, statistics by spectral quadrature.

    Parameters
    ----------
    params : Params
        Vehicle (and road band settings).
    settings : SpectralSettings
        Quadrature settings.
    weighting : str
        ``"none"``, or ``"iso2631"`` for the W_k-weighted sigma_a.
    """

    name = "linear"

    def __init__(
        self,
        params: Params,
        settings: SpectralSettings = SpectralSettings(),
        weighting: str = "none",
    ) -> None:
        self.params = params
        self.settings = settings
        self.weighting = weighting
        self._fn = sigma_function(settings, weighting)

    def _p(self, road: Road, speed_kmh: float) -> np.ndarray:
        return spectral_params(self.params.vehicle, road, speed_kmh / 3.6)

    def grid(
        self, roads: Sequence[Road], speeds_kmh: Sequence[float], gammas: np.ndarray
    ) -> np.ndarray:
        """Sigma's, shape ``(n_roads, n_speeds, n_gamma, 3)``, in one batched call."""
        g = np.asarray(gammas, dtype=float)
        cases = [self._p(r, v) for r in roads for v in speeds_kmh]
        n = len(cases) * len(g)
        p_all = np.repeat(np.stack(cases, axis=1), len(g), axis=1)
        g_all = np.tile(g, len(cases))[None, :]
        out = np.asarray(self._fn.map(n)(g_all, p_all)).T
        return out.reshape(len(roads), len(speeds_kmh), len(g), 3)

    def function(self, road: Road, speed_kmh: float) -> tuple[ca.Function, np.ndarray, str]:
        """The spectral sigma Function and its parameters; exact Hessian."""
        return self._fn, self._p(road, speed_kmh), "exact"

    def jet_function(self) -> ca.Function:
        """``(gamma, p) -> (sigma, sigma', sigma'')`` for the NLP's exact derivatives."""
        return sigma_jet_function(self.settings, self.weighting)

    def sensitivity_function(
        self, road: Road, speed_kmh: float
    ) -> tuple[ca.Function, np.ndarray, dict[str, tuple[int | None, float]]]:
        """The sigma Function, its parameters, and where each named one sits.

        ``speed_kmh`` maps to the speed in m/s (scale 1/3.6); friction does
        not enter the linear model.
        """
        idx = {name: i for i, name in enumerate(SPECTRAL_PARAMS)}
        names: dict[str, tuple[int | None, float]] = {
            n: (idx[n], 1.0) for n in ("m1", "m2", "k1", "k2", "c2", "contact_length", "sd0")
        }
        names["speed_kmh"] = (idx["speed"], 1 / 3.6)
        names["friction"] = (None, 1.0)
        return self._fn, self._p(road, speed_kmh), names


@dataclass(frozen=True)
class SweepResult:
    """Sigma's of one model on a gamma grid, for several roads and speeds.

    Attributes
    ----------
    model : str
        ``"linear"`` or ``"nonlinear"``.
    roads : tuple of Road
    speeds_kmh : tuple of float
        Speeds [km/h].
    gammas : numpy.ndarray
        Relative damping grid [-].
    c1kr : float
        Critical damping ``2 m1 omega01`` [N s/m] of the linear model.
    omega01 : float
        Lower undamped natural frequency [rad/s] (``f01 = omega01 / 2 pi`` Hz).
    sigma : numpy.ndarray
        Shape ``(n_roads, n_speeds, n_gamma, 3)``: sigma_a [m/s^2],
        sigma_F [N], sigma_uz [m].
    friction : float or None
        Dry friction F_T [N] of the non-linear model (None for linear).
    """

    model: str
    roads: tuple[Road, ...]
    speeds_kmh: tuple[float, ...]
    gammas: np.ndarray
    c1kr: float
    omega01: float
    sigma: np.ndarray
    friction: float | None = None

    @property
    def c1(self) -> np.ndarray:
        """Damping coefficients of the grid [N s/m]."""
        return self.gammas * self.c1kr

    @property
    def f01(self) -> float:
        """Lower undamped natural frequency [Hz]."""
        return self.omega01 / (2 * math.pi)

    def normalisations(self, road_index: int) -> list[Normalisation]:
        """Normalisation constants (eq. 8-11) per speed for one road."""
        s = self.sigma[road_index]
        return normalisation(s[:, :, 0], s[:, :, 1])

    def records(self) -> list[dict[str, Any]]:
        """One dict per (road, speed, gamma), SI units, speeds in km/h."""
        out = []
        for i, road in enumerate(self.roads):
            for j, v in enumerate(self.speeds_kmh):
                for k, g in enumerate(self.gammas):
                    sa, sf, su = self.sigma[i, j, k]
                    out.append(
                        {
                            "road": road.name,
                            "speed_kmh": v,
                            "gamma": float(g),
                            "c1": float(g * self.c1kr),
                            "sigma_a": float(sa),
                            "sigma_F": float(sf),
                            "sigma_uz": float(su),
                        }
                    )
        return out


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


def _gammas(study: Study) -> np.ndarray:
    return np.asarray(study.gammas, dtype=float)


def sweep(
    model: SigmaModel,
    params: Params,
    roads: Sequence[Road] | None = None,
    speeds_kmh: Sequence[float] | None = None,
    study: Study | None = None,
) -> SweepResult:
    """Sigma's on the gamma grid of ``study`` for every road and speed.

    Parameters
    ----------
    model : SigmaModel
        E.g. :class:`LinearSpectral`.
    params : Params
    roads : sequence of Road, optional
        Default: ``study.roads`` with ``params.road``'s band settings.
    speeds_kmh : sequence of float, optional
        Default: ``study.speeds_kmh``.
    study : Study, optional
        Default: ``params.study``.
    """
    study = study or params.study
    if roads is None:
        roads = [params.road.with_class(r) for r in study.roads]
    speeds = tuple(float(v) for v in (speeds_kmh if speeds_kmh is not None else study.speeds_kmh))
    for v in speeds:
        if not (math.isfinite(v) and v > 0):
            raise ParameterError(f"speed must be positive and finite [km/h], got {v!r}")
    g = _gammas(study)
    sigma = np.asarray(model.grid(tuple(roads), speeds, g), dtype=float)
    if not np.all(np.isfinite(sigma)):
        from .errors import NumericsError

        raise NumericsError(f"the {model.name} model gave non-finite statistics on the sweep")
    veh = params.vehicle
    return SweepResult(
        model=model.name,
        roads=tuple(roads),
        speeds_kmh=speeds,
        gammas=g,
        c1kr=float(critical_damping(veh.m1, veh.m2, veh.k1, veh.k2)),
        omega01=float(natural_frequencies(veh.m1, veh.m2, veh.k1, veh.k2)[0]),
        sigma=sigma,
        friction=getattr(model, "friction", None),
    )


@lru_cache(maxsize=16)
def _nlp_solver(fn: ca.Function, opts_key: tuple, jet: ca.Function | None = None) -> ca.Function:
    """Ipopt solver over gamma for a sigma Function (built once per Function).

    The parameter vector is ``[p, normalisation (4), w_k, w_b, r_zg, mode]``;
    ``mode = 1`` maximises Qz (eq. 12) under the travel constraint (eq. 13),
    ``mode = 0`` minimises ``6 sigma_uz / r_zg`` (called with the constraint
    bound lifted) to find the gamma closest to feasibility. One solver serves
    both, so its derivatives are generated once.

    With ``jet`` (``(gamma, p) -> (sigma, sigma', sigma'')``), the objective's
    and constraint's exact first and second derivatives follow by the chain
    rule through the three sigma's, and are handed to Ipopt as its gradient,
    Jacobian and Hessian Functions; otherwise CasADi differentiates ``fn``.
    """
    opts = dict(opts_key)
    n_p = fn.size1_in(1)
    sym = ca.SX if fn.is_a("SXFunction") else ca.MX
    gamma = sym.sym("gamma")
    par = sym.sym("par", n_p + 8)
    p = par[:n_p]
    norm = [par[n_p + i] for i in range(4)]
    weights = [par[n_p + 4], par[n_p + 5]]
    r_zg, mode = par[n_p + 6], par[n_p + 7]

    def objective(sig: Any) -> tuple[Any, Any]:
        travel = TRAVEL_FACTOR * sig[2] / r_zg
        f = mode * (-qz(sig[0], sig[1], norm, weights) / 100.0) + (1 - mode) * travel
        return f, travel - 1.0

    if jet is None:
        f, g = objective(fn(gamma, p))
        return ca.nlpsol("quartercar_nlp", "ipopt", {"x": gamma, "p": par, "f": f, "g": g}, opts)
    # chain rule through the three sigma's, built on small symbols first
    s0, s1, s2 = sym.sym("s", 3), sym.sym("ds", 3), sym.sym("d2s", 3)
    chain = []
    for expr in objective(s0):
        grad = ca.gradient(expr, s0)
        hess = ca.hessian(expr, s0)[0]
        chain += [expr, ca.dot(grad, s1), ca.dot(grad, s2) + ca.bilin(hess, s1, s1)]
    rule = ca.Function("nlp_chain_rule", [s0, s1, s2, par], chain)
    f, df, d2f, g, dg, d2g = rule(*jet(gamma, p), par)
    lam_f, lam_g = sym.sym("lam_f"), sym.sym("lam_g")
    opts["grad_f"] = ca.Function("nlp_grad_f", [gamma, par], [f, df], ["x", "p"], ["f", "grad"])
    opts["jac_g"] = ca.Function("nlp_jac_g", [gamma, par], [g, dg], ["x", "p"], ["g", "jac"])
    opts["hess_lag"] = ca.Function(
        "nlp_hess_l",
        [gamma, par, lam_f, lam_g],
        [lam_f * d2f + lam_g * d2g],
        ["x", "p", "lam_f", "lam_g"],
        ["hess"],
    )
    return ca.nlpsol("quartercar_nlp", "ipopt", {"x": gamma, "p": par, "f": f, "g": g}, opts)


def solve_nlp(
    fn: ca.Function,
    p: np.ndarray,
    norm: Normalisation,
    weights: tuple[float, float],
    travel_limit: float,
    bounds: tuple[float, float],
    x0: float,
    hessian: str = "exact",
    settings: IpoptSettings = IpoptSettings(),
    objective: str = "qz",
    jet: ca.Function | None = None,
) -> tuple[float, str]:
    """Solve the NLP for one case; return ``(gamma*, Ipopt return status)``.

    ``objective="qz"`` maximises Qz under the travel constraint;
    ``objective="travel"`` minimises ``6 sigma_uz / r_zg`` (for infeasible
    cases). ``jet``, when the model has one, gives Ipopt the exact
    derivatives by the chain rule (see :func:`_nlp_solver`).

    Raises
    ------
    SolverError
        If Ipopt does not report success.
    """
    if objective not in ("qz", "travel"):
        raise ParameterError(f"objective must be 'qz' or 'travel', got {objective!r}")
    solver = _nlp_solver(fn, tuple(sorted(settings.options(hessian).items())), jet)
    mode = 1.0 if objective == "qz" else 0.0
    par = np.concatenate(
        [
            np.asarray(p, dtype=float).ravel(),
            norm.as_array(),
            np.asarray(weights, dtype=float),
            [travel_limit, mode],
        ]
    )
    sol, status = run_ipopt(
        solver,
        x0=x0,
        lbx=bounds[0],
        ubx=bounds[1],
        p=par,
        ubg=0.0 if objective == "qz" else math.inf,
    )
    return float(sol["x"]), status


def run_ipopt(solver: ca.Function, **inputs: Any) -> tuple[dict[str, Any], str]:
    """Call an Ipopt ``nlpsol``; return ``(solution, return status)``.

    Raises
    ------
    KeyboardInterrupt, QuartercarError
        What a Python callback inside the solve raised (an interrupt, a
        diverging simulation), as itself.
    SolverError
        If Ipopt does not report success; the message gives its status.
    """
    clear_callback_errors()
    sol = solver(**inputs)
    stats = solver.stats()
    status = str(stats.get("return_status", "unknown"))
    if not stats.get("success", False):
        raise_callback_error()
        raise SolverError(f"Ipopt did not converge: {status}")
    return sol, status


def resolve_travel_limit(study: Study, travel_limit: float | None) -> float:
    """``r_zg`` [m]: ``travel_limit`` if given, else the study's; checked positive."""
    r_zg = travel_limit if travel_limit is not None else study.travel_limit
    if (
        isinstance(r_zg, bool)
        or not isinstance(r_zg, (int, float))
        or not (math.isfinite(r_zg) and r_zg > 0)
    ):
        raise ParameterError(f"travel_limit must be positive [m], got {travel_limit!r}")
    return float(r_zg)


def optimize(
    model: SigmaModel,
    result: SweepResult,
    weights: Sequence[tuple[float, float]] | None = None,
    travel_limit: float | None = None,
    params: Params | None = None,
    settings: IpoptSettings = IpoptSettings(),
) -> list[Optimum]:
    """Grid and NLP optimum for every road, speed and weight set of a sweep.

    Parameters
    ----------
    model : SigmaModel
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


def make_model(
    name: str, params: Params, friction: float | None = None, **options: Any
) -> SigmaModel:
    """The sigma model called ``name`` for ``params``.

    Parameters
    ----------
    name : str
        ``"linear"`` (spectral statistics) or ``"nonlinear"`` (time-domain
        simulation).
    params : Params
    friction : float, optional
        Dry friction F_T [N] of the non-linear model; default
        ``params.nonlinear.friction``; 0 switches friction off.
    **options
        Simulation options of the non-linear model (``dt``, ``length``, ...).
    """
    if name == "linear":
        if friction is not None:
            raise ParameterError(
                "friction applies to the non-linear model only (--model nonlinear)"
            )
        return LinearSpectral(params, **options)
    if name == "nonlinear":
        from .simulated import SimulatedModel

        return SimulatedModel(params, "nonlinear", friction=friction, **options)
    raise ParameterError(f"model must be 'linear' or 'nonlinear', got {name!r}")
