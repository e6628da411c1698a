"""Full-length step halving: the default RK4 step is converged (slow: ``-m slow``).

The quick check in ``test_simulate.py`` uses 600 m roads; this one runs the
default road length of the studies on every road of the paper, at its lowest
and highest speed, over the gamma domain.
"""

from __future__ import annotations

import numpy as np
import pytest

from quartercar.parameters import paper_case
from quartercar.parameters.settings import DEFAULT_DT, Settings
from quartercar.response import simulate

pytestmark = pytest.mark.slow

#: The convergence criterion of the default step (``graph.py``): 0.5 %.
CRITERION = 5e-3


@pytest.mark.parametrize("cls", ["B", "C", "D"])
@pytest.mark.parametrize("speed", [30.0, 120.0])
def test_halving_dt_on_full_length_roads(cls: str, speed: float) -> None:
    params = paper_case()
    road = params.study.roads[0].with_class(cls)  # the studies' default length
    assert road.length == params.study.roads[0].length
    for gamma in (0.1, 0.3, 0.6):
        a = simulate(params, road, speed, gamma).sigmas
        b = simulate(params, road, speed, gamma, settings=Settings(dt=DEFAULT_DT / 2)).sigmas
        assert np.all(np.abs(a / b - 1) < CRITERION), (cls, speed, gamma, a / b - 1)
