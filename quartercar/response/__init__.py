"""Response statistics sigma_a, sigma_F, sigma_uz of a model on a road: by spectral
quadrature (linear model) or by compiled time-domain simulation (either model),
behind one :class:`~quartercar.response.base.ResponseModel` interface."""

from quartercar.response.base import SENSITIVITY_PARAMS, ResponseModel
from quartercar.response.factory import make_model
from quartercar.response.spectral import LinearSpectral, SpectralSettings
from quartercar.response.timedomain import (
    SimulatedModel,
    SimulationResult,
    simulate,
)

__all__ = [
    "SENSITIVITY_PARAMS",
    "LinearSpectral",
    "ResponseModel",
    "SimulatedModel",
    "SimulationResult",
    "SpectralSettings",
    "make_model",
    "simulate",
]
