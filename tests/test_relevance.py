"""Grounding restricted by lifted relevance (proactive_logic.hirr.relevance)
answers every query as the whole grounding does: plan, cost, status, and both
costs of a cost difference; and it grounds only what is relevant (a grid of
robots with goals about one robot grounds that robot's moves only)."""

from __future__ import annotations

import random
import tempfile
from pathlib import Path

import pddl_domains as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_planning import IPC, SETTINGS, mixed_seed, random_goal, random_state

from proactive_logic.hirr.atom_text import parse_atom
from proactive_logic.hirr.cost_difference import (
    cost_with_observations,
    cost_without_observations,
)
from proactive_logic.hirr.files import read_goals, read_observations
from proactive_logic.hirr.grounded import UngroundedAtom, ground_task
from proactive_logic.hirr.planner import IN_PROCESS, Planner
from proactive_logic.hirr.relevance import Targets
from proactive_logic.hirr.search import optimal_plan
from proactive_logic.scenario.pddl import PddlModel


def targets(goals, observations=()) -> Targets:
    return Targets(frozenset(parse_atom(l.atom) for g in goals for l in g.literals),
                   frozenset(parse_atom(o) for o in observations))


def split(goal):
    return (frozenset(l.atom for l in goal.literals if l.positive),
            frozenset(l.atom for l in goal.literals if not l.positive))


def answers(task, state, goal, observations):
    """Every answer the planning layer asks a grounding for: the plan, and both costs."""
    try:
        task.state_indices(state)
    except (UngroundedAtom, ValueError):
        return "not covered"
    pos, neg = split(goal)
    plan = optimal_plan(task, state, pos, neg, 10**6, 30.0)
    costs = tuple((a.status, a.cost) for a in (search(task, state, pos, neg, observations, 10**6, 30.0)
                                              for search in (cost_with_observations, cost_without_observations)))
    return plan.status, plan.cost, plan.plan, costs


@settings(max_examples=40, **SETTINGS)
@given(seed=st.integers(0, 2**32 - 1), costs=st.sampled_from(["none", "unit", "mixed"]), conditional=st.booleans())
def test_restricted_grounding_answers_as_the_whole_on_random_domains(seed, costs, conditional):
    seed = mixed_seed(seed, costs, conditional, "relevance")
    rd = pd.generate(seed, costs=costs, conditional=conditional)
    rng = random.Random(seed)
    with tempfile.TemporaryDirectory() as tmp:
        domain, problem = rd.write(Path(tmp))
        for _ in range(2):
            state = random_state(rng, rd)
            goal, walk = random_goal(rng, rd, state)
            observations = [walk[i] for i in sorted(rng.sample(range(len(walk)), min(2, len(walk))))] if walk else []
            extra = sorted(state)
            whole = ground_task(domain, problem, None, extra)
            part = ground_task(domain, problem, None, extra, targets([goal], observations))
            assert len(part.actions) <= len(whole.actions)
            assert answers(part, state, goal, observations) == answers(whole, state, goal, observations), \
                (rd.domain, rd.problem, sorted(state), goal.name, observations)


@pytest.mark.parametrize("name", ["logistics", "blocks", "keygrid"])
def test_restricted_grounding_answers_as_the_whole_on_ipc_style_instances(name):
    d = IPC / name
    pddl = PddlModel(d / "domain.pddl", d / "problem.pddl")
    goals = read_goals(d / "goals.txt", pddl)
    observations = [o[1] for o in read_observations(d / "observations.txt", pddl)]
    whole = ground_task(pddl.domain_file, pddl.problem_file)
    part = ground_task(pddl.domain_file, pddl.problem_file, None, (), targets(goals, observations))
    for goal in goals:
        assert answers(part, pddl.initial_atoms, goal, observations) == answers(whole, pddl.initial_atoms, goal, observations)


ROBOTS = """(define (domain robots) (:requirements :strips :typing :negative-preconditions)
 (:types robot cell)
 (:predicates (at ?r - robot ?c - cell) (adj ?a - cell ?b - cell) (wall ?c - cell) (visited ?r - robot ?c - cell))
 (:action move :parameters (?r - robot ?a - cell ?b - cell)
  :precondition (and (at ?r ?a) (adj ?a ?b) (not (wall ?b)))
  :effect (and (not (at ?r ?a)) (at ?r ?b) (visited ?r ?b))))"""


def robots_problem(n: int, k: int) -> str:
    cells = [f"c{i}_{j}" for i in range(n) for j in range(n)]
    adj = [f"(adj c{i}_{j} c{x}_{y})" for i in range(n) for j in range(n)
           for x, y in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)) if 0 <= x < n and 0 <= y < n]
    robots = [f"r{i}" for i in range(k)]
    at = [f"(at r{i} c{i % n}_0)" for i in range(k)]
    return (f"(define (problem p) (:domain robots) (:objects {' '.join(robots)} - robot {' '.join(cells)} - cell)\n"
            f" (:init {' '.join(adj + at)} (wall c1_1))\n (:goal (at r0 c0_0)))")


def test_goals_about_one_robot_ground_its_moves_only(tmp_path):
    (tmp_path / "domain.pddl").write_text(ROBOTS)
    (tmp_path / "problem.pddl").write_text(robots_problem(4, 5))
    (tmp_path / "goals.txt").write_text("(at r0 c3_3)\n(visited r0 c2_0)\n")
    pddl = PddlModel(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    goals = read_goals(tmp_path / "goals.txt", pddl)
    whole = ground_task(pddl.domain_file, pddl.problem_file)
    part = ground_task(pddl.domain_file, pddl.problem_file, None, (), targets(goals))
    assert {parse_atom(a.name)[1][0] for a in whole.actions} == {f"r{i}" for i in range(5)}
    assert {parse_atom(a.name)[1][0] for a in part.actions} == {"r0"}
    assert len(part.actions) * 5 == len(whole.actions)
    moved = (pddl.initial_atoms - {"at(r3,c3_0)"}) | {"at(r3,c2_2)"}  # another robot moved: nothing to ground again
    for goal in goals:
        assert answers(part, pddl.initial_atoms, goal, ()) == answers(whole, pddl.initial_atoms, goal, ())
        assert answers(part, moved, goal, ()) == answers(whole, pddl.initial_atoms, goal, ())
    planner = Planner(pddl, tuple(pddl.actions), IN_PROCESS, goals=goals)
    for goal in goals:
        assert planner.shortest_plan(moved, goal).cost == answers(whole, pddl.initial_atoms, goal, ())[1]
    # a goal about another robot, never announced: the planner grounds again for it, and answers it
    (other,) = read_goals(_write(tmp_path / "other.txt", "(at r1 c2_0)\n"), pddl)
    assert planner.shortest_plan(pddl.initial_atoms, other).cost == answers(whole, pddl.initial_atoms, other, ())[1] == 1


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


SWITCHES = """(define (domain switches) (:requirements :strips :typing :negative-preconditions :conditional-effects)
 (:types s)
 (:predicates (on ?x - s) (lit ?x - s) (blocked ?x - s) (done))
 (:action press :parameters (?x - s) :precondition (not (blocked ?x))
  :effect (and (when (on ?x) (lit ?x)) (when (lit ?x) (done))))
 (:action turn :parameters (?x - s) :precondition (and) :effect (on ?x))
 (:action clear :parameters (?x - s) :precondition (and) :effect (not (blocked ?x))))"""


@pytest.mark.parametrize("goal, cost", [("(lit a)", 3), ("(done)", 4)])
def test_what_an_effect_condition_or_a_negative_precondition_reads_is_relevant(tmp_path, goal, cost):
    """(lit a) needs press(a) with (on a): turn(a) is relevant only through an effect
    condition, and clear(a) only through press's negative precondition."""
    (tmp_path / "domain.pddl").write_text(SWITCHES)
    (tmp_path / "problem.pddl").write_text("(define (problem p) (:domain switches) (:objects a b - s)"
                                           " (:init (blocked a) (blocked b)) (:goal (done)))")
    pddl = PddlModel(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    (g,) = read_goals(_write(tmp_path / "goals.txt", goal + "\n"), pddl)
    part = ground_task(pddl.domain_file, pddl.problem_file, None, (), targets([g]))
    assert answers(part, pddl.initial_atoms, g, ())[1] == cost
    assert not any(a.name.endswith("(b)") for a in part.actions) or goal == "(done)"
