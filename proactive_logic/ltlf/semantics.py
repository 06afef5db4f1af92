"""LTLf on finite traces: direct evaluation, progression and the reason for a verdict.

A trace is a non-empty sequence of :class:`Observation` (positions 0..n-1).
With ``i`` a position and ``n`` the length:

==============  ====================================================================
``p``           p holds at i (an atom of the state, ``did``, ``intends``, ``des``/``eq``)
``X f``         *strong* next: i + 1 < n and f holds at i + 1 (false at the last position)
``F f``         f holds at some j, i <= j < n
``G f``         f holds at every j, i <= j < n
``f U g``       g holds at some j >= i and f at every i <= m < j
==============  ====================================================================

so ``G f`` at the last position is ``f`` there, and ``!X true`` says "this is
the last position".  :func:`holds` is the definition, written out;
:func:`progress` and :func:`at_end` are the same semantics one position at a
time (``trace, i |= f`` iff ``trace, i+1 |= progress(f, obs_i)`` for i < n-1,
and ``at_end(f, obs_{n-1})`` at the last), which the explicit checker uses.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Sequence

from .syntax import (
    Always, And, Atom, Compare, Const, Did, Eventually, Formula, Implies, Intends, Next, Not, Or, Until
)

TRUE, FALSE = Const(True), Const(False)


@dataclass(frozen=True)
class Observation:
    """What a formula can see at one position of a trace."""

    atoms: frozenset[str]
    did: str | None
    intends: str | None
    des: Fraction
    eq: Fraction
    intentions: frozenset[tuple[str, str]] = frozenset()
    """(human, goal) for every human with a recognised intention (several humans)."""


def proposition(f: Formula, o: Observation) -> bool:
    if isinstance(f, Const):
        return f.value
    if isinstance(f, Atom):
        return f.name in o.atoms
    if isinstance(f, Did):
        return f.matches(o.did)
    if isinstance(f, Intends):
        if f.human is not None:
            return (f.human, f.goal) in o.intentions
        return o.intends == f.goal or any(goal == f.goal for _, goal in o.intentions)
    if isinstance(f, Compare):
        return f.test(o.des if f.quantity == "des" else o.eq)
    raise TypeError(f"{f!r} is not a proposition")


def is_proposition(f: Formula) -> bool:
    return isinstance(f, (Const, Atom, Did, Intends, Compare))


# -- the definition ---------------------------------------------------------------------
class Evaluator:
    """The definition on one trace, memoised per (subformula, position)."""

    def __init__(self, trace: Sequence[Observation]) -> None:
        self.trace = trace
        self.n = len(trace)
        self.memo: dict[tuple[int, int], bool] = {}  # keyed by the node's identity: the tree is fixed

    def sat(self, g: Formula, j: int) -> bool:
        key = (id(g), j)
        found = self.memo.get(key)
        if found is not None:
            return found
        sat, n = self.sat, self.n
        if is_proposition(g):
            v = proposition(g, self.trace[j])
        elif isinstance(g, Not):
            v = not sat(g.arg, j)
        elif isinstance(g, And):
            v = sat(g.left, j) and sat(g.right, j)
        elif isinstance(g, Or):
            v = sat(g.left, j) or sat(g.right, j)
        elif isinstance(g, Implies):
            v = (not sat(g.left, j)) or sat(g.right, j)
        elif isinstance(g, Next):
            v = j + 1 < n and sat(g.arg, j + 1)
        elif isinstance(g, (Eventually, Always, Until)):
            return self._temporal(g, j)
        else:
            raise TypeError(g)
        self.memo[key] = v
        return v

    def _temporal(self, g: Formula, j: int) -> bool:
        """F, G and U by their one-step unfolding, filled in from the last position back to j
        (iteratively: a long trace does not deepen the recursion)::

            F f at m = f at m, or F f at m + 1
            G f at m = f at m, and G f at m + 1 unless m is the last position
            f U h at m = h at m, or f at m and f U h at m + 1
        """
        memo, sat, ident = self.memo, self.sat, id(g)
        later: bool | None = None  # the value at m + 1 (None past the end)
        for m in range(self.n - 1, j - 1, -1):
            found = memo.get((ident, m))
            if found is None:
                if isinstance(g, Eventually):
                    found = sat(g.arg, m) or later is True
                elif isinstance(g, Always):
                    found = sat(g.arg, m) and later is not False
                else:
                    found = sat(g.right, m) or (sat(g.left, m) and later is True)
                memo[(ident, m)] = found
            later = found
        return memo[(ident, j)]


def holds(f: Formula, trace: Sequence[Observation], i: int = 0) -> bool:
    """``trace, i |= f``, by the table above (each operator by its one-step unfolding)."""
    if not 0 <= i < len(trace):
        raise ValueError("position outside the trace")
    return Evaluator(trace).sat(f, i)


# -- one position at a time -----------------------------------------------------------
def _not(f: Formula) -> Formula:
    if isinstance(f, Const):
        return Const(not f.value)
    if isinstance(f, Not):
        return f.arg
    return Not(f)


def _and(a: Formula, b: Formula) -> Formula:
    return _join(a, b, FALSE, And)


def _or(a: Formula, b: Formula) -> Formula:
    return _join(a, b, TRUE, Or)


def _parts(f: Formula, node) -> list[Formula]:
    return _parts(f.left, node) + _parts(f.right, node) if isinstance(f, node) else [f]


def _join(a: Formula, b: Formula, absorbing: Const, node) -> Formula:
    """``a`` and/or ``b`` in a normal form: flattened, without duplicates or the neutral
    constant, sorted; the absorbing constant wins.  Progression then meets each
    obligation once instead of as ever larger copies of itself."""
    neutral = Const(not absorbing.value)
    parts: dict[Formula, None] = {}
    for p in _parts(a, node) + _parts(b, node):
        if p == absorbing:
            return absorbing
        if p != neutral:
            parts.setdefault(p, None)
    if not parts:
        return neutral
    ordered = sorted(parts, key=str)
    out = ordered[-1]
    for p in reversed(ordered[:-1]):
        out = node(p, out)
    return out


def progress(f: Formula, o: Observation) -> Formula:
    """The obligation on the rest of the trace after a non-final position observing ``o``."""
    if is_proposition(f):
        return Const(proposition(f, o))
    if isinstance(f, Not):
        return _not(progress(f.arg, o))
    if isinstance(f, And):
        return _and(progress(f.left, o), progress(f.right, o))
    if isinstance(f, Or):
        return _or(progress(f.left, o), progress(f.right, o))
    if isinstance(f, Implies):
        return _or(_not(progress(f.left, o)), progress(f.right, o))
    if isinstance(f, Next):
        return f.arg
    if isinstance(f, Eventually):
        return _or(progress(f.arg, o), f)
    if isinstance(f, Always):
        return _and(progress(f.arg, o), f)
    if isinstance(f, Until):
        return _or(progress(f.right, o), _and(progress(f.left, o), f))
    raise TypeError(f)


def at_end(f: Formula, o: Observation) -> bool:
    """``f`` at the last position of a trace, observing ``o`` there."""
    if is_proposition(f):
        return proposition(f, o)
    if isinstance(f, Not):
        return not at_end(f.arg, o)
    if isinstance(f, And):
        return at_end(f.left, o) and at_end(f.right, o)
    if isinstance(f, Or):
        return at_end(f.left, o) or at_end(f.right, o)
    if isinstance(f, Implies):
        return (not at_end(f.left, o)) or at_end(f.right, o)
    if isinstance(f, Next):
        return False
    if isinstance(f, (Eventually, Always)):
        return at_end(f.arg, o)
    if isinstance(f, Until):
        return at_end(f.right, o)
    raise TypeError(f)


# -- why ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Reason:
    """``formula`` has truth ``value`` at ``position``: one line of an explanation."""

    position: int
    formula: Formula
    value: bool
    note: str = ""

    def text(self) -> str:
        return f"{self.formula} is {'true' if self.value else 'false'}" + (f" ({self.note})" if self.note else "")


def explain(f: Formula, trace: Sequence[Observation], i: int = 0) -> list[Reason]:
    """The propositions (and trace ends) that decide ``f`` at ``i``, earliest first.

    A conjunction that fails is blamed on its first false part, an ``F`` that
    fails on every position, a ``G`` that fails on the first position where
    its argument fails, and so on: a small certificate a person can read.
    """
    n = len(trace)
    out: list[Reason] = []
    sat = Evaluator(trace).sat
    explained: set[tuple[int, int]] = set()  # each (subformula, position) is explained once

    def why(g: Formula, j: int) -> None:
        if (id(g), j) in explained:
            return
        explained.add((id(g), j))
        v = sat(g, j)
        if is_proposition(g):
            out.append(Reason(j, g, v))
        elif isinstance(g, Not):
            why(g.arg, j)
        elif isinstance(g, (And, Or)):
            decisive = (not v) if isinstance(g, And) else v  # one part decides
            parts = [g.left, g.right]
            if decisive:
                why(next(p for p in parts if sat(p, j) == v), j)
            else:
                for p in parts:
                    why(p, j)
        elif isinstance(g, Implies):
            if v:
                if not sat(g.left, j):
                    why(g.left, j)
                else:
                    why(g.right, j)
            else:
                why(g.left, j)
                why(g.right, j)
        elif isinstance(g, Next):
            if j + 1 >= n:
                out.append(Reason(j, g, False, "no next step"))
            else:
                why(g.arg, j + 1)
        elif isinstance(g, (Eventually, Always)):
            wanted = isinstance(g, Always)  # the value that every position must have
            hit = next((m for m in range(j, n) if sat(g.arg, m) != wanted), None)
            if hit is not None:
                why(g.arg, hit)
            else:
                for m in range(j, n):
                    why(g.arg, m)
        elif isinstance(g, Until):
            first_right = next((m for m in range(j, n) if sat(g.right, m)), None)
            first_left_false = next((m for m in range(j, n) if not sat(g.left, m)), None)
            if v:
                for m in range(j, first_right):
                    why(g.left, m)
                why(g.right, first_right)
            elif first_left_false is not None and (first_right is None or first_left_false < first_right):
                for m in range(j, first_left_false + 1):
                    why(g.right, m)
                why(g.left, first_left_false)
            else:
                for m in range(j, n):
                    why(g.right, m)
        else:
            raise TypeError(g)

    why(f, i)
    unique: dict[tuple, Reason] = {}
    for r in out:
        unique.setdefault((r.position, r.formula, r.value), r)
    return sorted(unique.values(), key=lambda r: r.position)
