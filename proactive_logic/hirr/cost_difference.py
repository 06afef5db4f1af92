"""Ramírez & Geffner (2010): the two costs of a cost difference on a GroundTask
(:mod:`.posterior` turns them into the posterior).

One job: c(G,O) and c(G,¬O) for an ordered (gapped) observation sequence of
ground action names.  The compilation is done inside the search state (see
``search``): an observation counter k, advanced by executing the op named
O[k] (the compiled copy with the conditional effect explained_k ->
explained_{k+1}, applied whenever possible, so a plan embeds O iff the counter
reaches |O|).  c(G,O): goal G ∧ k=|O|; c(G,¬O): goal G ∧ k<|O|.
"""
from __future__ import annotations

from typing import Iterable, Sequence

from .grounded import GroundTask, PlanAnswer
from .search import solve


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
