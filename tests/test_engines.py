"""One shared test class run against every engine (as dd runs its backends),
and engine-against-engine cross-checks on hypothesis-generated systems."""

from fractions import Fraction

import pytest
from hypothesis import given, settings, strategies as st
from budget import examples

from proactive_logic.engines.asp import AspEngine
from proactive_logic.model.conventions import DEFAULT, INF_EMPTY_ONE, STUTTERING
from proactive_logic.engines.reference import ReferenceEngine
from proactive_logic.model.system import ExplicitState, ExplicitSystem
from proactive_logic.engines.smt import SmtEngine
from proactive_logic.engines.arrays import ArrayEngine
from proactive_logic.engines.vector import VectorEngine
from strategies import explicit_systems

F = Fraction


def system(des, free_run=None, actions=None, horizon=2):
    states = {n: ExplicitState(n, frozenset({n}), F(d)) for n, d in des.items()}
    return ExplicitSystem(states, {s: frozenset(t) for s, t in (free_run or {}).items()},
                          {a: {s: frozenset(t) for s, t in m.items()} for a, m in (actions or {}).items()}, horizon)


# (system, state, conventions, {(type, action, k): degree} that must hold, expected Eq)
DISHES = system({"s0": "1", "s1": "0.6"}, {"s0": ["s1"]}, {"clean": {"s1": ["s0"]}})
HAIL = system({"home": "1", "soon": "1", "hail": "0", "rain": "2/5", "safe": "1", "safe1": "1", "safe2": "1"},
              {"home": ["soon"], "soon": ["hail", "rain"], "safe": ["safe1"], "safe1": ["safe2"]},
              {"warn": {"home": ["safe"], "soon": ["safe"]}}, horizon=2)
DEAD = system({"a": "0", "b": "1"}, {}, {"x": {"a": ["b"]}}, horizon=1)
THIRDS = system({"p": "1/3", "q": "2/3", "r": "1/7"}, {"p": ["q", "r"], "q": ["p"]},
                {"f": {"p": ["q"], "q": ["q", "r"]}, "g": {"r": ["p"]}}, horizon=2)
KNOWN = [
    ("dishes s0", DISHES, "s0", DEFAULT, {(3, "clean", 1): F(2, 5), (4, "clean", 1): F(2, 5), (0, "clean", 0): 0}, F(3, 5)),
    ("dishes s1", DISHES, "s1", DEFAULT, {(0, "clean", 0): F(2, 5), (3, "clean", 1): 0}, F(3, 5)),
    ("hail", HAIL, "home", DEFAULT, {(5, "warn", 2): 1, (6, "warn", 2): F(3, 5), (5, "warn", 1): 0}, 0),
    ("dead end", DEAD, "a", DEFAULT, {(0, "x", 0): 1, (5, "x", 1): 0, (6, "x", 1): 0, (3, "x", 1): 0}, 0),
    ("inf empty one", DEAD, "a", INF_EMPTY_ONE, {(6, "x", 1): 1, (5, "x", 1): 0, (4, "x", 1): 1}, 0),
    ("stutter", DEAD, "a", STUTTERING, {(5, "x", 1): 1, (3, "x", 1): 1, (1, "x", 1): 1}, 0),
    ("thirds", THIRDS, "p", DEFAULT, {(0, "f", 0): F(2, 3), (1, "g", 1): F(1, 3), (2, "g", 1): 0, (3, "g", 1): F(1, 3), (3, "f", 2): F(2, 3), (5, "f", 2): F(1, 7)}, F(1, 3)),
]


class EngineContract:
    """Subclasses set ``make(system, conventions)``."""

    @staticmethod
    def make(system, conventions):
        raise NotImplementedError

    @pytest.mark.parametrize("name, sys_, state, conventions, expected, eq", KNOWN, ids=[k[0] for k in KNOWN])
    def test_known_answers(self, name, sys_, state, conventions, expected, eq):
        engine = self.make(sys_, conventions)
        values = {(o.kind, o.action, o.k): o.degree for o in engine.pool(state, sys_.lookahead)}
        for key, degree in expected.items():
            assert values[key] == degree, key
        ev = engine.evaluate(state, sys_.lookahead)
        assert ev.eq == eq
        assert (ev.chosen is None) == (eq == 1)

    def test_pool_has_every_type_action_and_k(self):
        engine = self.make(THIRDS, DEFAULT)
        keys = {(o.kind, o.action, o.k) for o in engine.pool("p", 2)}
        assert keys == {(0, a, 0) for a in ("f", "g")} | {(i, a, k) for i in range(1, 7) for a in ("f", "g") for k in (1, 2)}

    def test_degrees_are_fractions(self):
        engine = self.make(THIRDS, DEFAULT)
        assert all(isinstance(o.degree, Fraction) and isinstance(o.benefit, Fraction) for o in engine.pool("p", 2))

    def test_the_hiking_scenario(self, hiking):
        engine = self.make(hiking.system, DEFAULT)
        ev = engine.evaluate(hiking.state("s2.0"), 2)
        assert (ev.chosen.kind, ev.chosen.action, ev.chosen.k, ev.chosen.degree) == (5, "warn", 2, 1)


class TestReference(EngineContract):
    make = staticmethod(lambda s, c: ReferenceEngine(s, c))


class TestVector(EngineContract):
    make = staticmethod(lambda s, c: VectorEngine(s, c))


class TestArray(EngineContract):
    make = staticmethod(lambda s, c: ArrayEngine(s, c) if isinstance(s, ExplicitSystem) else VectorEngine(s, c))


class TestAsp(EngineContract):
    make = staticmethod(lambda s, c: AspEngine(s, c))


class TestSmt(EngineContract):
    make = staticmethod(lambda s, c: SmtEngine(s, c))


def same_values(a, b, state, horizon):
    pa = {(o.kind, o.action, o.k): (o.degree, o.benefit) for o in a.pool(state, horizon)}
    pb = {(o.kind, o.action, o.k): (o.degree, o.benefit) for o in b.pool(state, horizon)}
    assert pa == pb, state
    ea, eb = a.evaluate(state, horizon), b.evaluate(state, horizon)
    assert (ea.eq, ea.chosen, ea.argmax) == (eb.eq, eb.chosen, eb.argmax)


CONVENTIONS = st.sampled_from([DEFAULT, INF_EMPTY_ONE, STUTTERING])


@given(explicit_systems(max_states=5), CONVENTIONS)
def test_asp_equals_reference_on_random_systems(sys_, conventions):
    reference, asp = ReferenceEngine(sys_, conventions), AspEngine(sys_, conventions)
    asp.prepare(list(sys_.states), sys_.lookahead)  # all states in one solve
    for s in sys_.states:
        same_values(reference, asp, s, sys_.lookahead)


@settings(max_examples=examples(300))
@given(explicit_systems(max_states=7, max_actions=4), CONVENTIONS)
def test_vector_equals_reference_on_random_systems(sys_, conventions):
    reference, vector = ReferenceEngine(sys_, conventions), VectorEngine(sys_, conventions)
    for s in sys_.states:
        same_values(reference, vector, s, sys_.lookahead)
        assert vector.evaluate(s, sys_.lookahead).opportunities == reference.evaluate(s, sys_.lookahead).opportunities


@settings(max_examples=examples(300))
@given(explicit_systems(max_states=7, max_actions=4), CONVENTIONS, st.booleans())
def test_the_array_path_equals_reference_on_random_systems(sys_, conventions, compact):
    if compact:   # the storage of large files
        from proactive_logic.io.explicit_json import dumps_explicit_system, parse_explicit_system

        sys_ = parse_explicit_system(dumps_explicit_system(sys_), fast=True)
    reference, arrays = ReferenceEngine(sys_, conventions), ArrayEngine(sys_, conventions)
    for s in sys_.states:
        same_values(reference, arrays, s, sys_.lookahead)
        assert arrays.evaluate(s, sys_.lookahead).opportunities == reference.evaluate(s, sys_.lookahead).opportunities


@settings(max_examples=int(__import__("os").environ.get("SMT_EXAMPLES", examples(300))))
@given(explicit_systems(max_states=5), CONVENTIONS)
def test_smt_equals_reference_on_random_systems(sys_, conventions):
    reference, smt = ReferenceEngine(sys_, conventions), SmtEngine(sys_, conventions)
    for s in sys_.states:
        same_values(reference, smt, s, sys_.lookahead)


@pytest.mark.parametrize("name", ["s0", "s1.0", "s2.0", "s3.0", "s2.0'", "s4.0"])
def test_both_asp_encodings_agree_on_hiking(hiking, name):
    explicit, factored = AspEngine(hiking.system), AspEngine(hiking.system, encoding_name="factored")
    same_values(explicit, factored, hiking.state(name), 2)
    same_values(ReferenceEngine(hiking.system), factored, hiking.state(name), 2)


@pytest.mark.parametrize("horizon", [0, 1, 2, 3])
def test_factored_encoding_on_a_scenario_without_clock_and_with_variables(tmp_path, horizon):
    from test_scenario import toy

    loaded = toy(tmp_path, combine="product", more_states='dead = { atoms = ["broken(a)", "broken(b)"] }\nx = { atoms = ["broken(a)"] }')
    reference, factored = ReferenceEngine(loaded.system), AspEngine(loaded.system, encoding_name="factored")
    for name in ("init", "dead", "x"):
        same_values(reference, factored, loaded.state(name), horizon)


@pytest.mark.parametrize("horizon", [3, 4])
def test_factored_encoding_grows_gently_with_k(hiking, horizon):
    same_values(ReferenceEngine(hiking.system), AspEngine(hiking.system, encoding_name="factored"), hiking.state("s0"), horizon)
