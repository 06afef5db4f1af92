"""A trace of the closed loop: ``s_0, r_0, s_1, r_1, ..., s_n, r_n``."""

from __future__ import annotations

from dataclasses import dataclass

from ..model.system import StateKey

TRACE_FORMAT = "proactive-logic/trace@1"
"""The ``format`` of a trace file (``check --trace-out``, ``graph --trace``)."""


@dataclass(frozen=True)
class TraceStep:
    state: StateKey    # s_i, where the policy decides
    outcome: StateKey  # r_i, the state the robot's turn left (s_i itself when it did nothing or was ignored)


@dataclass(frozen=True)
class Trace:
    steps: tuple[TraceStep, ...]

    def __len__(self) -> int:
        return len(self.steps)

    @property
    def states(self) -> list:
        return [s.state for s in self.steps]
