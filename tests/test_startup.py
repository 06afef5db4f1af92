"""Start-up: a command imports only what it uses (issue 34's item 3; times in benchmarks/).

Counted as modules, not seconds, so that the verdict does not depend on the
machine's speed: ``--version`` and ``--help`` build the parser and nothing else."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("numpy", "z3", "clingo", "lark", "unified_planning", "matplotlib", "dask",
         "proactive_logic.pipeline", "proactive_logic.engines", "proactive_logic.hirr", "proactive_logic.loop",
         "proactive_logic.scenario", "proactive_logic.ltlf", "proactive_logic.verify")


def imported(*argv: str) -> set[str]:
    code = ("import sys, json\nfrom proactive_logic.cli import main\n"
            "code = main(%r)\nprint(json.dumps(sorted(sys.modules)), file=sys.stderr)\n" % (list(argv),))
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return set(json.loads(done.stderr.strip().splitlines()[-1]))


@pytest.mark.parametrize("argv", [("--version",), ("--help",), ("check", "--help")])
def test_the_parser_imports_no_command_and_no_solver(argv):
    modules = imported(*argv)
    loaded = sorted(m for m in modules if any(m == h or m.startswith(h + ".") for h in HEAVY))
    assert loaded == [], f"{' '.join(argv)} imported {', '.join(loaded)}"
    assert not any(m.startswith("proactive_logic.cli.") and m.rsplit(".", 1)[1] in
                   {"commands", "check", "systems", "sweep", "synthesize"} for m in modules)


def test_a_command_still_runs_after_the_lazy_parser():
    modules = imported("opps", "hiking", "--json")
    assert "proactive_logic.cli.systems" in modules
