"""The core sub-commands: sweep, optimize, simulate, paper."""

from __future__ import annotations

import argparse
from typing import Any

from quartercar.cli.inputs import _executor, _load, _model, _study
from quartercar.cli.output import _emit, _header, _optimum_record, _optimum_rows, _table
from quartercar.errors import ParameterError
from quartercar.parameters.assumed import assumed_in_use


def cmd_sweep(args: argparse.Namespace) -> int:
    """``quartercar sweep``."""
    from quartercar.optimize.sweep import sweep

    params = _load(args)
    study = _study(args, params)
    with _executor(args) as executor:
        model = _model(args, params, executor)
        result = sweep(model, study=study)
    records = result.table()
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


def cmd_optimize(args: argparse.Namespace) -> int:
    """``quartercar optimize``."""
    from quartercar.optimize.optimum import optimize
    from quartercar.optimize.sweep import sweep

    params = _load(args)
    study = _study(args, params)
    with _executor(args) as executor:
        model = _model(args, params, executor)
        result = sweep(model, study=study)
        optima = optimize(model, result, study.weights, study.travel_limit)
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
    )
    _emit(args, data, text)
    return 0


def cmd_paper(args: argparse.Namespace) -> int:
    """``quartercar paper``: the paper's study (see :mod:`quartercar.paper`)."""
    from quartercar.cli.drivers import Progress
    from quartercar.paper.report import run, summary_json, summary_text

    params = _load(args)
    progress = Progress(enabled=False) if args.json else Progress()
    args.model = "nonlinear"  # the study simulates: --jobs applies
    with _executor(args) as executor:
        study, files = run(args.out, params, quick=args.quick, progress=progress, executor=executor)
    _emit(args, summary_json(study, files), summary_text(study, files))
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    """``quartercar simulate``: one time-domain run."""
    from quartercar.response.timedomain.run import simulate

    params = _load(args)
    if args.model == "linear" and args.friction is not None:
        raise ParameterError("--friction applies to the non-linear model only")
    if args.profile:
        if args.road or args.seed is not None:
            raise ParameterError("--profile replaces the random road: drop --road and --seed")
        from quartercar.road.profiles import RoadProfile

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
