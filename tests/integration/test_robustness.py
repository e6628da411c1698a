"""Robustness: failures surfaced, never a traceback, never a NaN; property tests."""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import quartercar.cli.app as cli
from quartercar.errors import ParameterError
from quartercar.parameters import Road, Vehicle
from quartercar.parameters.settings import DEFAULT_DT, DEFAULT_SETTLE, Settings
from quartercar.response import simulate
from quartercar.road import RoadProfile, random_profile

SHORT = settings(
    max_examples=10, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


def test_internal_error_exits_1_and_points_to_debug(monkeypatch, capsys) -> None:
    def broken(args):
        raise RuntimeError("something nobody expected")

    monkeypatch.setitem(cli._COMMANDS, "sweep", broken)
    assert cli.main(["sweep"]) == 1
    err = capsys.readouterr().err
    assert "internal error" in err and "--debug" in err and "Traceback" not in err
    with pytest.raises(RuntimeError, match="nobody expected"):
        cli.main(["sweep", "--debug"])


def test_keyboard_interrupt_exits_130(monkeypatch, capsys) -> None:
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setitem(cli._COMMANDS, "optimize", interrupted)
    assert cli.main(["optimize"]) == 130
    assert "interrupted" in capsys.readouterr().err


def test_sigterm_during_paper_leaves_no_partial_results(tmp_path: Path) -> None:
    """A real `quartercar paper` killed by SIGTERM: no results, no temp files."""
    out = tmp_path / "res"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "quartercar.cli",
            "paper",
            "--quick",
            "--jobs",
            "1",
            "--out",
            str(out),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    # wait until the study is under way: Ipopt's plugin is loaded by the first
    # optimum (a fixed sleep may end while a loaded machine is still importing)
    maps = Path(f"/proc/{proc.pid}/maps")
    deadline = time.monotonic() + 120
    while proc.poll() is None and time.monotonic() < deadline:
        if maps.exists() and "ipopt" in maps.read_text():
            break
        time.sleep(0.05)
    assert proc.poll() is None, "the study ended before it could be interrupted"
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err  # the signal policy: SIGTERM exits 143
    assert "Traceback" not in err
    # no output file: at most the sweeps kept for a rerun (quartercar.io.Checkpoint)
    assert not out.exists() or {p.name for p in out.iterdir()} <= {".quartercar-checkpoint"}


def _flipped(profile: RoadProfile) -> RoadProfile:
    sp = profile.spline
    flipped = type(sp)(sp.x, -sp.c)
    flipped.harmonics = None if sp.harmonics is None else -sp.harmonics
    return replace(profile, spline=flipped, name="flipped")


def test_statistics_do_not_depend_on_the_sign_of_zeta(paper) -> None:
    """Linear model: zeta -> -zeta flips every response, so every sigma is unchanged."""
    prof = random_profile(Road.iso("C", length=300.0, seed=8), 60.0, 0.2)
    up = simulate(paper, prof, 60.0, 0.3, model="linear")
    down = simulate(paper, _flipped(prof), 60.0, 0.3, model="linear")
    np.testing.assert_allclose(up.sigmas, down.sigmas, rtol=1e-12)


_SIGMAS_OF_SEED_11 = """
from quartercar.parameters import Road, paper_case
from quartercar.response import simulate
from quartercar.parameters.settings import DEFAULT_DT, DEFAULT_SETTLE
road = Road.iso("D", length=200.0, seed=11)
print(" ".join(float(s).hex() for s in simulate(paper_case(), road, 90.0, 0.2).sigmas))
"""


def test_same_seed_gives_bit_identical_results(paper) -> None:
    """A new process (no cached road, profile or model in memory) gives the same bits."""
    road = Road.iso("D", length=200.0, seed=11)
    a = simulate(paper, road, 90.0, 0.2).sigmas
    proc = subprocess.run(
        [sys.executable, "-c", _SIGMAS_OF_SEED_11],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])},
    )
    b = np.array([float.fromhex(x) for x in proc.stdout.split()])
    assert np.array_equal(a, b)
    c = simulate(paper, replace(road, seed=12), 90.0, 0.2).sigmas
    assert not np.array_equal(a, c)


@pytest.mark.filterwarnings("ignore::quartercar.errors.QuartercarWarning")  # lift-off
@SHORT
@given(factor=st.floats(1e-2, 1e2))
def test_simulated_linear_sigma_scales_with_sqrt_sd0(paper, factor: float) -> None:
    base = Road.iso("C", length=150.0, seed=2)
    a = simulate(paper, base, 60.0, 0.3, model="linear").sigmas
    b = simulate(paper, replace(base, sd0=base.sd0 * factor), 60.0, 0.3, model="linear").sigmas
    np.testing.assert_allclose(b, math.sqrt(factor) * a, rtol=1e-9)


def _f01(m1: float, m2: float, k1: float, k2: float) -> float:
    """Lowest natural frequency [Hz] of the undamped linear two-mass system."""
    mk = np.linalg.solve(np.diag([m1, m2]), [[k1, -k1], [-k1, k1 + k2]])
    return float(np.sqrt(np.linalg.eigvals(mk).real.min())) / (2 * math.pi)


NONLINEAR_INPUTS = {
    "m1": st.floats(200, 2000),
    "m2": st.floats(20, 200),
    "k1": st.floats(1e4, 2e5),
    "c2": st.floats(0, 1000),
    "gamma": st.floats(0.05, 1.5),
    "friction": st.floats(0, 500),
    "road": st.sampled_from("ABCDE"),
    "speed": st.floats(10, 150),
}


def _case(paper, m1, m2, k1, c2):
    nl = replace(paper.nonlinear, tyre_static_deflection=(m1 + m2) * 9.81 / 2e5)
    return replace(paper, vehicle=Vehicle(m1=m1, m2=m2, k1=k1, k2=2e5, c2=c2, nonlinear=nl))


@pytest.mark.filterwarnings("ignore::quartercar.errors.QuartercarWarning")  # lift-off
@SHORT
@given(**NONLINEAR_INPUTS)
def test_nonlinear_accepts_valid_inputs_and_never_returns_nan(
    paper, m1, m2, k1, c2, gamma, friction, road, speed
) -> None:
    """Random valid parameters, a long enough road and a stable step: finite statistics."""
    params = _case(paper, m1, m2, k1, c2)
    f01 = _f01(m1, m2, k1, 2e5)
    # the settling time, then twice the MIN_STAT_PERIODS = 5 periods of f01 the window needs
    length = speed / 3.6 * (DEFAULT_SETTLE + 2 * 5 / f01)
    # |lambda| at rest is below the damping rate (dry friction at rest is a damper
    # F_T / v_eps) plus the fastest undamped rate, doubled for the stiffness left out;
    # RK4 is stable for |lambda dt| <= 2.6 in the left half-plane, so 2 leaves a margin
    c1 = gamma * 4 * math.pi * m1 * f01
    c = c1 + friction / params.nonlinear.friction_smoothing
    rate = (c + c2) * (1 / m1 + 1 / m2) + 2 * math.sqrt((k1 + 2e5) / m2)
    dt = min(DEFAULT_DT, 2.0 / rate)
    params = params.updated({"nonlinear.friction": friction})
    res = simulate(params, Road.iso(road, length=length), speed, gamma, settings=Settings(dt=dt))
    assert np.all(np.isfinite(res.sigmas)) and np.all(res.sigmas > 0)
    assert 0.0 <= res.lift_off_fraction <= 1.0


@SHORT
@given(**NONLINEAR_INPUTS)
def test_nonlinear_refuses_a_road_too_short_for_the_statistics(
    paper, m1, m2, k1, c2, gamma, friction, road, speed
) -> None:
    """A road too short for the statistics window: a ParameterError naming the road.

    Half the settling time (a road that is not periodic leaves no steps to count)
    and half of the 5 periods of f01 the window needs (a periodic road is counted whole).
    """
    params = _case(paper, m1, m2, k1, c2)
    length = 0.5 * speed / 3.6 * min(DEFAULT_SETTLE, 5 / _f01(m1, m2, k1, 2e5))
    with pytest.raises(ParameterError, match="road"):
        params = params.updated({"nonlinear.friction": friction})
        simulate(params, Road.iso(road, length=length), speed, gamma)


flag_values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(str),
    st.integers(-5, 5).map(str),
    st.sampled_from(["", "x", "-1", "1e400"]),
)


@settings(max_examples=40, deadline=None)
@given(
    flag=st.sampled_from(
        ["--speed", "--gamma-min", "--gamma-max", "--gamma-step", "--travel-limit", "--road"]
    ),
    value=flag_values,
)
def test_random_cli_values_never_crash(flag: str, value: str) -> None:
    """Any value of a flag: success (0) or one clear error (2), never an internal error."""
    argv = ["optimize", "--road", "C", "--speed", "60", "--weights", "0.5", "0.5", flag, value]
    try:
        code = cli.main(argv)
    except SystemExit as exc:
        code = exc.code
    assert code in (0, 2)


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["sweep", "--gamma-step", "1e-300"], "grid points; at most"),
        (["simulate", "--speed", "1e-9"], "RK4 steps (at most"),
        (["simulate", "--length", "1e12"], "--length expects a positive number from 1 to 1e+06 m"),
    ],
)
def test_runaway_sizes_are_refused(capsys, argv, fragment) -> None:
    """Typos that would take forever or exhaust memory get a clear error at once
    (a flag outside its field's range is refused by the parser itself)."""
    try:
        code = cli.main(argv)
    except SystemExit as exc:
        code = exc.code
    assert code == 2
    assert fragment in capsys.readouterr().err
