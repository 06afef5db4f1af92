"""Running clingo under a time limit: one place that turns its failures into errors.

A grounding error, an interrupted solve or a timeout raises
:class:`~proactive_logic.errors.SolverError` / ``SolverTimeout``; none of them
is ever read as an answer.
"""

from __future__ import annotations

from typing import Callable

from ..deadline import Deadline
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


def solve(ctl, deadline: Deadline, on_model: Callable) -> bool:
    """Solve; ``True`` if satisfiable.  Timeouts and interruptions raise."""
    remaining = deadline.remaining("grounding")
    with ctl.solve(on_model=on_model, async_=True) as handle:
        finished = handle.wait(remaining) if remaining is not None else handle.wait()
        if not finished:
            handle.cancel()
            raise SolverTimeout(deadline.engine, f"no answer within {deadline.seconds:g} s (--solver-timeout)")
        result = handle.get()
    if result.interrupted:
        raise SolverError(deadline.engine, "the solve was interrupted")
    return bool(result.satisfiable)
