"""One interface, several engines: ``reference``, ``asp`` (explicit encoding),
``asp-factored`` and ``smt``.  Each has ``name``, ``pool(state, K)`` (every
Opp_i(a, s, k) of the pool with its benefit term) and ``evaluate(state, K)``."""

from __future__ import annotations

from typing import Iterable, Protocol

from .conventions import DEFAULT, Conventions
from .eqm import Evaluation, Opportunity, ReferenceEngine
from .errors import InputError
from .model import DynamicSystem, StateKey
from .scenario.system import ScenarioSystem

ENGINE_NAMES = ("reference", "asp", "asp-factored", "smt")


class Engine(Protocol):
    name: str

    def pool(self, state: StateKey, horizon: int) -> Iterable[Opportunity]: ...

    def evaluate(self, state: StateKey, horizon: int) -> Evaluation: ...


def make_engine(name: str, system: DynamicSystem, conventions: Conventions = DEFAULT,
                timeout: float | None = None) -> Engine:
    if name == "reference":
        return ReferenceEngine(system, conventions)
    if name in ("asp", "asp-factored"):
        from .asp_engine import AspEngine

        if name == "asp-factored" and not isinstance(system, ScenarioSystem):
            raise InputError(None, "--engine", "asp-factored needs a scenario directory, not an explicit system")
        return AspEngine(system, conventions, "factored" if name == "asp-factored" else "explicit", timeout)
    if name == "smt":
        from .smt_engine import SmtEngine

        return SmtEngine(system, conventions, timeout)
    raise InputError(None, "--engine", f"unknown engine {name!r} (expected one of {', '.join(ENGINE_NAMES)})")


def prepare(engine: Engine, states: list, horizon: int) -> None:
    """Let an engine that solves many states at once do so."""
    batch = getattr(engine, "prepare", None)
    if batch is not None:
        batch(states, horizon)
