"""The non-linear model through the sweep and the Ipopt NLP, and its CLI."""

from __future__ import annotations

import json

import pytest

from quartercar.cli import main
from quartercar.optimize import optimize, sweep
from quartercar.parameters import Road
from quartercar.response import make_model


@pytest.mark.parametrize("friction", [150.0, 0.0])
def test_nonlinear_nlp_agrees_with_grid(paper, friction: float) -> None:
    model = make_model("nonlinear", paper.updated({"nonlinear.friction": friction}))
    roads = [Road.iso("B", length=400.0), Road.iso("D", length=400.0)]
    res = sweep(model, roads=roads, speeds_kmh=[30.0])
    for o in optimize(model, res):
        assert o.solver_status == "Solve_Succeeded"
        assert abs(o.gamma - o.gamma_grid) <= 0.02 + 1e-12
        assert o.Qz >= o.Qz_grid - 1e-6
        assert o.agrees_with_grid
        assert o.friction == friction


def test_friction_lowers_the_optimum_on_a_good_road(paper) -> None:
    roads = [Road.iso("B", length=400.0)]
    gammas = {}
    for f in (0.0, 150.0):
        model = make_model("nonlinear", paper.updated({"nonlinear.friction": f}))
        res = sweep(model, roads=roads, speeds_kmh=[30.0])
        gammas[f] = optimize(model, res, weights=[(0.5, 0.5)])[0].gamma
    assert gammas[150.0] < gammas[0.0] - 0.1


def test_cli_simulate_json(capsys) -> None:
    code = main(
        [
            "simulate",
            "--model",
            "nonlinear",
            "--road",
            "B",
            "--speed",
            "30",
            "--gamma",
            "0.3",
            "--length",
            "200",
            "--json",
        ]
    )
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("sigma_a", "sigma_F", "sigma_uz", "steps", "wall_s", "lift_off_fraction"):
        assert key in data
    assert data["steps"] == round((200 / (30 / 3.6) + 10.0) / 0.002)


def test_cli_optimize_nonlinear(capsys) -> None:
    code = main(
        [
            "optimize",
            "--model",
            "nonlinear",
            "--road",
            "B",
            "--speed",
            "60",
            "--weights",
            "0.5",
            "0.5",
            "--friction",
            "0",
            "--length",
            "300",
            "--jobs",
            "1",
            "--json",
        ]
    )
    assert code == 0
    (row,) = json.loads(capsys.readouterr().out)["results"]
    assert row["friction"] == 0.0 and row["feasible"] is True
    assert abs(row["gamma"] - row["gamma_grid"]) <= 0.02


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["sweep", "--friction", "10"], "--friction applies to the time-domain model"),
        (["simulate", "--dt", "0.5"], "dt = 0.5 s is too large"),
        (["simulate", "--friction", "-1"], "--friction expects a non-negative number"),
        (["simulate", "--seed", "x"], "--seed expects a non-negative integer"),
        (["sweep", "--model", "nonlinear", "--jobs", "0"], "--jobs expects a positive integer"),
        (["simulate", "--profile", "/nonexistent.csv"], "nonexistent.csv"),
    ],
)
def test_cli_bad_simulation_input(capsys, argv, fragment) -> None:
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert fragment in err
    assert len(err.strip().splitlines()) == 1
