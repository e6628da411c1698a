"""ISO 2631-1 W_k weighting: tabulated values and the weighted sigma_a."""

from __future__ import annotations

import math

import numpy as np
import pytest

from quartercar.models import wk_gain
from quartercar.models.iso2631 import WK_PARAMETERS
from quartercar.parameters import Road
from quartercar.response.spectral import spectral_sigmas


@pytest.mark.parametrize(("f", "expected"), [(0.5, 0.418), (1.0, 0.482), (6.3, 1.054)])
def test_wk_matches_tabulated_values(f: float, expected: float) -> None:
    assert float(wk_gain(f)) == pytest.approx(expected, abs=1.5e-3)


def test_wk_against_polynomial_form() -> None:
    """Compare with the standard's transfer function evaluated by numpy polyval."""
    p = WK_PARAMETERS
    w = {k: 2 * math.pi * p["f" + k] for k in "123456"}
    f = np.logspace(-1, 2, 50)
    s = 2j * math.pi * f
    hh = s**2 / (s**2 + s * w["1"] / p["Q1"] + w["1"] ** 2)
    hl = w["2"] ** 2 / (s**2 + s * w["2"] / p["Q2"] + w["2"] ** 2)
    ht = (1 + s / w["3"]) / (1 + s / (p["Q4"] * w["4"]) + (s / w["4"]) ** 2)
    hs = (s**2 + s * w["5"] / p["Q5"] + w["5"] ** 2) / (s**2 + s * w["6"] / p["Q6"] + w["6"] ** 2)
    np.testing.assert_allclose(wk_gain(f), np.abs(hh * hl * ht * hs), rtol=1e-12)


def test_weighted_sigma_a_by_independent_quadrature(paper) -> None:
    """Weighted sigma_a equals a dense trapezoid integral with numpy's complex solve."""
    veh, road, v, gamma = paper.vehicle, Road.iso("C"), 60 / 3.6, 0.3
    c1 = gamma * 8763.891
    got = spectral_sigmas(veh, road, 60.0, [gamma], weighting="iso2631")[0]
    plain = spectral_sigmas(veh, road, 60.0, [gamma])[0]
    w = np.geomspace(v * 2 * math.pi / 100, 2 * math.pi * 80, 400_000)
    om = w / v
    sz = road.sd0 * om**-2 * np.sinc(om * 0.1 / math.pi) ** 2 / v
    m = np.diag([veh.m1, veh.m2])
    c = np.array([[c1, -c1], [-c1, c1 + veh.c2]])
    k = np.array([[veh.k1, -veh.k1], [-veh.k1, veh.k1 + veh.k2]])
    z = -(w[:, None, None] ** 2) * m + 1j * w[:, None, None] * c + k
    rhs = np.stack([np.zeros_like(w), veh.k2 + 1j * w * veh.c2], axis=-1)[..., None]
    h1 = np.linalg.solve(z, rhs)[:, 0, 0]
    integrand = sz * np.abs(w**2 * h1) ** 2 * wk_gain(w / (2 * math.pi)) ** 2
    ref = math.sqrt(np.trapezoid(integrand, w))
    assert got[0] == pytest.approx(ref, rel=1e-4)
    assert got[1:] == pytest.approx(plain[1:], rel=1e-14)  # only sigma_a is weighted
    assert got[0] < plain[0]
