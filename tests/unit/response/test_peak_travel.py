"""The simulated peak travel ``max |u1|``: the linear model's steady sine response
(closed form) and the trace of the non-linear model."""

from __future__ import annotations

import numpy as np
import pytest

from quartercar.models.linear import critical_damping
from quartercar.response import simulate
from quartercar.road import RoadProfile


def _write(tmp_path, x, h, name="p.csv"):
    path = tmp_path / name
    np.savetxt(path, np.column_stack([x, h]), delimiter=",", header="distance,height",
               comments="")  # fmt: skip
    return RoadProfile.from_file(path)


def test_peak_travel_of_a_sine_is_the_frequency_response(paper, tmp_path) -> None:
    speed, f, amp, gamma = 30.0, 3.0, 0.005, 0.3
    v = speed / 3.6
    x = np.arange(0.0, 600.0 + 1e-9, 0.02)
    ramp = np.clip(x / 150.0, 0.0, 1.0)
    envelope = ramp**2 * (3 - 2 * ramp)  # smooth: the response grows quasi-statically
    profile = _write(tmp_path, x, amp * envelope * np.sin(2 * np.pi * f / v * x))
    res = simulate(paper, profile, speed, gamma, model="linear")
    # closed form: (K - w^2 M + i w C) z = (k2 + i w c2) zeta, travel = z1 - z2
    veh = paper.vehicle
    c1 = gamma * float(critical_damping(veh.m1, veh.m2, veh.k1, veh.k2))
    w = 2 * np.pi * f
    M = np.diag([veh.m1, veh.m2])
    C = np.array([[c1, -c1], [-c1, c1 + veh.c2]])
    K = np.array([[veh.k1, -veh.k1], [-veh.k1, veh.k1 + veh.k2]])
    z = np.linalg.solve(K - w**2 * M + 1j * w * C, np.array([0, veh.k2 + 1j * w * veh.c2]))
    steady = amp * abs(z[0] - z[1])
    # errors: the peak sampled at 500 Hz (1 - cos(2 pi f dt / 2) = 1.8e-4), RK4 at
    # w dt = 0.04 (1e-6) and the envelope's slow growth (quasi-static, 150 m = 18 s
    # against the 1.2 Hz body mode): 1e-3
    assert res.peak_travel == pytest.approx(steady, rel=1e-3)


def test_peak_travel_is_the_traces_largest_travel(paper, tmp_path) -> None:
    x = np.arange(0.0, 300.0 + 1e-9, 0.05)
    s = x - 100.0
    h = np.where((s > 0) & (s < 1), 0.035 * (1 - np.cos(2 * np.pi * s)), 0.0)  # 70 mm bump
    res = simulate(paper, _write(tmp_path, x, h), 30.0, 0.3, trace=True)
    assert res.peak_travel == np.max(np.abs(res.trace.travel)) > 0.03
    assert res.to_dict()["peak_travel"] == res.peak_travel
