"""Quarter-car models written as CasADi expressions (linear, non-linear) and the
ISO 2631-1 comfort weighting that can extend them."""

from quartercar.models.iso2631 import wk_gain, wk_state_space
from quartercar.models.linear import (
    LINEAR_PARAMS,
    LinearQuarterCar,
    critical_damping,
    linear_model,
    natural_frequencies,
)
from quartercar.models.nonlinear import NONLINEAR_PARAMS, NonlinearQuarterCar, nonlinear_model
from quartercar.parameters.settings import WEIGHTINGS

__all__ = [
    "LINEAR_PARAMS",
    "NONLINEAR_PARAMS",
    "WEIGHTINGS",
    "LinearQuarterCar",
    "NonlinearQuarterCar",
    "critical_damping",
    "linear_model",
    "natural_frequencies",
    "nonlinear_model",
    "wk_gain",
    "wk_state_space",
]
