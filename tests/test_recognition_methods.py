"""Issue 29: what Fast Downward reads, answers within a deadline (exact or
proved bounds), the landmark and relaxed-plan recognisers, and the benchmark
command on the public benchmark's layout.

References: landmarks against their definition (a fact is a landmark of g
exactly when g cannot be reached in the delete relaxation without it) on
random tasks; relaxed plans replayed in the relaxation; bounds against the
exact costs of the in-process search on random domains."""

from __future__ import annotations

import io
import json
import random
import subprocess
import sys
import tarfile
import tempfile
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from budget import examples

import pddl_domains as pd
from conftest import ROOT
from proactive_logic.cli import main
from proactive_logic.hirr import anytime
from proactive_logic.hirr.fd_translate import RawAction, RawGrounding
from proactive_logic.hirr.grounded import from_raw
from proactive_logic.hirr.landmarks import fact_landmarks, facts_of, relaxed_plan
from proactive_logic.hirr.planner import IN_PROCESS, Planner
from proactive_logic.scenario.pddl import PddlModel

SETTINGS = dict(deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)
IPC = Path(__file__).resolve().parent / "data" / "ipc"

# -- 1. what Fast Downward reads ------------------------------------------------------------------

ROADS_DOMAIN = """(define (domain roads)
 (:requirements :typing :action-costs)
 (:types place)
 (:predicates (at ?p - place) (road ?a ?b - place))
 (:functions (road-length ?a ?b - place) - number (total-cost) - number)
 (:action drive :parameters (?a ?b - place)
  :precondition (and (at ?a) (road ?a ?b))
  :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (road-length ?a ?b)))))
"""
ROADS_PROBLEM = """(define (problem r1) (:domain roads)
 (:objects a b c d - place)
 (:init (at a) (road a b) (road b d) (road a c) (road c d)
  (= (road-length a b) 2) (= (road-length b d) 9) (= (road-length a c) 4) (= (road-length c d) 3)
  (= (total-cost) 0))
 (:goal (at d)) (:metric minimize (total-cost)))
"""
TIGHT_DOMAIN = """(define (domain tight)
 (:requirements :strips)
 (:predicates (at ?x ?c) (plane ?p) (city ?c))
 (:action fly :parameters (?p ?from ?to)
  :precondition (and (plane?p) (city ?from) (city?to) (at ?p ?from))
  :effect (and (not (at ?p ?from)) (at ?p ?to))))
"""
TIGHT_PROBLEM = """(define (problem t1) (:domain tight)
 (:objects p1 c1 c2 c3)
 (:init (plane p1) (city c1) (city c2) (city c3) (at p1 c1))
 (:goal (at p1 c3)))
"""
TWICE_DOMAIN = """(define (domain twice)
 (:requirements :strips)
 (:predicates (at-home) (at-cafe) (coffee))
 (:action go :parameters () :precondition (at-home) :effect (and (not (at-home)) (at-cafe)))
 (:action drink :parameters () :precondition (at-home) :effect (coffee))
 (:action drink :parameters () :precondition (at-cafe) :effect (coffee)))
"""
TWICE_PROBLEM = """(define (problem w1) (:domain twice) (:init (at-cafe)) (:goal (coffee)))
"""


def _files(tmp_path: Path, domain: str, problem: str, goals: str, observations: str | None = None) -> list[str]:
    (tmp_path / "domain.pddl").write_text(domain)
    (tmp_path / "problem.pddl").write_text(problem)
    (tmp_path / "goals.txt").write_text(goals)
    argv = ["recognize", "--domain", str(tmp_path / "domain.pddl"), "--problem", str(tmp_path / "problem.pddl"),
            "--goals", str(tmp_path / "goals.txt"), "--json"]
    if observations is not None:
        (tmp_path / "obs.txt").write_text(observations)
        argv += ["--observations", str(tmp_path / "obs.txt")]
    return argv


def _answer(argv: list[str], capsys) -> tuple[int, dict, str]:
    code = main(argv)
    out = capsys.readouterr()
    return code, json.loads(out.out) if out.out.strip() else {}, out.err


def test_static_numeric_costs_are_summed_at_grounding(tmp_path, capsys):
    code, result, err = _answer(_files(tmp_path, ROADS_DOMAIN, ROADS_PROBLEM, "(at d)\n(at b)\n"), capsys)
    assert code == 0, err
    assert result["reader"] == "fast-downward-translator"
    assert result["plan_costs"] == {"(at d)": 7, "(at b)": 2}  # a-c-d (4 + 3), not a-b-d (2 + 9)
    assert result["plan"] == ["drive(a,c)", "drive(c,d)"] or result["intention"] == "(at b)"
    assert any("road-length" in note for note in result["reader_notes"]) and "road-length" in err


def test_static_numeric_costs_in_a_cost_difference(tmp_path, capsys):
    argv = _files(tmp_path, ROADS_DOMAIN, ROADS_PROBLEM, "(at d)\n", "(drive a b)\n")
    code, result, err = _answer(argv + ["--method", "cost-difference"], capsys)
    assert code == 0, err
    assert result["costs"]["(at d)"] == {"with_observations": 11, "without_observations": 7}
    assert result["cost_status"] == {"(at d)": "exact"} and result["certainty"] == "exact"


def test_a_variable_glued_to_its_predicate_reads_as_fast_downward_reads_it(tmp_path, capsys):
    code, result, err = _answer(_files(tmp_path, TIGHT_DOMAIN, TIGHT_PROBLEM, "(at p1 c3)\n(at p1 c2)\n"), capsys)
    assert code == 0, err
    assert result["reader"] == "fast-downward-translator" and result["plan_lengths"] == {"(at p1 c3)": 1,
                                                                                        "(at p1 c2)": 1}
    assert "unified-planning" in result["reader_notes"][0]


def test_an_action_defined_twice_keeps_both_definitions(tmp_path, capsys):
    code, result, err = _answer(_files(tmp_path, TWICE_DOMAIN, TWICE_PROBLEM, "(coffee)\n(at-home)\n"), capsys)
    assert code == 0, err
    assert result["plan_lengths"]["(coffee)"] == 1  # the second drink, from the cafe
    assert "drink 2 times" in " ".join(result["reader_notes"]) and err.count("\n") == len(result["reader_notes"])
    # an observed drink is either; applied (shortest-plan), the first whose precondition holds
    pddl = PddlModel.load(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    drink = pddl.instance("drink", ())
    assert drink.applicable(frozenset({"at-cafe"})) and drink.apply(frozenset({"at-cafe"})) == {"at-cafe", "coffee"}
    assert not drink.applicable(frozenset())


def test_two_definitions_with_other_parameters_are_refused(tmp_path, capsys):
    domain = TWICE_DOMAIN.replace("(:action drink :parameters () :precondition (at-cafe)",
                                  "(:action drink :parameters (?x) :precondition (at-cafe)")
    code, _, err = _answer(_files(tmp_path, domain, TWICE_PROBLEM, "(coffee)\n"), capsys)
    assert code == 5 and "drink" in err and err.count("\n") == 1


def test_files_neither_reader_takes_keep_unified_plannings_error(tmp_path, capsys):
    code, _, err = _answer(_files(tmp_path, TWICE_DOMAIN.replace("(:action go", "(:action go ((("), TWICE_PROBLEM,
                                  "(coffee)\n"), capsys)
    assert code == 2 and "domain.pddl" in err and err.count("\n") == 1


def test_the_benchmarks_comma_goals_are_conjunctions(tmp_path, capsys):
    argv = _files(tmp_path, TIGHT_DOMAIN, TIGHT_PROBLEM, "(at p1 c3), (plane p1)\n(at p1 c2)\n")
    code, result, err = _answer(argv, capsys)
    assert code == 0, err
    assert "(and (at p1 c3) (plane p1))" in result["plan_lengths"]


# -- 2. landmarks and relaxed plans against their definitions ---------------------------------------

def random_task(seed: int):
    """A random STRIPS task over 8 atoms with 10 actions (some with negative or
    conditional parts), as a GroundTask, and its initial atoms."""
    rng = random.Random(seed)
    n = 8
    actions = []
    for k in range(10):
        pre = tuple((i, rng.random() < 0.25) for i in rng.sample(range(n), rng.randint(0, 2)))
        effects = [((), a, False) for a in rng.sample(range(n), rng.randint(1, 2))]
        effects += [((), d, True) for d in rng.sample(range(n), rng.randint(0, 1))]
        if rng.random() < 0.3:
            effects.append((((rng.randrange(n), rng.random() < 0.3),), rng.randrange(n), False))
        actions.append(RawAction(f"a{k}", rng.randint(0, 3), pre, tuple(effects)))
    atoms = tuple(f"p{i}" for i in range(n))
    init = frozenset(atoms[i] for i in rng.sample(range(n), rng.randint(1, 2)))
    raw = RawGrounding(atoms, init, frozenset(), frozenset(atoms), frozenset(atoms), tuple(actions), True)
    task = from_raw(raw)
    return task, facts_of(task, sorted(int(a[1:]) for a in init))


def relaxed_reachable(task, start, banned=None, only=None) -> set[int]:
    """The facts reachable in the delete relaxation with negations as facts (an
    independent transcription: fact n + i is "atom i is false", true at the
    start when given, added by a delete of i), never making ``banned`` true,
    with the ops ``only`` (default: all)."""
    n = len(task.atoms)
    reached = set(start) - {banned}
    changed = True
    while changed:
        changed = False
        for k, op in enumerate(task.actions):
            if only is not None and k not in only:
                continue
            if not (set(op.pre_pos_atoms) <= reached and {n + j for j in op.pre_neg_atoms} <= reached):
                continue
            for e in op.effects:
                if set(e.cond_pos_atoms) <= reached and {n + j for j in e.cond_neg_atoms} <= reached:
                    new = (set(e.add_atoms) | {n + d for d in e.delete_atoms}) - reached - {banned}
                    if new:
                        reached |= new
                        changed = True
    return reached


@settings(max_examples=examples(200), **SETTINGS)
@given(seed=st.integers(0, 2**32 - 1))
def test_landmarks_are_the_facts_nothing_reaches_the_goal_without(seed):
    task, start = random_task(seed)
    labels = fact_landmarks(task, start)
    reachable = relaxed_reachable(task, start)
    facts = range(2 * len(task.atoms))
    for g in range(len(task.atoms)):  # the goal atoms
        if g not in reachable:
            assert labels[g] is None
            continue
        expected = {p for p in facts if p == g or g not in relaxed_reachable(task, start, p)}
        got = {p for p in facts if labels[g] >> p & 1}
        assert got == expected, (seed, g)


@settings(max_examples=examples(200), **SETTINGS)
@given(seed=st.integers(0, 2**32 - 1), preferred=st.sets(st.integers(0, 9), max_size=4))
def test_a_relaxed_plan_reaches_its_goal_in_the_relaxation(seed, preferred):
    task, start = random_task(seed)
    reachable = relaxed_reachable(task, start)
    rng = random.Random(seed)
    goal = rng.sample(range(len(task.atoms)), 2)
    plan = relaxed_plan(task, start, goal, frozenset(preferred))
    if not set(goal) <= reachable:
        assert plan is None
        return
    assert set(goal) <= relaxed_reachable(task, start, only=plan)


# -- 3. the recognisers on IPC-style instances ------------------------------------------------------

def _entries(path: Path) -> list[str]:
    return [l.strip() for l in path.read_text().splitlines() if l.strip() and not l.startswith(";")]


@pytest.mark.parametrize("method", ["landmark", "landmark-uniqueness", "relaxed-plan"])
@pytest.mark.parametrize("name", ["logistics", "blocks", "keygrid"])
def test_the_fast_recognisers_on_ipc_instances(name, method, capsys):
    instance = IPC / name
    argv = ["recognize", "--domain", str(instance / "domain.pddl"), "--problem", str(instance / "problem.pddl"),
            "--goals", str(instance / "goals.txt"), "--observations", str(instance / "observations.txt"),
            "--method", method, "--json"]
    code, result, err = _answer(argv, capsys)
    assert code == 0, err
    goals = {" ".join(g.split()) for g in _entries(instance / "goals.txt")}
    assert set(result["scores"]) == goals and result["method"] == method
    scores = {g: Fraction(s) for g, s in result["scores"].items()}
    assert all(0 <= s <= 1 for s in scores.values())
    best = max(scores.values())
    assert result["most_likely"] == [g for g in result["scores"] if scores[g] == best]
    true_goal = _entries(instance / "goals.txt")[0]
    assert true_goal in result["most_likely"]
    # a threshold widens the set to every goal within it
    code, wide, _ = _answer(argv + ["--threshold", "1"], capsys)
    assert code == 0 and wide["most_likely"] == list(result["scores"])


def test_landmark_goal_completion_by_hand(tmp_path, capsys):
    # one road a-b-c-d: the landmarks of (at d) are (at a), (at b), (at c), (at d); driving a-b achieves two
    domain = ROADS_DOMAIN.replace(":typing :action-costs", ":typing").replace(
        " (increase (total-cost) (road-length ?a ?b))", "").replace(
        " (:functions (road-length ?a ?b - place) - number (total-cost) - number)\n", "")
    problem = ("(define (problem r2) (:domain roads) (:objects a b c d - place)\n"
               " (:init (at a) (road a b) (road b c) (road c d)) (:goal (at d)))\n")
    argv = _files(tmp_path, domain, problem, "(at d)\n(at c)\n", "(drive a b)\n")
    code, result, err = _answer(argv + ["--method", "landmark"], capsys)
    assert code == 0, err
    assert result["landmarks"] == {"(at d)": {"total": 4, "achieved": 2}, "(at c)": {"total": 3, "achieved": 2}}
    assert result["scores"] == {"(at d)": "1/2", "(at c)": "2/3"} and result["intention"] == "(at c)"
    code, result, err = _answer(argv + ["--method", "landmark-uniqueness"], capsys)
    # uniqueness: (at a), (at b), (at c) are shared (1/2 each), (at d) is (at d)'s own (1)
    assert code == 0 and result["scores"] == {"(at d)": "2/5", "(at c)": "2/3"}


def test_negative_goals_are_refused_by_the_fast_recognisers(tmp_path, capsys):
    argv = _files(tmp_path, TIGHT_DOMAIN, TIGHT_PROBLEM, "(not (at p1 c1))\n", "(fly p1 c1 c2)\n")
    code, _, err = _answer(argv + ["--method", "landmark"], capsys)
    assert code == 2 and "negative" in err and err.count("\n") == 1


def test_options_that_belong_to_other_methods_are_refused(tmp_path, capsys):
    argv = _files(tmp_path, TIGHT_DOMAIN, TIGHT_PROBLEM, "(at p1 c3)\n", "(fly p1 c1 c2)\n")
    assert main(argv + ["--method", "cost-difference", "--threshold", "1/2"]) == 2
    assert main(argv + ["--method", "landmark", "--threshold", "2"]) == 2
    (tmp_path / "priors.txt").write_text("1 (at p1 c3)\n")
    assert main(argv + ["--method", "landmark", "--priors", str(tmp_path / "priors.txt")]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 3 and "--threshold" in err[0] and "--threshold" in err[1] and "--priors" in err[2]


# -- 4. within a deadline: bounds that hold ----------------------------------------------------------

@pytest.mark.parametrize("costs", ["unit", "mixed"])
@settings(max_examples=4, **SETTINGS)
@given(seed=st.integers(0, 2**32 - 1))
def test_bounds_contain_the_exact_costs(seed, costs, monkeypatch):
    """Bounds from searches cut short (a node budget of 3 in the first round, a
    tenth of a second for Fast Downward) against the exact costs."""
    from test_planning import mixed_seed, random_goal

    seed = mixed_seed(seed, costs, "bounds")
    rd = pd.generate(seed, costs=costs, conditional=False, quantifiers=False, zero_costs=False)
    rng = random.Random(seed)
    monkeypatch.setattr(anytime, "FIRST_ROUND_NODES", 3)
    with tempfile.TemporaryDirectory() as tmp:
        pddl = PddlModel(*rd.write(Path(tmp)))
        planner = Planner(pddl, tuple(pddl.actions), IN_PROCESS, timeout=30)
        for _ in range(2):
            goal, walk = random_goal(rng, rd, rd.init)
            observations = [walk[i] for i in sorted(rng.sample(range(len(walk)), min(2, len(walk))))] if walk else []
            exact = planner.costs_with_and_without(rd.init, goal, observations)
            task = planner.observed_task(rd.init, goal, observations)
            queries = [anytime.Query(goal, must, task) for must in (True, False)]
            for rounds_time in (0.05, 3.0):
                found = anytime.bounds(queries, planner.pddl_state(rd.init), observations,
                                       anytime.Deadline.after(rounds_time))
                for bound, cost in zip(found, exact):
                    if bound is None:
                        continue
                    if bound.exact:
                        assert bound.estimate == cost
                    else:
                        assert cost is None or bound.lower <= cost, (bound, cost)
                        assert bound.upper is None or (cost is not None and cost <= bound.upper), (bound, cost)


def test_a_deadline_gives_a_bounded_answer_with_its_certainty(tmp_path, capsys):
    from test_planning import switch_board

    board = switch_board(tmp_path, 22, "(on s1)\n(done)\n")  # (done): 2^22 states to exhaust
    argv = ["recognize", "--domain", str(board / "domain.pddl"), "--problem", str(board / "problem.pddl"),
            "--goals", str(board / "goals.txt"), "--method", "cost-difference", "--deadline", "3", "--json"]
    code, result, err = _answer(argv, capsys)
    assert code == 0, err
    assert result["cost_status"]["(on s1)"] == "exact" and result["deadline"] == 3 and result["complete"]
    assert result["certainty"] in ("exact", "certain", "uncertain") and result["certainty_note"]
    if result["cost_status"]["(done)"] == "bounded":  # no observations: c(G, O) is c(G), c(G, not O) infinite
        low, high = result["cost_bounds"]["(done)"]["with_observations"]
        assert low is not None and (high is None or low <= high)
        assert result["cost_bounds"]["(done)"]["without_observations"] == [None, None]


def test_a_deadline_passed_before_any_search_still_bounds_every_cost(tmp_path, capsys, monkeypatch):
    """The relaxation bounds every cost before the first search (h^max, the
    observations' cheapest costs): a deadline over at once is still an answer."""
    instance = IPC / "blocks"
    argv = ["recognize", "--domain", str(instance / "domain.pddl"), "--problem", str(instance / "problem.pddl"),
            "--goals", str(instance / "goals.txt"), "--observations", str(instance / "observations.txt"),
            "--method", "cost-difference", "--json"]
    code, exact, err = _answer(argv, capsys)
    assert code == 0 and exact["certainty"] == "exact", err
    real = anytime.bounds

    def late(queries, state, observations, deadline, on_round=None, cap=None):
        return real(queries, state, observations, anytime.Deadline(deadline.seconds, 0.0), on_round, cap)

    monkeypatch.setattr("proactive_logic.hirr.posterior.bounds", late)
    code, result, err = _answer(argv, capsys)
    assert code == 0 and result["complete"] is True, err
    assert result["certainty"] in ("certain", "uncertain")
    for goal, both in result["cost_bounds"].items():
        for key, (low, high) in both.items():
            cost = exact["costs"][goal][key]
            assert high is None and (cost is None if low is None else (cost is None or low <= cost))


# -- 5. the benchmark command on the public benchmark's layout ----------------------------------------

def _archive(path: Path, instance: Path, hyps: list[str], real: str, obs: list[str]) -> None:
    members = {
        "domain.pddl": (instance / "domain.pddl").read_text(),
        "template.pddl": __import__("re").sub(r"\(:goal.*\)\s*\)\s*$", "(:goal (and\n <HYPOTHESIS>\n))\n)\n",
                                              (instance / "problem.pddl").read_text(), flags=16),
        "hyps.dat": "\n".join(hyps) + "\n", "obs.dat": "\n".join(obs) + "\n", "real_hyp.dat": real + "\n",
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    with tarfile.open(path, "w:bz2") as tar:
        for name, text in members.items():
            data = text.encode()
            info = tarfile.TarInfo(name)
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))


def test_the_benchmark_command_reads_the_public_layout(tmp_path):
    instance = IPC / "logistics"
    goals = _entries(instance / "goals.txt")
    hyps = [", ".join(__import__("re").findall(r"\([^()]*\)", g[4:-1] if g.startswith("(and") else g)) for g in goals]
    observations = _entries(instance / "observations.txt")
    _archive(tmp_path / "data" / "logistics" / "50" / "logistics_p01_hyp-0_50_1.tar.bz2", instance, hyps, hyps[0],
             observations)
    done = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "goal_recognition.py"), str(tmp_path / "data"),
                           "--methods", "landmark,cost-difference", "--json", str(tmp_path / "runs.json")],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    runs = json.loads((tmp_path / "runs.json").read_text())
    assert {r["method"] for r in runs} == {"landmark", "cost-difference"}
    assert all(r["exit_code"] == 0 and r["score"] == 1 / r["spread"] and r["level"] == 50 for r in runs), runs
    assert "| logistics | 50 | 1 | 1 |" in done.stdout and "| all | 50 |" in done.stdout


def test_the_ceiling_counts_a_problem_once_for_all_its_instances(tmp_path):
    """benchmarks/recognition_ceiling.py: two instances sharing domain, problem and goals
    (levels 50 and 100) are one problem; its every c(G) is found, so both are within."""
    instance = IPC / "logistics"
    goals = _entries(instance / "goals.txt")
    hyps = [", ".join(__import__("re").findall(r"\([^()]*\)", g[4:-1] if g.startswith("(and") else g)) for g in goals]
    observations = _entries(instance / "observations.txt")
    for name in ("50/logistics_p01_hyp-0_50_1.tar.bz2", "100/logistics_p01_hyp-0_full.tar.bz2"):
        _archive(tmp_path / "data" / "logistics" / name, instance, hyps, hyps[0], observations)
    done = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "recognition_ceiling.py"), str(tmp_path / "data"),
                           "--deadline", "120", "--json", str(tmp_path / "ceiling.json")],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    (problem,) = json.loads((tmp_path / "ceiling.json").read_text())
    assert problem["instances"] == 2 and problem["within"] is True, problem
    assert "| logistics | 1 | 2 | 2 | 100% |" in done.stdout


# -- 6. the pipeline's [hirr] method ----------------------------------------------------------------

@pytest.mark.parametrize("method", ["landmark", "landmark-uniqueness", "relaxed-plan"])
def test_the_pipeline_recognises_with_the_fast_methods(tmp_path, method):
    import shutil

    from proactive_logic.pipeline.decision import Pipeline
    from proactive_logic.scenario.loading import load

    directory = tmp_path / "two-hikers"
    shutil.copytree(ROOT / "examples" / "two-hikers", directory)
    toml = directory / "scenario.toml"
    toml.write_text(toml.read_text().replace('des_change = "clamp"', f'method = "{method}"\ndes_change = "clamp"'))
    loaded = load(directory)
    history = (loaded.state("morning"), loaded.state("hike-and-fish"))
    decision = Pipeline(loaded.scenario, loaded.system).decide(loaded.state("hike-and-fish"), "hirr", 2, history)
    assert decision.intentions() == {"ann": "hiking", "ben": "fishing"}  # each seen taking their own gear
    # the closed loop decides from states alone: refused, as for cost-difference
    assert main(["check", str(directory), "--policy", "hirr", "--property", "G true"]) == 2


def test_the_benchmark_finds_every_level(tmp_path):
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import goal_recognition

    for name in ("d/10/d_p01_hyp-1_10_1.tar.bz2", "d/100/d_p01_hyp-1_full.tar.bz2", "e/e_p01_hyp-0_full_61.tar.bz2",
                 "e/e_p01_hyp-0_30_2.tar.bz2"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_bytes(b"")
    found = {(i.domain, i.level) for i in goal_recognition.instances(tmp_path)}
    assert found == {("d", 10), ("d", 100), ("e", 100), ("e", 30)}
