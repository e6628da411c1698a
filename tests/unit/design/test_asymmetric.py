"""Asymmetric damper: two-variable NLP over (gamma, r) against the 2-D grid."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from quartercar.design import optimize_asymmetric
from quartercar.design.asymmetric import _AsymmetricSigma, asymmetric_grid, damper_factors
from quartercar.errors import ParameterError
from quartercar.optimize import optimize, sweep
from quartercar.parameters import Road
from quartercar.plotting.design import plot_asymmetric
from quartercar.response import SimulatedModel, simulate
from quartercar.response.timedomain.jet import SigmaJet

WEIGHTS = (0.5, 0.5)


def test_damper_factors_keep_the_mean() -> None:
    for r in (0.25, 1.0, 3.0):
        kc, kr = damper_factors(r)
        assert kr / kc == pytest.approx(r) and (kc + kr) / 2 == pytest.approx(1.0)


@pytest.mark.parametrize(("cls", "speed"), [("C", 60.0), ("D", 90.0)])
def test_nlp_agrees_with_2d_grid(paper, cls: str, speed: float) -> None:
    road = Road.iso(cls, length=300.0)
    alone = replace(paper, study=replace(paper.study, speeds_kmh=(speed,)))  # this speed's WP
    opt, grid = optimize_asymmetric(alone, road, speed, WEIGHTS)
    assert opt.solver_status == "Solve_Succeeded" and opt.feasible
    i, j = grid.best()
    assert abs(opt.gamma - grid.gammas[i]) <= 0.02 + 1e-12
    assert abs(math.log(opt.ratio / grid.ratios[j])) <= math.log(4.0) / 4 + 1e-12
    assert opt.Qz >= grid.qz[i, j] - 1e-6
    assert opt.Qz >= opt.Qz_symmetric - 1e-6  # the symmetric damper is a special case
    assert opt.agrees_with_grid
    assert opt.travel_margin >= -1e-9
    if cls == "D":  # the travel constraint holds this optimum
        assert abs(opt.travel_margin) < 1e-6
    # the symmetric restriction is the one-variable problem of quartercar.optimize
    model = SimulatedModel(paper)
    res = sweep(model, roads=[road], speeds_kmh=[speed])
    (one,) = optimize(model, res, [WEIGHTS], None)
    assert opt.gamma_symmetric == pytest.approx(one.gamma, abs=1e-5)
    assert opt.Qz_symmetric == pytest.approx(one.Qz, abs=1e-5)
    ax = plot_asymmetric(grid, opt)
    assert ax.get_yscale() == "log"


def test_gradient_in_gamma_and_ratio(paper) -> None:
    road = Road.iso("C", length=300.0)
    fn = _AsymmetricSigma(SigmaJet(paper, road, 60.0))
    x = np.array([0.3, math.log(1.7)])
    sig, jac = fn.values(x)

    def sim(gamma: float, s: float) -> np.ndarray:
        kc, kr = damper_factors(math.exp(s))
        nl = replace(paper.nonlinear, compression_factor=kc, rebound_factor=kr)
        return simulate(_with_nonlinear(paper, nl), road, 60.0, gamma).sigmas

    assert np.allclose(sig, sim(*x), rtol=1e-12)
    h = 1e-5
    fd = np.column_stack(
        [
            (sim(x[0] + h, x[1]) - sim(x[0] - h, x[1])) / (2 * h),
            (sim(x[0], x[1] + h) - sim(x[0], x[1] - h)) / (2 * h),
        ]
    )
    assert np.allclose(jac, fd, rtol=1e-5)


def test_grid_holds_the_symmetric_damper(paper) -> None:
    coarse = paper.updated({"study.gamma_step": 0.1})
    road = Road.iso("B", length=300.0)
    grid = asymmetric_grid(coarse, road, 30.0, WEIGHTS, n_ratio=5)
    assert grid.ratios[2] == 1.0 and grid.ratios[0] == pytest.approx(0.25)
    sym = simulate(paper, road, 30.0, 0.3).sigmas
    assert np.allclose(grid.sigma[2, 2], sym, rtol=1e-12)
    dom = asymmetric_grid(coarse, road, 30.0, WEIGHTS, n_ratio=5, normalisation_mode="domain")
    assert dom.norm.sigma_a_max == pytest.approx(grid.sigma[:, :, 0].max())


def test_qz_shifts_run_over_the_study_speeds(paper) -> None:
    """At r = 1 the grid's Qz is the one-variable Qz of a sweep over the same speeds."""
    from quartercar.criteria import qz_grid

    params = paper.updated({"study.gamma_step": 0.1, "study.speeds_kmh": (30.0, 90.0)})
    road = Road.iso("D", length=300.0)
    res = sweep(SimulatedModel(params), roads=[road])
    reference = qz_grid(res, [WEIGHTS])[0, :, 0]  # (n_speeds, n_gamma)
    for j, speed in enumerate(params.study.speeds_kmh):
        grid = asymmetric_grid(params, road, speed, WEIGHTS, n_ratio=3)
        assert np.allclose(grid.qz[:, 1], reference[j], rtol=1e-10)
    one_speed = params.updated({"study.speeds_kmh": (30.0,)})
    alone = asymmetric_grid(one_speed, road, 30.0, WEIGHTS, n_ratio=3)
    assert alone.norm.shift_a >= grid.norm.shift_a  # fewer speeds, a larger (or equal) shift


def test_bad_ratio_bounds(paper) -> None:
    with pytest.raises(ParameterError, match="ratio_bounds"):
        asymmetric_grid(paper, Road.iso("B", length=300.0), 30.0, WEIGHTS, ratio_bounds=(2, 4))


def _with_nonlinear(params, nonlinear):
    """``params`` whose vehicle has the non-linear characteristics ``nonlinear``."""
    return replace(params, vehicle=params.vehicle.with_nonlinear(nonlinear))
