"""The sub-commands of the studies beyond the paper: sensitivity, friction,
pareto, confidence, asymmetric.
"""

from __future__ import annotations

import argparse

from quartercar.cli.inputs import (
    _executor,
    _load,
    _model,
    _nonlinear_factory,
    _profile,
    _settings,
    _single_case,
    _study,
    _weight_pair,
)
from quartercar.cli.output import _emit, _files_line, _table, _write_study
from quartercar.errors import ParameterError
from quartercar.io import Progress, reporting
from quartercar.parameters.assumed import assumed_in_use


def _progress(args: argparse.Namespace) -> Progress:
    """The progress line on stderr: on a terminal, unless ``--quiet``."""
    return Progress(enabled=False if args.quiet else None)


def _random_road_only(args: argparse.Namespace, why: str) -> None:
    """Refuse ``--profile`` where a command needs a random road, saying why."""
    if getattr(args, "profile", None):
        raise ParameterError(f"--profile: {args.command} needs a random road: {why}")


def cmd_sensitivity(args: argparse.Namespace) -> int:
    """``quartercar sensitivity``: total derivatives of gamma* by AD and the IFT."""
    _random_road_only(
        args,
        "its derivatives with respect to sd0, contact_length and speed are taken "
        "through the road's spectrum (use optimize --profile for the optimum itself)",
    )
    from quartercar.optimize.sensitivity import optimum_sensitivity
    from quartercar.plotting.design import plot_tornado

    params = _load(args)
    study = _study(args, params)
    if len(study.roads) != 1 or len(study.speeds_kmh) != 1:
        raise ParameterError("sensitivity needs exactly one --road and one --speed")
    weights = _weight_pair(args, study)
    model = _model(args, params)
    road = study.roads[0]
    sens = optimum_sensitivity(model, road, study.speeds_kmh[0], weights, study.travel_limit)
    from quartercar.plotting.base import new_figure

    fig, ax = new_figure(figsize=(6.5, 4.0))
    plot_tornado(sens, ax)
    if args.plot:
        from quartercar.io import atomic_save

        fig.tight_layout()
        fmt = args.plot.rsplit(".", 1)[-1].lower() if "." in args.plot else "png"
        atomic_save(args.plot, lambda fh: fig.savefig(fh, format=fmt, dpi=150))
    rec = sens.to_dict()
    rec["model"] = model.name
    rec["assumed"] = assumed_in_use(params)
    table = [
        {"parameter": k, "theta": sens.theta.get(k, 0.0), "d_gamma_d": v,
         "elasticity": sens.elasticity[k]}
        for k, v in sens.d_gamma_d.items()
    ]  # fmt: skip
    rec["files"] = _write_study(args, "sensitivity", fig, rec, table)
    rows = [[k, sens.theta.get(k, 0.0), v, sens.elasticity[k]] for k, v in sens.d_gamma_d.items()]
    text = (
        f"{model.name} model, road {road.name}, {study.speeds_kmh[0]:g} km/h, "
        f"weights {weights[0]:g}/{weights[1]:g}\n"
        f"gamma* = {sens.gamma:.4f}, c1* = {sens.c1:.1f} N s/m ({sens.condition})\n"
        + _table(["parameter", "value", "d gamma*/d", "elasticity"], rows)
    )
    _emit(args, rec, text + _files_line(rec["files"]))
    return 0


def cmd_friction(args: argparse.Namespace) -> int:
    """``quartercar friction``: gamma* against F_T (non-linear model)."""

    import numpy as np

    from quartercar.design.friction import friction_sweep
    from quartercar.plotting.base import new_figure
    from quartercar.plotting.design import plot_friction_sweep

    params = _load(args)
    study = _study(args, params)
    weights = _weight_pair(args, study)
    frictions = np.arange(0.0, args.friction_max + 1e-9, args.friction_step)
    factory = _nonlinear_factory(args, sweeps_friction=True)
    profile = _profile(args)
    with _executor(args) as executor, reporting(_progress(args), "friction sweep"):
        fs = friction_sweep(
            factory,
            params,
            frictions,
            weights,
            roads=None if profile is None else [profile],
            executor=executor,
        )
    fig, axes = new_figure(
        figsize=(4.2 * len(fs.roads), 3.8), ncols=len(fs.roads), sharey=True, squeeze=False
    )
    plot_friction_sweep(fs, axes[0], domain=(study.gamma_min, study.gamma_max))
    data = {
        **fs.to_dict(),
        "assumed": assumed_in_use(params),
        "units": {"friction": "N", "gamma": "-", "speeds_kmh": "km/h", "c1kr": "N s/m"},
    }
    table = [
        {"friction": float(f), "road": road, "speed_kmh": float(v),
         "gamma": float(fs.gamma[i, r, k]), "gamma_grid": float(fs.gamma_grid[i, r, k]),
         "feasible": bool(fs.feasible[i, r, k])}
        for i, f in enumerate(fs.friction)
        for r, road in enumerate(fs.roads)
        for k, v in enumerate(fs.speeds_kmh)
    ]  # fmt: skip
    data["files"] = _write_study(args, "friction_sweep", fig, data, table)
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
        f"roads of {study.roads[0].length:g} m\n"
        + _table(["F_T N", "road", *[f"{v:g} km/h" for v in fs.speeds_kmh]], rows)
    )
    _emit(args, data, text + _files_line(data["files"]))
    return 0


def cmd_pareto(args: argparse.Namespace) -> int:
    """``quartercar pareto``: the comfort-safety trade-off at one road and speed."""
    from quartercar.design.pareto import pareto_front
    from quartercar.plotting.base import new_figure
    from quartercar.plotting.design import plot_pareto

    params = _load(args)
    study = _study(args, params)
    road, speed = _single_case(study, "pareto")
    road_name = road.name
    with _executor(args) as executor:
        model = _model(args, params, executor)
        front = pareto_front(model, road, speed, args.n_weights)
    fig, ax = new_figure(figsize=(6.5, 4.5))
    plot_pareto([front], ax)
    data = {
        **front.to_dict(),
        "assumed": assumed_in_use(params),
        "units": {"sigma_a": "m/s^2", "sigma_F": "N", "gamma": "-", "speed_kmh": "km/h"},
    }
    data["files"] = _write_study(args, "pareto", fig, data, [o.to_dict() for o in front.optima])
    rows = [
        [f"{o.weights[0]:g}/{o.weights[1]:g}", round(o.gamma, 4), o.sigma_a, o.sigma_F, o.feasible]
        for o in front.optima
    ]
    text = (
        f"{model.name} model, road {road_name}, {speed:g} km/h: optima along the Pareto front\n"
        + _table(["wk/wb", "gamma", "sigma_a m/s2", "sigma_F N", "feasible"], rows)
    )
    _emit(args, data, text + _files_line(data["files"]))
    return 0


def cmd_confidence(args: argparse.Namespace) -> int:
    """``quartercar confidence``: gamma* over independent realisations (non-linear)."""
    _random_road_only(
        args,
        "it compares independent realisations of a road class, and a measured profile "
        "is one realisation",
    )

    from quartercar.design.spread import optimum_spread
    from quartercar.plotting.base import new_figure
    from quartercar.plotting.design import plot_spread

    if args.length is not None:
        raise ParameterError(
            "confidence takes its road lengths from --lengths (several), not --length"
        )
    params = _load(args)
    study = _study(args, params)
    road, speed = _single_case(study, "confidence")
    road_name = road.name
    weights = _weight_pair(args, study)
    factory = _nonlinear_factory(args)
    with _executor(args) as executor, reporting(_progress(args), "realisations"):
        spread = optimum_spread(
            factory,
            params,
            road,
            speed,
            args.lengths,
            args.realisations,
            weights,
            executor,
            first_seed=road.seed,
        )
    fig, ax = new_figure(figsize=(6.5, 4.2))
    plot_spread(spread, ax, domain=(study.gamma_min, study.gamma_max))
    data = {
        **spread.to_dict(),
        "assumed": assumed_in_use(params),
        "units": {"lengths": "m", "gamma": "-", "speed_kmh": "km/h"},
    }
    table = [
        {"lengths": float(length), "mean": float(m), "std": float(sd),
         "ci_mean": [float(lo), float(hi)], "interval": [float(a), float(b)]}
        for length, m, sd, (lo, hi), (a, b) in zip(
            spread.lengths, spread.mean, spread.std, spread.ci_mean, spread.interval, strict=True
        )
    ]  # fmt: skip
    data["files"] = _write_study(args, "confidence", fig, data, table)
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
    _emit(args, data, text + _files_line(data["files"]))
    return 0


def cmd_asymmetric(args: argparse.Namespace) -> int:
    """``quartercar asymmetric``: two-variable NLP over gamma and r (non-linear)."""
    from quartercar.design.asymmetric import optimize_asymmetric
    from quartercar.plotting.base import new_figure
    from quartercar.plotting.design import plot_asymmetric

    params = _load(args)
    study = _study(args, params)
    road, speed = _single_case(study, "asymmetric")
    road_name = road.name
    weights = _weight_pair(args, study)
    lo, hi = args.ratio_bounds
    if not lo < hi:
        raise ParameterError(f"--ratio-bounds expects LO < HI, got {lo:g} {hi:g}")
    with reporting(_progress(args), "asymmetric grid"):
        opt, grid = optimize_asymmetric(
            params,
            road,
            speed,
            weights,
            (lo, hi),
            args.n_ratio,
            travel_limit=study.travel_limit,
            normalisation_mode=args.normalisation,
            settings=_settings(args),
        )
    fig, ax = new_figure(figsize=(6.5, 4.5))
    plot_asymmetric(grid, opt, ax)
    data = {
        **opt.to_dict(),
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
    data["files"] = _write_study(args, "asymmetric", fig, data, [opt.to_dict()])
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
    _emit(args, data, text + _files_line(data["files"]))
    return 0
