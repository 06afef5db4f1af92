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

from dataclasses import dataclass
from typing import Callable, Iterable, Protocol

from ..errors import InputError
from ..model.conventions import DEFAULT, Conventions
from ..model.opportunity import Evaluation, Opportunity
from ..model.compact import CompactStates
from ..model.system import DynamicSystem, ExplicitSystem, StateKey
from ..scenario.system import ScenarioSystem
from ..vocabulary import ENGINE_DOES, AspEncoding, EngineName, words
from .reference import ReferenceEngine


class Engine(Protocol):
    name: str
    conventions: Conventions
    timeout: float | None
    """A solver's time limit in seconds (``None``: none; the engines without a solver have none)."""

    def pool(self, state: StateKey, lookahead: int) -> Iterable[Opportunity]: ...

    def evaluate(self, state: StateKey, lookahead: int) -> Evaluation: ...

    def prepare(self, states: Iterable[StateKey], lookahead: int) -> None:
        """Solve many states at once ahead of :meth:`evaluate` (a no-op where one state at a time is as fast)."""


def _reference(system: DynamicSystem, conventions: Conventions, timeout: float | None) -> Engine:
    return ReferenceEngine(system, conventions)


def _vector(system: DynamicSystem, conventions: Conventions, timeout: float | None) -> Engine:
    from .arrays import ARRAY_STATES, ArrayEngine
    from .vector import VectorEngine

    if (isinstance(system, ExplicitSystem) and isinstance(system.states, CompactStates)
            and len(system.states) >= ARRAY_STATES):
        return ArrayEngine(system, conventions)      # the array path: large files are stored compactly
    return VectorEngine(system, conventions)


def _asp(encoding: AspEncoding) -> Callable[[DynamicSystem, Conventions, float | None], Engine]:
    def make(system: DynamicSystem, conventions: Conventions, timeout: float | None) -> Engine:
        from .asp import AspEngine

        return AspEngine(system, conventions, encoding, timeout)
    return make


def _smt(system: DynamicSystem, conventions: Conventions, timeout: float | None) -> Engine:
    from .smt import SmtEngine

    return SmtEngine(system, conventions, timeout)


@dataclass(frozen=True)
class EngineEntry:
    """One engine of the registry: how it is made and what it takes."""

    name: EngineName
    make: Callable[[DynamicSystem, Conventions, float | None], Engine]
    scenarios_only: bool = False    # it reads a scenario's rules (not an explicit system)
    fused_des: bool = True          # it takes a Des fused from several humans'
    crosscheck: bool = True         # among crosscheck's engines by default

    @property
    def does(self) -> str:
        """One line, for ``--help`` and the docs (:data:`~proactive_logic.vocabulary.ENGINE_DOES`)."""
        return ENGINE_DOES[self.name]


ENGINES: dict[EngineName, EngineEntry] = {e.name: e for e in (
    EngineEntry(EngineName.REFERENCE, _reference),
    EngineEntry(EngineName.VECTOR, _vector, crosscheck=False),
    EngineEntry(EngineName.ASP, _asp(AspEncoding.EXPLICIT)),
    EngineEntry(EngineName.ASP_FACTORED, _asp(AspEncoding.FACTORED), scenarios_only=True, fused_des=False),
    EngineEntry(EngineName.SMT, _smt),
)}
"""The engines (``--engine``, ``crosscheck --engines``): the one table the CLI, the
façade, crosscheck and the tests read."""


def supports(name: EngineName, system: DynamicSystem) -> str | None:
    """``None`` when engine ``name`` can evaluate ``system``, else why not."""
    entry = ENGINES[EngineName(name)]
    if entry.scenarios_only and not isinstance(system, ScenarioSystem):
        return f"{entry.name} needs a scenario directory, not an explicit system"
    if not entry.fused_des and system.fuses_des:
        return f"{entry.name} does not encode a Des fused from several humans' (use asp, the explicit encoding)"
    return None


def crosscheck_engines(system: DynamicSystem) -> list[EngineName]:
    """crosscheck's engines by default: those of the table marked so that take ``system``
    (the first, the reference, is the baseline)."""
    return [n for n, e in ENGINES.items() if e.crosscheck and supports(n, system) is None]


def make_engine(name: str, system: DynamicSystem, conventions: Conventions = DEFAULT,
                timeout: float | None = None) -> Engine:
    try:
        engine = EngineName(name)
    except ValueError:
        raise InputError(None, "engine", f"unknown engine {name!r} (expected one of {words(EngineName)})") from None
    refused = supports(engine, system)
    if refused is not None:
        raise InputError(None, "engine", refused)
    return ENGINES[engine].make(system, conventions, timeout)


def engine_like(engine: Engine, system: DynamicSystem) -> Engine:
    """An engine of ``engine``'s kind, conventions and time limit for another
    system (the early mode's ``Sigma_I``).  The factored ASP encoding reads a
    scenario's rules, which a derived system does not have: it becomes the
    explicit encoding."""
    name = EngineName(engine.name)
    if supports(name, system) is not None and name is EngineName.ASP_FACTORED:
        name = EngineName.ASP
    return make_engine(name, system, engine.conventions, engine.timeout)
