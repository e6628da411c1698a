"""The ``quartercar`` command-line tool: a thin layer over the Python API.

Sub-commands: ``sweep``, ``optimize``, ``simulate``, ``paper``,
``sensitivity``. Speeds are in km/h, everything else in SI units. ``--json``
prints one JSON object on stdout.

Exit status: 0 on success, 2 for bad input or a reported failure (one line
on stderr naming the flag or key and what it expects), 1 for an internal
error (``--debug`` shows the traceback), 130 when interrupted.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import signal
import sys
from collections.abc import Iterator, Sequence
from dataclasses import replace
from typing import Any, NoReturn

from . import __version__
from .errors import ParameterError, QuartercarError
from .io import to_jsonable
from .parameters import ISO_CLASSES, Params, Study, assumed_in_use, paper_case

__all__ = ["main", "build_parser"]


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _positive_float(flag: str):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{flag} expects a positive number, got {text!r}"
            ) from None
        if not (math.isfinite(value) and value > 0):
            raise argparse.ArgumentTypeError(f"{flag} expects a positive number, got {text!r}")
        return value

    return parse


def _nonnegative_float(flag: str):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{flag} expects a non-negative number, got {text!r}"
            ) from None
        if not (math.isfinite(value) and value >= 0):
            raise argparse.ArgumentTypeError(f"{flag} expects a non-negative number, got {text!r}")
        return value

    return parse


def _weight(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--weights expects two numbers in [0, 1], got {text!r}"
        ) from None
    if not (0.0 <= value <= 1.0):
        raise argparse.ArgumentTypeError(f"--weights expects numbers in [0, 1], got {text!r}")
    return value


def _road_class(text: str) -> str:
    key = text.strip().upper()
    if key not in ISO_CLASSES:
        raise argparse.ArgumentTypeError(
            f"--road expects an ISO 8608 class {', '.join(ISO_CLASSES)}, got {text!r}"
        )
    return key


def _nonnegative_int(flag: str):
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{flag} expects a non-negative integer, got {text!r}"
            ) from None
        if value < 0:
            raise argparse.ArgumentTypeError(f"{flag} expects a non-negative integer, got {text!r}")
        return value

    return parse


def _simulation_flags(p: argparse.ArgumentParser, jobs: bool = True) -> None:
    g = p.add_argument_group("time-domain simulation (--model nonlinear)")
    g.add_argument(
        "--friction",
        type=_nonnegative_float("--friction"),
        metavar="N",
        help="dry friction F_T in N (0 switches it off; default: parameters)",
    )
    g.add_argument(
        "--length",
        type=_positive_float("--length"),
        metavar="M",
        help="road length in m (default 2000)",
    )
    g.add_argument(
        "--seed", type=_nonnegative_int("--seed"), metavar="S", help="seed of the road realisation"
    )
    g.add_argument(
        "--dt", type=_positive_float("--dt"), metavar="S", help="RK4 time step in s (default 0.002)"
    )
    if jobs:
        g.add_argument(
            "--jobs",
            type=_positive_int("--jobs"),
            metavar="N",
            help="parallel processes (default: the cores; 1 runs serially)",
        )


def _positive_int(flag: str):
    inner = _nonnegative_int(flag)

    def parse(text: str) -> int:
        value = inner(text)
        if value < 1:
            raise argparse.ArgumentTypeError(f"{flag} expects a positive integer, got {text!r}")
        return value

    return parse


def _one_weight_pair(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--weights",
        nargs=2,
        type=_weight,
        metavar=("WK", "WB"),
        default=None,
        help="comfort and safety weights (default 0.5 0.5)",
    )


def _study_output(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--out",
        metavar="DIR",
        help="also write the figure (.png, .pdf) and the table (.json) into DIR",
    )


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--params", metavar="FILE", help="TOML parameter file (default: paper case)")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--debug", action="store_true", help="show tracebacks of internal errors")


def _cases(p: argparse.ArgumentParser, model: bool = True) -> None:
    if model:
        p.add_argument("--model", choices=["linear", "nonlinear"], default="linear")
        p.add_argument(
            "--comfort",
            choices=["none", "iso2631"],
            default="none",
            help="sigma_a unweighted (default) or ISO 2631-1 W_k weighted",
        )
    p.add_argument(
        "--road",
        action="append",
        type=_road_class,
        metavar="CLASS",
        help="ISO 8608 road class A-H (repeatable; default: the study's roads)",
    )
    p.add_argument(
        "--speed",
        action="append",
        type=_positive_float("--speed"),
        metavar="KMH",
        help="vehicle speed in km/h (repeatable; default: the study's speeds)",
    )


def _gamma_grid(p: argparse.ArgumentParser) -> None:
    p.add_argument("--gamma-min", type=_positive_float("--gamma-min"), metavar="G")
    p.add_argument("--gamma-max", type=_positive_float("--gamma-max"), metavar="G")
    p.add_argument("--gamma-step", type=_positive_float("--gamma-step"), metavar="G")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``quartercar`` command."""
    parser = _Parser(
        prog="quartercar",
        description="Optimal passive-suspension damping with linear and non-linear "
        "quarter-car models (after Lozia & Zdanowicz 2016).",
    )
    parser.add_argument("--version", action="version", version=f"quartercar {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    sp = sub.add_parser("sweep", help="sigma_a, sigma_F, sigma_uz over the gamma grid")
    _cases(sp)
    _gamma_grid(sp)
    _simulation_flags(sp)
    _common(sp)

    op = sub.add_parser("optimize", help="optimum gamma by grid sweep and Ipopt NLP")
    _cases(op)
    _gamma_grid(op)
    _simulation_flags(op)
    op.add_argument(
        "--weights",
        nargs=2,
        type=_weight,
        action="append",
        metavar=("WK", "WB"),
        help="comfort and safety weights (repeatable; default: both paper sets)",
    )
    op.add_argument(
        "--travel-limit",
        type=_positive_float("--travel-limit"),
        metavar="M",
        help="suspension travel limit r_zg in m (default 0.12)",
    )
    _common(op)

    sm = sub.add_parser("simulate", help="one time-domain simulation")
    sm.add_argument("--model", choices=["nonlinear", "linear"], default="nonlinear")
    sm.add_argument(
        "--road",
        type=_road_class,
        metavar="CLASS",
        default=None,
        help="ISO 8608 road class A-H (default: the parameters' road)",
    )
    sm.add_argument(
        "--speed",
        type=_positive_float("--speed"),
        metavar="KMH",
        default=60.0,
        help="vehicle speed in km/h (default 60)",
    )
    sm.add_argument(
        "--gamma",
        type=_positive_float("--gamma"),
        metavar="G",
        default=0.3,
        help="relative damping c1/c1kr (default 0.3)",
    )
    sm.add_argument(
        "--profile", metavar="CSV", help="measured road profile: CSV of distance [m], height [m]"
    )
    _simulation_flags(sm, jobs=False)
    _common(sm)

    sn = sub.add_parser("sensitivity", help="derivatives of the optimum gamma* (AD + IFT)")
    _cases(sn)
    _gamma_grid(sn)
    _one_weight_pair(sn)
    sn.add_argument("--travel-limit", type=_positive_float("--travel-limit"), metavar="M")
    sn.add_argument("--plot", metavar="FILE", help="write a tornado plot of the elasticities")
    _simulation_flags(sn, jobs=False)
    _study_output(sn)
    _common(sn)

    fr = sub.add_parser("friction", help="optimum gamma against dry friction F_T")
    _cases(fr, model=False)
    _gamma_grid(fr)
    _one_weight_pair(fr)
    fr.add_argument(
        "--friction-max",
        type=_nonnegative_float("--friction-max"),
        default=300.0,
        metavar="N",
        help="largest F_T in N (default 300)",
    )
    fr.add_argument(
        "--friction-step",
        type=_positive_float("--friction-step"),
        default=50.0,
        metavar="N",
        help="F_T step in N (default 50)",
    )
    _simulation_flags(fr)
    _study_output(fr)
    _common(fr)

    pa = sub.add_parser("pareto", help="sigma_a vs sigma_F over gamma, optima of many weights")
    _cases(pa)
    _gamma_grid(pa)
    pa.add_argument(
        "--n-weights",
        type=_positive_int("--n-weights"),
        default=11,
        metavar="N",
        help="weight pairs w_k = 0..1, w_b = 1 - w_k (default 11)",
    )
    _simulation_flags(pa)
    _study_output(pa)
    _common(pa)

    ci = sub.add_parser(
        "confidence", help="optimum gamma over independent road realisations (non-linear)"
    )
    _cases(ci, model=False)
    _gamma_grid(ci)
    _one_weight_pair(ci)
    ci.add_argument(
        "--realisations",
        type=_positive_int("--realisations"),
        default=8,
        metavar="N",
        help="independent seeds per length (default 8)",
    )
    ci.add_argument(
        "--lengths",
        type=_positive_float("--lengths"),
        nargs="+",
        default=[250.0, 500.0, 1000.0, 2000.0],
        metavar="M",
        help="road lengths in m (default 250 500 1000 2000)",
    )
    _simulation_flags(ci)
    _study_output(ci)
    _common(ci)

    asy = sub.add_parser(
        "asymmetric", help="optimum gamma and rebound/compression ratio (non-linear)"
    )
    _cases(asy, model=False)
    _gamma_grid(asy)
    _one_weight_pair(asy)
    asy.add_argument(
        "--ratio-bounds",
        nargs=2,
        type=_positive_float("--ratio-bounds"),
        metavar=("LO", "HI"),
        default=(0.25, 4.0),
        help="range of r = kappa_r/kappa_c (default 0.25 4)",
    )
    asy.add_argument(
        "--n-ratio",
        type=_positive_int("--n-ratio"),
        default=9,
        metavar="N",
        help="grid points in r for the cross-check (default 9)",
    )
    asy.add_argument(
        "--normalisation",
        choices=["symmetric", "domain"],
        default="symmetric",
        help="Qz normalisation from the r = 1 sweep (default) or the 2-D grid",
    )
    _simulation_flags(asy, jobs=False)
    _study_output(asy)
    _common(asy)

    pp = sub.add_parser("paper", help="reproduce the paper's study: figures 2-5, tables, report")
    pp.add_argument(
        "--out", metavar="DIR", default="results", help="output folder (default ./results)"
    )
    pp.add_argument(
        "--quick", action="store_true", help="reduced study (shorter roads, fewer gamma values)"
    )
    pp.add_argument(
        "--jobs",
        type=_positive_int("--jobs"),
        metavar="N",
        help="parallel processes for the simulations (default: the cores; 1 runs serially)",
    )
    _common(pp)
    return parser


def _load(args: argparse.Namespace) -> Params:
    if args.params:
        from .config import load_params

        params = load_params(args.params)
    else:
        params = paper_case()
    road_changes = {
        k: getattr(args, k) for k in ("seed", "length") if getattr(args, k, None) is not None
    }
    if road_changes:
        params = replace(params, road=replace(params.road, **road_changes))
    return params


def _study(args: argparse.Namespace, params: Params) -> Study:
    study = params.study
    changes: dict[str, Any] = {}
    for flag, key in (
        ("gamma_min", "gamma_min"),
        ("gamma_max", "gamma_max"),
        ("gamma_step", "gamma_step"),
    ):
        value = getattr(args, flag, None)
        if value is not None:
            changes[key] = value
    if getattr(args, "road", None):
        changes["roads"] = tuple(dict.fromkeys(args.road))
    if getattr(args, "speed", None):
        changes["speeds_kmh"] = tuple(dict.fromkeys(args.speed))
    if getattr(args, "weights", None):
        changes["weights"] = tuple(tuple(w) for w in args.weights)
    if getattr(args, "travel_limit", None) is not None:
        changes["travel_limit"] = args.travel_limit
    try:
        return replace(study, **changes)
    except ParameterError as exc:
        msg = str(exc)
        for key in ("gamma_min", "gamma_max", "gamma_step", "weights", "speeds_kmh"):
            msg = msg.replace(f"study.{key}", "--" + key.replace("_", "-").replace("-kmh", ""))
        raise ParameterError(msg) from None


def _model_options(args: argparse.Namespace) -> dict[str, Any]:
    """The ``make_model`` options of ``args.model`` from the flags (checked)."""
    options: dict[str, Any] = {}
    comfort = getattr(args, "comfort", "none")
    if comfort != "none":
        options["weighting"] = comfort
    if args.model == "linear":
        for flag in ("friction", "dt", "length", "seed"):
            if getattr(args, flag, None) is not None:
                raise ParameterError(
                    f"--{flag} applies to the time-domain model only (use --model nonlinear)"
                )
        return options
    if getattr(args, "dt", None) is not None:
        options["dt"] = args.dt
    options["friction"] = getattr(args, "friction", None)
    return options


def _model(args: argparse.Namespace, params: Params, executor: Any = None) -> Any:
    from .optimize import make_model

    options = _model_options(args)
    if args.model != "linear":
        options["executor"] = executor
    return make_model(args.model, params, **options)


def _nonlinear_factory(args: argparse.Namespace, sweeps_friction: bool = False) -> Any:
    """``factory(params, **kw)`` of the non-linear model with the flags' options.

    For the studies that build one model per case (friction sweep, spread).
    """
    import functools

    from .optimize import make_model

    args.model = "nonlinear"
    options = _model_options(args)
    if sweeps_friction:
        if options.pop("friction") is not None:
            raise ParameterError(
                "--friction is swept by this command: use --friction-max and --friction-step"
            )
    return functools.partial(make_model, "nonlinear", **options)


@contextlib.contextmanager
def _executor(args: argparse.Namespace) -> Iterator[Any]:
    """A process pool for --jobs (None for the linear model or --jobs 1)."""
    from .parallel import default_executor

    if getattr(args, "model", "linear") == "linear":
        yield None
        return
    pool = default_executor(getattr(args, "jobs", None))
    if pool is None:
        yield None
        return
    try:
        yield pool
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    def fmt(v: Any) -> str:
        if isinstance(v, bool):
            return "yes" if v else "NO"
        if isinstance(v, float):
            return f"{v:.4g}" if abs(v) < 1e5 else f"{v:.4e}"
        return str(v)

    cells = [[fmt(v) for v in row] for row in rows]
    widths = [
        max(len(h), *(len(r[i]) for r in cells)) if cells else len(h) for i, h in enumerate(headers)
    ]
    lines = ["  ".join(h.rjust(w) for h, w in zip(headers, widths, strict=True))]
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)) for r in cells]
    return "\n".join(lines)


def _header(params: Params, result: Any) -> str:
    lines = [
        f"omega01 = {result.omega01:.4f} rad/s, f01 = {result.f01:.4f} Hz, "
        f"c1kr = {result.c1kr:.1f} N s/m"
    ]
    if result.friction is not None:
        road = params.road
        b1, b2, _ = params.nonlinear.tyre_coeffs(params.vehicle)
        lines.append(f"tyre b1 = {b1:.0f} N/m, b2 = {b2:.0f} N/m^2")
        lines.append(
            f"dry friction F_T = {result.friction:g} N; road realisations of {road.length:g} m, "
            f"seed {road.seed}"
        )
    assumed = assumed_in_use(params)
    if assumed:
        lines.append("assumed values in use (DESIGN.md section 5): " + ", ".join(assumed))
    return "\n".join(lines)


def _emit(args: argparse.Namespace, data: dict[str, Any], text: str) -> None:
    if args.json:
        sys.stdout.write(json.dumps(to_jsonable(data)) + "\n")
    else:
        sys.stdout.write(text + "\n")


def cmd_sweep(args: argparse.Namespace) -> int:
    """``quartercar sweep``."""
    from .optimize import sweep

    params = _load(args)
    study = _study(args, params)
    with _executor(args) as executor:
        model = _model(args, params, executor)
        result = sweep(model, params, study=study)
    records = result.records()
    r_zg = study.travel_limit
    data = {
        "model": result.model,
        "results": records,
        "omega01": result.omega01,
        "f01": result.f01,
        "c1kr": result.c1kr,
        "travel_limit": r_zg,
        "assumed": assumed_in_use(params),
        "units": {
            "sigma_a": "m/s^2",
            "sigma_F": "N",
            "sigma_uz": "m",
            "c1": "N s/m",
            "speed_kmh": "km/h",
            "omega01": "rad/s",
            "f01": "Hz",
            "c1kr": "N s/m",
        },
    }
    rows = [
        [
            r["road"],
            r["speed_kmh"],
            r["gamma"],
            r["c1"],
            r["sigma_a"],
            r["sigma_F"],
            r["sigma_uz"],
            6 * r["sigma_uz"] <= r_zg,
        ]
        for r in records
    ]
    text = f"{result.model} model sweep\n{_header(params, result)}\n" + _table(
        [
            "road",
            "V km/h",
            "gamma",
            "c1 N s/m",
            "sigma_a m/s2",
            "sigma_F N",
            "sigma_uz m",
            "6sigma_uz<=r_zg",
        ],
        rows,
    )
    _emit(args, data, text)
    return 0


def _optimum_rows(optima: Sequence[Any]) -> list[list[Any]]:
    return [
        [
            o.road,
            o.speed_kmh,
            f"{o.weights[0]:g}/{o.weights[1]:g}",
            round(o.gamma, 4),
            o.gamma_grid,
            o.c1,
            o.Qz,
            o.feasible,
            o.solver_status,
        ]
        for o in optima
    ]


def _optimum_record(o: Any) -> dict[str, Any]:
    rec = o.record()
    keys = [
        "road",
        "speed_kmh",
        "weights",
        "gamma",
        "gamma_grid",
        "c1",
        "Qz",
        "Qz_grid",
        "feasible",
        "sigma_a",
        "sigma_F",
        "sigma_uz",
        "travel_margin",
        "solver_status",
        "agrees_with_grid",
        "model",
        "friction",
    ]
    return {k: rec[k] for k in keys}


def cmd_optimize(args: argparse.Namespace) -> int:
    """``quartercar optimize``."""
    from .optimize import optimize, sweep

    params = _load(args)
    study = _study(args, params)
    with _executor(args) as executor:
        model = _model(args, params, executor)
        result = sweep(model, params, study=study)
        optima = optimize(model, result, study.weights, study.travel_limit, params)
    data = {
        "model": result.model,
        "results": [_optimum_record(o) for o in optima],
        "omega01": result.omega01,
        "c1kr": result.c1kr,
        "travel_limit": study.travel_limit,
        "assumed": assumed_in_use(params),
    }
    notes = []
    for o in optima:
        if not o.feasible:
            notes.append(
                f"road {o.road}, {o.speed_kmh:g} km/h: INFEASIBLE, no gamma in "
                f"[{study.gamma_min:g}, {study.gamma_max:g}] meets 6 sigma_uz <= "
                f"{study.travel_limit:g} m; closest gamma = {o.gamma:.3f} "
                f"(6 sigma_uz = {6 * o.sigma_uz:.4f} m)"
            )
        if not o.agrees_with_grid:
            notes.append(
                f"road {o.road}, {o.speed_kmh:g} km/h: NLP gamma {o.gamma:.4f} disagrees "
                f"with grid gamma {o.gamma_grid:.3f}"
            )
    text = (
        f"{result.model} model optimum (gamma: Ipopt NLP, gamma_grid: grid sweep)\n"
        f"{_header(params, result)}\n"
        + _table(
            [
                "road",
                "V km/h",
                "wk/wb",
                "gamma",
                "gamma_grid",
                "c1 N s/m",
                "Qz %",
                "feasible",
                "Ipopt",
            ],
            _optimum_rows(optima),
        )
        + ("\n" + "\n".join(notes) if notes else "")
    )
    _emit(args, data, text)
    return 0


def cmd_paper(args: argparse.Namespace) -> int:
    """``quartercar paper``: the paper's study (see :mod:`quartercar.paper`)."""
    from .paper import Progress, run, summary_json, summary_text

    params = _load(args)
    progress = Progress(enabled=False) if args.json else Progress()
    args.model = "nonlinear"  # the study simulates: --jobs applies
    with _executor(args) as executor:
        study, files = run(args.out, params, quick=args.quick, progress=progress, executor=executor)
    _emit(args, summary_json(study, files), summary_text(study, files))
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    """``quartercar simulate``: one time-domain run."""
    from .simulate import simulate

    params = _load(args)
    if args.model == "linear" and args.friction is not None:
        raise ParameterError("--friction applies to the non-linear model only")
    if args.profile:
        if args.road or args.seed is not None:
            raise ParameterError("--profile replaces the random road: drop --road and --seed")
        from .realisation import RoadProfile

        road: Any = RoadProfile.from_csv(args.profile)
        road_name = str(args.profile)
    else:
        road = params.road.with_class(args.road) if args.road else params.road
        road_name = road.name
    res = simulate(
        params,
        road,
        args.speed,
        args.gamma,
        model=args.model,
        friction=args.friction,
        dt=args.dt,
        length=None,
    )
    data = {
        "model": args.model,
        "road": road_name,
        "speed_kmh": args.speed,
        "gamma": args.gamma,
        **res.to_dict(),
        "assumed": assumed_in_use(params),
    }
    rows = [[k, v] for k, v in res.to_dict().items() if not isinstance(v, (list, dict))]
    text = (
        f"{args.model} model, road {road_name}, {args.speed:g} km/h, gamma = {args.gamma:g}\n"
        + _table(["quantity", "value"], rows)
    )
    _emit(args, data, text)
    return 0


def cmd_sensitivity(args: argparse.Namespace) -> int:
    """``quartercar sensitivity``: total derivatives of gamma* by AD and the IFT."""
    from .sensitivity import optimum_sensitivity, plot_tornado

    params = _load(args)
    study = _study(args, params)
    if len(study.roads) != 1 or len(study.speeds_kmh) != 1:
        raise ParameterError("sensitivity needs exactly one --road and one --speed")
    weights = tuple(args.weights) if args.weights else (0.5, 0.5)
    Study(weights=(weights,))
    model = _model(args, params)
    road = params.road.with_class(study.roads[0])
    sens = optimum_sensitivity(
        model, params, road, study.speeds_kmh[0], weights, study, study.travel_limit
    )
    from .plotting import new_figure

    fig, ax = new_figure(figsize=(6.5, 4.0))
    plot_tornado(sens, ax)
    if args.plot:
        from .io import atomic_save

        fig.tight_layout()
        fmt = args.plot.rsplit(".", 1)[-1].lower() if "." in args.plot else "png"
        atomic_save(args.plot, lambda fh: fig.savefig(fh, format=fmt, dpi=150))
    rec = sens.record()
    rec["model"] = model.name
    rec["assumed"] = assumed_in_use(params)
    rec["files"] = _write_study(args, "sensitivity", fig, rec)
    rows = [[k, sens.theta.get(k, 0.0), v, sens.elasticity[k]] for k, v in sens.d_gamma_d.items()]
    text = (
        f"{model.name} model, road {road.name}, {study.speeds_kmh[0]:g} km/h, "
        f"weights {weights[0]:g}/{weights[1]:g}\n"
        f"gamma* = {sens.gamma:.4f}, c1* = {sens.c1:.1f} N s/m ({sens.condition})\n"
        + _table(["parameter", "value", "d gamma*/d", "elasticity"], rows)
    )
    _emit(args, rec, text)
    return 0


def _single_case(study: Study, what: str) -> tuple[str, float]:
    if len(study.roads) != 1 or len(study.speeds_kmh) != 1:
        raise ParameterError(f"{what} needs exactly one --road and one --speed")
    return study.roads[0], study.speeds_kmh[0]


def _write_study(args: argparse.Namespace, stem: str, fig: Any, data: dict[str, Any]) -> list:
    """Figure and JSON table of a design study into ``--out`` (all or nothing)."""
    if not getattr(args, "out", None):
        return []
    from .io import write_files
    from .plotting import figure_bytes

    fig.tight_layout()
    files = {
        f"{stem}.png": figure_bytes(fig, "png"),
        f"{stem}.pdf": figure_bytes(fig, "pdf"),
        f"{stem}.json": (json.dumps(to_jsonable(data), indent=2) + "\n").encode(),
    }
    return [str(p) for p in write_files(args.out, files)]


def cmd_friction(args: argparse.Namespace) -> int:
    """``quartercar friction``: gamma* against F_T (non-linear model)."""

    import numpy as np

    from .design import friction_sweep, plot_friction_sweep
    from .plotting import new_figure

    params = _load(args)
    study = _study(args, params)
    weights = tuple(args.weights) if args.weights else (0.5, 0.5)
    frictions = np.arange(0.0, args.friction_max + 1e-9, args.friction_step)
    factory = _nonlinear_factory(args, sweeps_friction=True)
    with _executor(args) as executor:
        fs = friction_sweep(
            factory,
            params,
            frictions,
            weights,
            study=study,
            executor=executor,
        )
    fig, axes = new_figure(
        figsize=(4.2 * len(fs.roads), 3.8), ncols=len(fs.roads), sharey=True, squeeze=False
    )
    plot_friction_sweep(fs, axes[0])
    data = {
        **fs.record(),
        "assumed": assumed_in_use(params),
        "units": {"friction": "N", "gamma": "-", "speeds_kmh": "km/h", "c1kr": "N s/m"},
    }
    data["files"] = _write_study(args, "friction_sweep", fig, data)
    rows = []
    for i, f in enumerate(fs.friction):
        for r, road in enumerate(fs.roads):
            rows.append(
                [f, road]
                + [
                    round(float(fs.gamma[i, r, v]), 4)
                    if fs.feasible[i, r, v]
                    else f"{fs.gamma[i, r, v]:.3f} (infeasible)"
                    for v in range(len(fs.speeds_kmh))
                ]
            )
    text = (
        f"optimum gamma* (Ipopt) against dry friction F_T, weights {weights[0]:g}/{weights[1]:g}, "
        f"roads of {params.road.length:g} m\n"
        + _table(["F_T N", "road", *[f"{v:g} km/h" for v in fs.speeds_kmh]], rows)
    )
    _emit(args, data, text)
    return 0


def cmd_pareto(args: argparse.Namespace) -> int:
    """``quartercar pareto``: the comfort-safety trade-off at one road and speed."""
    from .design import pareto_front, plot_pareto
    from .plotting import new_figure

    params = _load(args)
    study = _study(args, params)
    road_name, speed = _single_case(study, "pareto")
    with _executor(args) as executor:
        model = _model(args, params, executor)
        front = pareto_front(
            model, params, params.road.with_class(road_name), speed, args.n_weights, study
        )
    fig, ax = new_figure(figsize=(6.5, 4.5))
    plot_pareto([front], ax)
    data = {
        **front.record(),
        "assumed": assumed_in_use(params),
        "units": {"sigma_a": "m/s^2", "sigma_F": "N", "gamma": "-", "speed_kmh": "km/h"},
    }
    data["files"] = _write_study(args, "pareto", fig, data)
    rows = [
        [f"{o.weights[0]:g}/{o.weights[1]:g}", round(o.gamma, 4), o.sigma_a, o.sigma_F, o.feasible]
        for o in front.optima
    ]
    text = (
        f"{model.name} model, road {road_name}, {speed:g} km/h: optima along the Pareto front\n"
        + _table(["wk/wb", "gamma", "sigma_a m/s2", "sigma_F N", "feasible"], rows)
    )
    _emit(args, data, text)
    return 0


def cmd_confidence(args: argparse.Namespace) -> int:
    """``quartercar confidence``: gamma* over independent realisations (non-linear)."""

    from .design import optimum_spread, plot_spread
    from .plotting import new_figure

    params = _load(args)
    study = _study(args, params)
    road_name, speed = _single_case(study, "confidence")
    weights = tuple(args.weights) if args.weights else (0.5, 0.5)
    factory = _nonlinear_factory(args)
    road = params.road.with_class(road_name)
    with _executor(args) as executor:
        spread = optimum_spread(
            factory,
            params,
            road,
            speed,
            args.lengths,
            args.realisations,
            weights,
            study,
            executor,
            first_seed=params.road.seed,
        )
    fig, ax = new_figure(figsize=(6.5, 4.2))
    plot_spread(spread, ax)
    data = {
        **spread.record(),
        "assumed": assumed_in_use(params),
        "units": {"lengths": "m", "gamma": "-", "speed_kmh": "km/h"},
    }
    data["files"] = _write_study(args, "confidence", fig, data)
    rows = [
        [length, round(float(m), 4), float(sd), f"{lo:.3f}..{hi:.3f}", f"{a:.3f}..{b:.3f}"]
        for length, m, sd, (lo, hi), (a, b) in zip(
            spread.lengths, spread.mean, spread.std, spread.ci_mean, spread.interval, strict=True
        )
    ]
    text = (
        f"non-linear model, road {road_name}, {speed:g} km/h, {args.realisations} realisations "
        f"per length\n"
        + _table(["length m", "mean gamma*", "std", "95% CI of mean", "95% one road"], rows)
    )
    _emit(args, data, text)
    return 0


def cmd_asymmetric(args: argparse.Namespace) -> int:
    """``quartercar asymmetric``: two-variable NLP over gamma and r (non-linear)."""
    from .asymmetric import optimize_asymmetric, plot_asymmetric
    from .plotting import new_figure

    params = _load(args)
    study = _study(args, params)
    road_name, speed = _single_case(study, "asymmetric")
    weights = tuple(args.weights) if args.weights else (0.5, 0.5)
    lo, hi = args.ratio_bounds
    if not lo < hi:
        raise ParameterError(f"--ratio-bounds expects LO < HI, got {lo:g} {hi:g}")
    opt, grid = optimize_asymmetric(
        params,
        params.road.with_class(road_name),
        speed,
        weights,
        (lo, hi),
        args.n_ratio,
        study=study,
        travel_limit=study.travel_limit,
        normalisation_mode=args.normalisation,
        friction=args.friction,
        dt=args.dt,
    )
    fig, ax = new_figure(figsize=(6.5, 4.5))
    plot_asymmetric(grid, opt, ax)
    data = {
        **opt.record(),
        "assumed": assumed_in_use(params),
        "units": {
            "gamma": "-",
            "ratio": "-",
            "c1": "N s/m",
            "Qz": "%",
            "speed_kmh": "km/h",
            "friction": "N",
        },
    }
    data["files"] = _write_study(args, "asymmetric", fig, data)
    rows = [
        [
            "asymmetric (NLP)",
            round(opt.gamma, 4),
            round(opt.ratio, 4),
            opt.c1_compression,
            opt.c1_rebound,
            opt.Qz,
        ],
        ["asymmetric (grid)", opt.gamma_grid, opt.ratio_grid, "", "", opt.Qz_grid],
        ["symmetric (NLP)", round(opt.gamma_symmetric, 4), 1.0, "", "", opt.Qz_symmetric],
    ]
    text = (
        f"non-linear model, road {road_name}, {speed:g} km/h, weights "
        f"{weights[0]:g}/{weights[1]:g}, F_T = {opt.friction:g} N "
        f"({'feasible' if opt.feasible else 'INFEASIBLE'}; {opt.solver_status})\n"
        + _table(["damper", "gamma", "r = kr/kc", "c1 comp N s/m", "c1 reb N s/m", "Qz %"], rows)
    )
    _emit(args, data, text)
    return 0


_COMMANDS = {
    "sweep": cmd_sweep,
    "optimize": cmd_optimize,
    "simulate": cmd_simulate,
    "sensitivity": cmd_sensitivity,
    "friction": cmd_friction,
    "pareto": cmd_pareto,
    "confidence": cmd_confidence,
    "asymmetric": cmd_asymmetric,
    "paper": cmd_paper,
}


class Terminated(KeyboardInterrupt):
    """Raised in the main thread when the process receives SIGTERM."""


def _on_sigterm(signum: int, frame: Any) -> None:
    raise Terminated()


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``quartercar`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    previous = signal.getsignal(signal.SIGTERM)
    try:
        signal.signal(signal.SIGTERM, _on_sigterm)
    except ValueError:  # not the main thread: leave signals alone
        previous = None
    try:
        return _COMMANDS[args.command](args)
    except QuartercarError as exc:
        sys.stderr.write(f"quartercar: error: {exc}\n")
        return 2
    except Terminated:
        sys.stderr.write("quartercar: terminated; no partial output was written\n")
        return 143
    except KeyboardInterrupt:
        sys.stderr.write("quartercar: interrupted; no partial output was written\n")
        return 130
    except Exception as exc:  # an internal error: short message unless --debug
        if getattr(args, "debug", False):
            raise
        sys.stderr.write(
            f"quartercar: internal error: {type(exc).__name__}: {exc} "
            "(run again with --debug for the traceback)\n"
        )
        return 1
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
