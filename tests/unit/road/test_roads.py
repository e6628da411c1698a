"""ISO 8608 spectra, band limits and the tyre filter."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import quad

from quartercar.parameters import Road
from quartercar.road import (
    height_variance,
    spatial_band,
    spatial_psd,
    temporal_band,
    temporal_psd,
    tyre_filter,
)


def test_class_values_follow_factor_four() -> None:
    sd = [Road.iso(c).sd0 for c in "ABCDEFGH"]
    np.testing.assert_allclose(np.diff(np.log2(sd)), 2.0)
    assert spatial_psd(1.0, Road.iso("C").sd0) == pytest.approx(16e-6)


def test_temporal_psd_preserves_variance() -> None:
    """int S_zeta d omega over v*[a, b] equals int S_d d Omega over [a, b]."""
    sd0, speed_kmh, length = 16e-6, 72.0, 0.2
    v = speed_kmh * 1000 / 3600  # [m/s]
    a, b = 2 * math.pi / 100, 2 * math.pi / 0.1
    spatial = quad(lambda om: spatial_psd(om, sd0) * tyre_filter(om, length), a, b, limit=400)[0]
    temporal = quad(
        lambda w: temporal_psd(w, speed_kmh, sd0, 2.0, length), v * a, v * b, limit=400
    )[0]
    assert temporal == pytest.approx(spatial, rel=1e-8)


def test_tyre_filter_is_contact_patch_average() -> None:
    """|H_f|^2 equals the squared gain of the moving average over 2 l_op."""
    patch = 0.2
    for om in (0.5, 10.0, 40.0):
        x = np.linspace(-patch / 2, patch / 2, 20001)
        avg = np.trapezoid(np.exp(1j * om * x), x) / patch
        assert tyre_filter(om, patch) == pytest.approx(abs(avg) ** 2, rel=1e-6)
    assert tyre_filter(3.0, 0.0) == 1.0


def test_symbolic_and_numeric_match_the_closed_form() -> None:
    """S_zeta(omega) = S_d0 (omega / v)^-w / v * sinc^2(omega l / 2v), Omega0 = 1 rad/m.

    rel 1e-12: rounding only (at omega = 1e-5 rad/s the sinc argument is 8e-8, where
    the symbolic branch's series 1 - x^2/6 is exact to x^4/120 ~ 1e-31).
    """
    v, sd0, waviness, length = 12.0, 4e-6, 2.0, 0.2
    w = ca.SX.sym("w")
    f = ca.Function("f", [w], [temporal_psd(w, 3.6 * v, sd0, waviness, length)])
    for x in (1e-5, 0.7, 30.0, 300.0):
        arg = x * length / (2 * v)
        ref = sd0 * (x / v) ** (-waviness) / v * (math.sin(arg) / arg) ** 2
        assert float(f(x)) == pytest.approx(ref, rel=1e-12)
        assert temporal_psd(x, 3.6 * v, sd0, waviness, length) == pytest.approx(ref, rel=1e-12)


def test_band_limits_both_apply() -> None:
    road = Road.iso("C")
    lo, hi = spatial_band(road, 30.0)
    assert lo == pytest.approx(2 * math.pi / 100)
    assert hi == pytest.approx(2 * math.pi * 80 / (30 / 3.6))  # 80 Hz binds at 30 km/h
    assert temporal_band(road, 30.0)[1] == pytest.approx(2 * math.pi * 80)
    lo, hi = spatial_band(road, 3.6)
    assert hi == pytest.approx(2 * math.pi / 0.1)  # 0.1 m binds at 3.6 km/h


def test_height_variance_closed_form() -> None:
    """w = 2, no filter: int sd0 Omega^-2 dOmega = sd0 (1/a - 1/b)."""
    road = Road.iso("B")
    a, b = spatial_band(road, 3.6)
    assert height_variance(road, 3.6) == pytest.approx(road.sd0 * (1 / a - 1 / b), rel=1e-9)
