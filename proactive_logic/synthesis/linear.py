"""Exact linear terms over the values ``synthesize`` varies, and the algebra that
builds every degree and benefit as one at a point (:class:`Terms`): each min and
max is taken where it is at the point, and that choice is kept as an
:class:`Atom`, so the term is valid in the whole convex cell the atoms bound."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import z3

from ..errors import UnsupportedInput
from ..exact import ONE, ZERO


# -- exact linear terms over the varied values -------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Linear:
    """``sum(coefficient * value) + constant`` over the varied values (by name)."""

    coefficients: tuple[tuple[str, Fraction], ...]
    constant: Fraction

    def __post_init__(self) -> None:
        object.__setattr__(self, "_hash", hash((self.coefficients, self.constant)))    # terms key many caches

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other) -> bool:
        return isinstance(other, Linear) and self._hash == other._hash and \
            (self.coefficients, self.constant) == (other.coefficients, other.constant)

    @staticmethod
    def number(c) -> "Linear":
        return Linear((), c if type(c) is Fraction else Fraction(c))

    @staticmethod
    def of(name: str) -> "Linear":
        return Linear(((name, ONE),), ZERO)

    @property
    def constant_only(self) -> bool:
        return not self.coefficients

    def plus(self, other: "Linear", scale: Fraction = ONE) -> "Linear":
        if not other.coefficients:
            return Linear(self.coefficients, self.constant + scale * other.constant)
        out = dict(self.coefficients)
        for n, c in other.coefficients:
            out[n] = out.get(n, ZERO) + scale * c
        return Linear(tuple(sorted((n, c) for n, c in out.items() if c != 0)), self.constant + scale * other.constant)

    def times(self, c: Fraction) -> "Linear":
        return Linear(tuple((n, c * x) for n, x in self.coefficients) if c != 0 else (), c * self.constant)

    def at(self, point: dict[str, Fraction]) -> Fraction:
        if not self.coefficients:
            return self.constant
        return self.constant + sum((c * point[n] for n, c in self.coefficients), ZERO)

    def z3(self, variables: dict[str, z3.ArithRef]):
        parts = [z3.Q(c.numerator, c.denominator) * variables[n] for n, c in self.coefficients]
        return z3.Sum(parts + [z3.Q(self.constant.numerator, self.constant.denominator)])


@dataclass(frozen=True)
class Atom:
    """``term op 0`` with ``op`` one of ``<``, ``<=``, ``=``, normalised (first coefficient +-1)."""

    term: Linear
    op: str

    @staticmethod
    def make(term: Linear, op: str) -> "Atom":
        if op in (">", ">="):
            term, op = term.times(-ONE), {">": "<", ">=": "<="}[op]
        scale = abs(term.coefficients[0][1])
        return Atom(term.times(ONE / scale), op)

    def holds_at(self, point: dict[str, Fraction]) -> bool:
        v = self.term.at(point)
        return {"<": v < 0, "<=": v <= 0, "=": v == 0}[self.op]

    def z3(self, variables):
        t = self.term.z3(variables)
        return {"<": t < 0, "<=": t <= 0, "=": t == 0}[self.op]

    def text(self, names: dict[str, str]) -> str:
        """``dirty_dishes + e <= 1``: the values on the left, the number on the right."""
        term, op = self.term, self.op
        if term.coefficients[0][1] < 0:
            term, op = term.times(-ONE), {"<": ">", "<=": ">=", "=": "="}[op]
        left = []
        for n, c in term.coefficients:
            sign = "-" if c < 0 else "+"
            size = "" if abs(c) == 1 else f"{_ratio(abs(c))} "
            left.append(f"{sign} {size}{names[n]}")
        text = " ".join(left)
        text = text[2:] if text.startswith("+ ") else "-" + text[2:]
        return f"{text} {op} {_ratio(-term.constant)}"


def real(c: Fraction) -> z3.ArithRef:
    c = Fraction(c)
    return z3.Q(c.numerator, c.denominator)


def _ratio(v: Fraction) -> str:
    return f"{v.numerator}/{v.denominator}" if v.denominator != 1 else str(v.numerator)


class Terms:
    """The algebra :class:`Functions` builds degrees with, at one point: every min and max is
    taken where it is at the point (the first of equal ones), and the choice is kept as
    atoms, so each degree is a :class:`Linear` term valid in the whole cell the atoms bound."""

    def __init__(self, point: dict[str, Fraction]) -> None:
        self.point = point
        self.atoms: list[Atom] = []
        self.shared: dict = {}
        self._orders: dict = {}
        self._complements: dict = {}
        self._extremes: dict = {}
        """Caches the :class:`Functions` of one cell share."""

    def const(self, c) -> Linear:
        return Linear.number(c)

    def var(self, key: str) -> Linear:
        return Linear.of(key)

    def _extreme(self, fs, smallest: bool) -> Linear:
        fs = tuple(fs)
        if all(not f.coefficients for f in fs):
            return Linear.number((min if smallest else max)(f.constant for f in fs))
        key = (fs, smallest)
        found = self._extremes.get(key)
        if found is None:
            found = self._extremes[key] = self._taken(fs, smallest)
        return found

    def _taken(self, fs: tuple, smallest: bool) -> Linear:
        values = [f.at(self.point) for f in fs]
        best = (min if smallest else max)(values)
        i = values.index(best)
        chosen = fs[i]
        for j, g in enumerate(fs):
            if j != i:
                # chosen <= g (min) or chosen >= g (max), equality where they meet at the point
                self.keep(chosen.plus(g, -ONE), "=" if values[j] == best else ("<" if smallest else ">"))
        return chosen

    def keep(self, term: Linear, op: str) -> None:
        if not term.constant_only:
            self.atoms.append(Atom.make(term, op))

    def min(self, fs) -> Linear:
        return self._extreme(fs, True)

    def max(self, fs) -> Linear:
        return self._extreme(fs, False)

    def complement(self, f: Linear) -> Linear:
        if not f.coefficients:
            return Linear((), ONE - f.constant)
        found = self._complements.get(f)
        if found is None:
            found = self._complements[f] = Linear(tuple((n, -c) for n, c in f.coefficients), ONE - f.constant)
        return found

    def sum(self, fs, weights) -> Linear:
        out = Linear.number(ZERO)
        for f, w in zip(fs, weights):
            out = out.plus(f, Fraction(w))
        return out

    def product(self, f: Linear, g: Linear) -> Linear:
        if f.constant_only:
            return g.times(f.constant)
        if g.constant_only:
            return f.times(g.constant)
        raise UnsupportedInput(None, "--vary", "a product of two varied values (desirability combine = \"product\", "
                                              "or a multiplicative Des change with e varied) is not linear: vary one")

    def order(self, x: Linear, y: Linear) -> str:
        """How ``x`` compares with ``y`` at the point (``<``, ``=`` or ``>``), kept as an atom."""
        if not x.coefficients and not y.coefficients:
            return "<" if x.constant < y.constant else ("=" if x.constant == y.constant else ">")
        found = self._orders.get((x, y))
        if found is None:
            found = self._orders[(x, y)] = self._ordered(x, y)
        return found

    def _ordered(self, x: Linear, y: Linear) -> str:
        a, b = x.at(self.point), y.at(self.point)
        op = "<" if a < b else ("=" if a == b else ">")
        self.keep(x.plus(y, -ONE), op)
        return op


def before(terms: Terms, a: tuple, b: tuple) -> bool:
    """Whether ``a`` comes before ``b`` in :meth:`Opportunity.sort_key`'s order (degree, type,
    benefit, then k, action, source, human), with the comparisons that decide it kept as atoms;
    ``a`` and ``b`` are (degree, benefit, opportunity)."""
    (da, ba, oa), (db, bb, ob) = a, b
    degrees = terms.order(da, db)
    if degrees != "=":
        return degrees == ">"
    if oa.kind != ob.kind:
        return oa.kind < ob.kind
    benefits = terms.order(ba, bb)
    if benefits != "=":
        return benefits == ">"
    return (oa.k, oa.action, str(oa.source), oa.human or "") < (ob.k, ob.action, str(ob.source), ob.human or "")
