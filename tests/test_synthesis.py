"""``proactive synthesize`` (issue 18, item 3): the region of Des values for which a
property holds on every trace, checked point by point against ``proactive check``
with ``--set``; witnesses re-checked; infeasible ranges reported as such."""

from __future__ import annotations

import functools
import json
from fractions import Fraction

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import ROOT
from proactive_logic.cli import main
from proactive_logic.loop.check import check
from proactive_logic.loop.closed_loop import Policy, loop_of
from proactive_logic.synthesis.synthesizer import Synthesizer
from proactive_logic.ltlf.syntax import parse
from proactive_logic.pipeline.decision import Pipeline
from proactive_logic.scenario.loading import Loaded, load
from proactive_logic.scenario.system import ScenarioSystem
from proactive_logic.scenario.values import parameter, with_values

EXAMPLES = ROOT / "examples"
DISHES_FIRST = "G (dishes_dirty & intends(hiking) -> did(clean))"
EPSILON = Fraction(1, 10**6)


@functools.cache
def _base(name: str):
    loaded = load(EXAMPLES / name)
    return loaded, Pipeline(loaded.scenario, loaded.system).planners     # HIRR's plans do not depend on Des


def _verdict(name: str, formula: str, policy: str, values: dict, checker: str = "explicit") -> bool:
    """The property's verdict with the values set, by ``check`` itself (the explicit checker)."""
    loaded, planners = _base(name)
    scenario = with_values(loaded.scenario, values)
    system = ScenarioSystem(scenario)
    changed = Loaded(scenario.file, system, scenario.lookahead, scenario)
    loop = loop_of(changed, Policy(policy, scenario.lookahead), None, Pipeline(scenario, system, planners=planners))
    return check(loop, changed.state(scenario.initial), parse(formula), None, checker).holds


def _synthesis(name: str, formula: str, policy: str, names: list[str], ranges=None):
    loaded = load(EXAMPLES / name)
    ps = [parameter(loaded.scenario, n, "--vary") for n in names]
    ranges = ranges or [(Fraction(0), Fraction(1))] * len(ps)
    synthesizer = Synthesizer(loaded, parse(formula), policy, ps, ranges, loaded.lookahead, None,
                              loaded.state(loaded.scenario.initial), "asp")
    return synthesizer, synthesizer.run()


def _in_region(synthesizer, result, point: tuple) -> bool:
    at = {p.key: v for p, v in zip(synthesizer.parameters, point)}
    return any(all(a.holds_at(at) for a in c.atoms) for c in result.holding)


def _in_boxes(result, point: tuple) -> bool:
    def inside(b, v):
        return (b.low < v or (b.low == v and b.low_included)) and (v < b.high or (v == b.high and b.high_included))
    return any(all(inside(b, v) for b, v in zip(box.bounds, point)) for box in result.boxes)


def test_the_dirty_dishes_threshold_is_one_half():
    # the paper's discussion: with dirty dishes undesirable enough the robot cleans first -- exactly
    # when Des(dirty dishes) <= 1/2 (then Opp_0(clean) = 1 - Des >= 1/2 = HIRR's degree, and wins the tie)
    synthesizer, result = _synthesis("hiking", DISHES_FIRST, "integrated", ["dirty_dishes"])
    assert result.status == "feasible"
    [box] = result.boxes
    [b] = box.bounds
    assert (b.low, b.low_included, b.high, b.high_included) == (0, True, Fraction(1, 2), True)
    for v in (Fraction(0), Fraction(1, 4), Fraction(1, 2), Fraction(1, 2) + EPSILON, Fraction(3, 5), Fraction(1)):
        assert _verdict("hiking", DISHES_FIRST, "integrated", {"dirty_dishes": v}) == (v <= Fraction(1, 2)), v
        assert _in_region(synthesizer, result, (v,)) == (v <= Fraction(1, 2))


def test_a_slanted_region_is_given_as_cells_that_match_check_everywhere():
    # dirty_dishes and e: Opp_0(clean) = 1 - dirty_dishes against HIRR's e compares two varied values
    synthesizer, result = _synthesis("hiking", DISHES_FIRST, "integrated", ["dirty_dishes", "e"])
    assert result.status == "feasible" and result.boxes is None and "slanted" in result.region_note
    grid = [Fraction(i, 6) for i in range(7)]
    for d in grid:
        for e in grid:
            expected = _verdict("hiking", DISHES_FIRST, "integrated", {"dirty_dishes": d, "e": e})
            assert _in_region(synthesizer, result, (d, e)) == expected, (d, e)


def test_a_region_of_boxes_in_two_values_matches_check():
    synthesizer, result = _synthesis("hiking", DISHES_FIRST, "integrated", ["dirty_dishes", "half_dirty_dishes"])
    assert result.status == "feasible" and result.boxes is not None
    grid = [Fraction(i, 4) for i in range(5)] + [Fraction(1, 2) + EPSILON]
    for d in grid:
        for h in grid:
            expected = _verdict("hiking", DISHES_FIRST, "integrated", {"dirty_dishes": d, "half_dirty_dishes": h})
            assert _in_boxes(result, (d, h)) == expected == _in_region(synthesizer, result, (d, h)), (d, h)


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.fractions(0, 1, max_denominator=20), st.fractions(0, 1, max_denominator=20))
def test_every_end_of_every_box_is_exact(a, b):
    low, high = min(a, b), max(a, b)
    synthesizer, result = _synthesis("hiking", DISHES_FIRST, "integrated", ["dirty_dishes"], [(low, high)])
    holds_somewhere = low <= Fraction(1, 2)
    assert result.status == ("feasible" if holds_somewhere else "infeasible")
    for box in result.boxes or []:
        [bound] = box.bounds
        for end, included, step in ((bound.low, bound.low_included, -1), (bound.high, bound.high_included, 1)):
            assert _verdict("hiking", DISHES_FIRST, "integrated", {"dirty_dishes": end}) == included
            beyond = end + step * EPSILON
            if low <= beyond <= high:
                assert not _verdict("hiking", DISHES_FIRST, "integrated", {"dirty_dishes": beyond})


def test_early_policy_with_a_formula_on_des(capsys):
    # early integration, and a formula that reads Des itself: its comparisons are part of each cell
    formula = "G (des < 1/2 -> did(warn) | did(clean) | did(gather))"
    synthesizer, result = _synthesis("hiking", formula, "early", ["outdoors_in_rain", "dirty_dishes"])
    assert result.status in ("feasible", "infeasible")
    for r in (Fraction(0), Fraction(2, 5), Fraction(1, 2), Fraction(3, 4)):
        for d in (Fraction(1, 5), Fraction(1, 2), Fraction(3, 5), Fraction(1)):
            values = {"outdoors_in_rain": r, "dirty_dishes": d}
            assert _in_region(synthesizer, result, (r, d)) == _verdict("hiking", formula, "early", values), values


def test_json_contract_and_the_witness_rechecked(capsys):
    code = main(["synthesize", "hiking", "--policy", "integrated", "--property", DISHES_FIRST,
                 "--vary", "dirty_dishes", "--range", "dirty_dishes=0.2..0.9", "--json"])
    assert code == 0
    found = json.loads(capsys.readouterr().out)
    assert found["status"] == "feasible" and found["complete"] is True
    assert found["parameters"] == [{"name": "dirty_dishes", "low": "1/5", "high": "9/10", "value": "3/5"}]
    assert found["region"]["boxes"] == [{"dirty_dishes": {"low": "1/5", "low_included": True, "high": "1/2",
                                                          "high_included": True}}]
    assert found["witness"] == {"dirty_dishes": "7/20"}
    check = found["witness_check"]
    assert check["holds"] is True and check["checker"] == "asp" and "--set dirty_dishes=7/20" in check["command"]
    # the command printed is proactive check's own, and says so
    argv = __import__("shlex").split(check["command"])[1:]
    assert main(argv) == 0


def test_an_infeasible_range_is_reported_as_such(capsys):
    code = main(["synthesize", "hiking", "--policy", "integrated", "--property", DISHES_FIRST,
                 "--vary", "dirty_dishes", "--range", "dirty_dishes=0.6..1", "--json"])
    assert code == 1
    found = json.loads(capsys.readouterr().out)
    assert found["status"] == "infeasible" and found["witness"] is None and found["region"]["boxes"] is None
    assert found["violating_cells"] >= 1 and found["holding_cells"] == 0
    for point in found["counterexample_points"]:
        assert not _verdict("hiking", DISHES_FIRST, "integrated", {k: Fraction(v) for k, v in point.items()})


def test_an_answer_cut_short_is_exit_4_with_one_line_and_marked_incomplete(capsys):
    # issue 27, item 8: it was exit 4 with nothing on standard error
    code = main(["synthesize", "hiking", "--policy", "integrated", "--property", DISHES_FIRST,
                 "--vary", "dirty_dishes", "--max-checks", "1", "--json"])
    out, err = capsys.readouterr()
    assert code == 4
    assert err.count("\n") == 1 and err.startswith("proactive: incomplete: stopped after 1 closed-loop check"), err
    found = json.loads(out)
    assert found["status"] == "incomplete" and found["complete"] is False and found["checks"] == 1


def test_set_on_check_is_the_changed_scenario(capsys):
    # --set dirty_dishes=0.3 is variant (b) of the paper's discussion, hiking-dirty-dishes
    args = ["--policy", "integrated", "--property", DISHES_FIRST, "--json"]
    assert main(["check", str(EXAMPLES / "hiking"), *args, "--set", "dirty_dishes=0.3"]) == 0
    set_on_hiking = json.loads(capsys.readouterr().out)
    assert main(["check", str(EXAMPLES / "hiking-dirty-dishes"), *args]) == 0
    variant = json.loads(capsys.readouterr().out)
    assert set_on_hiking["verdict"] == variant["verdict"] == "holds"
    assert main(["check", str(EXAMPLES / "hiking"), *args]) == 1


@pytest.mark.parametrize("argv, says", [
    (["--vary", "dishes"], "unknown parameter 'dishes'"),
    (["--vary", "dirty_dishes", "--range", "dirty_dishes=0..2"], "2 is outside [0, 1]"),
    (["--vary", "dirty_dishes", "--range", "false_alarm=0..1"], "false_alarm is not varied"),
    (["--vary", "dirty_dishes", "--range", "dirty_dishes=0.7..0.2"], "is empty"),
    (["--vary", "dirty_dishes,dirty_dishes"], "named twice"),
    (["--vary", "K"], "unknown parameter 'K'"),
])
def test_bad_arguments_are_one_line(capsys, argv, says):
    code = main(["synthesize", "hiking", "--policy", "integrated", "--property", DISHES_FIRST, *argv])
    err = capsys.readouterr().err
    assert code == 2 and says in err and len(err.strip().splitlines()) == 1, err


def test_bad_set_is_one_line(capsys):
    assert main(["run", "hiking", "--set", "dirty_dishes=3/2"]) == 2
    err = capsys.readouterr().err
    assert "--set" in err and "outside [0, 1]" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("name, formula, policy, names", [
    ("medication", "G ((time(1) & meal & !pills_taken & !out(user)) -> did(remind))", "eqm",
     ["lunch_without_pills", "dinner_without_pills"]),
    ("errand", "G !wet", "early", ["soaked", "lawn_dry"]),
    ("errand", "F intends(shopping) -> F did(tell(go_to(shop)))", "integrated", ["soaked", "e"]),
    ("two-hikers", "G !did(warn(ben))", "integrated", ["ben_false_alarm", "ann_in_the_storm"]),
    ("breakfast-together", "G (time(3) -> !stove_on)", "early", ["stove_forgotten", "nothing_to_drink"]),
    ("hiking", "G (des >= 1/10 | did(warn))", "eqm", ["outdoors_in_rain", "false_alarm"]),
])
def test_the_region_matches_check_on_every_example(name, formula, policy, names):
    # fused Des (two-hikers), a collective intention (breakfast-together), early integration, des in the formula
    synthesizer, result = _synthesis(name, formula, policy, names)
    assert result.status in ("feasible", "infeasible")
    grid = [Fraction(i, 4) for i in range(5)] + [Fraction(1, 5)]
    for point in [(a, b) for a in grid for b in grid]:
        expected = _verdict(name, formula, policy, dict(zip(names, point)))
        assert _in_region(synthesizer, result, point) == expected, point
        if result.boxes is not None:
            assert _in_boxes(result, point) == expected, point


def test_a_product_of_two_varied_values_is_refused_in_one_line(tmp_path, capsys):
    (tmp_path / "scenario.toml").write_text(
        'format = "proactive-logic/scenario@1"\n'
        f'extends = "{(EXAMPLES / "hiking" / "scenario.toml").as_posix()}"\n'
        'name = "hiking-product"\n\n[desirability]\ncombine = "product"\n\n'
        '[[desirability.rule]]\nname = "dishes_again"\nif = ["dishes_dirty"]\ndes = "0.9"\n')
    code = main(["synthesize", str(tmp_path), "--policy", "eqm", "--property", "G des > 0",
                 "--vary", "dirty_dishes,dishes_again"])
    err = capsys.readouterr().err
    assert code == 5 and "not linear" in err and len(err.strip().splitlines()) == 1, err


def test_set_on_explain_and_run(capsys):
    assert main(["explain", "hiking", "--state", "s1.0", "--set", "dirty_dishes=1/2", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["chosen"]["action"] == "clean"       # the threshold, included
    assert main(["explain", "hiking", "--state", "s1.0", "--set", "dirty_dishes=51/100", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["chosen"]["action"] == "gather(water_bottle)"
    assert main(["run", "hiking", "--mode", "eqm", "--set", "K=1", "--json"]) == 0
    assert {s["label"]: s for s in json.loads(capsys.readouterr().out)["steps"]}
    assert main(["run", "hiking", "--mode", "eqm", "--set", "K=1", "-K", "2"]) == 2
    assert "K is set twice" in capsys.readouterr().err


@pytest.mark.parametrize("argv, says", [
    (["sweep", "hiking", "--grid", "K=0..99999999999"], "must be at most 10000"),
    (["sweep", "hiking", "--grid", "K=5000..10001"], "must be at most 10000"),
    (["check", "hiking", "--policy", "eqm", "--property", "G true", "--set", "K=99999999999999999999"],
     "must be at most 10000"),
    (["check", "hiking", "--policy", "eqm", "--property", "G true", "--set", "dirty_dishes=0.3",
      "--set", "dirty_dishes=0.9"], "dirty_dishes is set twice"),
    (["synthesize", "hiking", "--policy", "eqm", "--property", "G true", "--vary", "dirty_dishes",
      "--range", "dirty_dishes=1/2..1/4"], "the range 1/2..1/4 is empty"),
    (["sweep", "hiking", "--grid", "dirty_dishes=0..1/2:2", "--scheduler", "tcp://no-port"], "tcp://host:8786"),
])
def test_values_past_their_limits_are_one_line(capsys, argv, says):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert says in err and len(err.strip().splitlines()) == 1, err
