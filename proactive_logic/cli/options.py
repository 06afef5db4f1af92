"""The shared pieces of ``proactive``'s command line: argument types, the
options several commands take, the examples of each ``--help`` and the
exit-code epilogue (made from :data:`proactive_logic.errors.EXIT_MEANINGS`).

Names: ``-K/--lookahead`` is EqM's look-ahead K everywhere; ``-H/--length``
is the length H of ``check``'s traces.  ``--horizon`` is the old spelling of
both (K everywhere but ``check``, where it is H) and stays accepted.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
import textwrap
from fractions import Fraction

from ..errors import EXIT_MEANINGS, ExitCode
from ..exact import parse_fraction
from ..limits import DEFAULT_PLANNER, DEFAULT_TIMEOUT, MAX_WORKERS
from ..model.conventions import MAX_LOOKAHEAD, NAMED as CONVENTIONS
from ..report.table import terminal_width
from ..vocabulary import CLI_ENGINES, ENGINE_DOES, AspEncoding, described

EXIT_CODES_HELP = "exit codes:\n" + "".join(f"  {int(code):<3} {meaning}\n" for code, meaning in EXIT_MEANINGS.items())

EXAMPLES = {
    "opps": ["proactive opps hiking --state s2.0", "proactive opps hiking --all-states -K 1 --json"],
    "run": ["proactive run", "proactive run hiking --mode eqm --json", "proactive run hiking --mode hirr"],
    "recognize": [
        "proactive recognize --domain breakfast/domain.pddl --problem breakfast/problem.pddl "
        "--goals breakfast/goals.txt --observations breakfast/observations.txt --json",
        "proactive recognize --domain breakfast/domain.pddl --problem breakfast/problem.pddl "
        "--goals breakfast/goals.txt --observations breakfast/observations.txt --method landmark-uniqueness",
    ],
    "reproduce": ["proactive reproduce"],
    "crosscheck": ["proactive crosscheck hiking", "proactive crosscheck hiking --engines reference,smt --json"],
    "export-facts": ["proactive export-facts hiking -o hiking-facts.lp",
                     "proactive export-facts hiking --encoding factored --state s2.0 -o s20.lp"],
    "export": ["proactive export hiking -o hiking.json",
               "proactive export hiking --slice -K 1 -o hiking-slice.json",
               "proactive export hiking --slice --state s2.0 --state u80425294 -o two.json",
               "proactive export medication-daily --loop eqm --format prism -o daily.prism"],
    "graph": [
        "proactive graph -o hiking.svg",
        "proactive graph hiking --run table4 -o table4.png",
        "proactive graph hiking --format dot -o hiking.dot",
    ],
    "check": [
        "proactive check --policy eqm --property '!(!did(warn) U (outside(user) & current_weather(hail)))'",
        "proactive check hiking --policy none --property 'G !(outside(user) & current_weather(hail))' "
        "--trace-out hail.json   # exit 1",
        "proactive check hiking --policy eqm -K 1 -H 3 --property 'G des >= 0.5' --json",
        "proactive check hiking --all --checker explicit",
        "proactive check hiking-chances --policy eqm --query "
        "'P=? [ F (outside(user) & current_weather(hail) & !did(warn)) ]' --checker storm",
        "proactive check hiking-chances --policy eqm --query "
        "'P<=0.01 [ F (outside(user) & current_weather(hail) & !did(warn)) ]' --vary ignore.warn",
    ],
    "scenarios": ["proactive scenarios", "proactive scenarios --json"],
    "serve": ["proactive serve --help"],
    "simulate": ["proactive simulate hiking-chances --steps 5 --seed 1",
                 "proactive simulate hiking --policy eqm --property 'G (current_weather(hail) -> warned(user))' --json",
                 "proactive simulate hiking-chances --seed 2 --trace-out run.json"],
    "synthesize": ["proactive synthesize hiking --policy integrated --property "
                   "'G (dishes_dirty & intends(hiking) -> did(clean))' --vary dirty_dishes",
                   "proactive synthesize hiking --policy eqm --property 'G des >= 0.5' --vary outdoors_in_hail "
                   "--json   # exit 1"],
    "explain": ["proactive explain hiking --state s2.0", "proactive explain hiking --state s1.0 --mode early --json",
                "proactive explain hiking-dirty-dishes --state s1.0 --sensitivity"],
    "prove": ["proactive prove --theorem k-zero-is-opp0", "proactive prove --theorem desirable-state-in-equilibrium --json"],
    "sweep": ["proactive sweep hiking --grid dirty_dishes=0..1/2:2 --grid K=1..2 --workers 2",
              "proactive sweep hiking --grid K=0..2 --grid e=1/4,1/2 --policy integrated "
              "--property '!(!did(warn) U (outside(user) & current_weather(hail)))' --picture warned.svg --json",
              "proactive sweep hiking-chances --grid ignore.warn=0..1:4 --policy eqm "
              "--query 'R{did(warn)}=? [ C ]' --workers 1"],
}
"""The examples shown by each subcommand's --help (a test runs every one; ``# exit N``
marks an example whose answer is another exit code than 0)."""


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(ExitCode.BAD_INPUT, f"{self.prog}: error: {message} (see --help)\n")

    def _check_value(self, action, value) -> None:
        """An invalid choice names the choices as they are typed (not as enum reprs)."""
        if action.choices is not None and value not in action.choices:
            shown = ", ".join(str(c) for c in action.choices)
            raise argparse.ArgumentError(action, f"invalid choice: {value!r} (choose from {shown})")


MAX_DIGITS = 18
"""A whole number on the command line has at most this many digits (every limit is far below)."""


def whole(text: str) -> int:
    digits = text.strip().lstrip("+-")
    if len(digits) > MAX_DIGITS and digits.isdigit():
        raise argparse.ArgumentTypeError(f"a whole number of {len(digits)} digits is beyond every limit")
    try:
        value = int(text)
    except ValueError:
        shown = text if len(text) <= 40 else text[:37] + "..."
        raise argparse.ArgumentTypeError(f"expected a whole number, got {shown!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def bounded(maximum: int, why: str = "", minimum: int = 0):
    """A whole number from ``minimum`` to ``maximum`` (``why``: what the limit protects, said when it is crossed)."""
    def read(text: str) -> int:
        value = whole(text)
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be >= {minimum}, got {value}")
        if value > maximum:
            raise argparse.ArgumentTypeError(f"must be at most {maximum:,}{f' ({why})' if why else ''}, got {value:,}")
        return value
    return read


def positive(text: str) -> int:
    return bounded(sys.maxsize, minimum=1)(text)


def positive_at_most(maximum: int, why: str = ""):
    """A whole number from 1 to ``maximum``."""
    return bounded(maximum, why, minimum=1)


def rational(text: str) -> Fraction:
    """A number > 0, read exactly (a decimal or p/q)."""
    try:
        value = parse_fraction(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(f"expected a number such as 1, 0.5 or 1/2, got {text!r} ({error})") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    if not math.isfinite(value) or value > MAX_SECONDS or len(text) > 40:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_SECONDS} seconds, got {text}")
    return value


MAX_SECONDS = 10**7
"""The longest time limit (about 4 months): ``inf`` and ``nan`` are not time limits."""


def subcommand(sub, name: str, help: str, description: str) -> argparse.ArgumentParser:
    # the description filled to the terminal as argparse fills the options; a long example continued with "\"
    width = max(40, min(terminal_width(), 100) - 2)
    epilog = "examples:\n" + "".join(f"  {shown}\n" for line in EXAMPLES[name] for shown in _continued(line, width)) \
        + "\n" + EXIT_CODES_HELP
    return sub.add_parser(name, help=help, description=textwrap.fill(description, width), epilog=epilog,
                          formatter_class=argparse.RawDescriptionHelpFormatter)


def _continued(example: str, width: int) -> list[str]:
    """An example's lines at ``width``: a shell command broken between words,
    each line but the last ending in `` \\`` (it runs as printed)."""
    command, hash_, comment = example.partition("   #")
    words = re.findall(r"(?:'[^']*'|\"[^\"]*\"|[^\s'\"])+", command)  # a quoted formula is one word
    words += [f"  #{comment}"] if hash_ else []                             # a comment stays whole, last
    lines: list[str] = []
    for word in words:
        if lines and len(lines[-1]) + 1 + len(word) <= width - 2:
            lines[-1] += " " + word
        else:
            lines.append(("    " if lines else "") + word)
    return [line + " \\" for line in lines[:-1]] + lines[-1:]


def lookahead_option(p: argparse.ArgumentParser, default: int | None = None, help: str | None = None,
                     old_spelling: bool = True, maximum: int = MAX_LOOKAHEAD) -> None:
    """``-K/--lookahead``; ``--horizon`` too unless the command uses it for H (``check``)."""
    flags = ("-K", "--lookahead", "--horizon") if old_spelling else ("-K", "--lookahead")
    p.add_argument(*flags, dest="lookahead", type=bounded(maximum), metavar="K", default=default,
                   help=help or "EqM's look-ahead K (default: the system's own; --horizon is the old spelling)")


def planner_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--planner", default=DEFAULT_PLANNER, metavar="NAME",
                   help=f"the human's plans: {DEFAULT_PLANNER} (default: grounded once by Fast Downward's translator, "
                        f"exact search in this process, Fast Downward for a search past its budget) or a "
                        f"unified-planning engine such as fast-downward-opt (A* with LM-cut, a process per query)")
    p.add_argument("--planner-timeout", type=seconds, default=DEFAULT_TIMEOUT, metavar="SECONDS",
                   help=f"time limit for each goal's plan (default: {DEFAULT_TIMEOUT:g})")


def scenario_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", metavar="SCENARIO", nargs="?",
                   help="scenario directory or built-in scenario name (default: hiking; see proactive scenarios)")


def system_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("system", metavar="SCENARIO", nargs="?",
                   help="scenario directory, explicit-system JSON or built-in scenario name (default: hiking; "
                        "see proactive scenarios)")


def set_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--set", action="append", metavar="NAME=VALUE", default=[],
                   help="change a number of the scenario first: a Des rule's value by the rule's name "
                        "(dirty_dishes=1/5), HIRR's effect (e=0.4) or the look-ahead (K=1); exact; repeatable")


def start_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--state", metavar="S", help="the start state: a name, an unnamed state's u and 8 digits as tables "
                   "print it, or {atoms} (default: the scenario's initial state)")


def json_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print JSON")


def conventions_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--conventions", choices=sorted(CONVENTIONS), default="default",
                   help="default (sup/inf of {} = 0, dead ends have no future), inf-empty-one (inf {} = 1) "
                        "or stutter (a dead end loops on itself); see docs/architecture.md")


def solver_timeout_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--solver-timeout", type=seconds, metavar="SECONDS", help="time limit of one solver call (default: none)")


def engine_options(p: argparse.ArgumentParser, help: str = "which engine computes (default: reference)",
                   show_encoding: bool = True, default: str = "reference") -> None:
    p.add_argument("--engine", choices=CLI_ENGINES, default=default,
                   help=f"{help}. " + described({e: ENGINE_DOES[e] for e in CLI_ENGINES}))
    p.add_argument("--asp-encoding", choices=tuple(AspEncoding), default=AspEncoding.EXPLICIT,
                   help="with --engine asp: the explicit or the factored encoding (scenarios only)"
                   if show_encoding else argparse.SUPPRESS)


def engine_and_json(p: argparse.ArgumentParser, help: str = "which engine computes (default: reference)") -> None:
    engine_options(p, help)
    conventions_option(p)
    solver_timeout_option(p)
    json_option(p)


def cluster_options(p: argparse.ArgumentParser, executor: bool = False) -> None:
    if executor:
        p.add_argument("--executor", choices=("auto", "in-process", "pool", "dask"), default="auto",
                       help="where the cells run (default auto: the first cell's CPU time times the cells, the "
                            "estimated work, decides: under 0.1 s in this process, under 300 s a pool of forked "
                            "processes, else the embedded Dask cluster; --workers or --scheduler: Dask)")
    p.add_argument("--workers", type=positive_at_most(MAX_WORKERS, "each a process of its own"), metavar="N",
                   help="worker processes of the embedded Dask cluster (default: this machine's cores, at most "
                        "one per cell)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on an existing Dask cluster, e.g. tcp://10.0.0.5:8786 (its workers need "
                        "proactive-logic and the scenario at the same path); default: an embedded LocalCluster")


def command(module: str, name: str):
    """``set_defaults(func=...)``: the command ``name`` of ``proactive_logic.cli.<module>``,
    imported when it runs (parsing, ``--help`` and ``--version`` import no command's module)."""

    def run(args: argparse.Namespace) -> int:
        import importlib

        return getattr(importlib.import_module(f"{__package__}.{module}"), name)(args)
    run.__qualname__ = run.__name__ = name
    return run
