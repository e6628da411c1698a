"""Design studies: Pareto front, friction sweep and optimum spread machinery."""

from __future__ import annotations

import functools
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest
from scipy import stats

from quartercar.design import friction_sweep, optimum_spread, pareto_front
from quartercar.errors import ParameterError
from quartercar.optimize import optimize, sweep
from quartercar.parameters import Road
from quartercar.plotting.design import plot_friction_sweep, plot_pareto
from quartercar.response import LinearSpectral, make_model


def test_pareto_front_is_a_trade_off(paper) -> None:
    front = pareto_front(LinearSpectral(paper), Road.iso("C"), 60.0, n_weights=6)
    assert len(front.optima) == 6
    sa = [o.sigma_a for o in front.optima]
    sf = [o.sigma_F for o in front.optima]
    # more weight on comfort (w_k up) -> less sigma_a, more sigma_F
    assert np.all(np.diff(sa) < 0) and np.all(np.diff(sf) > 0)
    # every optimum is non-dominated by the traced grid
    for o in front.optima:
        dominated = (front.sigma_a < o.sigma_a - 1e-12) & (front.sigma_F < o.sigma_F - 1e-9)
        assert not dominated.any()
    assert len(plot_pareto([front]).lines) >= 2


#: Short roads and a coarse grid keep the non-linear runs below a second each.
SHORT = 150.0


def _short(paper):
    """The paper case on short roads B and D at 30 and 90 km/h, on a coarse grid."""
    return paper.updated(
        {
            "study.speeds_kmh": (30.0, 90.0),
            "study.roads": ("B", "D"),
            "study.gamma_step": 0.1,
            "road.length": SHORT,
        }
    )


def test_friction_sweep_honours_friction_and_is_executor_invariant(paper) -> None:
    params = _short(paper)
    factory = functools.partial(make_model, "nonlinear")
    serial = friction_sweep(factory, params, [0.0, 150.0])
    with ProcessPoolExecutor(2) as ex:
        parallel = friction_sweep(factory, params, [0.0, 150.0], executor=ex)
    with ThreadPoolExecutor(2) as ex, pytest.raises(ParameterError, match="thread-safe"):
        friction_sweep(factory, params, [0.0, 150.0], executor=ex)
    assert serial.gamma.shape == (2, 2, 2)
    np.testing.assert_array_equal(serial.gamma, parallel.gamma)
    # each row is the optimum of a model built with that friction: the same as optimize()
    for i, f_t in enumerate(serial.friction):
        model = make_model("nonlinear", params.updated({"nonlinear.friction": float(f_t)}))
        res = sweep(model, roads=[params.study.roads[0]], speeds_kmh=[30.0])
        (opt,) = optimize(model, res, [(0.5, 0.5)])
        assert serial.gamma[i, 0, 0] == pytest.approx(opt.gamma, abs=1e-9)
    # dry friction damps the suspension: less viscous damping is optimal on the smooth road
    assert serial.gamma[1, 0, 0] < serial.gamma[0, 0, 0]
    axes = plot_friction_sweep(serial)
    assert len(axes) == 2 and all(len(ax.lines) >= 2 for ax in axes)
    with pytest.raises(ParameterError, match="frictions"):
        friction_sweep(factory, params, [-1.0])


def test_spread_statistics_are_student_t_intervals(paper) -> None:
    params = paper.updated({"study.gamma_step": 0.05})
    factory = functools.partial(make_model, "nonlinear")
    n = 4
    spread = optimum_spread(
        factory, params, Road.iso("C"), 60.0, [SHORT, 2 * SHORT], n_realisations=n
    )
    g = spread.gammas
    assert g.shape == (2, n)
    assert np.all(g.std(axis=1) > 0)  # independent roads: the optimum scatters
    # every realisation is the optimum of its own road (seed first_seed + k)
    model = make_model("nonlinear", params)
    res = sweep(model, roads=[Road.iso("C", length=SHORT, seed=3)], speeds_kmh=[60.0])
    assert g[0, 2] == pytest.approx(optimize(model, res, [(0.5, 0.5)])[0].gamma, abs=1e-9)
    # the intervals, from scipy's Student t and the textbook formulas
    mean, sd = g.mean(axis=1), g.std(axis=1, ddof=1)
    q = stats.t.ppf(0.975, df=n - 1)
    np.testing.assert_allclose(spread.mean, mean)
    np.testing.assert_allclose(spread.std, sd)
    np.testing.assert_allclose(spread.ci_mean[:, 1] - spread.ci_mean[:, 0], 2 * q * sd / np.sqrt(n))
    np.testing.assert_allclose(
        spread.interval[:, 1] - spread.interval[:, 0], 2 * q * sd * np.sqrt(1 + 1 / n)
    )
    np.testing.assert_allclose(spread.ci_mean.mean(axis=1), mean)
    lo, hi = stats.t.interval(0.95, df=n - 1, loc=mean, scale=sd / np.sqrt(n))
    np.testing.assert_allclose(spread.ci_mean, np.column_stack([lo, hi]))
    (ax,) = spread.plot().axes  # plot() gives the figure
    # the interval (below and above the CI) and the CI; n scatters + mean
    assert len(ax.collections) == 3 and len(ax.lines) == n + 1
    with pytest.raises(ParameterError, match="n_realisations"):
        optimum_spread(factory, paper, Road.iso("C"), 60.0, [500.0], n_realisations=1)
