"""The full paper study, as ``quartercar paper`` runs it (slow: opt in with ``-m slow``)."""

from __future__ import annotations

import io
import json
from contextlib import redirect_stdout

import pytest

from quartercar.cli import main
from quartercar.paper.findings import PAPER_REPORTED

pytestmark = pytest.mark.slow


def test_full_paper_run_reproduces_the_linear_optimum(tmp_path) -> None:
    buf = io.StringIO()
    with redirect_stdout(buf):
        code = main(["paper", "--out", str(tmp_path), "--json", "--jobs", "2"])
    assert code == 0
    summary = json.loads(buf.getvalue())
    assert summary["quick"] is False
    results = json.loads((tmp_path / "results.json").read_text())
    assert results["case"] == "paper case" and results["quick"] is False
    # the paper's reported linear optimum, with this run's free (not travel-bound) cases
    first = summary["comparison"][0]
    assert first["topic"] == "Linear optimum" and first["verdict"] == "agrees"
    for ref in PAPER_REPORTED["linear_gamma"]:
        assert f"(paper {ref:.2f})" in first["run"]
    for name in ("fig2.png", "fig3.png", "fig4.png", "fig5.png", "report.md", "results.csv"):
        assert (tmp_path / name).stat().st_size > 0
