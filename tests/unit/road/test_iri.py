"""IRI against the golden car's closed-form response to a sine, and against a
plain loop of the ASTM E1926 recursion."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from quartercar.errors import ParameterError
from quartercar.road.iri import iri, iri_of_samples, rectified_slope
from quartercar.road.readers import ProfileData

V = 80 / 3.6  # m/s
C, K1, K2, MU = 6.0, 63.3, 653.0, 0.15  # per unit sprung mass


def closed_form_iri(wavelength: float, amplitude: float, base: float = 0.25) -> float:
    """IRI [m/km] of a sine: the steady-state suspension velocity of the 2-DoF car.

    Heights ``Y e^{i omega t}``, ``omega = 2 pi v / wavelength``; the moving
    average of length ``base`` scales the sine by ``sin(pi b/L) / (pi b/L)``;
    the mean of ``|a sin|`` is ``2 a / pi``; IRI = mean |velocity| / v.
    """
    om = 2 * math.pi * V / wavelength
    m = np.array(
        [
            [-(om**2) + 1j * om * C + K1, -(1j * om * C + K1)],
            [-(1j * om * C + K1), -MU * om**2 + 1j * om * C + K1 + K2],
        ]
    )
    zs, zu = np.linalg.solve(m, np.array([0.0, K2]))
    arg = math.pi * base / wavelength
    gain = abs(math.sin(arg) / arg)
    velocity = abs(1j * om * (zs - zu)) * amplitude * gain
    return 1000.0 * (2 / math.pi) * velocity / V


@pytest.mark.parametrize("wavelength", [1.0, 3.0, 10.0, 30.0])
@pytest.mark.parametrize("dx", [0.025, 0.05])
def test_sine_matches_the_closed_form(wavelength, dx):
    length, amp = 3000.0, 0.004  # a whole number of wavelengths
    x = dx * np.arange(round(length / dx) + 1)
    h = amp * np.sin(2 * math.pi * x / wavelength)
    got = iri_of_samples(h, dx)
    assert got == pytest.approx(closed_form_iri(wavelength, amp), rel=5e-3)


def astm_loop(y: np.ndarray, dx: float) -> float:
    """The ASTM E1926 recursion written as the plain per-sample loop."""
    a = np.array(
        [
            [0, 1, 0, 0],
            [-K1, -C, K1, C],
            [0, 0, 0, 1],
            [K1 / MU, C / MU, -(K1 + K2) / MU, -C / MU],
        ],
        dtype=float,
    )
    b = np.array([0, 0, 0, K2 / MU])
    st = expm(a * dx / V)
    pr = np.linalg.solve(a, (st - np.eye(4)) @ b)
    k = max(1, math.floor(0.25 / dx + 0.5))
    i11 = math.floor(11.0 / dx + 0.5)
    s0 = (y[i11] - y[0]) / (i11 * dx)
    z = np.array([s0, 0.0, s0, 0.0])
    total, steps = 0.0, 0
    for i in range(y.size - k):
        slope = (y[i + k] - y[i]) / (k * dx)
        z = st @ z + pr * slope
        total += abs(z[0] - z[2])
        steps += 1
    return 1000.0 * total / steps


@pytest.mark.parametrize("dx", [0.05, 0.1, 0.3])
def test_vectorised_equals_the_plain_loop(dx):
    rng = np.random.default_rng(5)
    y = np.cumsum(rng.standard_normal(round(200 / dx))) * 1e-3 * math.sqrt(dx)
    assert iri_of_samples(y, dx) == pytest.approx(astm_loop(y, dx), rel=1e-10)


def test_ramp_and_flat_give_zero_and_scaling_is_linear():
    dx = 0.05
    x = dx * np.arange(4001)
    assert iri_of_samples(np.zeros_like(x), dx) == 0.0
    # on a constant grade the initialised car is in its steady state
    assert iri_of_samples(0.03 * x, dx) == pytest.approx(0.0, abs=1e-9)
    h = 0.002 * np.sin(2 * math.pi * x / 7.0) + 0.001 * np.sin(2 * math.pi * x / 2.3)
    assert iri_of_samples(3 * h, dx) == pytest.approx(3 * iri_of_samples(h, dx), rel=1e-12)
    assert iri(ProfileData(x, h, dx, "two sines")) == iri_of_samples(h, dx)


def test_rectified_slope_length_and_short_profile():
    dx = 0.1
    h = np.zeros(500)
    assert rectified_slope(h, dx).size == 500 - 3  # moving average of round(2.5) -> 3
    with pytest.raises(ParameterError, match="longer than 11 m"):
        iri_of_samples(np.zeros(100), dx)
    with pytest.raises(ParameterError, match="positive spacing"):
        iri_of_samples(h, 0.0)
