"""The planner adapter: shortest human plans with Fast Downward through unified-planning.

``fast-downward-opt`` is A* with the admissible LM-cut heuristic; with the plan
length as quality metric, unified-planning reports ``SOLVED_OPTIMALLY``.
Statuses are never guessed: only ``UNSOLVABLE_PROVEN`` counts as unsolvable;
a timeout, a crash, a missing planner or an unsupported feature raises.
"""

from __future__ import annotations

import os
import tempfile
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from enum import Enum
from typing import Iterator

from ..errors import SolverError, SolverTimeout, SolverUnsupported
from ..model.system import Atoms, Goal
from ..model.atoms import split_atom
from ..scenario.pddl import PddlModel

DEFAULT_PLANNER = "fast-downward-opt"
DEFAULT_TIMEOUT = 60.0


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


class PlanStatus(str, Enum):
    SOLVED = "solved"
    FULFILLED = "fulfilled"  # the goal holds already: the empty plan, not an intention
    UNSOLVABLE = "unsolvable"  # proved by the planner


@dataclass(frozen=True)
class PlanResult:
    goal: str
    status: PlanStatus
    plan: tuple[str, ...] | None

    @property
    def length(self) -> int | None:
        return None if self.plan is None else len(self.plan)


@dataclass
class PlannerStats:
    calls: int = 0
    seconds: float = 0.0


@dataclass
class Planner:
    """Shortest plans from a state to a goal using the human's actions.

    Results are cached per (state, goal): a plan is computed once per run.
    """

    pddl: PddlModel
    human_actions: tuple[str, ...]
    name: str = DEFAULT_PLANNER
    timeout: float = DEFAULT_TIMEOUT
    stats: PlannerStats = field(default_factory=PlannerStats)
    _cache: dict = field(default_factory=dict, repr=False)

    def shortest_plan(self, state: Atoms, goal: Goal) -> PlanResult:
        pddl_state = frozenset(a for a in state if split_atom(a)[0] in self.pddl.predicates)
        key = (pddl_state, goal)
        found = self._cache.get(key)
        if found is None:
            if goal.satisfied(pddl_state):
                found = PlanResult(goal.name, PlanStatus.FULFILLED, ())
            else:
                found = self._solve(pddl_state, goal)
            self._cache[key] = found
        return found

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
        problem.clear_quality_metrics()
        for fluent_exp in source.explicit_initial_values:
            problem.set_initial_value(fluent_exp, False)
        for atom in state:
            problem.set_initial_value(self._fluent(problem, atom), True)
        for lit in goal.literals:
            exp = self._fluent(problem, lit.atom)
            problem.add_goal(exp if lit.positive else Not(exp))
        problem.add_quality_metric(MinimizeSequentialPlanLength())
        return problem

    @staticmethod
    def _fluent(problem, atom: str):
        predicate, args = split_atom(atom)
        return problem.fluent(predicate)(*(problem.object(a) for a in args))

    def _solve(self, state: Atoms, goal: Goal) -> PlanResult:
        from unified_planning.engines import PlanGenerationResultStatus as Status
        from unified_planning.exceptions import UPNoRequestedEngineAvailableException
        from unified_planning.shortcuts import OneshotPlanner, get_environment

        environment = get_environment()
        environment.credits_stream = None  # the planner's credits banner
        problem = self._problem(state, goal)
        where = f"planner {self.name} (goal {goal.name})"
        start = time.perf_counter()
        try:
            with private_directory(), OneshotPlanner(name=self.name) as planner:
                if not planner.supports(problem.kind):
                    raise SolverUnsupported(where, "the planner does not support this PDDL (its features: "
                                            f"{', '.join(sorted(problem.kind.features))})")
                result = planner.solve(problem, timeout=self.timeout)
        except SolverUnsupported:
            raise
        except UPNoRequestedEngineAvailableException:
            raise SolverError(where, f"no planner named {self.name!r} is installed") from None
        except Exception as error:  # the planner or its binary failed
            text = " ".join(str(error).split()) or type(error).__name__
            raise SolverError(where, f"failed: {text}") from None
        finally:
            self.stats.calls += 1
            self.stats.seconds += time.perf_counter() - start
        status = result.status
        if status == Status.SOLVED_OPTIMALLY:
            actions = tuple(
                f"{a.action.name}({','.join(str(p) for p in a.actual_parameters)})" if a.actual_parameters else a.action.name
                for a in result.plan.actions
            )
            return PlanResult(goal.name, PlanStatus.SOLVED, actions)
        if status == Status.UNSOLVABLE_PROVEN:
            return PlanResult(goal.name, PlanStatus.UNSOLVABLE, None)
        if status == Status.TIMEOUT:
            raise SolverTimeout(where, f"no answer within {self.timeout:g} s (--planner-timeout)")
        if status == Status.UNSUPPORTED_PROBLEM:
            raise SolverUnsupported(where, "the planner does not support this problem")
        last = next((m.message.strip().splitlines()[-1] for m in reversed(result.log_messages or []) if m.message.strip()), "")
        raise SolverError(where, f"gave status {status.name}" + (f": {last}" if last else ""))
