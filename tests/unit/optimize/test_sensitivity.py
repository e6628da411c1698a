"""AD + implicit-function-theorem sensitivities against re-solved optima."""

from __future__ import annotations

from dataclasses import replace

import pytest

from quartercar.optimize import optimize, optimum_sensitivity, sweep
from quartercar.parameters import Params, Road
from quartercar.plotting.design import plot_tornado
from quartercar.response import SENSITIVITY_PARAMS, LinearSpectral
from quartercar.response.spectral import spectral_sigmas

WEIGHTS = (0.5, 0.5)


def _resolve(params: Params, road: Road, speed: float, travel_limit: float) -> float:
    model = LinearSpectral(params)
    res = sweep(model, roads=[road], speeds_kmh=[speed])
    return optimize(model, res, [WEIGHTS], travel_limit)[0].gamma


def _perturbed(params: Params, road: Road, speed: float, name: str, value: float):
    if name == "speed_kmh":
        return params, road, value
    if name == "sd0":
        return params, replace(road, sd0=value), speed
    return replace(params, vehicle=replace(params.vehicle, **{name: value})), road, speed


def _fd(params: Params, road: Road, speed: float, name: str, base: float, r_zg: float) -> float:
    h = 1e-3 * base
    up = _resolve(*_perturbed(params, road, speed, name, base + h), r_zg)
    dn = _resolve(*_perturbed(params, road, speed, name, base - h), r_zg)
    return (up - dn) / (2 * h)


@pytest.mark.parametrize("condition", ["interior", "travel constraint"])
def test_linear_sensitivity_matches_finite_differences(paper, condition: str) -> None:
    road, speed = Road.iso("D"), 90.0
    if condition == "interior":
        r_zg = 10.0  # constraint far away
    else:  # r_zg = 6 sigma_uz(0.4): the constraint holds the optimum at gamma = 0.4
        r_zg = 6 * spectral_sigmas(paper.vehicle, road, speed, [0.4])[0][2]
    sens = optimum_sensitivity(LinearSpectral(paper), road, speed, WEIGHTS, travel_limit=r_zg)
    assert sens.condition == condition
    assert set(sens.d_gamma_d) == set(SENSITIVITY_PARAMS)
    assert sens.d_gamma_d["friction"] == 0.0  # no friction in the linear model
    for name in ("m1", "m2", "k1", "k2", "c2", "contact_length", "speed_kmh"):
        base = speed if name == "speed_kmh" else getattr(paper.vehicle, name)
        fd = _fd(paper, road, speed, name, base, r_zg)
        assert sens.d_gamma_d[name] == pytest.approx(fd, rel=1e-3, abs=1e-9 / base), name
        assert sens.elasticity[name] == pytest.approx(base * fd / sens.gamma, rel=1e-3, abs=1e-6)


def test_roughness_does_not_move_the_linear_optimum(paper) -> None:
    """sigma ~ sqrt(sd0) cancels in the normalised Qz: d gamma*/d sd0 = 0."""
    sens = optimum_sensitivity(LinearSpectral(paper), Road.iso("C"), 60.0, WEIGHTS)
    assert sens.condition == "interior"
    assert abs(sens.elasticity["sd0"]) < 1e-9


def test_bound_optimum_has_zero_sensitivity(paper) -> None:
    # w_k = 1 (comfort only) on a domain ending below the comfort optimum
    params = paper.updated(
        {"study.gamma_min": 0.02, "study.gamma_max": 0.1, "study.gamma_step": 0.02}
    )
    sens = optimum_sensitivity(LinearSpectral(params), Road.iso("C"), 60.0, (0.0, 1.0))
    assert sens.condition == "bound"
    assert all(v == 0.0 for v in sens.d_gamma_d.values())


def test_tornado_plot(paper) -> None:
    sens = optimum_sensitivity(LinearSpectral(paper), Road.iso("B"), 30.0, WEIGHTS)
    ax = plot_tornado(sens)
    assert len(ax.patches) == len(SENSITIVITY_PARAMS)
