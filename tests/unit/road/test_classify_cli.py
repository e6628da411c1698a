"""``quartercar classify``: JSON keys, files written, and bad input."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from quartercar.cli import main


@pytest.fixture
def profile_csv(tmp_path):
    rng = np.random.default_rng(4)
    dx, n = 0.1, 3000
    k = np.arange(1, n // 2)
    om = 2 * math.pi * k / (n * dx)
    amp = np.sqrt(2 * 16e-6 * om**-2.0 * 2 * math.pi / (n * dx))
    x = dx * np.arange(n)
    phases = rng.uniform(0, 2 * math.pi, k.size)
    h = (amp[:, None] * np.cos(om[:, None] * x[None, :] + phases[:, None])).sum(axis=0)
    f = tmp_path / "track.csv"
    f.write_text(
        "distance,height_mm\n"
        + "\n".join(f"{a:.2f},{1000 * b:.6f}" for a, b in zip(x, h, strict=True))
    )
    return f


def test_json_has_the_keys(capsys, profile_csv):
    assert main(["classify", str(profile_csv), "--height-unit", "mm", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"sd0", "iso_class", "fit", "iri", "segments", "units"} <= set(data)
    assert set(data["fit"]) >= {"sd0", "waviness", "sd0_ci", "waviness_ci"}
    assert data["iso_class"] in "BCD" and 4e-6 < data["sd0"] < 64e-6
    assert len(data["segments"]) == 2 and data["units"]["iri"] == "m/km"
    assert data["segments"][0]["start"] == 0.0


def test_text_and_out_dir(capsys, profile_csv, tmp_path):
    out = tmp_path / "res"
    assert main(["classify", str(profile_csv), "--height-unit", "mm", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "class" in text and "IRI" in text and "free fit" in text
    names = {p.name for p in out.iterdir()}
    assert names == {"classify.json", "classify.csv", "classify.png", "classify.pdf"}
    rows = (out / "classify.csv").read_text().splitlines()
    assert rows[0] == "start,end,sd0,iso_class,iri" and len(rows) == 4
    assert rows[1] == "m,m,m^3/rad,-,m/km"  # the units row, then one row per segment
    assert json.loads((out / "classify.json").read_text())["iso_class"] in "ABCDEFGH"


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["classify", "PROFILE", "--height-unit", "cm"], "--height-unit"),
        (["classify"], "PROFILE"),
        (["classify", "/nonexistent/track.csv"], "track.csv"),
        (["classify", "BAD"], "bad.csv:3"),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys, tmp_path, argv, needle):
    bad = tmp_path / "bad.csv"
    bad.write_text("distance,height\n0,0\n1,oops\n")
    argv = [str(bad) if a == "BAD" else a for a in argv]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors exit from parse_args
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2
    assert needle in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
