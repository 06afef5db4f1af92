"""``proactive recognize``'s readable answer."""

from __future__ import annotations

from ..vocabulary import NO_INTENTION, count


def recognition_lines(result: dict) -> list[str]:
    lines = []
    if "posterior" in result:
        for goal, delta in result["cost_difference"].items():
            costs = result["costs"][goal]
            shown = "-" if delta is None else str(delta)
            bounds = result.get("cost_bounds", {}).get(goal, {})
            lines.append(f"{goal}: c(G,O) = {_cost(costs['with_observations'], bounds.get('with_observations'))}, "
                         f"c(G,not O) = {_cost(costs['without_observations'], bounds.get('without_observations'))}, "
                         f"delta = {shown}, P(G|O) = {result['posterior'][goal]}"
                         + ("" if result.get("cost_status", {}).get(goal, "exact") == "exact" else " (bounded)"))
        lines.append(f"most likely: {', '.join(result['most_likely']) or 'none'}")
        if "certainty" in result:
            lines.append(f"certainty: {result['certainty']} ({result['certainty_note']})")
    elif "scores" in result:
        unreachable = set(result["unreachable"])
        for goal, score in result["scores"].items():
            if goal in unreachable:
                detail = "unreachable"
            elif "landmarks" in result:
                marks = result["landmarks"][goal]
                detail = f"{marks['achieved']} of {marks['total']} landmarks achieved"
            else:
                detail = f"{result['observations_explained'][goal]} of {result['observations']} observations in its relaxed plan"
            lines.append(f"{goal}: score {score} ({detail})")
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


def _cost(value: int | None, bounds: list | None = None) -> str:
    shown = "inf" if value is None else str(value)
    if bounds is None or bounds[0] is None or bounds[0] == bounds[1]:
        return shown
    return f"{shown} in [{bounds[0]}, {_cost(bounds[1])}]"
