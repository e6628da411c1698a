"""The paper's findings set beside this run's numbers, each with a verdict
computed from the run (:class:`Finding`).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from quartercar.criteria import feasibility_pattern
from quartercar.optimize.optimum import Optimum
from quartercar.paper.study import PaperStudy, Variant

#: What the paper reports (docs/model.md), only for the comparison in the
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


def _optimum_entry(o: Optimum, var: Variant) -> dict[str, Any]:
    return {
        "model": var.model,
        "friction": var.friction_n,
        "has_friction": var.has_friction,
        "variant": var.key,
        "road": o.road,
        "speed_kmh": o.speed_kmh,
        "weights": list(o.weights),
        "gamma_grid": o.gamma_grid,
        "gamma": o.gamma,
        "c1": o.c1,
        "Qz": o.Qz,
        "Qz_grid": o.Qz_grid,
        "feasible": o.feasible,
        "travel_active": o.travel_active,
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


def _c1_equations(ps: PaperStudy, key: str = "linear") -> list[dict[str, Any]]:
    """Eq. 16-17: the representative optimum per weight set and its c1."""
    out = []
    entries = [e for e in _entries(ps, key) if e["feasible"] and not e["travel_active"]]
    for w in ps.study.weights:
        gs = np.array([e["gamma"] for e in entries if tuple(e["weights"]) == w])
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


@dataclass(frozen=True)
class _Context:
    """What every finding rule reads from one study."""

    ps: PaperStudy
    w_sets: list
    quick_why: str
    lin: list
    nl: list
    nf: list

    def free(self, entries: list[dict[str, Any]], w: tuple) -> list[dict[str, Any]]:
        """Optima that the travel limit does not decide."""
        return [
            e
            for e in entries
            if tuple(e["weights"]) == tuple(w) and e["feasible"] and not e["travel_active"]
        ]


def _linear_findings(c: _Context) -> list[Finding]:
    """1. linear optimum 0.31 / 0.32"""
    ps = c.ps
    w_sets = c.w_sets
    lin = c.lin
    free = c.free
    out: list[Finding] = []
    if lin:
        parts, ok_all, binding = [], True, []
        for w, ref in zip(w_sets, PAPER_REPORTED["linear_gamma"], strict=False):
            gs = [e["gamma"] for e in free(lin, w)]
            ok = bool(gs) and all(abs(g - ref) <= AGREE_TOL for g in gs)
            ok_all &= ok
            parts.append(f"{_set_name(ps, w)}: gamma = {_fmt_range(gs)} (paper {ref:.2f})")
        binding = [
            f"{r} {v:g} km/h"
            for r, v in sorted(
                {
                    (e["road"], e["speed_kmh"])
                    for e in lin
                    if not e["feasible"] or e["travel_active"]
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
                "k1 and k2 are assumed (docs/model.md), chosen to give this optimum; "
                f"agreement means within {AGREE_TOL} (half the paper's grid step)."
                + ("" if ok_all else " The difference points at k1, k2 or the assumed WP reading."),
            )
        )
        # 2. identical across roads
        spreads = []
        for w in w_sets:
            cases = _by_case(free(lin, w))
            for v in ps.study.speeds_kmh:
                gs = [cases[(r, v, tuple(w))]["gamma"] for r in ps.roads if (r, v, w) in cases]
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
    return out


def _friction_findings(c: _Context) -> list[Finding]:
    """3-6. non-linear with friction"""
    ps = c.ps
    w_sets = c.w_sets
    quick_why = c.quick_why
    lin = c.lin
    nl = c.nl
    out: list[Finding] = []
    if lin and nl:
        lin_c, nl_c = _by_case(lin), _by_case(nl)
        common = [k for k in nl_c if k in lin_c]
        lower = [k for k in common if nl_c[k]["gamma"] < lin_c[k]["gamma"]]
        out.append(
            Finding(
                "Friction lowers the optimum",
                "the non-linear optimum is lower than the linear one for every road and speed",
                f"lower in {len(lower)} of {len(common)} cases; non-linear gamma "
                f"{_fmt_range([nl_c[k]['gamma'] for k in common])}",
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
                    vals = [e["gamma"] for e in gs]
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
                ex.append(f"road {r}, {v:g} km/h: {e['gamma']:.3f} (paper {ref:.2f})")
                ok_ex &= abs(e["gamma"] - ref) <= AGREE_TOL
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
                lin_c[k]["gamma"] - nl_c[k]["gamma"]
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
    return out


def _weight_set_findings(c: _Context) -> list[Finding]:
    """7. weight set 2 above set 1, per model"""
    ps = c.ps
    w_sets = c.w_sets
    out: list[Finding] = []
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
            pairs = [(a, b) for a, b in pairs if a["feasible"] and not a["travel_active"]]
            higher = sum(b["gamma"] > a["gamma"] for a, b in pairs)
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
    return out


def _no_friction_findings(c: _Context) -> list[Finding]:
    """8-9. non-linear without friction"""
    ps = c.ps
    w_sets = c.w_sets
    quick_why = c.quick_why
    lin = c.lin
    nf = c.nf
    out: list[Finding] = []
    if nf:
        nf_c = _by_case(nf)
        top = max(ps.study.speeds_kmh)
        keep = [k for k in nf_c if not (k[0] == ps.roads[-1] and k[1] == top)]
        parts, ok_all = [], True
        for w, ref in zip(w_sets, PAPER_REPORTED["no_friction_gamma"], strict=False):
            gs = [
                nf_c[k]["gamma"]
                for k in keep
                if k[2] == tuple(w) and nf_c[k]["feasible"] and not nf_c[k]["travel_active"]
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
                    100.0 * (lin_c[k]["gamma"] - nf_c[k]["gamma"]) / lin_c[k]["gamma"]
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
    return out


def _travel_sigma_findings(c: _Context) -> list[Finding]:
    """10. sigma_uz lower for the non-linear model"""
    ps = c.ps
    quick_why = c.quick_why
    out: list[Finding] = []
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
    return out


def _feasibility_findings(c: _Context) -> list[Finding]:
    """11-12. feasibility patterns"""
    ps = c.ps
    quick_why = c.quick_why
    out: list[Finding] = []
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


#: The finding rules, in the order the report lists them.
_RULES = (
    _linear_findings,
    _friction_findings,
    _weight_set_findings,
    _no_friction_findings,
    _travel_sigma_findings,
    _feasibility_findings,
)


#: What the report and the summaries say instead of the comparison on a custom case.
NOT_APPLICABLE = (
    "not made: this is a custom case, and the paper's findings are about the paper's "
    "car (the Isuzu D-Max front suspension, docs/model.md)"
)


def comparison(ps: PaperStudy) -> list[Finding]:
    """The paper's findings, point by point, with verdicts computed from the run.

    Computed once per study (the report, results.json and the summaries share it).
    Empty for a custom case (:func:`~quartercar.parameters.assumed.is_paper_case`
    false): the paper's findings are about the paper's car, so they are not
    compared with another one (:data:`NOT_APPLICABLE` says so).

    Parameters
    ----------
    ps : PaperStudy
        The study run.
    """
    if not ps.is_paper_case:
        return []
    cached = ps.__dict__.get("_findings")
    if cached is not None:
        return list(cached)
    c = _Context(
        ps=ps,
        w_sets=list(ps.study.weights),
        quick_why=(
            " This is a quick run: the non-linear statistics come from short roads "
            "and carry several per cent of statistical error."
            if ps.quick
            else ""
        ),
        lin=_entries(ps, "linear"),
        nl=_entries(ps, "nonlinear"),
        nf=_entries(ps, "nonlinear_no_friction"),
    )
    found = tuple(f for rule in _RULES for f in rule(c))
    ps.__dict__["_findings"] = found  # a frozen dataclass: memoised beside its fields
    return list(found)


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
