"""The domain model: pure data, no solver imports.

A dynamic system Sigma = <S, U, f> is seen through :class:`DynamicSystem`: its
states (any hashable key), their atoms, the free-run relation (the null input),
Des, and the robot's action schemes as partial, possibly nondeterministic maps
from a state to a non-empty set of result states.  :class:`ExplicitSystem`
lists all of it; :mod:`proactive_logic.scenario` derives it from rules.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Hashable, Mapping, Protocol, TypeAlias, TypeVar, runtime_checkable

from ..errors import ModelError
from ..exact import ONE, ZERO, format_degree
from .conventions import MAX_LOOKAHEAD

Atom: TypeAlias = str
"""A ground atom written ``pred`` or ``pred(arg1,arg2)`` without spaces."""
Atoms: TypeAlias = frozenset[Atom]
ActionName: TypeAlias = str
"""A ground action scheme: ``clean`` or ``gather(water_bottle)``."""
StateName: TypeAlias = str
StateKey: TypeAlias = Hashable
S = TypeVar("S", bound=Hashable)
"""A system's state type: a scenario's states are atom sets (``frozenset[str]``), an
explicit system's their names (``str``)."""


@runtime_checkable
class DynamicSystem(Protocol[S]):
    """What every engine needs of a system, generic in its state type ``S``
    (``DynamicSystem`` alone: any state type)."""

    @property
    def actions(self) -> tuple[ActionName, ...]: ...

    def successors(self, state: S) -> frozenset[S]: ...

    def results(self, action: ActionName, state: S) -> frozenset[S] | None:
        """``alpha(s)``: the non-empty set of result states, ``None`` when not applicable."""

    def des(self, state: S) -> Fraction: ...

    def des_denominator(self) -> int:
        """A common denominator ``D``: ``Des(s) * D`` is an integer for every state."""

    def atoms(self, state: S) -> Atoms: ...

    def label(self, state: S) -> str: ...


@dataclass(frozen=True)
class Literal:
    atom: Atom
    positive: bool = True

    def __str__(self) -> str:
        return self.atom if self.positive else f"!{self.atom}"

    def holds(self, atoms: Atoms) -> bool:
        return (self.atom in atoms) == self.positive


@dataclass(frozen=True)
class Goal:
    """A named human goal: a conjunction of ground literals."""

    name: str
    literals: tuple[Literal, ...]

    def satisfied(self, atoms: Atoms) -> bool:
        return all(lit.holds(atoms) for lit in self.literals)


@dataclass(frozen=True)
class ExplicitState:
    name: StateName
    atoms: Atoms
    des: Fraction


@dataclass(frozen=True)
class ExplicitSystem:
    """A system given state by state (the explicit-system JSON format).

    States are identified by name; their atoms describe them (two states may
    carry the same atoms).  Validated on construction: every name refers to a
    state, Des is in [0, 1], result sets are non-empty, the lookahead is not
    negative.  Errors are :class:`ModelError` naming the place.
    """

    states: Mapping[StateName, ExplicitState]
    free_run: Mapping[StateName, frozenset[StateName]]
    action_map: Mapping[ActionName, Mapping[StateName, frozenset[StateName]]]
    lookahead: int = 0
    initial: StateName | None = None
    """The state a command starts at when it is not told one (``None``: it must be told)."""
    validated: bool = field(default=False, repr=False, compare=False)
    """Set by a loader that has already checked every name and result set
    (:mod:`proactive_logic.io.explicit_json` on compact storage): the checks
    below then skip the per-state loops."""
    _actions: tuple[ActionName, ...] = field(init=False, repr=False, compare=False)
    _denominator: int = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.lookahead, int) or isinstance(self.lookahead, bool) or self.lookahead < 0:
            raise ModelError("lookahead", f"must be a whole number >= 0, got {self.lookahead!r}")
        if self.lookahead > MAX_LOOKAHEAD:
            raise ModelError("lookahead", f"must be at most {MAX_LOOKAHEAD}, got {self.lookahead}")
        if not self.states:
            raise ModelError("states", "there must be at least one state")
        if self.initial is not None and self.initial not in self.states:
            raise ModelError("initial", f"unknown state {self.initial!r}")
        object.__setattr__(self, "_actions", tuple(sorted(self.action_map)))
        compact = getattr(self.states, "des_denominator", None)
        if self.validated and compact is not None:
            object.__setattr__(self, "_denominator", compact())
            return
        for name, state in self.states.items():
            if state.name != name:
                raise ModelError(f"states.{name}", f"state is named {state.name!r}")
            if not ZERO <= state.des <= ONE:
                raise ModelError(f"states.{name}.des", f"{format_degree(state.des)} is outside [0, 1]")
        for source, targets in self.free_run.items():
            self._check_names(f"free_run.{source}", [source, *targets])
        for action, mapping in self.action_map.items():
            for source, targets in mapping.items():
                self._check_names(f"actions.{action}.{source}", [source, *targets])
                if not targets:
                    raise ModelError(f"actions.{action}.{source}", "the result set is empty")
        object.__setattr__(self, "_denominator", math.lcm(*(s.des.denominator for s in self.states.values())))

    def _check_names(self, place: str, names: list[StateName]) -> None:
        for name in names:
            if name not in self.states:
                raise ModelError(place, f"unknown state {name!r}")

    # DynamicSystem
    @property
    def actions(self) -> tuple[ActionName, ...]:
        return self._actions

    def successors(self, state: StateName) -> frozenset[StateName]:
        return self.free_run.get(state, frozenset())

    def results(self, action: ActionName, state: StateName) -> frozenset[StateName] | None:
        return self.action_map[action].get(state)

    def des(self, state: StateName) -> Fraction:
        return self.states[state].des

    def des_denominator(self) -> int:
        return self._denominator

    def atoms(self, state: StateName) -> Atoms:
        return self.states[state].atoms

    def label(self, state: StateName) -> str:
        return state

    def state_named(self, name: str) -> StateName:
        if name not in self.states:
            raise ModelError("state", f"unknown state {name!r}")
        return name
