"""A trace's figure over a chosen window (an event can be seen), and one default
speed for a simulation in the API and on the command line."""

from __future__ import annotations

import json

import numpy as np
import pytest

from quartercar.cli import main
from quartercar.errors import ParameterError
from quartercar.parameters import Road
from quartercar.response import simulate

ROAD = Road.iso("B", length=300.0)


@pytest.fixture(scope="module")
def run(paper):
    return simulate(paper, ROAD, 60.0, 0.3, trace=True)


def test_window_shows_that_span_of_the_trace(run) -> None:
    trace = run.trace
    start, end = 8.0, 9.5
    fig = run.plot(window=(start, end))
    body = fig.axes[0].lines[2]  # road, wheel, body
    keep = (trace.t >= start) & (trace.t <= end)
    np.testing.assert_array_equal(body.get_xdata(), trace.t[keep])
    np.testing.assert_array_equal(body.get_ydata(), 1e3 * trace.z1[keep])
    assert fig.axes[-1].get_xlim() == (start, end)
    assert "8 to 9.5 s" in fig.axes[0].get_title(loc="left")


def test_default_is_the_first_five_seconds(run) -> None:
    trace = run.trace
    x = run.trace.plot().axes[0].lines[0].get_xdata()
    assert x[0] == trace.t[0] and x[-1] <= trace.t[0] + 5.0 < x[-1] + 2 * (x[1] - x[0])


@pytest.mark.parametrize("window", [(9.0, 8.0), (1e4, 1e4 + 1), (1.0,)])
def test_a_bad_window_is_refused(run, window) -> None:
    with pytest.raises(ParameterError, match="window"):
        run.plot(window=window)


def test_cli_window_needs_out_and_a_span_of_the_trace(tmp_path, capsys) -> None:
    base = ["simulate", "--road", "B", "--length", "300", "--window"]
    assert main([*base, "8", "9"]) == 2
    assert "--window" in capsys.readouterr().err and not list(tmp_path.iterdir())
    assert main([*base, "9", "8", "--out", str(tmp_path / "bad")]) == 2
    assert "--window = (9, 8) s" in capsys.readouterr().err
    assert main([*base, "8", "9", "--out", str(tmp_path / "ok")]) == 0
    assert (tmp_path / "ok" / "trace.png").stat().st_size > 0


def test_one_default_speed_for_the_api_and_the_cli(paper, capsys) -> None:
    road = Road.iso("B", length=200.0)
    api = simulate(paper, road, gamma=0.3, model="linear")
    code = main(["simulate", "--model", "linear", "--road", "B", "--length", "200", "--json"])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert data["speed_kmh"] == 60.0
    assert data["sigma_a"] == pytest.approx(api.sigma_a, rel=1e-12)
    assert data["sigma_uz"] == pytest.approx(api.sigma_uz, rel=1e-12)
