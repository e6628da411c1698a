"""Progress of sweep, optimize and design, and the "compiling ..." line of a new
compiled structure: on a terminal (stderr) only, silenced by --quiet."""

from __future__ import annotations

import io
import os
import sys

import casadi as ca
import pytest

import quartercar.io as qio
from quartercar.cli import main
from quartercar.response.timedomain import compile as qcompile


class Tty(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


USAGE = """\
[design]
variables = ["c1"]
weights = [0.5, 0.5]
travel_limit = 0.12

[[case]]
road = "B"
speed_kmh = 60
probability = 0.6

[[case]]
road = "C"
speed_kmh = 90
probability = 0.4
"""

SIM = ["--model", "nonlinear", "--length", "150", "--gamma-step", "0.25", "--jobs", "1"]


def _stderr(argv, stream, monkeypatch, capsys) -> str:
    monkeypatch.setattr(sys, "stderr", stream)
    assert main(argv) == 0
    capsys.readouterr()
    return stream.getvalue()


@pytest.mark.parametrize(
    ("stream", "flags", "shown"),
    [(Tty(), [], True), (io.StringIO(), [], False), (Tty(), ["--quiet"], False)],
    ids=["terminal", "not-a-terminal", "quiet"],
)
def test_sweep_optimize_design_show_progress(
    stream, flags, shown, tmp_path, monkeypatch, capsys
) -> None:
    case = ["--road", "B", "--speed", "60", *SIM, *flags]
    text = _stderr(["optimize", *case], stream, monkeypatch, capsys)
    assert ("sweep" in text and "1/1" in text and "optima" in text) is shown
    usage = tmp_path / "usage.toml"
    usage.write_text(USAGE)
    again = Tty() if isinstance(stream, Tty) else io.StringIO()
    text = _stderr(["design", "--usage", str(usage), "--json", *flags], again, monkeypatch, capsys)
    assert ("3/3" in text and "design: done" in text) is shown


def test_a_new_library_says_it_compiles(tmp_path, monkeypatch) -> None:
    if qcompile.find_compiler() is None:
        pytest.skip("no C compiler")
    monkeypatch.setenv(qcompile.CACHE_ENV, str(tmp_path))
    x = ca.SX.sym("x")
    fn = ca.Function(f"qc_test_notice{os.getpid()}", [x], [2 * x])
    stream = Tty()
    qio.notices_to(stream)
    try:
        compiled = qcompile.compiled(fn)
        again = qcompile.compiled(fn)  # loaded: no second line
    finally:
        qio.notices_to(None)
    assert float(compiled(3.0)) == 6.0 and again is compiled
    lines = [line for line in stream.getvalue().split("\n") if line]
    assert len(lines) == 1 and f"compiling {fn.name()}" in lines[0]
    assert str(tmp_path) in lines[0]


@pytest.mark.parametrize(
    ("stream", "flags", "shown"),
    [(Tty(), [], True), (io.StringIO(), [], False), (Tty(), ["--quiet"], False)],
    ids=["terminal", "not-a-terminal", "quiet"],
)
def test_the_command_line_routes_notices_to_a_terminal(
    stream, flags, shown, monkeypatch, capsys
) -> None:
    import importlib

    sweep_module = importlib.import_module("quartercar.optimize.sweep")

    real = sweep_module.sweep

    def sweep(*args, **kwargs):
        qio.notice("compiling qc_fake ...")
        return real(*args, **kwargs)

    monkeypatch.setattr(sweep_module, "sweep", sweep)
    argv = ["sweep", "--model", "linear", "--road", "B", "--speed", "60", "--json", *flags]
    text = _stderr(argv, stream, monkeypatch, capsys)
    assert ("quartercar: compiling qc_fake ..." in text) is shown
    assert qio._NOTICES[0] is None  # reset when the command ends
