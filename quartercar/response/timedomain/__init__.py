"""Time-domain statistics: RK4 graphs in CasADi, compiled to C and cached, driven
chunk after chunk over a sampled road, with forward-mode derivatives."""

from quartercar.response.timedomain.model import SimulatedModel
from quartercar.response.timedomain.run import (
    SimulationResult,
    damper_scale_sweep,
    simulate,
    simulate_sweep,
)
from quartercar.response.timedomain.trace import Trace

__all__ = [
    "SimulatedModel",
    "SimulationResult",
    "Trace",
    "damper_scale_sweep",
    "simulate",
    "simulate_sweep",
]
