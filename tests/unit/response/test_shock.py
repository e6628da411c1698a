"""Shock metrics: closed forms on a sine, ISO 2631-1's crest-factor note, and
the W_k-weighted metrics against weighting the unweighted trace afterwards."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from quartercar.errors import ParameterError
from quartercar.models.iso2631 import wk_state_space
from quartercar.parameters import Road
from quartercar.parameters.settings import Settings
from quartercar.response.shock import crest_factor_note, running_rms, shock_metrics
from quartercar.response.timedomain.run import SimulationResult, simulate
from quartercar.units import UNITS


@pytest.mark.parametrize(("amplitude", "period", "periods"), [(1.0, 0.2, 50), (2.5, 0.5, 24)])
def test_sine_has_the_closed_form_metrics(amplitude: float, period: float, periods: int) -> None:
    dt = 1e-3  # a quarter period is a whole number of steps: the peak is sampled
    n = round(periods * period / dt)
    t = np.arange(n) * dt
    a = amplitude * np.sin(2 * math.pi * t / period)
    m = shock_metrics(a, dt)
    duration = n * dt
    assert m.window_s == pytest.approx(duration, rel=1e-12)
    assert m.crest_factor == pytest.approx(math.sqrt(2), rel=1e-12)
    assert m.rms == pytest.approx(amplitude / math.sqrt(2), rel=1e-12)
    # 1 s holds whole half-periods: the running RMS is constant
    assert m.mtvv == pytest.approx(amplitude / math.sqrt(2), rel=1e-12)
    assert m.vdv == pytest.approx(amplitude * (3 * duration / 8) ** 0.25, rel=1e-12)


def test_running_rms_sees_a_transient_that_the_rms_averages_away() -> None:
    dt = 1e-2
    a = np.zeros(2000)
    a[1000:1005] = 4.0  # a 0.05 s shock in 20 s
    run = running_rms(a, dt)
    assert run.size == a.size - 100 + 1
    assert run.max() == pytest.approx(4.0 * math.sqrt(0.05), rel=1e-12)
    m = shock_metrics(a, dt)
    assert m.mtvv == pytest.approx(run.max())
    assert m.crest_factor == pytest.approx(4.0 / m.rms)
    assert m.crest_factor > 9
    short = shock_metrics(np.ones(10), dt)  # shorter than 1 s: the record's RMS
    assert short.mtvv == pytest.approx(1.0)
    with pytest.raises(ParameterError):
        shock_metrics(np.zeros(0), dt)


def test_crest_factor_note_above_nine() -> None:
    assert crest_factor_note(9.0) is None
    note = crest_factor_note(12.3)
    assert "12.3" in note and "ISO 2631-1" in note and "under-states" in note
    res = SimulationResult(1.0, 1.0, 1.0, 0.0, 1.0, 10, 0.002, 0.0, crest_factor=12.3)
    assert res.notes == [note]
    assert res.to_dict()["notes"] == [note]
    quiet = SimulationResult(1.0, 1.0, 1.0, 0.0, 1.0, 10, 0.002, 0.0, crest_factor=3.0)
    assert quiet.to_dict()["notes"] == []
    for key in ("vdv", "mtvv", "crest_factor", "window_s"):
        assert key in UNITS
    assert UNITS["vdv"] == "m/s^1.75"


def test_weighted_metrics_agree_with_weighting_the_trace_afterwards(paper) -> None:
    road = Road.iso("C", length=300.0, seed=7)
    # from rest (no settling), so the filter applied afterwards starts as the one inside
    plain = simulate(paper, road, 60.0, 0.3, settings=Settings(settle=0.0), trace=True)
    weighted = simulate(
        paper,
        road,
        60.0,
        0.3,
        settings=Settings(settle=0.0, weighting="iso2631"),
        trace=True,
    )
    assert weighted.trace.weighted and not plain.trace.weighted
    _, after, _ = signal.lsim(wk_state_space(), plain.trace.body_acceleration, plain.trace.t)
    ref = shock_metrics(after, plain.dt)
    # differences are the discretisation (RK4 stages vs a first-order hold), O(dt^2)
    assert weighted.vdv == pytest.approx(ref.vdv, rel=2e-3)
    assert weighted.mtvv == pytest.approx(ref.mtvv, rel=2e-3)
    assert weighted.crest_factor == pytest.approx(ref.crest_factor, rel=2e-3)
    assert weighted.sigma_a == pytest.approx(np.std(after), rel=2e-3)
    # and the weighting matters: the unweighted metrics differ by far more
    assert abs(plain.vdv / weighted.vdv - 1) > 0.05
