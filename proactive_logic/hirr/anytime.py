"""Cost-difference recognition within a deadline: exact costs where the searches
finish, proved bounds where they do not.

One job: schedule the 2 |goals| searches of Ramírez and Geffner's cost
difference, c(G, O) and c(G, not O), into one total time (``recognize
--deadline``), and say for each cost what is known of it, a
:class:`CostBound`.  Rounds, each over every query not yet exact, in the
goals' order, each query given an equal share of the round's time.  First,
for each goal, its cheapest plan with the observations aside, c(G)
(the in-process search, then Fast Downward's A* with LM-cut): both costs
are at least c(G), and the one whose condition that plan meets -- it embeds
the observations, or it does not -- is exactly c(G), so one search settles
half of the goal's question.  (Before any search, every cost has the lower
bound the delete relaxation proves at once, :func:`relaxation_bound`.)  Then,
over the costs not yet exact:

1. Fast Downward's A* with LM-cut on the task with the observations
   compiled in (:mod:`.compiled_observations`): a cheapest plan, or cut
   short the last f-layer reached, a lower bound (LM-cut is admissible);
2. Fast Downward's greedy best-first search with FF: a plan fast, whose cost
   is an upper bound;
3. A* with LM-cut again, with all the time left.

A task with conditional effects (which LM-cut and the compilation do not
take) has the in-process search only (:mod:`.search`): c(G), each cost with
a node budget (:data:`FIRST_ROUND_NODES`; cut short, its frontier proves a
lower bound: breadth-first the next depth, Dijkstra and A* the last value
taken from the queue), then exact searches with the time left.  Each round
may use its share of the time left when it begins (:data:`PLAIN_SHARE`,
:data:`OPTIMAL_SHARE`, ...).  A bound is proved, never
guessed: the lower bound is admissible, the upper bound a plan's cost.
Every cost has a bound before the first search; only a deadline that ends
before the task is grounded leaves none (the caller answers incomplete, exit 4).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Sequence

from ..errors import SolverError
from ..model.system import Atoms, Goal
from . import compiled_observations
from .cost_difference import cost_with_observations, cost_without_observations
from .atom_text import normalize_atom
from .grounded import GroundTask, PlanAnswer
from ..vocabulary import PlanStatus
from .landmarks import facts_of, hmax
from .search import optimal_plan

FIRST_ROUND_NODES = 5_000
"""The node budget of the in-process search in the first round: small tasks end
there, exact; on larger ones (logistics with 2,748 ground actions: about 0.5 s
per 1,000 states) its time share cuts it first, and Fast Downward does the rest."""
FIRST_ROUND_SHARE = 0.3
"""The part of the time left that the first round may use."""
PLAIN_SHARE = 0.3
"""The part of the time left that Fast Downward's cheapest plans to each goal,
observations aside, may use (each gives one of the goal's two costs exactly)."""
OPTIMAL_SHARE = 0.5
"""The part of the time left for a first optimal search of each cost still open."""
UPPER_BOUND_SHARE = 0.3
"""The part of the time left that the second round (plans for upper bounds) may use."""
MIN_SLICE = 0.3
"""The least time a Fast Downward run is given (it reads the task first); a query
that would get less waits for the next round's time."""


@dataclass(frozen=True)
class CostBound:
    """What is known of one cost: ``lower <= cost <= upper``.

    ``lower`` ``None``: proved infinite (no such plan; exact).  ``upper``
    ``None``: no plan found.  Exact when the two meet or no plan exists."""

    lower: int | None
    upper: int | None

    @classmethod
    def exact_value(cls, cost: int | None) -> "CostBound":
        return cls(cost, cost)

    @property
    def exact(self) -> bool:
        return self.lower is None or self.lower == self.upper

    @property
    def estimate(self) -> int | None:
        """The value the posterior uses: the exact cost, else the best plan found,
        else the lower bound (``None``: infinite)."""
        if self.exact:
            return self.lower
        return self.upper if self.upper is not None else self.lower

    @property
    def least(self) -> int | None:
        """The smallest the cost can be (``None``: infinite)."""
        return self.lower

    @property
    def most(self) -> int | None:
        """The largest the cost can be (``None``: infinite, or not bounded above)."""
        return self.lower if self.lower is None else self.upper

    def improved(self, answer: PlanAnswer) -> "CostBound":
        """This bound with what ``answer`` proves added."""
        if answer.status == "solved":
            return CostBound.exact_value(answer.cost)
        if answer.status == "unsolvable":
            return CostBound(None, None)
        lower = max(v for v in (self.lower, answer.lower, 0) if v is not None)
        upper = min((v for v in (self.upper, answer.upper) if v is not None), default=None)
        if upper is not None and lower > upper:
            lower = upper  # cannot happen with proved bounds; a plan's cost is the stronger fact
        return CostBound(lower, upper)

    def to_json(self) -> list:
        return [self.lower, self.upper] if self.lower is not None else [None, None]


@dataclass(frozen=True)
class Deadline:
    """A total time (``recognize --deadline``) and the ``time.monotonic()`` instant it ends."""

    seconds: float
    at: float

    @classmethod
    def after(cls, seconds: float, start: float | None = None) -> "Deadline":
        return cls(seconds, (time.monotonic() if start is None else start) + seconds)

    def left(self) -> float:
        return self.at - time.monotonic()


@dataclass(frozen=True)
class Query:
    goal: Goal
    must: bool                   # c(G, O); else c(G, not O)
    task: GroundTask


def bounds(queries: Sequence[Query], state: Atoms, observations: Sequence[str], deadline: Deadline,
           on_round: Callable[[str], None] | None = None, cap: float | None = None) -> list[CostBound | None]:
    """Each query's bound by ``deadline``, ``None`` for a query no round reached
    (see the module text); ``cap``: the most one search may take (``--planner-timeout``)."""
    found: list[CostBound | None] = [None] * len(queries)
    observed = tuple(observations)

    def open_(i: int) -> bool:
        return found[i] is None or not found[i].exact

    def record(i: int, answer: PlanAnswer) -> None:
        found[i] = (found[i] or CostBound(0, None)).improved(answer)

    def search(q: Query, seconds: float, engine: str, plain: bool = False,
               strategy: str = compiled_observations.OPTIMAL, budget: int = FIRST_ROUND_NODES) -> PlanAnswer:
        """c(G) (``plain``), else the query's cost, by the in-process search or Fast Downward."""
        pos = frozenset(l.atom for l in q.goal.literals if l.positive)
        neg = frozenset(l.atom for l in q.goal.literals if not l.positive)
        seconds = max(seconds, 0.0)
        if engine == IN_PROCESS:
            if plain:
                return optimal_plan(q.task, state, pos, neg, budget, seconds)
            cost = cost_with_observations if q.must else cost_without_observations
            return cost(q.task, state, pos, neg, observed, budget, seconds)
        try:
            return compiled_observations.solve_query(q.task, state, pos, neg, () if plain else observed,
                                                     plain or q.must, seconds, strategy)
        except (RuntimeError, OSError) as error:
            raise SolverError(f"planner fast-downward (goal {q.goal.name}"
                              + (")" if plain else ", observations compiled)"), f"failed: {error}") from None

    def through_plain(engine: str) -> Callable[[list[int], float], None]:
        def run(ids: list[int], seconds: float) -> None:
            answer = search(queries[ids[0]], seconds, engine, plain=True)
            for i in ids:
                record(i, _through_plain(answer, queries[i].must, observed))
        return run

    def each(engine: str, **options) -> Callable[[list[int], float], None]:
        def run(ids: list[int], seconds: float) -> None:
            for i in ids:
                record(i, search(queries[i], seconds, engine, **options))
        return run

    for i, q in enumerate(queries):  # at once, for every cost: what the relaxation proves
        found[i] = relaxation_bound(q, state, observed)
    goals: dict[str, list[int]] = {}
    for i, q in enumerate(queries):
        goals.setdefault(q.goal.name, []).append(i)
    fd_ok = [not q.task.conditional for q in queries]  # LM-cut and the compilation take no conditional effects
    def open_queries(fast_downward: bool) -> Callable[[], list[list[int]]]:
        return lambda: [[i] for i in range(len(queries)) if open_(i) and fd_ok[i] == fast_downward]

    rounds = (
        ("cheapest plans, in-process", FIRST_ROUND_SHARE / 2, False,
         lambda: [ids for ids in goals.values() if any(map(open_, ids)) and not fd_ok[ids[0]]],
         through_plain(IN_PROCESS)),
        ("cheapest plans, Fast Downward", PLAIN_SHARE, True,
         lambda: [ids for ids in goals.values() if any(map(open_, ids)) and fd_ok[ids[0]]], through_plain(FAST)),
        ("in-process search", FIRST_ROUND_SHARE, False, open_queries(False), each(IN_PROCESS)),
        ("optimal searches", OPTIMAL_SHARE, True, open_queries(True), each(FAST)),
        ("plans for upper bounds", UPPER_BOUND_SHARE, True, open_queries(True),
         each(FAST, strategy=compiled_observations.SATISFICING)),
        ("optimal searches, the time left", 1.0, True, open_queries(True), each(FAST)),
        ("optimal searches, in-process", 1.0, False, open_queries(False), each(IN_PROCESS, budget=2 ** 62)),
    )
    for name, share, external, items, run in rounds:
        _share_out(name, share, external, items(), run, deadline, cap, on_round)
    return found


IN_PROCESS, FAST = "in-process", "fast-downward"


def _share_out(name: str, share: float, external: bool, items: list, run: Callable[[list[int], float], None],
               deadline: Deadline, cap: float | None, on_round: Callable[[str], None] | None) -> None:
    """One round: ``share`` of the time left, an equal part of what remains to each
    item in turn (at least :data:`MIN_SLICE` for a Fast Downward run, ``external``)."""
    if not items:
        return
    if on_round is not None:
        on_round(name)
    end = min(time.monotonic() + share * max(deadline.left(), 0.0), deadline.at)
    for position, item in enumerate(items):
        left = end - time.monotonic()
        if left <= 0:
            return
        seconds = left / (len(items) - position)
        if external:  # a Fast Downward run may take its limit and the kill margin: both inside the deadline
            seconds = min(max(seconds, MIN_SLICE), left - compiled_observations.KILL_MARGIN)
            if seconds < MIN_SLICE / 2:
                return
        run(item, seconds if cap is None else min(seconds, cap))


def relaxation_bound(q: Query, state: Atoms, observations: Sequence[str]) -> CostBound:
    """A lower bound for every cost at once, from the delete relaxation: h^max of
    the goal's atoms (a negative goal literal is left out: fewer conditions, a
    lower bound still) and, for c(G, O), the cheapest way to do each observed
    action; a goal atom the relaxation does not reach makes both costs
    infinite, exactly, and so does an observation no action produces for c(G, O)."""
    task = q.task
    if not q.must and not observations:
        return CostBound(None, None)  # every plan embeds the empty sequence
    goal = task.goal_indices([l.atom for l in q.goal.literals if l.positive],
                             [l.atom for l in q.goal.literals if not l.positive], frozenset(state))
    if goal is None:
        return CostBound(None, None)
    key = ("h^max", frozenset(state))  # one relaxation per task and state, for every goal
    costs = task.compiled.get(key)
    if costs is None:
        costs = task.compiled[key] = hmax(task, facts_of(task, task.state_indices(state)))
    reached = [costs[i] for i in goal[0]]
    if any(c is None for c in reached):
        return CostBound(None, None)
    lower = max(reached, default=0)
    if q.must:
        cheapest = [min((task.actions[k].cost for k in ops), default=None) for ops in task.observed_ops(observations)]
        if any(c is None for c in cheapest):
            return CostBound(None, None)
        lower = max(lower, sum(cheapest))
    return CostBound(lower, None)


def embeds(plan: Sequence[str], observations: Sequence[str]) -> bool:
    """Whether the observed action names occur in ``plan`` in order (with gaps)."""
    k = 0
    for step in plan:
        if k < len(observations) and normalize_atom(step) == normalize_atom(observations[k]):
            k += 1
    return k == len(observations)


def _through_plain(answer: PlanAnswer, must: bool, observations: Sequence[str]) -> PlanAnswer:
    """What the cheapest plan to the goal, c(G), proves of c(G, O) (``must``) or
    c(G, not O): both are at least c(G), and the one whose condition the plan
    meets (it embeds the observations, or not) is exactly c(G).  No plan at
    all: both are infinite (and c(G, not O) is, whatever c(G), when O is empty)."""
    if answer.status == "unsolvable" or (not must and not observations):  # every plan embeds no observations
        return PlanAnswer(PlanStatus.UNSOLVABLE, None, None, answer.expanded, answer.seconds)
    if answer.status == "solved":
        if embeds(answer.plan, observations) == must:
            return answer
        return PlanAnswer(PlanStatus.BUDGET, None, None, answer.expanded, answer.seconds, answer.cost)
    return PlanAnswer(PlanStatus.BUDGET, None, None, answer.expanded, answer.seconds, answer.lower)
