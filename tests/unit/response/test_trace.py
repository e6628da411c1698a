"""Time histories: the trace reproduces the run's statistics, decimation, the
linear model, and ``simulate --out`` / the refusals of the CLI."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from quartercar.cli import main
from quartercar.parameters import Road
from quartercar.parameters.settings import Settings
from quartercar.response.timedomain.run import simulate
from quartercar.response.timedomain.trace import TRACE_COLUMNS

ROAD = Road.iso("D", length=200.0, seed=11)


@pytest.fixture(scope="module")
def traced(paper):
    return simulate(paper, ROAD, 60.0, 0.3, trace=True)


def test_trace_reproduces_the_statistics_of_the_run(paper, traced) -> None:
    tr = traced.trace
    n = round(ROAD.length / (60.0 / 3.6 * traced.dt))
    assert len(tr) == n
    assert tr.t[0] == 0.0 and np.allclose(np.diff(tr.t), traced.dt)
    assert np.std(tr.body_acceleration) == pytest.approx(traced.sigma_a, rel=1e-9)
    assert np.std(tr.tyre_force) == pytest.approx(traced.sigma_F, rel=1e-9)
    assert np.std(tr.travel) == pytest.approx(traced.sigma_uz, rel=1e-9)
    assert tr.tyre_force.min() == pytest.approx(traced.min_tyre_force, rel=1e-12)
    assert np.allclose(tr.travel, tr.z1 - tr.z2, rtol=0, atol=1e-15)
    # the suspension velocity is the rate of the travel (central differences)
    rate = np.gradient(tr.travel, traced.dt)[1:-1]
    assert np.max(np.abs(rate - tr.suspension_velocity[1:-1])) < 0.02 * np.std(rate)
    # the same statistics as a run without trace, and its shock metrics are ISO 2631-1's
    # definitions evaluated on the trace: VDV = (int a^4 dt)^(1/4), MTVV the largest
    # 1 s running RMS (here by explicit windows, not cumulative sums), crest factor
    # peak / RMS; rel 1e-9 allows for the summation order (cumulative sums lose
    # ~eps * n digits over the n ~ 6000 samples)
    plain = simulate(paper, ROAD, 60.0, 0.3)
    assert plain.trace is None
    assert np.array_equal(plain.sigmas, traced.sigmas)
    a = tr.body_acceleration
    m = round(1.0 / traced.dt)
    windows = np.lib.stride_tricks.sliding_window_view(a, m)
    vdv = (traced.dt * np.sum(a**4)) ** 0.25
    mtvv = np.sqrt(np.mean(windows**2, axis=1)).max()
    crest = np.abs(a).max() / np.sqrt(np.mean(a**2))
    assert (plain.vdv, plain.mtvv, plain.crest_factor) == pytest.approx(
        (vdv, mtvv, crest), rel=1e-9
    )
    assert plain.window_s == pytest.approx(ROAD.length / (60.0 / 3.6), rel=1e-9)


def test_decimation_keeps_every_nth_row_and_the_metrics(paper, traced) -> None:
    thin = simulate(paper, ROAD, 60.0, 0.3, decimate=7)
    assert thin.trace.decimate == 7
    for attr in ("t", "zeta", "z1", "body_acceleration", "tyre_force"):
        assert np.array_equal(getattr(thin.trace, attr), getattr(traced.trace, attr)[::7])
    assert thin.vdv == traced.vdv and thin.mtvv == traced.mtvv


def test_linear_model_trace(paper) -> None:
    res = simulate(paper, ROAD, 60.0, 0.3, model="linear", trace=True)
    assert np.std(res.trace.body_acceleration) == pytest.approx(res.sigma_a, rel=1e-9)
    assert np.mean(res.trace.tyre_force) == pytest.approx(
        (paper.vehicle.m1 + paper.vehicle.m2) * paper.vehicle.g, rel=1e-3
    )


def test_gradient_and_trace_do_not_combine(paper) -> None:
    from quartercar.errors import ParameterError

    with pytest.raises(ParameterError, match="gradient"):
        simulate(paper, ROAD, 60.0, 0.3, gradient=True, trace=True)
    with pytest.raises(ParameterError, match="decimate"):
        simulate(paper, ROAD, 60.0, 0.3, decimate=0)


# --- the command line ----------------------------------------------------------


def _damper(tmp_path):
    path = tmp_path / "damper.csv"
    path.write_text("velocity_m_s, force_N\n-1.0,-3000\n-0.3,-1200\n0,0\n0.3,800\n1.0,1800\n")
    return path


def test_simulate_out_writes_trace_json_and_plot(tmp_path, capsys) -> None:
    out = tmp_path / "run"
    argv = ["simulate", "--road", "C", "--length", "120", "--out", str(out), "--decimate", "3"]
    code = main([*argv, "--damper-table", str(_damper(tmp_path)), "--comfort", "iso2631"])
    text, _ = capsys.readouterr()
    assert code == 0
    assert sorted(p.name for p in out.iterdir()) == ["simulate.json", "trace.csv", "trace.png"]
    with open(out / "trace.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == list(TRACE_COLUMNS)
    assert rows[0][:2] == ["t", "zeta"] and rows[0][-1] == "tyre_force"
    assert rows[1][:2] == ["s", "m"] and rows[1][-1] == "N"  # the units row
    t = np.array([float(r[0]) for r in rows[2:]])
    assert np.allclose(np.diff(t), 3 * 0.002)
    data = json.loads((out / "simulate.json").read_text())
    assert {"vdv", "mtvv", "crest_factor", "window_s", "notes"} <= data.keys()
    assert data["gamma"] is None and data["comfort"] == "iso2631"
    assert data["damper_table"].endswith("damper.csv")
    assert "vdv" in text and "wrote" in text


def test_simulate_json_has_the_shock_metrics(capsys) -> None:
    code = main(["simulate", "--road", "B", "--length", "120", "--json"])
    out, _ = capsys.readouterr()
    assert code == 0
    data = json.loads(out)
    assert data["window_s"] == pytest.approx(120 / (60 / 3.6), rel=1e-9)
    assert data["crest_factor"] > 1 and data["vdv"] > 0 and data["mtvv"] > 0
    assert data["notes"] == [] and data["files"] == []


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--gamma", "0.3"], "--gamma does not apply with --damper-table"),
        (["--model", "linear"], "--damper-table applies to the non-linear model only"),
    ],
)
def test_simulate_refusals_are_one_line(tmp_path, capsys, extra, words) -> None:
    code = main(["simulate", "--damper-table", str(_damper(tmp_path)), *extra])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and words in err


def test_decimate_needs_out(capsys) -> None:
    assert main(["simulate", "--decimate", "4"]) == 2
    assert "--out" in capsys.readouterr().err


def test_measured_profile_trace_covers_the_whole_profile(paper, tmp_path) -> None:
    from quartercar.road.profiles import RoadProfile

    x = np.linspace(0.0, 100.0, 2001)
    csv_path = tmp_path / "profile.csv"
    csv_path.write_text("".join(f"{a},{0.01 * np.sin(a)}\n" for a in x))
    profile = RoadProfile.from_csv(csv_path)
    res = simulate(paper, profile, 36.0, 0.3, settings=Settings(settle=1.0), trace=True)
    tr = res.trace
    # the settling runs on the lead-in: the window starts at the profile's first sample
    # (t = 0, height h(0) - mean) and ends at its last (100 m at 10 m/s)
    assert tr.t[0] == 0.0 and res.window_s == pytest.approx(10.0)
    assert tr.zeta[0] == pytest.approx(-0.01 * np.mean(np.sin(x)), abs=1e-12)
    assert np.std(tr.travel) == pytest.approx(res.sigma_uz, rel=1e-9)


def test_crest_factor_note_in_text_and_json(monkeypatch, capsys) -> None:
    from quartercar.response.timedomain import run
    from quartercar.response.timedomain.run import SimulationResult

    spiky = SimulationResult(
        1.0, 800.0, 0.01, 0.0, 10.0, 100, 0.002, 0.0, vdv=9.0, mtvv=2.0, crest_factor=12.5
    )
    monkeypatch.setattr(run, "simulate", lambda *a, **k: spiky)
    assert main(["simulate"]) == 0
    text = capsys.readouterr().out
    assert "note: crest factor 12.5 exceeds 9" in text
    assert main(["simulate", "--json"]) == 0
    notes = json.loads(capsys.readouterr().out)["notes"]
    assert len(notes) == 1 and "ISO 2631-1" in notes[0]
