"""``python -m quartercar`` and ``python -m quartercar.cli`` are the ``quartercar``
command: the same output and the same exit status as :func:`quartercar.cli.main`."""

from __future__ import annotations

import subprocess
import sys

import pytest

from quartercar.cli import main

MODULES = ["quartercar", "quartercar.cli"]


def _run(module: str, *argv: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", module, *argv],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )


def _in_process(capsys, *argv: str) -> tuple[int, str, str]:
    try:
        code = main(list(argv))
    except SystemExit as exc:  # argparse's --help and usage errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("module", MODULES)
def test_help_is_the_commands_help(module: str, capsys) -> None:
    proc = _run(module, "--help")
    code, out, _ = _in_process(capsys, "--help")
    assert proc.returncode == code == 0, proc.stderr
    assert proc.stdout.startswith("usage: quartercar ")
    assert proc.stdout == out


@pytest.mark.parametrize("module", MODULES)
def test_a_bad_flag_exits_2_with_one_line(module: str, capsys) -> None:
    proc = _run(module, "sweep", "--no-such-flag")
    code, _, err = _in_process(capsys, "sweep", "--no-such-flag")
    assert proc.returncode == code == 2
    assert proc.stderr == err
    assert "--no-such-flag" in proc.stderr and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
