"""What ``proactive check`` prints: verdict lines, the counterexample table, and the same as JSON.

The JSON of a counterexample is the trace file (``--trace-out``), format
``proactive-logic/trace@2`` (``loop_start`` for a lasso, ``scope``);
``proactive graph --trace`` draws it.
"""

from __future__ import annotations

from ..pipeline.early import lookahead_words

from ..model.opportunity import Opportunity
from ..exact import format_decimal, format_degree
from ..model.system import DynamicSystem
from ..model.atoms import family
from ..model.naming import UNNAMED_LEGEND, name_unnamed
from ..vocabulary import NO_INTENTION, count
from .decisions import DEAD_END, DEAD_END_LEGEND, INTENTION_LEGEND, dead_end
from .table import fill, render, with_legend
from ..loop.check import Verdict
from ..loop.replay import Counterexample
from ..loop.trace import TRACE_FORMAT



def state_names(system: DynamicSystem, states) -> dict:
    """The names of ``states``: a named state's name, else ``u`` and digits of
    its atoms' digest (:mod:`~proactive_logic.model.naming`; the atoms are in the JSON)."""
    given = {s: system.name_of(s) for s in states}
    return name_unnamed(states, system.atoms, {s: n for s, n in given.items() if n is not None})


CHECKER_WORDS = {"asp": "clingo", "explicit": "the explicit checker", "storm": "Storm"}


def scope(v: Verdict) -> str:
    if v.bounded:
        until = f"traces of at most H = {v.length} steps (a bounded answer: longer traces are not looked at)"
    elif not v.whole_loop:
        why = "stopped at the violation" if not v.holds else "the formula was decided on every trace before its end"
        until = (f"every maximal trace, finite or infinite (explored on the fly, in product with the formula: "
                 f"{why}; the rest of the loop was not explored)")
    elif v.cyclic:
        until = "every maximal trace, finite or infinite (the loop has cycles: LTL on its lassos)"
    else:
        until = f"every maximal trace, to the end of the free-run (the loop is acyclic; the longest has {v.length} steps)"
    traces = "infinitely many traces" if v.cyclic else "traces not counted" if v.traces is None \
        else count(v.traces, "trace")
    plans = "" if v.plans is None else f", {count(v.plans, 'plan')} computed"
    explored = "loop explored" if v.bounded or v.checker != "explicit" else "loop explored in product"
    chosen = "" if v.chosen_because is None else f" ({v.chosen_because})"
    return (f"{traces}, {count(v.states, 'state')} ({v.decision_states:,} where the policy decides), "
            f"{until}; {explored} in {v.explore_seconds:.2f} s ({count(v.decision_states, 'state')} decided{plans}), "
            f"checked by {CHECKER_WORDS.get(v.checker, v.checker)}{chosen} in {v.search_seconds:.2f} s")


def verdict_words(v: Verdict) -> str:
    """``holds``, ``violated``, or ``holds for traces of at most H steps`` (a bounded answer)."""
    return f"{v.word} for traces of at most {v.length} steps" if v.bounded and v.holds else v.word


def verdict_line(v: Verdict, start: str, scenario=None, source: str | None = None) -> str:
    """The verdict, the formula, and what was checked (``source``: how the input is named)."""
    head = f"{verdict_words(v)}: {v.formula}"
    where = f"policy {v.policy}, {lookahead_words(scenario, v.policy, v.lookahead)}, from {start}"
    where = where if source is None else f"{source}, {where}"
    tail = "" if v.holds else "\n  the counterexample below has been replayed by the reference simulator"
    return fill(f"{head}\n  {where}: {scope(v)}{tail}")


def _choice(o: Opportunity | None) -> str:
    if o is None:
        return "-"
    if o.source == "hirr":
        return f"HIRR Opp_0, degree {format_decimal(o.degree)}"
    return f"Opp_{o.kind}, k = {o.k}, degree {format_decimal(o.degree)}"


def counterexample_table(system: DynamicSystem, cx: Counterexample) -> str:
    """Step, state, what the free-run changed, Des, Eq, (the intention), what the robot
    chose, why and what it changed, and which parts of the formula decide where."""
    rows = []
    lasso = cx.loop_start
    reasons: dict[int, list[str]] = {}
    for r in cx.reasons:
        reasons.setdefault(r.position, []).append(r.text())
    clock = system.clock_atom
    hidden = (lambda a: family(a) == clock) if clock is not None else (lambda a: False)

    def diff(added, removed) -> list[str]:
        return [f"+{a}" for a in sorted(added) if not hidden(a)] + [f"-{a}" for a in sorted(removed) if not hidden(a)]

    names = state_names(system, [step.state for step in cx.steps])
    unnamed = any(system.name_of(step.state) is None for step in cx.steps)
    dead_ends = False
    for step in cx.steps:
        turn = step.turn
        robot = [turn.activity]
        if dead_end(system, step.state):
            robot[0] += f" ({DEAD_END})"
            dead_ends = True
        if turn.chosen is not None:
            robot.append(f"[{turn.chosen.action}: {_choice(turn.chosen)}]")
        if step.heeded is False:
            robot.append("not heeded")
        robot.extend(diff(step.robot_added, step.robot_removed))
        obs = step.observation
        mark = " *" if lasso is not None and step.position == lasso else ""
        row = [f"{step.position}{mark}", names[step.state],
               "\n".join(diff(step.added, step.removed)) or ("(start)" if step.position == 0 else "-"),
               format_decimal(obs.des), format_decimal(obs.eq)]
        if cx.intentions:
            several = sorted(obs.intentions) if obs.intends is None and obs.intentions else None
            row.append("\n".join(f"{h}: {g}" for h, g in several) if several else obs.intends or NO_INTENTION)
        rows.append(row + ["\n".join(robot), "\n".join(reasons.get(step.position, []))])
    headers = ["step", "state", "free-run changed", "Des", "Eq"] + (["intention"] if cx.intentions else []) + \
              ["robot: choice, why, effect", "formula"]
    table = with_legend(render(headers, rows), INTENTION_LEGEND if cx.intentions else "", UNNAMED_LEGEND if unnamed else "",
                   "not heeded: the human ignored the robot's message" if any(s.heeded is False for s in cx.steps) else "",
                   DEAD_END_LEGEND if dead_ends else "",
                   f"*: the cycle starts here; after step {len(cx.steps) - 1} the free-run goes back to step {lasso}'s "
                   f"state" if lasso is not None else "")
    if lasso is not None:
        return (f"{table}\nthe trace is infinite, a lasso: steps 0-{lasso - 1} once, then steps {lasso}-"
                f"{len(cx.steps) - 1} forever" if lasso else
                f"{table}\nthe trace is infinite: steps 0-{len(cx.steps) - 1} repeat forever")
    return f"{table}\nthe trace ends at step {len(cx.steps) - 1} ({cx.ends_by})"


def opportunity_json(o: Opportunity | None) -> dict | None:
    if o is None:
        return None
    return {"source": o.source, "type": o.kind, "action": o.action, "k": o.k, "degree": format_degree(o.degree),
            "benefit": format_degree(o.benefit), "acts_in": o.acts_in}


def trace_json(system: DynamicSystem, v: Verdict, source: str, start: str) -> dict:
    cx = v.counterexample
    assert cx is not None
    steps = []
    shown = state_names(system, [step.state for step in cx.steps])
    for step in cx.steps:
        obs = step.observation
        steps.append({
            "step": step.position,
            "state": system.label(step.state),
            "name": system.name_of(step.state),
            "shown_as": shown[step.state],  # the name in check's table (an unnamed state's by its atoms)
            "atoms": sorted(system.atoms(step.state)),
            "added": sorted(step.added),
            "removed": sorted(step.removed),
            "robot_added": sorted(step.robot_added),
            "robot_removed": sorted(step.robot_removed),
            "des": format_degree(obs.des),
            "eq": format_degree(obs.eq),
            "intends": obs.intends,
            **({"intentions": {h: g for h, g in sorted(obs.intentions)}} if obs.intends is None and obs.intentions else {}),
            "chosen": opportunity_json(step.turn.chosen),
            "activity": step.turn.activity,
            "enacted": step.turn.enacted,
            "heeded": step.heeded,
            "outcome": system.label(step.outcome),
            "outcome_name": system.name_of(step.outcome),
            "outcome_atoms": sorted(system.atoms(step.outcome)),
        })
    return {
        "format": TRACE_FORMAT,
        "source": source,
        "start": start,
        "policy": v.policy,
        "lookahead": v.lookahead,
        "length": v.length,
        "horizon": v.length,  # the old spelling of "length", kept for readers of earlier output
        "scope": v.scope,
        "formula": str(v.formula),
        "ends_by": cx.ends_by,
        "loop_start": cx.loop_start,   # a lasso: after the last step the trace goes back to this step, forever
        "intentions_recognized": cx.intentions,
        "steps": steps,
        "reasons": [{"step": r.position, "formula": str(r.formula), "value": r.value, "note": r.note or None}
                    for r in cx.reasons],
    }


def verdict_json(system: DynamicSystem, v: Verdict, source: str, start: str) -> dict:
    return {
        "formula": str(v.formula),
        "policy": v.policy,
        "lookahead": v.lookahead,
        "length": v.length,
        "horizon": v.length,  # the old spelling of "length", kept for readers of earlier output
        "to_end_of_free_run": not v.bounded,
        "scope": v.scope,
        "cyclic": v.cyclic,
        "checker": v.checker,
        "checker_chosen_because": v.chosen_because,     # null: given by --checker
        "whole_loop": v.whole_loop,                     # false: explored on the fly until the formula was decided
        "verdict": v.word,
        "traces": v.traces,
        "states": v.states,
        "decision_states": v.decision_states,
        "seconds": round(v.seconds, 3),
        "explore_seconds": round(v.explore_seconds, 3),  # exploring the loop (deciding, planning)
        "search_seconds": round(v.search_seconds, 3),    # the checker's search
        "plans": v.plans,                                # HIRR's plans computed while exploring (null: none planned)
        "counterexample": None if v.holds else trace_json(system, v, source, start),
    }
