"""The command line's words, as a user reads them: the road a run used, the
--profile help, optima on the gamma bound in the friction study, --road against
a file's roads, and which weight set each Qz column is."""

from __future__ import annotations

import csv
import json
import warnings
from argparse import Namespace
from pathlib import Path

import pytest

from quartercar.cli import main
from quartercar.cli.args import build_parser
from quartercar.errors import QuartercarWarning

TRACK = Path(__file__).parents[2] / "docs" / "examples" / "track.csv"


def _run(capsys, *argv: str) -> tuple[str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    assert code == 0, err
    return out, err


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_a_profile_run_names_the_profile_not_random_roads(capsys, model) -> None:
    argv = ["sweep", "--model", model, "--profile", str(TRACK), "--height-unit", "mm"]
    out, _ = _run(capsys, *argv, "--speed", "60", "--gamma-step", "0.25", "--jobs", "1")
    # the profile's own length: its last distance less its first
    rows = [r for r in TRACK.read_text().splitlines()[1:] if r.strip()]
    length = float(rows[-1].split(",")[0]) - float(rows[0].split(",")[0])
    assert f"measured profile {TRACK}, {length:g} m" in out
    assert "realisations" not in out and "seed" not in out


def test_profile_help_says_which_model_runs() -> None:
    parser = build_parser()
    sweep = parser._subparsers._group_actions[0].choices["sweep"]
    (action,) = [a for a in sweep._actions if "--profile" in a.option_strings]
    assert "the linear model is then simulated" not in action.help
    assert "--model" in action.help and "with --model linear" in action.help


def test_friction_optimum_on_the_gamma_bound_is_flagged(capsys, tmp_path) -> None:
    argv = ["friction", "--road", "B", "--speed", "60", "--length", "150", "--jobs", "1"]
    argv += ["--friction-max", "50", "--friction-step", "50", "--gamma-min", "0.1"]
    argv += ["--gamma-max", "0.2", "--gamma-step", "0.05"]  # the optimum, ~0.3, lies beyond
    out, _ = _run(capsys, *argv)
    assert out.count("(ON THE BOUND)") == 2 and "widen --gamma-min/--gamma-max" in out
    data = json.loads(_run(capsys, *argv, "--json")[0])
    assert data["on_bound"] == [[[True]], [[True]]]  # (friction, road, speed)
    assert all(abs(g[0][0] - data["gamma_max"]) < 1e-7 for g in data["gamma"])


def test_road_in_the_files_list_is_not_an_override(tmp_path) -> None:
    from quartercar.cli.inputs import _load

    p = tmp_path / "roads.toml"
    p.write_text('[study]\nroads = ["B", "C"]\n')
    args = build_parser().parse_args(["sweep", "--params", str(p), "--road", "C"])
    with warnings.catch_warnings():
        warnings.simplefilter("error", QuartercarWarning)
        assert _load(args).study.road_names == ("C",)  # no warning: C is in the file's list
    args = build_parser().parse_args(["sweep", "--params", str(p), "--road", "D"])
    with pytest.warns(QuartercarWarning, match=r"--road D overrides the roads .* \(B, C\)"):
        _load(args)
    assert isinstance(args, Namespace)


def test_each_qz_column_names_its_weight_set(capsys, tmp_path) -> None:
    p = tmp_path / "weights.toml"
    p.write_text("[study]\nweights = [[0.5, 0.5], [0.3, 0.7]]\n")
    argv = ["sweep", "--road", "C", "--speed", "60", "--params", str(p), "--out", str(tmp_path)]
    out, _ = _run(capsys, *argv)
    assert "Qz 0.5/0.5 %" in out and "Qz 0.3/0.7 %" in out
    header = next(csv.reader((tmp_path / "sweep.csv").read_text().splitlines()))
    assert {"Qz_1", "Qz_2"} <= set(header)  # the JSON's keys, mapped by qz_weights
    data = json.loads((tmp_path / "sweep.json").read_text())
    assert data["qz_weights"] == {"Qz_1": [0.5, 0.5], "Qz_2": [0.3, 0.7]}
    assert data["units"]["Qz_2"] == "%"  # a unit; the weight set is in qz_weights
