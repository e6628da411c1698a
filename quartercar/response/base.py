"""What every response model offers the sweep, the NLP and the sensitivity
analysis (:class:`ResponseModel`), and the parameters whose effect on the
optimum is reported (:data:`SENSITIVITY_PARAMS`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import casadi as ca
import numpy as np

from quartercar.parameters.core import Road


class ResponseModel(Protocol):
    """What the sweep and the NLP need from a model.

    ``name`` is ``"linear"`` or ``"nonlinear"``; ``grid`` returns the sigma's
    on a gamma grid; ``function`` returns a CasADi Function
    ``(gamma, p) -> [sigma_a, sigma_F, sigma_uz]`` with its numeric ``p`` for
    one road and speed, and the Hessian mode Ipopt should use.
    """

    name: str

    def grid(
        self, roads: Sequence[Road], speeds_kmh: Sequence[float], gammas: np.ndarray
    ) -> np.ndarray: ...

    def function(self, road: Road, speed_kmh: float) -> tuple[ca.Function, np.ndarray, str]: ...


#: The parameters whose effect on gamma* is reported (speed in km/h).
SENSITIVITY_PARAMS: tuple[str, ...] = (
    "m1",
    "m2",
    "k1",
    "k2",
    "c2",
    "contact_length",
    "friction",
    "sd0",
    "speed_kmh",
)
