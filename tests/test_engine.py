"""The memoised reference engine against the naive transcription, and the conventions."""

from fractions import Fraction

import pytest
from hypothesis import given, strategies as st

from naive_eqm import NaiveEqM
from proactive_logic.model.conventions import DEFAULT, INF_EMPTY_ONE, STUTTERING, Conventions, DeadEnd, pool_indices
from proactive_logic.model.opportunity import Opportunity, choose
from proactive_logic.engines.reference import ReferenceEngine
from proactive_logic.model.system import ExplicitState, ExplicitSystem
from strategies import explicit_systems

F = Fraction


def system(des, free_run=None, actions=None, horizon=2):
    states = {n: ExplicitState(n, frozenset({n}), F(d)) for n, d in des.items()}
    return ExplicitSystem(
        states,
        {s: frozenset(t) for s, t in (free_run or {}).items()},
        {a: {s: frozenset(t) for s, t in m.items()} for a, m in (actions or {}).items()},
        horizon,
    )


@given(explicit_systems(), st.sampled_from([DEFAULT, INF_EMPTY_ONE, STUTTERING]))
def test_engine_equals_naive_transcription(sys_, conventions):
    engine, naive = ReferenceEngine(sys_, conventions), NaiveEqM(sys_, conventions)
    for s in sys_.states:
        expected = naive.all_opps(s, sys_.lookahead)
        computed = {(o.kind, o.action, o.k): o.degree for o in engine.pool(s, sys_.lookahead)}
        assert computed == expected
        assert engine.eq(s, sys_.lookahead) == naive.eq(s, sys_.lookahead)
        for k in range(sys_.lookahead + 1):
            assert engine.future(s, k) == naive.F(s, k)


@given(explicit_systems())
def test_evaluation_is_consistent(sys_):
    engine = ReferenceEngine(sys_)
    for s in sys_.states:
        ev = engine.evaluate(s, sys_.lookahead)
        assert all(o.degree > 0 for o in ev.opportunities)
        assert ev.eq == 1 - max((o.degree for o in ev.opportunities), default=F(0))
        assert (ev.eq == 1) == (ev.chosen is None)
        assert ev.chosen == choose(ev.opportunities) == (ev.argmax[0] if ev.argmax else None)
        assert all(o.degree == 1 - ev.eq for o in ev.argmax)
        for o in ev.opportunities:
            assert F(0) <= o.degree <= 1
            assert (o.kind == 0) == (o.k == 0)


class TestConventions:
    """Each named convention of proactive_logic.model.conventions, on a tiny system."""

    def test_f0_is_the_state_itself(self):
        sys_ = system({"a": 1, "b": 0}, {"a": ["b"]})
        assert ReferenceEngine(sys_).future("a", 0) == {"a"}

    def test_dead_end_has_no_future(self):
        sys_ = system({"a": 1})
        engine = ReferenceEngine(sys_)
        assert engine.future("a", 1) == frozenset() and engine.future("a", 3) == frozenset()

    def test_stutter_alternative(self):
        sys_ = system({"a": "0.3"}, actions={"x": {"a": ["a"]}})
        assert ReferenceEngine(sys_, STUTTERING).future("a", 2) == {"a"}
        assert ReferenceEngine(sys_, STUTTERING).bnf("x", "a", 2) == F(3, 10)

    def test_inapplicable_action_has_benefit_zero(self):
        sys_ = system({"a": 0, "b": 1}, actions={"x": {"b": ["b"]}})
        engine = ReferenceEngine(sys_, INF_EMPTY_ONE)
        assert engine.bnf("x", "a", 0) == 0  # even when inf {} = 1

    def test_empty_look_ahead_gives_zero(self):
        sys_ = system({"a": 0, "b": 1}, actions={"x": {"a": ["b"]}})
        engine = ReferenceEngine(sys_)
        assert engine.bnf("x", "a", 1) == 0  # F^1(b) is empty
        for kind in range(1, 7):
            assert engine.degree(kind, "x", "a", 1) == 0
        assert engine.degree(0, "x", "a", 0) == 1

    def test_inf_empty_one_alternative(self):
        sys_ = system({"a": 0, "b": 1}, actions={"x": {"a": ["b"]}})
        engine = ReferenceEngine(sys_, INF_EMPTY_ONE)
        assert engine.bnf("x", "a", 1) == 1
        assert engine.degree(6, "x", "a", 1) == 1 > engine.degree(5, "x", "a", 1) == 0

    def test_pool_is_opp0_at_k0_and_the_others_from_1(self):
        assert list(pool_indices(0)) == [(0, 0)]
        assert list(pool_indices(2)) == [(0, 0)] + [(i, k) for k in (1, 2) for i in range(1, 7)]

    def test_opp0_only_at_k0(self):
        sys_ = system({"a": 0}, actions={"x": {"a": ["a"]}})
        with pytest.raises(ValueError):
            ReferenceEngine(sys_).opportunity(0, "x", "a", 1)

    def test_every_type_equals_opp0_at_k0(self):
        sys_ = system({"a": "0.2", "b": "0.9"}, {"a": ["b"]}, {"x": {"a": ["b"]}})
        engine = ReferenceEngine(sys_)
        assert {engine.degree(i, "x", "a", 0) for i in range(7)} == {F(8, 10)}

    def test_eq_is_one_without_opportunities(self):
        sys_ = system({"a": 1})
        engine = ReferenceEngine(sys_)
        assert engine.eq("a", 2) == 1 and engine.eqm("a", 2) is None

    def test_conventions_are_frozen_values(self):
        with pytest.raises(AttributeError):
            DEFAULT.inf_empty = F(1)  # type: ignore[misc]
        assert Conventions() == DEFAULT and DEFAULT.dead_end is DeadEnd.NO_FUTURE


class TestChoose:
    def opp(self, kind, action, k, degree, benefit):
        return Opportunity(kind, action, "s", k, F(degree), F(benefit))

    def test_highest_degree_wins(self):
        a, b = self.opp(5, "a", 2, "0.5", "1"), self.opp(0, "b", 0, "0.6", "0.6")
        assert choose([a, b]) is b

    def test_ties_by_type_then_benefit_then_k_then_name(self):
        by_type = [self.opp(4, "a", 1, "0.4", "1"), self.opp(3, "z", 1, "0.4", "0.4")]
        assert choose(by_type).kind == 3
        by_benefit = [self.opp(5, "a", 1, "0.4", "0.5"), self.opp(5, "b", 1, "0.4", "0.9")]
        assert choose(by_benefit).action == "b"
        by_k = [self.opp(5, "a", 2, "0.4", "1"), self.opp(5, "a", 1, "0.4", "1")]
        assert choose(by_k).k == 1
        by_name = [self.opp(5, "b", 1, "0.4", "1"), self.opp(5, "a", 1, "0.4", "1")]
        assert choose(by_name).action == "a"

    @given(st.permutations(list(range(6))))
    def test_independent_of_order(self, order):
        opps = [self.opp(i % 3 + 3, f"a{i % 2}", i % 2 + 1, "0.4", "0.5") for i in range(6)]
        assert choose([opps[i] for i in order]) == choose(opps)

    def test_nothing_inferred(self):
        assert choose([self.opp(0, "a", 0, "0", "0")]) is None

    def test_exact_tie_not_lost_to_floats(self):
        # 1 - 0.8 is 0.19999999999999996 in floats; exactly 1/5 here.
        sys_ = system({"a": "0.8", "b": "0.2", "c": "1"}, {"a": ["b"]}, {"x": {"a": ["c"]}, "y": {"b": ["c"]}})
        engine = ReferenceEngine(sys_)
        assert engine.degree(0, "x", "a", 0) == F(1, 5)
        assert engine.degree(3, "y", "a", 1) == F(4, 5)


def test_long_horizons_do_not_recurse():
    n = 3000
    des = {f"s{i}": ("1" if i % 2 else "1/2") for i in range(n)}
    sys_ = system(des, {f"s{i}": [f"s{i + 1}"] for i in range(n - 1)}, {"x": {"s0": ["s1"]}}, horizon=n)
    engine = ReferenceEngine(sys_)
    assert engine.future("s0", n - 1) == {f"s{n - 1}"}
    assert engine.bnf("x", "s0", n - 2) == 1  # s1 + (n-2) = s(n-1), odd: Des 1
    assert engine.degree(5, "x", "s0", n - 1) == 0  # F^(n-1)(x(s0)) is empty
    assert engine.evaluate("s0", 2000).chosen is not None
