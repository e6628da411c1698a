"""The friction and confidence studies resume from a checkpoint: the cases a
run kept are taken by a rerun of the same inputs, with the same numbers."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from quartercar.design.friction import friction_sweep
from quartercar.design.spread import optimum_spread
from quartercar.io import Checkpoint
from quartercar.parallel import run_kept
from quartercar.parameters.assumed import paper_case
from quartercar.response.factory import make_model

INPUTS = {"test": "resume"}


def _params():
    return paper_case().updated(
        {
            "study.roads": ("C",),
            "study.speeds_kmh": (60.0,),
            "road.length": 250.0,
            "study.gamma_step": 0.1,
        }
    )


def test_friction_sweep_resumes_with_the_same_numbers(tmp_path) -> None:
    factory = functools.partial(make_model, "nonlinear")
    params = _params()
    clean = friction_sweep(factory, params, [0.0, 100.0])
    first = Checkpoint(tmp_path, INPUTS)
    friction_sweep(factory, params, [0.0, 100.0], checkpoint=first)
    assert (first.asked, first.resumed) == (2, 0)
    again = Checkpoint(tmp_path, INPUTS)
    resumed = friction_sweep(factory, params, [0.0, 100.0], checkpoint=again)
    assert again.resumed == 2
    np.testing.assert_array_equal(resumed.gamma, clean.gamma)
    np.testing.assert_array_equal(resumed.gamma_grid, clean.gamma_grid)
    assert resumed.c1kr == clean.c1kr


def test_confidence_resumes_with_the_same_numbers(tmp_path) -> None:
    factory = functools.partial(make_model, "nonlinear")
    params = _params()
    road = params.study.roads[0]
    args = (factory, params, road, 60.0, [250.0], 2, (0.5, 0.5))
    clean = optimum_spread(*args)
    optimum_spread(*args, checkpoint=Checkpoint(tmp_path, INPUTS))
    again = Checkpoint(tmp_path, INPUTS)
    resumed = optimum_spread(*args, checkpoint=again)
    assert again.resumed == 2
    assert resumed.to_dict() == clean.to_dict()


_CODEC = (lambda x: {"x": np.array(x)}, lambda d: float(d["x"]))


def _square_or_stop(x: float) -> float:
    if x < 0:
        raise KeyboardInterrupt
    return x * x


def test_an_interrupt_keeps_the_tasks_finished_before_it(tmp_path) -> None:
    kept = Checkpoint(tmp_path, INPUTS)
    with pytest.raises(KeyboardInterrupt):
        run_kept(_square_or_stop, [1.0, 2.0, -1.0, 3.0], None, kept, _CODEC)
    again = Checkpoint(tmp_path, INPUTS)
    assert run_kept(_square_or_stop, [1.0, 2.0, 5.0, 3.0], None, again, _CODEC) == [
        1.0,
        4.0,
        25.0,
        9.0,
    ]
    assert again.resumed == 2  # tasks 0 and 1; 2 and 3 run now


def test_asymmetric_grid_resumes_with_the_same_numbers(tmp_path) -> None:
    from quartercar.design.asymmetric import asymmetric_grid

    params = _params()
    road = params.study.roads[0]
    args = (params, road, 60.0, (0.5, 0.5), (0.5, 2.0), 3)
    clean = asymmetric_grid(*args)
    asymmetric_grid(*args, checkpoint=Checkpoint(tmp_path, INPUTS))
    next(tmp_path.rglob("ratio-1.npz")).unlink()  # as if interrupted there
    again = Checkpoint(tmp_path, INPUTS)
    resumed = asymmetric_grid(*args, checkpoint=again)
    assert (again.asked, again.resumed) == (3, 2)
    np.testing.assert_array_equal(resumed.sigma, clean.sigma)
    np.testing.assert_array_equal(resumed.qz, clean.qz)
