"""Where a sweep's cells run, sized to the work (issue 34).

``--scheduler ADDRESS`` runs them on that Dask cluster and ``--workers N`` on
an embedded one of N workers (:mod:`.cluster`), as always.  Otherwise the sweep
sizes itself: the first cell runs in this process, its CPU time times the
number of cells is the estimated work, and

- below :data:`POOL_SECONDS` the other cells run here too, one after the other
  (a pool's start and its results' pickling would cost more than they save);
- below :data:`DASK_SECONDS` they run in a pool of forked processes, one per
  core (at most one per cell), which start in milliseconds with this
  process's caches (the scenario read, the PDDL grounded);
- above, on the embedded Dask cluster, whose 2.5 s start is then a few per cent
  of the work and which reports a worker that dies as a failed cell.

``--executor in-process|pool|dask`` chooses one whatever the work.  The two
thresholds are measured by ``benchmarks/sweep.py`` (docs/performance.md).  Each
way reports what its workers spent: their CPU time and peak memory, a row per
worker process (this process for ``in-process``).  The cells come back in their
order whichever way ran them; a pool worker that dies fails its own cells only
(the pool is then rebuilt for the rest).
"""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import os
import resource
import time
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from ..errors import ExitCode, one_line
from ..vocabulary import words
from . import cluster
from .cluster import Crashed, Ran, default_workers

AUTO, IN_PROCESS, POOL, DASK = "auto", "in-process", "pool", "dask"
EXECUTORS = (AUTO, IN_PROCESS, POOL, DASK)
POOL_SECONDS = 0.1
"""Estimated CPU seconds of a whole sweep below which its cells run in this process."""
DASK_SECONDS = 300.0
"""... above which they run on the embedded Dask cluster (its start is under 1 % of the work)."""


@dataclass(frozen=True)
class Usage:
    """What one worker process spent: CPU seconds (user + system) and peak memory."""

    pid: int
    cpu_seconds: float
    max_rss_mb: float


def usage_now() -> Usage:
    own = resource.getrusage(resource.RUSAGE_SELF)
    return Usage(os.getpid(), own.ru_utime + own.ru_stime, own.ru_maxrss / 1024)


def measured_chunk(task: Callable[..., Any], cells: list[tuple]) -> tuple[list, Usage]:
    """``task(*cell)`` for each cell of a chunk, and the worker's usage after it."""
    return [task(*cell) for cell in cells], usage_now()


def run(task: Callable[..., Any], cells: Sequence[tuple], workers: int | None = None, scheduler: str | None = None,
        executor: str = AUTO, on_done: Callable[[int, Any], None] | None = None) -> tuple[Ran, str, list[Usage]]:
    """Every cell (see the module text): the results in order, the way that ran them, the workers' usage."""
    if executor not in EXECUTORS:
        raise ValueError(f"executor {executor!r} (expected one of {words(EXECUTORS)})")
    results: list = [None] * len(cells)

    def done(i: int, result) -> None:
        results[i] = result
        if on_done is not None:
            on_done(i, result)

    if scheduler is not None or workers is not None or executor == DASK:
        return _dask(task, cells, workers, scheduler, on_done)
    if not cells:
        return Ran(results, 0, None), IN_PROCESS, []
    start = 0
    if executor == AUTO:
        began = time.process_time()
        done(0, task(*cells[0]))
        estimate = (time.process_time() - began) * len(cells)
        start = 1
        executor = IN_PROCESS if estimate < POOL_SECONDS or len(cells) == 1 else POOL if estimate < DASK_SECONDS \
            else DASK
        if executor == DASK:
            ran, way, usage = _dask(task, cells[1:], None, None,
                                    None if on_done is None else (lambda i, r: on_done(i + 1, r)))
            return Ran([results[0], *ran.results], ran.workers, None), way, usage
    if executor == IN_PROCESS:
        before = usage_now()
        for i in range(start, len(cells)):
            done(i, task(*cells[i]))
        after = usage_now()
        return Ran(results, 1, None), IN_PROCESS, [Usage(after.pid, after.cpu_seconds - before.cpu_seconds,
                                                         after.max_rss_mb)]
    return _pool(task, cells, start, done, results)


def _dask(task, cells, workers, scheduler, on_done) -> tuple[Ran, str, list[Usage]]:
    ran = cluster.run_cells(task, cells, workers, scheduler, on_done, measured=True)
    by_worker: dict[int, Usage] = {}
    for u in ran.usage:
        if u.pid not in by_worker or u.cpu_seconds > by_worker[u.pid].cpu_seconds:
            by_worker[u.pid] = u
    return Ran(ran.results, ran.workers, ran.scheduler), DASK, sorted(by_worker.values(), key=lambda u: u.pid)


def _pool(task, cells, start: int, done, results: list) -> tuple[Ran, str, list[Usage]]:
    todo = list(range(start, len(cells)))
    workers = default_workers(len(todo))
    size = max(1, -(-len(todo) // (cluster.TASKS_PER_WORKER * workers)))
    chunks = [todo[i:i + size] for i in range(0, len(todo), size)]
    usage: dict[int, Usage] = {}
    context = multiprocessing.get_context("fork")
    while chunks:
        with concurrent.futures.ProcessPoolExecutor(workers, mp_context=context) as pool:
            futures = {pool.submit(measured_chunk, task, [cells[i] for i in chunk]): chunk for chunk in chunks}
            left = []
            for future in concurrent.futures.as_completed(futures):
                chunk = futures[future]
                try:
                    answers, used = future.result()
                except concurrent.futures.process.BrokenProcessPool:
                    left.append(chunk)
                    continue
                except Exception as error:  # the task raised: a bug, as on Dask
                    answers, used = [Crashed(one_line(f"the task raised {type(error).__name__}: {error}"),
                                             ExitCode.INTERNAL)] * len(chunk), None
                if used is not None and (used.pid not in usage or used.cpu_seconds > usage[used.pid].cpu_seconds):
                    usage[used.pid] = used
                for i, result in zip(chunk, answers):
                    done(i, result)
        chunks = []
        # a worker died and the pool with it: each cell it had not answered again, alone in a pool of its own,
        # so that only the cell whose worker dies fails
        for i in (i for chunk in left for i in chunk):
            with concurrent.futures.ProcessPoolExecutor(1, mp_context=context) as alone:
                try:
                    answers, used = alone.submit(measured_chunk, task, [cells[i]]).result()
                except concurrent.futures.process.BrokenProcessPool:
                    answers, used = [Crashed("the task did not return: its worker process died")], None
            if used is not None:
                usage[used.pid] = used
            done(i, answers[0])
    return Ran(results, workers, None), POOL, sorted(usage.values(), key=lambda u: u.pid)
