"""A measured profile goes through the same sweep and NLP as a random road: the
optimum on a realisation written out to a file equals the optimum on the
realisation itself."""

from __future__ import annotations

import numpy as np
import pytest

from quartercar.optimize import optimize, sweep
from quartercar.parameters import Road
from quartercar.parameters.settings import DEFAULT_SETTLE
from quartercar.response import SimulatedModel, make_model
from quartercar.road import RoadProfile, random_profile

SPEED = 60.0


def test_optimum_on_a_written_realisation_equals_the_realisation(paper, tmp_path) -> None:
    v = SPEED / 3.6
    road = Road.iso("C", length=300.0, seed=5)
    realisation = random_profile(road, SPEED, paper.vehicle.contact_length)
    # the random road's run starts DEFAULT_SETTLE s before its origin and counts one
    # period; a measured profile settles on its first part: write out exactly that road
    dx = float(np.diff(realisation.spline.x[:2])[0])
    x = np.arange(-DEFAULT_SETTLE * v, road.length + dx / 2, dx)
    path = tmp_path / "track.csv"
    np.savetxt(path, np.column_stack([x - x[0], realisation.height(x)]), delimiter=",",
               header="distance, height", comments="")  # fmt: skip
    measured = RoadProfile.from_file(path)
    assert not measured.periodic and measured.length == pytest.approx(x[-1] - x[0])

    # the linear model simulates a measured road too; the two roads differ only by
    # the splines' end conditions and the file's mean height (1e-7 of the sigma's)
    for model in (make_model("nonlinear", paper), SimulatedModel(paper, "linear")):
        on_road = sweep(model, roads=[realisation], speeds_kmh=[SPEED])
        on_file = sweep(model, roads=[measured], speeds_kmh=[SPEED])
        np.testing.assert_allclose(on_file.sigma, on_road.sigma, rtol=1e-5)
        (a,) = optimize(model, on_road, weights=[(0.5, 0.5)])
        (b,) = optimize(model, on_file, weights=[(0.5, 0.5)])
        assert b.gamma == pytest.approx(a.gamma, abs=1e-6), model.name
        assert b.gamma_grid == a.gamma_grid
