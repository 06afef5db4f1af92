"""``proactive check``: one property (``--property``) or every expectation of
a properties file (``--all``), each checked on the closed loop."""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path

from ..errors import ExitCode, InputError, one_line
from ..io.files import check_writable, distinct_outputs
from ..io.resources import DEFAULT_SCENARIO, builtin_scenario, resolve
from ..loop.check import check, check_vocabulary, mentions_intention
from ..loop.closed_loop import ClosedLoop, Policy, loop_of
from ..loop.properties import PROPERTIES_FILE, Expectation, Property, read_properties
from ..ltlf.syntax import parse
from ..progress import Progress
from ..report.loop import counterexample_table, trace_json, verdict_json, verdict_line
from ..report.table import fill, render, with_legend
from ..report.table import verdict as as_expected
from ..scenario.loading import Loaded, load
from ..vocabulary import PolicyName, count
from .common import answer, hint_path, note_free_run_only_goals, shown, source_of, conventions_of, with_settings, engine_of, pipeline_of, print_json, start_of, write_output


@dataclass(frozen=True)
class Job:
    """One expectation of a properties file, with the loop it is checked on."""

    prop: Property
    expectation: Expectation
    start: str
    loop: ClosedLoop


class Loops:
    """The closed loops of one loaded system: one engine and one pipeline serve every policy, and
    one loop each (policy, K, whether intentions are observed) serves every property: its turns
    are decided once for all the checks of ``--all``."""

    def __init__(self, loaded: Loaded, args: argparse.Namespace) -> None:
        self.loaded, self.args = loaded, args
        self.engine = engine_of(loaded, args)
        self.pipeline = pipeline_of(loaded, args, self.engine) if loaded.scenario is not None else None
        self._loops: dict[tuple, ClosedLoop] = {}

    def of(self, policy: str, lookahead: int | None, formula) -> ClosedLoop:
        K = self.loaded.lookahead if lookahead is None else lookahead
        key = (policy, K, mentions_intention(formula))
        found = self._loops.get(key)
        if found is None:
            found = self._loops[key] = loop_of(self.loaded, Policy(policy, K), self.engine, self.pipeline, key[2],
                                               conventions_of(self.args))
        return found


def cmd_check(args: argparse.Namespace) -> int:
    loaded = with_settings(load(args.system if args.system is not None else builtin_scenario()), args)
    for option, value in (("--trace-out", args.trace_out), ("--facts-out", args.facts_out), ("--lookahead", args.lookahead),
                          ("--length", args.length), ("--state", args.state)):
        if value is not None and args.all:
            raise InputError(None, option, "works with one --property; with --all each expectation sets its own "
                                           "(lookahead, length, start in the properties file)")
    outputs = [o for o in (args.trace_out, args.facts_out) if o is not None and o != "-"]
    for output in outputs:
        check_writable(output)
    distinct_outputs(outputs)
    if (args.property is not None or args.query is not None) and args.policy is None:
        raise InputError(None, "--policy", f"give the policy whose loop {'--property' if args.property else '--query'} "
                                           f"is checked on")
    loops = Loops(loaded, args)
    if args.all or (args.policy is not None and Policy(PolicyName(args.policy), 0).uses_hirr):
        note_free_run_only_goals(loaded)
    from ..loop.queries import looks_like_query

    if args.property is not None and looks_like_query(args.property):   # P>=0.99 [ ... ] given as a property
        args.query, args.property = args.property, None
    if args.query is not None:
        from .query import check_query

        return check_query(loaded, loops, args)
    if args.property is not None:
        return _check_one(loaded, loops, args)
    return _check_all(loaded, loops, args)


def _check_one(loaded: Loaded, loops: Loops, args: argparse.Namespace) -> int:
    system = loaded.system
    start_name = start_of(loaded, args)
    start = loaded.state(start_name)
    formula = parse(args.property)
    loop = loops.of(args.policy, args.lookahead, formula)
    check_vocabulary(formula, loop, (None, "--property"), args.property)
    with Progress(1, "check") as progress:
        verdict = check(loop, start, formula, args.length, args.checker, args.solver_timeout, progress)
    if args.facts_out:
        write_output(args.facts_out, _facts(loop, start, start_name, formula, verdict, args))
    if args.trace_out and not verdict.holds:
        write_output(args.trace_out, json.dumps(trace_json(system, verdict, loaded.source, start_name), indent=2) + "\n")
    if args.json:
        print_json(verdict_json(system, verdict, loaded.source, start_name))
    else:
        print(verdict_line(verdict, start_name, loaded.scenario, source_of(args, loaded, args.system)))
        if verdict.counterexample is not None:
            print(counterexample_table(system, verdict.counterexample))
    if args.trace_out and verdict.holds:
        print(f"no counterexample; {args.trace_out} not written", file=sys.stderr)
    return ExitCode.OK if verdict.holds else ExitCode.NEGATIVE


def _facts(loop: ClosedLoop, start, start_name: str, formula, verdict, args: argparse.Namespace) -> str:
    """``--facts-out``: the loop and the formula as facts for ``loop.lp`` (bounded, acyclic) or
    ``lasso.lp`` (cycles), with the command line that runs them with clingo alone."""
    from ..loop.asp_check import loop_facts
    from ..loop.check import loop_graph
    from ..loop.lasso_check import bound
    from ..loop.reachable import Reachable

    graph = loop_graph(loop, start, args.length)
    facts, _, den = loop_facts(graph, formula)
    cyclic = isinstance(graph, Reachable)
    program, run = ("lasso.lp", f"--lasso {hint_path(args.facts_out)} {bound(graph, formula) - 1}") if cyclic else \
        ("loop.lp", f"{hint_path(args.facts_out)} {graph.length}")
    # user text in the comment lines is made one line, and the file name shell-quoted: never a clause
    return (one_line(f"% proactive-logic loop facts for encodings/asp/{program}: {formula}") + "\n"
            + one_line(f"% policy {verdict.policy}, K = {verdict.lookahead}, from {start_name}; values over den = {den}")
            + "\n" + one_line(f"% run: python -m proactive_logic.loop.asp_check {run}") + "\n" + facts)


def _jobs(loaded: Loaded, loops: Loops, file: Path, properties: list[Property], policy: str | None) -> list[Job]:
    """Every expectation of the file (for ``policy`` only, if given), checked for consistency first."""
    initial = loaded.initial
    jobs = []
    for prop in properties:
        for e in prop.expectations:
            if policy is not None and e.policy != policy:
                continue
            place = prop.place.replace(".formula", ".expect").replace(".query", ".expect")
            if e.start is None and initial is None:
                raise InputError(str(file), place, "give start: this system has no initial state")
            start = e.start or initial
            try:
                loaded.state(start)
            except InputError as error:
                raise InputError(str(file), place, error.problem) from None
            loop = loops.of(e.policy, e.lookahead, prop.formula)
            check_vocabulary(prop.formula, loop, (str(file), prop.place), prop.text)
            jobs.append(Job(prop, e, start, loop))
    if not jobs:
        raise InputError(str(file), None, f"no expected outcome for policy {policy}")
    return jobs


def _properties_of(args: argparse.Namespace, loaded: Loaded) -> str:
    """The scenario's properties file, as the answer names it (a built-in's by its name)."""
    assert loaded.scenario is not None
    given = args.system if args.system is not None else DEFAULT_SCENARIO
    where = shown(given, loaded.scenario.directory)
    return f"{where}, {PROPERTIES_FILE}" if where.endswith("(built-in)") else str(loaded.scenario.directory / PROPERTIES_FILE)


def _check_all(loaded: Loaded, loops: Loops, args: argparse.Namespace) -> int:
    if args.properties:
        file = resolve(args.properties)
    elif loaded.scenario is not None:
        file = loaded.scenario.directory / PROPERTIES_FILE
    else:
        raise InputError(loaded.source, "--properties", "an explicit system has no scenario directory: give --properties FILE")
    properties = read_properties(file)
    jobs = _jobs(loaded, loops, file, properties, args.policy)
    rows, records, ok = [], [], True
    with Progress(len(jobs), "check --all") as progress:
        for job in jobs:
            prop, e = job.prop, job.expectation
            if prop.query is not None:
                row, record = _query_job(loaded, job, args, progress)
                ok = ok and record["as_expected"]
                rows.append(row)
                records.append(record)
                continue
            verdict = check(job.loop, loaded.state(job.start), prop.formula, e.length, args.checker, args.solver_timeout,
                            progress.part(f"{prop.name} ({e.policy})"))
            progress.advance()
            good = verdict.word == e.outcome
            ok = ok and good
            records.append({"property": prop.name, "says": prop.says, "expected": e.outcome, "as_expected": good,
                            "start": job.start, **verdict_json(loaded.system, verdict, loaded.source, job.start)})
            h = verdict.length if verdict.bounded else "-" if verdict.cyclic else \
                "?" if verdict.length is None else f"({verdict.length})"
            traces = "inf" if verdict.cyclic else "?" if verdict.traces is None else f"{verdict.traces:,}"
            rows.append([prop.name, verdict.policy, f"{job.start} {verdict.lookahead} {h}", e.outcome,
                         verdict.word, as_expected(good), f"{traces} {verdict.states:,}",
                         f"{verdict.explore_seconds:.2f}+{verdict.search_seconds:.2f}"])
    return answer(args, {"source": loaded.source, "properties": str(file), "checks": records, "all_as_expected": ok},
                  lambda: [fill(f"{shown(args.properties, file) if args.properties else _properties_of(args, loaded)}: "
                                f"{count(len(properties), 'property', 'properties')}, "
                                f"{count(len(records), 'check')}"),
                           with_legend(render(["property", "policy", "from K H", "expected", "outcome", "verdict",
                                               "traces states", "seconds"], rows, keep=(5,)),
                                       "from K H: the start state, EqM's look-ahead K and the traces' length H "
                                       "(a bound given; (H): an acyclic loop's longest trace; -: unbounded, the "
                                       "loop has cycles; ?: not known, the loop was explored only until the "
                                       "formula was decided); traces states: the traces (inf: infinitely many; "
                                       "?: not counted) and the distinct states checked; seconds: "
                                       "exploring the closed loop (the policy deciding, HIRR planning) + the "
                                       "checker's search",
                                       "a query: *: every maximal trace; its model's states; seconds in all"
                                       if any(p.query is not None for p in properties) else "",
                                       _plan_lookahead_legend(loaded, rows)),
                           "all as expected" if ok else "NOT ALL AS EXPECTED"], ok)


def _query_job(loaded: Loaded, job: Job, args: argparse.Namespace, progress) -> tuple[list[str], dict]:
    """A quantitative property's expectation: its verdict (a bounded query) or its exact value."""
    from ..loop.quantitative import evaluate, range_text
    from .query import result_json

    prop, e = job.prop, job.expectation
    assert prop.query is not None
    checker = args.checker if args.checker in ("explicit", "storm") else "explicit"
    progress.working_on(f"{prop.name} ({e.policy})")
    result = evaluate(job.loop, loaded.state(job.start), prop.query, e.length, checker)
    progress.advance()
    if prop.query.asks_value:
        outcome = range_text(result.low, result.high)
        good = outcome == e.outcome             # both in range_text's words
    else:
        outcome = result.word
        good = outcome == e.outcome
    h = result.length if result.length is not None else "*"
    row = [prop.name, result.policy, f"{job.start} {result.lookahead} {h}", e.outcome, outcome, as_expected(good),
           f"- {result.states:,}", f"{result.seconds:.2f}"]
    record = {"property": prop.name, "says": prop.says, "expected": e.outcome, "as_expected": good,
              "outcome": outcome, **result_json(result, loaded.source, job.start, checker)}
    return row, record


def _plan_lookahead_legend(loaded: Loaded, rows: list[list[str]]) -> str:
    """What K means in an early row when K follows the plan (``[eqm] lookahead = "plan"``)."""
    if loaded.scenario is None or not loaded.scenario.plan_lookahead or not any(r[1] == "early" for r in rows):
        return ""
    return (f"early: K is the look-ahead where no intention is recognised; elsewhere the remaining plan's length, "
            f"at most {loaded.scenario.max_lookahead}")
