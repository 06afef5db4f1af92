"""One interface, several engines: ``reference`` (the definitions), ``vector``
(the same definitions per state for all actions, :mod:`.vector`), ``asp``
(explicit encoding), ``asp-factored`` and ``smt``
(:class:`~proactive_logic.vocabulary.EngineName`).

Each has ``name``, ``pool(state, K)`` (every Opp_i(a, s, k) of the pool with
its benefit term) and ``evaluate(state, K)``, which is
:func:`~proactive_logic.model.opportunity.evaluation_from_pool` of that pool.
:func:`supports` is the one place that says which systems an engine cannot
take; :func:`make_engine` refuses those with one line.
"""

from __future__ import annotations

from typing import Iterable, Protocol

from ..errors import InputError
from ..model.conventions import DEFAULT, Conventions
from ..model.opportunity import Evaluation, Opportunity
from ..model.compact import CompactStates
from ..model.system import DynamicSystem, ExplicitSystem, StateKey
from ..scenario.system import ScenarioSystem
from ..vocabulary import AspEncoding, EngineName, words
from .reference import ReferenceEngine


class Engine(Protocol):
    name: str

    def pool(self, state: StateKey, lookahead: int) -> Iterable[Opportunity]: ...

    def evaluate(self, state: StateKey, lookahead: int) -> Evaluation: ...


def supports(name: EngineName, system: DynamicSystem) -> str | None:
    """``None`` when engine ``name`` can evaluate ``system``, else why not."""
    if name is EngineName.ASP_FACTORED:
        if not isinstance(system, ScenarioSystem):
            return "asp-factored needs a scenario directory, not an explicit system"
        if system.scenario.desirability.fuse is not None:
            return "asp-factored does not encode a Des fused from several humans' (use asp, the explicit encoding)"
    return None


def make_engine(name: str, system: DynamicSystem, conventions: Conventions = DEFAULT,
                timeout: float | None = None) -> Engine:
    try:
        engine = EngineName(name)
    except ValueError:
        raise InputError(None, "engine", f"unknown engine {name!r} (expected one of {words(EngineName)})") from None
    refused = supports(engine, system)
    if refused is not None:
        raise InputError(None, "engine", refused)
    if engine is EngineName.REFERENCE:
        return ReferenceEngine(system, conventions)
    if engine is EngineName.VECTOR:
        from .arrays import ARRAY_STATES, ArrayEngine
        from .vector import VectorEngine

        if (isinstance(system, ExplicitSystem) and isinstance(system.states, CompactStates)
                and len(system.states) >= ARRAY_STATES):
            return ArrayEngine(system, conventions)      # the array path: large files are stored compactly
        return VectorEngine(system, conventions)
    if engine in (EngineName.ASP, EngineName.ASP_FACTORED):
        from .asp import AspEngine

        encoding = AspEncoding.FACTORED if engine is EngineName.ASP_FACTORED else AspEncoding.EXPLICIT
        return AspEngine(system, conventions, encoding, timeout)
    from .smt import SmtEngine

    return SmtEngine(system, conventions, timeout)


def engine_like(engine: Engine, system: DynamicSystem) -> Engine:
    """An engine of ``engine``'s kind, conventions and time limit for another
    system (the early mode's ``Sigma_I``).  The factored ASP encoding reads a
    scenario's rules, which a derived system does not have: it becomes the
    explicit encoding."""
    name = EngineName(engine.name)
    if supports(name, system) is not None and name is EngineName.ASP_FACTORED:
        name = EngineName.ASP
    return make_engine(name, system, getattr(engine, "conventions", DEFAULT), getattr(engine, "timeout", None))


def prepare(engine: Engine, states: list, lookahead: int) -> None:
    """Let an engine that solves many states at once do so."""
    batch = getattr(engine, "prepare", None)
    if batch is not None:
        batch(states, lookahead)
