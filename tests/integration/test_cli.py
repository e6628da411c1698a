"""The command-line tool: JSON output, tables, and bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from quartercar.cli import main


def _run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_sweep_json(capsys) -> None:
    code, out, _ = _run(
        capsys,
        "sweep",
        "--model",
        "linear",
        "--road",
        "C",
        "--speed",
        "30",
        "--speed",
        "120",
        "--json",
    )
    assert code == 0
    data = json.loads(out)
    assert {"results", "omega01", "c1kr"} <= data.keys()
    assert len(data["results"]) == 2 * 26
    row = data["results"][0]
    assert set(row) == {
        *("road", "speed_kmh", "gamma", "c1", "sigma_a", "sigma_F", "sigma_uz"),
        *("Qz_1", "Qz_2", "travel_ok"),  # one Qz per weight set of the study
    }
    assert row["road"] == "C" and row["speed_kmh"] == 30
    assert row["c1"] == pytest.approx(row["gamma"] * data["c1kr"])
    assert data["omega01"] == pytest.approx(7.581, abs=5e-4)
    assert data["c1kr"] == pytest.approx(8764, abs=0.5)


def test_optimize_json(capsys) -> None:
    code, out, _ = _run(
        capsys,
        "optimize",
        "--model",
        "linear",
        "--road",
        "B",
        "--speed",
        "60",
        "--weights",
        "0.5",
        "0.5",
        "--json",
    )
    assert code == 0
    (row,) = json.loads(out)["results"]
    for key in ("road", "speed_kmh", "weights", "gamma", "gamma_grid", "c1", "Qz", "feasible"):
        assert key in row
    assert row["weights"] == [0.5, 0.5]
    assert abs(row["gamma"] - row["gamma_grid"]) <= 0.02
    assert row["feasible"] is True


def test_optimize_table_reports_infeasible(capsys) -> None:
    code, out, _ = _run(capsys, "optimize", "--road", "D", "--speed", "120")
    assert code == 0
    assert "INFEASIBLE" in out and "closest gamma" in out
    assert "assumed values in use" in out


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["sweep", "--road", "Z"], "--road expects an ISO 8608 class"),
        (["sweep", "--speed", "-30"], "--speed expects a positive number"),
        (["sweep", "--speed", "fast"], "--speed expects a positive number"),
        (["sweep", "--model", "quantum"], "invalid choice"),
        (["sweep", "--gamma-min", "0.5", "--gamma-max", "0.2"], "--gamma-max must be greater"),
        (["optimize", "--weights", "0", "0"], "--weights: w_k + w_b must equal 1"),
        (["optimize", "--weights", "0.5", "2"], "--weights expects numbers in [0, 1]"),
        (["optimize", "--travel-limit", "0"], "--travel-limit expects a positive number"),
        (["sweep", "--params", "/nonexistent.toml"], "parameter file not found"),
        (["frobnicate"], "invalid choice"),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys, argv, fragment) -> None:
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors exit from parse_args
        code = exc.code
    assert code == 2
    _, err = capsys.readouterr()
    assert fragment in err
    assert len(err.strip().splitlines()) == 1
    assert "Traceback" not in err


def test_console_script_bad_params_file(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[vehicle]\nm1 = 578\nm2 = 69.5\nk1 = 4e4\nk2 = 2e5\nc2 = 150\nmass = 3\n")
    proc = subprocess.run(
        [sys.executable, "-m", "quartercar.cli", "sweep", "--params", str(bad)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "unknown key vehicle.mass (line 7)" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_sweep_and_optimize_write_table_json_and_figure(tmp_path, capsys) -> None:
    import csv as _csv

    out = tmp_path / "sw"
    assert main(["sweep", "--road", "C", "--speed", "60", "--out", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {f.rsplit("/", 1)[-1] for f in data["files"]} == {
        "sweep.csv", "sweep.json", "sweep.png", "sweep.pdf"
    }  # fmt: skip
    row = data["results"][0]
    assert {"Qz_1", "Qz_2", "travel_ok"} <= set(row) and data["units"]["Qz_1"] == "%"
    with (out / "sweep.csv").open() as fh:
        header_units, *rows = list(_csv.DictReader(fh))
    assert header_units["sigma_F"] == "N" and len(rows) == len(data["results"])
    assert json.loads((out / "sweep.json").read_text())["provenance"]["case"] == "paper case"
    assert main(["optimize", "--road", "B", "--speed", "60", "--out", str(tmp_path / "op")]) == 0
    assert "wrote:" in capsys.readouterr().out
    assert (tmp_path / "op" / "optimize.csv").exists()


def test_design_commands_write_their_table_as_csv(tmp_path, capsys) -> None:
    out = tmp_path / "o"
    assert (
        main(["pareto", "--road", "C", "--speed", "60", "--n-weights", "3", "--out", str(out)]) == 0
    )
    assert "wrote:" in capsys.readouterr().out
    lines = (out / "pareto.csv").read_text().splitlines()
    header, units = lines[0].split(","), lines[1].split(",")
    assert units[header.index("gamma")] == "-" and units[header.index("sigma_F")] == "N"
    assert len(lines) == 2 + 3  # header, units, one row per weight set
    assert main(["sensitivity", "--road", "C", "--speed", "60", "--out", str(out)]) == 0
    assert (out / "sensitivity.csv").read_text().startswith("parameter,theta,d_gamma_d,elasticity")
