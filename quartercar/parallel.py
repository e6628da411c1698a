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
from concurrent.futures import Executor, Future, ProcessPoolExecutor, ThreadPoolExecutor
from typing import Any, Generic, TypeVar

from quartercar.errors import ParameterError
from quartercar.io import report, reporting

__all__ = ["Pending", "run_all", "submit_all", "default_executor", "default_jobs"]

T = TypeVar("T")
U = TypeVar("U")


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


_UNSET = object()


class Pending(Generic[T]):
    """Work handed to an executor, collected when its result is needed.

    :meth:`result` waits for the tasks in submission order, reports each
    one (:func:`quartercar.io.report`) and returns ``finish(results)``
    (computed once); :meth:`cancel` cancels the tasks not yet started, e.g.
    when the caller fails before collecting them.

    Parameters
    ----------
    futures : list of concurrent.futures.Future
        The tasks (none: the result is already known to ``finish``).
    finish : callable
        ``results -> value``, from the tasks' results in submission order.
    """

    def __init__(self, futures: list[Future], finish: Callable[[list[Any]], T]) -> None:
        self._futures = futures
        self._finish = finish
        self._value: Any = _UNSET

    @classmethod
    def ready(cls, value: T) -> Pending[T]:
        """A result already computed."""
        return cls([], lambda _: value)

    def then(self, fn: Callable[[T], U]) -> Pending[U]:
        """A pending ``fn(self.result())`` (the same tasks)."""
        return Pending(self._futures, lambda results: fn(self._finish(results)))

    def result(self) -> T:
        """Wait for the tasks and return the finished result."""
        if self._value is _UNSET:
            results = []
            if self._futures:
                report(0, len(self._futures))
            for future in self._futures:
                results.append(future.result())
                report(len(results), len(self._futures))
            self._value = self._finish(results)
        return self._value

    def cancel(self) -> None:
        """Cancel the tasks that have not started (their results are dropped)."""
        for future in self._futures:
            future.cancel()


def submit_all(
    fn: Callable[[Any], T], tasks: Iterable[Any], executor: Executor | None
) -> Pending[list[T]]:
    """``[fn(t) for t in tasks]`` submitted to ``executor``, collected later, in order.

    Without an executor (or with one task) the tasks run at once. A task's
    own reports are silenced, so that nested runs do not garble the count.
    """
    tasks = list(tasks)
    if executor is None or len(tasks) <= 1:
        out: list[T] = []
        report(0, len(tasks))
        for t in tasks:
            out.append(_unreported(fn, t))
            report(len(out), len(tasks))
        return Pending.ready(out)
    if isinstance(executor, ThreadPoolExecutor):
        raise ParameterError(
            "executor must run tasks in separate processes (ProcessPoolExecutor or a "
            "dask.distributed executor): CasADi functions are not thread-safe"
        )
    # a forked worker inherits the reporting block: silence it there too
    task = functools.partial(_unreported, fn)
    return Pending([executor.submit(task, t) for t in tasks], lambda results: results)


def run_all(fn: Callable[[Any], T], tasks: Iterable[Any], executor: Executor | None) -> list[T]:
    """``[fn(t) for t in tasks]``, on ``executor`` when given, in order.

    Each finished task is reported (:func:`quartercar.io.report`); a task's
    own reports are silenced, so that nested runs do not garble the count.
    """
    return submit_all(fn, tasks, executor).result()
