"""Start-up: a command imports only what it uses (issue 34's item 3; times in benchmarks/).

Counted as modules, not seconds, so that the verdict does not depend on the
machine's speed: ``--version`` and ``--help`` build the parser and nothing else."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from hypothesis import given, settings

from ltlf_strategies import formulas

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


# what a question at one state imports: neither the planner nor a solver nor the property grammar
NOT_FOR_OPPS = ("z3", "clingo", "lark", "unified_planning", "matplotlib", "dask", "msgspec", "stormpy",
                "proactive_logic.hirr", "proactive_logic.loop", "proactive_logic.ltlf", "proactive_logic.verify.smt")


@pytest.mark.parametrize("source", ["scenario", "explicit file"])
def test_opps_imports_only_what_a_question_at_one_state_uses(tmp_path, source):
    system = "hiking"
    if source == "explicit file":
        system = str(tmp_path / "hiking.json")
        assert subprocess.run([sys.executable, "-m", "proactive_logic", "export", "hiking", "--slice", "-o", system],
                              capture_output=True, timeout=120).returncode == 0
    modules = imported("opps", system, "--state", "s1.0")
    loaded = sorted(m for m in modules if any(m == h or m.startswith(h + ".") for h in NOT_FOR_OPPS))
    assert loaded == [], f"opps on {source} imported {', '.join(loaded)}"


def test_a_property_is_read_by_the_stored_parser_without_lark():
    modules = imported("check", "hiking", "--policy", "none", "--property", "G true", "-H", "1", "--checker", "explicit")
    assert "proactive_logic.ltlf.parser_tables" in modules and not any(m.split(".")[0] == "lark" for m in modules)


@settings(max_examples=200, deadline=None)
@given(formulas(["a", "b", "outside(user)", "time(3)"], ["warn", "tell(leave_home)"], max_leaves=8, goals=["hike"]))
def test_the_stored_parser_is_the_grammars(formula):
    """Built from this grammar (its digest) and parsing every formula as Lark does from the grammar."""
    import lark
    from proactive_logic.ltlf import parser_tables, standalone
    from proactive_logic.ltlf.grammar import GRAMMAR, OPTIONS
    assert parser_tables.GRAMMAR_DIGEST == standalone.GRAMMAR_DIGEST, \
        "the stored parser is not current: run `python -m proactive_logic.ltlf.standalone`"
    built, stored = _parsers(lark, GRAMMAR, OPTIONS, parser_tables)
    for text in (str(formula), "G (des >= 1/2 -> eq > 0.25)", "F<=3 x & X !y | z"):
        assert _shape(built.parse(text)) == _shape(stored.parse(text)), text


def _shape(node):
    """A parse tree as nested tuples: rule names, token types and texts, positions (either Lark's classes)."""
    if hasattr(node, "children"):
        return (str(node.data), node.meta.line, node.meta.column, tuple(_shape(c) for c in node.children))
    return (node.type, str(node), node.line, node.column)


_BUILT: list = []


def _parsers(lark, grammar, options, tables):
    if not _BUILT:
        _BUILT.extend((lark.Lark(grammar, **options), tables.Lark_StandAlone()))
    return _BUILT
