"""The one signal mechanism of :mod:`quartercar.io`: raised at once under
:func:`~quartercar.io.signal_policy`, held to the end by
:func:`~quartercar.io.write_files`, SIGTERM always a :class:`~quartercar.io.Terminated`."""

from __future__ import annotations

import os
import signal

import pytest

from quartercar import io as qio


def _signal_on_first_file(monkeypatch, signum: int) -> None:
    real = qio.atomic_open
    state = {"n": 0}

    def open_and_signal(path, mode="w"):
        state["n"] += 1
        if state["n"] == 1:
            os.kill(os.getpid(), signum)
        return real(path, mode)

    monkeypatch.setattr(qio, "atomic_open", open_and_signal)


@pytest.mark.parametrize(
    ("signum", "status"),
    [(signal.SIGTERM, qio.EXIT_TERMINATED), (signal.SIGINT, qio.EXIT_INTERRUPTED)],
)
def test_a_signal_while_writing_is_held_then_raised_as_itself(
    tmp_path, monkeypatch, signum: int, status: int
) -> None:
    _signal_on_first_file(monkeypatch, signum)
    before = signal.getsignal(signum)
    with pytest.raises(KeyboardInterrupt) as info, qio.signal_policy():
        qio.write_files(tmp_path, {"a.txt": b"a", "b.txt": b"b", "c.txt": b"c"})
    assert qio.interrupt_status(info.value)[0] == status
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.txt", "c.txt"]
    assert signal.getsignal(signum) is before  # both handlers restored


def test_the_policy_raises_at_once_and_remembers_a_swallowed_interrupt() -> None:
    reached = False
    with qio.signal_policy():
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            reached = True
        except qio.Terminated:
            pass  # as a solver that swallows it would
        with pytest.raises(qio.Terminated):
            qio.raise_pending_interrupt()
        qio.raise_pending_interrupt()  # raised once only
    assert not reached
