"""From flags to API objects: parameters, study grid, models, executors."""

from __future__ import annotations

import argparse
import contextlib
import warnings
from collections.abc import Iterator
from dataclasses import replace
from typing import Any

from quartercar.errors import ParameterError, QuartercarWarning
from quartercar.parameters.assumed import paper_case
from quartercar.parameters.core import ISO_CLASSES, Params, Study


def _load(args: argparse.Namespace) -> Params:
    if args.params:
        from quartercar.parameters.loader import load_params

        params = load_params(args.params)
    else:
        params = paper_case()
    road_changes = {
        k: getattr(args, k) for k in ("seed", "length") if getattr(args, k, None) is not None
    }
    if road_changes:
        try:
            params = replace(params, road=replace(params.road, **road_changes))
        except ParameterError as exc:
            msg = str(exc).replace("road.length", "--length").replace("road.seed", "--seed")
            raise ParameterError(msg) from None
    args.loaded_params = params  # for the provenance of the output (cli.output._emit)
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
        if args.params and set(changes["roads"]) != set(study.roads) != set(Study().roads):
            warnings.warn(
                f"--road {' '.join(changes['roads'])} overrides the roads of "
                f"{args.params} ({', '.join(study.roads)})",
                QuartercarWarning,
                stacklevel=2,
            )
    elif params.road.name not in ISO_CLASSES:
        warnings.warn(
            f"the custom road (road.sd0 = {params.road.sd0:g} m^3/rad) is used by simulate "
            f"only; this study runs the ISO classes {', '.join(study.roads)} of study.roads",
            QuartercarWarning,
            stacklevel=2,
        )
    if getattr(args, "speed", None):
        changes["speeds_kmh"] = tuple(dict.fromkeys(args.speed))
    weights = getattr(args, "weights", None)
    if weights:
        # --weights WK WB once (one pair) or repeated (a list of pairs)
        pairs = [weights] if not isinstance(weights[0], (list, tuple)) else weights
        changes["weights"] = tuple(tuple(w) for w in pairs)
    if getattr(args, "travel_limit", None) is not None:
        changes["travel_limit"] = args.travel_limit
    try:
        return replace(study, **changes)
    except ParameterError as exc:
        msg = str(exc)
        for key, flag in (
            ("gamma_min", "--gamma-min"),
            ("gamma_max", "--gamma-max"),
            ("gamma_step", "--gamma-step"),
            ("weights", "--weights"),
            ("speeds_kmh", "--speed"),
            ("roads", "--road"),
            ("travel_limit", "--travel-limit"),
        ):
            msg = msg.replace(f"study.{key}", flag)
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


def _profile(args: argparse.Namespace) -> Any:
    """The measured road of ``--profile`` (None without the flag)."""
    path = getattr(args, "profile", None)
    if not path:
        return None
    for flag in ("road", "seed", "length"):
        if getattr(args, flag, None):
            raise ParameterError(
                f"--profile replaces the random road: drop --{flag} (the profile sets the road "
                "and its length)"
            )
    from quartercar.road.profiles import RoadProfile

    return RoadProfile.from_file(path, getattr(args, "height_unit", "m"))


def _model(
    args: argparse.Namespace, params: Params, executor: Any = None, profile: Any = None
) -> Any:
    """The model of ``--model`` with the flags' options; on a measured ``profile``
    the linear model is simulated (its spectrum is not known)."""
    from quartercar.response.factory import make_model

    if profile is not None and args.model == "linear":
        from quartercar.response.timedomain.model import SimulatedModel

        comfort = getattr(args, "comfort", "none")
        model = SimulatedModel(
            params, "linear", executor=executor, dt=getattr(args, "dt", None), weighting=comfort
        )
    else:
        options = _model_options(args)
        if args.model != "linear":
            options["executor"] = executor
        model = make_model(args.model, params, **options)
    args.model_options = _options_record(model)
    return model


def _options_record(model: Any) -> dict[str, Any]:
    """The options a model runs with, as the outputs record them."""
    record: dict[str, Any] = {"model": model.name, "time_domain": model.time_domain}
    options = getattr(model, "options", None)
    if options is not None:
        record.update(options.to_dict())
    else:
        record.update({"friction": model.friction, "weighting": model.weighting})
    return record


def _nonlinear_factory(args: argparse.Namespace, sweeps_friction: bool = False) -> Any:
    """``factory(params, **kw)`` of the non-linear model with the flags' options.

    For the studies that build one model per case (friction sweep, spread).
    """
    import functools

    from quartercar.response.factory import make_model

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
    from quartercar.parallel import default_executor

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


def _weight_pair(args: argparse.Namespace, study: Study) -> tuple[float, float]:
    """The one ``(w_k, w_b)`` of the single-pair commands: ``--weights``, else 0.5 0.5.

    ``study`` comes from :func:`_study`, which has checked the flag's pair.
    """
    return study.weights[0] if getattr(args, "weights", None) else (0.5, 0.5)


def _single_case(study: Study, what: str) -> tuple[str, float]:
    if len(study.roads) != 1 or len(study.speeds_kmh) != 1:
        raise ParameterError(f"{what} needs exactly one --road and one --speed")
    return study.roads[0], study.speeds_kmh[0]
