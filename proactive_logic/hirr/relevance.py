"""Lifted backward relevance: ground only the part of a task that can matter
to some goals and observed actions.

One job: restrict the action schemas of Fast Downward's *normalised* task
before its exploration grounds them.  It is the lifting of the ground
relevance analysis the search does anyway (:mod:`.search`, step 1), so the
search sees the same relevant ground actions, just without grounding the
rest first (on a grid with 70 robots and goals about one of them, 1/70 of
the actions).

Definitions (a *pattern* is an atom whose arguments are objects or ``*``):

* the goal atoms (either polarity) are relevant patterns;
* an action schema with a partial *binding* of its parameters is relevant
  when one of its effects (add or delete, conditional or not) unifies with
  a relevant pattern under that binding; an observed action instance binds
  every (external) parameter of its schema and is relevant as such;
* every literal read by a relevant schema (its precondition and its effect
  conditions, either polarity) under the binding is a relevant pattern
  (parameters it leaves unbound are ``*``).

The least fixpoint over-approximates the ground analysis: every ground
action relevant there is an instance of a relevant schema binding here.
A schema with the empty binding is kept whole; one with none is dropped;
otherwise it is replaced by one copy per binding, whose precondition also
requires ``(= ?parameter object)`` for each bound parameter, so the
translator's exploration instantiates only those.  Copies of one schema
may give the same ground action twice; the caller merges identical
duplicates only (one name can also stand for several different actions,
the copies a disjunctive precondition is split into).
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

from fast_downward.translate.pddl import conditions

Pattern = tuple[str, tuple[str | None, ...]]
Binding = frozenset[tuple[str, str]]  # (parameter, object)


@dataclass(frozen=True)
class Targets:
    """What the grounding must serve: goal atoms and observed action instances,
    each as (name, arguments)."""

    atoms: frozenset[tuple[str, tuple[str, ...]]]
    observed: frozenset[tuple[str, tuple[str, ...]]] = frozenset()

    def covers(self, other: Targets) -> bool:
        return other.atoms <= self.atoms and other.observed <= self.observed

    def __or__(self, other: Targets) -> Targets:
        return Targets(self.atoms | other.atoms, self.observed | other.observed)


def _literals(condition) -> Iterator[conditions.Literal]:
    if isinstance(condition, conditions.Literal):
        yield condition
        return
    for part in getattr(condition, "parts", ()):
        yield from _literals(part)


def _read(action) -> list[conditions.Literal]:
    found = list(_literals(action.precondition))
    for effect in action.effects:
        found += _literals(effect.condition)
    return found


def _subsumes(general: tuple, specific: tuple) -> bool:
    return all(g is None or g == s for g, s in zip(general, specific))


def _unify(literal, pattern: Pattern, parameters: frozenset[str]) -> Binding | None:
    """The binding of the schema's parameters under which ``literal`` may be an
    instance of ``pattern`` (``None``: never)."""
    predicate, args = pattern
    if literal.predicate != predicate or len(literal.args) != len(args):
        return None
    bound: dict[str, str] = {}
    for term, wanted in zip(literal.args, args):
        if wanted is None:
            continue
        if not term.startswith("?"):
            if term != wanted:
                return None
        elif term in parameters:
            if bound.setdefault(term, wanted) != wanted:
                return None
        # a variable of a universal effect: any object
    return frozenset(bound.items())


def _pattern(literal, binding: dict[str, str]) -> Pattern:
    return literal.predicate, tuple(binding.get(a) if a.startswith("?") else a for a in literal.args)


@dataclass(frozen=True)
class Relevant:
    """The fixpoint: the relevant patterns by predicate, the bindings by schema."""

    patterns: dict[str, tuple[tuple[str | None, ...], ...]]
    bindings: tuple[frozenset[Binding], ...]

    def matches(self, predicate: str, args: tuple[str, ...]) -> bool:
        """Whether a ground atom is an instance of a relevant pattern (if not, no
        relevant action reads it and no target mentions it: a kept action may
        still delete it, which nothing kept can see)."""
        return any(_subsumes(p, args) for p in self.patterns.get(predicate, ()) if len(p) == len(args))


def relevant_bindings(actions: list, targets: Targets) -> Relevant:
    """For each action schema its relevant bindings, none subsuming another, and the relevant patterns."""
    params = [frozenset(p.name for p in a.parameters) for a in actions]
    bindings: list[set[Binding]] = [set() for _ in actions]
    patterns: dict[str, list[tuple]] = {}
    todo_patterns: list[Pattern] = []
    todo_bindings: list[tuple[int, Binding]] = []

    def add_pattern(p: Pattern) -> None:
        known = patterns.setdefault(p[0], [])
        if any(_subsumes(k, p[1]) for k in known):
            return
        known[:] = [k for k in known if not _subsumes(p[1], k)]
        known.append(p[1])
        todo_patterns.append(p)

    def add_binding(i: int, b: Binding) -> None:
        if any(old <= b for old in bindings[i]):
            return
        bindings[i] = {old for old in bindings[i] if not b <= old}
        bindings[i].add(b)
        todo_bindings.append((i, b))

    for predicate, args in targets.atoms:
        add_pattern((predicate, tuple(args)))
    for name, args in targets.observed:
        for i, action in enumerate(actions):
            external = action.parameters[:action.num_external_parameters]
            if action.name == name and len(external) == len(args):
                add_binding(i, frozenset((p.name, o) for p, o in zip(external, args)))
    while todo_patterns or todo_bindings:
        while todo_bindings:
            i, b = todo_bindings.pop()
            if b not in bindings[i]:
                continue  # subsumed meanwhile: the general one reads at least as much
            mapping = dict(b)
            for literal in _read(actions[i]):
                add_pattern(_pattern(literal, mapping))
        if todo_patterns:
            p = todo_patterns.pop()
            if p[1] not in patterns.get(p[0], ()):
                continue
            for i, action in enumerate(actions):
                for effect in action.effects:
                    b = _unify(effect.literal, p, params[i])
                    if b is not None:
                        add_binding(i, b)
    return Relevant({k: tuple(v) for k, v in patterns.items()}, tuple(frozenset(b) for b in bindings))


def restrict(task, targets: Targets) -> Relevant:
    """Replace ``task.actions`` by their relevant parts (see the module text)."""
    relevant = relevant_bindings(task.actions, targets)
    kept = []
    for action, found in zip(task.actions, relevant.bindings):
        if frozenset() in found:
            kept.append(action)
            continue
        copies = [_with_equalities(action, sorted(binding)) for binding in sorted(found, key=sorted)]
        kept += [action] if None in copies else copies
    task.actions = kept
    return relevant


def _with_equalities(action, binding: Iterable[tuple[str, str]]):
    """A copy of ``action`` whose precondition also requires each parameter to
    be its object (``None``: a precondition shape this does not handle)."""
    equalities = [conditions.Atom("=", [par, obj]) for par, obj in binding]
    pre = action.precondition
    if isinstance(pre, conditions.Truth):
        new = conditions.Conjunction(equalities)
    elif isinstance(pre, conditions.Conjunction):
        new = conditions.Conjunction(list(pre.parts) + equalities)
    elif isinstance(pre, conditions.Literal):
        new = conditions.Conjunction([pre] + equalities)
    else:
        return None
    restricted = copy.copy(action)
    restricted.precondition = new
    return restricted


__all__ = ["Targets", "relevant_bindings", "restrict"]
