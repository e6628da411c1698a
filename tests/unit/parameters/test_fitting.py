"""Polynomial fits of measured spring and tyre characteristics."""

from __future__ import annotations

import numpy as np
import pytest

from quartercar.errors import ParameterError
from quartercar.parameters import NonlinearParams, fit_spring, fit_tyre


def test_spring_fit_recovers_exact_polynomial(paper) -> None:
    veh, nl = paper.vehicle, paper.nonlinear
    s = np.linspace(-0.08, 0.08, 41)
    a2, a3, a4, a5 = nl.spring_coeffs
    f = veh.m1 * veh.g + veh.k1 * s + a2 * s**2 + a3 * s**3 + a4 * s**4 + a5 * s**5
    fit = fit_spring(s, f, veh.m1, veh.k1, veh.g)
    np.testing.assert_allclose(fit.coeffs, nl.spring_coeffs, rtol=1e-6, atol=1e-3)
    assert fit.rms_error < 1e-6


def test_spring_fit_reports_noise() -> None:
    rng = np.random.default_rng(0)
    s = np.linspace(-0.05, 0.05, 200)
    f = 5000 + 4e4 * s + 1e6 * s**3 + rng.normal(0, 10.0, s.size)
    fit = fit_spring(s, f, 5000 / 9.81, 4e4)
    assert 8.0 < fit.rms_error < 12.0  # the noise level, less the 4 fitted dof
    assert fit.max_error >= fit.rms_error


def test_tyre_fit_gives_consistent_parameters(paper) -> None:
    veh, nl = paper.vehicle, paper.nonlinear
    b1, b2, b3 = nl.tyre_coeffs(veh)
    d = np.linspace(0.002, 0.07, 30)
    f = b1 * d + b2 * d**2 + b3 * d**3
    fit = fit_tyre(d, f, (veh.m1 + veh.m2) * veh.g)
    np.testing.assert_allclose(fit.coeffs, (b1, b2, b3), rtol=1e-8)
    assert fit.static_deflection == pytest.approx(nl.tyre_static_deflection, rel=1e-9)
    assert fit.stiffness == pytest.approx(veh.k2, rel=1e-9)
    # the fitted values reproduce the characteristic through NonlinearParams
    again = NonlinearParams(tyre_b3=fit.coeffs[2], tyre_static_deflection=fit.static_deflection)
    np.testing.assert_allclose(again.tyre_coeffs(veh), fit.coeffs, rtol=1e-6)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: fit_spring([0, 1], [1, 2], 500, 4e4), "at least 4 points"),
        (lambda: fit_spring([0, 1, 2, np.nan], [1, 2, 3, 4], 500, 4e4), "finite"),
        (lambda: fit_spring([0, 1, 2], [1, 2], 500, 4e4), "equal length"),
        (lambda: fit_tyre([0.01, -0.01, 0.02], [1, 2, 3], 6000), "positive"),
        (lambda: fit_tyre([0.01, 0.02, 0.03], [10, 20, 30], 6000), "outside the measured"),
        (lambda: fit_spring([0.1] * 5, [1, 2, 3, 4, 5], 500, 4e4), "do not determine"),
    ],
)
def test_bad_fit_input(call, match) -> None:
    with pytest.raises(ParameterError, match=match):
        call()
