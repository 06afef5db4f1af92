"""What the commands print: the JSON contracts and the readable tables."""

from __future__ import annotations

import re


from ..model.opportunity import Evaluation, Opportunity
from ..pipeline.decision import Decision
from ..exact import format_decimal, format_degree
from ..scenario.loading import Loaded
from ..model.system import DynamicSystem
from ..pipeline.activity import activity, decision_activity, grouped_lines
from ..verify.reproduce import Cell
from ..vocabulary import COLLECTIVE, NO_INTENTION
from .table import render, with_legend

OPP_LEGEND = ("Opp_{3,4}(a, s, k) = d: opportunity types 3 and 4 of the robot's action a at this state s, "
              "with k steps of look-ahead, have degree d")
INTENTION_LEGEND = f"{NO_INTENTION}: no unique intention"
DEAD_END = "dead end: the free-run ends here"
DEAD_END_LEGEND = "a dead end has no future, so nothing can be inferred there"


def dead_end(system: DynamicSystem, state) -> bool:
    """The free-run ends at ``state``: it has no successor."""
    return not system.successors(state)


def _activity_or_rest(system: DynamicSystem, state, chosen: str | None) -> str:
    if chosen is not None:
        return chosen
    return f"- ({DEAD_END})" if dead_end(system, state) else "-"


def opp_legend(shown: str) -> str:
    """What ``Opp_{i,j}(a, s, k) = d`` means, told with the first one the table shows."""
    found = re.search(r"Opp_(\{[0-9,]+\}|[0-9])\(\s*([^,]+?),\s*s,\s*([0-9]+)\)\s*=\s*([0-9./]+)", shown)
    if found is None:
        return OPP_LEGEND if "Opp_" in shown else ""
    types = found.group(1).strip("{}").split(",")
    which = f"type {types[0]}" if len(types) == 1 else "types " + ", ".join(types[:-1]) + f" and {types[-1]}"
    action, k, d = " ".join(found.group(2).split()), found.group(3), found.group(4)
    return (f"Opp_{found.group(1)}({action}, s, {k}) = {d}: the opportunity of {which} for the robot's action "
            f"{action} at this state s, with {k} step{'s' if k != '1' else ''} of look-ahead, has degree {d}")


def any_legend(shown: str) -> str:
    """What ``name(any)`` means, told with the schemes the table shows so."""
    names = sorted(set(re.findall(r"([A-Za-z_][\w]*)\(\s*any\)", shown)))
    if not names:
        return ""
    return "; ".join(f"{n}(any): every instance of {n} alike" for n in names)


def help_legend(shown: str) -> str:
    """The early mode's ``hirr(goal)``: what it stands for, told with the goals the table shows."""
    goals = sorted(set(re.findall(r"hirr\(\s*([^),\s]+)\s*\)", shown)))
    if not goals:
        return ""
    return (f"{', '.join(f'hirr({g})' for g in goals)}: the early mode's help with the recognised plan "
            f"({', '.join(goals)}), the robot taking over or telling the plan's step k steps ahead, on the "
            f"intention-aware system (its opportunities in the HIRR column, the schemes' in EqM's; "
            f"docs/early-integration.md)")


def _legend(system: DynamicSystem, states, rows: list[list[str]], intention: bool) -> tuple[str, ...]:
    """The legend of the notation the ``rows`` use (and only that), told with what they show."""
    shown = "\n".join(cell for row in rows for cell in row)
    return (opp_legend(shown), any_legend(shown), help_legend(shown),
            INTENTION_LEGEND if intention and f"\n{NO_INTENTION}\n" in f"\n{shown}\n" else "",
            DEAD_END_LEGEND if any(dead_end(system, s) for s in states) else "")


def opportunity_json(o: Opportunity, with_source: bool = False) -> dict:
    body = {"type": o.kind, "action": o.action, "k": o.k, "degree": format_degree(o.degree)}
    if o.human is not None:         # several humans: whom a HIRR opportunity serves
        body["human"] = o.human
    return {"source": o.source, **body} if with_source else body


def evaluation_json(system: DynamicSystem, ev: Evaluation, engine: str) -> dict:
    return {
        "state": system.label(ev.state),
        "lookahead": ev.lookahead,
        "horizon": ev.lookahead,  # the old spelling of "lookahead", kept for readers of earlier output
        "engine": engine,
        "eq": format_degree(ev.eq),
        "opportunities": [opportunity_json(o) for o in ev.opportunities],
        "chosen": opportunity_json(ev.chosen) if ev.chosen else None,
    }


def intention_json(decision: Decision) -> dict | None:
    return _recognition_json(decision.recognition)


def _recognition_json(rec) -> dict | None:
    if rec is None or rec.intention is None:
        return None
    return {"goal": rec.intention, "plan": list(rec.plan), "plan_lengths": rec.plan_lengths}


def intentions_json(decision: Decision, scenario) -> dict[str, dict | None]:
    """Several humans: each human's intention (null where none is recognised, or
    HIRR did not run); a collective one is each member's, with ``"collective"``,
    the members."""
    out: dict[str, dict | None] = {h.name: None for h in scenario.humans}
    for party, rec in decision.recognitions.items():
        members = list(decision.members.get(party, ()))
        body = _recognition_json(rec)
        if body is not None and len(members) > 1:
            body["collective"] = members
        for member in members:
            out[member] = body
    return out


def hirr_lines(system: DynamicSystem, opportunities: tuple[Opportunity, ...]) -> list[str]:
    """The HIRR opportunities as the tables write them, each naming whom it serves (several humans)."""
    lines = []
    for human in dict.fromkeys(o.human for o in opportunities):
        mine = tuple(o for o in opportunities if o.human == human)
        suffix = "" if human is None else f" [{' and '.join(human.split(COLLECTIVE))}]"
        lines.extend(line + suffix for line in grouped_lines(system, mine))
    return lines


def _intention_cell(d: Decision) -> str:
    if d.recognition is not None or not d.recognitions:
        rec = d.recognition
        return rec.intention if rec and rec.intention else NO_INTENTION
    return "\n".join(f"{h}: {g or NO_INTENTION}" for h, g in d.intentions().items())


def step_json(system: DynamicSystem, label: str, decision: Decision) -> dict:
    chosen = None
    if decision.chosen is not None:
        chosen = {**opportunity_json(decision.chosen, True), "activity": decision_activity(system, decision, decision.chosen)}
    return {
        "label": label,
        "atoms": sorted(system.atoms(decision.state)),
        "des": format_degree(system.des(decision.state)),
        "eq": format_degree(decision.eq),
        **({"intentions": intentions_json(decision, system.scenario)} if system.several_humans
           else {"intention": intention_json(decision)}),
        **({"lookahead": decision.lookahead} if decision.mode == "early" else {}),
        "opportunities": [opportunity_json(o, True) for o in decision.opportunities],
        "chosen": chosen,
    }


# -- readable ----------------------------------------------------------------------
def decision_table(loaded: Loaded, decisions: list[tuple[str, Decision]]) -> str:
    """The paper's tables: state, intention, opportunities by source, activity chosen."""
    system = loaded.system
    mode = decisions[0][1].mode if decisions else "eqm"
    headers = ["state", "Des"]
    if mode != "hirr":
        headers.append("Eq")
    varying = mode == "early" and len({d.lookahead for _, d in decisions}) > 1
    if varying:
        headers.append("K")
    if mode != "eqm":
        headers += ["intention", "HIRR"]
    if mode != "hirr":
        headers.append("EqM")
    headers.append("activity chosen")
    rows = []
    for label, d in decisions:
        row = [label, format_decimal(system.des(d.state))]
        if mode != "hirr":
            row.append(format_decimal(d.eq))
        if varying:
            row.append(str(d.lookahead))
        if mode != "eqm":
            row.append(_intention_cell(d))
            hirr = tuple(o for o in d.opportunities if o.source == "hirr")
            row.append("\n".join(hirr_lines(system, hirr)) or "-")
        if mode != "hirr":
            eqm = tuple(o for o in d.opportunities if o.source == "eqm")
            row.append("\n".join(grouped_lines(system, eqm)) or "-")
        row.append(_activity_or_rest(system, d.state, decision_activity(system, d, d.chosen) if d.chosen else None))
        rows.append(row)
    return with_legend(render(headers, rows), *_legend(system, [d.state for _, d in decisions], rows, mode != "eqm"))


def evaluation_table(loaded: Loaded, evaluations: list[tuple[str, Evaluation]]) -> str:
    system = loaded.system
    rows = []
    for label, ev in evaluations:
        chosen = _activity_or_rest(system, ev.state, activity(system, ev.chosen) if ev.chosen else None)
        rows.append(
            [
                label,
                format_decimal(system.des(ev.state)),
                format_decimal(ev.eq),
                "\n".join(grouped_lines(system, ev.opportunities)) or "-",
                chosen,
            ]
        )
    return with_legend(render(["state", "Des", "Eq", "opportunities inferred", "activity chosen"], rows),
                       *_legend(system, [ev.state for _, ev in evaluations], rows, False))


def reproduction_table(cells: list[Cell]) -> str:
    rows = [[c.table, c.row, c.column, c.paper, c.computed, "yes" if c.match else "NO"] for c in cells]
    shown = "\n".join(c.computed for c in cells)
    return with_legend(render(["table", "row", "column", "paper", "computed", "match"], rows),
                       opp_legend(shown), any_legend(shown), f"? in the paper's tables: no intention ({NO_INTENTION} here)",
                       "[eqm: ...] or [hirr: ...]: which system proposed the opportunity chosen")
