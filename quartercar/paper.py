"""The paper's study: Lozia & Zdanowicz (2016), sections 7-8, figures 2-5.

:func:`run_study` runs the grid sweep (3 roads x 4 speeds x 26 gamma for the
paper case) and the optimum (grid and Ipopt NLP, both weight sets) for three
model variants, all through the one :class:`~quartercar.optimize.SigmaModel`
interface of :func:`~quartercar.optimize.make_model`:

* ``linear``: ``make_model("linear", params)``;
* ``nonlinear``: ``make_model("nonlinear", params, friction=F_T, **options)``
  with ``F_T = params.nonlinear.friction``;
* ``nonlinear_no_friction``: the same with ``friction=0``.

:func:`write_outputs` renders the figures (:mod:`quartercar.plotting`),
``results.json``, ``results.csv`` and ``report.md`` in memory and only then
writes each file atomically, with SIGINT/SIGTERM held back until the last
one is written, so an interrupted run leaves no partial or mixed output.
:func:`run` does both; ``quartercar paper`` and the ``studies/`` drivers are
thin layers over it.

``quick=True`` is a reduced study for tests and notebooks (gamma step
:data:`QUICK_GAMMA_STEP`, non-linear roads of :data:`QUICK_ROAD_LENGTH` m);
every output says so.

The paper's reported findings (:data:`PAPER_REPORTED`, DESIGN.md section 5)
are used only to set them beside this run's numbers in the report; every
agree/differ verdict is computed from the run.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import itertools
import math
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__
from .criteria import TRAVEL_FACTOR, qz
from .errors import ParameterError, QuartercarError
from .io import to_jsonable, write_files
from .models.linear import critical_damping, natural_frequencies
from .optimize import Optimum, SweepResult, make_model, optimize, sweep
from .parameters import ASSUMED, ISO_CLASSES, Params, Study, assumed_in_use, paper_case

__all__ = [
    "OUTPUTS",
    "PAPER_REPORTED",
    "QUICK_GAMMA_STEP",
    "QUICK_ROAD_LENGTH",
    "VARIANT_KEYS",
    "Finding",
    "PaperStudy",
    "Progress",
    "Variant",
    "comparison",
    "driver_main",
    "feasibility_pattern",
    "qz_grid",
    "render_outputs",
    "report_markdown",
    "results_csv",
    "results_json",
    "run",
    "run_study",
    "sigterm_as_interrupt",
    "study_settings",
    "summary_json",
    "summary_text",
    "variants",
    "write_outputs",
]

#: Gamma step of the quick study (the paper's is 0.02).
QUICK_GAMMA_STEP = 0.05
#: Road length [m] of the non-linear model's realisation in the quick study.
QUICK_ROAD_LENGTH = 300.0

#: The three model variants of the study, in order.
VARIANT_KEYS: tuple[str, ...] = ("linear", "nonlinear", "nonlinear_no_friction")

#: Every output :func:`write_outputs` can write; figures as .png and .pdf.
OUTPUTS: tuple[str, ...] = (
    "fig2",
    "fig3",
    "fig4",
    "fig5",
    "results.json",
    "results.csv",
    "report.md",
)

#: What the paper reports (DESIGN.md section 5), only for the comparison in the
#: report: never used to compute anything.
PAPER_REPORTED: dict[str, Any] = {
    "linear_gamma": (0.31, 0.32),  # set 1, set 2; the same for roads B, C, D
    "no_friction_gamma": (0.29, 0.31),  # except road D, 120 km/h
    "no_friction_difference_pct": (6.5, 3.1),
    "friction_examples": {("B", 30.0): 0.12, ("D", 30.0): 0.24},
}

#: |gamma - paper| within which a value "agrees": half the paper's grid step.
AGREE_TOL = 0.01
#: |relative difference| [%] of two optima that counts as "close".
CLOSE_PCT = 10.0


@dataclass(frozen=True)
class Variant:
    """One model variant of the study.

    Attributes
    ----------
    key : str
        ``"linear"``, ``"nonlinear"`` or ``"nonlinear_no_friction"``.
    model : str
        ``"linear"`` or ``"nonlinear"`` (the name given to ``make_model``).
    friction : float or None
        Dry friction ``F_T`` [N] given to ``make_model``; ``None`` for linear.
    label : str
        For legends and tables.
    """

    key: str
    model: str
    friction: float | None
    label: str

    @property
    def has_friction(self) -> bool:
        """Whether the variant includes dry friction (``F_T > 0``)."""
        return self.friction is not None and self.friction > 0


def variants(params: Params, keys: Sequence[str] = VARIANT_KEYS) -> tuple[Variant, ...]:
    """The model variants ``keys`` for ``params`` (see :data:`VARIANT_KEYS`)."""
    f_t = float(params.nonlinear.friction)
    table = {
        "linear": Variant("linear", "linear", None, "linear"),
        "nonlinear": Variant("nonlinear", "nonlinear", f_t, f"non-linear, F_T = {f_t:g} N"),
        "nonlinear_no_friction": Variant(
            "nonlinear_no_friction", "nonlinear", 0.0, "non-linear, no friction"
        ),
    }
    out = []
    for k in keys:
        if k not in table:
            raise ParameterError(f"study variant must be one of {', '.join(table)}, got {k!r}")
        out.append(table[k])
    return tuple(out)


def study_settings(params: Params, quick: bool) -> tuple[Study, dict[str, Any]]:
    """The study grid and the non-linear model's options, full or quick."""
    study = params.study
    options: dict[str, Any] = {}
    if quick:
        if study.gamma_step < QUICK_GAMMA_STEP <= study.gamma_max - study.gamma_min:
            study = replace(study, gamma_step=QUICK_GAMMA_STEP)
        options["length"] = min(QUICK_ROAD_LENGTH, params.road.length)
    return study, options


class Progress:
    """A one-line progress bar on a stream (stderr), shown only on a terminal.

    Call it as ``progress(done, total, label)``; :meth:`close` ends the line.

    Parameters
    ----------
    enabled : bool, optional
        Default: whether ``stream`` is a terminal.
    stream : file, optional
        Default ``sys.stderr``.
    """

    def __init__(self, enabled: bool | None = None, stream: Any = None, width: int = 24) -> None:
        self.stream = stream if stream is not None else sys.stderr
        if enabled is None:
            isatty = getattr(self.stream, "isatty", None)
            enabled = bool(isatty and isatty())
        self.enabled = enabled
        self.width = width
        self._t0 = time.perf_counter()
        self._last = 0

    def __call__(self, done: int, total: int, label: str) -> None:
        if not self.enabled:
            return
        frac = done / total if total else 1.0
        n = round(self.width * frac)
        line = (
            f"\r[{'#' * n}{'.' * (self.width - n)}] {done}/{total} "
            f"{time.perf_counter() - self._t0:5.1f} s  {label}"
        )
        pad = max(0, self._last - len(line))
        self.stream.write(line + " " * pad)
        self.stream.flush()
        self._last = len(line)

    def close(self) -> None:
        """End the progress line (if one was shown)."""
        if self.enabled and self._last:
            self.stream.write("\n")
            self.stream.flush()
            self._last = 0


@dataclass(frozen=True)
class PaperStudy:
    """Everything one run of the study computed.

    Attributes
    ----------
    params : Params
    study : Study
        The grid actually used (reduced when ``quick``).
    quick : bool
    nonlinear_options : dict
        Options given to ``make_model("nonlinear", ...)`` (e.g. ``length``).
    variants : tuple of Variant
    sweeps : dict
        Variant key to :class:`~quartercar.optimize.SweepResult`.
    optima : dict
        Variant key to the list of :class:`~quartercar.optimize.Optimum`
        (empty when the optimum was not asked for).
    timings : dict
        Variant key to ``{"sweep": s, "optimize": s}`` wall-clock seconds.
    """

    params: Params
    study: Study
    quick: bool
    nonlinear_options: dict[str, Any]
    variants: tuple[Variant, ...]
    sweeps: dict[str, SweepResult]
    optima: dict[str, list[Optimum]] = field(default_factory=dict)
    timings: dict[str, dict[str, float]] = field(default_factory=dict)

    @property
    def omega01(self) -> float:
        """Lower undamped natural frequency of the linear model [rad/s]."""
        v = self.params.vehicle
        return float(natural_frequencies(v.m1, v.m2, v.k1, v.k2)[0])

    @property
    def f01(self) -> float:
        """``omega01 / 2 pi`` [Hz]."""
        return self.omega01 / (2 * math.pi)

    @property
    def c1kr(self) -> float:
        """Critical damping ``2 m1 omega01`` [N s/m]."""
        v = self.params.vehicle
        return float(critical_damping(v.m1, v.m2, v.k1, v.k2))

    @property
    def roads(self) -> tuple[str, ...]:
        """ISO classes of the roads studied."""
        return tuple(self.study.roads)

    @property
    def gammas(self) -> np.ndarray:
        """The gamma grid [-]."""
        return np.asarray(self.study.gammas, dtype=float)

    def variant(self, key: str) -> Variant:
        """The variant called ``key``."""
        for v in self.variants:
            if v.key == key:
                return v
        raise KeyError(key)

    def has(self, key: str) -> bool:
        """Whether the variant ``key`` was run."""
        return key in self.sweeps

    @property
    def quick_note(self) -> str:
        """One line saying what was reduced (empty for the full study)."""
        if not self.quick:
            return ""
        parts = [f"gamma step {self.study.gamma_step:g} ({len(self.gammas)} values)"]
        if "length" in self.nonlinear_options:
            parts.append(f"non-linear road {self.nonlinear_options['length']:g} m")
        return "QUICK MODE (reduced study, not the paper's resolution): " + ", ".join(parts)


def run_study(
    params: Params | None = None,
    *,
    quick: bool = False,
    variant_keys: Sequence[str] = VARIANT_KEYS,
    with_optima: bool = True,
    progress: Callable[[int, int, str], None] | None = None,
    executor: Executor | None = None,
) -> PaperStudy:
    """Sweep (and optimise) every road, speed and gamma for each model variant.

    Parameters
    ----------
    params : Params, optional
        Default: the paper case.
    quick : bool
        Reduced study (see :func:`study_settings`).
    variant_keys : sequence of str
        Which of :data:`VARIANT_KEYS` to run.
    with_optima : bool
        Also find the optimum (grid and NLP) for every weight set.
    progress : callable, optional
        Called as ``progress(done, total, label)`` before each step.
    executor : concurrent.futures.Executor, optional
        Runs the non-linear simulations of each sweep in parallel processes
        (results do not depend on it).

    Raises
    ------
    QuartercarError
        From the models or the optimiser (e.g. the non-linear model is not
        available).
    """
    params = params or paper_case()
    study, options = study_settings(params, quick)
    chosen = variants(params, variant_keys)
    roads = [params.road.with_class(r) for r in study.roads]
    total = len(chosen) * len(roads) * (2 if with_optima else 1)
    done = 0
    sweeps: dict[str, SweepResult] = {}
    optima: dict[str, list[Optimum]] = {}
    timings: dict[str, dict[str, float]] = {}

    def step(label: str) -> None:
        if progress is not None:
            progress(done, total, label)

    for var in chosen:
        t_sweep = t_opt = 0.0
        step(f"{var.label}: building the model")
        t0 = time.perf_counter()
        if var.model == "linear":
            model = make_model("linear", params)
        else:
            model = make_model(
                "nonlinear", params, friction=var.friction, executor=executor, **options
            )
        t_sweep += time.perf_counter() - t0
        parts: list[SweepResult] = []
        found: list[Optimum] = []
        for road in roads:
            step(f"{var.label}, road {road.name}: sweep")
            t0 = time.perf_counter()
            part = sweep(model, params, roads=[road], study=study)
            part = replace(part, model=var.model, friction=var.friction)
            t_sweep += time.perf_counter() - t0
            done += 1
            parts.append(part)
            if with_optima:
                step(f"{var.label}, road {road.name}: optimum")
                t0 = time.perf_counter()
                found += optimize(model, part, study.weights, study.travel_limit, params)
                t_opt += time.perf_counter() - t0
                done += 1
        sweeps[var.key] = replace(
            parts[0],
            roads=tuple(roads),
            sigma=np.concatenate([p.sigma for p in parts], axis=0),
        )
        optima[var.key] = found
        timings[var.key] = {"sweep": t_sweep, "optimize": t_opt}
    step("done")
    return PaperStudy(
        params=params,
        study=study,
        quick=quick,
        nonlinear_options=options,
        variants=chosen,
        sweeps=sweeps,
        optima=optima,
        timings=timings,
    )


# --------------------------------------------------------------------------- derived numbers


def qz_grid(result: SweepResult, weights: Sequence[Sequence[float]]) -> np.ndarray:
    """Qz [%] on the sweep's grid, shape ``(n_roads, n_speeds, n_weights, n_gamma)``."""
    out = np.empty((len(result.roads), len(result.speeds_kmh), len(weights), len(result.gammas)))
    for i in range(len(result.roads)):
        norms = result.normalisations(i)
        s = result.sigma[i]
        for j in range(len(result.speeds_kmh)):
            for k, w in enumerate(weights):
                out[i, j, k] = qz(s[j, :, 0], s[j, :, 1], norms[j], w)
    return out


def feasibility_pattern(result: SweepResult, travel_limit: float) -> dict[tuple[str, float], str]:
    """Where ``6 sigma_uz <= r_zg`` holds on the grid, per (road, speed).

    Values: ``"all"``, ``"none"``, ``"gamma >= g"`` (feasible from g on),
    ``"gamma <= g"`` or ``"mixed"``.
    """
    g = result.gammas
    out = {}
    for i, road in enumerate(result.roads):
        for j, v in enumerate(result.speeds_kmh):
            ok = TRAVEL_FACTOR * result.sigma[i, j, :, 2] <= travel_limit
            out[(road.name, float(v))] = _pattern(ok, g)
    return out


def _pattern(ok: np.ndarray, g: np.ndarray) -> str:
    if ok.all():
        return "all"
    if not ok.any():
        return "none"
    first = int(np.argmax(ok))
    if ok[first:].all():
        return f"gamma >= {g[first]:.2f}"
    last = len(ok) - 1 - int(np.argmax(ok[::-1]))
    if ok[: last + 1].all():
        return f"gamma <= {g[last]:.2f}"
    return "mixed"


def _optimum_entry(o: Optimum, var: Variant) -> dict[str, Any]:
    return {
        "model": var.model,
        "friction": var.has_friction,
        "friction_N": var.friction,
        "variant": var.key,
        "road": o.road,
        "speed_kmh": o.speed_kmh,
        "weights": list(o.weights),
        "gamma_grid": o.gamma_grid,
        "gamma_nlp": o.gamma,
        "c1": o.c1,
        "Qz": o.Qz,
        "Qz_grid": o.Qz_grid,
        "feasible": o.feasible,
        "travel_binding": bool(o.feasible and o.travel_margin <= 1e-6 * o.sigma_uz),
        "sigma_a": o.sigma_a,
        "sigma_F": o.sigma_F,
        "sigma_uz": o.sigma_uz,
        "agrees_with_grid": o.agrees_with_grid,
        "solver_status": o.solver_status,
    }


def _entries(ps: PaperStudy, key: str) -> list[dict[str, Any]]:
    if key not in ps.optima:
        return []
    var = ps.variant(key)
    return [_optimum_entry(o, var) for o in ps.optima[key]]


def _sigma_records(ps: PaperStudy) -> list[dict[str, Any]]:
    r_zg = ps.study.travel_limit
    rows = []
    for var in ps.variants:
        res = ps.sweeps[var.key]
        for rec in res.records():
            rows.append(
                {
                    "variant": var.key,
                    "model": var.model,
                    "friction": var.has_friction,
                    "friction_N": var.friction,
                    **rec,
                    "travel_ok": bool(TRAVEL_FACTOR * rec["sigma_uz"] <= r_zg),
                }
            )
    return rows


def _c1_equations(ps: PaperStudy, key: str = "linear") -> list[dict[str, Any]]:
    """Eq. 16-17: the representative optimum per weight set and its c1."""
    out = []
    entries = [e for e in _entries(ps, key) if e["feasible"] and not e["travel_binding"]]
    for w in ps.study.weights:
        gs = np.array([e["gamma_nlp"] for e in entries if tuple(e["weights"]) == w])
        if gs.size == 0:
            continue
        gamma = float(np.median(gs))
        out.append(
            {
                "variant": key,
                "weights": list(w),
                "gamma": gamma,
                "gamma_min": float(gs.min()),
                "gamma_max": float(gs.max()),
                "c1": gamma * ps.c1kr,
                "cases": int(gs.size),
            }
        )
    return out


# --------------------------------------------------------------------------- comparison


@dataclass(frozen=True)
class Finding:
    """One of the paper's findings set beside this run's numbers.

    Attributes
    ----------
    topic : str
    paper : str
        What the paper reports.
    run : str
        What this run gives.
    agrees : bool or None
        ``None`` when this run cannot decide (variant not run).
    why : str
        Why they agree or differ (what in the run decides it).
    """

    topic: str
    paper: str
    run: str
    agrees: bool | None
    why: str = ""

    @property
    def verdict(self) -> str:
        """``"agrees"``, ``"differs"`` or ``"not checked"``."""
        return {True: "agrees", False: "differs", None: "not checked"}[self.agrees]


def _by_case(entries: list[dict[str, Any]]) -> dict[tuple[str, float, tuple], dict[str, Any]]:
    return {(e["road"], float(e["speed_kmh"]), tuple(e["weights"])): e for e in entries}


def _fmt_range(xs: Sequence[float]) -> str:
    xs = list(xs)
    if not xs:
        return "-"
    lo, hi = min(xs), max(xs)
    return f"{lo:.3f}" if hi - lo < 5e-4 else f"{lo:.3f}-{hi:.3f}"


def _set_name(ps: PaperStudy, w: tuple) -> str:
    k = list(ps.study.weights).index(tuple(w)) + 1 if tuple(w) in ps.study.weights else 0
    return f"set {k} (w_k = {w[0]:g}, w_b = {w[1]:g})" if k else f"w = {w}"


def comparison(ps: PaperStudy) -> list[Finding]:
    """The paper's findings (DESIGN.md section 5), point by point, with verdicts."""
    out: list[Finding] = []
    w_sets = list(ps.study.weights)
    quick_why = (
        " This is a quick run: the non-linear statistics come from short roads "
        "and carry several per cent of statistical error."
        if ps.quick
        else ""
    )
    lin = _entries(ps, "linear")
    nl = _entries(ps, "nonlinear")
    nf = _entries(ps, "nonlinear_no_friction")

    def free(entries: list[dict[str, Any]], w: tuple) -> list[dict[str, Any]]:
        """Optima that the travel limit does not decide."""
        return [
            e
            for e in entries
            if tuple(e["weights"]) == tuple(w) and e["feasible"] and not e["travel_binding"]
        ]

    # 1. linear optimum 0.31 / 0.32
    if lin:
        parts, ok_all, binding = [], True, []
        for w, ref in zip(w_sets, PAPER_REPORTED["linear_gamma"], strict=False):
            gs = [e["gamma_nlp"] for e in free(lin, w)]
            ok = bool(gs) and all(abs(g - ref) <= AGREE_TOL for g in gs)
            ok_all &= ok
            parts.append(f"{_set_name(ps, w)}: gamma = {_fmt_range(gs)} (paper {ref:.2f})")
        binding = [
            f"{r} {v:g} km/h"
            for r, v in sorted(
                {
                    (e["road"], e["speed_kmh"])
                    for e in lin
                    if not e["feasible"] or e["travel_binding"]
                }
            )
        ]
        run_txt = "; ".join(parts) + " over the cases the travel limit does not decide"
        if binding:
            run_txt += f" (travel limit decides or is violated: {', '.join(binding)})"
        out.append(
            Finding(
                "Linear optimum",
                "gamma = 0.31 (set 1) and 0.32 (set 2)",
                run_txt,
                ok_all,
                "k1 and k2 are assumed (DESIGN.md section 5), chosen to give this optimum; "
                f"agreement means within {AGREE_TOL} (half the paper's grid step)."
                + ("" if ok_all else " The difference points at k1, k2 or the assumed WP reading."),
            )
        )
        # 2. identical across roads
        spreads = []
        for w in w_sets:
            cases = _by_case(free(lin, w))
            for v in ps.study.speeds_kmh:
                gs = [cases[(r, v, tuple(w))]["gamma_nlp"] for r in ps.roads if (r, v, w) in cases]
                if len(gs) > 1:
                    spreads.append(max(gs) - min(gs))
        spread = max(spreads) if spreads else float("nan")
        same = bool(spreads) and spread <= AGREE_TOL
        out.append(
            Finding(
                "Linear optimum, road dependence",
                "identical for roads B, C and D",
                f"largest spread across roads at one speed and weight set: {spread:.2g} "
                "(cases the travel limit does not decide)",
                same if spreads else None,
                "In a linear model every sigma scales with sqrt(S_d(Omega0)) and eq. 8-9 "
                "divide that scale out, so only the travel constraint can separate the roads.",
            )
        )
    # 3-6. non-linear with friction
    if lin and nl:
        lin_c, nl_c = _by_case(lin), _by_case(nl)
        common = [k for k in nl_c if k in lin_c]
        lower = [k for k in common if nl_c[k]["gamma_nlp"] < lin_c[k]["gamma_nlp"]]
        out.append(
            Finding(
                "Friction lowers the optimum",
                "the non-linear optimum is lower than the linear one for every road and speed",
                f"lower in {len(lower)} of {len(common)} cases; non-linear gamma "
                f"{_fmt_range([nl_c[k]['gamma_nlp'] for k in common])}",
                bool(common) and len(lower) == len(common),
                "The shift is set by the dry friction F_T and its smoothing v_eps, both assumed "
                "(chosen to match the paper's friction shift)." + quick_why,
            )
        )
        rising, n_cmp = 0, 0
        for w in w_sets:
            for v in ps.study.speeds_kmh:
                gs = [nl_c.get((r, v, tuple(w))) for r in ps.roads]
                if all(e is not None for e in gs) and len(gs) > 1:
                    n_cmp += 1
                    vals = [e["gamma_nlp"] for e in gs]
                    rising += all(a < b for a, b in itertools.pairwise(vals))
        out.append(
            Finding(
                "Friction optimum rises with road roughness",
                "the worse the road (B to C to D), the higher the optimum, for both weight sets",
                f"rises strictly with roughness at {rising} of {n_cmp} (speed, weight set) pairs",
                rising == n_cmp if n_cmp else None,
                "Friction matters less as the suspension velocities grow with roughness, so "
                "the viscous damper has to take over more of the damping." + quick_why,
            )
        )
        ex, ok_ex = [], True
        for (r, v), ref in PAPER_REPORTED["friction_examples"].items():
            e = nl_c.get((r, v, tuple(w_sets[0])))
            if e is not None:
                ex.append(f"road {r}, {v:g} km/h: {e['gamma_nlp']:.3f} (paper {ref:.2f})")
                ok_ex &= abs(e["gamma_nlp"] - ref) <= AGREE_TOL
        out.append(
            Finding(
                "Friction optimum, extremes",
                "0.12 on road B and 0.24 on road D at 30 km/h (optimum doubled), set 1",
                "; ".join(ex) + f", {_set_name(ps, w_sets[0])}" if ex else "cases not run",
                ok_ex if len(ex) == len(PAPER_REPORTED["friction_examples"]) else None,
                "F_T = 150 N and v_eps = 0.01 m/s are assumed; the extremes depend on them "
                "directly." + quick_why,
            )
        )
        diffs = {}
        for r in ps.roads:
            d = [
                lin_c[k]["gamma_nlp"] - nl_c[k]["gamma_nlp"]
                for k in common
                if k[0] == r and lin_c[k]["feasible"] and nl_c[k]["feasible"]
            ]
            if d:
                diffs[r] = float(np.mean(d))
        vals = [diffs[r] for r in ps.roads if r in diffs]
        out.append(
            Finding(
                "Better road, bigger difference",
                "the better the road, the bigger the difference between the models' optima",
                "mean (linear - non-linear) gamma by road: "
                + ", ".join(f"{r} {diffs[r]:.3f}" for r in ps.roads if r in diffs),
                all(a > b for a, b in itertools.pairwise(vals)) if len(vals) > 1 else None,
                "Same mechanism as above: friction weighs most where the road excites the "
                "suspension least." + quick_why,
            )
        )
    # 7. weight set 2 above set 1, per model
    if len(w_sets) >= 2:
        parts, ok_all, any_run = [], True, False
        for key in ("linear", "nonlinear", "nonlinear_no_friction"):
            entries = _entries(ps, key)
            if not entries:
                continue
            any_run = True
            c = _by_case(entries)
            pairs = [
                (c[(r, v, w_sets[0])], c[(r, v, w_sets[1])])
                for r in ps.roads
                for v in ps.study.speeds_kmh
                if (r, v, w_sets[0]) in c and (r, v, w_sets[1]) in c
            ]
            pairs = [(a, b) for a, b in pairs if a["feasible"] and not a["travel_binding"]]
            higher = sum(b["gamma_nlp"] > a["gamma_nlp"] for a, b in pairs)
            ok_all &= higher == len(pairs)
            parts.append(f"{ps.variant(key).label}: higher in {higher} of {len(pairs)}")
        out.append(
            Finding(
                "Set 2 optimum above set 1",
                "with safety weighted 1.5 times comfort the optimum is somewhat higher, "
                "for both models",
                "; ".join(parts) + " (cases the travel limit does not decide)",
                ok_all if any_run else None,
                "More weight on sigma_F moves the optimum toward the sigma_F minimum, which lies "
                "at higher damping than the sigma_a minimum.",
            )
        )
    # 8-9. non-linear without friction
    if nf:
        nf_c = _by_case(nf)
        top = max(ps.study.speeds_kmh)
        keep = [k for k in nf_c if not (k[0] == ps.roads[-1] and k[1] == top)]
        parts, ok_all = [], True
        for w, ref in zip(w_sets, PAPER_REPORTED["no_friction_gamma"], strict=False):
            gs = [
                nf_c[k]["gamma_nlp"]
                for k in keep
                if k[2] == tuple(w) and nf_c[k]["feasible"] and not nf_c[k]["travel_binding"]
            ]
            med = float(np.median(gs)) if gs else float("nan")
            ok_all &= bool(gs) and abs(med - ref) <= AGREE_TOL
            parts.append(
                f"{_set_name(ps, w)}: median {med:.3f}, range {_fmt_range(gs)} (paper {ref:.2f})"
            )
        out.append(
            Finding(
                "Non-linear optimum without friction",
                f"about 0.29 (set 1) and 0.31 (set 2), except road D at {top:g} km/h",
                "; ".join(parts) + f" (road {ps.roads[-1]} at {top:g} km/h left out)",
                ok_all,
                "Without friction the remaining non-linearities (progressive spring and tyre, "
                "lift-off) are assumed characteristics (a2..a5, b3, delta0)." + quick_why,
            )
        )
        if lin:
            lin_c = _by_case(lin)
            parts, ok_all = [], True
            for w, ref in zip(w_sets, PAPER_REPORTED["no_friction_difference_pct"], strict=False):
                d = [
                    100.0 * (lin_c[k]["gamma_nlp"] - nf_c[k]["gamma_nlp"]) / lin_c[k]["gamma_nlp"]
                    for k in keep
                    if k[2] == tuple(w) and k in lin_c
                ]
                med = float(np.median(d)) if d else float("nan")
                ok_all &= bool(d) and abs(med) <= CLOSE_PCT
                parts.append(f"{_set_name(ps, w)}: median {med:.1f} % (paper {ref:.1f} %)")
            out.append(
                Finding(
                    "Friction-free optimum close to linear",
                    "close to the linear optimum: (linear - non-linear) / linear about "
                    "6.5 % (set 1) and 3.1 % (set 2)",
                    "; ".join(parts),
                    ok_all,
                    f"'Close' means a median difference within {CLOSE_PCT:g} % (the paper calls "
                    "6.5 % close); the paper's percentages themselves are matched only if the "
                    "medians above equal them." + quick_why,
                )
            )
    # 10. sigma_uz lower for the non-linear model
    if ps.has("linear") and ps.has("nonlinear"):
        a = ps.sweeps["linear"].sigma[..., 2]
        b = ps.sweeps["nonlinear"].sigma[..., 2]
        frac = float(np.mean(b < a))
        ratio = float(np.median(b / a))
        out.append(
            Finding(
                "sigma_uz lower for the non-linear model",
                "in qualitative terms the curves are alike, but the non-linear values are "
                "considerably lower",
                f"non-linear sigma_uz below linear at {100 * frac:.0f} % of the grid points; "
                f"median ratio {ratio:.2f}",
                frac == 1.0,
                "Friction and the progressive spring (assumed a3, a5) reduce the deflection."
                + quick_why,
            )
        )
    # 11-12. feasibility patterns
    r_zg = ps.study.travel_limit
    expect = {
        "linear": (
            "road B: met everywhere; road C: met only above some gamma; road D: met only "
            "up to 60 km/h (above some gamma)"
        ),
        "nonlinear": (
            "roads B and C: met at every speed and gamma; road D: met only up to 60 km/h "
            "(above some gamma)"
        ),
    }
    for key, paper_txt in expect.items():
        if not ps.has(key):
            continue
        pat = feasibility_pattern(ps.sweeps[key], r_zg)
        ok = _check_pattern(pat, ps, strict_c=key == "nonlinear")
        out.append(
            Finding(
                f"Travel constraint, {ps.variant(key).label}",
                paper_txt,
                "; ".join(
                    f"{r}: " + ", ".join(f"{v:g} km/h {pat[(r, v)]}" for v in ps.study.speeds_kmh)
                    for r in ps.roads
                ),
                ok,
                "Where the boundary falls depends on the roads' S_d(Omega0), assumed as the "
                "ISO 8608 class means; a road at the rough end of its class moves it."
                + (quick_why if key != "linear" else ""),
            )
        )
    return out


def _check_pattern(
    pat: dict[tuple[str, float], str], ps: PaperStudy, strict_c: bool
) -> bool | None:
    roads = set(ps.roads)
    if not {"B", "C", "D"} <= roads:
        return None
    speeds = ps.study.speeds_kmh
    low = [v for v in speeds if v <= 60.0]
    high = [v for v in speeds if v > 60.0]
    ok = all(pat[("B", v)] == "all" for v in speeds)
    if strict_c:
        ok &= all(pat[("C", v)] == "all" for v in speeds)
    else:
        ok &= all(pat[("C", v)] == "all" or pat[("C", v)].startswith("gamma >=") for v in speeds)
        ok &= any(pat[("C", v)] != "all" for v in speeds)
    ok &= all(pat[("D", v)] == "all" or pat[("D", v)].startswith("gamma >=") for v in low)
    ok &= all(pat[("D", v)] == "none" for v in high)
    return bool(ok)


# --------------------------------------------------------------------------- outputs


_UNITS = {
    "sigma_a": "m/s^2",
    "sigma_F": "N",
    "sigma_uz": "m",
    "gamma": "-",
    "c1": "N s/m",
    "Qz": "%",
    "speed_kmh": "km/h",
    "friction_N": "N",
    "omega01": "rad/s",
    "f01": "Hz",
    "c1kr": "N s/m",
    "travel_limit": "m",
}


def results_json(ps: PaperStudy) -> dict[str, Any]:
    """The content of ``results.json``: every sigma, the optima and the setup."""
    assumed = assumed_in_use(ps.params)
    return {
        "title": "Lozia & Zdanowicz (2016) study reproduced by quartercar",
        "quartercar_version": __version__,
        "quick": ps.quick,
        "note": ps.quick_note or "full study",
        "omega01": ps.omega01,
        "f01": ps.f01,
        "c1kr": ps.c1kr,
        "tyre_b1": _tyre(ps)[0],
        "tyre_b2": _tyre(ps)[1],
        "assumed": assumed,
        "assumed_values": {k: ASSUMED[k] for k in assumed},
        "study": {
            "roads": list(ps.roads),
            "road_sd0": {r: ISO_CLASSES[r] for r in ps.roads},
            "speeds_kmh": list(ps.study.speeds_kmh),
            "gammas": ps.gammas,
            "gamma_step": ps.study.gamma_step,
            "weights": [list(w) for w in ps.study.weights],
            "travel_limit": ps.study.travel_limit,
            "nonlinear_options": ps.nonlinear_options,
        },
        "models": [
            {
                "variant": v.key,
                "model": v.model,
                "friction": v.has_friction,
                "friction_N": v.friction,
                "label": v.label,
            }
            for v in ps.variants
        ],
        "sigma": _sigma_records(ps),
        "optima": [e for v in ps.variants for e in _entries(ps, v.key)],
        "c1_eq16_17": _c1_equations(ps),
        "comparison": [
            {"topic": f.topic, "paper": f.paper, "run": f.run, "verdict": f.verdict}
            for f in comparison(ps)
        ],
        "timings_s": ps.timings,
        "units": _UNITS,
    }


_CSV_COLUMNS = (
    "variant",
    "model",
    "friction",
    "friction_N",
    "road",
    "speed_kmh",
    "gamma",
    "c1",
    "sigma_a",
    "sigma_F",
    "sigma_uz",
    "travel_ok",
    "quick",
)


def results_csv(ps: PaperStudy) -> str:
    """``results.csv``: the sigma table in long form (one row per variant, road,
    speed and gamma), SI units, speeds in km/h; column ``quick`` marks a
    reduced run."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=_CSV_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for rec in _sigma_records(ps):
        row = {k: rec.get(k) for k in _CSV_COLUMNS}
        row["friction_N"] = "" if rec["friction_N"] is None else f"{rec['friction_N']:g}"
        row["quick"] = ps.quick
        for k in ("c1", "sigma_a", "sigma_F", "sigma_uz"):
            row[k] = repr(float(rec[k]))
        writer.writerow(row)
    return buf.getvalue()


def _md_table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def report_markdown(ps: PaperStudy) -> str:
    """``report.md``: optima, eq. 16-17, feasibility and the comparison with the paper."""
    lines: list[str] = ["# Lozia & Zdanowicz (2016) reproduced with quartercar", ""]
    if ps.quick:
        lines += [f"> **{ps.quick_note}.** Do not read the paper comparison from it.", ""]
    lines += [
        f"quartercar {__version__}. Paper case: m1 = {ps.params.vehicle.m1:g} kg, "
        f"m2 = {ps.params.vehicle.m2:g} kg, c2 = {ps.params.vehicle.c2:g} N s/m, "
        f"r_zg = {ps.study.travel_limit:g} m; roads {', '.join(ps.roads)}; "
        f"V = {', '.join(f'{v:g}' for v in ps.study.speeds_kmh)} km/h; "
        f"gamma = {ps.gammas[0]:.2f} to {ps.gammas[-1]:.2f} in steps of "
        f"{ps.study.gamma_step:g} ({len(ps.gammas)} values).",
        "",
        f"Derived: omega01 = {ps.omega01:.4f} rad/s, f01 = {ps.f01:.4f} Hz, "
        f"c1kr = {ps.c1kr:.1f} N s/m; tyre b1 = {_tyre(ps)[0]:.0f} N/m, "
        f"b2 = {_tyre(ps)[1]:.0f} N/m^2 (from Fs2(delta0) = (m1+m2) g, Fs2'(delta0) = k2).",
        "",
        "Models: "
        + "; ".join(v.label for v in ps.variants)
        + "."
        + (
            f" Non-linear model options: {ps.nonlinear_options}."
            if ps.nonlinear_options and any(v.model == "nonlinear" for v in ps.variants)
            else ""
        ),
        "",
        "## Assumed parameters",
        "",
        "The paper's text lost these numbers; the values used are **assumed** "
        "(DESIGN.md section 5):",
        "",
    ]
    lines += [f"- **assumed** `{k}`: {ASSUMED[k]}" for k in assumed_in_use(ps.params)]
    lines += [""]

    eqs = _c1_equations(ps)
    lines += ["## Optimum damping, eq. 16-17 (linear model)", ""]
    if eqs:
        for n, e in enumerate(eqs, start=16):
            lines.append(
                f"- eq. {n}, {_set_name(ps, tuple(e['weights']))}: c1 = {e['gamma']:.3f} c1kr "
                f"= {e['gamma']:.3f} x {ps.c1kr:.1f} = **{e['c1']:.0f} N s/m** "
                f"(median NLP gamma over {e['cases']} cases the travel limit does not decide; "
                f"range {_fmt_range([e['gamma_min'], e['gamma_max']])})"
            )
    else:
        lines.append("- linear optima not computed in this run")
    lines += [""]

    lines += ["## Optima", ""]
    lines += [
        "gamma_grid: best feasible grid point; gamma_NLP: Ipopt optimum over the continuous "
        "gamma domain (for an infeasible case, the gamma closest to meeting 6 sigma_uz <= r_zg). "
        "'binding': the travel limit decides the optimum.",
        "",
    ]
    for var in ps.variants:
        entries = _entries(ps, var.key)
        if not entries:
            continue
        n_agree = sum(e["agrees_with_grid"] for e in entries)
        lines += [
            f"### {var.label}",
            "",
            f"NLP within one grid step of the grid optimum (and not below its Qz) in "
            f"{n_agree} of {len(entries)} cases.",
            "",
        ]
        rows = [
            [
                e["road"],
                f"{e['speed_kmh']:g}",
                f"{e['weights'][0]:g}/{e['weights'][1]:g}",
                f"{e['gamma_grid']:.2f}",
                f"{e['gamma_nlp']:.3f}",
                f"{e['c1']:.0f}",
                f"{e['Qz']:.2f}",
                ("binding" if e["travel_binding"] else "yes") if e["feasible"] else "**NO**",
            ]
            for e in entries
        ]
        lines += [
            _md_table(
                [
                    "road",
                    "V km/h",
                    "w_k/w_b",
                    "gamma_grid",
                    "gamma_NLP",
                    "c1 N s/m",
                    "Qz %",
                    "feasible",
                ],
                rows,
            ),
            "",
        ]

    lines += ["## Feasibility of 6 sigma_uz <= r_zg on the gamma grid", ""]
    for var in ps.variants:
        pat = feasibility_pattern(ps.sweeps[var.key], ps.study.travel_limit)
        rows = [[r] + [pat[(r, v)] for v in ps.study.speeds_kmh] for r in ps.roads]
        lines += [
            f"### {var.label}",
            "",
            _md_table(["road"] + [f"{v:g} km/h" for v in ps.study.speeds_kmh], rows),
            "",
        ]

    lines += ["## Comparison with the paper", ""]
    lines += [
        "Each point sets a finding the paper reports (DESIGN.md section 5) beside this "
        "run's numbers; the verdict is computed from them.",
        "",
    ]
    for n, f in enumerate(comparison(ps), start=1):
        lines += [
            f"{n}. **{f.topic}: {f.verdict}.**",
            f"   - paper: {f.paper}",
            f"   - this run: {f.run}",
        ]
        if f.why:
            lines.append(f"   - why: {f.why}")
    lines += [""]

    lines += ["## Timings (wall clock)", ""]
    rows = [
        [ps.variant(k).label, f"{t['sweep']:.2f}", f"{t['optimize']:.2f}"]
        for k, t in ps.timings.items()
    ]
    lines += [_md_table(["model", "sweep s", "optimum s"], rows), ""]
    return "\n".join(lines)


def _needs(outputs: Sequence[str]) -> tuple[tuple[str, ...], bool]:
    """Variants and whether optima are needed for ``outputs``."""
    bad = [o for o in outputs if o not in OUTPUTS]
    if bad:
        raise ParameterError(f"outputs must be among {', '.join(OUTPUTS)}, got {bad!r}")
    keys: set[str] = set()
    optima = False
    for o in outputs:
        if o in ("fig2", "fig3"):
            keys |= {"linear", "nonlinear"}
        elif o == "fig4":
            keys |= {"linear", "nonlinear"}
            optima = True
        elif o == "fig5":
            keys |= {"linear", "nonlinear_no_friction"}
            optima = True
        else:
            keys |= set(VARIANT_KEYS)
            optima = True
    return tuple(k for k in VARIANT_KEYS if k in keys), optima


def render_outputs(ps: PaperStudy, outputs: Sequence[str] = OUTPUTS) -> dict[str, bytes]:
    """Every output file's name and content, rendered in memory."""
    from . import plotting

    files: dict[str, bytes] = {}
    for o in outputs:
        if o.startswith("fig"):
            fig = plotting.FIGURES[o](ps)
            for fmt in ("png", "pdf"):
                files[f"{o}.{fmt}"] = plotting.figure_bytes(fig, fmt)
        elif o == "results.json":
            import json

            files[o] = (json.dumps(to_jsonable(results_json(ps)), indent=2) + "\n").encode()
        elif o == "results.csv":
            files[o] = results_csv(ps).encode()
        elif o == "report.md":
            files[o] = report_markdown(ps).encode()
    return files


@contextlib.contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """Within the block, SIGTERM raises KeyboardInterrupt (as Ctrl-C does)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old if old is not None else signal.SIG_DFL)


def write_outputs(
    ps: PaperStudy, out_dir: str | Path, outputs: Sequence[str] = OUTPUTS
) -> list[Path]:
    """Render ``outputs`` in memory, then write each file atomically into ``out_dir``.

    Returns the paths written. Nothing is written if rendering fails or is
    interrupted; an interrupt during the writing is held until every file is
    written.
    """
    return write_files(out_dir, render_outputs(ps, outputs))


def run(
    out_dir: str | Path = "results",
    params: Params | None = None,
    *,
    quick: bool = False,
    outputs: Sequence[str] = OUTPUTS,
    progress: Progress | None = None,
    executor: Executor | None = None,
) -> tuple[PaperStudy, list[Path]]:
    """Run the study for ``outputs`` and write them into ``out_dir``.

    SIGTERM is turned into KeyboardInterrupt for the whole run; the progress
    line (if any) is closed before returning or raising.
    """
    keys, with_optima = _needs(outputs)
    try:
        with sigterm_as_interrupt():
            ps = run_study(
                params,
                quick=quick,
                variant_keys=keys,
                with_optima=with_optima,
                progress=progress,
                executor=executor,
            )
            if progress is not None:
                progress.close()
            return ps, write_outputs(ps, out_dir, outputs)
    finally:
        if progress is not None:
            progress.close()


def summary_json(ps: PaperStudy, files: Sequence[Path]) -> dict[str, Any]:
    """The JSON object ``quartercar paper --json`` prints."""
    data = results_json(ps)
    return {
        "quick": data["quick"],
        "note": data["note"],
        "files": [str(f) for f in files],
        "omega01": data["omega01"],
        "f01": data["f01"],
        "c1kr": data["c1kr"],
        "assumed": data["assumed"],
        "optima": data["optima"],
        "c1_eq16_17": data["c1_eq16_17"],
        "comparison": data["comparison"],
        "timings_s": data["timings_s"],
    }


def _tyre(ps: PaperStudy) -> tuple[float, float, float]:
    """``(b1, b2, b3)`` of the non-linear tyre (DESIGN.md section 5)."""
    return ps.params.nonlinear.tyre_coeffs(ps.params.vehicle)


def summary_text(ps: PaperStudy, files: Sequence[Path]) -> str:
    """The text ``quartercar paper`` prints."""
    lines = ["Lozia & Zdanowicz (2016) study"]
    if ps.quick:
        lines.append(ps.quick_note)
    lines.append(
        f"omega01 = {ps.omega01:.4f} rad/s, f01 = {ps.f01:.4f} Hz, c1kr = {ps.c1kr:.1f} N s/m; "
        f"tyre b1 = {_tyre(ps)[0]:.0f} N/m, b2 = {_tyre(ps)[1]:.0f} N/m^2"
    )
    assumed = assumed_in_use(ps.params)
    if assumed:
        lines.append("assumed values in use (DESIGN.md section 5): " + ", ".join(assumed))
    for n, e in enumerate(_c1_equations(ps), start=16):
        lines.append(
            f"eq. {n} {_set_name(ps, tuple(e['weights']))}: gamma = {e['gamma']:.3f}, "
            f"c1 = {e['c1']:.0f} N s/m"
        )
    for f in comparison(ps):
        lines.append(f"{f.verdict:>11}: {f.topic}")
    t = sum(v["sweep"] + v["optimize"] for v in ps.timings.values())
    lines.append(f"computed in {t:.1f} s; wrote {len(files)} files:")
    lines += [f"  {f}" for f in files]
    return "\n".join(lines)


def study_driver(
    argv: Sequence[str] | None,
    description: str | None,
    job: Callable[[str, Params, bool], tuple[str | None, Sequence[Path]]],
) -> int:
    """Entry point of a ``studies/`` driver: ``--out DIR [--quick] [--params F]``.

    ``job(out_dir, params, quick)`` runs the study and returns ``(note, files)``
    (the note, e.g. the quick-mode warning, is printed first). Returns the
    exit status (0, 2 for bad input, 130 when interrupted).
    """
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--out", default="results", metavar="DIR", help="output folder")
    parser.add_argument("--quick", action="store_true", help="reduced study (tests, notebooks)")
    parser.add_argument("--params", metavar="FILE", help="TOML parameter file")
    args = parser.parse_args(argv)
    try:
        if args.params:
            from .config import load_params

            params = load_params(args.params)
        else:
            params = paper_case()
        note, files = job(args.out, params, args.quick)
    except QuartercarError as exc:
        sys.stderr.write(f"{parser.prog}: error: {exc}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"{parser.prog}: interrupted\n")
        return 130
    if note:
        print(note)
    for f in files:
        print(f)
    return 0


def driver_main(
    argv: Sequence[str] | None, outputs: Sequence[str], description: str | None = None
) -> int:
    """Entry point of the paper's ``studies/`` drivers (see :func:`study_driver`)."""

    def job(out: str, params: Params, quick: bool) -> tuple[str | None, Sequence[Path]]:
        ps, files = run(out, params, quick=quick, outputs=outputs, progress=Progress())
        return (ps.quick_note if ps.quick else None), files

    return study_driver(argv, description, job)
