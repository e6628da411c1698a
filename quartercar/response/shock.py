r"""Shock metrics of an acceleration time history (ISO 2631-1:1997 §6.3).

For an acceleration ``a(t)`` [m/s^2] sampled every ``dt`` over a window of
``n`` samples (duration ``D = n dt``):

* vibration dose value ``VDV = (\int a^4 dt)^(1/4)`` [m/s^1.75], by the
  rectangle rule ``(dt sum a_k^4)^(1/4)``;
* maximum transient vibration value ``MTVV = max_t a_rms(t)`` [m/s^2],
  with the running RMS over the last ``tau = 1 s`` (linear integration,
  ISO 2631-1 eq. 2): ``a_rms(t_k) = (mean of a_j^2, t_k - tau < t_j <= t_k)^(1/2)``,
  over windows that lie wholly inside the record;
* crest factor ``max |a| / RMS(a)`` [-], ``RMS = (mean a_k^2)^(1/2)``
  (about zero, not the mean).

ISO 2631-1 considers the basic (RMS) evaluation sufficient up to a crest
factor of 9; above it the RMS under-states the exposure to shocks and the
VDV or the MTVV should be reported as well (:func:`crest_factor_note`).
For a sine of amplitude ``A`` over whole periods, the crest factor is
``sqrt 2``, ``MTVV = A / sqrt 2`` (when 1 s holds whole half-periods) and
``VDV = A (3 D / 8)^(1/4)``. See also ``docs/components.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from quartercar.errors import ParameterError

__all__ = [
    "CREST_FACTOR_LIMIT",
    "MTVV_INTEGRATION_S",
    "ShockMetrics",
    "crest_factor_note",
    "running_rms",
    "shock_metrics",
]

#: ISO 2631-1's crest factor above which the RMS under-states the exposure.
CREST_FACTOR_LIMIT = 9.0


#: Integration time [s] of the running RMS behind the MTVV.
MTVV_INTEGRATION_S = 1.0


@dataclass(frozen=True)
class ShockMetrics:
    """Shock metrics of one acceleration record.

    Attributes
    ----------
    vdv : float
        Vibration dose value [m/s^1.75].
    mtvv : float
        Maximum of the 1 s running RMS [m/s^2] (the RMS of the whole record
        if it is shorter than 1 s).
    crest_factor : float
        ``max |a| / RMS(a)`` [-].
    rms : float
        RMS of ``a`` about zero [m/s^2].
    window_s : float
        Duration of the record [s].
    """

    vdv: float
    mtvv: float
    crest_factor: float
    rms: float
    window_s: float


def running_rms(a: np.ndarray, dt: float, tau: float = MTVV_INTEGRATION_S) -> np.ndarray:
    """Running RMS of ``a`` over ``round(tau / dt)`` samples, one value per full window.

    Parameters
    ----------
    a : numpy.ndarray
        Samples [m/s^2], every ``dt`` [s].
    tau : float
        Integration time [s].

    Returns
    -------
    numpy.ndarray
        ``len(a) - m + 1`` values [m/s^2], ``m = round(tau / dt)``; empty if
        the record is shorter than ``m``.
    """
    m = max(1, round(tau / dt))
    a = np.asarray(a, dtype=float)
    if a.size < m:
        return np.zeros(0)
    c = np.concatenate([[0.0], np.cumsum(a * a)])
    return np.sqrt(np.maximum(c[m:] - c[:-m], 0.0) / m)


def shock_metrics(a: np.ndarray, dt: float) -> ShockMetrics:
    """VDV, MTVV, crest factor and RMS of ``a`` sampled every ``dt`` [s].

    Raises
    ------
    ParameterError
        If ``a`` is empty or ``dt`` is not positive.
    """
    a = np.asarray(a, dtype=float).ravel()
    if a.size == 0:
        raise ParameterError("shock metrics need at least one acceleration sample")
    if not (math.isfinite(dt) and dt > 0):
        raise ParameterError(f"dt must be a positive finite number [s], got {dt!r}")
    a2 = a * a
    rms = math.sqrt(float(np.mean(a2)))
    vdv = float(dt * np.sum(a2 * a2)) ** 0.25
    run = running_rms(a, dt)
    mtvv = float(run.max()) if run.size else rms
    peak = float(np.max(np.abs(a)))
    crest = peak / rms if rms > 0 else 0.0
    return ShockMetrics(vdv=vdv, mtvv=mtvv, crest_factor=crest, rms=rms, window_s=a.size * dt)


def crest_factor_note(crest_factor: float) -> str | None:
    """ISO 2631-1's note for a crest factor above :data:`CREST_FACTOR_LIMIT`, else None."""
    if crest_factor > CREST_FACTOR_LIMIT:
        return (
            f"crest factor {crest_factor:.3g} exceeds {CREST_FACTOR_LIMIT:g}: by ISO 2631-1 "
            "the RMS (sigma_a) under-states the exposure; judge the shocks by the VDV and MTVV"
        )
    return None
