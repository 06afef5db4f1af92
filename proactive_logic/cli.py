"""The ``proactive`` command.  Exit codes: see :mod:`proactive_logic.errors`."""

from __future__ import annotations

import argparse
import json
import os
import sys
from typing import Sequence

from . import __version__
from .eqm import ReferenceEngine
from .errors import ExitCode, InputError, ProactiveError
from .io.explicit_json import dumps_explicit_system
from .io.files import write_atomically
from .loading import Loaded, load, load_scenario
from .report import evaluation_json, evaluation_table, step_json
from .scenario.system import ScenarioSystem, explicit_slice

ENGINES = ("reference",)
MODES = ("eqm",)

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


def _engine(loaded: Loaded, name: str):
    if name == "reference":
        return ReferenceEngine(loaded.system)
    raise InputError(None, "--engine", f"unknown engine {name!r}")


def cmd_opps(args: argparse.Namespace) -> int:
    loaded = load(args.system)
    horizon = loaded.horizon if args.horizon is None else args.horizon
    engine = _engine(loaded, args.engine)
    states = loaded.all_states() if args.all_states else [loaded.state(args.state)]
    evaluations = [engine.evaluate(s, horizon) for s in states]
    if args.json:
        objects = [evaluation_json(loaded.system, ev, engine.name) for ev in evaluations]
        _print_json({"states": objects} if args.all_states else objects[0])
    else:
        print(f"{loaded.source}: K = {horizon}, engine {engine.name}")
        print(evaluation_table(loaded, [(loaded.system.label(ev.state), ev) for ev in evaluations]))
    return ExitCode.OK


def cmd_run(args: argparse.Namespace) -> int:
    loaded = load_scenario(args.scenario)
    scenario = loaded.scenario
    assert scenario is not None
    run = scenario.run(args.run)
    horizon = loaded.horizon if args.horizon is None else args.horizon
    engine = _engine(loaded, args.engine)
    steps = [(label, engine.evaluate(loaded.state(label), horizon)) for label in run.states]
    if args.json:
        _print_json(
            {"scenario": scenario.name, "mode": args.mode, "steps": [step_json(loaded.system, l, ev) for l, ev in steps]}
        )
    else:
        print(f"{scenario.name}: run {run.label}, mode {args.mode}, K = {horizon}, engine {engine.name}")
        print(evaluation_table(loaded, steps))
    return ExitCode.OK


def cmd_export(args: argparse.Namespace) -> int:
    loaded = load_scenario(args.scenario)
    system = loaded.system
    assert isinstance(system, ScenarioSystem) and loaded.scenario is not None
    horizon = loaded.horizon if args.horizon is None else args.horizon
    roots = [system.state_named(n) for n in loaded.scenario.states]
    names = {system.state_named(n): n for n in loaded.scenario.states}
    text = dumps_explicit_system(explicit_slice(system, roots, horizon, names))
    if args.output == "-":
        sys.stdout.write(text)
    else:
        write_atomically(args.output, text)
        print(f"wrote {args.output}", file=sys.stderr)
    return ExitCode.OK


def _print_json(data: object) -> None:
    print(json.dumps(data, indent=2))


EXAMPLES = {
    "opps": ["proactive opps examples/hiking --state s2.0", "proactive opps examples/hiking --all-states --horizon 1 --json"],
    "run": ["proactive run", "proactive run examples/hiking --mode eqm --json"],
    "export": ["proactive export examples/hiking -o hiking.json"],
}
"""The examples shown by each subcommand's --help (a test runs every one)."""


def _subcommand(sub, name: str, help: str, description: str) -> argparse.ArgumentParser:
    epilog = "examples:\n" + "".join(f"  {line}\n" for line in EXAMPLES[name]) + "\n" + EXIT_CODES_HELP
    return sub.add_parser(
        name, help=help, description=description, epilog=epilog, formatter_class=argparse.RawDescriptionHelpFormatter
    )


def _horizon_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--horizon", type=_horizon, metavar="K", help="look-ahead K (default: the system's own)")


def _evaluation_options(p: argparse.ArgumentParser) -> None:
    _horizon_option(p)
    p.add_argument("--engine", choices=ENGINES, default="reference", help="which engine computes (default: reference)")
    p.add_argument("--json", action="store_true", help="print JSON")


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
    p.add_argument("scenario", metavar="SCENARIO", nargs="?", help="scenario directory (default: built-in hiking)")
    p.add_argument("--mode", choices=MODES, default="eqm", help="which proactive system to run")
    p.add_argument("--run", metavar="LABEL", help="which observed run (default: the first)")
    _evaluation_options(p)
    p.set_defaults(func=cmd_run)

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
