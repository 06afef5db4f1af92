"""The part of a closed loop that traces from a start state can reach within H steps."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from ..errors import InputError
from ..model.system import StateKey
from .closed_loop import ClosedLoop


@dataclass(frozen=True)
class LoopGraph:
    """Every decision state at positions 0..H, with the trace counts.

    ``length`` is H: given by the user (``bounded``), or, with no length,
    the length of the longest trace (the loop must then be acyclic).
    """

    loop: ClosedLoop
    start: StateKey
    length: int
    bounded: bool
    positions: tuple[frozenset, ...]  # positions[i]: the decision states a trace can be in at position i

    def ends(self, outcome: StateKey, position: int) -> bool:
        """A trace whose robot turn at ``position`` left ``outcome`` ends there."""
        return position >= self.length or not self.loop.successors(outcome)

    @cached_property
    def decision_states(self) -> list:
        return self.loop.order(set().union(*self.positions))

    def states_covered(self) -> int:
        """Distinct world states on the traces: decision states and the robot's outcomes."""
        seen = set()
        for i, layer in enumerate(self.positions):
            for s in layer:
                seen.add(s)
                seen.update(self.loop.turn(s).outcomes)
        return len(seen)

    def traces(self) -> int:
        """How many maximal traces there are (each ``s_0, r_0, ..., s_n`` counted once)."""
        counts: dict[StateKey, int] = {}
        for i in range(len(self.positions) - 1, -1, -1):
            below = counts
            counts = {}
            for s in self.positions[i]:
                total = 0
                for r in self.loop.turn(s).outcomes:
                    total += 1 if self.ends(r, i) else sum(below[t] for t in self.loop.successors(r))
                counts[s] = total
        return counts[self.start]


def explore(loop: ClosedLoop, start: StateKey, length: int | None) -> LoopGraph:
    """The loop from ``start``, H steps deep (to the end of the free-run when ``length`` is None)."""
    if length is None:
        length = _longest_trace(loop, start)
        bounded = False
    else:
        bounded = True
    positions = [frozenset((start,))]
    for i in range(length):
        nxt = set()
        for s in positions[-1]:
            for r in loop.turn(s).outcomes:
                nxt.update(loop.successors(r))
        if not nxt:
            break
        positions.append(frozenset(nxt))
    for s in positions[-1]:
        loop.turn(s)
    return LoopGraph(loop, start, length, bounded, tuple(positions))


def _longest_trace(loop: ClosedLoop, start: StateKey) -> int:
    """Steps on the longest trace from ``start``; a cycle is bad input (give a length)."""
    label = loop.system.label
    depth: dict[StateKey, int] = {}
    on_path: dict[StateKey, int] = {}
    path: list = []
    stack: list[tuple[StateKey, list]] = [(start, _next_states(loop, start))]
    on_path[start] = 0
    path.append(start)
    while stack:
        s, todo = stack[-1]
        if todo:
            t = todo.pop()
            if t in on_path:
                cycle = " -> ".join(label(x) for x in path[on_path[t]:] + [t])
                raise InputError(None, "--length", f"the closed loop from {label(start)} has a cycle ({cycle}); "
                                                    "give a length H")
            if t not in depth:
                on_path[t] = len(path)
                path.append(t)
                stack.append((t, _next_states(loop, t)))
            continue
        stack.pop()
        path.pop()
        del on_path[s]
        depth[s] = max((1 + depth[t] for t in _next_states(loop, s)), default=0)
    return depth[start]


def _next_states(loop: ClosedLoop, s: StateKey) -> list:
    return loop.order({t for r in loop.turn(s).outcomes for t in loop.successors(r)})
