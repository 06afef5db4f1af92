"""``proactive explain`` (issue 18, item 1): each degree's derivation, recomputed
exactly and compared with the engines', its witnesses and the JSON contract."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest
from hypothesis import given, settings, strategies as st
from budget import examples

from conftest import ROOT
from proactive_logic.cli import main
from proactive_logic.engines.reference import ReferenceEngine
from proactive_logic.model.conventions import NAMED
from proactive_logic.pipeline.decision import Decision, Pipeline
from proactive_logic.model.opportunity import Opportunity, best_first
from proactive_logic.pipeline.explain import Deriver, decided_by, differences, explain
from proactive_logic.scenario.loading import load
from strategies import explicit_systems

EXAMPLES = ROOT / "examples"


@pytest.mark.parametrize("name", ["hiking", "hiking-dirty-dishes", "errand", "two-hikers", "breakfast-together", "cooking",
                                  "medication"])
def test_every_choice_at_every_named_state_and_mode_is_derived(name):
    loaded = load(EXAMPLES / name)
    pipeline = Pipeline(loaded.scenario, loaded.system)
    K = loaded.scenario.lookahead
    for state_name in loaded.scenario.states:
        for mode in ("hirr", "eqm", "integrated", "early"):
            decision = pipeline.decide(loaded.state(state_name), mode, K)
            e = explain(loaded.system, decision, change=loaded.scenario.des_change)   # raises on any difference
            if decision.chosen is None:
                assert e.chosen is None
                continue
            o, term = e.chosen
            assert o == decision.chosen and term.value == o.degree
            if e.runner_up is not None:
                assert (e.runner_up[0].action, e.runner_up[0].human) != (o.action, o.human)
                assert e.runner_up[1].value == e.runner_up[0].degree <= o.degree
            ranked = best_first(decision.opportunities)
            if len(ranked) > 1:     # the decisive comparison: the best of all the others, of any action
                assert e.beaten[0] == ranked[1] and e.beaten[1].value == ranked[1].degree
                assert o.sort_key() < e.beaten[0].sort_key() and e.decided_by


def test_the_witnesses_of_the_warning_at_s20(capsys):
    assert main(["explain", str(EXAMPLES / "hiking"), "--state", "s2.0", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert set(document) == {"source", "state", "mode", "lookahead", "eq", "chosen", "beaten", "decided_by", "runner_up"}
    chosen = document["chosen"]
    assert (chosen["type"], chosen["action"], chosen["k"], chosen["degree"]) == (5, "warn", 2, "1")
    undesirable, benefit = chosen["derivation"]["children"]
    assert (undesirable["witness"], undesirable["value"], undesirable["des_rules"]) == ("s4.0", "1", ["outdoors_in_hail"])
    assert benefit["term"].startswith("Bnf(warn, s2.0, 2)") and benefit["value"] == "1"
    runner = document["runner_up"]
    assert (runner["source"], runner["action"], runner["degree"]) == ("hirr", "gather(water_bottle)", "0.5")
    plan, lowered, raised = runner["derivation"]["children"]
    assert plan["value"] is None and "hiking" in plan["term"]
    assert (lowered["value"], raised["value"]) == ("0.5", "1")


def test_the_early_mode_says_where_des_i_changes(capsys):
    assert main(["explain", str(EXAMPLES / "errand"), "--state", "with-bag", "--mode", "early", "--json"]) == 0
    chosen = json.loads(capsys.readouterr().out)["chosen"]
    assert chosen["action"] == "tell(go_to(shop))" and chosen["source"] == "hirr"
    now = chosen["derivation"]["children"][0]
    assert now["value"] == "1/2" or now["value"] == "0.5"
    assert now["des_rules"][0].startswith("Des_I: decrease")


def test_an_explicit_system_has_eqm_only(tmp_path, capsys):
    target = tmp_path / "hiking.json"
    assert main(["export", str(EXAMPLES / "hiking"), "--slice", "-o", str(target)]) == 0
    assert main(["explain", str(target), "--state", "s2.0"]) == 0
    assert "Opp_5(warn, s2.0, 2)" in capsys.readouterr().out
    assert main(["explain", str(target), "--state", "s2.0", "--mode", "hirr"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--mode" in err


@settings(max_examples=examples(60), deadline=None)
@given(system=explicit_systems(max_states=5, max_actions=3, max_horizon=3), conventions=st.sampled_from(sorted(NAMED)))
def test_every_degree_of_random_systems_is_derived_exactly(system, conventions):
    conv = NAMED[conventions]
    engine = ReferenceEngine(system, conv)
    deriver = Deriver(system, conv)
    for state in system.states:
        for o in engine.pool(state, system.lookahead):
            assert deriver.opportunity(o).value == o.degree        # the deriver also raises on a difference
        evaluation = engine.evaluate(state, system.lookahead)
        decision = Decision("eqm", state, evaluation.eq, evaluation.opportunities, evaluation.chosen, None, None,
                            evaluation, system.lookahead)
        explain(system, decision, conv)


def test_a_tie_says_what_broke_it():
    """The same action now (Opp_5) and in one step (Opp_3), both 1: the lower type wins."""
    later, now = Opportunity(3, "turn_off", "s", 1, Fraction(1), Fraction(1)), Opportunity(5, "turn_off", "s", 0, Fraction(1), Fraction(1))
    assert best_first([now, later])[0] == later
    assert decided_by(later, now) == "a tie in degree (1), broken by the lower type (Opp_3 before Opp_5)"
    assert decided_by(Opportunity(0, "a", "s", 0, Fraction(1, 2), Fraction(1)), now).startswith("a higher degree")


def test_an_unnamed_state_is_shown_by_its_differences(hiking):
    system = hiking.system
    root = hiking.state("s2.0")
    after = next(iter(system.results("warn", root)))
    assert differences(system, root, after) == "s{+warned(user)}"
    assert differences(system, root, root) == "s{}"
