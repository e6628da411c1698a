r"""International Roughness Index (IRI) of a measured profile, after ASTM E1926.

The reference ("golden") quarter car, per unit sprung mass: suspension damping
``c = 6.0 1/s``, suspension stiffness ``k1 = 63.3 1/s^2``, tyre stiffness
``k2 = 653 1/s^2`` and unsprung-to-sprung mass ratio ``mu = 0.15``, drives
over the profile at 80 km/h:

.. math::

    \ddot z_s = -k_1 (z_s - z_u) - c (\dot z_s - \dot z_u), \qquad
    \mu \ddot z_u = k_1 (z_s - z_u) + c (\dot z_s - \dot z_u) - k_2 (z_u - y).

The profile ``y`` is first smoothed by a moving average over a base of
250 mm (``k`` samples, ``0.25 / dx`` rounded to the nearest whole number, at
least 1). The IRI is the accumulated
suspension stroke per distance travelled,
``IRI = (1/L) \int |\dot z_s - \dot z_u| dt``, reported in m/km (= mm/m).

Computation
-----------
As in the standard, the car is driven by the **slope** of the smoothed
profile, ``u_i = (y_{i+k} - y_i) / (k dx)``, held constant over each step
``dx`` (the smoothed profile interpolated linearly), and its states are the
slopes of the heights (``dz/dx`` and their time derivatives). Over one step of
``dt = dx / v`` the states advance exactly by the state-transition matrix
``expm(A dt)`` and the input matrix ``A^{-1} (expm(A dt) - I) B``. The
recursion is run as four first-order complex filters (the modes of
``expm(A dt)``, by :func:`scipy.signal.lfilter`), not a Python loop per
sample. The rectified slope of each step, ``|dz_s/dx - dz_u/dx|`` [m/m], is
the suspension stroke per distance; the IRI is its mean times 1000.

Initialisation: the car starts in the steady state of a constant slope
equal to the profile's mean slope over its first 11 m (0.5 s at 80 km/h):
both masses move with the road and the suspension is at rest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from quartercar.errors import ParameterError
from quartercar.road.readers import uniform_samples
from quartercar.units import kmh_to_ms

__all__ = [
    "GOLDEN_CAR",
    "INIT_LENGTH",
    "IRI_SPEED_KMH",
    "MOVING_AVERAGE_BASE",
    "GoldenCar",
    "iri",
    "iri_of_samples",
    "rectified_slope",
]

#: Simulated speed of the IRI [km/h].
IRI_SPEED_KMH = 80.0

#: Base length of the moving average applied to the profile [m].
MOVING_AVERAGE_BASE = 0.25

#: Length over which the initial slope is taken [m].
INIT_LENGTH = 11.0


@dataclass(frozen=True)
class GoldenCar:
    """The IRI reference quarter car, per unit sprung mass.

    Attributes
    ----------
    c : float
        Suspension damping over sprung mass [1/s].
    k1 : float
        Suspension stiffness over sprung mass [1/s^2].
    k2 : float
        Tyre stiffness over sprung mass [1/s^2].
    mu : float
        Unsprung over sprung mass [-].
    """

    c: float = 6.0
    k1: float = 63.3
    k2: float = 653.0
    mu: float = 0.15

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """Continuous ``(A, B)`` for the states ``[z_s, z_s', z_u, z_u']``, input ``y``.

        Returns
        -------
        A : numpy.ndarray
            Shape (4, 4) [1/s, 1/s^2 entries].
        B : numpy.ndarray
            Shape (4,) [1/s^2].
        """
        c, k1, k2, mu = self.c, self.k1, self.k2, self.mu
        a = np.array(
            [
                [0.0, 1.0, 0.0, 0.0],
                [-k1, -c, k1, c],
                [0.0, 0.0, 0.0, 1.0],
                [k1 / mu, c / mu, -(k1 + k2) / mu, -c / mu],
            ]
        )
        b = np.array([0.0, 0.0, 0.0, k2 / mu])
        return a, b


#: The car of ASTM E1926.
GOLDEN_CAR = GoldenCar()


def _modal_step(dt: float, car: GoldenCar) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues, input gains, output gains and state-to-mode map of one step."""
    from scipy.linalg import expm, solve

    a, b = car.matrices()
    st = expm(a * dt)
    pr = solve(a, (st - np.eye(4)) @ b)
    lam, vec = np.linalg.eig(st)
    inv = np.linalg.inv(vec)
    out = np.array([1.0, 0.0, -1.0, 0.0]) @ vec  # z_s - z_u from the modes
    return lam, inv @ pr, out, inv


def _nearest_count(ratio: float) -> int:
    """The nearest whole number of samples, halves rounded up, at least 1."""
    return max(1, math.floor(ratio + 0.5 + 1e-9))


def rectified_slope(
    height: np.ndarray,
    spacing: float,
    speed_kmh: float = IRI_SPEED_KMH,
    car: GoldenCar = GOLDEN_CAR,
) -> np.ndarray:
    """Suspension stroke per distance of each step, ``|dz_s/dx - dz_u/dx|`` [m/m].

    Parameters
    ----------
    height : numpy.ndarray
        Profile heights [m] on a uniform grid.
    spacing : float
        Grid step ``dx`` [m].
    speed_kmh : float
        Simulated speed [km/h] (the IRI uses 80 km/h).
    car : GoldenCar
        The reference car.

    Returns
    -------
    numpy.ndarray
        One value per step of the smoothed profile: ``n - k`` values for ``n``
        heights and a moving average of ``k`` samples; value ``i`` belongs to
        the step centred at ``x_0 + (i + k/2 + 1/2) dx``.

    Raises
    ------
    ParameterError
        A non-positive spacing or speed, or a profile not longer than the
        11 m of the initialisation plus the moving-average base.
    """
    y = np.asarray(height, dtype=float)
    if not (math.isfinite(spacing) and spacing > 0 and math.isfinite(speed_kmh) and speed_kmh > 0):
        raise ParameterError(
            f"the IRI needs a positive spacing [m] and speed_kmh [km/h], got "
            f"{spacing!r}, {speed_kmh!r}"
        )
    k = _nearest_count(MOVING_AVERAGE_BASE / spacing)
    i11 = _nearest_count(INIT_LENGTH / spacing)
    if y.size <= max(i11, k) + 1:
        raise ParameterError(
            f"the IRI needs a profile longer than {INIT_LENGTH:g} m (the initialisation), got "
            f"{(y.size - 1) * spacing:.6g} m"
        )
    from scipy.signal import lfilter

    u = (y[k:] - y[:-k]) / (k * spacing)  # slope of the moving-averaged profile
    s0 = (y[i11] - y[0]) / (i11 * spacing)
    lam, gain, out, inv = _modal_step(spacing / kmh_to_ms(speed_kmh), car)
    q0 = inv @ np.array([s0, 0.0, s0, 0.0])  # steady state on the initial slope
    stroke = np.zeros(u.size)
    for m in range(4):  # q[j+1] = lam q[j] + gain u[j]; the filter returns q[1..]
        q, _ = lfilter([gain[m]], [1.0, -lam[m]], u.astype(complex), zi=[lam[m] * q0[m]])
        stroke += (out[m] * q).real
    return np.abs(stroke)


def iri_of_samples(
    height: np.ndarray,
    spacing: float,
    speed_kmh: float = IRI_SPEED_KMH,
    car: GoldenCar = GOLDEN_CAR,
) -> float:
    """IRI [m/km] of heights [m] on a uniform grid of step ``spacing`` [m].

    The mean of :func:`rectified_slope` times 1000; ``speed_kmh`` [km/h] and
    ``car`` as there.
    """
    return 1000.0 * float(np.mean(rectified_slope(height, spacing, speed_kmh, car)))


def iri(profile: object, speed_kmh: float = IRI_SPEED_KMH) -> float:
    """IRI [m/km] of a :class:`~quartercar.road.profiles.RoadProfile` or ``ProfileData``.

    Parameters
    ----------
    profile : RoadProfile or ProfileData
        The profile; its uniform samples are used (see
        :func:`quartercar.road.readers.uniform_samples`).
    speed_kmh : float
        Simulated speed [km/h] (80 km/h by definition).
    """
    _, h, dx = uniform_samples(profile)
    return iri_of_samples(h, dx, speed_kmh)
