"""Semantics of scenario files: free-run rules, Des rules, schemes, the export slice."""

from fractions import Fraction

import pytest

from conftest import HIKING
from proactive_logic.engines.reference import ReferenceEngine
from proactive_logic.io.explicit_json import dumps_explicit_system, parse_explicit_system
from proactive_logic.scenario.loading import load
from proactive_logic.model.slice import explicit_slice

DOMAIN = """(define (domain toy)
  (:requirements :strips :typing :negative-preconditions)
  (:types lamp)
  (:predicates (on ?l - lamp) (broken ?l - lamp) (dark))
  (:action switch_on :parameters (?l - lamp) :precondition (not (on ?l)) :effect (on ?l))
  (:action nothing :parameters () :precondition (dark) :effect (dark)))"""
PROBLEM = """(define (problem toy1) (:domain toy) (:objects a b - lamp) (:init (on a)) (:goal (on b)))"""
SCENARIO = """
format = "proactive-logic/scenario@1"
domain = "domain.pddl"
problem = "problem.pddl"
horizon = 2
[agents]
human = ["switch_on"]
robot = ["switch_on"]
{clock}
[[free_run]]
name = "lamps_break"
if = ["on(?l)"]
then = [["!on(?l)", "broken(?l)"], []]
[desirability]
combine = "{combine}"
default = "1"
[[desirability.rule]]
if = ["broken(?l)"]
des = "1/2"
[[desirability.rule]]
if = ["!on(a)"]
des = "1/3"
{table}
[schemes.switch]
action = "switch_on"
[goals]
light = ["on(a)", "on(b)"]
[states]
init = {{ init = true }}
{more_states}
[[runs]]
label = "r"
states = ["init"]
"""


def toy(tmp_path, combine="min", clock="", table="", more_states=""):
    (tmp_path / "domain.pddl").write_text(DOMAIN)
    (tmp_path / "problem.pddl").write_text(PROBLEM)
    (tmp_path / "scenario.toml").write_text(
        SCENARIO.format(combine=combine, clock=clock, table=table, more_states=more_states)
    )
    return load(tmp_path)


def test_rules_with_variables_fire_once_per_binding(tmp_path):
    loaded = toy(tmp_path)
    sys_ = loaded.system
    s = loaded.state("init")
    both = sys_.results("switch(b)", s)
    (state,) = both
    assert state == {"on(a)", "on(b)"}
    # two lamps on, each may break or not: four successors
    assert len(sys_.successors(state)) == 4
    assert sys_.results("switch(a)", s) is None  # precondition (not (on a)) fails


def test_without_a_clock_a_state_where_no_rule_fires_is_a_dead_end(tmp_path):
    loaded = toy(tmp_path, more_states='dead = { atoms = ["broken(a)", "broken(b)"] }')
    assert loaded.system.successors(loaded.state("dead")) == frozenset()


def test_clock_ends_the_free_run(tmp_path):
    loaded = toy(tmp_path, clock='[clock]\natom = "t"\nend = 1')
    sys_ = loaded.system
    s = loaded.state("init")
    assert "t(0)" in s
    succ = sys_.successors(s)
    assert succ and all("t(1)" in x for x in succ)
    assert all(sys_.successors(x) == frozenset() for x in succ)


@pytest.mark.parametrize("combine, expected", [("min", Fraction(1, 3)), ("product", Fraction(1, 6)), ("first", Fraction(1, 2))])
def test_des_combinations(tmp_path, combine, expected):
    loaded = toy(tmp_path, combine=combine, more_states='x = { atoms = ["broken(a)"] }')
    assert loaded.system.des(loaded.state("x")) == expected
    assert loaded.system.des(loaded.state("init")) == 1  # no rule holds: the default


def test_des_table_overrides_rules(tmp_path):
    loaded = toy(tmp_path, table='[desirability.table]\nx = "0.9"', more_states='x = { atoms = ["broken(a)"] }')
    assert loaded.system.des(loaded.state("x")) == Fraction(9, 10)


def test_robot_changed_states_evolve_by_the_same_rules(hiking):
    sys_, st = hiking.system, hiking.state
    (warned,) = sys_.results("warn", st("s2.0"))
    engine = ReferenceEngine(sys_)
    later = engine.future(warned, 2)
    assert later and all("outside(user)" not in s and "warned(user)" in s for s in later)
    assert {sys_.des(s) for s in later} == {1}


def test_clean_is_nondeterministic(hiking):
    results = hiking.system.results("clean", hiking.state("s1.0"))
    assert len(results) == 2
    assert {hiking.system.des(r) for r in results} == {Fraction(1), Fraction(4, 5)}


@pytest.mark.parametrize("horizon", [0, 1, 2, 3])
def test_export_slice_gives_the_same_opportunities(hiking, horizon):
    sys_ = hiking.system
    names = {sys_.state_named(n): n for n in hiking.scenario.states}
    sliced = parse_explicit_system(dumps_explicit_system(explicit_slice(sys_, list(names), horizon, names)))
    lazy, flat = ReferenceEngine(sys_), ReferenceEngine(sliced)
    for atoms, name in names.items():
        a = {(o.kind, o.action, o.k): o.degree for o in lazy.pool(atoms, horizon)}
        b = {(o.kind, o.action, o.k): o.degree for o in flat.pool(name, horizon)}
        assert a == b, name
        assert sliced.atoms(name) == atoms


def test_builtin_scenario_is_the_example():
    from proactive_logic.scenario.loading import builtin_scenario

    assert (builtin_scenario() / "scenario.toml").read_text() == (HIKING / "scenario.toml").read_text()


def test_planner_lengths_equal_bfs_on_the_toy_scenario(tmp_path):
    from bfs import bfs_plan_length
    from proactive_logic.hirr.planner import Planner

    loaded = toy(tmp_path, more_states='dark = { atoms = [] }')
    sc = loaded.scenario
    planner = Planner(sc.pddl, sc.human_actions)
    for name in ("init", "dark"):
        state = loaded.state(name)
        for goal in sc.goals:
            assert planner.shortest_plan(state, goal).length == bfs_plan_length(sc.pddl, sc.human_actions, state, goal)
