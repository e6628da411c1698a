"""Every output says where it came from: parameters, their file, options, versions."""

from __future__ import annotations

import hashlib
import json
from datetime import datetime
from pathlib import Path

import casadi
import pytest

from quartercar.cli import main
from quartercar.paper import report, study

CAR = Path(__file__).resolve().parents[2] / "docs" / "examples" / "car.toml"


def _json(capsys, argv) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_a_parameter_file_is_named_hashed_and_copied_into_the_output(capsys) -> None:
    prov = _json(capsys, ["optimize", "--params", str(CAR)])["provenance"]
    assert prov["case"] == "custom case"
    assert prov["parameter_file"] == {
        "path": str(CAR),
        "sha256": hashlib.sha256(CAR.read_bytes()).hexdigest(),
    }
    assert prov["parameters"]["vehicle"]["m1"] == 420.0  # the file's value
    assert [r["name"] for r in prov["parameters"]["study"]["roads"]] == ["B", "C"]
    assert prov["casadi_version"] == casadi.__version__
    assert datetime.fromisoformat(prov["time_utc"]).tzinfo is not None


def test_the_model_options_are_recorded(capsys) -> None:
    argv = ["simulate", "--road", "B", "--speed", "30", "--length", "300", "--friction", "0"]
    prov = _json(capsys, [*argv, "--comfort", "iso2631"])["provenance"]
    assert prov["case"] == "paper case" and prov["parameter_file"] is None
    flags = ["--road", "B", "--speed", "30", "--length", "300", "--friction", "0"]
    data = _json(capsys, ["sweep", "--model", "nonlinear", *flags, "--gamma-step", "0.25"])
    opts = data["provenance"]["model_options"]
    assert opts["model"] == "nonlinear" and opts["dt"] == pytest.approx(2e-3)
    parameters = data["provenance"]["parameters"]
    assert parameters["vehicle"]["nonlinear"]["friction"] == 0.0  # --friction sets the vehicle's
    assert [r["length"] for r in parameters["study"]["roads"]] == [300.0]  # --length, the road's
    lin = _json(capsys, ["sweep", "--road", "C", "--speed", "60", "--comfort", "iso2631"])
    assert lin["provenance"]["model_options"]["weighting"] == "iso2631"


def test_results_json_carries_the_provenance() -> None:
    ps = study.run_study(quick=True, variant_keys=("linear",), with_optima=False)
    prov = report.results_json(ps)["provenance"]
    assert prov["case"] == "paper case"
    assert prov["parameters"]["vehicle"]["m1"] == ps.params.vehicle.m1
