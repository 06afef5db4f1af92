"""``proactive opps`` and ``proactive export``: questions about the states of one
system, and the explicit-system file that holds a scenario's system (whole, or
a marked slice: docs/explicit-format.md)."""

from __future__ import annotations

import argparse
import json


from ..io.explicit_json import dumps_explicit_system
from ..errors import ExitCode, InputError, one_line
from ..io.files import check_writable
from ..model.slice import ExplicitSlice
from ..progress import Progress
from ..report.decisions import evaluation_json, evaluation_table
from ..report.table import fill
from ..scenario.loading import load, load_cone, load_scenario
from ..scenario.system import ScenarioSystem
from ..vocabulary import count
from .common import engine_of, lookahead_of, shown, source_of, start_of, write_output


def cmd_opps(args: argparse.Namespace) -> int:
    # a question at one state of a large indexed file reads its cone; else the file whole (and indexes it)
    loaded = None if args.all_states else load_cone(args.system, args.state, args.lookahead)
    loaded = loaded or load(args.system, index=not args.all_states)
    lookahead = lookahead_of(loaded, args)
    system = loaded.system
    every = args.all_states and args.engine in (None, "vector") and _every_state(loaded)
    if args.engine is None:
        args.engine = "vector" if every else "reference"
    engine = engine_of(loaded, args)
    if every and getattr(engine, "_exact", False):
        from .every_state import stream
        states = list(system.slice.states) if isinstance(system, ExplicitSlice) else loaded.all_states()
        stream(loaded, engine, states, lookahead, args.json, source_of(args, loaded, args.system))
        return ExitCode.OK
    labels: dict = {}   # a state the system does not name itself: the name the answer gives it
    if args.all_states:  # a slice: the states it was made for (as a scenario's are its named states)
        states = list(system.slice.states) if isinstance(system, ExplicitSlice) else loaded.all_states()
    else:   # a state the system does not name: as every table and the whole export call it, or by its atoms
        key, shown_as = loaded.state_and_name(start_of(loaded, args))
        states = [key]
        if shown_as != system.label(key):
            labels[key] = shown_as
    loaded.inside_slice(states, lookahead, "--state" if not args.all_states else "--all-states", labels)
    with Progress(len(states) + 1, "opps") as progress:
        progress.working_on(f"preparing {count(len(states), 'state')} ({engine.name})")
        engine.prepare(states, lookahead)
        progress.advance()
        evaluations = []
        for s in Progress.each_of(progress, states, lambda s: f"evaluating {labels.get(s, system.label(s))}"):
            evaluations.append(engine.evaluate(s, lookahead))
        progress.working_on("writing the answer")
        if args.json:
            objects = [{**evaluation_json(system, ev, engine.name),
                        **({"state": labels[ev.state]} if ev.state in labels else {})} for ev in evaluations]
            text = json.dumps({"states": objects} if args.all_states else objects[0], indent=2)
        else:
            text = (fill(f"{source_of(args, loaded, args.system)}: K = {lookahead}, engine {engine.name}") + "\n"
                    + evaluation_table(loaded, [(labels.get(ev.state, system.label(ev.state)), ev) for ev in evaluations]))
    print(text)
    return ExitCode.OK


def _every_state(loaded) -> bool:
    """Whether ``opps --all-states`` takes every state at once: a large explicit file, stored compactly."""
    from ..engines.arrays import ARRAY_STATES
    from ..model.compact import CompactStates
    return loaded.scenario is None and isinstance(loaded.system.states, CompactStates) and \
        len(loaded.system.states) >= ARRAY_STATES


def cmd_export(args: argparse.Namespace) -> int:
    from ..model.slice import MAX_EXPORT_STATES, TooManyStates, marked_slice, paused_gc, reachable_system

    if args.loop is not None or args.format != "json":
        return _export_loop(args)
    if args.length is not None:
        raise InputError(None, "--length", "is the length of the closed loop written with --loop")
    loaded = load_scenario(args.scenario)
    system, scenario = loaded.system, loaded.scenario
    assert isinstance(system, ScenarioSystem) and scenario is not None
    lookahead = lookahead_of(loaded, args)
    max_states = args.max_states if args.max_states is not None else MAX_EXPORT_STATES
    if args.state and not args.slice:
        raise InputError(None, "--state", "the whole system has every state: give --slice for the part EqM needs at --state")
    if args.output != "-":
        check_writable(args.output)  # a bad output name fails before the work
    names = {atoms: name for name, atoms in scenario.states.items()}
    roots = loaded.roots
    with Progress(1, "export") as progress, paused_gc():
        if args.slice:
            chosen = []
            for given in args.state or list(scenario.states):   # a state the scenario does not name keeps its name
                key, shown_as = loaded.state_and_name(given, max_states)
                chosen.append(key)
                names.setdefault(key, shown_as)
            progress.working_on(f"the states EqM needs at {count(len(chosen), 'state')}, K = {lookahead}")
            exported = marked_slice(system, chosen, lookahead, names)
        else:
            progress.working_on(f"the states reachable from {count(len(roots), 'state')} of the scenario")
            try:
                exported = reachable_system(system, roots, lookahead, names, max_states, lambda done, found: (
                    progress.working_on(f"the reachable states: {done:,} explored of {found:,} found")))
            except TooManyStates as error:
                raise InputError(loaded.source, None, f"{error.problem}, past the export's limit: export the part EqM "
                                                      f"needs at some states with --slice [--state S], or raise the "
                                                      f"limit with --max-states N") from None
        progress.working_on(f"writing {count(len(exported.states), 'state')}")
        text = dumps_explicit_system(exported)
    write_output(args.output, text)
    from ..io.explicit_index import INDEX_BYTES, index_text
    if args.output != "-" and len(text) >= INDEX_BYTES:   # a large file: its index, for questions at a few states
        index_text(text.encode("utf-8"))
    return ExitCode.OK


def _export_loop(args: argparse.Namespace) -> int:
    """``export --loop POLICY --format prism|drn``: the closed loop as an MDP (:mod:`~proactive_logic.loop.mdp`)."""
    from ..loop.closed_loop import Policy, loop_of
    from ..loop.graph import explore
    from ..loop.mdp import loop_labels, of_positions, of_reachable, state_names, to_drn, to_prism
    from ..loop.reachable import reachable

    if args.loop is None:
        raise InputError(None, "--format", f"{args.format} writes a closed loop: give --loop POLICY")
    if args.format == "json":
        raise InputError(None, "--format", "the closed loop is written as prism or drn (--format prism|drn)")
    if args.slice or args.max_states is not None:
        raise InputError(None, "--slice" if args.slice else "--max-states", "goes with the explicit-system export, "
                                                                            "not --loop")
    if args.state is not None and len(args.state) > 1:
        raise InputError(None, "--state", "the closed loop starts in one state")
    loaded = load(args.scenario)
    if args.output != "-":
        check_writable(args.output)
    start_name = args.state[0] if args.state else loaded.initial
    if start_name is None:
        raise InputError(loaded.source, "--state", "give the start state with --state (this system has no initial state)")
    start = loaded.state(start_name)
    K = lookahead_of(loaded, args)
    loop = loop_of(loaded, Policy(args.loop, K))
    with Progress(1, "export") as progress:
        progress.working_on(f"the closed loop of policy {args.loop} from {start_name}")
        mdp = of_reachable(reachable(loop, start)) if args.length is None else \
            of_positions(explore(loop, start, args.length))
        labels = loop_labels(mdp, loop)
        names = state_names(mdp, loop.system.label)
    scope = f"to H = {args.length} steps" if args.length is not None else "every state it reaches"
    header = [f"proactive-logic: the closed loop of {shown(args.scenario, loaded.source)}, policy {args.loop}, "
              f"K = {K}, from {start_name}, {scope}: {mdp.size} states, the last the sink 'end'",
              "every branch (an outcome of the robot's turn, a free-run successor) is a choice with one outcome; "
              "a property holds on every trace iff Pmin=? [ ... ] = 1"]
    text = (to_prism if args.format == "prism" else to_drn)(mdp, labels, [one_line(h) for h in header], names)
    write_output(args.output, text)
    return ExitCode.OK
