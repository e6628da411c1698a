"""Measured profiles in the commands: ``--profile FILE [--height-unit mm]``."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from quartercar.cli import main
from quartercar.optimize import optimize, sweep
from quartercar.parameters import Study, paper_case
from quartercar.response import SimulatedModel, make_model
from quartercar.road import RoadProfile

TRACK = Path(__file__).resolve().parents[2] / "docs" / "examples" / "track.csv"
FLAGS = ["--profile", str(TRACK), "--height-unit", "mm", "--speed", "60", "--gamma-step", "0.1"]


def _json(capsys, argv) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_optimize_on_a_profile_is_the_api_optimum_on_that_profile(capsys, model) -> None:
    data = _json(capsys, ["optimize", "--model", model, *FLAGS, "--weights", "0.5", "0.5"])
    (row,) = data["results"]
    study = Study(speeds_kmh=(60.0,), gamma_step=0.1, weights=((0.5, 0.5),))
    params = replace(paper_case(), study=study)
    road = RoadProfile.from_file(TRACK, "mm")
    m = SimulatedModel(params, "linear") if model == "linear" else make_model(model, params)
    (ref,) = optimize(m, sweep(m, roads=[road]), [(0.5, 0.5)])
    assert row["gamma"] == pytest.approx(ref.gamma, abs=1e-9)
    assert row["road"] == road.name == str(TRACK)


def _plain_header_copy(tmp_path) -> Path:
    """The example track (header ``distance_m, height_mm``) with a header that names no unit."""
    plain = tmp_path / "plain.csv"
    rows = TRACK.read_text().splitlines()[1:]
    plain.write_text("\n".join(["distance,height", *rows]) + "\n")
    return plain


def test_heights_in_mm_are_read_as_mm(capsys, tmp_path) -> None:
    assert TRACK.read_text().startswith("distance_m, height_mm")
    mm = _json(capsys, ["sweep", "--model", "linear", *FLAGS])["results"]
    by_header = _json(capsys, ["sweep", "--model", "linear", *FLAGS[:2], *FLAGS[4:]])["results"]
    assert [r["sigma_uz"] for r in by_header] == [r["sigma_uz"] for r in mm]
    plain = _plain_header_copy(tmp_path)
    assert main(["sweep", "--model", "linear", "--profile", str(plain), *FLAGS[4:], "--json"]) == 0
    out = capsys.readouterr()
    assert "warning: " in out.err and "heights look like mm: pass --height-unit mm" in out.err
    as_m = json.loads(out.out)["results"]
    ratio = np.array([a["sigma_uz"] / b["sigma_uz"] for a, b in zip(as_m, mm, strict=True)])
    np.testing.assert_allclose(ratio, 1000.0, rtol=1e-9)  # a linear model: sigma ~ height


def test_a_height_unit_against_the_header_exits_2_naming_both(capsys) -> None:
    assert main(["classify", str(TRACK), "--height-unit", "m"]) == 2
    err = capsys.readouterr().err
    assert "header names the heights in mm" in err and "--height-unit m" in err


def test_a_mm_profile_read_as_m_is_blamed_on_the_unit_not_dt(capsys, tmp_path) -> None:
    plain = _plain_header_copy(tmp_path)
    assert main(["simulate", "--profile", str(plain), "--speed", "60"]) == 2
    err = capsys.readouterr().err
    assert "heights look like mm: pass --height-unit mm" in err and "smaller dt" not in err


def test_friction_sweep_on_a_profile(capsys) -> None:
    data = _json(capsys, ["friction", *FLAGS, "--friction-step", "300"])
    assert data["roads"] == [str(TRACK)] and len(data["gamma"]) == 2


@pytest.mark.parametrize("command", ["sensitivity", "confidence"])
def test_commands_that_need_a_random_road_refuse_a_profile(capsys, command) -> None:
    assert main([command, *FLAGS]) == 2
    err = capsys.readouterr().err
    assert "--profile" in err and "random road" in err and "Traceback" not in err


def test_a_profile_with_a_road_class_is_refused(capsys) -> None:
    assert main(["sweep", *FLAGS, "--road", "C"]) == 2
    assert "drop --road" in capsys.readouterr().err


def test_settle_flag_sets_the_lead_in_and_keeps_the_whole_profile(capsys) -> None:
    data = _json(capsys, ["simulate", *FLAGS[:5], "60", "--settle", "2"])
    length = float(np.loadtxt(TRACK, delimiter=",", skiprows=1)[-1, 0])  # from 0 m
    assert data["window_s"] == pytest.approx(length / (60 / 3.6), abs=2e-3)
    assert data["steps"] == round(2 / 0.002) + round(data["window_s"] / 0.002)
    assert data["provenance"]["model_options"]["settle"] == 2.0
    # the lead-in is flat at rest: its length does not change the statistics
    other = _json(capsys, ["simulate", *FLAGS[:5], "60", "--settle", "5"])
    assert other["sigma_a"] == pytest.approx(data["sigma_a"], rel=1e-6)


def test_a_measured_road_does_not_use_the_assumed_iso_levels(capsys) -> None:
    """On a profile the ISO classes' assumed S_d(Omega0) are not in use; on a
    random road they are."""
    on_profile = _json(capsys, ["sweep", "--model", "linear", *FLAGS])
    assert "road.sd0" not in on_profile["assumed"]
    on_iso = _json(capsys, ["sweep", "--model", "linear", "--road", "C", "--speed", "60"])
    assert "road.sd0" in on_iso["assumed"]
    text = main(["sweep", "--model", "linear", *FLAGS]) == 0 and capsys.readouterr().out
    assert "road.sd0" not in text
