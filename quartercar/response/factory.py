"""The one entry point that builds a response model by name."""

from __future__ import annotations

from concurrent.futures import Executor
from typing import Any

from quartercar.errors import ParameterError
from quartercar.parameters.core import Params
from quartercar.response.base import ResponseModel
from quartercar.response.spectral import LinearSpectral
from quartercar.response.timedomain.options import SimulationOptions

MODEL_NAMES = ("linear", "nonlinear")


def make_model(
    name: str,
    params: Params,
    options: SimulationOptions | None = None,
    *,
    executor: Executor | None = None,
    **changes: Any,
) -> ResponseModel:
    """The response model called ``name`` for ``params``.

    Parameters
    ----------
    name : {"linear", "nonlinear"}
        ``"linear"``: spectral statistics of the linear model;
        ``"nonlinear"``: compiled time-domain simulation of the non-linear one.
    params : Params
        The vehicle, its non-linear characteristics, the road and the study;
        the model keeps them (``model.params``).
    options : SimulationOptions, optional
        Simulation options of the non-linear model.
    executor : concurrent.futures.Executor, optional
        Runs the simulations of a sweep in parallel (non-linear model).
    **changes
        Single options on top of ``options`` (``friction=0.0``, ``dt=1e-3``,
        ...); for the linear model only ``weighting`` (and the quadrature
        ``settings``) apply. ``None`` values are ignored.

    Raises
    ------
    ParameterError
        For an unknown model or an option that does not apply to it.
    """
    if name == "linear":
        given = [
            k for k, v in changes.items() if v is not None and k not in ("weighting", "settings")
        ]
        if options is not None or given:
            what = given[0] if given else "options"
            raise ParameterError(
                f"{what} applies to the time-domain (non-linear) model only (--model nonlinear)"
            )
        kwargs = {k: v for k, v in changes.items() if v is not None}
        return LinearSpectral(params, **kwargs)
    if name == "nonlinear":
        from quartercar.response.timedomain.model import SimulatedModel

        return SimulatedModel(params, "nonlinear", options, executor, **changes)
    raise ParameterError(f"model must be one of {', '.join(MODEL_NAMES)}, got {name!r}")
