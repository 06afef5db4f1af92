"""Running clingo under a time limit: one place that turns its failures into errors.

A grounding error, an interrupted solve or a timeout raises
:class:`~proactive_logic.errors.SolverError` / ``SolverTimeout``; none of them
is ever read as an answer.
"""

from __future__ import annotations

import time
from typing import Callable

from ..deadline import Deadline
from .. import interruptible
from ..interruptible import SLICE
from ..errors import SolverError, SolverTimeout


def control(arguments: list[str], engine: str):
    """A ``clingo.Control`` whose messages are kept for the error line."""
    import clingo

    messages: list[str] = []
    ctl = clingo.Control(arguments + ["--warn=none"], logger=lambda code, msg: messages.append(msg), message_limit=5)
    return ctl, messages


def grounding_failed(engine: str, messages: list[str], error: Exception) -> SolverError:
    detail = " ".join(" ".join(messages).split()) or str(error)
    return SolverError(engine, f"grounding failed: {detail}")


def ground(ctl, parts: list) -> None:
    """``ctl.ground(parts)``, waited for so that a signal is acted on at once (clingo
    cannot stop a grounding: its thread is left behind and ends with the process)."""
    interruptible.call(lambda: ctl.ground(parts))


def solve(ctl, deadline: Deadline, on_model: Callable) -> bool:
    """Solve; ``True`` if satisfiable.  Timeouts and interruptions raise.  The
    wait is in slices, so that a signal is acted on at once (leaving the
    ``with`` cancels the search)."""
    remaining = deadline.remaining("grounding")
    until = None if remaining is None else time.perf_counter() + remaining
    with ctl.solve(on_model=on_model, async_=True) as handle:
        while not handle.wait(SLICE if until is None else max(0.0, min(SLICE, until - time.perf_counter()))):
            if until is not None and time.perf_counter() >= until:
                handle.cancel()
                raise SolverTimeout(deadline.engine, f"no answer within {deadline.seconds:g} s (--solver-timeout)")
        result = handle.get()
    if result.interrupted:
        raise SolverError(deadline.engine, "the solve was interrupted")
    return bool(result.satisfiable)
