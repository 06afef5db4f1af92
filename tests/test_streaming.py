"""The streaming checker (loop/packed.py, loop/product.py, issue 34): the packed loop is the loop,
the verdicts are every other checker's, a violation stops the exploration, memory stays small."""

from __future__ import annotations

import sys
import tracemalloc
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from conftest import ROOT
from ltlf_strategies import formulas
from proactive_logic.loop import product
from proactive_logic.loop.check import check
from proactive_logic.loop.closed_loop import Policy, loop_of
from proactive_logic.loop.packed import LoopSteps, PackedSteps, explored, packs
from proactive_logic.loop.reachable import reachable
from proactive_logic.ltlf.automaton import Automaton
from proactive_logic.ltlf.rewrite import named_alike
from proactive_logic.ltlf.syntax import parse
from proactive_logic.scenario.loading import load

sys.path.insert(0, str(ROOT / "benchmarks"))
from generate_scenario import generate  # noqa: E402

EXAMPLES = ROOT / "examples"
_LOADED: dict = {}


def _scenario(name: str, tmp: Path):
    if name not in _LOADED:
        if name.startswith("generated"):
            _, n, wrap = name.split("-")
            directory = generate(tmp / name, int(n), goals=2, seed=int(n), wrap=wrap == "wrap")
        else:
            directory = EXAMPLES / name
        loaded = load(directory)
        start = loaded.state(loaded.initial)
        atoms = sorted({a for s in reachable(loop_of(loaded, Policy("none", 0)), start).states for a in s})
        _LOADED[name] = loaded, start, atoms[:: max(1, len(atoms) // 8)][:8], sorted(loaded.system.did_names())[:4]
    return _LOADED[name]


SCENARIOS = ["hiking", "medication-daily", "generated-4-once", "generated-3-wrap"]


def _nodes(steps, p: product.Product) -> set:
    return {(steps.state(p.node_state[n]), p.q_states[p.node_q[n]]) for n in range(len(p))}


def _expansions(steps) -> dict:
    out = {}
    for i in range(steps.discovered()):
        if steps.is_expanded(i):
            pairs, ends = steps.expand(i)
            out[steps.state(i)] = ({(steps.outcome(o), steps.state(j)) for o, j in pairs},
                                   {steps.outcome(o) for o in ends})
    return out


@pytest.fixture(scope="module")
def scenarios(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("homes")
    return lambda name: _scenario(name, tmp)


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(SCENARIOS), policy=st.sampled_from(["none", "eqm"]), data=st.data())
def test_the_packed_loop_is_the_loop_in_product_with_any_formula(scenarios, name, policy, data):
    loaded, start, atoms, actions = scenarios(name)
    formula = named_alike(data.draw(formulas(atoms, actions, max_leaves=5)), loaded.system.same_action)
    loop = loop_of(loaded, Policy(policy, loaded.scenario.lookahead))
    assert packs(loop)
    automaton = Automaton(formula)
    packed, plain = PackedSteps(loop, start, automaton), LoopSteps(loop, start, automaton)
    # the whole product: the same nodes, the same steps at every state
    whole_packed = product.Product(packed, automaton, stop_at_violation=False)
    whole_plain = product.Product(plain, automaton, stop_at_violation=False)
    assert _nodes(packed, whole_packed) == _nodes(plain, whole_plain)
    assert _expansions(packed) == _expansions(plain)
    # the search: the same verdict, the counts of the same loop
    found_packed, p = product.search(PackedSteps(loop, start, automaton), formula)
    found_plain, q = product.search(LoopSteps(loop, start, automaton), formula)
    assert (found_packed is None) == (found_plain is None)
    seen_packed, seen_plain = explored(p.steps, p.may_cycle()), explored(q.steps, q.may_cycle())
    if seen_packed.whole or seen_plain.whole:                # a partial one depends on the order of the steps
        assert seen_packed == seen_plain


@settings(max_examples=30, deadline=None)
@given(name=st.sampled_from(["hiking", "medication-daily", "generated-3-wrap"]),
       policy=st.sampled_from(["none", "eqm"]), data=st.data())
def test_clingo_and_storm_agree_with_the_streaming_checker(scenarios, name, policy, data):
    loaded, start, atoms, actions = scenarios(name)
    formula = data.draw(formulas(atoms, actions, max_leaves=4))
    loop = loop_of(loaded, Policy(policy, loaded.scenario.lookahead))
    streamed = check(loop, start, formula, None)            # replayed by the reference simulator when violated
    assert streamed.checker == "explicit" and streamed.chosen_because is not None
    assert check(loop, start, formula, None, "asp").holds == streamed.holds
    if pytest.importorskip("stormpy"):
        assert check(loop, start, formula, None, "storm").holds == streamed.holds


def test_a_violation_stops_the_exploration_and_a_holding_property_explores_the_whole_loop(scenarios):
    loaded, start, _, _ = scenarios("generated-4-once")
    loop = loop_of(loaded, Policy("eqm", 2))
    whole = check(loop, start, parse("G des >= 0"), None)
    assert whole.holds and whole.whole_loop and whole.cyclic is False and whole.traces and whole.length == 4
    assert whole.decision_states == len(reachable(loop, start).states)
    early = check(loop, start, parse("G !time(1)"), None)
    assert not early.holds and not early.whole_loop and early.traces is None and early.length is None
    assert early.decision_states < whole.decision_states / 2
    assert early.counterexample.ends_by == "end of the free-run"    # a maximal trace, violated at step 1
    cyclic = check(loop_of(*_loaded_policy(scenarios, "generated-3-wrap")), start_of(scenarios, "generated-3-wrap"),
                   parse("G des >= 0"), None)
    assert cyclic.holds and cyclic.whole_loop and cyclic.cyclic is True and cyclic.traces is None


def _loaded_policy(scenarios, name):
    return scenarios(name)[0], Policy("eqm", 2)


def start_of(scenarios, name):
    return scenarios(name)[1]


def test_a_product_node_costs_a_few_hundred_bytes(scenarios):
    """Memory, not time: the traced allocations of a whole check over the states it explored."""
    loaded, start, _, _ = scenarios("generated-4-once")
    loop = loop_of(loaded, Policy("eqm", 2))
    check(loop, start, parse("G des >= 0"), None)           # the views' decisions: once, outside the measure
    tracemalloc.start()
    verdict = check(loop, start, parse("G (outside(user) -> F time(4))"), None)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert verdict.whole_loop and peak / verdict.decision_states < 2_000, (peak, verdict.decision_states)


def test_eqm_decides_once_per_view_and_check_all_shares_its_loops(scenarios):
    """Item 2: the policy's choice is computed once per view of a state, for every product node and
    every property; check --all asks one loop per (policy, K, intentions observed)."""
    import argparse
    from proactive_logic.cli.check import Loops

    loaded, start, _, _ = scenarios("generated-4-once")
    loop = loop_of(loaded, Policy("eqm", 2))
    views: set = set()
    for text in ("G des >= 0", "G (outside(user) -> F time(4))"):
        steps = PackedSteps(loop, start, Automaton(parse(text)))
        product.search(steps, parse(text))
        views |= {steps.atoms_of(steps._states[i] & steps.view_mask) for i in range(steps.discovered())
                  if steps.is_expanded(i)}
        assert len(loop._turns) == len(views) < steps.expanded()      # one decision a view, shared
    args = argparse.Namespace(engine="vector", asp_encoding="explicit", conventions="default", solver_timeout=None,
                              planner="in-process", planner_timeout=60)
    loops = Loops(loaded, args)
    assert loops.of("eqm", 2, parse("G des >= 0")) is loops.of("eqm", 2, parse("G true"))
