"""Quarter-car models written as CasADi expressions."""

from .linear import (
    LINEAR_PARAMS,
    LinearQuarterCar,
    critical_damping,
    linear_model,
    natural_frequencies,
)

__all__ = [
    "LINEAR_PARAMS",
    "LinearQuarterCar",
    "critical_damping",
    "linear_model",
    "natural_frequencies",
]
