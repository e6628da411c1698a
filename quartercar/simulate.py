r"""Time-domain simulation of the quarter-car models on a road realisation.

Method
------
Fixed-step classical RK4. The road input ``[zeta, zeta']`` is sampled from
the road's cubic spline (:mod:`quartercar.realisation`) at the start, middle
and end of every step, once per road and speed, and shared by every damping
value of a sweep (common random numbers).

The step is a CasADi SX expression; :data:`STEPS_PER_BLOCK` steps are
inlined into one SX block, and :data:`BLOCKS_PER_CHUNK` blocks are chained by
``mapaccum`` into a *chunk* of :data:`CHUNK_STEPS` steps, which is generated
as C and compiled at ``-O3`` (:mod:`quartercar.compile`, cached on disk per
model structure and CasADi version). A run of any length is a ``mapaccum``
of the compiled chunk over ``ceil(n / CHUNK_STEPS)`` chunks (the last padded
with steps that are not counted), evaluated once with the numpy arrays handed
to CasADi without copies (``Function.buffer``). No Python runs per step.

Why mapaccum and not ``casadi.integrator``: the compiled ``mapaccum``
chunk runs the paper-case non-linear model at a few million steps per second
on one core (``benchmarks/run.py``). ``casadi.integrator`` offers CVODES/IDAS (variable step,
far more right-hand-side evaluations on this broadband, non-smooth
excitation) or the fixed-step ``"rk"`` plugin, which takes the input as a
piecewise-constant control on its grid, so it cannot use the mid-step road
samples (losing RK4's order on ``zeta'``), and evaluates in the virtual
machine unless code-generated. ``mapaccum`` keeps the whole simulation one
differentiable CasADi expression with a compiled inner loop.

Speed: ``python benchmarks/run.py`` prints steps per second (one run on a
new road, road generation and sampling included, and with the road samples
shared as in every sweep), the 26-gamma sweep with 1 and 2 jobs, the cost of
the tangent and jet runs against a plain one, and the compile times (once
per model structure, cached).

Statistics
----------
The accumulator carried from step to step holds the state, the last road
sample, a step counter and the running sums of ``y`` and ``y^2`` for
``y`` = body acceleration ``z1''`` [m/s^2], dynamic tyre force ``F`` [N] and
suspension deflection ``u1`` [m], the count of lift-off steps (tyre
deflection ``delta <= 0``; for the linear model, a tensile total tyre force)
and the minimum total tyre force ``Fz`` [N]. Memory does not grow with the
road length (beyond the road samples themselves). The outputs are taken at
the start of every step after the settling time ``settle`` (default
:data:`DEFAULT_SETTLE` = 10 s, during which the transient from the initial
rest state decays: the slowest mode, the body at ``gamma = 0.1``, decays by a
factor ``exp(-gamma omega01 settle) < 1e-3``). On a random (periodic) road
the run starts ``settle`` seconds before the road's origin, so the
statistics cover exactly one road length.
``sigma^2 = mean(y^2) - mean(y)^2``.

Derivatives
-----------
``d sigma / d gamma`` comes from forward-mode AD through the whole
simulation, only when asked (``simulate(..., gradient=True)``): a separate
compiled *tangent chunk* carries the accumulator and its tangent with respect
to ``c1`` (a Jacobian-vector product of the RK4 block, generated in SX), so
one pass gives both. :func:`sigma_function` returns the CasADi Function
``gamma -> [sigma_a, sigma_F, sigma_uz]`` with the road samples bound and
that derivative as its Jacobian, for an NLP with exact gradients.

Second-order derivatives (:class:`SigmaJet`, for the sensitivity of the
optimum and the asymmetric damper) come from a third compiled chunk, the
*jet chunk*: forward over forward in SX, it carries the accumulator, its
tangents along gamma and along one parameter direction (which may move the
model parameters, ``c1kr``, the step ``dt`` and the road samples) and their
mixed second derivative (``benchmarks/run.py`` prints its cost against a
plain run). It inlines
:data:`JET_STEPS_PER_BLOCK` = 2 steps per SX block to keep its C small.

Comfort weighting
-----------------
With ``weighting="iso2631"`` the ISO 2631-1 ``W_k`` filter
(:func:`quartercar.comfort.wk_state_space`, 8 states) is a state extension
driven by ``z1''`` and integrated by the same RK4 steps; its output, the
weighted acceleration, replaces ``z1''`` in the sums, so ``sigma_a`` is the
weighted one (sigma_F and sigma_uz are unchanged). Its fastest poles (the
100 Hz band limit, ``|lambda| = 628 1/s``, ``|lambda| dt = 1.26`` at 2 ms) lie
inside RK4's stability region; the step check includes them. This is a
separate compiled structure (``qc_<model>_iso2631_rk4*``).

Step size
---------
The default :data:`DEFAULT_DT` = 2 ms is justified by the convergence study
behind ``tests/test_simulate.py::test_halving_dt_changes_sigmas_little``
(paper case, non-linear, F_T = 150 N): halving 2 ms -> 1 ms changes the
sigmas by far less than the 0.5 % criterion (``benchmarks/run.py`` prints
the largest change on roads B, C and D), samples the 80 Hz band at 2.5
points per period at the step starts, and keeps RK4 well inside its stability region (the
friction mode, ``|lambda| ~ 270 1/s``, gives ``|lambda| dt ~ 0.55``). A step outside
RK4's stability region for the model's fastest
linearised mode at equilibrium, or a state that turns non-finite, raises
:class:`~quartercar.errors.SimulationDivergedError` naming ``dt``.

"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from functools import cache, lru_cache
from typing import Any

import casadi as ca
import numpy as np

from .comfort import wk_state_space
from .compile import compiled
from .errors import ParameterError, SimulationDivergedError, guarded
from .models.linear import LINEAR_PARAMS, critical_damping, linear_model
from .models.nonlinear import NONLINEAR_PARAMS, NonlinearQuarterCar, nonlinear_model
from .parameters import Params, Road
from .realisation import RoadProfile, random_profile

__all__ = [
    "BLOCKS_PER_CHUNK",
    "CHUNK_STEPS",
    "DEFAULT_DT",
    "DEFAULT_SETTLE",
    "MODELS",
    "MemoisedSigma",
    "STEPS_PER_BLOCK",
    "WEIGHTINGS",
    "JetDirection",
    "SigmaJet",
    "SimulationResult",
    "simulate",
    "simulate_sweep",
    "sigma_function",
]

#: Default integrator step [s] (see the convergence test).
DEFAULT_DT = 2e-3
#: Largest number of RK4 steps of one run (the road samples take 32 bytes a step).
MAX_STEPS = 100_000_000
#: Default settling time [s] before the statistics start.
DEFAULT_SETTLE = 10.0
#: Steps inlined into one SX block.
STEPS_PER_BLOCK = 10
#: Blocks per compiled chunk.
BLOCKS_PER_CHUNK = 100
#: Steps per compiled chunk.
CHUNK_STEPS = STEPS_PER_BLOCK * BLOCKS_PER_CHUNK
#: The models: ``"nonlinear"`` and ``"linear"``.
MODELS = ("nonlinear", "linear")
#: Comfort weightings of sigma_a: none, or ISO 2631-1 W_k (:mod:`quartercar.comfort`).
WEIGHTINGS = ("none", "iso2631")

# accumulator layout
_X, _U, _CNT = slice(0, 4), slice(4, 6), 6
_SUMS = slice(7, 14)  # a, a^2, F, F^2, u, u^2, lift
_MINFZ = 14
_N_ACC = 15
_N_Q = 3  # dt, first counted step, end of counted steps
_LIN_PARAMS = (*LINEAR_PARAMS, "g")


@dataclass(frozen=True)
class SimulationResult:
    """Statistics of one simulation.

    Attributes
    ----------
    sigma_a : float
        Std of the body acceleration [m/s^2].
    sigma_F : float
        Std of the dynamic tyre force [N].
    sigma_uz : float
        Std of the suspension deflection [m].
    lift_off_fraction : float
        Fraction [-] of the counted steps with the wheel off the road.
    min_tyre_force : float
        Minimum total tyre force ``Fz`` [N] over the counted steps
        (non-negative for the non-linear model).
    steps : int
        RK4 steps taken (settling included, padding excluded).
    dt : float
        Step [s].
    wall_s : float
        Wall time [s] of the call, road sampling included.
    gradient : numpy.ndarray or None
        ``d[sigma_a, sigma_F, sigma_uz] / d gamma`` [m/s^2, N, m] if asked.
    """

    sigma_a: float
    sigma_F: float
    sigma_uz: float
    lift_off_fraction: float
    min_tyre_force: float
    steps: int
    dt: float
    wall_s: float
    gradient: np.ndarray | None = None

    @property
    def sigmas(self) -> np.ndarray:
        """``[sigma_a, sigma_F, sigma_uz]``."""
        return np.array([self.sigma_a, self.sigma_F, self.sigma_uz])

    def to_dict(self) -> dict[str, Any]:
        """The JSON fields (SI units)."""
        out = {
            "sigma_a": self.sigma_a,
            "sigma_F": self.sigma_F,
            "sigma_uz": self.sigma_uz,
            "steps": self.steps,
            "wall_s": self.wall_s,
            "lift_off_fraction": self.lift_off_fraction,
            "min_tyre_force": self.min_tyre_force,
            "dt": self.dt,
        }
        if self.gradient is not None:
            out["dsigma_dgamma"] = [float(v) for v in self.gradient]
        return out


# ---------------------------------------------------------------- building


def _model_functions(model: str) -> tuple[ca.Function, int]:
    """``(step_outputs, n_p)``: ``f(x, u, c1, p) -> [xdot, a, F, u1, lift, Fz]``."""
    x = ca.SX.sym("x", 4)
    u = ca.SX.sym("u", 2)
    c1 = ca.SX.sym("c1")
    if model == "nonlinear":
        m = nonlinear_model()
        p = ca.SX.sym("p", len(NONLINEAR_PARAMS))
        idx = {n: i for i, n in enumerate(NONLINEAR_PARAMS)}
        xdot = m.ode(x, u, c1, p)
        y = m.outputs(x, u, c1, p)
        delta = p[idx["delta0"]] + u[0] - x[1]
        lift = ca.if_else(delta <= 0, 1.0, 0.0)
    else:
        m = linear_model()
        p = ca.SX.sym("p", len(_LIN_PARAMS))
        idx = {n: i for i, n in enumerate(_LIN_PARAMS)}
        xdot = m.ode(x, u, c1, p[: len(LINEAR_PARAMS)])
        y = m.outputs(x, u, c1, p[: len(LINEAR_PARAMS)])
    fz = y[1] + (p[idx["m1"]] + p[idx["m2"]]) * p[idx["g"]]
    if model == "linear":
        lift = ca.if_else(fz <= 0, 1.0, 0.0)
    f = ca.Function("f", [x, u, c1, p], [xdot, y[0], y[1], y[2], lift, fz])
    return f, p.numel()


@cache
def _filter(weighting: str) -> tuple[ca.DM, ca.DM, ca.DM] | None:
    """``(A, B, C)`` of the comfort filter of ``weighting`` (None for ``"none"``)."""
    if weighting not in WEIGHTINGS:
        raise ParameterError(f"weighting must be one of {', '.join(WEIGHTINGS)}, got {weighting!r}")
    if weighting == "none":
        return None
    a, b, c, d = wk_state_space()
    assert d == 0.0  # strictly proper: the weighted output needs no feedthrough
    return ca.DM(a), ca.DM(b), ca.DM(c)


def _n_acc(weighting: str) -> int:
    """Accumulator length: :data:`_N_ACC`, plus the comfort filter's states."""
    filt = _filter(weighting)
    return _N_ACC + (0 if filt is None else filt[0].size1())


def _block(
    model: str, weighting: str = "none", steps: int = STEPS_PER_BLOCK
) -> tuple[ca.SX, list[ca.SX], int]:
    """SX expression of ``steps`` RK4 steps and its symbols.

    Returns ``(acc_out, [acc, U, c1, p, q], n_p)``. With a comfort
    ``weighting``, the filter's states follow the accumulator's first
    :data:`_N_ACC` entries, are integrated by the same RK4 steps (driven by
    the body acceleration), and the filter output replaces the body
    acceleration in the sums.
    """
    f, n_p = _model_functions(model)
    filt = _filter(weighting)
    acc = ca.SX.sym("acc", _n_acc(weighting))
    cols = ca.SX.sym("U", 4, steps)
    c1 = ca.SX.sym("c1")
    p = ca.SX.sym("p", n_p)
    q = ca.SX.sym("q", _N_Q)
    dt, n0, n1 = q[0], q[1], q[2]
    if filt is not None:
        fa, fb, fc = filt

        def rhs(xx: ca.SX, ww: ca.SX, u: ca.SX) -> tuple[ca.SX, list]:
            """Model and filter right-hand side, and the model's outputs."""
            out = f(xx, u, c1, p)
            return ca.vertcat(out[0], ca.mtimes(fa, ww) + fb * out[1]), out

    a = acc
    for j in range(steps):
        x, u0, cnt = a[_X], a[_U], a[_CNT]
        uh, ue = cols[0:2, j], cols[2:4, j]
        if filt is None:
            k1, ya, yf, yu, lift, fz = f(x, u0, c1, p)
            k2 = f(x + 0.5 * dt * k1, uh, c1, p)[0]
            k3 = f(x + 0.5 * dt * k2, uh, c1, p)[0]
            k4 = f(x + dt * k3, ue, c1, p)[0]
            xn = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            tail: list[ca.SX] = []
        else:
            wf = a[_N_ACC:]
            xw = ca.vertcat(x, wf)
            k1, (_, _, yf, yu, lift, fz) = rhs(x, wf, u0)
            xs = xw + 0.5 * dt * k1
            k2 = rhs(xs[:4], xs[4:], uh)[0]
            xs = xw + 0.5 * dt * k2
            k3 = rhs(xs[:4], xs[4:], uh)[0]
            xs = xw + dt * k3
            k4 = rhs(xs[:4], xs[4:], ue)[0]
            xwn = xw + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            xn = xwn[:4]
            tail = [xwn[4:]]
            ya = ca.mtimes(fc, wf)  # weighted acceleration at the step start
        w = ca.if_else(cnt >= n0, ca.if_else(cnt < n1, 1.0, 0.0), 0.0)
        sums = a[_SUMS] + w * ca.vertcat(ya, ya * ya, yf, yf * yf, yu, yu * yu, lift)
        minfz = ca.if_else(w > 0, ca.fmin(a[_MINFZ], fz), a[_MINFZ])
        a = ca.vertcat(xn, ue, cnt + 1, sums, minfz, *tail)
    return a, [acc, cols, c1, p, q], n_p


def _suffix(weighting: str) -> str:
    return "" if weighting == "none" else f"_{weighting}"


@cache
def _chunk(
    model: str, derivatives: bool = False, weighting: str = "none"
) -> tuple[ca.Function, int]:
    """The compiled chunk ``(acc, U[4 x CHUNK_STEPS], c1, p, q) -> acc``.

    With ``derivatives``, the library that also holds its forward and
    reverse derivatives (compiled on first demand).
    """
    a, syms, n_p = _block(model, weighting)
    n_acc = _n_acc(weighting)
    block = ca.Function("block", syms, [a])
    chain = block.mapaccum("chain", BLOCKS_PER_CHUNK)
    acc_m = ca.MX.sym("acc", n_acc)
    u_m = ca.MX.sym("U", 4, CHUNK_STEPS)
    c1_m = ca.MX.sym("c1")
    p_m = ca.MX.sym("p", n_p)
    q_m = ca.MX.sym("q", _N_Q)
    out = chain(acc_m, u_m, c1_m, p_m, q_m)[:, -1]
    chunk = ca.Function(f"qc_{model}{_suffix(weighting)}_rk4", [acc_m, u_m, c1_m, p_m, q_m], [out])
    return compiled(chunk, derivatives), n_p


@cache
def _tangent_chunk(model: str, weighting: str = "none") -> ca.Function:
    """Compiled chunk of the state and its tangent with respect to ``c1``.

    ``(acc, dacc, U, c1, p, q) -> (acc, dacc)``: forward-mode AD of the RK4
    block (a Jacobian-vector product generated in SX), so one pass gives the
    statistics and their derivative, about twice the cost of a plain run.
    """
    a, (acc, cols, c1, p, q), n_p = _block(model, weighting)
    n_acc = _n_acc(weighting)
    dacc = ca.SX.sym("dacc", n_acc)
    da = ca.jtimes(a, ca.vertcat(acc, c1), ca.vertcat(dacc, 1.0))
    block = ca.Function("block_t", [acc, dacc, cols, c1, p, q], [a, da])
    chain = block.mapaccum("chain_t", BLOCKS_PER_CHUNK, 2)
    acc_m = ca.MX.sym("acc", n_acc)
    dacc_m = ca.MX.sym("dacc", n_acc)
    u_m = ca.MX.sym("U", 4, CHUNK_STEPS)
    c1_m = ca.MX.sym("c1")
    p_m = ca.MX.sym("p", n_p)
    q_m = ca.MX.sym("q", _N_Q)
    out_a, out_d = chain(acc_m, dacc_m, u_m, c1_m, p_m, q_m)
    chunk = ca.Function(
        f"qc_{model}{_suffix(weighting)}_rk4_tangent",
        [acc_m, dacc_m, u_m, c1_m, p_m, q_m],
        [out_a[:, -1], out_d[:, -1]],
    )
    return compiled(chunk)


#: Steps inlined into one SX block of the second-order (jet) chunk (smaller
#: than :data:`STEPS_PER_BLOCK` to keep its generated C small).
JET_STEPS_PER_BLOCK = 2


@cache
def _jet_chunk(model: str, weighting: str = "none") -> ca.Function:
    """Compiled chunk of the state, two tangents and their mixed second derivative.

    ``(acc, d1, d2, d12, U, dU, c1, dc1, p, dp, q, dq) -> (acc, d1, d2, d12)``.
    Direction 1 moves ``c1`` only (``dc1[0]``: the gamma direction), direction 2
    moves everything (``dU``, ``dc1[1]``, ``dp``, ``dq``: a parameter
    direction); ``dc1[2]`` is the mixed second derivative of ``c1``. The outputs
    are the accumulator, its derivatives along both directions and the mixed
    second derivative (forward over forward, generated in SX): one pass gives
    ``sigma``, ``d sigma / d gamma``, ``d sigma / d theta_j`` and
    ``d^2 sigma / d gamma d theta_j``. With direction 2 = direction 1 it gives
    ``d^2 sigma / d gamma^2``.
    """
    steps = JET_STEPS_PER_BLOCK
    a, (acc, cols, c1, p, q), n_p = _block(model, weighting, steps)
    n_acc = _n_acc(weighting)
    d1, d2, d12 = (ca.SX.sym(n, n_acc) for n in ("d1", "d2", "d12"))
    dcols = ca.SX.sym("dU", 4, steps)
    dc1 = ca.SX.sym("dc1", 3)
    dp = ca.SX.sym("dp", n_p)
    dq = ca.SX.sym("dq", _N_Q)
    z = ca.vertcat(acc, ca.vec(cols), c1, p, q)
    zero_u = ca.SX.zeros(4 * steps)
    e1 = ca.vertcat(d1, zero_u, dc1[0], ca.SX.zeros(n_p), ca.SX.zeros(_N_Q))
    e2 = ca.vertcat(d2, ca.vec(dcols), dc1[1], dp, dq)
    t1 = ca.jtimes(a, z, e1)
    t2 = ca.jtimes(a, z, e2)
    # d/d(direction 2) of t1(z, d1, dc1_0): d1 moves by d12, dc1_0 by dc1[2]
    t12 = ca.jtimes(t1, ca.vertcat(z, d1, dc1[0]), ca.vertcat(e2, d12, dc1[2]))
    block = ca.Function(
        "block_j", [acc, d1, d2, d12, cols, dcols, c1, dc1, p, dp, q, dq], [a, t1, t2, t12]
    )
    chain = block.mapaccum("chain_j", CHUNK_STEPS // steps, 4)
    syms = [
        ca.MX.sym("acc", n_acc),
        ca.MX.sym("d1", n_acc),
        ca.MX.sym("d2", n_acc),
        ca.MX.sym("d12", n_acc),
        ca.MX.sym("U", 4, CHUNK_STEPS),
        ca.MX.sym("dU", 4, CHUNK_STEPS),
        ca.MX.sym("c1"),
        ca.MX.sym("dc1", 3),
        ca.MX.sym("p", n_p),
        ca.MX.sym("dp", n_p),
        ca.MX.sym("q", _N_Q),
        ca.MX.sym("dq", _N_Q),
    ]
    outs = chain(*syms)
    chunk = ca.Function(f"qc_{model}{_suffix(weighting)}_rk4_jet", syms, [o[:, -1] for o in outs])
    return compiled(chunk)


# ---------------------------------------------------------------- problem set-up


@dataclass(frozen=True, eq=False)
class _Setup:
    model: str
    p: np.ndarray
    c1kr: float
    dt: float
    steps: int  # settling + counted
    n_counted: int
    q: np.ndarray
    acc0: np.ndarray
    U: np.ndarray  # (n_chunks * CHUNK_STEPS, 4), C order
    n_chunks: int
    sampling_s: float
    weighting: str = "none"
    profile: RoadProfile | None = None
    speed: float = 0.0  # [m/s]
    t0: float = 0.0  # [s]


def _model_params(params: Params, model: str, friction: float | None) -> np.ndarray:
    if model == "nonlinear":
        return NonlinearQuarterCar.params(params.vehicle, params.nonlinear, friction)
    v = params.vehicle
    return np.array([getattr(v, n) for n in _LIN_PARAMS], dtype=float)


def _check_number(name: str, value: Any, *, positive: bool = True, unit: str = "") -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{name} must be a number{unit}, got {value!r}")
    ok = math.isfinite(value) and (value > 0 if positive else value >= 0)
    if not ok:
        kind = "positive" if positive else "non-negative"
        raise ParameterError(f"{name} must be a {kind} finite number{unit}, got {value!r}")
    return float(value)


def _setup(
    params: Params,
    road: Road | RoadProfile | None,
    speed_kmh: float,
    model: str,
    friction: float | None,
    dt: float | None,
    length: float | None,
    settle: float | None,
    weighting: str = "none",
) -> _Setup:
    if not isinstance(params, Params):
        raise ParameterError(f"params must be a quartercar Params, got {type(params).__name__}")
    if model not in MODELS:
        raise ParameterError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    _filter(weighting)  # validates it
    speed_kmh = _check_number("speed_kmh", speed_kmh, unit=" [km/h]")
    dt = DEFAULT_DT if dt is None else _check_number("dt", dt, unit=" [s]")
    settle = (
        DEFAULT_SETTLE
        if settle is None
        else _check_number("settle", settle, positive=False, unit=" [s]")
    )
    if friction is not None:
        friction = _check_number("friction", friction, positive=False, unit=" [N]")
    if length is not None:
        length = _check_number("length", length, unit=" [m]")
    speed = speed_kmh / 3.6
    road = params.road if road is None else road
    if isinstance(road, Road):
        if length is not None:
            road = replace(road, length=length)
        profile = random_profile(road, speed, params.vehicle.contact_length)
    elif isinstance(road, RoadProfile):
        profile = road
    else:
        raise ParameterError(f"road must be a Road or a RoadProfile, got {type(road).__name__}")

    v = params.vehicle
    p = _model_params(params, model, friction)
    c1kr = float(critical_damping(v.m1, v.m2, v.k1, v.k2))
    n_settle = round(settle / dt)
    if profile.periodic:
        run_length = profile.length if length is None else length
        n_counted = round(run_length / (speed * dt))
        t0 = -n_settle * dt
    else:
        run_length = profile.length if length is None else length
        n_counted = round(run_length / (speed * dt)) - n_settle
        t0 = 0.0
    if n_counted < 2:
        raise ParameterError(
            f"the road {profile.name!r} is too short for the settling time {settle} s at "
            f"{speed_kmh} km/h with dt = {dt} s: no steps left for the statistics"
        )
    steps = n_settle + n_counted
    if steps > MAX_STEPS:
        raise ParameterError(
            f"the run would take {steps:.3g} RK4 steps (at most {MAX_STEPS:.0e}): road "
            f"length {run_length:g} m at {speed_kmh:g} km/h with dt = {dt:g} s and "
            f"{settle:g} s settling; expected a shorter road, a higher speed or a larger dt"
        )
    t_start = time.perf_counter()
    samples, n_chunks = _samples(profile, speed, dt, steps, t0)
    sampling_s = time.perf_counter() - t_start
    acc0 = np.zeros(_n_acc(weighting))
    acc0[_U] = samples[0]
    acc0[_MINFZ] = np.inf
    q = np.array([dt, float(n_settle), float(steps)])
    U = samples[1:].reshape(-1, 4)
    return _Setup(
        model,
        p,
        c1kr,
        dt,
        steps,
        n_counted,
        q,
        acc0,
        U,
        n_chunks,
        sampling_s,
        weighting,
        profile,
        speed,
        t0,
    )


@lru_cache(maxsize=4)
def _samples(
    profile: RoadProfile, speed: float, dt: float, steps: int, t0: float
) -> tuple[np.ndarray, int]:
    n_chunks = -(-steps // CHUNK_STEPS)
    s = profile.samples(speed, dt, steps, t0)
    pad = n_chunks * CHUNK_STEPS - steps
    if pad:
        s = np.concatenate([s, np.repeat(s[-1:], 2 * pad, axis=0)])
    s.setflags(write=False)
    return s, n_chunks


def _check_dt(setup: _Setup, c1: float) -> None:
    """Reject a step outside RK4's stability region for the fastest mode."""
    jac = _jacobian(setup.model)
    a = np.asarray(jac(np.zeros(4), np.zeros(2), c1, setup.p))
    lam = np.linalg.eigvals(a)
    filt = _filter(setup.weighting)
    if filt is not None:  # the filter is driven by, not coupled back into, the model
        lam = np.concatenate([lam, np.linalg.eigvals(np.asarray(filt[0]))])
    z = lam * setup.dt
    amp = np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)
    if np.any(amp > 1.0 + 1e-12):
        fastest = float(np.max(np.abs(lam)))
        raise SimulationDivergedError(
            f"dt = {setup.dt:g} s is too large for the model's fastest mode "
            f"(|lambda| = {fastest:.4g} 1/s at equilibrium, RK4 unstable); "
            f"use a smaller dt, e.g. dt <= {2.0 / fastest:.3g} s"
        )


@cache
def _jacobian(model: str) -> ca.Function:
    f, n_p = _model_functions(model)
    x = ca.SX.sym("x", 4)
    u = ca.SX.sym("u", 2)
    c1 = ca.SX.sym("c1")
    p = ca.SX.sym("p", n_p)
    return ca.Function("model_jacobian", [x, u, c1, p], [ca.jacobian(f(x, u, c1, p)[0], x)])


def _c1(setup: _Setup, gamma: Any) -> float:
    g = _check_number("gamma", gamma, unit=" [-]")
    return g * setup.c1kr


def _drive(
    chunk: ca.Function,
    n_chunks: int,
    carried: list[np.ndarray],
    fixed: dict[int, np.ndarray],
    streamed: dict[int, tuple[np.ndarray, int]],
) -> list[np.ndarray]:
    """Call a compiled chunk ``n_chunks`` times through its buffer (no copies).

    Parameters
    ----------
    chunk : casadi.Function
        Inputs ``0 .. k-1`` are the carried arrays, whose next values are
        outputs ``0 .. k-1``.
    carried : list of numpy.ndarray
        Initial values of the carried arrays (not modified).
    fixed : dict
        Input index -> array passed unchanged to every call.
    streamed : dict
        Input index -> ``(rows, stride)``: call ``i`` reads
        ``rows[i * stride : i * stride + CHUNK_STEPS]`` (stride 0: the same rows).
    """
    buf, trigger = chunk.buffer()
    for idx, arr in fixed.items():
        buf.set_arg(idx, memoryview(arr))
    cur = [a.copy() for a in carried]
    nxt = [np.empty_like(a) for a in carried]
    for i in range(n_chunks):
        for k in range(len(cur)):
            buf.set_arg(k, memoryview(cur[k]))
            buf.set_res(k, memoryview(nxt[k]))
        for idx, (rows, stride) in streamed.items():
            j = i * stride
            buf.set_arg(idx, memoryview(rows[j : j + CHUNK_STEPS]))
        trigger()
        cur, nxt = nxt, cur
    return cur


def _run(setup: _Setup, c1: float) -> np.ndarray:
    """Final accumulator: the compiled chunk called chunk after chunk."""
    chunk = _chunk(setup.model, False, setup.weighting)[0]
    fixed = {2: np.array([c1]), 3: setup.p, 4: setup.q}
    return _drive(chunk, setup.n_chunks, [setup.acc0], fixed, {1: (setup.U, CHUNK_STEPS)})[0]


def _run_forward(setup: _Setup, c1: float) -> tuple[np.ndarray, np.ndarray]:
    """Final accumulator and its derivative with respect to ``c1`` (forward mode)."""
    chunk = _tangent_chunk(setup.model, setup.weighting)
    carried = [setup.acc0, np.zeros(setup.acc0.size)]
    fixed = {3: np.array([c1]), 4: setup.p, 5: setup.q}
    acc, dacc = _drive(chunk, setup.n_chunks, carried, fixed, {2: (setup.U, CHUNK_STEPS)})
    return acc, dacc


@dataclass(frozen=True, eq=False)
class JetDirection:
    """A parameter direction ``theta_j`` of :meth:`SigmaJet.evaluate`.

    Attributes
    ----------
    dp : numpy.ndarray
        ``dp / d theta_j``, the model's parameter vector.
    dc1kr : float
        ``d c1kr / d theta_j`` [N s/m per unit] (``c1 = gamma c1kr``).
    dq : numpy.ndarray
        ``d[dt, ., .] / d theta_j`` (only the step ``dt`` may move).
    dU0, dU : numpy.ndarray or None
        Derivatives of the first road sample (2,) and of the road samples
        (shape of the setup's ``U``); None: the road does not move.
    """

    dp: np.ndarray
    dc1kr: float = 0.0
    dq: np.ndarray = field(default_factory=lambda: np.zeros(_N_Q))
    dU0: np.ndarray | None = None
    dU: np.ndarray | None = None


def _run_jet(
    setup: _Setup, gamma: float, p: np.ndarray, c1kr: float, direction: JetDirection | None
) -> tuple[np.ndarray, ...]:
    """Final accumulator, its derivatives along gamma and ``direction``, and the mixed one.

    ``direction=None`` is gamma itself (the mixed derivative is then the
    second derivative in gamma).
    """
    chunk = _jet_chunk(setup.model, setup.weighting)
    n_acc = setup.acc0.size
    carried = [setup.acc0, np.zeros(n_acc), np.zeros(n_acc), np.zeros(n_acc)]
    if direction is None:
        dc1 = np.array([c1kr, c1kr, 0.0])
        dp = np.zeros_like(p)
        dq = np.zeros(_N_Q)
        du = (np.zeros((CHUNK_STEPS, 4)), 0)
    else:
        dc1 = np.array([c1kr, gamma * direction.dc1kr, direction.dc1kr])
        dp = np.ascontiguousarray(direction.dp, dtype=float)
        dq = np.ascontiguousarray(direction.dq, dtype=float)
        if direction.dU is None:
            du = (np.zeros((CHUNK_STEPS, 4)), 0)
        else:
            du = (direction.dU, CHUNK_STEPS)
        if direction.dU0 is not None:
            carried[2] = carried[2].copy()
            carried[2][_U] = direction.dU0
    fixed = {
        6: np.array([gamma * c1kr]),
        7: dc1,
        8: np.ascontiguousarray(p, dtype=float),
        9: dp,
        10: setup.q,
        11: dq,
    }
    streamed = {4: (setup.U, CHUNK_STEPS), 5: du}
    return tuple(_drive(chunk, setup.n_chunks, carried, fixed, streamed))


def _jet_sigmas(
    setup: _Setup, acc: np.ndarray, d1: np.ndarray, d2: np.ndarray, d12: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``sigma``, ``d1 sigma``, ``d2 sigma`` and ``d1 d2 sigma`` from the sums."""
    sig = _finish(setup, acc)[0]
    n = setup.n_counted
    s, s1, s2, s12 = (v[_SUMS] / n for v in (acc, d1, d2, d12))
    mean = s[0:6:2]
    dv1 = s1[1:6:2] - 2 * mean * s1[0:6:2]
    dv2 = s2[1:6:2] - 2 * mean * s2[0:6:2]
    dv12 = s12[1:6:2] - 2 * s1[0:6:2] * s2[0:6:2] - 2 * mean * s12[0:6:2]
    return sig, dv1 / (2 * sig), dv2 / (2 * sig), dv12 / (2 * sig) - dv1 * dv2 / (4 * sig**3)


class SigmaJet:
    """Statistics on one bound road with first and mixed second derivatives.

    Forward-over-forward AD through the compiled simulation
    (:func:`_jet_chunk`): :meth:`evaluate` gives, in one run, ``sigma``,
    ``d sigma / d gamma``, ``d sigma / d theta_j`` and
    ``d^2 sigma / d gamma d theta_j`` for one parameter direction
    (:class:`JetDirection`). The arguments are those of :func:`simulate`.

    Attributes
    ----------
    p : numpy.ndarray
        The model's nominal parameter vector.
    c1kr : float
        ``c1kr`` [N s/m] of the nominal parameters.
    """

    def __init__(
        self,
        params: Params,
        road: Road | RoadProfile | None = None,
        speed_kmh: float = 30.0,
        *,
        model: str = "nonlinear",
        friction: float | None = None,
        dt: float | None = None,
        length: float | None = None,
        settle: float | None = None,
        weighting: str = "none",
    ) -> None:
        self.setup = _setup(params, road, speed_kmh, model, friction, dt, length, settle, weighting)
        self.p = self.setup.p
        self.c1kr = self.setup.c1kr
        _check_dt(self.setup, self.c1kr * 0.1)

    def road_samples(self, profile: RoadProfile) -> tuple[np.ndarray, np.ndarray]:
        """``(U0, U)`` of ``profile`` on this run's time grid (layout of the setup)."""
        st = self.setup
        s, _ = _samples(profile, st.speed, st.dt, st.steps, st.t0)
        return s[0], s[1:].reshape(-1, 4)

    def evaluate(
        self,
        gamma: float,
        direction: JetDirection | None = None,
        p: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(sigma, d sigma/d gamma, d sigma/d theta, d^2 sigma/d gamma d theta)``.

        Each is ``[sigma_a, sigma_F, sigma_uz]``-shaped. ``direction=None``
        takes ``theta = gamma``. ``p`` overrides the model's parameter vector
        (``c1kr`` stays that of the nominal vehicle).
        """
        g = _check_number("gamma", gamma, unit=" [-]")
        pv = self.p if p is None else np.asarray(p, dtype=float)
        acc, d1, d2, d12 = _run_jet(self.setup, g, pv, self.c1kr, direction)
        return _jet_sigmas(self.setup, acc, d1, d2, d12)


def _finish(setup: _Setup, acc: np.ndarray) -> tuple[np.ndarray, float, float]:
    if not np.all(np.isfinite(acc[:_MINFZ])):
        raise SimulationDivergedError(
            f"the simulation diverged (non-finite state) with dt = {setup.dt:g} s; "
            f"try a smaller dt, e.g. dt = {setup.dt / 4:g} s"
        )
    n = setup.n_counted
    s = acc[_SUMS]
    mean = s[0:6:2] / n
    var = np.maximum(s[1:6:2] / n - mean**2, 0.0)
    return np.sqrt(var), float(s[6] / n), float(acc[_MINFZ])


def _sigma_derivative(setup: _Setup, acc: np.ndarray, dacc: np.ndarray) -> np.ndarray:
    n = setup.n_counted
    s, ds = acc[_SUMS], dacc[_SUMS]
    mean = s[0:6:2] / n
    sig = np.sqrt(np.maximum(s[1:6:2] / n - mean**2, 0.0))
    dvar = ds[1:6:2] / n - 2 * mean * ds[0:6:2] / n
    return dvar / (2 * sig)


# ---------------------------------------------------------------- public API


def simulate(
    params: Params,
    road: Road | RoadProfile | None = None,
    speed_kmh: float = 30.0,
    gamma: float = 0.3,
    *,
    model: str = "nonlinear",
    friction: float | None = None,
    dt: float | None = None,
    length: float | None = None,
    settle: float | None = None,
    gradient: bool = False,
    weighting: str = "none",
) -> SimulationResult:
    """Simulate one run and return its statistics.

    Parameters
    ----------
    params : Params
        Vehicle and non-linear characteristics (``params.road`` is the default
        road).
    road : Road or RoadProfile, optional
        A random road (realised with its seed and ``length``) or a profile
        (e.g. :meth:`RoadProfile.from_csv`).
    speed_kmh : float
        Vehicle speed [km/h].
    gamma : float
        Relative damping ``c1 / c1kr`` [-], ``c1kr`` of the linear model.
    model : {"nonlinear", "linear"}
    friction : float, optional
        Override of the dry friction ``F_T`` [N] (non-linear model; 0 = off).
    dt : float, optional
        RK4 step [s], default :data:`DEFAULT_DT`.
    length : float, optional
        Road length [m] of the statistics (default: the road's length).
    settle : float, optional
        Settling time [s] before the statistics, default :data:`DEFAULT_SETTLE`.
    gradient : bool
        Also compute ``d sigma / d gamma`` by forward-mode AD.
    weighting : {"none", "iso2631"}
        ``"iso2631"``: sigma_a is the std of the ISO 2631-1 W_k-weighted body
        acceleration, the filter integrated as a state extension
        (:func:`quartercar.comfort.wk_state_space`).

    Raises
    ------
    ParameterError
        For a bad argument.
    SimulationDivergedError
        If ``dt`` is too large or the state becomes non-finite.
    """
    t_start = time.perf_counter()
    setup = _setup(params, road, speed_kmh, model, friction, dt, length, settle, weighting)
    c1 = _c1(setup, gamma)
    _check_dt(setup, c1)
    if gradient:
        acc, dacc = _run_forward(setup, c1)
    else:
        acc = _run(setup, c1)
    sig, lift, minfz = _finish(setup, acc)
    grad = _sigma_derivative(setup, acc, dacc) * setup.c1kr if gradient else None
    return SimulationResult(
        sigma_a=float(sig[0]),
        sigma_F=float(sig[1]),
        sigma_uz=float(sig[2]),
        lift_off_fraction=lift,
        min_tyre_force=minfz,
        steps=setup.steps,
        dt=setup.dt,
        wall_s=time.perf_counter() - t_start,
        gradient=grad,
    )


def simulate_sweep(
    params: Params,
    road: Road | RoadProfile | None,
    speed_kmh: float,
    gammas: Any,
    *,
    model: str = "nonlinear",
    friction: float | None = None,
    dt: float | None = None,
    length: float | None = None,
    settle: float | None = None,
    weighting: str = "none",
) -> np.ndarray:
    """``[sigma_a, sigma_F, sigma_uz]`` for each ``gamma``, shape ``(n, 3)``.

    The road is sampled once and shared by every ``gamma`` (common random
    numbers); the arguments are those of :func:`simulate`.
    """
    setup = _setup(params, road, speed_kmh, model, friction, dt, length, settle, weighting)
    g = np.atleast_1d(np.asarray(gammas, dtype=float))
    if g.ndim != 1 or g.size == 0:
        raise ParameterError(f"gammas must be a non-empty 1-D sequence, got {gammas!r}")
    out = np.empty((g.size, 3))
    for i, gi in enumerate(g):
        c1 = _c1(setup, float(gi))
        _check_dt(setup, c1)
        out[i] = _finish(setup, _run(setup, c1))[0]
    return out


class MemoisedSigma(ca.Callback):
    """``x (n_x) -> [sigma_a, sigma_F, sigma_uz]`` with its 3 x n_x Jacobian.

    A subclass's :meth:`compute` gives the sigma's and their Jacobian at a
    point from one (tangent) simulation; both are memoised, so Ipopt's calls
    for the objective, the constraint and their gradients at one point cost
    one run. Errors raised inside (interrupts, divergence) are recorded for
    the caller (:func:`quartercar.errors.guarded`).
    """

    n_x = 1
    _MEMO = 256

    def __init__(self, name: str) -> None:
        ca.Callback.__init__(self)
        self._memo: dict[tuple[float, ...], tuple[np.ndarray, np.ndarray]] = {}
        self._jac: ca.Callback | None = None
        self.construct(name, {"enable_fd": False})

    def compute(self, x: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
        """``(sigma's (3,), Jacobian (3, n_x))`` at ``x``."""
        raise NotImplementedError

    def values(self, x: Any) -> tuple[np.ndarray, np.ndarray]:
        """``(sigma's, Jacobian)`` at ``x`` (memoised)."""
        key = tuple(float(v) for v in np.atleast_1d(np.asarray(x, dtype=float)).ravel())
        if key not in self._memo:
            if len(self._memo) >= self._MEMO:
                self._memo.clear()
            sig, jac = self.compute(key)
            self._memo[key] = (sig, np.reshape(jac, (3, self.n_x)))
        return self._memo[key]

    def get_n_in(self) -> int:
        return 1

    def get_n_out(self) -> int:
        return 1

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(self.n_x, 1)

    def get_sparsity_out(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(3, 1)

    @guarded
    def eval(self, args: list) -> list:
        return [ca.DM(self.values(args[0])[0])]

    def has_jacobian(self) -> bool:
        return True

    def get_jacobian(self, name: str, inames: list, onames: list, opts: dict) -> ca.Callback:
        self._jac = _MemoisedJacobian(self, name, opts)
        return self._jac


class _MemoisedJacobian(ca.Callback):
    """The Jacobian of a :class:`MemoisedSigma` (inputs: x, nominal output)."""

    def __init__(self, parent: MemoisedSigma, name: str, opts: dict) -> None:
        ca.Callback.__init__(self)
        self._parent = parent
        self.construct(name, {**opts, "enable_fd": False})

    def get_n_in(self) -> int:
        return 2

    def get_n_out(self) -> int:
        return 1

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(self._parent.n_x, 1) if i == 0 else ca.Sparsity.dense(3, 1)

    def get_sparsity_out(self, i: int) -> ca.Sparsity:
        return ca.Sparsity.dense(3, self._parent.n_x)

    @guarded
    def eval(self, args: list) -> list:
        return [ca.DM(self._parent.values(args[0])[1])]


class _SigmaCallback(MemoisedSigma):
    """``gamma -> sigma's`` through the compiled simulation (one tangent run each)."""

    def __init__(self, setup: _Setup) -> None:
        self._setup = setup
        MemoisedSigma.__init__(self, "sigma_sim")

    def compute(self, x: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
        setup = self._setup
        acc, dacc = _run_forward(setup, x[0] * setup.c1kr)
        sig = _finish(setup, acc)[0]
        return sig, _sigma_derivative(setup, acc, dacc) * setup.c1kr


def sigma_function(
    params: Params,
    road: Road | RoadProfile | None = None,
    speed_kmh: float = 30.0,
    *,
    model: str = "nonlinear",
    friction: float | None = None,
    dt: float | None = None,
    length: float | None = None,
    settle: float | None = None,
    weighting: str = "none",
) -> ca.Function:
    """The CasADi Function ``gamma -> [sigma_a, sigma_F, sigma_uz]`` (3x1).

    The road samples and all parameters are bound. Its Jacobian is
    forward-mode AD through the compiled simulation (one tangent run gives
    value and derivative, memoised per gamma), so an NLP (Ipopt with a
    limited-memory Hessian) gets exact gradients. A diverging run raises
    :class:`~quartercar.errors.SimulationDivergedError`. ``weighting`` as in
    :func:`simulate`.
    """
    setup = _setup(params, road, speed_kmh, model, friction, dt, length, settle, weighting)
    _check_dt(setup, setup.c1kr * 0.1)
    return _SigmaCallback(setup)
