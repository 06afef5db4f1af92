"""Running independent cells on Dask: an embedded ``LocalCluster`` on this
machine, or an existing cluster named by its scheduler's address.

:func:`run_cells` submits one task per cell, reports each as it finishes
(``on_done``, for a progress bar) and returns the results in the cells'
order, so that the answer never depends on the number of workers or on the
order in which they finish (nor on how cells are grouped in tasks: at most
:data:`TASKS_PER_WORKER` tasks a worker, each of consecutive cells).  A cell whose task did not return (its worker
died, its function could not be loaded there) is a :class:`Crashed` result;
the other cells are kept.  Tasks report their own errors in their results
(``proactive sweep``'s and ``prove --sweep``'s do).

The embedded cluster (:mod:`.cluster_host`) has ``workers`` processes of
one thread each (the solvers and the planner are single-threaded and some
keep Python's lock), no dashboard, its scheduler on a free port of
127.0.0.1, and its working files in a temporary directory of its own,
removed with it.  It runs in a session of its own, as ``cvc5`` does
(:mod:`proactive_logic.verify.cvc5_process`): a terminal's Ctrl-C reaches
only the command, which then kills the cluster's processes at once, as it
does when the cells are done (nothing in them is worth a graceful close);
if the command itself is killed, the cluster sees its input end and closes.
Dask is imported only here, only when a cluster is asked for; its own log
lines are not the command's answer (they are silenced).
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Sequence

from ..errors import ExitCode, InputError, SolverError, one_line

HOST = Path(__file__).with_name("cluster_host.py")
TASKS_PER_WORKER = 32
MAX_TASKS = 1_000
"""The most Dask tasks of one run (and of :data:`TASKS_PER_WORKER` per worker): beyond, each task
runs a chunk of consecutive cells.  A cell of a run takes a few milliseconds, a task's bookkeeping
about as much, and a chunk's cells share their worker's cache; 32 tasks per worker still even out
cells of unequal cost."""
CONNECT_TIMEOUT = 10.0
"""Seconds to reach a scheduler named by ``--scheduler`` (and for it to have a worker)."""
START_TIMEOUT = 120.0
"""Seconds the embedded cluster may take to start."""
QUIET = {"DASK_LOGGING__DISTRIBUTED": "critical", "DASK_LOGGING__TORNADO": "critical"}
LOGGERS = ("distributed", "tornado")


@dataclass(frozen=True)
class Crashed:
    """A cell whose task did not return a result: its worker died or could not
    load the task (exit code 3, as a crashed solver), or the task raised (70, a bug)."""

    problem: str
    exit_code: int = ExitCode.SOLVER_FAILURE


@dataclass(frozen=True)
class Ran:
    """What :func:`run_cells` returns: the results in the cells' order, and the workers that ran them."""

    results: list
    workers: int
    scheduler: str | None   # the address given, or None for the embedded cluster
    usage: list = field(default_factory=list)   # with ``measured``: each chunk's worker usage (executors.Usage)


def default_workers(cells: int) -> int:
    """This machine's cores (those this process may use), at most one per cell."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        cores = os.cpu_count() or 1
    return max(1, min(cores, cells))


def run_cells(task: Callable[..., Any], cells: Sequence[tuple], workers: int | None = None,
              scheduler: str | None = None, on_done: Callable[[int, Any], None] | None = None,
              measured: bool = False) -> Ran:
    """``task(*cell)`` for every cell, on the embedded cluster (``workers``
    processes, default :func:`default_workers`) or on the one whose scheduler
    is at ``scheduler`` (``tcp://host:port``); ``on_done(index, result)`` as
    each finishes, in the order they finish; ``measured``: with each worker's
    CPU time and peak memory (:func:`~.executors.measured_chunk`)."""
    if workers is not None and scheduler is not None:
        raise InputError(None, "--workers", "sets the embedded cluster's workers; the cluster at --scheduler has its own")
    results: list = [None] * len(cells)
    if not cells:
        return Ran(results, 0, scheduler)
    try:
        import distributed  # its import sets its loggers' levels: they are quietened after
    except ImportError as error:
        raise SolverError("dask", f"cannot import dask.distributed ({error}): pip install 'dask[distributed]'") from None
    names = [n for n in list(logging.root.manager.loggerDict) if n.split(".")[0] in LOGGERS] + list(LOGGERS)
    levels = {name: logging.getLogger(name).level for name in names}  # distributed.client has a level of its own
    for name in names:
        logging.getLogger(name).setLevel(logging.CRITICAL)
    host = client = directory = None
    done = False  # else a signal or an error ends the run
    try:
        if scheduler is None:
            workers = workers or default_workers(len(cells))
            directory = tempfile.mkdtemp(prefix="proactive-dask-")
            host, address = _start(workers, directory)
            client = _connect(distributed, address, "the embedded cluster")
        else:
            client = _connect(distributed, scheduler, f"the scheduler at {scheduler}")
            workers = len(client.scheduler_info().get("workers", {}))
        token = os.urandom(6).hex()  # this run's tasks apart from any other on a shared cluster
        size = -(-len(cells) // min(MAX_TASKS, TASKS_PER_WORKER * max(1, workers)))
        chunks = [list(range(start, min(start + size, len(cells)))) for start in range(0, len(cells), size)]
        from .executors import measured_chunk
        submitted = client.map(measured_chunk if measured else run_chunk, [task] * len(chunks),
                               [[cells[i] for i in chunk] for chunk in chunks],
                               key=[f"proactive-{token}-{n}" for n in range(len(chunks))], pure=False)
        usage: list = []
        futures = {future: chunk for future, chunk in zip(submitted, chunks)}
        for future, answer in distributed.as_completed(submitted, loop=client.loop, with_results=True,
                                                       raise_errors=False):
            chunk = futures[future]
            if future.status != "finished":
                lost = isinstance(answer, (distributed.KilledWorker, ImportError, OSError))
                crash = Crashed(one_line(f"the task did not return: {type(answer).__name__}: {answer}"),
                                ExitCode.SOLVER_FAILURE if lost else ExitCode.INTERNAL)
                answer = [crash] * len(chunk)
            elif measured:
                answer, used = answer
                usage.append(used)
            for i, result in zip(chunk, answer):
                results[i] = result
                if on_done is not None:
                    on_done(i, result)
        del submitted, futures
        done = True
        return Ran(results, workers, scheduler, usage)
    finally:
        try:
            if host is not None and not done:
                _kill(host)           # a signal, an error: the embedded cluster at once
            if client is not None:
                with contextlib.suppress(Exception):
                    client.close(timeout=2 if done else 0.5)
            if host is not None:      # nothing in it is worth a graceful close (its files are removed)
                _kill(host)
        finally:
            if directory is not None:
                shutil.rmtree(directory, ignore_errors=True)
            if done:  # else the client may still complain of its lost scheduler while the command ends
                for name, level in levels.items():
                    logging.getLogger(name).setLevel(level)


def run_chunk(task: Callable[..., Any], cells: list[tuple]) -> list:
    """``task(*cell)`` for each cell of a chunk, in a worker (one Dask task for several cells)."""
    return [task(*cell) for cell in cells]


def _start(workers: int, directory: str) -> tuple[subprocess.Popen, str]:
    """The embedded cluster's process, started, and its scheduler's address."""
    root = str(Path(__file__).resolve().parents[2])   # where this package is, for the workers to import it
    path = os.environ.get("PYTHONPATH")
    env = {**os.environ, **QUIET, "DASK_TEMPORARY_DIRECTORY": directory,
           "PYTHONPATH": root + (os.pathsep + path if path else "")}
    errors = tempfile.TemporaryFile(dir=directory)
    try:
        host = subprocess.Popen([sys.executable, str(HOST), str(workers), directory], stdin=subprocess.PIPE,
                                stdout=subprocess.PIPE, stderr=errors, env=env, start_new_session=True)
    except OSError as error:
        errors.close()
        raise SolverError("dask", f"could not start the embedded cluster: {error.strerror or error}") from None
    try:
        line = _line(host, START_TIMEOUT)
        try:
            got = json.loads(line) if line else {}
        except ValueError:
            got = {"error": f"it answered something else than its address: {line[:80]!r}"}
        if "address" not in got:
            errors.seek(0)
            last = (errors.read().decode(errors="replace").strip().splitlines() or [""])[-1]
            why = got.get("error") or (f"it ended (exit {host.poll()}){': ' + last if last else ''}" if not line
                                       else "no address")
            raise SolverError("dask", one_line(f"the embedded cluster did not start: {why}"))
    except BaseException:
        _kill(host)
        raise
    finally:
        errors.close()
    return host, got["address"]


def _line(host: subprocess.Popen, timeout: float) -> str:
    """The host's first line (a signal interrupts the wait), or '' when it ends or takes too long."""
    assert host.stdout is not None
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        ready, _, _ = select.select([host.stdout], [], [], 0.1)
        if ready:
            return host.stdout.readline().decode(errors="replace").strip()
    return ""


def _kill(host: subprocess.Popen) -> None:
    """Kill the embedded cluster's session: its process and every worker."""
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(host.pid, signal.SIGKILL)
    host.wait()
    for stream in (host.stdin, host.stdout):
        with contextlib.suppress(OSError):
            if stream is not None:
                stream.close()


def _connect(distributed, address: str, what: str):
    """A client of the scheduler at ``address`` that has at least one worker, or one line.  The
    connection is made in a thread and waited for at most :data:`CONNECT_TIMEOUT`:
    an endpoint that accepts and never answers, or answers something else than Dask, is a
    :class:`SolverError` like one that refuses."""
    if "://" not in address or _malformed(address):
        raise InputError(None, "--scheduler", f"expected a scheduler's address such as tcp://host:8786, got {address!r}")
    _quiet_half_built_clients()
    found: dict = {}

    def connect() -> None:
        try:
            found["client"] = distributed.Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except BaseException as error:       # whatever the endpoint made of it: reported below
            found["error"] = error

    thread = threading.Thread(target=connect, name="proactive-dask-connect", daemon=True)
    thread.start()
    thread.join(CONNECT_TIMEOUT)        # a hard limit: Dask's own timeout is not kept by an endpoint that never answers
    error = found.get("error")
    if isinstance(error, KeyboardInterrupt):
        raise error
    if "client" not in found:
        why = "no answer" if thread.is_alive() else (
            f"{type(error).__name__}: {error}" if isinstance(error, (OSError, TimeoutError))
            else f"what answers there is not a Dask scheduler: {type(error).__name__}")
        raise SolverError("dask", one_line(f"cannot reach {what} within {CONNECT_TIMEOUT:g} s ({why})"))
    client = found["client"]
    try:
        client.wait_for_workers(1, timeout=CONNECT_TIMEOUT)
    except Exception:
        client.close()
        raise SolverError("dask", f"{what} has no worker (waited {CONNECT_TIMEOUT:g} s)") from None
    return client


def _malformed(address: str) -> bool:
    """An address whose form is wrong (no port, an unknown protocol), as opposed to one that cannot be reached."""
    protocol, _, rest = address.partition("://")
    host, _, port = rest.rpartition(":")
    return protocol not in ("tcp", "tls", "inproc", "ucx", "ws", "wss") or not host or not port.isdigit()


def _quiet_half_built_clients() -> None:
    """A client that failed to connect is collected later; its ``__del__`` complaint is not the answer."""
    previous = sys.unraisablehook
    if getattr(previous, "proactive_dask", False):
        return

    def hook(unraisable) -> None:
        where = getattr(unraisable.object, "__module__", None) or getattr(type(unraisable.object), "__module__", "")
        if str(where).startswith("distributed"):
            return
        previous(unraisable)

    hook.proactive_dask = True  # type: ignore[attr-defined]
    sys.unraisablehook = hook
