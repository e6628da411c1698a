"""The one entry point that builds a response model by name."""

from __future__ import annotations

from typing import Any

from quartercar.errors import ParameterError
from quartercar.parameters.core import Params
from quartercar.response.base import ResponseModel
from quartercar.response.spectral import LinearSpectral


def make_model(
    name: str, params: Params, friction: float | None = None, **options: Any
) -> ResponseModel:
    """The sigma model called ``name`` for ``params``.

    Parameters
    ----------
    name : str
        ``"linear"`` (spectral statistics) or ``"nonlinear"`` (time-domain
        simulation).
    params : Params
    friction : float, optional
        Dry friction F_T [N] of the non-linear model; default
        ``params.nonlinear.friction``; 0 switches friction off.
    **options
        Simulation options of the non-linear model (``dt``, ``length``, ...).
    """
    if name == "linear":
        if friction is not None:
            raise ParameterError(
                "friction applies to the non-linear model only (--model nonlinear)"
            )
        return LinearSpectral(params, **options)
    if name == "nonlinear":
        from quartercar.response.timedomain.model import SimulatedModel

        return SimulatedModel(params, "nonlinear", friction=friction, **options)
    raise ParameterError(f"model must be 'linear' or 'nonlinear', got {name!r}")
