"""Running independent cases on a ``concurrent.futures.Executor``.

Any executor that runs tasks in other *processes* works: a local
``ProcessPoolExecutor`` or a ``dask.distributed`` client's executor
(``client.get_executor()``). Results never depend on the executor: every task
is a pure function of its arguments (seeds included), and results are
collected in submission order. Thread pools are refused, because CasADi's
Functions and solvers are not safe to call from several threads at once.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable, Iterable
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor
from typing import Any, TypeVar

from quartercar.errors import ParameterError
from quartercar.io import report, reporting

__all__ = ["run_all", "default_executor", "default_jobs"]

T = TypeVar("T")


def default_jobs() -> int:
    """Number of usable cores."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def default_executor(jobs: int | None = None) -> Executor | None:
    """A process pool of ``jobs`` workers (default: the cores); None for 1 job."""
    n = default_jobs() if jobs is None else jobs
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ParameterError(f"jobs must be a positive integer, got {jobs!r}")
    if n == 1:
        return None
    return ProcessPoolExecutor(max_workers=n)


def _unreported(fn: Callable[[Any], T], task: Any) -> T:
    with reporting(None, ""):
        return fn(task)


def run_all(fn: Callable[[Any], T], tasks: Iterable[Any], executor: Executor | None) -> list[T]:
    """``[fn(t) for t in tasks]``, on ``executor`` when given, in order.

    Each finished task is reported (:func:`quartercar.io.report`); a task's
    own reports are silenced, so that nested runs do not garble the count.
    """
    tasks = list(tasks)
    if executor is None or len(tasks) <= 1:
        results = (_unreported(fn, t) for t in tasks)
    else:
        if isinstance(executor, ThreadPoolExecutor):
            raise ParameterError(
                "executor must run tasks in separate processes (ProcessPoolExecutor or a "
                "dask.distributed executor): CasADi functions are not thread-safe"
            )
        # a forked worker inherits the reporting block: silence it there too
        results = executor.map(functools.partial(_unreported, fn), tasks)
    out = []
    report(0, len(tasks))
    for result in results:
        out.append(result)
        report(len(out), len(tasks))
    return out
