"""The commands of ``proactive``, one function each, thin: they open what the
arguments name, call the layer that does the work and print with
:mod:`proactive_logic.report`.  ``check`` is in :mod:`.check`."""

from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path

from ..engines.protocol import supports
from ..errors import ExitCode, InputError, one_line
from ..hirr.files import recognize_files
from ..limits import check_sensitivity_lookahead
from ..io.files import check_writable, output_directory, write_atomically
from ..io.resources import builtin_examples, builtin_scenario, encoding, resolve
from ..model.slice import ExplicitSlice
from ..pipeline.decision import PAPER_MODES, Pipeline
from ..pipeline.early import lookahead_words
from ..progress import Progress
from ..report.recognition import recognition_lines
from ..report.decisions import decision_table, reproduction_table, step_json
from ..report.table import fill, render
from ..scenario.loading import load, load_scenario
from ..verify.crosscheck import crosscheck_loaded
from ..verify.reproduce import TABLES, reproduce
from ..vocabulary import AspEncoding, EngineName, Mode, PictureFormat, count, words
from .common import answer, hint_path, incomplete, note_free_run_only_goals, settings_text, source_of, conventions_of, with_settings, lookahead_of, pipeline_of, print_json, start_of, write_output


def cmd_run(args: argparse.Namespace) -> int:
    loaded = with_settings(load_scenario(args.scenario), args)
    scenario = loaded.scenario
    assert scenario is not None
    lookahead = lookahead_of(loaded, args)
    pipeline = pipeline_of(loaded, args)
    modes = [args.mode] if args.mode else list(PAPER_MODES)
    runs = [(mode, scenario.run(args.run, mode)) for mode in modes]
    if any(mode != Mode.EQM for mode in modes):
        note_free_run_only_goals(loaded)
    decided = []
    with Progress(sum(len(run.states) for _, run in runs), "run") as progress:
        for mode, run in runs:
            states = [loaded.state(label) for label in run.states]
            steps = []
            for i, (label, s) in enumerate(zip(run.states, states)):
                progress.working_on(f"mode {mode}, state {label}" + _planned(pipeline))
                steps.append((label, pipeline.decide(s, mode, lookahead, tuple(states[: i + 1]))))
                progress.advance()
            decided.append((mode, run, steps))
    documents = []
    for mode, run, steps in decided:
        if args.json:
            documents.append(
                {"scenario": scenario.name, "mode": mode, "steps": [step_json(loaded.system, l, d) for l, d in steps]}
            )
        else:
            print(fill(f"{scenario.name}{settings_text(args.set)}: mode {mode}, run {run.label}, {lookahead_words(scenario, mode, lookahead)}"))
            print(decision_table(loaded, steps))
            print()
    if args.json:
        print_json(documents[0] if args.mode else {"scenario": scenario.name, "modes": documents})
    return ExitCode.OK


def cmd_explain(args: argparse.Namespace) -> int:
    from ..engines.reference import ReferenceEngine
    from ..pipeline.explain import explain
    from ..report.explain import explanation_json, explanation_text

    loaded = with_settings(load(args.system if args.system is not None else builtin_scenario()), args)
    lookahead = lookahead_of(loaded, args)
    state_name = start_of(loaded, args)
    state = loaded.state(state_name)
    loaded.inside_slice([state], lookahead, "--state")
    conventions = conventions_of(args)
    mode = Mode(args.mode) if args.mode else (Mode.INTEGRATED if loaded.scenario is not None else Mode.EQM)
    if loaded.scenario is None and mode is not Mode.EQM:
        raise InputError(loaded.source, "--mode", f"mode {mode} needs a scenario directory (goals, PDDL); an "
                                                  "explicit system has eqm only")
    if args.sensitivity:
        check_sensitivity_lookahead(lookahead)      # before any work
    with Progress(1, "explain") as progress:
        progress.working_on(f"mode {mode}, state {state_name}")
        if loaded.scenario is not None:
            pipeline = Pipeline(loaded.scenario, loaded.system, ReferenceEngine(loaded.system, conventions),
                                args.planner, args.planner_timeout)
            decision = pipeline.decide(state, mode, lookahead)
            change = loaded.scenario.des_change
        else:
            from ..pipeline.decision import Decision

            decision = Decision.of_eqm(ReferenceEngine(loaded.system, conventions).evaluate(state, lookahead))
            change = None
        explanation = explain(loaded.system, decision, conventions, change=change, full=args.full)
        intervals = None
        if args.sensitivity:
            if loaded.scenario is None:
                raise InputError(loaded.source, "--sensitivity", "sensitivity varies a scenario's Des rules, e and K: "
                                                                 "give a scenario directory")
            from ..pipeline.sensitivity import sensitivity

            progress.working_on(f"sensitivity at {state_name}")
            intervals = sensitivity(pipeline, decision, mode, lookahead)
    source = source_of(args, loaded, args.system)
    if args.json:
        print_json(explanation_json(explanation, loaded.source, intervals))
    else:
        print(explanation_text(explanation, source, intervals))
    return ExitCode.OK


def _planned(pipeline) -> str:
    """What HIRR's planners (one per human, with several) have done so far, for a progress bar's note."""
    plans = pipeline.plans_computed
    return f" ({count(plans, 'plan')} computed, {pipeline.planning_seconds:.1f} s planning)" if plans else ""


def cmd_recognize(args: argparse.Namespace) -> int:
    started = time.monotonic()
    given = [None if f is None else str(resolve(f)) for f in (args.domain, args.problem, args.goals, args.observations,
                                                              args.priors)]  # a built-in example's files by name
    domain, problem, goals, observations, priors = given
    if not 0 <= args.threshold <= 1:
        raise InputError(None, "--threshold", f"must be in [0, 1], got {args.threshold}")
    result = recognize_files(domain, problem, goals, observations, args.planner, args.planner_timeout, args.method,
                             args.beta, priors, args.deadline, args.threshold, started)
    for note in result.get("reader_notes", ()):
        print(one_line(f"proactive: note: {domain}: {note}"), file=sys.stderr)
    if args.json:
        print_json(result)
    else:
        print(fill("\n".join(recognition_lines(result))))
    if result.get("complete") is False:
        return incomplete(f"no bound for some costs within --deadline {args.deadline:g} s (their goals' posterior "
                          "is not meaningful); give more time")
    return ExitCode.OK


def cmd_reproduce(args: argparse.Namespace) -> int:
    loaded = load_scenario(args.scenario)
    pipeline = pipeline_of(loaded, args)
    with Progress(len(TABLES), "reproduce") as progress:
        cells = reproduce(loaded, pipeline, lambda table: progress.working_on(f"{table}{_planned(pipeline)}"),
                          progress.advance)
    bad = sum(not c.match for c in cells)
    return answer(args, {"cells": [c.to_json() for c in cells], "mismatches": bad},
                  lambda: [reproduction_table(cells),
                                   fill(f"{count(len(cells), 'cell')} compared, {count(bad, 'mismatch', 'mismatches')}")], not bad)


def cmd_crosscheck(args: argparse.Namespace) -> int:
    loaded = load(args.system)
    lookahead = lookahead_of(loaded, args)
    early = args.mode == Mode.EARLY
    names = [n.strip() for n in args.engines.split(",")] if args.engines else None
    report = crosscheck_loaded(loaded, names, lookahead, early, conventions_of(args), args.solver_timeout,
                               args.planner, args.planner_timeout, progress=True)

    def text() -> list[str]:
        where = (f"mode early (each state's intention-aware system, K {'following the plan' if loaded.scenario.plan_lookahead else lookahead})"
                 if early else f"K = {lookahead}")
        lines = [fill(f"{source_of(args, loaded, args.system)}: {where}, engines {', '.join(report.engines)}"),
                 fill(f"{count(report.states, 'state')}, {count(report.quantities, 'quantity', 'quantities')} (every Opp_i(a, s, k), Eq and the choice), "
                 f"{count(report.values, 'value')} compared: {count(len(report.mismatches), 'mismatch', 'mismatches')}")]
        if report.mismatches:
            rows = [[m.state, m.action or "-", m.kind, "-" if m.k is None else str(m.k),
                     "\n".join(f"{e}: {v}" for e, v in m.values.items())] for m in report.mismatches]
            lines.append(render(["state", "action", "type", "k", "values"], rows))
        return lines

    return answer(args, report.to_json(), text, not report.mismatches)


def cmd_graph(args: argparse.Namespace) -> int:
    from ..picture.draw import render as draw
    from ..picture.overlays import run_overlay, trace_overlay
    from ..picture.scene import DRAWN, build_scene

    fmt = args.format or Path(args.output).suffix.lstrip(".").lower()
    if fmt not in tuple(PictureFormat):
        raise InputError(args.output, None, f"cannot tell the format from the name; give --format ({words(PictureFormat)}) "
                                            f"or a name ending in .svg, .png or .dot")
    if args.run and args.trace:
        raise InputError(None, "--trace", "draw either an observed run (--run) or a trace (--trace), not both")
    if args.state and (args.run or args.trace):
        raise InputError(None, "--state", "a run or a trace starts where it starts; --state is for the free-run alone")
    if args.around and (args.run or args.trace or args.state):
        raise InputError(None, "--around", "draws the free-run around one state: not with --run, --trace or --state")
    if args.only_trace and not (args.run or args.trace):
        raise InputError(None, "--only-trace", "works with --run or --trace")
    loaded = load(args.system if args.system is not None else builtin_scenario())
    if isinstance(loaded.system, ExplicitSlice) and any(loaded.system.slice.cut_free_run(n) for n in loaded.system.slice.cut):
        raise InputError(loaded.source, None, "a slice (proactive export --slice) leaves out the free-run of some "
                                              "states, so its picture would miss transitions; export the whole system")
    check_writable(args.output)
    system = loaded.system
    name = loaded.scenario.name if loaded.scenario else Path(loaded.source).stem
    overlay, overlay_title = [], None
    if args.run:
        if loaded.scenario is None:
            raise InputError(loaded.source, "--run", "observed runs are a scenario's; this is an explicit system")
        run = loaded.scenario.run(args.run)
        lookahead = lookahead_of(loaded, args)
        pipeline = pipeline_of(loaded, args)
        if run.mode is not None:  # decided here, with progress; the overlay finds them in the pipeline's caches
            with Progress(len(run.states), "graph") as progress:
                for label in run.states:
                    progress.working_on(f"mode {run.mode}, state {label}{_planned(pipeline)}")
                    pipeline.decide(loaded.state(label), run.mode, lookahead)
                    progress.advance()
        overlay = run_overlay(loaded, pipeline, run, lookahead)
        overlay_title = f"observed run {run.label}" + (f", the robot's choices in mode {run.mode} ({lookahead_words(loaded.scenario, run.mode, lookahead)})"
                                                       if run.mode else "")
        title = f"{name}: observed run {run.label}"
    elif args.trace:
        overlay, overlay_title = trace_overlay(args.trace, system)
        title = f"{name}: counterexample trace"
    else:
        first = args.around or start_of(loaded, args)
        steps = "" if args.depth is None else f", {args.depth} step{'s' if args.depth != 1 else ''}"
        title = f"{name}: the free-run {'around' if args.around else 'from'} {first}{steps}"
    start = overlay[0].state if overlay else loaded.state(args.around or start_of(loaded, args))
    with Progress(2, "graph") as progress:
        progress.working_on("laying out the states")
        scene = build_scene(system, start, title, overlay, overlay_title, depth_limit=args.depth,
                            only_overlay=args.only_trace,
                            drawn=args.max_drawn if args.max_drawn is not None else DRAWN)
        progress.advance(note=f"drawing {count(len(scene.nodes), 'state')} as {fmt}")
        picture = draw(scene, fmt)
    write_atomically(args.output, picture)
    print(one_line(f"wrote {args.output} ({fmt}, {count(len(scene.nodes), 'state')}, "
                   f"{count(len(scene.edges), 'edge')})"), file=sys.stderr)
    return ExitCode.OK


def cmd_export_facts(args: argparse.Namespace) -> int:
    loaded = load(args.system)
    lookahead = lookahead_of(loaded, args)
    with Progress(1, "export-facts") as progress:
        progress.working_on(f"the facts of {loaded.source}")
        header, facts = _facts(loaded, args, lookahead)
    write_output(args.output, header + facts)
    return ExitCode.OK


def _facts(loaded, args: argparse.Namespace, lookahead: int) -> tuple[str, str]:
    """``export-facts``' header (what to run) and facts."""
    from ..engines.asp import explicit_facts, factored_facts

    system = loaded.system
    d = system.des_denominator()
    if args.encoding == AspEncoding.FACTORED:
        refused = supports(EngineName.ASP_FACTORED, system)
        if refused is not None:
            raise InputError(loaded.source, "--encoding", refused.replace("asp-factored", "the factored encoding"))
        if args.state is None:
            raise InputError(None, "--state", "the factored encoding evaluates one state: give --state")
        facts = factored_facts(system, loaded.state(args.state))
        programs = ["asp/factored.lp", "asp/eqm.lp"]
    else:
        if args.state:
            loaded.state(args.state)
        current = [args.state] if args.state else list(system.state_names())
        system = system.named_slice(current, lookahead)
        facts = explicit_facts(system, current, d)  # scaled by the whole model's denominator, as the header says
        programs = ["asp/eqm.lp"]
    # user text in the comment lines is made one line, and the file name shell-quoted: never a clause
    installed = " ".join(shlex.quote(str(encoding(p))) for p in programs)  # where this installation has them
    header = (one_line(f"% proactive-logic facts for {' '.join('encodings/' + p for p in programs)}, "
                       f"from {loaded.source}") + "\n"
              + one_line(f"% run: python -m clingo {installed} {hint_path(args.output)} -c horizon={lookahead} -c den={d}")
              + "\n")
    return header, facts


def cmd_prove(args: argparse.Namespace) -> int:
    from ..report.proofs import proof_table, recheck_table
    from ..sweeps.proofs import prove_theorems, theorems

    if args.recheck:
        from ..verify.recheck import recheck

        rows = recheck(Path(args.recheck), args.solver_timeout)
        ok = all(r.reproduced for r in rows)
        return answer(args, {"recheck": args.recheck, "queries": [r.to_json() for r in rows], "all_reproduced": ok},
                      lambda: [recheck_table(rows), f"{count(len(rows), 'query', 'queries')}, {'all reproduced' if ok else 'NOT ALL REPRODUCED'}"],
                      ok)
    unbounded, bounded = theorems(args.scope, args.theorem)
    if args.list:
        for scope, chosen in (("unbounded", unbounded), ("bounded", bounded)):
            for t in chosen:
                print(fill(f"{t.name}: {t.statement} [{scope}; {t.conventions.name}; expected {t.expected}]"))
        return ExitCode.OK
    if args.output_dir is not None:
        output_directory(args.output_dir, create=False)
    run = prove_theorems(unbounded, bounded, args.bound, args.lookahead,
                         Path(args.output_dir) if args.output_dir is not None else None, args.solver_timeout,
                         args.sweep, args.workers, args.scheduler, progress=True)
    written = None if run.output_dir is None else str(run.output_dir)
    ok = run.all_as_expected
    return answer(args, {"scopes": list(run.scopes), "output_dir": written,
                         "bound": args.bound, "lookahead": args.lookahead, "horizon": args.lookahead,
                         "theorems": [r.to_json() for r in run.records], "all_as_expected": ok},
                  lambda: [proof_table(list(run.records), written),
                           *([fill(f"queries and answers of the unbounded proofs: {written}/unbounded")]
                             if unbounded and written else []),
                           f"{_theorems_and_proofs(run.records)}, {'all as expected' if ok else 'NOT ALL AS EXPECTED'}"],
                  ok)


def _theorems_and_proofs(records) -> str:
    """``3 theorems``; a theorem proved in both scopes: ``1 theorem, 2 proofs (unbounded and bounded)``."""
    names = {r.theorem.name for r in records}
    if len(names) == len(records):
        return count(len(names), "theorem")
    return f"{count(len(names), 'theorem')}, {count(len(records), 'proof')} (unbounded and bounded)"


def cmd_scenarios(args: argparse.Namespace) -> int:
    examples = builtin_examples()
    rows = []
    for name, directory in examples.items():
        kind = "scenario" if (directory / "scenario.toml").is_file() else "PDDL (recognize)"
        readme = directory / "README.md"
        title = readme.read_text(encoding="utf-8").split("\n", 1)[0].lstrip("# ").replace("`", "").strip() \
            if readme.is_file() else ""
        rows.append({"name": name, "kind": kind, "title": title, "directory": str(directory)})
    if args.json:
        print_json({"examples": rows})
        return ExitCode.OK
    print(render(["name", "kind", "what"], [[r["name"], r["kind"], r["title"]] for r in rows]))
    print(fill(f"in {Path(rows[0]['directory']).parent}; e.g. proactive opps hiking --state s2.0, "
               f"proactive recognize --domain breakfast/domain.pddl ..." if rows else "none installed"))
    return ExitCode.OK
