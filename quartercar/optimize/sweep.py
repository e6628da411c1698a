"""The grid sweep: sigma's of a model on the gamma grid for every road and
speed of a study (:class:`SweepResult`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from quartercar.criteria import Normalisation, normalisation
from quartercar.errors import ParameterError
from quartercar.models.linear import critical_damping, natural_frequencies
from quartercar.parameters.core import Params, Road, Study
from quartercar.response.base import ResponseModel


@dataclass(frozen=True)
class SweepResult:
    """Sigma's of one model on a gamma grid, for several roads and speeds.

    Attributes
    ----------
    model : str
        ``"linear"`` or ``"nonlinear"``.
    roads : tuple of Road
    speeds_kmh : tuple of float
        Speeds [km/h].
    gammas : numpy.ndarray
        Relative damping grid [-].
    c1kr : float
        Critical damping ``2 m1 omega01`` [N s/m] of the linear model.
    omega01 : float
        Lower undamped natural frequency [rad/s] (``f01 = omega01 / 2 pi`` Hz).
    sigma : numpy.ndarray
        Shape ``(n_roads, n_speeds, n_gamma, 3)``: sigma_a [m/s^2],
        sigma_F [N], sigma_uz [m].
    friction : float or None
        Dry friction F_T [N] of the non-linear model (None for linear).
    """

    model: str
    roads: tuple[Road, ...]
    speeds_kmh: tuple[float, ...]
    gammas: np.ndarray
    c1kr: float
    omega01: float
    sigma: np.ndarray
    friction: float | None = None

    @property
    def c1(self) -> np.ndarray:
        """Damping coefficients of the grid [N s/m]."""
        return self.gammas * self.c1kr

    @property
    def f01(self) -> float:
        """Lower undamped natural frequency [Hz]."""
        return self.omega01 / (2 * math.pi)

    def normalisations(self, road_index: int) -> list[Normalisation]:
        """Normalisation constants (eq. 8-11) per speed for one road."""
        s = self.sigma[road_index]
        return normalisation(s[:, :, 0], s[:, :, 1])

    def records(self) -> list[dict[str, Any]]:
        """One dict per (road, speed, gamma), SI units, speeds in km/h."""
        out = []
        for i, road in enumerate(self.roads):
            for j, v in enumerate(self.speeds_kmh):
                for k, g in enumerate(self.gammas):
                    sa, sf, su = self.sigma[i, j, k]
                    out.append(
                        {
                            "road": road.name,
                            "speed_kmh": v,
                            "gamma": float(g),
                            "c1": float(g * self.c1kr),
                            "sigma_a": float(sa),
                            "sigma_F": float(sf),
                            "sigma_uz": float(su),
                        }
                    )
        return out


def _gammas(study: Study) -> np.ndarray:
    return np.asarray(study.gammas, dtype=float)


def sweep(
    model: ResponseModel,
    params: Params,
    roads: Sequence[Road] | None = None,
    speeds_kmh: Sequence[float] | None = None,
    study: Study | None = None,
) -> SweepResult:
    """Sigma's on the gamma grid of ``study`` for every road and speed.

    Parameters
    ----------
    model : ResponseModel
        E.g. :class:`LinearSpectral`.
    params : Params
    roads : sequence of Road, optional
        Default: ``study.roads`` with ``params.road``'s band settings.
    speeds_kmh : sequence of float, optional
        Default: ``study.speeds_kmh``.
    study : Study, optional
        Default: ``params.study``.
    """
    study = study or params.study
    if roads is None:
        roads = [params.road.with_class(r) for r in study.roads]
    speeds = tuple(float(v) for v in (speeds_kmh if speeds_kmh is not None else study.speeds_kmh))
    for v in speeds:
        if not (math.isfinite(v) and v > 0):
            raise ParameterError(f"speed must be positive and finite [km/h], got {v!r}")
    g = _gammas(study)
    sigma = np.asarray(model.grid(tuple(roads), speeds, g), dtype=float)
    if not np.all(np.isfinite(sigma)):
        from quartercar.errors import NumericsError

        raise NumericsError(f"the {model.name} model gave non-finite statistics on the sweep")
    veh = params.vehicle
    return SweepResult(
        model=model.name,
        roads=tuple(roads),
        speeds_kmh=speeds,
        gammas=g,
        c1kr=float(critical_damping(veh.m1, veh.m2, veh.k1, veh.k2)),
        omega01=float(natural_frequencies(veh.m1, veh.m2, veh.k1, veh.k2)[0]),
        sigma=sigma,
        friction=getattr(model, "friction", None),
    )
