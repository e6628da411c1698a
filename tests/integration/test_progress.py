"""Progress on long work: a line on stderr when it is a terminal, silent otherwise
and under ``--quiet``."""

from __future__ import annotations

import io
import sys

import pytest

import quartercar.io as qio
from quartercar.cli import main
from quartercar.cli.drivers import study_driver
from quartercar.paper import report
from quartercar.parallel import run_all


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


@pytest.mark.parametrize(("flags", "shown"), [([], True), (["--quiet"], False)])
def test_paper_progress(flags, shown, monkeypatch, tmp_path, capsys) -> None:
    """The progress line ``paper`` hands to the study (the study itself is not run)."""

    def run(out, params, *, quick, progress, executor):
        progress(1, 2, "linear, road B: sweep")
        progress.close()
        return None, []

    monkeypatch.setattr(report, "run", run)
    monkeypatch.setattr(report, "summary_json", lambda ps, files: {})
    monkeypatch.setattr(report, "summary_text", lambda ps, files: "")
    text = _stderr_of(["paper", "--quick", *flags], Tty(), monkeypatch, tmp_path, capsys)
    assert ("1/2" in text and "road B" in text) is shown


@pytest.mark.parametrize(("flags", "shown"), [([], True), (["--quiet"], False)])
def test_study_driver_progress(flags, shown, monkeypatch, tmp_path, capsys) -> None:
    def job(out, params, quick, progress):
        with qio.reporting(progress, "the study"):
            qio.report(1, 2, "half")
        return None, []

    stream = Tty()
    monkeypatch.setattr(sys, "stderr", stream)
    assert study_driver(["--out", str(tmp_path), *flags], None, job) == 0
    assert ("1/2" in stream.getvalue() and "the study: half" in stream.getvalue()) is shown
