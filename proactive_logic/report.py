"""What the commands print: the JSON contracts and the readable tables."""

from __future__ import annotations

from collections import defaultdict

from .eqm import Evaluation, Opportunity
from .pipeline import Decision
from .exact import format_decimal, format_degree
from .loading import Loaded
from .model import DynamicSystem
from .scenario.system import ScenarioSystem
from .table import render


def opportunity_json(o: Opportunity, with_source: bool = False) -> dict:
    body = {"type": o.kind, "action": o.action, "k": o.k, "degree": format_degree(o.degree)}
    return {"source": o.source, **body} if with_source else body


def evaluation_json(system: DynamicSystem, ev: Evaluation, engine: str) -> dict:
    return {
        "state": system.label(ev.state),
        "horizon": ev.horizon,
        "engine": engine,
        "eq": format_degree(ev.eq),
        "opportunities": [opportunity_json(o) for o in ev.opportunities],
        "chosen": opportunity_json(ev.chosen) if ev.chosen else None,
    }


def intention_json(decision: Decision) -> dict | None:
    rec = decision.recognition
    if rec is None or rec.intention is None:
        return None
    return {"goal": rec.intention, "plan": list(rec.plan), "plan_lengths": rec.plan_lengths}


def step_json(system: DynamicSystem, label: str, decision: Decision) -> dict:
    chosen = None
    if decision.chosen is not None:
        chosen = {**opportunity_json(decision.chosen, True), "activity": decision_activity(system, decision, decision.chosen)}
    return {
        "label": label,
        "atoms": sorted(system.atoms(decision.state)),
        "des": format_degree(system.des(decision.state)),
        "eq": format_degree(decision.eq),
        "intention": intention_json(decision),
        "opportunities": [opportunity_json(o, True) for o in decision.opportunities],
        "chosen": chosen,
    }


def decision_activity(system: DynamicSystem, decision: Decision, o: Opportunity) -> str:
    if o.source == "hirr" and decision.proposal is not None:
        return decision.proposal.activity()
    return activity(system, o)


# -- readable ----------------------------------------------------------------------
def scheme_name(system: DynamicSystem, action: str) -> str:
    if isinstance(system, ScenarioSystem):
        return system.scheme_of(action).scheme
    return action.partition("(")[0]


def activity(system: DynamicSystem, o: Opportunity) -> str:
    """What the robot does, in words: "clean the dishes now", "warn ..., effect seen in 2 steps"."""
    text = o.action
    if isinstance(system, ScenarioSystem):
        ground = system.scheme_of(o.action)
        spec = next(s for s in system.scenario.schemes if s.name == ground.scheme)
        params = [p.name for p in system.scenario.pddl.actions[spec.action].parameters]
        values = {p: v.replace("_", " ") for p, v in zip(params, ground.pddl.args)}
        try:
            text = spec.describe.format(**values)
        except (KeyError, IndexError, ValueError):
            text = spec.describe
    steps = f"{o.k} step" + ("s" if o.k != 1 else "")
    if o.kind == 0 or o.k == 0:
        return f"{text} now"
    if o.acts_in:
        return f"{text} in {steps}"
    return f"{text} now, effect seen in {steps}"


def grouped_lines(system: DynamicSystem, opportunities: tuple[Opportunity, ...]) -> list[str]:
    """Paper-style lines: ``Opp_{3,4}(clean, s, 1) = 0.4``; ground instances of
    one scheme with identical rows are shown as ``scheme(any)``."""
    instances: dict[str, set[str]] = defaultdict(set)
    for action in system.actions:
        instances[scheme_name(system, action)].add(action)
    by_row: dict[tuple, set[str]] = defaultdict(set)
    for o in opportunities:
        by_row[(o.kind, o.k, o.degree, scheme_name(system, o.action))].add(o.action)
    shown: dict[tuple, set[int]] = defaultdict(set)
    for (kind, k, degree, scheme), actions in by_row.items():
        if len(instances[scheme]) > 1 and actions == instances[scheme]:
            shown[(f"{scheme}(any)", k, degree)].add(kind)
        else:
            for action in actions:
                shown[(action, k, degree)].add(kind)
    lines = []
    for (action, k, degree), kinds in sorted(shown.items(), key=lambda item: (-item[0][2], min(item[1]), item[0][1], item[0][0])):
        types = ",".join(str(t) for t in sorted(kinds))
        label = f"Opp_{types}" if len(kinds) == 1 else f"Opp_{{{types}}}"
        lines.append(f"{label}({action}, s, {k}) = {format_decimal(degree)}")
    return lines


def decision_table(loaded: Loaded, decisions: list[tuple[str, Decision]]) -> str:
    """The paper's tables: state, intention, opportunities by source, activity chosen."""
    system = loaded.system
    mode = decisions[0][1].mode if decisions else "eqm"
    headers = ["state", "Des"]
    if mode != "hirr":
        headers.append("Eq")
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
        if mode != "eqm":
            rec = d.recognition
            row.append(rec.intention if rec and rec.intention else "?")
            hirr = [o for o in d.opportunities if o.source == "hirr"]
            row.append("\n".join(f"Opp_0({o.action}, s, 0) = {format_decimal(o.degree)}" for o in hirr) or "-")
        if mode != "hirr":
            eqm = tuple(o for o in d.opportunities if o.source == "eqm")
            row.append("\n".join(grouped_lines(system, eqm)) or "-")
        row.append(decision_activity(system, d, d.chosen) if d.chosen else "-")
        rows.append(row)
    return render(headers, rows)


def evaluation_table(loaded: Loaded, evaluations: list[tuple[str, Evaluation]]) -> str:
    system = loaded.system
    rows = []
    for label, ev in evaluations:
        chosen = activity(system, ev.chosen) if ev.chosen else "-"
        rows.append(
            [
                label,
                format_decimal(system.des(ev.state)),
                format_decimal(ev.eq),
                "\n".join(grouped_lines(system, ev.opportunities)) or "-",
                chosen,
            ]
        )
    return render(["state", "Des", "Eq", "opportunities inferred", "activity chosen"], rows)
