"""The planning layer: cheapest human plans, grounded once and searched in-process.

Planners (``--planner``)
    ``in-process`` (the default): the PDDL domain is grounded once by Fast
    Downward's translator, run in this process (:mod:`.fd_translate`), and
    every (state, goal) query is an exact search over bitset states
    (:mod:`.search`: breadth-first with unit costs, Dijkstra with action
    costs, on the part of the task relevant to the goal).  A search past
    ``node_budget`` states goes to Fast Downward with the time left (the
    task as grounded, :mod:`.compiled_observations`, for a cost difference
    or files only the translator reads; else ``fast-downward-opt``).
    ``fast-downward-opt`` or any other unified-planning engine name: one
    planner process per query, each in a private temporary directory (Fast
    Downward writes ``output.sas`` there: two runs never share a file).
"Shortest" is cheapest
    With ``:action-costs`` a plan's cost is the sum of its actions' costs
    (``(increase (total-cost) N)``) and the planner minimises it; without,
    every action costs 1 and cost is length.
Statuses are never guessed
    Only an exhausted search (or a planner's proof) counts as unsolvable; a
    timeout raises :class:`~proactive_logic.errors.SolverTimeout` naming the
    goal and the time spent; a crash, a missing planner or an unsupported
    feature raises.  ``timeout`` (``--planner-timeout``) is per goal.
Cache
    Results are kept per (state restricted to the PDDL predicates, goal):
    each is computed once per planner, whichever caller asks (the pipeline,
    the closed loop, ``recognize``, ``reproduce``).
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Iterator, Sequence

from ..errors import SolverError, SolverTimeout, SolverUnsupported
from ..model.atoms import split_atom
from ..model.system import Atoms, Goal
from ..scenario.pddl import PddlModel
from ..scenario.pddl_data import UNIFIED_PLANNING
from ..vocabulary import PlannerName, PlanStatus
from .cost_difference import cost_with_observations, cost_without_observations
from .fd_translate import Unsupported
from . import compiled_observations
from .atom_text import parse_atom
from .grounded import GroundTask, PlanAnswer, UngroundedAtom, ground_task
from .relevance import Targets
from .search import optimal_plan
from ..limits import DEFAULT_PLANNER, DEFAULT_TIMEOUT

IN_PROCESS = PlannerName.IN_PROCESS
FAST_DOWNWARD = PlannerName.FAST_DOWNWARD
NODE_BUDGET = 2_000_000
"""States the in-process search may expand for one query before it hands the
query to Fast Downward (about 10-20 s of Python on the reference machine)."""
OBSERVED_NODE_BUDGET = 5_000
"""The same for a cost-difference search, chosen by measurement: past a few
thousand states Fast Downward's A* with LM-cut on the compiled task is 3-7x
faster than the in-process search (depots, 5,716 ground actions: 3.4 s for
both costs of the hardest goal against 7.3 s; logistics at 70 %
observability: 0.3-0.5 s against 2.3 s), below it the call's own 0.2-0.8 s
is the larger part.  A task Fast Downward cannot take (conditional effects)
keeps the time limit only."""


@contextmanager
def private_directory() -> Iterator[None]:
    """Run the body in a fresh temporary working directory, removed after.

    Fast Downward's driver writes its translation (``output.sas``) into the
    working directory; two runs in one directory would read each other's.
    The toolkit plans from one thread, so changing the process's directory
    for the duration of one planner call is safe."""
    previous = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="proactive-planner-") as here:
        os.chdir(here)
        try:
            yield
        finally:
            os.chdir(previous)


@dataclass(frozen=True)
class PlanResult:
    goal: str
    status: PlanStatus
    plan: tuple[str, ...] | None
    cost: int | None = None  # the plan's cost (its length with unit costs); None when unsolvable

    @property
    def length(self) -> int | None:
        return None if self.plan is None else len(self.plan)


@dataclass
class PlannerStats:
    queries: int = 0        # plans asked for that were not in the cache
    calls: int = 0          # planner processes started
    searches: int = 0       # in-process searches
    fallbacks: int = 0      # in-process searches handed to Fast Downward
    seconds: float = 0.0    # time spent planning, grounding included


@dataclass
class Planner:
    """Cheapest plans from a state to a goal using the human's actions (see the module text)."""

    pddl: PddlModel
    human_actions: tuple[str, ...]
    name: str = DEFAULT_PLANNER
    timeout: float = DEFAULT_TIMEOUT
    node_budget: int = NODE_BUDGET
    goals: tuple[Goal, ...] = ()  # the goals it will be asked about: the grounding is restricted to them
    stats: PlannerStats = field(default_factory=PlannerStats)
    _cache: dict = field(default_factory=dict, repr=False)
    _task: GroundTask | None = field(default=None, repr=False)
    _extra: set = field(default_factory=set, repr=False)
    _unsupported: str | None = field(default=None, repr=False)
    _covered: set = field(default_factory=set, repr=False)  # states the current grounding is known to cover
    _targets: Targets | None = field(default=None, repr=False)  # what the current grounding serves

    # -- the public queries -------------------------------------------------------------
    def pddl_state(self, state: Atoms) -> Atoms:
        """The atoms of ``state`` the PDDL domain declares (a clock atom, say, is not planned over)."""
        return frozenset(a for a in state if split_atom(a)[0] in self.pddl.predicates)

    def shortest_plan(self, state: Atoms, goal: Goal) -> PlanResult:
        """The cheapest plan to ``goal`` (cached)."""
        pddl_state = self.pddl_state(state)
        key = (pddl_state, goal)
        found = self._cache.get(key)
        if found is None:
            start = time.perf_counter()
            self.stats.queries += 1
            try:
                if goal.satisfied(pddl_state):
                    found = PlanResult(goal.name, PlanStatus.FULFILLED, (), 0)
                else:
                    found = self._solve(pddl_state, goal, start)
            finally:
                self.stats.seconds += time.perf_counter() - start
            self._cache[key] = found
        return found

    def costs_with_and_without(self, state: Atoms, goal: Goal, observations: Sequence[str]) -> tuple[int | None, int | None]:
        """Ramírez and Geffner's c(G, O) and c(G, not O): the cheapest plan from
        ``state`` to ``goal`` that embeds the observed actions in order (with
        gaps), and the cheapest that does not (``None``: there is none)."""
        pddl_state = self.pddl_state(state)
        key = ("observed", pddl_state, goal, tuple(observations))
        found = self._cache.get(key)
        if found is None:
            start = time.perf_counter()
            self.stats.queries += 1
            try:
                task = self.observed_task(pddl_state, goal, observations)
                pos, neg = _goal_atoms(goal)
                answers = []
                budget = sys.maxsize if task.conditional else min(self.node_budget, OBSERVED_NODE_BUDGET)
                for must, search in ((True, cost_with_observations), (False, cost_without_observations)):
                    left = self.timeout - (time.perf_counter() - start)
                    answer = search(task, pddl_state, pos, neg, tuple(observations), budget, max(left, 0.0))
                    self.stats.searches += 1
                    if answer.status == "budget" and answer.expanded > budget:
                        answer = self._compiled_fast_downward(task, pddl_state, goal, observations, must, start)
                    answers.append(self._exact(answer, goal, start))
                found = self._cache[key] = tuple(answers)
            finally:
                self.stats.seconds += time.perf_counter() - start
        return found

    def observed_task(self, state: Atoms, goal: Goal, observations: Sequence[str]) -> GroundTask:
        """The grounded task that serves c(G, O) and c(G, not O) from ``state``."""
        return self.task_for(state, (goal,), observations)

    def task_for(self, state: Atoms, goals: Sequence[Goal], observations: Sequence[str]) -> GroundTask:
        """The grounded task that serves these goals and observations from ``state``
        (the cost differences, the landmark and relaxed-plan methods read it)."""
        need = _targets(goals[0], observations)
        for goal in goals[1:]:
            need |= _targets(goal)
        task = self._grounded(self.pddl_state(state), need)
        if task is None:
            raise SolverUnsupported(f"planner {self.name}", f"this needs the in-process grounding: {self._unsupported}")
        return task

    # -- in-process ---------------------------------------------------------------------
    def _grounded(self, state: Atoms, need: Targets) -> GroundTask | None:
        """The grounded human task covering ``state`` and serving ``need`` (a
        goal's atoms, observed actions), or ``None`` when the in-process
        planner cannot take this domain.

        The grounding is restricted to what is relevant to the goals it is
        asked about (the planner's ``goals`` first, then every other goal
        asked; :mod:`.relevance`).  The translator compiles away the
        predicates no action changes, with their initial values; a
        scenario's free-run may change them all the same.  A state that sets
        such an atom, clears one, or holds an atom the last grounding did not
        reach, or a goal or observation it does not serve, makes the task
        grounded again with those atoms kept as fluents and those targets
        added (once per new atom or target: the grounding is kept)."""
        if self._unsupported is not None:
            return None
        if self._targets is None:  # the first grounding: every goal announced, and this query
            self._targets = need
            for goal in self.goals:
                self._targets |= _targets(goal)
            self._task = None
        elif not self._targets.covers(need):
            self._targets |= need
            self._task = None
        elif state in self._covered:
            return self._task
        while self._task is None or not self._covers(self._task, state):
            new = set(state) - set(self.pddl.initial_atoms)
            if self._task is not None:
                new |= set(self._task.static_true) - set(state)
            if self._task is not None and new <= self._extra:
                raise SolverError(f"planner {self.name}", f"the grounding does not cover the state {sorted(state)}")
            self._extra |= new
            self._covered.clear()
            try:
                self._task = ground_task(self.pddl.domain_file, self.pddl.problem_file, self.human_actions,
                                         sorted(self._extra), self._targets)
            except Unsupported as error:
                self._unsupported = str(error)
                return None
            except Exception as error:  # the translator's parser or normaliser refused the files
                self._unsupported = " ".join(str(error).split()) or type(error).__name__
                return None
        self._covered.add(state)
        return self._task

    @staticmethod
    def _covers(task: GroundTask, state: Atoms) -> bool:
        if not task.static_true <= state:
            return False
        try:
            task.state_indices(state)
            return True
        except (UngroundedAtom, ValueError):
            return False

    def _exact_answer(self, answer: PlanAnswer, goal: Goal, start: float) -> PlanResult:
        cost = self._exact(answer, goal, start)
        return PlanResult(goal.name, PlanStatus.SOLVED, answer.plan, cost) if cost is not None else \
            PlanResult(goal.name, PlanStatus.UNSOLVABLE, None)

    def _exact(self, answer: PlanAnswer, goal: Goal, start: float) -> int | None:
        if answer.status == "budget":
            spent = time.perf_counter() - start
            raise SolverTimeout(f"planner {self.name} (goal {goal.name})",
                                f"no answer within {self.timeout:g} s (--planner-timeout; {spent:.1f} s spent, "
                                f"{answer.expanded} states searched)")
        return answer.cost if answer.status == "solved" else None

    def _solve(self, state: Atoms, goal: Goal, start: float) -> PlanResult:
        task = self._grounded(state, _targets(goal)) if self.name == IN_PROCESS else None
        if task is not None:
            pos, neg = _goal_atoms(goal)
            answer = optimal_plan(task, state, pos, neg, self.node_budget, self.timeout)
            self.stats.searches += 1
            if answer.status == "solved":
                return PlanResult(goal.name, PlanStatus.SOLVED, answer.plan, answer.cost)
            if answer.status == "unsolvable":
                return PlanResult(goal.name, PlanStatus.UNSOLVABLE, None)
            if self.pddl.data.reader != UNIFIED_PLANNING:  # unified-planning cannot read it: the task as grounded
                return self._exact_answer(self._compiled_fast_downward(task, state, goal, (), True, start), goal, start)
            self.stats.fallbacks += 1
        left = self.timeout - (time.perf_counter() - start)
        if left <= 0:
            raise SolverTimeout(f"planner {self.name} (goal {goal.name})",
                                f"no answer within {self.timeout:g} s (--planner-timeout; "
                                f"{time.perf_counter() - start:.1f} s spent)")
        return self._fast_downward(state, goal, left, start)

    def _compiled_fast_downward(self, task: GroundTask, state: Atoms, goal: Goal, observations: Sequence[str],
                                must: bool, start: float) -> PlanAnswer:
        """A search past its node budget, handed to Fast Downward's A* with LM-cut
        with the observations compiled into the task (:mod:`.compiled_observations`)
        and the time left; the search's own answer (out of budget) when Fast
        Downward cannot take the task (conditional effects)."""
        where = f"planner {FAST_DOWNWARD} (goal {goal.name}" + (", observations compiled)" if observations else ")")
        left = self.timeout - (time.perf_counter() - start)
        if left <= 0 or task.conditional:
            return PlanAnswer(PlanStatus.BUDGET, None, None, 0, time.perf_counter() - start)
        pos, neg = _goal_atoms(goal)
        self.stats.fallbacks += 1
        self.stats.calls += 1
        try:
            return compiled_observations.solve_query(task, state, pos, neg, observations, must, left)
        except (RuntimeError, OSError) as error:
            raise SolverError(where, f"failed: {error}") from None

    # -- a planner process ----------------------------------------------------------------
    def _fast_downward(self, state: Atoms, goal: Goal, timeout: float, start: float) -> PlanResult:
        from unified_planning.engines import PlanGenerationResultStatus as Status
        from unified_planning.exceptions import UPNoRequestedEngineAvailableException
        from unified_planning.shortcuts import OneshotPlanner, get_environment

        environment = get_environment()
        environment.credits_stream = None  # the planner's credits banner
        problem = self._problem(state, goal)
        name = FAST_DOWNWARD if self.name == IN_PROCESS else self.name
        where = f"planner {name} (goal {goal.name})"
        try:
            with private_directory(), OneshotPlanner(name=name) as planner:
                if not planner.supports(problem.kind):
                    raise SolverUnsupported(where, "the planner does not support this PDDL (its features: "
                                            f"{', '.join(sorted(problem.kind.features))})")
                try:
                    result = planner.solve(problem, timeout=timeout)
                except BaseException:  # Ctrl-C or SIGTERM: unified-planning leaves its process running
                    compiled_observations.kill_group(getattr(planner, "_process", None))
                    raise
        except SolverUnsupported:
            raise
        except UPNoRequestedEngineAvailableException:
            raise SolverError(where, f"no planner named {name!r} is installed") from None
        except Exception as error:  # the planner or its binary failed
            text = " ".join(str(error).split()) or type(error).__name__
            raise SolverError(where, f"failed: {text}") from None
        finally:
            self.stats.calls += 1
        status = result.status
        if status == Status.SOLVED_OPTIMALLY:
            actions = tuple(
                f"{a.action.name}({','.join(str(p) for p in a.actual_parameters)})" if a.actual_parameters else a.action.name
                for a in result.plan.actions
            )
            return PlanResult(goal.name, PlanStatus.SOLVED, actions, self._cost(actions, where))
        if status == Status.UNSOLVABLE_PROVEN:
            return PlanResult(goal.name, PlanStatus.UNSOLVABLE, None)
        if status == Status.TIMEOUT:
            raise SolverTimeout(where, f"no answer within {self.timeout:g} s (--planner-timeout; "
                                       f"{time.perf_counter() - start:.1f} s spent)")
        if status == Status.UNSUPPORTED_PROBLEM:
            raise SolverUnsupported(where, "the planner does not support this problem")
        last = next((m.message.strip().splitlines()[-1] for m in reversed(result.log_messages or []) if m.message.strip()), "")
        raise SolverError(where, f"gave status {status.name}" + (f": {last}" if last else ""))

    def _cost(self, plan: tuple[str, ...], where: str) -> int:
        costs = self.pddl.action_costs
        if costs is None:
            return len(plan)
        try:
            return sum(costs[split_atom(a)[0]] for a in plan)
        except KeyError as error:
            raise SolverUnsupported(where, f"the cost of action {error} depends on its arguments") from None

    def _problem(self, state: Atoms, goal: Goal):
        from unified_planning.model.metrics import MinimizeSequentialPlanLength
        from unified_planning.shortcuts import Not

        source = self.pddl.problem
        problem = source.clone()
        problem.name = "hirr"
        problem.clear_actions()
        for name in self.human_actions:
            problem.add_action(source.action(name))
        problem.clear_goals()
        if self.pddl.action_costs is None:
            problem.clear_quality_metrics()
            problem.add_quality_metric(MinimizeSequentialPlanLength())
        for fluent_exp in source.explicit_initial_values:
            if fluent_exp.type.is_bool_type():
                problem.set_initial_value(fluent_exp, False)
        for atom in state:
            problem.set_initial_value(self._fluent(problem, atom), True)
        for lit in goal.literals:
            exp = self._fluent(problem, lit.atom)
            problem.add_goal(exp if lit.positive else Not(exp))
        return problem

    @staticmethod
    def _fluent(problem, atom: str):
        predicate, args = split_atom(atom)
        return problem.fluent(predicate)(*(problem.object(a) for a in args))


def _targets(goal: Goal, observations: Sequence[str] = ()) -> Targets:
    """What a query needs the grounding to serve: the goal's atoms, the observed actions."""
    return Targets(frozenset(parse_atom(lit.atom) for lit in goal.literals),
                   frozenset(parse_atom(o) for o in observations))


def _goal_atoms(goal: Goal) -> tuple[frozenset[str], frozenset[str]]:
    return (frozenset(l.atom for l in goal.literals if l.positive),
            frozenset(l.atom for l in goal.literals if not l.positive))
