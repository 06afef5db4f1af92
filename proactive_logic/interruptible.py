"""Solver calls that Ctrl-C and SIGTERM end at once.

Python runs a signal handler in the main thread only, between two bytecodes,
so a solver's C call that keeps the main thread would delay Ctrl-C (exit 130)
or SIGTERM (exit 143) until the call returns, for as long as the solver runs.
:func:`call` runs the call in a worker thread instead (z3 and clingo release
Python's lock while they compute) and waits for it in short slices, so that
the handler's ``KeyboardInterrupt`` (or :class:`~proactive_logic.cli.Terminated`)
is raised in the main thread within a slice; ``stop`` then asks the solver to
give up (z3's ``Context.interrupt``) and the exception goes on, so every
cleanup runs.

A call that cannot be stopped (a clingo grounding) is left running only where
the process ends at the interrupt: the ``proactive`` command says so with
:func:`end_process_on_interrupt`, and ends with ``os._exit`` when a call was
left behind (a C++ library still working while the interpreter and the
library's static data are torn down crashes the process).  Elsewhere (a
program that uses the toolkit as a library) such a call runs in the caller's
thread, and an interrupt waits for it.

cvc5's Python API keeps Python's lock during a check, so no thread of the
same process can act on a signal: cvc5 runs in a process of its own
(:mod:`proactive_logic.verify.cvc5_process`), killed on a signal.
"""

from __future__ import annotations

import threading
from typing import Callable, TypeVar

T = TypeVar("T")

SLICE = 0.05
"""Seconds between two looks for a signal while a solver call runs."""

GRACE = 1.0
"""Seconds a stopped solver is given to return before its worker is left behind."""


_ends_on_interrupt = False
_left_behind: list[threading.Event] = []  # the end of each call left running


def end_process_on_interrupt() -> None:
    """Say that this process ends when interrupted (see the module)."""
    global _ends_on_interrupt
    _ends_on_interrupt = True


def left_behind() -> bool:
    """Whether a call left running at an interrupt still runs (then only ``os._exit`` ends the process safely)."""
    return not all(done.is_set() for done in _left_behind)


def call(function: Callable[[], T], stop: Callable[[], object] | None = None) -> T:
    """``function()``, run so that a signal interrupts the wait for it (see the module)."""
    if stop is None and not _ends_on_interrupt:
        return function()
    outcome: list = []
    done = threading.Event()  # not Thread.join: an interrupted join can leave is_alive() wrong

    def work() -> None:
        try:
            outcome.append((True, function()))
        except BaseException as error:  # handed to the caller's thread, as raised
            outcome.append((False, error))
        finally:
            done.set()

    threading.Thread(target=work, name="solver call", daemon=True).start()
    try:
        while not done.wait(SLICE):
            pass
    except BaseException:
        _left_behind.append(done)  # first: a second signal during the grace below must not hide it
        if stop is not None:
            stop()
            done.wait(GRACE)
        raise
    ok, value = outcome[0]
    if not ok:
        raise value
    return value


def z3_check(solver, *assumptions):
    """``solver.check()`` (see :func:`call`); z3 leaves SIGINT to Python (``ctrl_c`` off),
    so Ctrl-C is the same interruption as SIGTERM, never an ``unknown`` answer."""
    solver.set("ctrl_c", False)
    return call(lambda: solver.check(*assumptions), solver.ctx.interrupt)
