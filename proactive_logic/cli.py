"""The ``proactive`` command.  Exit codes: see :mod:`proactive_logic.errors`."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import sys
from typing import Sequence

from . import __version__
from .eqm import ReferenceEngine
from .errors import ExitCode, InputError, ProactiveError
from .io.explicit_json import dumps_explicit_system
from .io.files import check_writable, write_atomically
from .loading import Loaded, load, load_scenario
from .conventions import NAMED as CONVENTIONS
from .crosscheck import crosscheck
from .engines import ENGINE_NAMES, make_engine, prepare
from .pipeline import MODES, Pipeline
from .progress import Progress
from .table import render
from .planner import DEFAULT_PLANNER, DEFAULT_TIMEOUT
from .recognize import recognize_files
from .report import decision_table, evaluation_json, evaluation_table, step_json
from .reproduce import reproduce, reproduction_table
from .loop.closed_loop import POLICIES
from .picture.draw import FORMATS as GRAPH_FORMATS
from .resources import builtin_scenario
from .scenario.system import ScenarioSystem, explicit_slice

ENGINES = ("reference", "asp", "smt")

EXIT_CODES_HELP = """exit codes:
  0   success
  1   a check answered no (mismatch, violated property)
  2   bad input (malformed file, unknown name, value out of range, bad arguments)
  3   a planner or solver failed
  4   a planner or solver timed out
  70  internal error
"""


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(ExitCode.BAD_INPUT, f"{self.prog}: error: {message} (see --help)\n")


def _horizon(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def _engine(loaded: Loaded, args: argparse.Namespace):
    name = args.engine
    if name == "asp" and getattr(args, "asp_encoding", "explicit") == "factored":
        name = "asp-factored"
    return make_engine(name, loaded.system, _conventions(args), timeout=getattr(args, "solver_timeout", None))


def _conventions(args: argparse.Namespace):
    return CONVENTIONS[getattr(args, "conventions", "default")]


def cmd_opps(args: argparse.Namespace) -> int:
    loaded = load(args.system)
    horizon = loaded.horizon if args.horizon is None else args.horizon
    engine = _engine(loaded, args)
    states = loaded.all_states() if args.all_states else [loaded.state(args.state)]
    prepare(engine, states, horizon)
    evaluations = [engine.evaluate(s, horizon) for s in states]
    if args.json:
        objects = [evaluation_json(loaded.system, ev, engine.name) for ev in evaluations]
        _print_json({"states": objects} if args.all_states else objects[0])
    else:
        print(f"{loaded.source}: K = {horizon}, engine {engine.name}")
        print(evaluation_table(loaded, [(loaded.system.label(ev.state), ev) for ev in evaluations]))
    return ExitCode.OK


def _pipeline(loaded: Loaded, args: argparse.Namespace, engine=None) -> Pipeline:
    assert loaded.scenario is not None and isinstance(loaded.system, ScenarioSystem)
    return Pipeline(loaded.scenario, loaded.system, engine or _engine(loaded, args), args.planner, args.planner_timeout)


def cmd_run(args: argparse.Namespace) -> int:
    loaded = load_scenario(args.scenario)
    scenario = loaded.scenario
    assert scenario is not None
    horizon = loaded.horizon if args.horizon is None else args.horizon
    pipeline = _pipeline(loaded, args)
    modes = [args.mode] if args.mode else list(MODES)
    documents = []
    for mode in modes:
        run = scenario.run(args.run, mode)
        steps = [(label, pipeline.decide(loaded.state(label), mode, horizon)) for label in run.states]
        if args.json:
            documents.append(
                {"scenario": scenario.name, "mode": mode, "steps": [step_json(loaded.system, l, d) for l, d in steps]}
            )
        else:
            print(f"{scenario.name}: mode {mode}, run {run.label}, K = {horizon}")
            print(decision_table(loaded, steps))
            print()
    if args.json:
        _print_json(documents[0] if args.mode else {"scenario": scenario.name, "modes": documents})
    return ExitCode.OK


def cmd_recognize(args: argparse.Namespace) -> int:
    result = recognize_files(args.domain, args.problem, args.goals, args.observations, args.planner, args.planner_timeout)
    if args.json:
        _print_json(result)
    else:
        for goal, length in result["plan_lengths"].items():
            print(f"{goal}: {'unsolvable' if length is None else f'{length} action(s)'}")
        print(f"intention: {result['intention'] or 'none'}")
        if result["intention"]:
            print(f"plan: {' '.join(result['plan']) or '(empty)'}")
            print(f"next action: {result['next_action']}")
    return ExitCode.OK


def cmd_reproduce(args: argparse.Namespace) -> int:
    loaded = load_scenario(args.scenario)
    pipeline = _pipeline(loaded, args)
    cells = reproduce(loaded, pipeline)
    if args.json:
        _print_json({"cells": [c.to_json() for c in cells], "mismatches": sum(not c.match for c in cells)})
    else:
        print(reproduction_table(cells))
        bad = sum(not c.match for c in cells)
        print(f"{len(cells)} cells compared, {bad} mismatch(es)")
    return ExitCode.OK if all(c.match for c in cells) else ExitCode.NEGATIVE


def cmd_crosscheck(args: argparse.Namespace) -> int:
    loaded = load(args.system)
    horizon = loaded.horizon if args.horizon is None else args.horizon
    names = args.engines.split(",") if args.engines else (
        ["reference", "asp", "asp-factored", "smt"] if loaded.scenario is not None else ["reference", "asp", "smt"])
    engines = [make_engine(n.strip(), loaded.system, _conventions(args), timeout=args.solver_timeout) for n in names]
    states = loaded.all_states()
    with Progress(len(states), "crosscheck") as progress:
        report = crosscheck(loaded.system, engines, states, horizon, progress)
    if args.json:
        _print_json(report.to_json())
    else:
        print(f"{loaded.source}: K = {horizon}, engines {', '.join(report.engines)}")
        print(f"{report.states} states, {report.quantities} quantities (every Opp_i(a, s, k), Eq and the choice), "
              f"{report.values} values compared: {len(report.mismatches)} mismatch(es)")
        if report.mismatches:
            rows = [[m.state, m.action or "-", m.kind, "-" if m.k is None else str(m.k),
                     "\n".join(f"{e}: {v}" for e, v in m.values.items())] for m in report.mismatches]
            print(render(["state", "action", "type", "k", "values"], rows))
    return ExitCode.NEGATIVE if report.mismatches else ExitCode.OK


def cmd_check(args: argparse.Namespace) -> int:
    from .loop.check import check, check_vocabulary, mentions_intention
    from .loop.closed_loop import POLICIES, Policy, loop_of
    from .loop.properties import PROPERTIES_FILE, read_properties
    from .loop.report import trace_json, verdict_json, verdict_line, counterexample_table
    from .ltlf.syntax import parse

    loaded = load(args.system if args.system is not None else builtin_scenario())
    for option, value in (("--trace-out", args.trace_out), ("--facts-out", args.facts_out), ("--lookahead", args.lookahead),
                          ("--horizon", args.horizon), ("--state", args.state)):
        if value is not None and args.all:
            raise InputError(None, option, "works with one --property; with --all each expectation sets its own "
                                           "(lookahead, horizon, start in the properties file)")
    for output in (args.trace_out, args.facts_out):
        if output is not None and output != "-":
            check_writable(output)
    if args.property is not None and args.policy is None:
        raise InputError(None, "--policy", "give the policy whose loop --property is checked on")
    system = loaded.system
    engine = _engine(loaded, args)
    pipeline = _pipeline(loaded, args, engine) if loaded.scenario is not None else None  # one engine serves both

    def loop_for(policy: str, lookahead: int | None, formula):
        K = loaded.horizon if lookahead is None else lookahead
        return loop_of(loaded, Policy(policy, K), engine, pipeline, mentions_intention(formula), _conventions(args))

    if args.property is not None:
        start_name = _start(loaded, args)
        start = loaded.state(start_name)
        formula = parse(args.property)
        loop = loop_for(args.policy, args.lookahead, formula)
        check_vocabulary(formula, loop, (None, "--property"), args.property)
        verdict = check(loop, start, formula, args.horizon, args.checker, args.solver_timeout, show_progress=True)
        if args.facts_out:
            from .loop.asp_check import loop_facts
            from .loop.graph import explore

            facts, _, den = loop_facts(explore(loop, start, args.horizon), formula)
            H = verdict.horizon
            _write(args.facts_out, f"% proactive-logic loop facts for encodings/asp/loop.lp: {formula}\n"
                                   f"% policy {verdict.policy}, K = {verdict.lookahead}, from {start_name}; "
                                   f"values over den = {den}\n"
                                   f"% run: python -m proactive_logic.loop.asp_check {args.facts_out} {H}\n" + facts)
        if args.trace_out and not verdict.holds:
            _write(args.trace_out, json.dumps(trace_json(system, verdict, loaded.source, start_name), indent=2) + "\n")
        if args.json:
            _print_json(verdict_json(system, verdict, loaded.source, start_name))
        else:
            print(verdict_line(verdict, start_name))
            if verdict.counterexample is not None:
                print(counterexample_table(system, verdict.counterexample))
        if args.trace_out and verdict.holds:
            print(f"no counterexample; {args.trace_out} not written", file=sys.stderr)
        return ExitCode.OK if verdict.holds else ExitCode.NEGATIVE

    if args.properties:
        file = Path(args.properties)
    elif loaded.scenario is not None:
        file = loaded.scenario.directory / PROPERTIES_FILE
    else:
        raise InputError(loaded.source, "--properties", "an explicit system has no scenario directory: give --properties FILE")
    properties = read_properties(file)
    initial = loaded.scenario.initial if loaded.scenario else None
    jobs = []
    for prop in properties:
        for e in prop.expectations:
            if args.policy is None or e.policy == args.policy:
                place = prop.place.replace(".formula", ".expect")
                if e.start is None and initial is None:
                    raise InputError(str(file), place, "give start: this system has no initial state")
                try:
                    loaded.state(e.start or initial)
                except InputError as error:
                    raise InputError(str(file), place, error.problem) from None
                loop = loop_for(e.policy, e.lookahead, prop.formula)
                check_vocabulary(prop.formula, loop, (str(file), prop.place), prop.text)
                jobs.append((prop, e, loop))
    if not jobs:
        raise InputError(str(file), None, f"no expected outcome for policy {args.policy}")
    rows, records, ok = [], [], True
    with Progress(len(jobs), "check --all") as progress:
        for prop, e, loop in jobs:
            progress.working_on(f"{prop.name} ({e.policy})")
            here = e.start if e.start is not None else initial
            verdict = check(loop, loaded.state(here), prop.formula, e.horizon, args.checker, args.solver_timeout)
            progress.advance()
            good = verdict.word == e.outcome
            ok = ok and good
            records.append({"property": prop.name, "says": prop.says, "expected": e.outcome, "as_expected": good,
                            "start": here, **verdict_json(system, verdict, loaded.source, here)})
            rows.append([prop.name, verdict.policy, here, str(verdict.lookahead), str(verdict.horizon),
                         verdict.word + ("" if good else f" (EXPECTED {e.outcome.upper()})"), str(verdict.traces),
                         str(verdict.states), f"{verdict.seconds:.2f} s"])
    if args.json:
        _print_json({"source": loaded.source, "properties": str(file), "checks": records,
                     "all_as_expected": ok})
    else:
        print(f"{file}: {len(properties)} properties, {len(records)} checks")
        print(render(["property", "policy", "from", "K", "H", "verdict", "traces", "states", "time"], rows))
        print("all as expected" if ok else "NOT ALL AS EXPECTED")
    return ExitCode.OK if ok else ExitCode.NEGATIVE


def cmd_graph(args: argparse.Namespace) -> int:
    from .picture.draw import render
    from .picture.scene import build_scene, run_overlay, trace_overlay

    fmt = args.format or Path(args.output).suffix.lstrip(".").lower()
    if fmt not in GRAPH_FORMATS:
        raise InputError(args.output, None, f"cannot tell the format from the name; give --format ({', '.join(GRAPH_FORMATS)}) "
                                            f"or a name ending in .svg, .png or .dot")
    if args.run and args.trace:
        raise InputError(None, "--trace", "draw either an observed run (--run) or a trace (--trace), not both")
    if args.state and (args.run or args.trace):
        raise InputError(None, "--state", "a run or a trace starts where it starts; --state is for the free-run alone")
    check_writable(args.output)
    loaded = load(args.system if args.system is not None else builtin_scenario())
    system = loaded.system
    name = loaded.scenario.name if loaded.scenario else Path(loaded.source).stem
    overlay, overlay_title = [], None
    if args.run:
        if loaded.scenario is None:
            raise InputError(loaded.source, "--run", "observed runs are a scenario's; this is an explicit system")
        run = loaded.scenario.run(args.run)
        horizon = loaded.horizon if args.horizon is None else args.horizon
        overlay = run_overlay(loaded, _pipeline(loaded, args), run, horizon)
        overlay_title = f"observed run {run.label}" + (f", the robot's choices in mode {run.mode} (K = {horizon})"
                                                       if run.mode else "")
        title = f"{name}: observed run {run.label}"
    elif args.trace:
        overlay, overlay_title = trace_overlay(args.trace, system)
        title = f"{name}: counterexample trace"
    else:
        title = f"{name}: the free-run from {_start(loaded, args)}"
    start = overlay[0].state if overlay else loaded.state(_start(loaded, args))
    scene = build_scene(system, start, title, overlay, overlay_title)
    write_atomically(args.output, render(scene, fmt))
    print(f"wrote {args.output} ({fmt}, {len(scene.nodes)} states, {len(scene.edges)} edges)", file=sys.stderr)
    return ExitCode.OK


def cmd_export_facts(args: argparse.Namespace) -> int:
    from .asp_engine import explicit_facts, factored_facts

    loaded = load(args.system)
    horizon = loaded.horizon if args.horizon is None else args.horizon
    system = loaded.system
    d = system.des_denominator()
    if args.encoding == "factored":
        if not isinstance(system, ScenarioSystem):
            raise InputError(loaded.source, None, "the factored encoding needs a scenario directory")
        if args.state is None:
            raise InputError(None, "--state", "the factored encoding evaluates one state: give --state")
        facts = factored_facts(system, loaded.state(args.state))
        programs = "encodings/asp/factored.lp encodings/asp/eqm.lp"
    else:
        if isinstance(system, ScenarioSystem):
            assert loaded.scenario is not None
            named = {system.state_named(n): n for n in loaded.scenario.states}
            roots = [loaded.state(args.state)] if args.state else list(named)
            system = explicit_slice(system, roots, horizon, named)
            current = [named[r] for r in roots]
        else:
            current = [args.state] if args.state else list(system.states)
            if args.state:
                loaded.state(args.state)
        facts = explicit_facts(system, current, d)  # scaled by the whole model's denominator, as the header says
        programs = "encodings/asp/eqm.lp"
    header = (f"% proactive-logic facts for {programs}, from {loaded.source}\n"
              f"% run: python -m clingo {programs} {args.output} -c horizon={horizon} -c den={d}\n")
    text = header + facts
    _write(args.output, text)
    return ExitCode.OK


def _prove_one(t, args: argparse.Namespace, rows: list, records: list) -> None:
    """One theorem of ``proactive prove``: its row and its JSON record."""
    from .prover import Refuted, Unknown, prove

    out_dir = Path(args.output_dir)
    try:
        proof = prove(t, args.bound, args.horizon, out_dir, args.solver_timeout)
        outcome, scope, z3_answer, cvc5_answer, seconds, file = "proved", proof.scope, "unsat", "unsat", proof.seconds, None
    except Refuted as refuted:
        outcome, scope, z3_answer, cvc5_answer, seconds, file = "refuted", refuted.scope, "sat", "sat", refuted.seconds, str(refuted.file)
    except Unknown as unknown:
        answers = ("unknown", "-") if unknown.solver == "z3" else ("-", "unknown")
        outcome, scope, (z3_answer, cvc5_answer), seconds, file = "unknown", f"N = {args.bound}, K <= {args.horizon}", answers, 0.0, str(unknown.file)
    good = outcome == t.expected
    records.append({"theorem": t.name, "statement": t.statement, "conventions": t.conventions.name, "scope": scope,
                    "z3": z3_answer, "cvc5": cvc5_answer, "outcome": outcome, "expected": t.expected,
                    "as_expected": good, "seconds": round(seconds, 3),
                    "counterexample": file if outcome == "refuted" else None,
                    "query": file if outcome == "unknown" else None, "note": t.note})
    rows.append([t.name, scope, z3_answer, cvc5_answer, f"{seconds:.1f} s",
                 outcome + ("" if good else f" (EXPECTED {t.expected.upper()})") + (f"\n{file}" if file else "")])


def cmd_prove(args: argparse.Namespace) -> int:
    from .proofs.catalogue import CATALOGUE

    theorems = CATALOGUE
    if args.theorem:
        theorems = [t for t in CATALOGUE if t.name == args.theorem]
        if not theorems:
            raise InputError(None, "--theorem", f"unknown theorem {args.theorem!r} (see proactive prove --list)")
    if args.list:
        for t in CATALOGUE:
            print(f"{t.name}: {t.statement} [{t.conventions.name}; expected {t.expected}]")
        return ExitCode.OK
    rows, records = [], []
    with Progress(len(theorems), "prove") as progress:
        for t in theorems:
            progress.working_on(t.name)
            _prove_one(t, args, rows, records)
            progress.advance()
    ok = all(r["as_expected"] for r in records)
    if args.json:
        _print_json({"bound": args.bound, "horizon": args.horizon, "theorems": records, "all_as_expected": ok})
    else:
        print(render(["theorem", "scope", "z3", "cvc5", "time", "outcome"], rows))
        print(f"{len(records)} theorems, {'all as expected' if ok else 'NOT ALL AS EXPECTED'}")
    return ExitCode.OK if ok else ExitCode.NEGATIVE


def cmd_export(args: argparse.Namespace) -> int:
    loaded = load_scenario(args.scenario)
    system = loaded.system
    assert isinstance(system, ScenarioSystem) and loaded.scenario is not None
    horizon = loaded.horizon if args.horizon is None else args.horizon
    roots = [system.state_named(n) for n in loaded.scenario.states]
    names = {system.state_named(n): n for n in loaded.scenario.states}
    text = dumps_explicit_system(explicit_slice(system, roots, horizon, names))
    _write(args.output, text)
    return ExitCode.OK


def _write(output: str, text: str) -> None:
    """An output file, or standard output for ``-``."""
    if output == "-":
        sys.stdout.write(text)
    else:
        write_atomically(output, text)
        print(f"wrote {output}", file=sys.stderr)


def _print_json(data: object) -> None:
    print(json.dumps(data, indent=2))


EXAMPLES = {
    "opps": ["proactive opps examples/hiking --state s2.0", "proactive opps examples/hiking --all-states --horizon 1 --json"],
    "run": ["proactive run", "proactive run examples/hiking --mode eqm --json", "proactive run examples/hiking --mode hirr"],
    "recognize": [
        "proactive recognize --domain examples/breakfast/domain.pddl --problem examples/breakfast/problem.pddl "
        "--goals examples/breakfast/goals.txt --observations examples/breakfast/observations.txt --json"
    ],
    "reproduce": ["proactive reproduce"],
    "crosscheck": ["proactive crosscheck examples/hiking", "proactive crosscheck examples/hiking --engines reference,smt --json"],
    "export-facts": ["proactive export-facts examples/hiking -o hiking-facts.lp",
                     "proactive export-facts examples/hiking --encoding factored --state s2.0 -o s20.lp"],
    "export": ["proactive export examples/hiking -o hiking.json"],
    "graph": [
        "proactive graph -o hiking.svg",
        "proactive graph examples/hiking --run table4 -o table4.png",
        "proactive graph examples/hiking --format dot -o hiking.dot",
    ],
    "check": [
        "proactive check --policy eqm --property '!(!did(warn) U (outside(user) & current_weather(hail)))'",
        "proactive check examples/hiking --policy none --property 'G !(outside(user) & current_weather(hail))' "
        "--trace-out hail.json   # violated: exit 1",
        "proactive check examples/hiking --policy eqm --lookahead 1 --horizon 3 --property 'G des >= 0.5' --json",
        "proactive check examples/hiking --all --checker explicit",
    ],
    "prove": ["proactive prove --theorem k-zero-is-opp0", "proactive prove --theorem desirable-state-in-equilibrium --json"],
}
"""The examples shown by each subcommand's --help (a test runs every one; ``# exit N``
marks an example whose answer is another exit code than 0)."""


def _subcommand(sub, name: str, help: str, description: str) -> argparse.ArgumentParser:
    epilog = "examples:\n" + "".join(f"  {line}\n" for line in EXAMPLES[name]) + "\n" + EXIT_CODES_HELP
    return sub.add_parser(
        name, help=help, description=description, epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter
    )


def _horizon_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--horizon", type=_horizon, metavar="K", help="look-ahead K (default: the system's own)")


def _planner_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--planner", default=DEFAULT_PLANNER, metavar="NAME",
                   help=f"unified-planning engine for the human's plans (default: {DEFAULT_PLANNER}, A* with LM-cut)")
    p.add_argument("--planner-timeout", type=_seconds, default=DEFAULT_TIMEOUT, metavar="SECONDS",
                   help=f"time limit of one planner call (default: {DEFAULT_TIMEOUT:g})")


def _positive(text: str) -> int:
    value = _horizon(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def _scenario_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", metavar="SCENARIO", nargs="?", help="scenario directory (default: built-in hiking)")


def _system_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("system", metavar="SCENARIO", nargs="?",
                   help="scenario directory or explicit-system JSON (default: built-in hiking)")


def _start_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--state", metavar="S", help="the start state (default: the scenario's initial state)")


def _start(loaded: Loaded, args: argparse.Namespace) -> str:
    """The start state's name: --state, else the scenario's initial state."""
    name = args.state or (loaded.scenario.initial if loaded.scenario else None)
    if name is None:
        raise InputError(loaded.source, "--state", "give the start state with --state (this system has no initial state)")
    loaded.state(name)
    return name


def _json_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print JSON")


def _conventions_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--conventions", choices=sorted(CONVENTIONS), default="default",
                   help="default (sup/inf of {} = 0, dead ends have no future), inf-empty-one (inf {} = 1) "
                        "or stutter (a dead end loops on itself); see README")


def _solver_timeout(p: argparse.ArgumentParser) -> None:
    p.add_argument("--solver-timeout", type=_seconds, metavar="SECONDS", help="time limit of one solver call (default: none)")


def _engine_and_json(p: argparse.ArgumentParser) -> None:
    p.add_argument("--engine", choices=ENGINES, default="reference", help="which engine computes (default: reference)")
    p.add_argument("--asp-encoding", choices=("explicit", "factored"), default="explicit",
                   help="with --engine asp: the explicit or the factored encoding (scenarios only)")
    _conventions_option(p)
    _solver_timeout(p)
    _json_option(p)


def _evaluation_options(p: argparse.ArgumentParser) -> None:
    _horizon_option(p)
    _engine_and_json(p)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="proactive",
        description="Proactive robots by human intention recognition and equilibrium maintenance, computed exactly.",
        epilog=EXIT_CODES_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"proactive-logic {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    p = _subcommand(
        sub, "opps", "opportunities, Eq and EqM's choice at a state",
        "Every inferred opportunity Opp_i(a, s, k) > 0, Eq(s, K) and the chosen one.",
    )
    p.add_argument("system", metavar="SYSTEM", help="explicit-system JSON file or scenario directory")
    which = p.add_mutually_exclusive_group(required=True)
    which.add_argument("--state", metavar="S", help="the state to evaluate (a scenario's named state)")
    which.add_argument("--all-states", action="store_true", help="every state (a scenario's named states)")
    _evaluation_options(p)
    p.set_defaults(func=cmd_opps)

    p = _subcommand(
        sub, "run", "the pipeline at each state of an observed run (the paper's tables)",
        "For each labelled state of an observed run: the opportunities inferred and the activity chosen.",
    )
    _scenario_argument(p)
    p.add_argument("--mode", choices=MODES, help="which proactive system to run (default: all three)")
    p.add_argument("--run", metavar="LABEL", help="which observed run (default: the mode's run, else the first)")
    _evaluation_options(p)
    _planner_options(p)
    p.set_defaults(func=cmd_run)

    p = _subcommand(
        sub, "recognize", "human intention recognition on any STRIPS-style PDDL domain",
        "The shortest plan to each goal (Fast Downward, optimal), the intention and the next action.",
    )
    p.add_argument("--domain", required=True, metavar="D.pddl")
    p.add_argument("--problem", required=True, metavar="P.pddl", help="its initial state is used; its :goal is ignored")
    p.add_argument("--goals", required=True, metavar="GOALS", help="one goal per line, e.g. (and (taken bread) (taken butter))")
    p.add_argument("--observations", metavar="OBS", help="ground actions, one per line, applied from the initial state")
    _json_option(p)
    _planner_options(p)
    p.set_defaults(func=cmd_recognize)

    p = _subcommand(
        sub, "reproduce", "the paper's Tables 2, 3 and 4 beside the computed ones",
        "Every cell of the paper's tables (paper_tables.toml in the scenario) beside the computed value.",
    )
    _scenario_argument(p)
    _engine_and_json(p)
    _planner_options(p)
    p.set_defaults(func=cmd_reproduce)

    p = _subcommand(
        sub, "crosscheck", "every EqM value by every engine, compared",
        "Every Opp_i(a, s, k), Eq(s, K) and the chosen opportunity at every state, by each engine; exit 1 on any mismatch.",
    )
    p.add_argument("system", metavar="SYSTEM_OR_SCENARIO", help="explicit-system JSON file or scenario directory")
    p.add_argument("--engines", metavar="LIST",
                   help=f"comma-separated, first is the baseline (default: reference,asp,smt; scenarios also asp-factored); "
                        f"from {', '.join(ENGINE_NAMES)}")
    _horizon_option(p)
    _conventions_option(p)
    _solver_timeout(p)
    _json_option(p)
    p.set_defaults(func=cmd_crosscheck)

    p = _subcommand(
        sub, "check", "LTLf properties of the closed loop, checked on every trace, with counterexamples",
        "Whether a property holds on every trace of the closed loop (policy, free-run, the human ignoring "
        "messages) from the start state, up to the horizon; a violation comes with a counterexample trace, "
        "replayed by the reference simulator. The language and the loop: docs/properties.md.",
    )
    _system_argument(p)
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--property", metavar="FORMULA", help="an LTLf formula, e.g. 'G (outside(user) -> warned(user))'")
    what.add_argument("--all", action="store_true",
                      help="every property of the properties file, each against its expected outcomes; exit 1 if one differs")
    p.add_argument("--policy", choices=POLICIES, help="none, hirr, eqm or integrated (with --all: only this one)")
    p.add_argument("--properties", metavar="FILE", help="with --all: the file (default: SCENARIO/properties.toml)")
    p.add_argument("--horizon", type=_horizon, metavar="H",
                   help="traces of at most H steps (default: to the end of the free-run; the loop must then be acyclic)")
    p.add_argument("-K", "--lookahead", type=_horizon, metavar="K", help="EqM's look-ahead K (default: the scenario's)")
    _start_option(p)
    p.add_argument("--checker", choices=("asp", "explicit"), default="asp",
                   help="asp: clingo, incremental (default); explicit: the Python checker")
    p.add_argument("--trace-out", metavar="FILE", help="write the counterexample as JSON (proactive-logic/trace@1)")
    p.add_argument("--facts-out", metavar="FILE",
                   help="write the loop and the formula as facts for encodings/asp/loop.lp, "
                        "to run with clingo alone (see encodings/README.md)")
    p.add_argument("--engine", choices=ENGINES, default="reference",
                   help="which engine computes EqM's choices (default: reference; the replay always uses reference)")
    p.add_argument("--asp-encoding", choices=("explicit", "factored"), default="explicit", help=argparse.SUPPRESS)
    _conventions_option(p)
    _solver_timeout(p)
    _json_option(p)
    _planner_options(p)
    p.set_defaults(func=cmd_check)

    p = _subcommand(
        sub, "graph", "draw the state graph (the paper's Figure 3), with a run or a trace over it",
        "States as nodes (name, distinguishing atoms, Des on one red-to-green scale), free-run transitions "
        "as arrows, laid out by time step; optionally an observed run (--run) or a counterexample trace of "
        "proactive check (--trace) drawn over it, with the robot's actions on the edges.",
    )
    _system_argument(p)
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="FILE.svg, FILE.png or FILE.dot")
    p.add_argument("--format", choices=GRAPH_FORMATS, help="default: from the file name")
    p.add_argument("--run", metavar="LABEL", help="draw this observed run over the free-run")
    p.add_argument("--trace", metavar="FILE", help="draw this trace (proactive check --trace-out) over the free-run")
    _start_option(p)
    _horizon_option(p)
    p.add_argument("--engine", choices=ENGINES, default="reference", help=argparse.SUPPRESS)
    p.add_argument("--asp-encoding", choices=("explicit", "factored"), default="explicit", help=argparse.SUPPRESS)
    _planner_options(p)
    p.set_defaults(func=cmd_graph)

    p = _subcommand(
        sub, "export-facts", "write ASP facts for the plain clingo executable (see encodings/README.md)",
        "Write the system as facts for encodings/asp/eqm.lp (explicit) or factored.lp + eqm.lp (factored).",
    )
    p.add_argument("system", metavar="SYSTEM", help="explicit-system JSON file or scenario directory")
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="output file ('-' for standard output)")
    p.add_argument("--encoding", choices=("explicit", "factored"), default="explicit")
    p.add_argument("--state", metavar="S", help="the state to evaluate (default: all; required for factored)")
    _horizon_option(p)
    p.set_defaults(func=cmd_export_facts)

    p = _subcommand(
        sub, "prove", "the theorem catalogue, proved by z3 and cvc5 or refuted with a counterexample",
        "Every theorem of proofs/catalogue.py for every system up to the bound; exit 0 only when every outcome is the expected one.",
    )
    p.add_argument("--theorem", metavar="NAME", help="one theorem (default: all)")
    p.add_argument("--list", action="store_true", help="list the theorems and stop")
    p.add_argument("--bound", type=_positive, default=4, metavar="N", help="systems of up to N states (default: 4)")
    p.add_argument("--horizon", type=_horizon, default=3, metavar="K", help="look-aheads up to K (default: 3)")
    p.add_argument("--output-dir", default="proofs-out", metavar="DIR",
                   help="where counterexamples (.json) and unknown queries (.smt2) go (default: proofs-out)")
    _solver_timeout(p)
    _json_option(p)
    p.set_defaults(func=cmd_prove)

    p = _subcommand(
        sub, "export", "write a scenario's compiled system as explicit-system JSON",
        "Write the states EqM needs at the scenario's named states (look-ahead K) as explicit-system JSON.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="scenario directory")
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="output file ('-' for standard output)")
    _horizon_option(p)
    p.set_defaults(func=cmd_export)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as done:  # --help, --version, or a usage error (already printed)
        return int(done.code or 0)
    if args.command is None:
        parser.print_help()
        return ExitCode.BAD_INPUT
    try:
        return int(args.func(args))
    except ProactiveError as error:
        print(f"proactive: {error}", file=sys.stderr)
        return int(error.exit_code)
    except KeyboardInterrupt:
        print("proactive: interrupted", file=sys.stderr)
        return int(ExitCode.INTERRUPTED)
    except BrokenPipeError:
        return int(ExitCode.OK)
    except Exception as error:  # a bug: one line, unless debugging
        if os.environ.get("PROACTIVE_DEBUG"):
            raise
        print(f"proactive: internal error: {type(error).__name__}: {error} (set PROACTIVE_DEBUG=1 for a traceback)", file=sys.stderr)
        return int(ExitCode.INTERNAL)
