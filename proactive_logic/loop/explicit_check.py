"""The explicit-state checker: depth-first over the loop, one formula progressed along.

At position i of a trace the formula still to be met is progressed through
the observation (:func:`proactive_logic.ltlf.semantics.progress`); where the
trace ends it is decided by :func:`~proactive_logic.ltlf.semantics.at_end`.
A search node is (decision state, position, obligation); a node from which no
violation was found is remembered, so each is explored once.
"""

from __future__ import annotations

from ..deadline import Deadline
from ..ltlf.semantics import TRUE, at_end, progress
from ..ltlf.syntax import Formula
from .graph import LoopGraph
from .trace import Trace, TraceStep


def find_violation(graph: LoopGraph, formula: Formula, timeout: float | None = None) -> Trace | None:
    """A maximal trace on which ``formula`` fails at position 0, or ``None``; a search
    longer than ``timeout`` seconds raises ``SolverTimeout`` (never read as an answer)."""
    deadline = Deadline(timeout, "check (explicit)")
    steps = 0
    loop = graph.loop
    safe: set = set()
    # each frame: (state, position, obligation, pending (outcome, next state) pairs)
    path: list[TraceStep] = []

    def options(state, position, obligation):
        out = []
        obs = loop.observation(state)
        for r in loop.order(loop.turn(state).outcomes):
            if graph.ends(r, position):
                if not at_end(obligation, obs):
                    return None, r  # violated here
                continue
            rest = progress(obligation, obs)
            if rest == TRUE:
                continue
            out.extend((r, t, rest) for t in loop.order(loop.successors(r)))
        return out, None

    start = graph.start
    frames = []
    todo, hit = options(start, 0, formula)
    if hit is not None:
        return Trace((TraceStep(start, hit),))
    frames.append((start, 0, formula, todo))
    while frames:
        steps += 1
        if steps % 1024 == 0:
            deadline.remaining("the search")
        state, position, obligation, todo = frames[-1]
        if not todo:
            frames.pop()
            safe.add((state, position, obligation))
            if path:
                path.pop()
            continue
        r, t, rest = todo.pop(0)
        key = (t, position + 1, rest)
        if key in safe:
            continue
        nxt, hit = options(t, position + 1, rest)
        path.append(TraceStep(state, r))
        if hit is not None:
            return Trace(tuple(path) + (TraceStep(t, hit),))
        frames.append((t, position + 1, rest, nxt))
    return None
