"""Warnings on a vehicle that is unlikely to be a car (quartercar.models.plausibility)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from quartercar.cli import main
from quartercar.models.plausibility import BODY_HZ, WHEEL_HOP_HZ, vehicle_concerns
from quartercar.parameters.assumed import paper_case


def _eigen_hz(v) -> np.ndarray:
    """Undamped frequencies [Hz] from the eigenvalues of M^-1 K (a second method)."""
    m = np.diag([v.m1, v.m2])
    k = np.array([[v.k1, -v.k1], [-v.k1, v.k1 + v.k2]])
    return np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(m, k)).real)) / (2 * math.pi)


def _with(**values):
    base = paper_case()
    return replace(base, vehicle=replace(base.vehicle, **values))


def test_paper_case_raises_no_concern() -> None:
    f01, f02 = _eigen_hz(paper_case().vehicle)
    assert BODY_HZ[0] < f01 < BODY_HZ[1] and WHEEL_HOP_HZ[0] < f02 < WHEEL_HOP_HZ[1]
    assert vehicle_concerns(paper_case()) == []


def test_tyre_stiffness_in_n_per_mm_is_named() -> None:
    params = _with(k2=190.0)
    f01, f02 = _eigen_hz(params.vehicle)
    assert f01 < BODY_HZ[0] and f02 < WHEEL_HOP_HZ[0]  # the case is implausible
    (line,) = vehicle_concerns(params, nonlinear=False)
    assert "vehicle.k2 = 190 N/m" in line and "N/mm" in line
    assert f"f01 = {f01:.3g} Hz" in line and f"{f02:.3g} Hz" in line
    fixed = _eigen_hz(replace(params.vehicle, k2=190e3))
    assert f"{fixed[0]:.3g} Hz and {fixed[1]:.3g} Hz" in line


def test_wheel_hop_alone_is_caught() -> None:
    # a heavy wheel on a soft tyre: f01 plausible, wheel hop below 6 Hz
    params = _with(m2=300.0, k2=2.0e5)
    f01, f02 = _eigen_hz(params.vehicle)
    assert BODY_HZ[0] < f01 < BODY_HZ[1] and f02 < WHEEL_HOP_HZ[0]
    (line,) = vehicle_concerns(params, nonlinear=False)
    assert "wheel hop" in line and f"{f02:.3g} Hz" in line


def test_paper_coefficients_on_another_car() -> None:
    params = _with(m1=400.0, k1=30_000.0)
    (line,) = vehicle_concerns(params)
    assert "nonlinear.spring_coeffs" in line and "nonlinear.tyre_b3" in line
    assert vehicle_concerns(params, nonlinear=False) == []
    own = params.updated({"nonlinear.spring_coeffs": (0.0, 0.0, 0.0, 0.0), "nonlinear.tyre_b3": 0})
    assert vehicle_concerns(own) == []


@pytest.mark.parametrize(
    ("text", "model", "expect"),
    [
        ("[vehicle]\nk2 = 190\n", "linear", "vehicle.k2 = 190 N/m"),
        ("[vehicle]\nm1 = 400\nk1 = 30000\n", "nonlinear", "are the paper car's"),
    ],
)
def test_cli_warns_once_per_concern(
    tmp_path: Path, capsys, text: str, model: str, expect: str
) -> None:
    p = tmp_path / "car.toml"
    p.write_text(text)
    argv = ["simulate", "--params", str(p), "--road", "C", "--speed", "60", "--json"]
    argv += ["--model", model] + (["--length", "200"] if model == "nonlinear" else [])
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 0, err
    assert err.count(expect) == 1
