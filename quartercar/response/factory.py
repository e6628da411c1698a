"""The one entry point that builds a response model by name."""

from __future__ import annotations

from concurrent.futures import Executor

from quartercar.errors import ParameterError
from quartercar.parameters.core import Params
from quartercar.parameters.settings import Settings
from quartercar.response.base import ResponseModel
from quartercar.response.spectral import LinearSpectral

MODEL_NAMES = ("linear", "nonlinear")


def make_model(
    name: str,
    params: Params,
    settings: Settings | None = None,
    *,
    executor: Executor | None = None,
) -> ResponseModel:
    """The response model called ``name`` for ``params``.

    Parameters
    ----------
    name : {"linear", "nonlinear"}
        ``"linear"``: spectral statistics of the linear model;
        ``"nonlinear"``: compiled time-domain simulation of the non-linear one.
    params : Params
        The vehicle (its non-linear characteristics and dry friction
        included) and the study, whose roads carry their length and seed;
        the model keeps them (``model.params``). Change a value with
        :meth:`Params.updated`, e.g. ``params.updated({"nonlinear.friction": 0.0})``.
    settings : Settings, optional
        The numerical settings: the RK4 step and settling time of the
        non-linear model, and the comfort weighting of both.
    executor : concurrent.futures.Executor, optional
        Runs the simulations of a sweep in parallel (non-linear model; the
        spectral model needs none).

    Raises
    ------
    ParameterError
        For an unknown model.
    """
    if name == "linear":
        return LinearSpectral(params, settings)
    if name == "nonlinear":
        from quartercar.response.timedomain.model import SimulatedModel

        return SimulatedModel(params, "nonlinear", settings, executor)
    raise ParameterError(f"model must be one of {', '.join(MODEL_NAMES)}, got {name!r}")
