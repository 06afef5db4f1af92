"""Breadth-first distances over the explicit state space of the human's
actions: an oracle for the planner's optimal plan lengths."""

from __future__ import annotations

from collections import deque


def bfs_plan_length(pddl, human_actions, state, goal, limit: int = 200_000):
    pddl_state = frozenset(a for a in state if a.split("(")[0] in pddl.predicates)
    actions = [g for name in human_actions for g in pddl.ground(name)]
    seen = {pddl_state}
    queue = deque([(pddl_state, 0)])
    while queue:
        s, d = queue.popleft()
        if goal.satisfied(s):
            return d
        for a in actions:
            if a.applicable(s):
                t = a.apply(s)
                if t not in seen:
                    seen.add(t)
                    if len(seen) > limit:
                        raise RuntimeError("state space too large for the BFS oracle")
                    queue.append((t, d + 1))
    return None
