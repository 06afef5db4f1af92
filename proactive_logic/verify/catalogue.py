"""Named theorems about the EqM definitions.

Each theorem has a statement in words, the conventions it assumes, its scope
(set by ``proactive prove --bound N``: every system of at most N states and
two action schemes, every Des in [0, 1] as exact reals, the lookaheads up to
the bound), and its expected outcome.  ``prop`` builds the property as an
SMT-LIB term over the pool of state 0 of a symbolic system, or as a list of
terms whose conjunction is the property: its steps, every one but the last
(a lemma) proved on its own, the last with the lemmas asserted (a
conjunction split this way is the same property, and each check is far
smaller for cvc5; ``--solver-timeout`` then limits each check); ``holds``
computes the same property with the reference engine, so that every
countermodel is replayed.
"""

from __future__ import annotations

from ..model.conventions import DEFAULT, INF_EMPTY_ONE, Conventions, DeadEnd
from ..vocabulary import Outcome
from .prover import Lookaheads, Theorem

PROVED, REFUTED = Outcome.PROVED, Outcome.REFUTED

INF_EMPTY_ONE_STUTTER = Conventions(name="inf-empty-one+stutter", dead_end=DeadEnd.STUTTER, inf_empty=INF_EMPTY_ONE.inf_empty)


def _and(parts: list[str]) -> str:
    return f"(and {' '.join(parts)})" if parts else "true"


def _pool_values(engine, state, lookahead):
    return {(o.kind, o.action, o.k): o.degree for o in engine.pool(state, lookahead)}


def _types(ctx, k):
    return {(i, a): ctx.deg(i, a, k) for i in range(7) for a in ctx.actions}


def bounds(ctx):
    parts = [f"(and (<= 0.0 {d}) (<= {d} 1.0))" for d in ctx.pool(ctx.lookahead)]
    eq = ctx.eq(ctx.lookahead)
    return parts + [f"(and (<= 0.0 {eq}) (<= {eq} 1.0))"]  # the degrees' bounds are lemmas for Eq's


def bounds_hold(engine, s, K):
    return all(0 <= d <= 1 for d in _pool_values(engine, s, K).values()) and 0 <= engine.eq(s, K) <= 1


def eq_one(ctx):
    pool = ctx.pool(ctx.lookahead)
    none = _and([f"(<= {d} 0.0)" for d in pool])
    return f"(= (= {ctx.eq(ctx.lookahead)} 1.0) {none})"


def eq_one_holds(engine, s, K):
    ev = engine.evaluate(s, K)
    return (ev.eq == 1) == (not ev.opportunities) == (ev.chosen is None)


def k_zero(ctx):
    return [f"(= {ctx.deg(i, a, 0)} {ctx.deg(0, a, 0)})" for a in ctx.actions for i in range(1, 7)]


def k_zero_holds(engine, s, K):
    return all(engine.degree(i, a, s, 0) == engine.degree(0, a, s, 0) for a in engine.system.actions for i in range(1, 7))


PAIRS = ((2, 1), (4, 3), (6, 5))


def ordered(ctx):
    return [f"(<= {ctx.deg(lo, a, k)} {ctx.deg(hi, a, k)})"
            for k in range(1, ctx.lookahead + 1) for a in ctx.actions for lo, hi in PAIRS]


def ordered_holds(engine, s, K):
    v = _pool_values(engine, s, K)
    return all(v[(lo, a, k)] <= v[(hi, a, k)] for k in range(1, K + 1) for a in engine.system.actions for lo, hi in PAIRS)


def equal_pairs(ctx):
    return [f"(= {ctx.deg(lo, a, k)} {ctx.deg(hi, a, k)})"
            for k in range(1, ctx.lookahead + 1) for a in ctx.actions for lo, hi in PAIRS]


def equal_pairs_holds(engine, s, K):
    v = _pool_values(engine, s, K)
    return all(v[(lo, a, k)] == v[(hi, a, k)] for k in range(1, K + 1) for a in engine.system.actions for lo, hi in PAIRS)


def now_bounded(ctx):
    parts = []
    for k in range(0, ctx.lookahead + 1):
        for a in ctx.actions:
            for i in ((0,) if k == 0 else (1, 2)):
                d = ctx.deg(i, a, k)
                parts.append(f"(<= {d} (- 1.0 {ctx.des_s}))")
                parts.append(f"(=> (= {ctx.des_s} 1.0) (= {d} 0.0))")
    return parts


def now_bounded_holds(engine, s, K):
    v = _pool_values(engine, s, K)
    undes = 1 - engine.des(s)
    return all(d <= undes and (undes != 0 or d == 0) for (i, _, _), d in v.items() if i in (0, 1, 2))


def eq_monotone(ctx):
    return f"(<= {ctx.eq(ctx.lookahead + 1)} {ctx.eq(ctx.lookahead)})"


def eq_monotone_holds(engine, s, K):
    return engine.eq(s, K + 1) <= engine.eq(s, K)


def pooling(ctx):
    # an arbitrary HIRR degree h in [0, 1], pooled with EqM's opportunities
    ctx.encoder.lines.append("(declare-const hirr Real)\n(assert (and (<= 0.0 hirr) (<= hirr 1.0)))")
    eqm = ctx.max_of(ctx.pool(ctx.lookahead))
    pooled = ctx.max_of([eqm, "hirr"])
    return f"(>= {pooled} {eqm})"


def pooling_holds(engine, s, K):
    from fractions import Fraction

    best = max((o.degree for o in engine.opportunities(s, K)), default=Fraction(0))
    return all(max(best, h) >= best for h in (Fraction(0), Fraction(1, 2), Fraction(1)))


def desirable_in_equilibrium(ctx):
    return f"(=> (= {ctx.des_s} 1.0) (= {ctx.eq(ctx.lookahead)} 1.0))"


def desirable_in_equilibrium_holds(engine, s, K):
    return engine.des(s) != 1 or engine.eq(s, K) == 1


def opp6_le_opp5(ctx):
    return [f"(<= {ctx.deg(6, a, k)} {ctx.deg(5, a, k)})" for k in range(1, ctx.lookahead + 1) for a in ctx.actions]


def opp6_le_opp5_holds(engine, s, K):
    v = _pool_values(engine, s, K)
    return all(v[(6, a, k)] <= v[(5, a, k)] for k in range(1, K + 1) for a in engine.system.actions)


def opp3_le_opp1(ctx):
    return [f"(<= {ctx.deg(3, a, k)} {ctx.deg(1, a, k)})" for k in range(1, ctx.lookahead + 1) for a in ctx.actions]


def opp3_le_opp1_holds(engine, s, K):
    v = _pool_values(engine, s, K)
    return all(v[(3, a, k)] <= v[(1, a, k)] for k in range(1, K + 1) for a in engine.system.actions)


CATALOGUE = [
    Theorem("degrees-in-unit-interval", "Every Opp_i(a, s, k) and Eq(s, K) lies in [0, 1].",
            DEFAULT, PROVED, bounds, bounds_hold),
    Theorem("equilibrium-iff-no-opportunity",
            "Eq(s, K) = 1 exactly when no opportunity has degree > 0, exactly when EqM(s, K) returns nothing.",
            DEFAULT, PROVED, eq_one, eq_one_holds,
            note="the second equivalence is Algorithm 2's test Eq(s, K) < 1, true by construction"),
    Theorem("k-zero-is-opp0", "For k = 0 every Opp_i(a, s, 0) equals Opp_0(a, s, 0), since F^0(s) = {s}.",
            DEFAULT, PROVED, k_zero, k_zero_holds, lookaheads=Lookaheads.ZERO),
    Theorem("min-types-below-max-types", "Opp_2 <= Opp_1, Opp_4 <= Opp_3 and Opp_6 <= Opp_5.",
            DEFAULT, PROVED, ordered, ordered_holds),
    Theorem("deterministic-pairs-equal",
            "With a deterministic free-run (one successor everywhere): Opp_1 = Opp_2, Opp_3 = Opp_4, Opp_5 = Opp_6.",
            DEFAULT, PROVED, equal_pairs, equal_pairs_holds, assumption=lambda ctx: ctx.system.deterministic()),
    Theorem("now-types-below-undesirability",
            "Opp_0, Opp_1, Opp_2 <= 1 - Des(s); in a fully desirable state they are 0.",
            DEFAULT, PROVED, now_bounded, now_bounded_holds, note="true by construction: each is a min with 1 - Des(s)"),
    Theorem("equilibrium-monotone-in-K", "Eq(s, K + 1) <= Eq(s, K): looking further never raises equilibrium.",
            DEFAULT, PROVED, eq_monotone, eq_monotone_holds, lookaheads=Lookaheads.PAIRS,
            note="the pool at K + 1 contains the pool at K"),
    Theorem("pooling-never-lowers", "The integrated choice's degree is at least EqM's (pooling never lowers the best degree).",
            DEFAULT, PROVED, pooling, pooling_holds, note="true by construction: a maximum over a larger pool"),
    Theorem("desirable-state-in-equilibrium", "Conjecture: a fully desirable state is in equilibrium (Des(s) = 1 => Eq(s, K) = 1).",
            DEFAULT, REFUTED, desirable_in_equilibrium, desirable_in_equilibrium_holds,
            note="false: the future can be undesirable (Table 3's s0)"),
    Theorem("opp6-below-opp5-inf-empty-one", "Conjecture, under inf {} = 1: Opp_6 <= Opp_5.",
            INF_EMPTY_ONE, REFUTED, opp6_le_opp5, opp6_le_opp5_holds,
            note="false: at a state whose look-ahead is empty, Opp_6 = Bnf > 0 = Opp_5"),
    Theorem("opp6-below-opp5-inf-empty-one-stutter",
            "Under inf {} = 1 with a stuttering free-run (no empty look-ahead): Opp_6 <= Opp_5.",
            INF_EMPTY_ONE_STUTTER, PROVED, opp6_le_opp5, opp6_le_opp5_holds),
    Theorem("future-types-below-present", "Conjecture: Opp_3 <= Opp_1 (acting later never beats acting on the present).",
            DEFAULT, REFUTED, opp3_le_opp1, opp3_le_opp1_holds,
            note="false: a desirable state can have an undesirable future (Table 3's s0: Opp_3 = 0.4, Opp_1 = 0)"),
]
