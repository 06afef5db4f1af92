"""The catalogue's theorems for every finite system (:mod:`.unbounded`).

Each entry gives a theorem's statement over the unbounded definitions, at
fresh constants: a state ``s``, an action ``a``, look-aheads ``k`` and ``K``
(integers, any value the premise allows), and for the HIRR theorems an effect
``e``, Des values ``dn``, ``dr`` and a HIRR degree ``h``.  A theorem that
needs induction on the look-ahead names its lemmas: ``P(k)`` is proved for
``k = 0`` and from ``P(k)`` to ``P(k + 1)`` for an arbitrary ``k >= 0``, and
``for all k >= 0, P(k)`` is then asserted for the theorem.  A conjecture is
refuted at one fixed look-ahead (``refute_at``), where every quantifier
ranges over states and actions only, so that cvc5's finite model finding
returns a finite countermodel.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import z3

from ..model.conventions import DEFAULT, Conventions
from ..vocabulary import Outcome
from .catalogue import CATALOGUE, INF_EMPTY_ONE_STUTTER
from .prover import Theorem
from .unbounded import Definitions


@dataclass(frozen=True)
class At:
    """The fresh constants a statement is about."""

    s: z3.ExprRef
    a: z3.ExprRef
    k: z3.ArithRef
    K: z3.ArithRef
    e: z3.ArithRef
    dn: z3.ArithRef
    dr: z3.ArithRef
    h: z3.ArithRef


@dataclass(frozen=True)
class Lemma:
    """``P(k)`` for every k >= 0, proved by induction on k."""

    name: str
    statement: Callable[[Definitions, z3.ArithRef], z3.BoolRef]
    definitions: Callable[[Definitions], list] = lambda d: []  # the functions the statement uses


@dataclass(frozen=True)
class Unbounded:
    name: str
    statement: str
    conventions: Conventions
    expected: Outcome
    goal: Callable[[Definitions, At], z3.BoolRef]
    assumption: Callable[[Definitions], list] | None = None
    lemmas: tuple[Lemma, ...] = ()
    refute_at: int = 1
    bounded: Theorem | None = None   # the same theorem in the bounded catalogue (its replay)
    note: str = ""


def _min(a, b):
    return z3.If(a <= b, a, b)


def _max(a, b):
    return z3.If(a >= b, a, b)


def _unit(x):
    return z3.And(0 <= x, x <= 1)


def _benefit(d: Definitions, i: int, a, s, k):
    if i == 0:
        return d.bnf(a, s, 0)
    if i in (1, 2, 3, 4):
        return d.over_future("bnf", a, s, k, i in (1, 3))
    return d.bnf(a, s, k)


def degrees_in_unit_interval(d: Definitions, v: At):
    return z3.And(z3.Implies(v.k >= 0, z3.And([_unit(d.opp(i, v.a, v.s, v.k)) for i in range(7)])),
                  z3.Implies(v.K >= 0, _unit(d.eq(v.s, v.K))))


def equilibrium_iff_no_opportunity(d: Definitions, v: At):
    b, k = z3.Const("b", d.Action), z3.Int("j")
    none = z3.And(z3.ForAll([b], d.opp(0, b, v.s, 0) <= 0),
                  z3.ForAll([b, k], z3.Implies(z3.And(1 <= k, k <= v.K),
                                               z3.And([d.opp(i, b, v.s, k) <= 0 for i in range(1, 7)]))))
    return z3.Implies(v.K >= 0, (d.eq(v.s, v.K) == 1) == none)


def k_zero_is_opp0(d: Definitions, v: At):
    return z3.And([d.opp(i, v.a, v.s, 0) == d.opp(0, v.a, v.s, 0) for i in range(1, 7)])


PAIRS = ((2, 1), (4, 3), (6, 5))


def min_types_below_max_types(d: Definitions, v: At):
    return z3.Implies(v.k >= 1, z3.And([d.opp(lo, v.a, v.s, v.k) <= d.opp(hi, v.a, v.s, v.k) for lo, hi in PAIRS]))


def deterministic(d: Definitions) -> list:
    x, y = z3.Consts("x y", d.State)
    nxt = z3.Function("next", d.State, d.State)
    return [z3.ForAll([x], d.fr(x, nxt(x))), z3.ForAll([x, y], z3.Implies(d.fr(x, y), y == nxt(x)))]


def walk(d: Definitions, step) -> tuple:
    """``walk(k, s)``: the state k steps of ``step`` (a function) from s, by recursion on k."""
    w = z3.Function("walk", z3.IntSort(), d.State, d.State)
    s, k = z3.Const("s", d.State), z3.Int("k")
    return w, [z3.ForAll([s], w(0, s) == s),
               z3.ForAll([k, s], z3.Implies(k >= 0, w(k + 1, s) == step(w(k, s))), patterns=[w(k + 1, s)])]


def _next(d: Definitions):
    return z3.Function("next", d.State, d.State)


def one_future(d: Definitions, k):
    """F^k(s) = {walk(k, s)} for every s, walking the deterministic free-run's ``next``."""
    s, x = z3.Consts("s x", d.State)
    w, _ = walk(d, _next(d))
    return z3.And(z3.ForAll([s], d.F(k, s, w(k, s))),
                  z3.ForAll([s, x], z3.Implies(d.F(k, s, x), x == w(k, s))))


def one_future_definitions(d: Definitions) -> list:
    return walk(d, _next(d))[1]


def some_future(d: Definitions, k):
    """walk(k, s), stepping to a successor or staying at a dead end, is in F^k(s): F^k(s) is never empty."""
    s = z3.Const("s", d.State)
    w, _ = walk(d, lambda x: z3.If(d.dead(x), x, d.succ(x)))
    return z3.ForAll([s], d.F(k, s, w(k, s)))


def some_future_definitions(d: Definitions) -> list:
    return walk(d, lambda x: z3.If(d.dead(x), x, d.succ(x)))[1]


def deterministic_pairs_equal(d: Definitions, v: At):
    return z3.Implies(v.k >= 1, z3.And([d.opp(lo, v.a, v.s, v.k) == d.opp(hi, v.a, v.s, v.k) for lo, hi in PAIRS]))


def now_types_below_undesirability(d: Definitions, v: At):
    parts = []
    for i in (0, 1, 2):
        o = d.opp(i, v.a, v.s, v.k)
        parts += [o <= 1 - d.des(v.s), z3.Implies(d.des(v.s) == 1, o == 0)]
    return z3.Implies(v.k >= 0, z3.And(parts))


def equilibrium_monotone_in_k(d: Definitions, v: At):
    return z3.Implies(v.K >= 0, d.eq(v.s, v.K + 1) <= d.eq(v.s, v.K))


def pooling_never_lowers(d: Definitions, v: At):
    return z3.Implies(z3.And(v.K >= 0, _unit(v.h)), d.pool_max(v.s, v.K, extra=v.h) >= d.pool_max(v.s, v.K))


def integrated_best_is_the_larger(d: Definitions, v: At):
    return z3.Implies(z3.And(v.K >= 0, _unit(v.h)), d.pool_max(v.s, v.K, extra=v.h) == _max(d.pool_max(v.s, v.K), v.h))


def hirr_clamp_at_least_effect(d: Definitions, v: At):
    decrease, increase = (f(x, v.e) for f, x in zip(DES_CHANGES["clamp"], (v.dn, v.dr)))
    degree = _min(1 - decrease, increase)   # hirr_opportunity
    return z3.Implies(z3.And(_unit(v.e), _unit(v.dn), _unit(v.dr)), z3.And(degree >= v.e, _unit(degree)))


DES_CHANGES = {  # proactive_logic/model/des_change.py: (decrease(d), increase(d)) with effect e
    "clamp": (lambda d, e: _min(d, 1 - e), lambda d, e: _max(d, e)),
    "set": (lambda d, e: 1 - e, lambda d, e: e),
    "additive": (lambda d, e: _max(0, d - e), lambda d, e: _min(1, d + e)),
    "multiplicative": (lambda d, e: d * (1 - e), lambda d, e: 1 - (1 - d) * (1 - e)),
}


def hirr_degree_in_unit_interval(d: Definitions, v: At):
    """Under every Des change, the modified Des values and the HIRR degree lie in [0, 1]."""
    parts = []
    for decrease, increase in DES_CHANGES.values():
        lowered, raised = decrease(v.dn, v.e), increase(v.dr, v.e)
        parts += [_unit(lowered), _unit(raised), _unit(_min(1 - lowered, raised)), lowered <= v.dn, raised >= v.dr] \
            if decrease is not DES_CHANGES["set"][0] else [_unit(lowered), _unit(raised), _unit(_min(1 - lowered, raised))]
    return z3.Implies(z3.And(_unit(v.e), _unit(v.dn), _unit(v.dr)), z3.And(parts))


def degree_at_most_benefit(d: Definitions, v: At):
    return z3.Implies(v.k >= 1, z3.And([d.opp(i, v.a, v.s, v.k) <= _benefit(d, i, v.a, v.s, v.k) for i in range(1, 7)]
                                       + [d.opp(0, v.a, v.s, 0) <= _benefit(d, 0, v.a, v.s, 0)]))


def choose_is_order_independent(d: Definitions, v: At):
    """``choose()`` takes the least opportunity by ``Opportunity.sort_key``: (-degree, type,
    -benefit, k, action name, source), compared lexicographically, action names and sources
    as strings (a strict total order: ``before`` below).  That comparison is a strict total
    order on opportunities (irreflexive, transitive, and any two that differ are ordered),
    so a finite pool has exactly one least member, whatever the order it is given in."""
    S = d.Action  # action names: any strict total order on them
    before = z3.Function("name_before", S, S, z3.BoolSort())
    src_before = z3.Function("source_before", z3.IntSort(), z3.IntSort(), z3.BoolSort())
    p, q, r = z3.Consts("p q r", S)
    i, j, n = z3.Ints("i j n")
    order = lambda rel, x, y, z: [z3.Not(rel(x, x)), z3.Implies(z3.And(rel(x, y), rel(y, z)), rel(x, z)),  # noqa: E731
                                 z3.Or(x == y, rel(x, y), rel(y, x))]
    axioms = [z3.ForAll([p, q, r], z3.And(order(before, p, q, r))), z3.ForAll([i, j, n], z3.And(order(src_before, i, j, n)))]

    def key(tag):
        return (z3.Real(f"deg_{tag}"), z3.Int(f"type_{tag}"), z3.Real(f"bnf_{tag}"), z3.Int(f"k_{tag}"),
                z3.Const(f"name_{tag}", S), z3.Int(f"src_{tag}"))

    def less(x, y):
        parts = [(-x[0] < -y[0], -x[0] == -y[0]), (x[1] < y[1], x[1] == y[1]), (-x[2] < -y[2], -x[2] == -y[2]),
                 (x[3] < y[3], x[3] == y[3]), (before(x[4], y[4]), x[4] == y[4]), (src_before(x[5], y[5]), x[5] == y[5])]
        out = z3.BoolVal(False)
        for lt, eq in reversed(parts):
            out = z3.Or(lt, z3.And(eq, out))
        return out

    x, y, z = key("x"), key("y"), key("z")
    same = z3.And([a == b for a, b in zip(x, y)])
    total_order = z3.And(z3.Not(less(x, x)), z3.Implies(z3.And(less(x, y), less(y, z)), less(x, z)),
                         z3.Or(same, less(x, y), less(y, x)))
    return z3.Implies(z3.And(axioms), total_order)


def desirable_state_in_equilibrium(d: Definitions, v: At):
    return z3.Implies(z3.And(v.K >= 0, d.des(v.s) == 1), d.eq(v.s, v.K) == 1)


def opp6_below_opp5(d: Definitions, v: At):
    return z3.Implies(v.k >= 1, d.opp(6, v.a, v.s, v.k) <= d.opp(5, v.a, v.s, v.k))


def future_types_below_present(d: Definitions, v: At):
    return z3.Implies(v.k >= 1, d.opp(3, v.a, v.s, v.k) <= d.opp(1, v.a, v.s, v.k))


_BOUNDED = {t.name: t for t in CATALOGUE}
PROVED, REFUTED = Outcome.PROVED, Outcome.REFUTED


def _entry(name: str, goal, statement: str | None = None, conventions: Conventions | None = None,
           expected: Outcome | None = None, **kw) -> Unbounded:
    bounded = _BOUNDED.get(name)
    return Unbounded(name, statement or bounded.statement, conventions or bounded.conventions,
                     expected or bounded.expected, goal, bounded=bounded, note=kw.pop("note", bounded.note if bounded else ""),
                     **kw)


UNBOUNDED = [
    _entry("degrees-in-unit-interval", degrees_in_unit_interval),
    _entry("equilibrium-iff-no-opportunity", equilibrium_iff_no_opportunity),
    _entry("k-zero-is-opp0", k_zero_is_opp0),
    _entry("min-types-below-max-types", min_types_below_max_types),
    _entry("deterministic-pairs-equal", deterministic_pairs_equal, assumption=deterministic,
           lemmas=(Lemma("one-future", one_future, one_future_definitions),)),
    _entry("now-types-below-undesirability", now_types_below_undesirability),
    _entry("equilibrium-monotone-in-K", equilibrium_monotone_in_k),
    _entry("pooling-never-lowers", pooling_never_lowers),
    _entry("integrated-best-is-the-larger", integrated_best_is_the_larger,
           "The integrated pool's best degree is the larger of EqM's best and HIRR's degree.", DEFAULT, PROVED),
    _entry("hirr-clamp-at-least-effect", hirr_clamp_at_least_effect,
           "Under the clamp Des change with effect e, the HIRR opportunity's degree lies in [e, 1] "
           "(a recognised intention is never dropped for a zero degree).", DEFAULT, PROVED),
    _entry("hirr-degree-in-unit-interval", hirr_degree_in_unit_interval,
           "Under every Des change (clamp, set, additive, multiplicative) the modified Des values and the HIRR "
           "opportunity's degree lie in [0, 1]; all but set lower Des(s) and raise Des of the result.", DEFAULT, PROVED),
    _entry("degree-at-most-benefit", degree_at_most_benefit,
           "Every Opp_i(a, s, k)'s degree is at most its benefit.", DEFAULT, PROVED),
    _entry("choose-is-order-independent", choose_is_order_independent,
           "choose()'s comparison (degree, type, benefit, k, action name, source) is a strict total order, "
           "so the choice is the same for any order of the pool.", DEFAULT, PROVED),
    _entry("opp6-below-opp5-inf-empty-one-stutter", opp6_below_opp5, conventions=INF_EMPTY_ONE_STUTTER,
           lemmas=(Lemma("some-future", some_future, some_future_definitions),)),
    _entry("desirable-state-in-equilibrium", desirable_state_in_equilibrium),
    _entry("opp6-below-opp5-inf-empty-one", opp6_below_opp5),
    _entry("future-types-below-present", future_types_below_present),
]
