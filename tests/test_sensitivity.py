"""``proactive explain --sensitivity`` (issue 18, item 2): exact intervals, each end
checked by re-running the pipeline just inside and just outside it."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest

from conftest import ROOT
from proactive_logic.cli import main
from proactive_logic.pipeline.decision import Pipeline
from proactive_logic.pipeline.sensitivity import Variants, sensitivity, signature
from proactive_logic.scenario.loading import load

EXAMPLES = ROOT / "examples"
EPSILON = Fraction(1, 10**9)


def _intervals(name, state, mode):
    loaded = load(EXAMPLES / name)
    pipeline = Pipeline(loaded.scenario, loaded.system)
    K = loaded.scenario.lookahead
    decision = pipeline.decide(loaded.state(state), mode, K)
    return pipeline, decision, {i.parameter: i for i in sensitivity(pipeline, decision, mode, K)}, K


def test_the_papers_dirty_dishes_discussion_answered_exactly():
    # "If the desirability function modeled a stronger undesirability of dirty dishes ... this opportunity
    # would have been chosen": at s1.0 the robot cleans once Des(dirty dishes) <= 1/2
    _, decision, found, _ = _intervals("hiking", "s1.0", "integrated")
    dishes = found["desirability.rule.dirty_dishes.des"]
    assert decision.chosen.action == "gather(water_bottle)"
    assert (dishes.low, dishes.low_included, dishes.high, dishes.high_included) == (Fraction(1, 2), False, 1, True)
    assert dishes.below.action == "clean" and dishes.above is None
    _, decision, found, _ = _intervals("hiking-dirty-dishes", "s1.0", "integrated")
    dishes = found["desirability.rule.dirty_dishes.des"]
    assert decision.chosen.action == "clean"
    assert (dishes.low, dishes.low_included, dishes.high, dishes.high_included) == (0, True, Fraction(1, 2), True)
    assert dishes.above.action == "gather(water_bottle)"


CASES = [("hiking", "s1.0", "integrated"), ("hiking", "s2.0", "eqm"), ("hiking", "s1.0", "early"),
         ("hiking-sun-clouds", "s1.0", "integrated"), ("errand", "with-bag", "integrated"),
         ("two-hikers", "storm-coming", "integrated"), ("breakfast-together", "eggs-on", "early"),
         ("medication", "lunch", "eqm")]


@pytest.mark.parametrize("name, state, mode", CASES)
def test_every_end_is_checked_just_inside_and_just_outside(name, state, mode):
    pipeline, decision, found, K = _intervals(name, state, mode)
    fresh = Variants(pipeline, decision.state, mode, K)        # the pipeline again, nothing shared with the walk
    current = signature(decision)
    for parameter, i in found.items():
        whole = parameter == "lookahead"
        top = i.high if i.high is not None else i.value + 3
        inside = {i.value, i.low if i.low_included else None, top if i.high_included else None}
        if not whole:
            inside |= {(i.low + i.value) / 2, (i.value + top) / 2}
        for v in inside - {None}:
            assert signature(fresh.decide(parameter, v)) == current, (parameter, v)
        for end, included, beyond, step in ((i.low, i.low_included, i.below, -1), (i.high, i.high_included, i.above, 1)):
            if beyond is None:          # the end of the domain (or, for K, every larger K)
                assert end in (0, 1) or (whole and (end == 0 or end is None)), (parameter, end)
                continue
            outside = end + step if whole else (end if not included else end + step * EPSILON)
            d = fresh.decide(parameter, outside)
            assert signature(d) != current, (parameter, outside)
            assert (d.chosen if d.chosen is not None else "none") == beyond


def test_sensitivity_json(capsys):
    assert main(["explain", str(EXAMPLES / "hiking"), "--state", "s1.0", "--sensitivity", "--json"]) == 0
    found = {i["parameter"]: i for i in json.loads(capsys.readouterr().out)["sensitivity"]}
    assert found["desirability.rule.dirty_dishes.des"] == {
        "parameter": "desirability.rule.dirty_dishes.des", "value": "3/5", "low": "1/2", "low_included": False,
        "high": "1", "high_included": True, "below": {"source": "eqm", "type": 0, "action": "clean", "k": 0,
                                                        "degree": "0.5"}, "above": None, "note": None}
    assert found["lookahead"]["low"] == 0 and found["lookahead"]["high"] == 2 and found["lookahead"]["above"]["action"] == "warn"


def test_sensitivity_needs_a_scenario(tmp_path, capsys):
    target = tmp_path / "h.json"
    assert main(["export", str(EXAMPLES / "hiking"), "--slice", "-o", str(target)]) == 0
    capsys.readouterr()
    assert main(["explain", str(target), "--state", "s2.0", "--sensitivity"]) == 2
    assert capsys.readouterr().err.count("\n") == 1
