"""CLI of the design studies: JSON output and bad input."""

from __future__ import annotations

import json

import pytest

from quartercar.cli import main


def _run(capsys, argv: list[str]) -> tuple[int, str, str]:
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def test_friction_json_end_points(capsys) -> None:
    code, out, _ = _run(
        capsys,
        [
            "friction",
            "--road",
            "B",
            "--speed",
            "30",
            "--friction-step",
            "150",
            "--length",
            "300",
            "--jobs",
            "1",
            "--json",
        ],
    )
    assert code == 0
    data = json.loads(out)
    assert data["friction"] == [0.0, 150.0, 300.0]
    g = [row[0][0] for row in data["gamma"]]
    assert g[1] < g[0]  # friction lowers the optimum
    # the end points are the paper's on/off comparison: same as `optimize --friction`
    code, out, _ = _run(
        capsys,
        [
            "optimize",
            "--model",
            "nonlinear",
            "--road",
            "B",
            "--speed",
            "30",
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
        ],
    )
    assert json.loads(out)["results"][0]["gamma"] == pytest.approx(g[0], abs=1e-9)


def test_sensitivity_nonlinear_json(capsys) -> None:
    code, out, _ = _run(
        capsys,
        [
            "sensitivity",
            "--model",
            "nonlinear",
            "--road",
            "C",
            "--speed",
            "60",
            "--length",
            "300",
            "--json",
        ],
    )
    assert code == 0
    data = json.loads(out)
    assert set(data["d_gamma_d"]) == {
        "m1",
        "m2",
        "k1",
        "k2",
        "c2",
        "contact_length",
        "friction",
        "sd0",
        "speed_kmh",
    }
    assert data["elasticity"]["friction"] < 0  # more friction, less viscous damping


def test_asymmetric_json(capsys) -> None:
    code, out, _ = _run(
        capsys,
        [
            "asymmetric",
            "--road",
            "B",
            "--speed",
            "30",
            "--length",
            "200",
            "--gamma-step",
            "0.1",
            "--n-ratio",
            "5",
            "--json",
        ],
    )
    assert code == 0
    data = json.loads(out)
    assert data["agrees_with_grid"] is True
    assert data["Qz"] >= data["Qz_symmetric"] - 1e-6


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["pareto", "--road", "B", "--road", "C", "--speed", "30"], "exactly one --road"),
        (["sensitivity", "--speed", "30", "--speed", "60", "--road", "C"], "exactly one --road"),
        (["friction", "--friction-step", "0"], "--friction-step expects a positive number"),
        (["friction", "--friction-max", "-5"], "--friction-max expects a non-negative"),
        (["friction", "--friction", "100"], "--friction is swept by this command"),
        (
            ["confidence", "--road", "B", "--speed", "30", "--realisations", "1"],
            "--realisations expects an integer of at least 2",
        ),
        (["confidence", "--lengths", "0"], "--lengths expects a positive number"),
        (
            ["pareto", "--road", "C", "--speed", "60", "--n-weights", "1"],
            "--n-weights expects an integer of at least 2",
        ),
        (
            ["asymmetric", "--road", "C", "--speed", "60", "--ratio-bounds", "2", "1"],
            "--ratio-bounds expects LO < HI",
        ),
        (["asymmetric", "--ratio-bounds", "0", "1"], "--ratio-bounds expects a positive"),
    ],
)
def test_design_bad_input(capsys, argv, fragment) -> None:
    code, _, err = _run(capsys, argv)
    assert code == 2
    assert fragment in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
