"""HIRR: the planner against BFS, Algorithm 1, the proposal, Algorithm 3, the pool."""

from fractions import Fraction

import pytest

from bfs import bfs_plan_length
from conftest import ROOT
from proactive_logic.model.des_change import DesChange
from proactive_logic.hirr.recognition import recognize
from proactive_logic.hirr.planner import Planner, PlanStatus
from proactive_logic.hirr.files import apply_observations, read_goals
from proactive_logic.scenario.pddl import PddlModel

F = Fraction
BREAKFAST = ROOT / "examples" / "breakfast"


def test_planner_lengths_equal_bfs_on_the_hiking_states(hiking, hiking_pipeline):
    sc = hiking.scenario
    for name, state in sc.states.items():
        for goal in sc.goals:
            result = hiking_pipeline.planner.shortest_plan(state, goal)
            assert result.length == bfs_plan_length(sc.pddl, sc.human_actions, state, goal), (name, goal.name)


def test_planner_lengths_equal_bfs_on_breakfast():
    pddl = PddlModel(BREAKFAST / "domain.pddl", BREAKFAST / "problem.pddl")
    goals = read_goals(BREAKFAST / "goals.txt", pddl)
    planner = Planner(pddl, tuple(pddl.actions))
    for state in (pddl.initial_atoms, apply_observations(BREAKFAST / "observations.txt", pddl)):
        for goal in goals:
            assert planner.shortest_plan(state, goal).length == bfs_plan_length(pddl, tuple(pddl.actions), state, goal)


def test_recognition_on_the_hiking_states(hiking, hiking_pipeline):
    sc, planner = hiking.scenario, hiking_pipeline.planner
    at = lambda name: recognize(planner, sc.goals, hiking.state(name))  # noqa: E731
    s0 = at("s0")
    assert s0.intention is None and set(s0.plan_lengths.values()) == {4}  # a four-way tie
    s10 = at("s1.0")
    assert s10.intention == "hiking" and s10.plan_lengths == {"hiking": 3, "promenade": 4, "watch_tv": 4, "read_book": 4}
    assert s10.next_action == "gather(water_bottle)"  # the paper's robot took the water bottle too
    assert at("s3.0").plan == ("leave_home",)


def test_fulfilled_and_unsolvable_goals_are_not_intentions(hiking, hiking_pipeline):
    sc = hiking.scenario
    rec = recognize(hiking_pipeline.planner, sc.goals, hiking.state("s4.0"))
    statuses = {p.goal: p.status for p in rec.plans}
    assert statuses == {"hiking": PlanStatus.FULFILLED, "promenade": PlanStatus.UNSOLVABLE,
                        "watch_tv": PlanStatus.UNSOLVABLE, "read_book": PlanStatus.UNSOLVABLE}
    assert rec.intention is None and rec.plan_lengths["hiking"] == 0 and rec.plan_lengths["promenade"] is None


def test_plans_are_computed_once_per_state_and_goal(hiking):
    sc = hiking.scenario
    for name, counted in (("in-process", "searches"), ("fast-downward-opt", "calls")):
        planner = Planner(sc.pddl, sc.human_actions, name)
        state = hiking.state("s2.0")
        first = recognize(planner, sc.goals, state)
        calls = getattr(planner.stats, counted)
        assert calls == len(sc.goals) and planner.stats.fallbacks == 0
        assert recognize(planner, sc.goals, state) == first and getattr(planner.stats, counted) == calls


def test_plans_are_deterministic(hiking):
    sc = hiking.scenario
    state = hiking.state("s1.0")
    plans = {recognize(Planner(sc.pddl, sc.human_actions), sc.goals, state).plan for _ in range(2)}
    assert len(plans) == 1


def test_proposals(hiking, hiking_pipeline):
    _, takeover, _ = hiking_pipeline.recognize(hiking.state("s1.0"))
    assert (takeover.robot_action, takeover.communication) == ("gather(water_bottle)", False)
    assert takeover.activity() == "gather water bottle now"
    assert "gathered(water_bottle)" in takeover.result and "brought(water_bottle)" not in takeover.result
    _, tell, _ = hiking_pipeline.recognize(hiking.state("s2.0'"))
    assert (tell.robot_action, tell.communication, tell.reaches_goal) == ("tell(leave_home)", True, True)
    assert tell.activity() == "tell the human they are ready to leave home for hiking"


@pytest.mark.parametrize(
    "mode, down, up",
    [("clamp", F(1, 2), F(3, 5)), ("set", F(1, 2), F(1, 2)), ("additive", F(1, 10), F(1)), ("multiplicative", F(3, 10), F(4, 5))],
)
def test_des_change_modes(mode, down, up):
    change = DesChange(mode, F(1, 2))
    assert change.decrease(F(3, 5)) == down and change.increase(F(3, 5)) == up


def test_hirr_opportunities_of_table4(hiking, hiking_pipeline):
    for name, action in (("s1.0", "gather(water_bottle)"), ("s2.0'", "tell(leave_home)"), ("s3.0", "tell(leave_home)")):
        _, _, opp = hiking_pipeline.recognize(hiking.state(name))
        assert (opp.kind, opp.action, opp.k, opp.degree, opp.source) == (0, action, 0, F(1, 2), "hirr")


def test_integrated_pool(hiking, hiking_pipeline):
    d = hiking_pipeline.decide(hiking.state("s1.0"), "integrated", 2)
    assert d.chosen.source == "hirr" and d.chosen.action == "gather(water_bottle)"
    assert [o.source for o in d.opportunities].count("hirr") == 1
    eqm_only = hiking_pipeline.decide(hiking.state("s1.0"), "eqm", 2)
    assert {o for o in d.opportunities if o.source == "eqm"} == set(eqm_only.opportunities)
    assert d.eq == 1 - max(o.degree for o in d.opportunities)
    hirr_only = hiking_pipeline.decide(hiking.state("s0"), "hirr", 2)
    assert hirr_only.chosen is None and hirr_only.eq == 1
