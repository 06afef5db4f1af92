"""Atoms, literals and rule conditions with variables.

Syntax (one string each)::

    atom      ::= name | name "(" term ("," term)* ")"
    term      ::= name | integer | "?" name
    literal   ::= atom | "!" atom

``!`` negates in a condition and deletes in an effect.  A condition is a list
of literals read as a conjunction; a variable must occur in a positive
literal of the condition (it is bound by matching the state's atoms) before
it is used in a negative literal or an effect.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Iterator, Mapping

from ..errors import ModelError

_NAME = r"[A-Za-z_][A-Za-z0-9_\-]*"
_TERM = rf"(?:\??{_NAME}|-?[0-9]+)"
_ATOM_RE = re.compile(rf"^({_NAME})(?:\(\s*({_TERM}(?:\s*,\s*{_TERM})*)\s*\))?$")

Binding = Mapping[str, str]


@dataclass(frozen=True)
class Pattern:
    """An atom that may contain variables (``?o``)."""

    predicate: str
    args: tuple[str, ...]
    variables: frozenset[str] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "variables", frozenset(a for a in self.args if a.startswith("?")))

    def ground(self, binding: Binding) -> str:
        return ground_text(self.predicate, tuple(binding.get(a, a) for a in self.args))

    def __str__(self) -> str:
        return ground_text(self.predicate, self.args)


@dataclass(frozen=True)
class PatternLiteral:
    pattern: Pattern
    positive: bool = True

    def __str__(self) -> str:
        return str(self.pattern) if self.positive else f"!{self.pattern}"


def ground_text(predicate: str, args: tuple[str, ...]) -> str:
    return f"{predicate}({','.join(args)})" if args else predicate


@lru_cache(maxsize=None)
def split_atom(text: str) -> tuple[str, tuple[str, ...]]:
    """``"gathered(backpack)"`` -> ``("gathered", ("backpack",))``; raises ``ValueError``."""
    match = _ATOM_RE.match(text.strip())
    if not match:
        raise ValueError(f"{text!r} is not an atom such as pred or pred(a,b)")
    args = tuple(a.strip() for a in match.group(2).split(",")) if match.group(2) else ()
    return match.group(1), args


def family(name: str) -> str:
    """The name before the arguments: ``gathered(backpack)`` -> ``gathered``,
    ``gather(water_bottle)`` -> ``gather`` (a scenario's ground action scheme is
    named ``scheme(args)``, so this is its scheme), ``tell(gather(x))`` -> ``tell``."""
    return name.partition("(")[0]


def names_action(listed: str, action: str) -> bool:
    """Whether a listed name (``did(a)``, ``[loop] ignorable``) means ``action``:
    the action itself, or its family (every instance of a scheme)."""
    return listed == action or listed == family(action)


def parse_literal(text: object, place: str) -> PatternLiteral:
    if not isinstance(text, str):
        raise ModelError(place, f"expected a literal string, got {type(text).__name__}")
    body = text.strip()
    positive = not body.startswith("!")
    if not positive:
        body = body[1:].strip()
    try:
        predicate, args = split_atom(body)
    except ValueError as error:
        raise ModelError(place, str(error)) from None
    return PatternLiteral(Pattern(predicate, args), positive)




class _PredicateIndex(dict):
    """The arguments of a state's atoms by predicate, each predicate indexed
    when a condition first asks for it."""

    def __init__(self, atoms: frozenset[str]) -> None:
        super().__init__()
        self.atoms = atoms

    def __missing__(self, predicate: str) -> list[tuple[str, ...]]:
        prefix = predicate + "("
        found = self[predicate] = [split_atom(a)[1] for a in self.atoms if a.startswith(prefix)]
        return found


@dataclass(frozen=True)
class Condition:
    """A conjunction of literals; :meth:`bindings` lists every way it holds."""

    literals: tuple[PatternLiteral, ...]
    _required: frozenset[str] = field(init=False, repr=False, compare=False)
    _forbidden: frozenset[str] = field(init=False, repr=False, compare=False)
    _ground: bool = field(init=False, repr=False, compare=False)
    _exists: tuple[tuple[str, int], ...] | None = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # the ground literals, checked as two set tests before any matching
        ground = [lit for lit in self.literals if not lit.pattern.variables]
        lifted = [lit for lit in self.literals if lit.pattern.variables]
        object.__setattr__(self, "_required", frozenset(str(lit.pattern) for lit in ground if lit.positive))
        object.__setattr__(self, "_forbidden", frozenset(str(lit.pattern) for lit in ground if not lit.positive))
        object.__setattr__(self, "_ground", not lifted)
        # positive literals of distinct variables only, none shared (brought(?o)):
        # each holds when some atom of its predicate and arity is there
        names = [a for lit in lifted for a in lit.pattern.args]
        independent = (all(lit.positive for lit in lifted) and all(a.startswith("?") for a in names)
                       and len(set(names)) == len(names))
        object.__setattr__(self, "_exists", tuple((lit.pattern.predicate + "(", len(lit.pattern.args))
                                                  for lit in lifted) if lifted and independent else None)

    @classmethod
    def parse(cls, items: object, place: str) -> "Condition":
        if isinstance(items, str):
            items = [items]
        if not isinstance(items, list):
            raise ModelError(place, "expected a list of literals")
        literals = tuple(parse_literal(item, f"{place}[{i}]") for i, item in enumerate(items))
        bound: set[str] = set()
        for lit in literals:
            if lit.positive:
                bound |= lit.pattern.variables
        for i, lit in enumerate(literals):
            free = lit.pattern.variables - bound
            if free:
                raise ModelError(
                    f"{place}[{i}]", f"variable {sorted(free)[0]} occurs only in negative literals; bind it in a positive one"
                )
        # positive literals first so that negatives are checked once ground
        ordered = tuple(sorted(literals, key=lambda lit: not lit.positive))
        return cls(ordered)

    @property
    def variables(self) -> frozenset[str]:
        return frozenset(v for lit in self.literals for v in lit.pattern.variables)

    def bindings(self, atoms: frozenset[str]) -> Iterator[dict[str, str]]:
        if not (self._required <= atoms and self._forbidden.isdisjoint(atoms)):
            return
        if self._ground:
            yield {}
            return
        yield from self._extend(0, {}, atoms, _PredicateIndex(atoms))

    def holds(self, atoms: frozenset[str]) -> bool:
        if not (self._required <= atoms and self._forbidden.isdisjoint(atoms)):
            return False
        if self._ground:
            return True
        if self._exists is not None:
            return all(any(a.startswith(prefix) and a.count(",") + 1 == arity for a in atoms)
                       for prefix, arity in self._exists)
        return next(self._extend(0, {}, atoms, _PredicateIndex(atoms)), None) is not None

    def _extend(self, i: int, binding: dict[str, str], atoms: frozenset[str], index) -> Iterator[dict[str, str]]:
        if i == len(self.literals):
            yield dict(binding)
            return
        lit = self.literals[i]
        pattern = lit.pattern
        if not lit.positive or not (pattern.variables - binding.keys()):
            if (pattern.ground(binding) in atoms) == lit.positive:
                yield from self._extend(i + 1, binding, atoms, index)
            return
        for args in index[pattern.predicate]:
            if len(args) != len(pattern.args):
                continue
            new = dict(binding)
            ok = True
            for term, value in zip(pattern.args, args):
                if term.startswith("?"):
                    if new.setdefault(term, value) != value:
                        ok = False
                        break
                elif term != value:
                    ok = False
                    break
            if ok:
                yield from self._extend(i + 1, new, atoms, index)


@dataclass(frozen=True)
class Effect:
    """Atoms to add and to delete (deletes first, then adds, as in PDDL)."""

    add: tuple[Pattern, ...]
    delete: tuple[Pattern, ...]

    @classmethod
    def parse(cls, items: object, place: str, bound: frozenset[str]) -> "Effect":
        if isinstance(items, str):
            items = [items]
        if not isinstance(items, list):
            raise ModelError(place, "expected a list of literals (an effect)")
        add: list = []
        delete: list = []
        for i, item in enumerate(items):
            lit = parse_literal(item, f"{place}[{i}]")
            free = lit.pattern.variables - bound
            if free:
                raise ModelError(f"{place}[{i}]", f"variable {sorted(free)[0]} is not bound by the condition")
            (add if lit.positive else delete).append(lit.pattern)
        return cls(tuple(add), tuple(delete))

    def ground(self, binding: Binding) -> tuple[frozenset[str], frozenset[str]]:
        """The ground (adds, deletes) of this effect under ``binding``."""
        return (frozenset(p.ground(binding) for p in self.add), frozenset(p.ground(binding) for p in self.delete))
