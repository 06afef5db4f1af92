"""Ramírez & Geffner (2010) cost differences on a GroundTask.

One job: c(G,O) and c(G,¬O) for an ordered (gapped) observation sequence of
ground action names.  The compilation is done inside the search state (see
``search``): an observation counter k, advanced by executing the op named
O[k] (the compiled copy with the conditional effect explained_k ->
explained_{k+1}, applied whenever possible, so a plan embeds O iff the counter
reaches |O|).  c(G,O): goal G ∧ k=|O|; c(G,¬O): goal G ∧ k<|O|.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

from .grounded import GroundTask, PlanAnswer
from .search import solve


class BudgetExceeded(RuntimeError):
    """The node/time budget was hit before the cost was proved."""


@dataclass(frozen=True)
class CostDifference:
    """c(G,O), c(G,¬O) (None = infinite, proved) and their answers."""
    cost_with: int | None
    cost_without: int | None
    with_obs: PlanAnswer
    without_obs: PlanAnswer

    @property
    def delta(self) -> float:
        """c(G,O) - c(G,¬O) with inf arithmetic (nan if both infinite)."""
        a = float("inf") if self.cost_with is None else self.cost_with
        b = float("inf") if self.cost_without is None else self.cost_without
        return a - b


def _cost(ans: PlanAnswer) -> int | None:
    if ans.status == "budget":
        raise BudgetExceeded("search budget exceeded (%d nodes)" % ans.expanded)
    return ans.cost if ans.status == "solved" else None


def cost_with_observations(task: GroundTask, state: Iterable[str], goal_pos: Iterable[str],
                           goal_neg: Iterable[str], observations: Sequence[str],
                           node_budget: int = 2_000_000, time_budget: float = 60.0) -> PlanAnswer:
    """Cheapest plan reaching the goal that embeds ``observations`` in order."""
    return solve(task, state, goal_pos, goal_neg, tuple(observations), "obs",
                 node_budget, time_budget)


def cost_without_observations(task: GroundTask, state: Iterable[str], goal_pos: Iterable[str],
                              goal_neg: Iterable[str], observations: Sequence[str],
                              node_budget: int = 2_000_000,
                              time_budget: float = 60.0) -> PlanAnswer:
    """Cheapest plan reaching the goal that does NOT embed ``observations``."""
    return solve(task, state, goal_pos, goal_neg, tuple(observations), "not_obs",
                 node_budget, time_budget)


def cost_difference(task: GroundTask, state: Iterable[str], goal_pos: Iterable[str],
                    goal_neg: Iterable[str], observations: Sequence[str],
                    node_budget: int = 2_000_000, time_budget: float = 60.0) -> CostDifference:
    """(c(G,O), c(G,¬O)); raises BudgetExceeded when not proved in budget."""
    state = frozenset(state)
    w = cost_with_observations(task, state, goal_pos, goal_neg, observations,
                               node_budget, time_budget)
    wo = cost_without_observations(task, state, goal_pos, goal_neg, observations,
                                   node_budget, time_budget)
    return CostDifference(_cost(w), _cost(wo), w, wo)
