"""Human intention recognition and reasoning (HIRR): Equation 1, Algorithms 1 and 3.

Recognition (Algorithm 1)
    For each goal g in G_H the planner finds the shortest human plan from s
    (the cheapest, when the domain has action costs).
    A goal that already holds in s is *fulfilled*: it has the empty plan and
    is not an intention.  A goal the planner proved unsolvable is excluded.
    The intention is the unique goal with the shortest plan among the rest;
    with a tie, or none left, there is no intention.
Proposal
    The first action of the intended plan.  If the robot may do that action
    (it is listed in ``agents.robot``) it takes it over; otherwise it becomes a
    communication ``tell(action)``: the robot tells the human what to do next
    — when that action reaches the goal, "you are ready to ... for <goal>".
    Either way the proposal's result is the human action's effect on s.
HIRR-Opp (Algorithm 3)
    Des is modified for this one opportunity: ``Des'(s) = decrease(Des(s))``
    and ``Des'(a(s)) = increase(Des(a(s)))`` by the scenario's
    :class:`DesChange`; the opportunity is ``<a, s, Opp_0, 0, d>`` with
    ``d = min(1 - Des'(s), Bnf'(a, s))``.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from ..model.des_change import DesChange
from ..model.opportunity import Opportunity
from ..errors import ModelError, SolverTimeout
from ..exact import ONE
from ..progress import Progress
from ..model.system import Atoms, Goal
from .anytime import Deadline
from .planner import Planner, PlanResult, PlanStatus
from .heuristic_recognition import heuristic_recognition
from .posterior import cost_difference_recognition
from ..model.atoms import split_atom
from ..vocabulary import COLLECTIVE, RecognitionMethod, Source
from ..scenario.pddl import PddlModel

@dataclass(frozen=True)
class Recognition:
    """The outcome of Algorithm 1 at one state."""

    plans: tuple[PlanResult, ...]
    intention: str | None
    plan: tuple[str, ...]

    @property
    def plan_lengths(self) -> dict[str, int | None]:
        return {p.goal: p.length for p in self.plans}

    @property
    def plan_costs(self) -> dict[str, int | None]:
        return {p.goal: p.cost for p in self.plans}

    @property
    def next_action(self) -> str | None:
        return self.plan[0] if self.plan else None


def recognize(planner: Planner, goals: tuple[Goal, ...], state: Atoms, progress: Progress | None = None,
              deadline: Deadline | None = None) -> Recognition:
    """Algorithm 1's recognition: the unique goal of cheapest remaining plan.  With
    ``deadline`` each goal's search has at most the time left (a search it cuts
    raises :class:`~proactive_logic.errors.SolverTimeout`: the rule needs exact costs)."""
    def plan(goal: Goal) -> PlanResult:
        if deadline is not None:
            if deadline.left() <= 0:
                raise SolverTimeout(f"recognize (goal {goal.name})", f"no time left within --deadline {deadline.seconds:g} s")
            planner.timeout = min(planner.timeout, deadline.left())
        return planner.shortest_plan(state, goal)

    plans = tuple(plan(g) for g in Progress.each_of(progress, goals, lambda g: g.name))
    open_plans = [p for p in plans if p.status is PlanStatus.SOLVED]
    if not open_plans:
        return Recognition(plans, None, ())
    shortest = min(p.cost for p in open_plans)
    best = [p for p in open_plans if p.cost == shortest]
    if len(best) != 1:
        return Recognition(plans, None, ())
    return Recognition(plans, best[0].goal, best[0].plan)


def observed_actions(pddl: PddlModel, human_actions: tuple[str, ...], history: tuple[Atoms, ...]) -> tuple[str, ...]:
    """The human's actions seen along an observed run: between two consecutive
    states ``p, q``, the one human action instance applicable in ``p`` whose
    effect changes something and changes nothing that ``q`` does not show
    (the free-run may change more).  No such action, or several, is no
    observation."""
    seen = []
    for p, q in zip(history, history[1:]):
        p_pddl = frozenset(a for a in p if split_atom(a)[0] in pddl.predicates)
        q_pddl = frozenset(a for a in q if split_atom(a)[0] in pddl.predicates)
        moved = p_pddl ^ q_pddl
        explaining = []
        for name in human_actions:
            for action in pddl.ground(name):
                if action.applicable(p_pddl):
                    changed = action.apply(p_pddl) ^ p_pddl
                    if changed and changed <= moved:
                        explaining.append(action.name)
        if len(explaining) == 1:
            seen.append(explaining[0])
    return tuple(seen)


def recognize_from_observations(planner: Planner, goals: tuple[Goal, ...], state: Atoms,
                                history: tuple[Atoms, ...],
                                method: RecognitionMethod = RecognitionMethod.COST_DIFFERENCE) -> Recognition:
    """Algorithm 1 with a recogniser that reads the human's actions in place of
    the shortest plan (``[hirr] method``: Ramírez and Geffner's posterior, or
    one of the fast recognisers of :mod:`.heuristic_recognition`): the
    observations are the human's actions seen along ``history`` (the run up
    to ``state``), read from the run's first state, and the intention is the
    unique most likely goal; its plan is the cheapest from ``state``."""
    start = history[0] if history else state
    observations = observed_actions(planner.pddl, planner.human_actions, history)
    if method.heuristic:
        ranked = heuristic_recognition(planner.task_for(start, goals, observations), goals, start, observations, method)
    else:
        ranked = cost_difference_recognition(planner, goals, start, observations)
    plans = tuple(planner.shortest_plan(state, g) for g in goals)
    chosen = next((p for p in plans if p.goal == ranked.intention), None)
    if chosen is None or chosen.status is not PlanStatus.SOLVED:
        return Recognition(plans, None, ())
    return Recognition(plans, chosen.goal, chosen.plan)


@dataclass(frozen=True)
class Proposal:
    """What HIRR proposes: the robot does the human's next action, or tells it."""

    goal: str
    human_action: str
    robot_action: str
    communication: bool
    reaches_goal: bool
    result: Atoms
    human: str | None = None
    """Several humans: whose intention (a name, or ``ann+ben`` for a collective one)."""

    def activity(self) -> str:
        members = () if self.human is None else tuple(self.human.split(COLLECTIVE))
        words = _words(self.human_action, members)
        if self.human is None:
            if not self.communication:
                return f"{words} now"
            if self.reaches_goal:
                return f"tell the human they are ready to {words} for {self.goal.replace('_', ' ')}"
            return f"tell the human to {words}"
        # several humans: whom it is for; the action's words without its human's name (ann_take -> take)
        whom = _actor(self.human_action, members) or " and ".join(members)
        if not self.communication:
            return f"take over {whom}'s next step now: {words}"
        if self.reaches_goal:
            return f"tell {whom} they are ready to {words} for {self.goal.replace('_', ' ')}"
        return f"tell {whom} to {words}"


def _actor(action: str, members: tuple[str, ...]) -> str | None:
    """The member whose name the action's schema starts with (``ann_take``: ann)."""
    name = split_atom(action)[0]
    return next((m for m in members if name.startswith(m + "_")), None)


def _words(action: str, members: tuple[str, ...] = ()) -> str:
    name, args = split_atom(action)
    actor = _actor(action, members)
    if actor is not None:
        name = name[len(actor) + 1:]
    return " ".join([name, *args]).replace("_", " ")


def propose(pddl: PddlModel, robot_actions: tuple[str, ...], goals: tuple[Goal, ...], state: Atoms,
            recognition: Recognition, human: str | None = None) -> Proposal | None:
    if recognition.intention is None:
        return None
    action = recognition.next_action
    assert action is not None
    name, args = split_atom(action)
    try:
        ground = pddl.instance(name, args)
    except ValueError:
        ground = None
    if ground is None or not ground.applicable(state):
        raise ModelError("hirr", f"the planner's action {action} is not applicable in the state it was planned from")
    result = ground.apply(state)
    goal = next(g for g in goals if g.name == recognition.intention)
    communication = name not in robot_actions
    robot_action = f"tell({action})" if communication else action
    return Proposal(goal.name, action, robot_action, communication, goal.satisfied(result), result, human)


def hirr_opportunity(proposal: Proposal, state: Atoms, des_now: Fraction, des_result: Fraction,
                     change: DesChange) -> Opportunity:
    """Algorithm 3: the proposal as ``Opp_0`` under the temporarily modified Des."""
    benefit = change.increase(des_result)
    degree = min(ONE - change.decrease(des_now), benefit)
    return Opportunity(0, proposal.robot_action, state, 0, degree, benefit, source=Source.HIRR, human=proposal.human)
