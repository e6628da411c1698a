"""A measured profile is simulated whole: the run settles on a flat lead-in
before the profile's first sample, so an early bump counts as much as a late one."""

from __future__ import annotations

import numpy as np
import pytest

from quartercar.response import simulate
from quartercar.road import RoadProfile

SPEED = 30.0  # km/h
LENGTH = 600.0  # m
SPACING = 0.05  # m


def _bump_profile(tmp_path, at: float) -> RoadProfile:
    """A flat 600 m profile with a 70 mm, 1 m long cosine bump starting at ``at`` m."""
    x = np.arange(0.0, LENGTH + SPACING / 2, SPACING)
    s = (x - at) / 1.0
    h = np.where((s > 0) & (s < 1), 0.035 * (1 - np.cos(2 * np.pi * s)), 0.0)
    path = tmp_path / f"bump_{at:g}.csv"
    np.savetxt(path, np.column_stack([x, h]), delimiter=",", header="distance,height",
               comments="")  # fmt: skip
    return RoadProfile.from_file(path)


def test_an_early_bump_counts_as_much_as_a_late_one(paper, tmp_path) -> None:
    early = simulate(paper, _bump_profile(tmp_path, 50.0), SPEED)
    late = simulate(paper, _bump_profile(tmp_path, 400.0), SPEED)
    # the whole profile is counted
    assert early.window_s == pytest.approx(LENGTH / (SPEED / 3.6), abs=2e-3)
    # Same bump, same flat surroundings, bump starts on the RK4 grid in both: the two
    # runs are the same response shifted in time, as long as the car is at rest when the
    # bump arrives. It starts at rest on the lead-in and has 6 s of flat road before the
    # early bump; the late bump's response has 24 s to decay before the end. Both decay
    # as exp(-zeta_1 omega_01 t) (body mode, gamma = 0.3: < 1e-4 after 6 s), so the VDV
    # (a fourth-power integral) agrees to far better than 1e-6.
    assert early.vdv == pytest.approx(late.vdv, rel=1e-6)
    assert early.sigma_a == pytest.approx(late.sigma_a, rel=1e-6)
    assert early.vdv > 1.0  # a 70 mm bump at 30 km/h is felt (about 3.5 m/s^1.75)
