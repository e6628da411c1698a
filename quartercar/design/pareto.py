"""The comfort-safety trade-off: sigma_a against sigma_F over gamma, with the
optima of many weight sets (:class:`ParetoFront`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from quartercar.errors import ParameterError
from quartercar.optimize.optimum import Optimum, optimize
from quartercar.optimize.sweep import sweep
from quartercar.parameters.core import Road
from quartercar.response.base import ResponseModel
from quartercar.results import Result, text_table


@dataclass(frozen=True, repr=False)
class ParetoFront(Result):
    """sigma_a against sigma_F traced over gamma, with the optima of many weights.

    Attributes
    ----------
    model : str
    road : str
    speed_kmh : float
        [km/h]
    gammas : numpy.ndarray
        Relative damping [-] of the trace.
    sigma_a : numpy.ndarray
        [m/s^2] along the trace.
    sigma_F : numpy.ndarray
        [N] along the trace.
    optima : list of Optimum
        One per weight pair ``(w_k, 1 - w_k)``.
    """

    model: str
    road: str
    speed_kmh: float
    gammas: np.ndarray
    sigma_a: np.ndarray
    sigma_F: np.ndarray
    optima: list[Optimum]

    def table(self) -> list[dict[str, Any]]:
        """One row per optimum along the front (every field of :class:`Optimum`)."""
        return [o.to_dict() for o in self.optima]

    def _summary_head(self) -> list[str]:
        return [
            f"{self.model} model, road {self.road}, {self.speed_kmh:g} km/h: "
            "optima along the Pareto front"
        ]

    def _summary_body(self) -> str:
        rows = [
            [f"{o.weights[0]:g}/{o.weights[1]:g}", round(o.gamma, 4), o.sigma_a, o.sigma_F,
             o.feasible]
            for o in self.optima
        ]  # fmt: skip
        return text_table(["wk/wb", "gamma", "sigma_a m/s2", "sigma_F N", "feasible"], rows)

    def plot(self, ax: Any = None) -> Any:
        """The figure of this result (:func:`quartercar.plotting.plot_pareto`)."""
        from quartercar.plotting.base import figure_of
        from quartercar.plotting.design import plot_pareto

        return figure_of(plot_pareto([self], ax))


def pareto_front(
    model: ResponseModel,
    road: Road,
    speed_kmh: float,
    n_weights: int = 11,
) -> ParetoFront:
    """The comfort-safety trade-off at one road and speed.

    Parameters
    ----------
    model : ResponseModel
    road : Road
    speed_kmh : float
        [km/h]
    n_weights : int
        Number of weight pairs ``w_k = 0 ... 1``, ``w_b = 1 - w_k``; the
        gamma grid and the travel limit are the model's study's.
    """
    if isinstance(n_weights, bool) or not isinstance(n_weights, int) or n_weights < 2:
        raise ParameterError(f"n_weights must be an integer >= 2, got {n_weights!r}")
    study = model.params.study
    res = sweep(model, roads=[road], speeds_kmh=[speed_kmh])
    wk = np.linspace(0.0, 1.0, n_weights)
    weights = [(float(a), float(1.0 - a)) for a in wk]
    optima = optimize(model, res, weights, study.travel_limit)
    s = res.sigma[0, 0]
    return ParetoFront(
        model.name, road.name, float(speed_kmh), res.gammas, s[:, 0], s[:, 1], list(optima)
    )
