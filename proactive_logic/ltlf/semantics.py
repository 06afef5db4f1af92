"""LTLf on finite traces and LTL on infinite ones: evaluation, progression, reasons.

A trace is a non-empty sequence of :class:`Observation` (positions 0..n-1),
finite, or a *lasso*: positions ``0..l-1`` (the stem) then ``l..n-1`` (the
cycle) repeated forever, the infinite trace a maximal path of a cyclic closed
loop follows.  One table for both, with ``i`` a position and "the trace" its
positions from i on (on a lasso, forever):

==============  ====================================================================
``p``           p holds at i (an atom of the state, ``did``, ``intends``, ``des``/``eq``)
``X f``         *strong* next: there is a next position and f holds there (false at the
                last position of a finite trace; on a lasso the position after n-1 is l)
``F f``         f holds at some position from i on
``G f``         f holds at every position from i on
``f U g``       g holds at some position j from i on, and f at every position before j
==============  ====================================================================

so on a finite trace ``G f`` at the last position is ``f`` there, and ``!X
true`` says "this is the last position"; on an infinite trace ``X`` always has
a next position, and ``F``, ``G`` and ``U`` look at the whole infinite suffix
(``G F p``: p again and again; ``F G p``: p from some point on).
:func:`holds` is the definition, written out (a lasso by the least and
greatest fixpoints of the unfoldings: :meth:`Evaluator._temporal`);
:func:`progress` and :func:`at_end` are the same semantics one position at a
time on a finite trace (``trace, i |= f`` iff ``trace, i+1 |= progress(f, obs_i)``
for i < n-1, and ``at_end(f, obs_{n-1})`` at the last), which the explicit
checker uses for bounded checks; an infinite trace is checked with the
formula's automaton (:mod:`.automaton`).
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
    """The definition on one trace: finite (positions ``0..n-1``, the last one has no next)
    or a lasso (``loop_start`` = l: after ``n-1`` comes ``l`` again, forever).  Each
    subformula's truth at every position is computed once (:meth:`vector`)."""

    def __init__(self, trace: Sequence[Observation], loop_start: int | None = None) -> None:
        if loop_start is not None and not 0 <= loop_start < len(trace):
            raise ValueError("the loop starts outside the trace")
        self.trace = trace
        self.n = len(trace)
        self.loop_start = loop_start
        self.succ: list[int | None] = [*range(1, self.n), loop_start]
        self.memo: dict[int, list[bool]] = {}  # keyed by the node's identity: the tree is fixed

    def sat(self, g: Formula, j: int) -> bool:
        return self.vector(g)[j]

    def ahead(self, j: int) -> list[int]:
        """The positions from ``j`` on, in the trace's order, each once (around the loop once)."""
        out = list(range(j, self.n))
        if self.loop_start is not None and j > self.loop_start:
            out += list(range(self.loop_start, j))
        return out

    def vector(self, g: Formula) -> list[bool]:
        found = self.memo.get(id(g))
        if found is not None:
            return found
        n, succ, vec = self.n, self.succ, self.vector
        if is_proposition(g):
            v = [proposition(g, o) for o in self.trace]
        elif isinstance(g, Not):
            v = [not x for x in vec(g.arg)]
        elif isinstance(g, And):
            v = [x and y for x, y in zip(vec(g.left), vec(g.right))]
        elif isinstance(g, Or):
            v = [x or y for x, y in zip(vec(g.left), vec(g.right))]
        elif isinstance(g, Implies):
            v = [(not x) or y for x, y in zip(vec(g.left), vec(g.right))]
        elif isinstance(g, Next):
            a = vec(g.arg)
            v = [(j := succ[i]) is not None and a[j] for i in range(n)]
        elif isinstance(g, (Eventually, Always, Until)):
            v = self._temporal(g)
        else:
            raise TypeError(g)
        self.memo[id(g)] = v
        return v

    def _temporal(self, g: Formula) -> list[bool]:
        """F, G and U by their one-step unfolding, filled in from the last position back
        (iteratively: a long trace does not deepen the recursion)::

            F f at m = f at m, or F f at the next position
            G f at m = f at m, and G f at the next position if there is one
            f U h at m = h at m, or f at m and f U h at the next position

        F and U are the least solution, G the greatest: on a lasso the loop is passed
        twice, the first pass settling the loop's first position (a chain that comes
        back to it without meeting its goal is no chain), the second all the others."""
        n, succ = self.n, self.succ
        greatest = isinstance(g, Always)
        v = [greatest] * n
        if isinstance(g, Until):
            left, right = self.vector(g.left), self.vector(g.right)
        else:
            assert isinstance(g, (Eventually, Always))
            arg = self.vector(g.arg)
        for _ in range(1 if self.loop_start is None else 2):
            for m in range(n - 1, -1, -1):
                later = None if (s := succ[m]) is None else v[s]
                if isinstance(g, Eventually):
                    v[m] = arg[m] or later is True
                elif greatest:
                    v[m] = arg[m] and later is not False
                else:
                    v[m] = right[m] or (left[m] and later is True)
        return v


def holds(f: Formula, trace: Sequence[Observation], i: int = 0, loop_start: int | None = None) -> bool:
    """``trace, i |= f``, by the table above (each operator by its one-step unfolding); a
    lasso with ``loop_start`` (the infinite trace ``trace[:l] trace[l:]^ω``) by LTL's."""
    if not 0 <= i < len(trace):
        raise ValueError("position outside the trace")
    return Evaluator(trace, loop_start).sat(f, i)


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


def explain(f: Formula, trace: Sequence[Observation], i: int = 0, loop_start: int | None = None) -> list[Reason]:
    """The propositions (and trace ends) that decide ``f`` at ``i``, earliest first.

    A conjunction that fails is blamed on its first false part, an ``F`` that
    fails on every position, a ``G`` that fails on the first position where
    its argument fails, and so on: a small certificate a person can read.  On a
    lasso (``loop_start``) "every position" is every position ahead, around the
    loop once.
    """
    out: list[Reason] = []
    evaluator = Evaluator(trace, loop_start)
    sat, ahead, succ = evaluator.sat, evaluator.ahead, evaluator.succ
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
            if (after := succ[j]) is None:
                out.append(Reason(j, g, False, "no next step"))
            else:
                why(g.arg, after)
        elif isinstance(g, (Eventually, Always)):
            wanted = isinstance(g, Always)  # the value that every position must have
            hit = next((m for m in ahead(j) if sat(g.arg, m) != wanted), None)
            if hit is not None:
                why(g.arg, hit)
            else:
                for m in ahead(j):
                    why(g.arg, m)
        elif isinstance(g, Until):
            order = ahead(j)
            first_right = next((k for k, m in enumerate(order) if sat(g.right, m)), None)
            first_left_false = next((k for k, m in enumerate(order) if not sat(g.left, m)), None)
            if v:
                for m in order[:first_right]:
                    why(g.left, m)
                assert first_right is not None  # the until holds: its right side comes
                why(g.right, order[first_right])
            elif first_left_false is not None and (first_right is None or first_left_false < first_right):
                for m in order[:first_left_false + 1]:
                    why(g.right, m)
                why(g.left, order[first_left_false])
            else:
                for m in order:
                    why(g.right, m)
        else:
            raise TypeError(g)

    why(f, i)
    unique: dict[tuple, Reason] = {}
    for r in out:
        unique.setdefault((r.position, r.formula, r.value), r)
    return sorted(unique.values(), key=lambda r: r.position)
