"""Design studies: Pareto front, friction sweep and optimum spread machinery."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from dataclasses import replace

import numpy as np
import pytest

from quartercar.design import friction_sweep, optimum_spread, pareto_front
from quartercar.errors import ParameterError
from quartercar.parameters import Road
from quartercar.plotting.design import plot_friction_sweep, plot_pareto, plot_spread
from quartercar.response import LinearSpectral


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


def _linear_factory(params, friction=None, length=None):
    del friction, length
    return LinearSpectral(params)


def test_friction_sweep_shapes_and_executor_invariance(paper) -> None:
    study = replace(paper.study, speeds_kmh=(30.0, 90.0), roads=("B", "D"))
    serial = friction_sweep(_linear_factory, paper, [0.0, 150.0], study=study)
    with ProcessPoolExecutor(2) as ex:
        parallel = friction_sweep(_linear_factory, paper, [0.0, 150.0], study=study, executor=ex)
    with ThreadPoolExecutor(2) as ex, pytest.raises(ParameterError, match="thread-safe"):
        friction_sweep(_linear_factory, paper, [0.0, 150.0], study=study, executor=ex)
    assert serial.gamma.shape == (2, 2, 2)
    np.testing.assert_array_equal(serial.gamma, parallel.gamma)
    assert len(plot_friction_sweep(serial)) == 2
    with pytest.raises(ParameterError, match="frictions"):
        friction_sweep(_linear_factory, paper, [-1.0])


def test_spread_statistics(paper) -> None:
    spread = optimum_spread(
        _linear_factory, paper, Road.iso("C"), 60.0, [500.0, 1000.0], n_realisations=3
    )
    # the linear spectral model has no realisation noise: zero spread
    assert spread.gammas.shape == (2, 3)
    np.testing.assert_allclose(spread.std, 0.0, atol=1e-12)
    np.testing.assert_allclose(spread.interval[:, 0], spread.mean)
    assert plot_spread(spread) is not None
    with pytest.raises(ParameterError, match="n_realisations"):
        optimum_spread(_linear_factory, paper, Road.iso("C"), 60.0, [500.0], n_realisations=1)
