"""``proactive recognize``'s readable answer."""

from __future__ import annotations

from ..vocabulary import NO_INTENTION, count


def recognition_lines(result: dict) -> list[str]:
    lines = []
    if "posterior" in result:
        for goal, delta in result["cost_difference"].items():
            costs = result["costs"][goal]
            shown = "-" if delta is None else str(delta)
            lines.append(f"{goal}: c(G,O) = {_cost(costs['with_observations'])}, "
                         f"c(G,not O) = {_cost(costs['without_observations'])}, delta = {shown}, "
                         f"P(G|O) = {result['posterior'][goal]}")
        lines.append(f"most likely: {', '.join(result['most_likely']) or 'none'}")
    else:
        for goal, length in result["plan_lengths"].items():
            cost = result["plan_costs"][goal]
            shown = "unsolvable" if length is None else count(length, "action") + ("" if cost == length else f", cost {cost}")
            lines.append(f"{goal}: {shown}")
    lines.append(f"intention: {result['intention'] or NO_INTENTION}")
    if result.get("plan") and result["intention"]:
        lines.append(f"plan: {' '.join(result['plan']) or '(empty)'}")
        lines.append(f"next action: {result['next_action']}")
    return lines


def _cost(value: int | None) -> str:
    return "inf" if value is None else str(value)
