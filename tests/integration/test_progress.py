"""Progress on long work: a line on stderr when it is a terminal, silent otherwise
and under ``--quiet``."""

from __future__ import annotations

import io
import re
import sys

import pytest

import quartercar.io as qio
from quartercar.cli import main
from quartercar.cli.drivers import paper_driver_main
from quartercar.paper.study import VARIANT_KEYS, variants
from quartercar.parallel import run_all
from quartercar.parameters import paper_case
from quartercar.parameters.core import Study


class Tty(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def _nested(n: int) -> int:
    """A task that reports steps of its own (they must not reach the line)."""
    for k in range(3):
        qio.report(k, 3, "inner")
    return n


def test_run_all_reports_each_task_on_a_terminal_only() -> None:
    for stream, shown in ((Tty(), True), (io.StringIO(), False)):
        with qio.reporting(qio.Progress(stream=stream), "cases"):
            assert run_all(_nested, [1, 2, 3], None) == [1, 2, 3]
        text = stream.getvalue()
        assert ("3/3" in text and "cases" in text) is shown
        assert "inner" not in text
        assert text.endswith("\n") is shown  # the line is closed
    qio.report(1, 2, "outside any block")  # no block: nothing, no error


CONFIDENCE = [
    "confidence",
    "--road",
    "B",
    "--speed",
    "30",
    "--realisations",
    "2",
    "--lengths",
    "120",
    "--gamma-step",
    "0.1",
    "--jobs",
    "1",
]


def _stderr_of(argv: list[str], stream, monkeypatch, tmp_path, capsys) -> str:
    monkeypatch.setattr(sys, "stderr", stream)
    assert main([*argv, "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    return stream.getvalue()


@pytest.mark.parametrize(
    ("stream", "flags", "shown"),
    [(Tty(), [], True), (io.StringIO(), [], False), (Tty(), ["--quiet"], False)],
    ids=["terminal", "not-a-terminal", "quiet"],
)
def test_confidence_progress(stream, flags, shown, monkeypatch, tmp_path, capsys) -> None:
    text = _stderr_of([*CONFIDENCE, *flags], stream, monkeypatch, tmp_path, capsys)
    assert ("2/2" in text and "realisations" in text) is shown


def _steps(text: str) -> list[tuple[int, int, str]]:
    """``(done, total, label)`` of every update of a progress line."""
    found = re.findall(r"\[[#.]+\] (\d+)/(\d+) +[0-9.]+ s  (.*?) *(?=\r|\n|$)", text)
    return [(int(d), int(t), label) for d, t, label in found]


def _check_counts(steps: list[tuple[int, int, str]], total: int) -> None:
    """One total; the count rises by one per sweep or optimum step and ends at ``done``."""
    assert {t for _, t, _ in steps} == {total}
    counted = [label for _, _, label in steps if label.endswith((": sweep", ": optimum"))]
    assert len(counted) == total and len(set(counted)) == total
    assert [d for d, _, label in steps if label in counted] == list(range(total))
    assert steps[-1] == (total, total, "done")


@pytest.mark.parametrize(("flags", "shown"), [([], True), (["--quiet"], False)])
def test_paper_progress(flags, shown, monkeypatch, tmp_path, capsys) -> None:
    """A real ``paper --quick``: a step per variant, road and sweep or optimum."""
    text = _stderr_of(["paper", "--quick", *flags], Tty(), monkeypatch, tmp_path, capsys)
    if not shown:
        assert text == ""
        return
    assert text.endswith("\n")  # the line is closed
    steps = _steps(text)
    roads = Study().road_names
    _check_counts(steps, len(VARIANT_KEYS) * len(roads) * 2)
    labels = {label for *_, label in steps}
    for var in variants(paper_case()):
        assert {
            f"{var.label}, road {r}: {s}" for r in roads for s in ("sweep", "optimum")
        } <= labels


@pytest.mark.parametrize(("flags", "shown"), [([], True), (["--quiet"], False)])
def test_study_driver_progress(flags, shown, monkeypatch, tmp_path, capsys) -> None:
    """A real quick study driver (figure 2: sweeps, no optima) shows the study's steps."""
    stream = Tty()
    monkeypatch.setattr(sys, "stderr", stream)
    assert paper_driver_main(["--out", str(tmp_path), "--quick", *flags], ["fig2"]) == 0
    text = stream.getvalue()
    if not shown:
        assert text == ""
        return
    steps = _steps(text)
    sweeps = [label for *_, label in steps if label.endswith(": sweep")]
    _check_counts(steps, len(sweeps))
    assert {label.rsplit("road ", 1)[1] for label in sweeps} == {
        f"{r}: sweep" for r in Study().road_names
    }
