"""The core sub-commands: sweep, optimize, simulate, paper."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from quartercar.cli.inputs import _executor, _load, _model, _profile, _settings, _study
from quartercar.cli.output import (
    _emit,
    _files_line,
    _header,
    _optimum_record,
    _optimum_rows,
    _table,
    _write_study,
)
from quartercar.errors import ParameterError
from quartercar.parameters.assumed import assumed_in_use
from quartercar.parameters.core import Params
from quartercar.plotting.sweep import plot_sweep_qz
from quartercar.units import units_of


def cmd_sweep(args: argparse.Namespace) -> int:
    """``quartercar sweep``."""
    from quartercar.optimize.sweep import sweep

    params = _load(args)
    study = _study(args, params)
    profile = _profile(args)
    with _executor(args) as executor:
        model = _model(args, params, executor, profile)
        result = sweep(model, roads=None if profile is None else [profile])
    r_zg = study.travel_limit
    records = result.table(study.weights, r_zg)
    data = {
        "model": result.model,
        "results": records,
        "weights": [list(w) for w in study.weights],
        "omega01": result.omega01,
        "f01": result.f01,
        "c1kr": result.c1kr,
        "travel_limit": r_zg,
        "assumed": assumed_in_use(params),
        "units": units_of([*records[0], "omega01", "f01", "c1kr", "travel_limit"]),
    }
    data["files"] = _write_study(args, "sweep", lambda: plot_sweep_qz(result, study), data, records)
    rows = [
        [
            r["road"],
            r["speed_kmh"],
            r["gamma"],
            r["c1"],
            r["sigma_a"],
            r["sigma_F"],
            r["sigma_uz"],
            *(r[f"Qz_{n}"] for n in range(1, len(study.weights) + 1)),
            r["travel_ok"],
        ]
        for r in records
    ]
    text = (
        f"{result.model} model sweep\n{_header(params, result)}\n"
        + _table(
            [
                "road",
                "V km/h",
                "gamma",
                "c1 N s/m",
                "sigma_a m/s2",
                "sigma_F N",
                "sigma_uz m",
                *(f"Qz {w[0]:g}/{w[1]:g} %" for w in study.weights),
                "6sigma_uz<=r_zg",
            ],
            rows,
        )
        + _files_line(data["files"])
    )
    _emit(args, data, text)
    return 0


def cmd_optimize(args: argparse.Namespace) -> int:
    """``quartercar optimize``."""
    from quartercar.optimize.optimum import optimize
    from quartercar.optimize.sweep import sweep

    params = _load(args)
    study = _study(args, params)
    profile = _profile(args)
    with _executor(args) as executor:
        model = _model(args, params, executor, profile)
        result = sweep(model, roads=None if profile is None else [profile])
        optima = optimize(model, result, study.weights, study.travel_limit)
    records = [_optimum_record(o) for o in optima]
    data = {
        "model": result.model,
        "results": records,
        "omega01": result.omega01,
        "c1kr": result.c1kr,
        "travel_limit": study.travel_limit,
        "assumed": assumed_in_use(params),
        "units": units_of([*records[0], "omega01", "c1kr", "travel_limit"]),
    }
    data["files"] = _write_study(
        args, "optimize", lambda: plot_sweep_qz(result, study, optima), data, records
    )
    notes = []
    for o in optima:
        if not o.feasible:
            notes.append(
                f"road {o.road}, {o.speed_kmh:g} km/h: INFEASIBLE, no gamma in "
                f"[{study.gamma_min:g}, {study.gamma_max:g}] meets 6 sigma_uz <= "
                f"{study.travel_limit:g} m; closest gamma = {o.gamma:.3f} "
                f"(6 sigma_uz = {6 * o.sigma_uz:.4f} m)"
            )
        elif o.on_bound:
            notes.append(
                f"road {o.road}, {o.speed_kmh:g} km/h, weights {o.weights[0]:g}/{o.weights[1]:g}: "
                f"the optimum gamma = {o.gamma:.4f} lies ON THE BOUND of the domain "
                f"[{study.gamma_min:g}, {study.gamma_max:g}]; the true optimum may lie beyond "
                "(widen --gamma-min/--gamma-max)"
            )
        if not o.agrees_with_grid:
            notes.append(
                f"road {o.road}, {o.speed_kmh:g} km/h: NLP gamma {o.gamma:.4f} disagrees "
                f"with grid gamma {o.gamma_grid:.3f}"
            )
    text = (
        f"{result.model} model optimum (gamma: Ipopt NLP, gamma_grid: grid sweep)\n"
        f"{_header(params, result)}\n"
        f"Qz: WP shifts over the speeds studied together "
        f"({', '.join(f'{v:g}' for v in study.speeds_kmh)} km/h; see --help)\n"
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
        + _files_line(data["files"])
    )
    _emit(args, data, text)
    return 0


def cmd_paper(args: argparse.Namespace) -> int:
    """``quartercar paper``: the paper's study (see :mod:`quartercar.paper`)."""
    from quartercar.cli.drivers import Progress
    from quartercar.paper.report import run, summary_json, summary_text

    params = _load(args)
    progress = Progress(enabled=False if args.quiet else None)  # on a terminal only
    args.model = "nonlinear"  # the study simulates: --jobs applies
    with _executor(args) as executor:
        study, files = run(args.out, params, quick=args.quick, progress=progress, executor=executor)
    _emit(args, summary_json(study, files), summary_text(study, files))
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    """``quartercar simulate``: one time-domain run, its shock metrics and its trace."""
    from quartercar.response.timedomain.run import simulate

    params = _components(args, _load(args))
    if args.model == "linear" and args.friction is not None:
        raise ParameterError("--friction applies to the non-linear model only")
    settings = _settings(args)
    if args.decimate is not None and not args.out:
        raise ParameterError("--decimate thins the trace that --out writes: add --out DIR")
    gamma = _simulate_gamma(args, params)
    road: Any = _profile(args)
    if road is not None:
        road_name = str(args.profile)
    else:
        road = params.study.roads[0]
        road_name = road.name
    res = simulate(
        params,
        road,
        args.speed,
        gamma,
        model=args.model,
        settings=settings,
        trace=bool(args.out),
        decimate=args.decimate,
    )
    nl = params.nonlinear
    tables = args.model != "linear"
    data = {
        "model": args.model,
        "road": road_name,
        "speed_kmh": args.speed,
        "gamma": gamma,
        "comfort": args.comfort,
        "damper_table": nl.damper_table.source if tables and nl.damper_table else None,
        "damper_scale": nl.damper_scale if tables and nl.damper_table else None,
        "spring_table": nl.spring_table.source if tables and nl.spring_table else None,
        **res.to_dict(),
        "assumed": assumed_in_use(params),
    }
    data["files"] = _simulate_files(args, res, data)
    rows = [[k, v] for k, v in res.to_dict().items() if not isinstance(v, (list, dict))]
    damper = f"damper table x {nl.damper_scale:g}" if gamma is None else f"gamma = {gamma:g}"
    text = (
        f"{args.model} model, road {road_name}, {args.speed:g} km/h, {damper}\n"
        + _table(["quantity", "value"], rows)
        + "".join(f"\nnote: {n}" for n in res.notes)
        + "".join(f"\nwrote {f}" for f in data["files"])
    )
    _emit(args, data, text)
    return 0


def _components(args: argparse.Namespace, params: Params) -> Params:
    """``params`` with the measured tables and damper scale of the flags."""
    changes: dict[str, Any] = {}
    flags = (("damper_table", "damper"), ("spring_table", "spring"))
    for key, kind in flags:
        if getattr(args, key, None):
            from quartercar.parameters.tables import read_table

            changes[key] = read_table(getattr(args, key), kind)
    if getattr(args, "damper_scale", None) is not None:
        changes["damper_scale"] = args.damper_scale
    keys = ("damper_table", "spring_table", "damper_scale")
    given = [f"--{k.replace('_', '-')}" for k in keys if getattr(args, k, None) is not None]
    if args.model == "linear" and given:
        raise ParameterError(f"{given[0]} applies to the non-linear model only")
    if not changes:
        return params
    params = params.updated({f"nonlinear.{k}": v for k, v in changes.items()})
    if params.nonlinear.damper_table is None and "damper_scale" in changes:
        raise ParameterError("--damper-scale scales a damper table: add --damper-table FILE")
    return params


def _simulate_gamma(args: argparse.Namespace, params: Params) -> float | None:
    """gamma of the run: --gamma (default 0.3), or None with a damper table."""
    if args.model != "linear" and params.nonlinear.damper_table is not None:
        if args.gamma is not None:
            where = "--damper-table" if args.damper_table else "nonlinear.damper_table"
            raise ParameterError(
                f"--gamma does not apply with {where} (the table replaces the viscous "
                "damper); scale it with --damper-scale instead"
            )
        return None
    return 0.3 if args.gamma is None else args.gamma


def _simulate_files(args: argparse.Namespace, res: Any, data: dict[str, Any]) -> list[str]:
    """trace.csv, simulate.json and trace.png into --out (all or nothing)."""
    if not args.out:
        return []
    import json

    from quartercar.io import to_jsonable, write_files
    from quartercar.plotting.base import figure_bytes
    from quartercar.response.timedomain.trace import trace_csv

    names = ("trace.csv", "simulate.json", "trace.png")
    record = {**data, "files": [str(Path(args.out) / n) for n in names]}
    files = {
        names[0]: trace_csv(res.trace),
        names[1]: (json.dumps(to_jsonable(record), indent=2) + "\n").encode(),
        names[2]: figure_bytes(res.trace.plot(), "png"),
    }
    return [str(p) for p in write_files(args.out, files)]
