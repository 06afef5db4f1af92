"""``proactive synthesize``: values of Des rules (and e) for which a property
holds on every trace of the closed loop (:mod:`proactive_logic.synthesis.synthesizer`).

The witness is re-checked by ``proactive check`` itself -- the command's own
code, given ``--set`` with the witness's values, with the other checker and
check's own engine -- before it is printed; the command line that does it is
part of the answer.

Exit codes: 0 a witness was found (the region is decided everywhere, or
``--max-checks`` cut the search short after a witness); 1 no value in the
ranges works (proved: every value lies in a cut region, each with its
replayed counterexample); 4 ``--max-checks`` was reached with no witness
(undecided); 2, 3, 5 as for every command.
"""

from __future__ import annotations

import argparse
from fractions import Fraction
import contextlib
import io
import json
import shlex

from ..errors import ExitCode, InputError
from ..loop.check import check_vocabulary, mentions_intention
from ..loop.closed_loop import Policy, loop_of
from ..synthesis.region import essential
from ..synthesis.synthesizer import Synthesis, Synthesizer
from ..ltlf.syntax import parse
from ..pipeline.decision import Pipeline
from ..progress import Progress
from ..report.table import fill, terminal_width
from ..scenario.loading import load_scenario
from ..scenario.values import parameter, shown_value, value_range
from ..vocabulary import Checker, count
from .common import conventions_of, incomplete, lookahead_of, print_json, source_of, start_of


def _parameters(loaded, args: argparse.Namespace):
    scenario = loaded.scenario
    names = [n.strip() for text in args.vary for n in text.split(",")]
    if any(not n for n in names):
        raise InputError(None, "--vary", f"an empty rule name in {','.join(args.vary)!r}")
    parameters = [parameter(scenario, n, "--vary", lookahead=False) for n in names]
    if len({p.name for p in parameters}) != len(parameters):
        raise InputError(None, "--vary", "a rule is named twice")
    ranges = {}
    for text in args.range:
        p, lo, hi = value_range(scenario, text)
        if p not in parameters:
            raise InputError(None, "--range", f"{p.name} is not varied (add it to --vary)")
        if p in ranges:
            raise InputError(None, "--range", f"{p.name} has two ranges")
        ranges[p] = (lo, hi)
    return parameters, [ranges.get(p, (Fraction(0), Fraction(1))) for p in parameters]


def _check_argv(args: argparse.Namespace, values: dict, checker: str, lookahead: int) -> list[str]:
    argv = ["check", args.scenario if args.scenario is not None else "hiking", "--policy", args.policy,
            "--property", args.property, "-K", str(lookahead), "--checker", checker]
    argv += [a for name, v in values.items() for a in ("--set", f"{name}={shown_value(v)}")]
    if args.length is not None:
        argv += ["-H", str(args.length)]
    if args.state is not None:
        argv += ["--state", args.state]
    if getattr(args, "conventions", "default") != "default":
        argv += ["--conventions", args.conventions]
    return argv


def recheck(args: argparse.Namespace, values: dict, checker: str, lookahead: int) -> tuple[list[str], bool]:
    """``proactive check`` on the witness: its own parser and command, its answer read back."""
    from .arguments import build_parser
    from .check import cmd_check

    argv = _check_argv(args, values, checker, lookahead) + ["--json"]
    checked = build_parser().parse_args(argv)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        cmd_check(checked)
    return argv[:-1], json.loads(out.getvalue())["verdict"] == "holds"


def cmd_synthesize(args: argparse.Namespace) -> int:
    loaded = load_scenario(args.scenario)
    formula = parse(args.property)
    parameters, ranges = _parameters(loaded, args)
    lookahead = lookahead_of(loaded, args)
    start_name = start_of(loaded, args)
    conventions = conventions_of(args)
    pipeline = Pipeline(loaded.scenario, loaded.system, None, args.planner, args.planner_timeout)
    probe = loop_of(loaded, Policy(args.policy, lookahead), None, pipeline, mentions_intention(formula), conventions)
    check_vocabulary(formula, probe, (None, "--property"), args.property)
    synthesizer = Synthesizer(loaded, formula, args.policy, parameters, ranges, lookahead, args.length,
                              loaded.state(start_name), args.checker, conventions, pipeline.planners, args.solver_timeout)
    with Progress(1, "synthesize") as progress:
        def told(n: int, cell) -> None:
            point = ", ".join(f"{p.name} = {shown_value(v)}" for p, v in zip(parameters, cell.point))
            progress.working_on(f"{count(n, 'check')}: {point} {'holds' if cell.holds else 'violated'}")

        progress.working_on("the first check")
        result = synthesizer.run(args.max_checks, told)
        witness_check = None
        if result.witness is not None:
            progress.working_on("re-checking the witness with proactive check")
            used = result.cells[0].verdict.checker      # the one given, or the loop's default
            other = Checker.EXPLICIT if used == Checker.ASP else Checker.ASP
            values = {p.name: v for p, v in zip(parameters, result.witness)}
            argv, holds = recheck(args, values, other, lookahead)
            if not holds:
                raise AssertionError(f"synthesize: proactive check does not confirm the witness: {shlex.join(argv)}")
            witness_check = {"command": "proactive " + shlex.join(argv), "checker": str(other), "holds": True}
        progress.advance()
    document = synthesis_json(result, synthesizer, loaded.source, start_name, args.property, witness_check)
    if args.json:
        print_json(document)
    else:
        print(synthesis_text(result, document, source_of(args, loaded, args.scenario)))
    if result.status == "incomplete":
        found = "a witness was found and re-checked; " if result.witness is not None else "no witness yet; "
        return incomplete(f"stopped after {count(len(result.cells), 'closed-loop check')} (--max-checks "
                          f"{args.max_checks}): {found}the region printed is what holds so far, not all of it "
                          f"(raise --max-checks to decide it everywhere)")
    return ExitCode.OK if result.witness is not None else ExitCode.NEGATIVE


def _point(parameters, point) -> dict:
    return {p.name: shown_value(v) for p, v in zip(parameters, point)}


def synthesis_json(result: Synthesis, synthesizer: Synthesizer, source: str, start: str, text: str,
                   witness_check: dict | None) -> dict:
    ps = result.parameters
    holding = [{"point": _point(ps, c.point), "constraints": [a.text(synthesizer.names) for a in essential(synthesizer.region, synthesizer.variables, c.atoms)]}
               for c in result.holding]
    boxes = None if result.boxes is None else [
        {p.name: {"low": shown_value(b.low), "low_included": b.low_included, "high": shown_value(b.high),
                  "high_included": b.high_included} for p, b in zip(ps, box.bounds)} for box in result.boxes]
    violating = [c for c in result.cells if not c.holds]
    return {
        "scenario": source, "property": text, "policy": result.policy, "lookahead": result.lookahead, "start": start,
        "parameters": [{"name": p.name, "low": shown_value(lo), "high": shown_value(hi),
                        "value": shown_value(_current(synthesizer, p))} for p, (lo, hi) in zip(ps, result.ranges)],
        "status": result.status, "complete": result.status != "incomplete",
        "witness": None if result.witness is None else _point(ps, result.witness),
        "witness_check": witness_check,
        "region": {"boxes": boxes, "cells": holding, "note": result.region_note or None},
        "checks": len(result.cells), "holding_cells": len(holding), "violating_cells": len(violating),
        "counterexample_points": [_point(ps, c.point) for c in violating],
        "seconds": round(result.seconds, 3),
    }


def _current(synthesizer: Synthesizer, p):
    scenario = synthesizer.loaded.scenario
    if p.name == "e":
        return scenario.des_change.effect
    return next(r.value for r in scenario.desirability.rules if r.name == p.name)


def _interval(name: str, b: dict) -> str:
    left = "[" if b["low_included"] else "("
    right = "]" if b["high_included"] else ")"
    if b["low"] == b["high"]:
        return f"{name} = {b['low']}"
    return f"{name} in {left}{b['low']}, {b['high']}{right}"


def synthesis_text(result: Synthesis, document: dict, source: str) -> str:
    lines = [fill(f"{source}: {document['property']} (policy {result.policy}, K = {result.lookahead}, from "
                  f"{document['start']}), varying "
                  + ", ".join(f"{p['name']} in [{p['low']}, {p['high']}] (now {p['value']})" for p in document["parameters"]))]
    checks = f"{count(document['checks'], 'closed-loop check')}"
    if result.status == "infeasible":
        lines.append(fill(f"no value in the ranges works: every value lies in a region where a counterexample "
                          f"holds ({checks}, {count(document['violating_cells'], 'counterexample')}, each replayed)"))
        return "\n".join(lines)
    if result.witness is None:
        lines.append(fill(f"undecided: {result.region_note}"))
        return "\n".join(lines)
    lines.append(fill("witness: " + ", ".join(f"{k} = {v}" for k, v in document["witness"].items())
                      + ", re-checked by:"))
    lines.append(shell_lines(document["witness_check"]["command"], terminal_width(), "    "))
    region = document["region"]
    if region["boxes"] is not None:
        lines.append(f"the property holds exactly for ({checks}):")
        for box in region["boxes"]:
            lines.append("  " + " and ".join(_interval(name, b) for name, b in box.items()))
    else:
        exactly = "at least" if result.status == "incomplete" else "exactly"
        lines.append(fill(f"the property holds {exactly} in the union of these {count(len(region['cells']), 'region')} "
                          f"({checks}){'; ' + region['note'] if region['note'] and result.status != 'incomplete' else ''}:"))
        for cell in region["cells"]:
            lines.append("  " + (" and ".join(cell["constraints"]) or "everywhere in the ranges"))
    if result.status == "incomplete":
        lines.append(fill(f"incomplete: {result.region_note}"))
    return "\n".join(lines)


def shell_lines(command: str, width: int, indent: str) -> str:
    """A shell command fitted to ``width``: broken between its words with `` \\``
    continuations, so that it still runs when copied as it is shown."""
    words = shlex.split(command)
    lines, current = [], indent
    for word in (shlex.quote(w) for w in words):
        if current.strip() and len(current) + 1 + len(word) + 2 > width:
            lines.append(current + " \\")
            current = indent + "  "
        current += ("" if not current.strip() else " ") + word
    lines.append(current)
    return "\n".join(lines)
