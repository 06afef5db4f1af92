"""The in-process planning layer (proactive_logic.hirr) against references:
Fast Downward (opt) on random typed domains and on the examples, a brute-force
enumeration for the cost differences, ``proactive recognize`` on IPC-style
instances (tests/data/ipc, written by tests/pddl_domains.py), observation
checking, and the planner's time limit.

Fast Downward costs about half a second per query: the hypothesis tests keep
their example counts small and the example queries share one planner per
PDDL task (its cache answers a query once)."""

from __future__ import annotations

import json
import random
import tempfile
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings, strategies as st

import pddl_domains as pd
from conftest import ROOT
from proactive_logic.cli import main
from proactive_logic.hirr.files import apply_observations, read_goals, read_observations
from proactive_logic.hirr.planner import FAST_DOWNWARD, IN_PROCESS, Planner, PlanStatus
from proactive_logic.model.system import Goal, Literal
from proactive_logic.scenario.loading import load
from proactive_logic.scenario.pddl import PddlModel

EXAMPLES = ROOT / "examples"
BREAKFAST = EXAMPLES / "breakfast"
IPC = Path(__file__).resolve().parent / "data" / "ipc"
SETTINGS = dict(deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)


def mixed_seed(seed: int, *parameters) -> int:
    """Another domain for each parametrisation (hypothesis draws the same seeds for each)."""
    return random.Random(f"{seed} {parameters}").getrandbits(32)


def make_goal(positive, negative=()) -> Goal:
    literals = tuple(Literal(a, True) for a in sorted(positive)) + tuple(Literal(a, False) for a in sorted(negative))
    name = " ".join(str(l) for l in literals)
    return Goal(name, literals)


def random_state(rng: random.Random, rd: pd.RandomDomain) -> frozenset[str]:
    """Mostly reachable (a random walk from the initial state); sometimes any
    assignment of the fluent atoms, now and then with a static atom changed."""
    if rng.random() < 0.75:
        return rd.walk(rng, rd.init, rng.randint(0, 5))[0]
    state = {a for a in pd.FLUENT_ATOMS if rng.random() < 0.3} | set(pd.STATIC_INIT)
    if rng.random() < 0.3:
        state ^= {rng.choice(["adj(p1,p2)", "adj(p1,home)", "adj(home,p1)"])}
    return frozenset(state)


def random_goal(rng: random.Random, rd: pd.RandomDomain, state: frozenset[str]) -> tuple[Goal, list[str]]:
    """A goal of atoms a random walk from ``state`` changes (with that walk, a
    plan for it), else random literals (often unsolvable)."""
    if rng.random() < 0.75:
        end, walk = rd.walk(rng, state, rng.randint(1, 6))
        added, removed = sorted(end - state), sorted(state - end)
        if added or removed:
            pos = rng.sample(added, min(len(added), rng.randint(1, 4)))
            neg = rng.sample(removed, min(len(removed), rng.randint(0 if pos else 1, 2)))
            return make_goal(pos, neg), walk
    atoms = rng.sample(pd.ALL_ATOMS, rng.randint(1, 3))  # static atoms too
    pos = [a for a in atoms if rng.random() < 0.7]
    return make_goal(pos, [a for a in atoms if a not in pos]), []


# -- 1. in-process == fast-downward-opt on random typed domains ----------------------------------

@pytest.mark.parametrize("conditional", [False, True])
@pytest.mark.parametrize("costs", ["none", "unit", "mixed"])
@settings(max_examples=2, **SETTINGS)
@given(seed=st.integers(0, 2**32 - 1))
def test_in_process_costs_equal_fast_downward_on_random_domains(seed, costs, conditional):
    """fast-downward-opt (A* with LM-cut) takes no conditional effects: with
    them, the reference is the interpreter's Dijkstra search alone (and each
    domain, cheaper to check, gets three queries)."""
    seed = mixed_seed(seed, costs, conditional)
    rd = pd.generate(seed, costs=costs, conditional=conditional)
    rng = random.Random(seed)
    with tempfile.TemporaryDirectory() as tmp:
        model = PddlModel(*rd.write(Path(tmp)))
        mine = Planner(model, tuple(model.actions), IN_PROCESS, timeout=30)
        theirs = Planner(model, tuple(model.actions), FAST_DOWNWARD, timeout=60)
        for _ in range(3 if conditional else 1):
            state = random_state(rng, rd)
            goal, _ = random_goal(rng, rd, state)
            try:
                reference = rd.cheapest(state, goal.satisfied, limit=20_000)
            except RuntimeError:  # too many states for the interpreter
                assume(not conditional)
                reference = "unknown"
            got = mine.shortest_plan(state, goal)
            want = None if conditional else theirs.shortest_plan(state, goal)
            context = (rd.domain, rd.problem, sorted(state), goal.name, got, want, reference)
            if want is not None:
                assert (got.status, got.cost) == (want.status, want.cost), context
            if reference != "unknown":
                assert got.cost == reference, context
            for result in (got, want):  # each plan, replayed by the interpreter, reaches the goal at its cost
                if result is not None and result.plan is not None:
                    end, cost = rd.replay(state, result.plan)
                    assert goal.satisfied(end) and cost == result.cost, context
    assert mine.stats.fallbacks == 0 and mine.stats.calls == 0  # answered by the in-process search itself


# -- 2. the same on the examples ---------------------------------------------------------------

_FD_PLANNERS: dict = {}


def fast_downward_for(pddl: PddlModel, human_actions: tuple[str, ...]) -> Planner:
    """One Fast Downward planner per PDDL task: the hiking variants share the hiking queries."""
    key = (Path(pddl.domain_file).resolve(), Path(pddl.problem_file).resolve(), human_actions)
    if key not in _FD_PLANNERS:
        _FD_PLANNERS[key] = Planner(pddl, human_actions, FAST_DOWNWARD, timeout=60)
    return _FD_PLANNERS[key]


@pytest.mark.parametrize("name", ["hiking", "hiking-sun-clouds", "hiking-dirty-dishes", "medication"])
def test_in_process_equals_fast_downward_on_the_scenarios(name):
    sc = load(EXAMPLES / name).scenario
    mine = Planner(sc.pddl, sc.human_actions, IN_PROCESS)
    theirs = fast_downward_for(sc.pddl, sc.human_actions)
    statuses = set()
    for state_name, state in sc.states.items():
        for goal in sc.goals:
            got, want = mine.shortest_plan(state, goal), theirs.shortest_plan(state, goal)
            assert (got.status, got.cost) == (want.status, want.cost), (name, state_name, goal.name, got, want)
            if name.startswith("hiking"):  # the tie rule reproduces Fast Downward's plans here
                assert got.plan == want.plan, (name, state_name, goal.name, got.plan, want.plan)
            statuses.add(got.status)
    assert PlanStatus.SOLVED in statuses and mine.stats.fallbacks == 0 and mine.stats.calls == 0
    if name.startswith("hiking"):
        assert statuses == {PlanStatus.SOLVED, PlanStatus.FULFILLED, PlanStatus.UNSOLVABLE}  # never "budget" when finished


def test_in_process_equals_fast_downward_on_breakfast():
    pddl = PddlModel(BREAKFAST / "domain.pddl", BREAKFAST / "problem.pddl")
    goals = read_goals(BREAKFAST / "goals.txt", pddl)
    mine = Planner(pddl, tuple(pddl.actions), IN_PROCESS)
    theirs = Planner(pddl, tuple(pddl.actions), FAST_DOWNWARD)
    after = apply_observations(BREAKFAST / "observations.txt", pddl)
    costs = {}
    for label, state in (("init", pddl.initial_atoms), ("observed", after)):
        for goal in goals:
            got, want = mine.shortest_plan(state, goal), theirs.shortest_plan(state, goal)
            assert (got.status, got.cost) == (want.status, want.cost), (label, goal.name, got, want)
            costs[label, goal.name] = got.cost
    assert costs["observed", "(made_breakfast)"] == 2 and mine.stats.fallbacks == 0


# -- 3. cost differences against brute force -----------------------------------------------------

BOUND = 6


def brute_force_costs(pddl: PddlModel, state, goal: Goal, observations, bound: int = BOUND):
    """The cheapest cost <= ``bound`` of a sequence of ground actions (every
    action costs >= 1, so at most ``bound`` of them) from ``state`` to ``goal``
    that embeds ``observations`` in order as a subsequence, and of one that does
    not (``None``: no such sequence within the bound).  All sequences are
    enumerated, merged by (state, length of the longest prefix of the
    observations they embed), which decides embedding exactly."""
    steps = [g for name in pddl.actions for g in pddl.ground(name)]
    costs = pddl.action_costs
    cost_of = {g.name: 1 if costs is None else costs[g.action] for g in steps}
    assert min(cost_of.values()) >= 1
    m = len(observations)
    best = {True: None, False: None}
    layer = {(frozenset(state), 0): 0}
    while layer:
        for (s, k), c in layer.items():
            if goal.satisfied(s) and (best[k == m] is None or c < best[k == m]):
                best[k == m] = c
        following = {}
        for (s, k), c in layer.items():
            for g in steps:
                c2 = c + cost_of[g.name]
                if c2 <= bound and g.applicable(s):
                    key = (g.apply(s), k + (k < m and g.name == observations[k]))
                    if c2 < following.get(key, bound + 1):
                        following[key] = c2
        layer = following
    return best[True], best[False]


@pytest.mark.parametrize("costs", ["none", "unit", "mixed"])
@settings(max_examples=3, **SETTINGS)
@given(seed=st.integers(0, 2**32 - 1))
def test_cost_difference_equals_brute_force(seed, costs):
    # no quantifiers: PddlModel's own grounding (the reference here) does not take them
    seed = mixed_seed(seed, costs, "brute force")
    rd = pd.generate(seed, costs=costs, quantifiers=False, zero_costs=False)
    rng = random.Random(seed)
    with tempfile.TemporaryDirectory() as tmp:
        pddl = PddlModel(*rd.write(Path(tmp)))  # parsing is slow: three queries per domain
        planner = Planner(pddl, tuple(pddl.actions), IN_PROCESS, timeout=30)
        names = [g.name for name in pddl.actions for g in pddl.ground(name)]
        for _ in range(3):
            state = rd.walk(rng, rd.init, rng.randint(0, 4))[0]
            goal, walk = random_goal(rng, rd, state)
            from_walk = bool(walk) and rng.random() < 0.8
            if from_walk:  # a gapped subsequence of a plan
                picked = sorted(rng.sample(range(len(walk)), rng.randint(1, min(3, len(walk)))))
                observations = [walk[i] for i in picked]
            else:
                observations = [rng.choice(names) for _ in range(rng.randint(1, 2))]
            got = planner.costs_with_and_without(state, goal, observations)
            want = brute_force_costs(pddl, state, goal, observations)
            clipped = tuple(None if c is None or c > BOUND else c for c in got)
            assert clipped == want, (rd.domain, rd.problem, sorted(state), goal.name, observations, got, want)
            if from_walk:  # the walk itself embeds them
                assert got[0] is not None and got[0] <= rd.replay(state, walk)[1]
    assert planner.stats.fallbacks == 0 and planner.stats.calls == 0


@pytest.mark.parametrize("observations, costs", [
    (["take(bread)", "toast(bread)", "take(jam)"], (5, 5)),  # the jam taken first: same cost, not embedded
    (["serve_breakfast"], (5, None)),                         # every plan ends with it
    (["serve_sandwich"], (8, 5)),                             # a sandwich on the way: cheese, ham, serve
])
def test_brute_force_reference_on_breakfast(observations, costs):
    """The reference against values worked out by hand, and the planner against both."""
    pddl = PddlModel(BREAKFAST / "domain.pddl", BREAKFAST / "problem.pddl")
    (goal,) = [g for g in read_goals(BREAKFAST / "goals.txt", pddl) if g.name == "(made_breakfast)"]
    assert brute_force_costs(pddl, pddl.initial_atoms, goal, observations, bound=10) == costs
    assert Planner(pddl, tuple(pddl.actions)).costs_with_and_without(pddl.initial_atoms, goal, observations) == costs


# -- 4. recognize on IPC-style instances -------------------------------------------------------

def recognize(instance: Path, *extra, observations=None, goals=None, domain=None, problem=None):
    argv = ["recognize", "--domain", str(domain or instance / "domain.pddl"),
            "--problem", str(problem or instance / "problem.pddl"), "--goals", str(goals or instance / "goals.txt")]
    if observations is not None:
        argv += ["--observations", str(observations)]
    return main(argv + list(extra))


def entries(path: Path) -> list[str]:
    return [l.strip() for l in path.read_text().splitlines() if l.strip() and not l.strip().startswith(";")]


@pytest.mark.parametrize("name", sorted(pd.IPC))
def test_recognize_ipc_instances(name, tmp_path, capsys):
    instance = IPC / name
    true_goal = entries(instance / "goals.txt")[0]
    code = recognize(instance, "--method", "cost-difference", "--json", observations=instance / "observations.txt")
    out = capsys.readouterr()
    assert code == 0, out.err
    result = json.loads(out.out)
    assert {"cost_difference", "posterior", "most_likely", "intention"} <= set(result)
    goals = {" ".join(g.split()) for g in entries(instance / "goals.txt")}
    assert set(result["posterior"]) == set(result["cost_difference"]) == goals
    assert result["most_likely"] == [true_goal] and result["intention"] == true_goal
    assert max(result["posterior"].values(), key=float) == result["posterior"][true_goal]

    # shortest-plan from the initial state, then after the first observation (applied)
    assert recognize(instance, "--json") == 0
    before = json.loads(capsys.readouterr().out)["plan_costs"][true_goal]
    prefix = tmp_path / "prefix.txt"
    prefix.write_text(entries(instance / "observations.txt")[0] + "\n")
    code = recognize(instance, "--json", observations=prefix)
    out = capsys.readouterr()
    assert code == 0, out.err
    assert json.loads(out.out)["plan_costs"][true_goal] == before - 1  # it is a unit-cost step of an optimal plan
    # the gapped observations are not a run from the initial state: bad input, never an internal error
    code = recognize(instance, "--method", "shortest-plan", observations=instance / "observations.txt")
    err = capsys.readouterr().err
    assert code == 2 and "not applicable" in err and err.count("\n") == 1


# -- 5. issue 12, item 1: a subtype of a subtype as an action parameter ------------------------------

@pytest.mark.parametrize("method, planner", [("cost-difference", IN_PROCESS), ("shortest-plan", IN_PROCESS),
                                             ("shortest-plan", FAST_DOWNWARD)])
def test_issue_12_nested_types(tmp_path, capsys, method, planner):
    (tmp_path / "domain.pddl").write_text(pd.ISSUE_12_DOMAIN)
    (tmp_path / "problem.pddl").write_text(pd.ISSUE_12_PROBLEM)
    (tmp_path / "goals.txt").write_text("(opened b1)\n(held t1)\n")
    (tmp_path / "obs.txt").write_text("(pick b1)\n")
    code = recognize(tmp_path, "--method", method, "--planner", planner, "--json", observations=tmp_path / "obs.txt")
    out = capsys.readouterr()
    assert code == 0, out.err
    result = json.loads(out.out)
    if method == "cost-difference":  # picking b1 is needed to open it: every plan for (opened b1) embeds it
        assert result["costs"]["(opened b1)"] == {"with_observations": 2, "without_observations": None}
        assert result["most_likely"] == ["(opened b1)"]
    else:
        assert result["plan_lengths"] == {"(opened b1)": 1, "(held t1)": 1}


# -- 6. observations: only the named instance, checked -----------------------------------------------

@pytest.mark.parametrize("method", ["cost-difference", "shortest-plan"])
@pytest.mark.parametrize("bad, expected", [
    ("(load-truck p1 t1)", "takes 3 arguments, got 2"),
    ("load-truck(p9,t1,c1-l1)", "unknown object 'p9'"),
    ("(load-truck t1 p1 c1-l1)", "'t1' is not of type package"),
])
def test_bad_observation_names_file_and_line(tmp_path, capsys, method, bad, expected):
    observations = tmp_path / "obs.txt"
    observations.write_text(f"(load-truck p1 t1 c1-l1)\n; a comment\n\n{bad}\n")
    code = recognize(IPC / "logistics", "--method", method, observations=observations)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "Traceback" not in err[0], err
    for text in (str(observations), "line 4", expected):
        assert text in err[0], (text, err[0])


def test_observations_ground_only_the_named_instances():
    pddl = PddlModel(IPC / "logistics" / "domain.pddl", IPC / "logistics" / "problem.pddl")
    observed = read_observations(IPC / "logistics" / "observations.txt", pddl)
    assert [o[1] for o in observed] == ["load-truck(p1,t1,c1-l1)", "unload-truck(p1,t1,c1-a)",
                                        "fly-airplane(a1,c1-a,c2-a)", "load-truck(p1,t2,c2-a)"]
    assert [o[0] for o in observed] == [2, 3, 4, 5]  # file lines, the comment counted
    assert pddl._grounded == {}  # no action was grounded over all its objects


# -- 7. the planner's time limit, and unsolvable goals ---------------------------------------------

def switch_board(tmp_path: Path, n: int, goals: str) -> Path:
    domain, problem = pd.switches_domain(n)
    (tmp_path / "domain.pddl").write_text(domain)
    (tmp_path / "problem.pddl").write_text(problem)
    (tmp_path / "goals.txt").write_text(goals)
    return tmp_path


def test_a_search_cut_by_the_time_limit(tmp_path, capsys):
    board = switch_board(tmp_path, 22, "(on s1)\n(done)\n")  # (done): 2^22 states to exhaust
    start = time.perf_counter()
    code = recognize(board, "--planner-timeout", "0.5", "--method", "shortest-plan")
    spent = time.perf_counter() - start
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 4 and len(err) == 1, err
    assert "(done)" in err[0] and "spent" in err[0] and "0.5 s" in err[0], err[0]
    assert spent < 120      # cut by the limit: exhausting 2^22 states would take far longer
    # cost-difference answers with what its cut searches prove (issue 29): exact or bounded, exit 0
    code = recognize(board, "--planner-timeout", "0.5", "--method", "cost-difference", "--json")
    out = capsys.readouterr()
    assert code == 0, out.err
    result = json.loads(out.out)
    assert result["cost_status"]["(on s1)"] == "exact" and set(result["cost_status"]) == {"(on s1)", "(done)"}


def test_unsolvable_goal_is_null_and_solvable_board_is_long(tmp_path, capsys):
    board = switch_board(tmp_path, 4, "(on s1)\n(done)\n")  # even: (done) is unreachable
    assert recognize(board, "--json") == 0
    result = json.loads(capsys.readouterr().out)
    assert result["plan_lengths"] == {"(on s1)": 1, "(done)": None} and result["intention"] == "(on s1)"
    assert recognize(board, "--json", "--method", "cost-difference") == 0
    result = json.loads(capsys.readouterr().out)
    assert result["costs"]["(done)"] == {"with_observations": None, "without_observations": None}
    assert result["most_likely"] == ["(on s1)"] and float(result["posterior"]["(done)"]) == 0
    board = switch_board(tmp_path, 5, "(on s1)\n(done)\n")  # odd: five switches on, then finish
    assert recognize(board, "--json") == 0
    assert json.loads(capsys.readouterr().out)["plan_lengths"]["(done)"] == 6


DETOUR = """(define (domain detour) (:requirements :strips :negative-preconditions :action-costs)
 (:predicates (did-o) (prepped) (goal)) (:functions (total-cost) - number)
 (:action o :parameters () :precondition (and) :effect (and (did-o) (increase (total-cost) 1)))
 (:action prep :parameters () :precondition (not (did-o)) :effect (and (prepped) (increase (total-cost) 1)))
 (:action finish-fast :parameters () :precondition (prepped) :effect (and (goal) (increase (total-cost) 1)))
 (:action finish-slow :parameters () :precondition (and) :effect (and (goal) (increase (total-cost) 3))))"""


def test_the_cheapest_embedding_waits_to_observe(tmp_path):
    """c(G, O) is an A* search whose heuristic is the observations still to do: here the
    cheapest plan that embeds o does prep first (3), not o at once (4); an
    over-estimating heuristic would take the second."""
    (tmp_path / "domain.pddl").write_text(DETOUR)
    (tmp_path / "problem.pddl").write_text("(define (problem p) (:domain detour) (:init (= (total-cost) 0))"
                                           " (:goal (goal)) (:metric minimize (total-cost)))")
    pddl = PddlModel(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    goal = make_goal(["goal"])
    assert Planner(pddl, tuple(pddl.actions)).costs_with_and_without(pddl.initial_atoms, goal, ["o"]) == (3, 2)
    assert brute_force_costs(pddl, pddl.initial_atoms, goal, ["o"]) == (3, 2)


@pytest.mark.parametrize("observations, costs", [
    (["take(bread)", "toast(bread)", "take(jam)"], (5, 5)),
    (["serve_breakfast"], (5, None)),
    (["serve_sandwich"], (8, 5)),
])
def test_a_cost_difference_search_past_its_budget_goes_to_fast_downward(observations, costs):
    """With a node budget of a few states every cost-difference search is handed to
    fast-downward-opt on the compiled task: the same costs, each a planner call."""
    pddl = PddlModel(BREAKFAST / "domain.pddl", BREAKFAST / "problem.pddl")
    (goal,) = [g for g in read_goals(BREAKFAST / "goals.txt", pddl) if g.name == "(made_breakfast)"]
    planner = Planner(pddl, tuple(pddl.actions), node_budget=3)
    assert planner.costs_with_and_without(pddl.initial_atoms, goal, observations) == costs
    assert planner.stats.fallbacks == planner.stats.calls == 2


def test_the_compiled_fallback_on_random_domains_equals_the_search():
    """On generated domains without conditional effects: c(G, O) and c(G, not O) from
    Fast Downward on the compiled task equal the in-process search's."""
    rng = random.Random(7)
    checked = 0
    for seed in range(40):
        rd = pd.generate(seed, costs="mixed", conditional=False, quantifiers=False)
        with tempfile.TemporaryDirectory() as tmp:
            pddl = PddlModel(*rd.write(Path(tmp)))
            state = rd.walk(rng, rd.init, rng.randint(0, 3))[0]
            goal, walk = random_goal(rng, rd, state)
            if not walk:
                continue
            observations = [walk[i] for i in sorted(rng.sample(range(len(walk)), min(2, len(walk))))]
            mine = Planner(pddl, tuple(pddl.actions)).costs_with_and_without(state, goal, observations)
            fallback = Planner(pddl, tuple(pddl.actions), node_budget=0)
            assert fallback.costs_with_and_without(state, goal, observations) == mine, (rd.domain, rd.problem, goal.name)
            checked += fallback.stats.fallbacks
        if checked >= 8:
            break
    assert checked >= 8


def test_a_contradictory_goal_handed_to_fast_downward_is_unsolvable():
    """A goal with p and not p (the goals file allows it): no plan, whichever route answers."""
    pddl = PddlModel(BREAKFAST / "domain.pddl", BREAKFAST / "problem.pddl")
    goal = make_goal(["taken(bread)"], ["taken(bread)"])
    for budget in (0, 10**6):
        assert Planner(pddl, tuple(pddl.actions), node_budget=budget).costs_with_and_without(
            pddl.initial_atoms, goal, ["take(bread)"]) == (None, None)
