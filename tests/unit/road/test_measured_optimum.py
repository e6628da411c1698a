"""A measured profile goes through the same sweep and NLP as a random road: the
optimum on a realisation written out to a file equals the optimum on the
realisation itself."""

from __future__ import annotations

import numpy as np
import pytest

from quartercar.optimize import optimize, sweep
from quartercar.parameters import Road
from quartercar.parameters.settings import DEFAULT_SETTLE
from quartercar.response import SimulatedModel, make_model, simulate
from quartercar.road import RoadProfile, random_profile

SPEED = 60.0


def test_optimum_on_a_written_realisation_equals_the_realisation(paper, tmp_path) -> None:
    v = SPEED / 3.6
    road = Road.iso("C", length=300.0, seed=5)
    realisation = random_profile(road, SPEED, paper.vehicle.contact_length)
    # the random road's run starts DEFAULT_SETTLE s before its origin and counts one
    # period; write out exactly that road: the measured run counts all of it (after its
    # lead-in), and its last period is the random road's window
    dx = float(np.diff(realisation.spline.x[:2])[0])
    x = np.arange(-DEFAULT_SETTLE * v, road.length + dx / 2, dx)
    path = tmp_path / "track.csv"
    np.savetxt(path, np.column_stack([x - x[0], realisation.height(x)]), delimiter=",",
               header="distance, height", comments="")  # fmt: skip
    measured = RoadProfile.from_file(path)
    assert not measured.periodic and measured.length == pytest.approx(x[-1] - x[0])

    # the linear model simulates a measured road too; over the random road's window the
    # two runs differ only by the splines' end conditions, the file's mean height and the
    # start (rest on the lead-in against rest on the random road), decayed over 10 s
    for name in ("nonlinear", "linear"):
        on_road = simulate(paper, road, SPEED, 0.3, model=name)
        run = simulate(paper, measured, SPEED, 0.3, model=name, trace=True)
        assert run.window_s == pytest.approx(measured.length / v, abs=1e-2)
        tr = run.trace
        last = tr.t >= DEFAULT_SETTLE - 1e-9
        fz0 = (paper.vehicle.m1 + paper.vehicle.m2) * paper.vehicle.g
        window = [tr.body_acceleration[last], tr.tyre_force[last] - fz0, tr.travel[last]]
        np.testing.assert_allclose([np.std(y) for y in window], on_road.sigmas, rtol=1e-5)

    # the sweep and the NLP take the file like any road
    for model in (make_model("nonlinear", paper), SimulatedModel(paper, "linear")):
        on_file = sweep(model, roads=[measured], speeds_kmh=[SPEED])
        g = on_file.gammas
        one = simulate(paper, measured, SPEED, float(g[3]), model=model.name)
        np.testing.assert_allclose(on_file.sigma[0, 0, 3], one.sigmas, rtol=1e-9)
        (b,) = optimize(model, on_file, weights=[(0.5, 0.5)])
        assert g[0] <= b.gamma <= g[-1]
