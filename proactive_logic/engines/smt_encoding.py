"""The EqM definitions in SMT-LIB 2 over exact reals (QF_LRA).

:class:`SmtLibEncoder` writes the quantities of a system as declared real
constants with defining assertions — ``Des`` values, ``Bnf``, the maxima and
minima over futures, every ``Opp_i(a, s, k)`` — so that a solver computes
them.  A maximum over a set is a constant ``M`` with ``M >= v`` for every
member and ``M = v`` for one of them (the conventions' value when the set is
empty).  The system is given through :class:`SmtSystem`: a finite domain, Des
terms and the free-run and action relations as conditions, each a Python bool
where it is known or an SMT-LIB Boolean term where it is left symbolic, which
is how the proofs reuse this encoder.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Mapping, Protocol, Sequence

from ..model.conventions import DEFAULT, INAPPLICABLE_BENEFIT, Conventions, DeadEnd
from ..model.system import ExplicitSystem

def real(value: Fraction | int) -> str:
    value = Fraction(value)
    text = f"{abs(value.numerator)}.0" if value.denominator == 1 else f"(/ {abs(value.numerator)}.0 {value.denominator}.0)"
    return f"(- {text})" if value < 0 else text


class SmtSystem(Protocol):
    @property
    def domain(self) -> Sequence[int]: ...

    @property
    def actions(self) -> Sequence[str]: ...

    def des(self, x: int) -> str: ...

    def free(self, x: int, y: int) -> "bool | str": ...

    def result(self, action: str, x: int, y: int) -> "bool | str": ...

    def applicable(self, action: str, x: int) -> "bool | str": ...

    def possible_successors(self, x: int) -> Sequence[int]: ...

    def possible_results(self, action: str, x: int) -> Sequence[int]: ...


@dataclass
class ConcreteSmtSystem:
    """An explicit system: ``des_i`` are real constants asserted equal to their
    values; the relations are known (Python bools)."""

    explicit: ExplicitSystem
    names: list[str] = field(init=False)

    def __post_init__(self) -> None:
        self.names = list(self.explicit.states)
        self.index = {n: i for i, n in enumerate(self.names)}
        self.domain = list(range(len(self.names)))
        self.actions = list(self.explicit.actions)
        self._succ = [frozenset(self.index[t] for t in self.explicit.successors(n)) for n in self.names]
        self._res = {
            a: {self.index[s]: frozenset(self.index[t] for t in ts) for s, ts in self.explicit.action_map[a].items()}
            for a in self.actions
        }

    def declarations(self) -> list[str]:
        return [f"(declare-const des_{i} Real)\n(assert (= des_{i} {real(self.explicit.des(n))}))" for i, n in enumerate(self.names)]

    def des(self, x: int) -> str:
        return f"des_{x}"

    def free(self, x: int, y: int) -> bool:
        return y in self._succ[x]

    def result(self, action: str, x: int, y: int) -> bool:
        return y in self._res[action].get(x, ())

    def applicable(self, action: str, x: int) -> bool:
        return x in self._res[action]

    def possible_successors(self, x: int) -> Sequence[int]:
        return sorted(self._succ[x])

    def possible_results(self, action: str, x: int) -> Sequence[int]:
        return sorted(self._res[action].get(x, ()))


def _or(terms: list) -> "bool | str":
    terms = [t for t in terms if t is not False]
    if any(t is True for t in terms):
        return True
    if not terms:
        return False
    return terms[0] if len(terms) == 1 else f"(or {' '.join(terms)})"


def _and(a, b) -> "bool | str":
    if a is False or b is False:
        return False
    if a is True:
        return b
    if b is True:
        return a
    return f"(and {a} {b})"


def _not(a) -> "bool | str":
    return (not a) if isinstance(a, bool) else f"(not {a})"


def _text(c) -> str:
    return ("true" if c else "false") if isinstance(c, bool) else c


class SmtLibEncoder:
    """Writes EqM quantities as SMT-LIB constants; ``lines`` is the script so far."""

    def __init__(self, system: SmtSystem, conventions: Conventions = DEFAULT, des_in_unit_interval: bool = True) -> None:
        """``des_in_unit_interval``: Des values are known to lie in [0, 1] (true of every
        concrete system; a symbolic one must assert it to use this)."""
        self.des_in_unit_interval = des_in_unit_interval
        self.sys = system
        self.c = conventions
        self.sup_empty = real(conventions.sup_empty)
        self.inf_empty = real(conventions.inf_empty)
        self.inapplicable = real(INAPPLICABLE_BENEFIT)
        self.lines: list[str] = []
        self._n = 0
        self._future: dict = {}
        self._bnf: dict = {}
        self._undes: dict = {}
        self._over: dict = {}
        self._m: dict = {}
        self._constants: dict[str, str] = {}

    def define(self, term: str, hint: str = "v") -> str:
        """A name for ``term`` (an SMT-LIB macro, ``define-fun``); ``hint`` is kept short."""
        self._n += 1
        name = f"{hint[0]}{self._n}"
        self.lines.append(f"(define-fun {name} () Real {term})")
        return name

    def constant(self, term: str, hint: str) -> str:
        """A declared real constant asserted equal to ``term`` (what the solver is asked for);
        one per distinct term."""
        name = self._constants.get(term)
        if name is None:
            self._n += 1
            name = self._constants[term] = f"{hint}_{self._n}"
            self.lines.append(f"(declare-const {name} Real)\n(assert (= {name} {term}))")
        return name

    def aggregate(self, members: Mapping[int, object], value, empty: str, maximum: bool, hint: str) -> str:
        """max (or min) of ``value(x)`` over the x with ``members[x]`` true; ``empty`` when there is none.

        A chain of constants ``c_1 = v_1``, ``c_i = ite(v_i beats c_(i-1), v_i, c_(i-1))``; a member
        whose condition is symbolic enters as ``ite(m_i, ..., c_(i-1))``, and the result is ``empty``
        unless some member's condition holds.
        """
        items = [(x, m) for x, m in sorted(members.items()) if m is not False]
        if not items:
            return empty
        # members whose condition is known true and whose value is the same term count once
        pairs, known = [], set()
        for x, m in items:
            v = value(x)
            if m is True:
                if v in known:
                    continue
                known.add(v)
            pairs.append((v, m))
        best: str | None = None
        seen: object = False
        beats = "<" if maximum else ">"
        for v, m in pairs:
            if best is None:
                best = v if m is True else f"(ite {m} {v} {empty})"
            else:
                step = f"(ite ({beats} {best} {v}) {v} {best})"
                if seen is not True:
                    step = f"(ite {_text(seen)} {step} {v})"
                best = step if m is True else f"(ite {m} {step} {best})"
            best = self.define(best, hint) if len(pairs) > 1 else best
            seen = _or([seen, m])
        assert best is not None
        return best if seen is True else f"(ite {_text(seen)} {best} {empty})"

    def min2(self, a: str, b: str) -> str:
        return f"(ite (<= {a} {b}) {a} {b})"

    # -- the definitions -----------------------------------------------------------
    def step(self, x: int, y: int):
        edge = self.sys.free(x, y)
        if self.c.dead_end is DeadEnd.STUTTER and x == y:
            return _or([edge, _not(_or([self.sys.free(x, z) for z in self.sys.possible_successors(x)]))])
        return edge

    def _next(self, y: int) -> list[int]:
        succ = list(self.sys.possible_successors(y))
        if self.c.dead_end is DeadEnd.STUTTER and y not in succ:
            succ.append(y)
        return succ

    def future(self, s: int, k: int) -> dict[int, object]:
        """Membership of F^k(s): x -> condition (absent: false)."""
        key = (s, k)
        found = self._future.get(key)
        if found is None:
            if k == 0:
                found = {s: True}
            else:
                parts: dict[int, list] = {}
                for y, inside in self.future(s, k - 1).items():
                    for x in self._next(y):
                        parts.setdefault(x, []).append(_and(inside, self.step(y, x)))
                found = {x: t for x, ts in parts.items() if (t := _or(ts)) is not False}
            self._future[key] = found
        return found

    def undes(self, x: int) -> str:
        found = self._undes.get(x)
        if found is None:
            found = self._undes[x] = self.define(f"(- 1.0 {self.sys.des(x)})", "undes")
        return found

    def m(self, a: str, x: int) -> str:
        """min(1 - Des(x), Bnf(a, x)), as a constant."""
        key = (a, x)
        found = self._m.get(key)
        if found is None:
            b = self.bnf(a, x, 0)
            if b == self.inapplicable == real(0) and self.des_in_unit_interval:
                found = b  # min(1 - Des(x), 0) = 0 as Des(x) <= 1
            else:
                found = self.define(self.min2(self.undes(x), b), "m")
            self._m[key] = found
        return found

    def bnf(self, a: str, s: int, k: int = 0) -> str:
        key = (a, s, k)
        found = self._bnf.get(key)
        if found is None:
            app = self.sys.applicable(a, s)
            if app is False:
                found = self.inapplicable
            else:
                parts: dict[int, list] = {}
                for t in self.sys.possible_results(a, s):
                    r = self.sys.result(a, s, t)
                    for x, inside in self.future(t, k).items():
                        parts.setdefault(x, []).append(_and(r, inside))
                members = {x: _or(ts) for x, ts in parts.items()}
                inner = self.aggregate(members, self.sys.des, self.inf_empty, False, "bnf")
                found = inner if app is True else f"(ite {app} {inner} {self.inapplicable})"
            self._bnf[key] = found
        return found

    def over_future(self, a: str | None, s: int, k: int, what: str, top: bool) -> str:
        """max/min over F^k(s) of 1 - Des (``undes``), Bnf(a, x) (``bnf``) or their minimum (``m``)."""
        key = (a, s, k, what, top)
        found = self._over.get(key)
        if found is None:
            if what == "undes":
                value = self.undes
            elif what == "bnf":
                assert a is not None
                value = lambda x: self.bnf(a, x, 0)  # noqa: E731
            else:
                assert a is not None
                value = lambda x: self.m(a, x)  # noqa: E731
            found = self._over[key] = self.aggregate(
                self.future(s, k), value, self.sup_empty if top else self.inf_empty, top, f"{what}{'max' if top else 'min'}"
            )
        return found

    def opportunity(self, kind: int, a: str, s: int, k: int) -> tuple[str, str]:
        """(degree, benefit) terms of Opp_kind(a, s, k)."""
        if kind == 0:
            b = self.bnf(a, s, 0)
            return self.min2(self.undes(s), b), b
        if kind in (1, 2):
            b = self.over_future(a, s, k, "bnf", kind == 1)
            return self.min2(self.undes(s), b), b
        if kind in (3, 4):
            top = kind == 3
            return self.over_future(a, s, k, "m", top), self.over_future(a, s, k, "bnf", top)
        if kind in (5, 6):
            u = self.over_future(None, s, k, "undes", kind == 5)
            b = self.bnf(a, s, k)
            return self.min2(u, b), b
        raise ValueError(f"there is no opportunity type {kind}")
