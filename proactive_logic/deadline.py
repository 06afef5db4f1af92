"""A time limit shared by a run of solver calls or a search (clingo, the
explicit checker, the planner): one place that says "out of time"."""

from __future__ import annotations

import time

from .errors import SolverTimeout


class Deadline:
    """``seconds`` from now (no limit when ``None``)."""

    def __init__(self, seconds: float | None, engine: str) -> None:
        self.seconds = seconds
        self.engine = engine
        self.start = time.perf_counter()

    def remaining(self, doing: str) -> float | None:
        if self.seconds is None:
            return None
        left = self.seconds - (time.perf_counter() - self.start)
        if left <= 0:
            raise SolverTimeout(self.engine, f"{doing} took longer than {self.seconds:g} s (--solver-timeout)")
        return left
