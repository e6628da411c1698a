"""What ``design`` prints and writes, as a user reads it: units in the header and
the table, tiny probabilities as ``< 1e-9``, and the probabilities as typed."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import pytest

from quartercar.cli import main
from quartercar.design.usage import probability_text
from quartercar.parameters.usage import load_usage

PICKUP = Path(__file__).parents[3] / "docs" / "examples" / "pickup_usage.toml"


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    import contextlib
    import io

    out = tmp_path_factory.mktemp("design")
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["design", "--usage", str(PICKUP), "--out", str(out)]) == 0
    return buf.getvalue(), out


def test_header_and_table_carry_units(written) -> None:
    text, _ = written
    head, grid = text.splitlines()[:2]
    assert "c1 = " in head and head.split("c1 = ")[1].split(";")[0].endswith(" N s/m")
    assert grid.rstrip().endswith("N s/m")
    table_head = text.splitlines()[2]
    for column in ("sigma_a m/s^2", "sigma_F N", "sigma_uz m", "Qz %"):
        assert column in table_head


def test_tiny_lift_off_probability_reads_below_the_floor(written) -> None:
    text, out = written
    rows = list(csv.DictReader((out / "design.csv").read_text().splitlines()))[
        1:
    ]  # after the units row
    # the case's Gaussian lift-off probabilities are far below 1e-9 (JSON keeps them)
    assert all(float(r["lift_off_probability"]) < 1e-9 for r in rows)
    assert text.count("< 1e-9") == len(rows) and "e-38" not in text
    assert probability_text(2.5e-3) == "0.0025" and probability_text(None) == "-"


def test_probabilities_read_as_typed(written) -> None:
    _, out = written
    typed = [c.probability for c in load_usage(PICKUP).cases]
    rows = list(csv.DictReader((out / "design.csv").read_text().splitlines()))[1:]
    assert [r["probability"] for r in rows] == ["0.4", "0.3", "0.2", "0.1"]
    assert math.fsum(typed) == 1.0  # normalised exactly
