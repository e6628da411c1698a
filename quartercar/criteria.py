"""The paper's normalised criteria (section 6.2, eq. 8-13).

For one road and model, over the gamma domain and the speeds of a study:

* ``sigma_au = 100 % sigma_a / max_gamma sigma_a`` (max for that speed),
  ``sigma_Fu`` likewise (eq. 8-9);
* ``WP1 = 100 % - sigma_au + min_{gamma, all V} sigma_au``, ``WP2`` likewise
  with ``sigma_Fu`` (eq. 10-11; **assumed** reading: the signs were lost in
  extraction, this one keeps the range 0-100 % and puts the best value at
  100 %);
* ``Qz = w_k WP1 + w_b WP2`` [%], to be maximised (eq. 12),
  subject to ``6 sigma_uz <= r_zg`` (eq. 13).

:func:`qz` holds eq. 8-12 once; it takes numpy arrays or CasADi symbols, so
the grid sweep and the NLP use the same expression.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from quartercar.errors import ParameterError

if TYPE_CHECKING:  # pragma: no cover
    from quartercar.optimize.sweep import SweepResult

#: Factor on sigma_uz in the travel constraint ``6 sigma_uz <= r_zg``.
TRAVEL_FACTOR = 6.0


@dataclass(frozen=True)
class Normalisation:
    """Constants of eq. 8-11 for one road, model and speed.

    Parameters
    ----------
    sigma_a_max : float
        ``max_gamma sigma_a`` at this speed [m/s^2].
    sigma_F_max : float
        ``max_gamma sigma_F`` at this speed [N].
    shift_a : float
        ``min_{gamma, all V} sigma_au`` [%].
    shift_F : float
        ``min_{gamma, all V} sigma_Fu`` [%].
    """

    sigma_a_max: float
    sigma_F_max: float
    shift_a: float
    shift_F: float

    def as_array(self) -> np.ndarray:
        """``[sigma_a_max, sigma_F_max, shift_a, shift_F]``."""
        return np.array([self.sigma_a_max, self.sigma_F_max, self.shift_a, self.shift_F])


def normalisation(sigma_a: np.ndarray, sigma_F: np.ndarray) -> list[Normalisation]:
    """Normalisation constants from a sweep.

    Parameters
    ----------
    sigma_a, sigma_F : numpy.ndarray
        Shape ``(n_speeds, n_gamma)``: one road and model, the grid over
        gamma for every speed of the study.

    Returns
    -------
    list of Normalisation
        One per speed.
    """
    sa = np.asarray(sigma_a, dtype=float)
    sf = np.asarray(sigma_F, dtype=float)
    if sa.ndim != 2 or sa.shape != sf.shape or sa.shape[1] < 2:
        raise ParameterError(
            "normalisation needs sigma_a and sigma_F of equal shape (n_speeds, n_gamma >= 2)"
        )
    if not (np.all(np.isfinite(sa)) and np.all(np.isfinite(sf))):
        raise ParameterError("normalisation needs finite sigma values")
    if not (np.all(sa.max(axis=1) > 0) and np.all(sf.max(axis=1) > 0)):
        raise ParameterError(
            "normalisation needs sigma_a and sigma_F above zero somewhere on the gamma grid "
            "(is the road excitation empty?)"
        )
    a_max = sa.max(axis=1)
    f_max = sf.max(axis=1)
    shift_a = float((100.0 * sa / a_max[:, None]).min())
    shift_f = float((100.0 * sf / f_max[:, None]).min())
    return [
        Normalisation(float(a), float(f), shift_a, shift_f)
        for a, f in zip(a_max, f_max, strict=True)
    ]


def qz(sigma_a: Any, sigma_F: Any, norm: Any, weights: Any) -> Any:
    """The objective ``Qz = w_k WP1 + w_b WP2`` [%] (eq. 8-12).

    Parameters
    ----------
    sigma_a, sigma_F : array_like or casadi symbol
        Standard deviations [m/s^2] and [N].
    norm : Normalisation or sequence
        ``(sigma_a_max, sigma_F_max, shift_a, shift_F)``.
    weights : sequence
        ``(w_k, w_b)``.
    """
    if isinstance(norm, Normalisation):
        norm = norm.as_array()
    a_max, f_max, shift_a, shift_f = (norm[i] for i in range(4))
    wk, wb = weights[0], weights[1]
    wp1 = 100.0 - 100.0 * sigma_a / a_max + shift_a
    wp2 = 100.0 - 100.0 * sigma_F / f_max + shift_f
    return wk * wp1 + wb * wp2


#: Distance [-] in gamma within which an optimum counts as on a bound of the domain.
BOUND_TOL = 1e-7

#: Relative tolerance of "the travel constraint is active (decides the optimum)":
#: ``|r_zg - 6 sigma_uz| <= TRAVEL_ACTIVE_TOL * r_zg``.
TRAVEL_ACTIVE_TOL = 1e-7


def travel_active(sigma_uz: float, travel_limit: float) -> bool:
    """Whether the travel constraint holds with equality at ``sigma_uz`` [m].

    The one rule for "the travel limit decides the optimum", used by the
    report, the sensitivity analysis and every study.
    """
    return bool(abs(travel_limit - TRAVEL_FACTOR * sigma_uz) <= TRAVEL_ACTIVE_TOL * travel_limit)


def travel_feasible(sigma_uz: Any, travel_limit: float) -> Any:
    """Whether ``6 sigma_uz <= r_zg`` (eq. 13), elementwise."""
    return TRAVEL_FACTOR * np.asarray(sigma_uz) <= travel_limit


def qz_grid(result: SweepResult, weights: Sequence[Sequence[float]]) -> np.ndarray:
    """Qz [%] on the sweep's grid, shape ``(n_roads, n_speeds, n_weights, n_gamma)``."""
    out = np.empty((len(result.roads), len(result.speeds_kmh), len(weights), len(result.gammas)))
    for i in range(len(result.roads)):
        norms = result.normalisations(i)
        s = result.sigma[i]
        for j in range(len(result.speeds_kmh)):
            for k, w in enumerate(weights):
                out[i, j, k] = qz(s[j, :, 0], s[j, :, 1], norms[j], w)
    return out


def feasibility_pattern(result: SweepResult, travel_limit: float) -> dict[tuple[str, float], str]:
    """Where ``6 sigma_uz <= r_zg`` holds on the grid, per (road, speed).

    Values: ``"all"``, ``"none"``, ``"gamma >= g"`` (feasible from g on),
    ``"gamma <= g"`` or ``"mixed"``.
    """
    g = result.gammas
    out = {}
    for i, road in enumerate(result.roads):
        for j, v in enumerate(result.speeds_kmh):
            ok = TRAVEL_FACTOR * result.sigma[i, j, :, 2] <= travel_limit
            out[(road.name, float(v))] = feasible_range(ok, g)
    return out


def feasible_range(ok: np.ndarray, g: np.ndarray) -> str:
    """Where ``ok`` holds on the grid ``g``, in words.

    Parameters
    ----------
    ok : numpy.ndarray of bool
        Whether the travel constraint holds at each grid point.
    g : numpy.ndarray
        The gamma grid [-].

    Returns
    -------
    str
        ``"all"``, ``"none"``, ``"gamma >= g"``, ``"gamma <= g"`` or ``"mixed"``.
    """
    if ok.all():
        return "all"
    if not ok.any():
        return "none"
    first = int(np.argmax(ok))
    if ok[first:].all():
        return f"gamma >= {g[first]:.2f}"
    last = len(ok) - 1 - int(np.argmax(ok[::-1]))
    if ok[: last + 1].all():
        return f"gamma <= {g[last]:.2f}"
    return "mixed"
