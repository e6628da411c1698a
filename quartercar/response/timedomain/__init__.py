"""Time-domain statistics: RK4 graphs in CasADi, compiled to C and cached, driven
chunk after chunk over a sampled road, with forward-mode derivatives."""

from quartercar.response.timedomain.graph import DEFAULT_DT, DEFAULT_SETTLE
from quartercar.response.timedomain.model import SimulatedModel
from quartercar.response.timedomain.options import SimulationOptions
from quartercar.response.timedomain.run import (
    SimulationResult,
    damper_scale_sweep,
    simulate,
    simulate_sweep,
)
from quartercar.response.timedomain.trace import Trace

__all__ = [
    "DEFAULT_DT",
    "DEFAULT_SETTLE",
    "SimulatedModel",
    "SimulationOptions",
    "SimulationResult",
    "Trace",
    "damper_scale_sweep",
    "simulate",
    "simulate_sweep",
]
