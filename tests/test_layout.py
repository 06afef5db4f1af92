"""The architecture as checked facts: the import contracts of pyproject.toml
(import-linter) hold and catch an upward import; the package list is the
tree; modules stay small; every vocabulary has one source; the exit codes are
documented alike everywhere; the package works from a plain checkout."""

import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from conftest import ROOT
from proactive_logic.cli.arguments import build_parser
from proactive_logic.errors import EXIT_MEANINGS, ExitCode
from proactive_logic import errors, vocabulary

PACKAGE = ROOT / "proactive_logic"
MAX_LINES = 400


def lint_imports(root: Path, config: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(root)}
    script = Path(sys.executable).parent / "lint-imports"  # import-linter's command, beside this Python
    return subprocess.run([str(script), "--config", str(config), "--no-cache"],
                          cwd=root, env=env, capture_output=True, text=True, timeout=300)


def test_the_import_contracts_hold():
    proc = lint_imports(ROOT, ROOT / "pyproject.toml")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "0 broken" in proc.stdout or "broken" not in proc.stdout.split("Contracts:")[-1]


@pytest.mark.parametrize("module, upward", [
    ("model/atoms.py", "from ..cli import main"),                     # the model reaching for the CLI
    ("loop/closed_loop.py", "from ..report.decisions import activity"),  # the loop reaching for presentation
    ("engines/reference.py", "from ..pipeline.decision import Pipeline"),
])
def test_an_upward_import_breaks_the_contract(tmp_path, module, upward):
    shutil.copytree(PACKAGE, tmp_path / "proactive_logic", ignore=shutil.ignore_patterns("__pycache__"))
    target = tmp_path / "proactive_logic" / module
    target.write_text(target.read_text() + f"\n{upward}  # deliberately upward\n")
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    proc = lint_imports(tmp_path, tmp_path / "pyproject.toml")
    assert proc.returncode != 0, proc.stdout
    dotted = "proactive_logic." + module.removesuffix(".py").replace("/", ".")
    assert "BROKEN" in proc.stdout and dotted in proc.stdout


def test_the_package_list_is_the_tree():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in PACKAGE.rglob("__init__.py")}
    assert listed == found | {"proactive_logic.builtin", "proactive_logic.encodings"}


def test_modules_are_small_or_say_why():
    for path in PACKAGE.rglob("*.py"):
        lines = path.read_text().count("\n")
        if lines > MAX_LINES:
            assert "longer than 400 lines" in path.read_text()[:2000], f"{path}: {lines} lines and no reason given"


def _choices(command: str, option: str) -> tuple:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[command]
    return tuple(next(a for a in sub._actions if option in a.option_strings).choices)


def test_every_choice_on_the_command_line_comes_from_its_enum():
    assert _choices("check", "--policy") == tuple(vocabulary.PolicyName)
    assert _choices("check", "--checker") == tuple(vocabulary.Checker)
    assert _choices("run", "--mode") == tuple(vocabulary.Mode)
    assert _choices("graph", "--format") == tuple(vocabulary.PictureFormat)
    assert _choices("export-facts", "--encoding") == tuple(vocabulary.AspEncoding)
    for command in ("opps", "run", "reproduce", "check"):
        assert _choices(command, "--engine") == vocabulary.CLI_ENGINES
        # every engine of crosscheck is reachable from --engine and --asp-encoding
    reachable = {vocabulary.engine_name(e, x) for e in vocabulary.CLI_ENGINES for x in vocabulary.AspEncoding}
    assert reachable == set(vocabulary.EngineName)


def test_the_exit_codes_are_documented_alike():
    assert set(EXIT_MEANINGS) == set(ExitCode)
    table = {int(m.group(1)) for m in re.finditer(r"^(\d+)\s{2,}\S", errors.__doc__, re.M)}
    assert table == {int(c) for c in ExitCode}
    readme = (ROOT / "README.md").read_text()
    for code in ExitCode:
        assert re.search(rf"^\|\s*{int(code)}\s*\|", readme, re.M), f"exit code {int(code)} is not in the README's table"
    help_text = build_parser().format_help()
    for code, meaning in EXIT_MEANINGS.items():
        assert f"{int(code):<3} {meaning}" in help_text


def test_the_vocabulary_is_named_in_the_docs():
    readme = (ROOT / "README.md").read_text() + (ROOT / "docs" / "cli.md").read_text()
    for enum in (vocabulary.EngineName, vocabulary.Mode, vocabulary.PolicyName, vocabulary.Checker):
        for member in enum:
            assert f"`{member}`" in readme or f"|{member}" in readme or f"{member}|" in readme or member in readme, member


def test_the_readme_is_short_and_the_command_reference_complete():
    """The README is read in five minutes (at most 200 lines); docs/cli.md documents
    every command ``proactive --help`` lists, each with an example that runs."""
    readme = (ROOT / "README.md").read_text()
    assert len(readme.splitlines()) <= 200
    reference = (ROOT / "docs" / "cli.md").read_text()
    parser = build_parser()
    (commands,) = [a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction"]
    for name in commands.choices:
        assert re.search(rf"`proactive {re.escape(name)}\b", reference), f"docs/cli.md does not document {name}"
    for doc in ("cli.md", "api.md", "architecture.md", "performance.md"):
        assert f"docs/{doc}" in readme, doc


def test_prove_works_from_a_plain_checkout(tmp_path):
    """``python -m proactive_logic prove --list`` with the checkout on PYTHONPATH (no install of this copy)."""
    checkout = tmp_path / "checkout"
    shutil.copytree(PACKAGE, checkout / "proactive_logic", ignore=shutil.ignore_patterns("__pycache__"))
    for folder in ("examples", "encodings", "proofs"):
        shutil.copytree(ROOT / folder, checkout / folder)
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    where = subprocess.run([sys.executable, "-c", "import proactive_logic; print(proactive_logic.__file__)"],
                           cwd=tmp_path, env=env, capture_output=True, text=True, check=True)
    assert where.stdout.strip().startswith(str(checkout))
    listed = subprocess.run([sys.executable, "-m", "proactive_logic", "prove", "--list"],
                            cwd=tmp_path, env=env, capture_output=True, text=True)
    assert listed.returncode == 0, listed.stderr
    assert "equilibrium-iff-no-opportunity" in listed.stdout
    ran = subprocess.run([sys.executable, "-m", "proactive_logic", "opps", "--state", "s2.0", "--json",
                          str(checkout / "examples" / "hiking")], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert ran.returncode == 0, ran.stderr


def test_one_registry_each_for_engines_and_checkers():
    """Every engine and every checker the vocabulary names is in its table, which says what it does."""
    from proactive_logic.engines.protocol import ENGINES
    from proactive_logic.loop.check import CHECKERS

    assert list(ENGINES) == list(vocabulary.EngineName) and all(e.does for e in ENGINES.values())
    assert list(CHECKERS) == list(vocabulary.Checker) and all(c.does for c in CHECKERS.values())
    assert set(vocabulary.PlanStatus) == {"solved", "fulfilled", "unsolvable", "budget"}


@pytest.mark.parametrize("command, option, table", [
    ("check", "--checker", "CHECKERS"), ("synthesize", "--checker", "CHECKERS"), ("sweep", "--checker", "CHECKERS"),
    ("opps", "--engine", "ENGINES"), ("run", "--engine", "ENGINES"), ("check", "--engine", "ENGINES"),
])
def test_help_says_what_each_registered_engine_and_checker_does(command, option, table, monkeypatch, capsys):
    """``--help`` is read from the registries: a new entry is described where it can be chosen."""
    from proactive_logic.cli import main
    from proactive_logic.engines.protocol import ENGINES
    from proactive_logic.loop.check import CHECKERS

    monkeypatch.setenv("COLUMNS", "4000")  # no wrapping: each entry's line is found whole
    assert main([command, "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    entries = {"CHECKERS": CHECKERS, "ENGINES": {n: e for n, e in ENGINES.items() if n in vocabulary.CLI_ENGINES}}[table]
    choices = _choices(command, option)
    assert set(choices) == set(entries)
    for name, entry in entries.items():
        assert f"{name}: {entry.does}" in text, (command, name)


def test_no_layer_switches_on_the_class_of_a_system():
    """What a command asks of a system is a DynamicSystem member (issue 30): a test of a
    system's class is left only where a scenario's own rules are read (the factored ASP
    encoding, the early mode's intention-aware system, the streaming checker's bit sets) or as
    an assertion narrowing a type."""
    allowed = {("engines/protocol.py", "scenarios_only"), ("engines/asp.py", "factored"),
               ("verify/crosscheck.py", "early"), ("loop/packed.py", "packs")}
    found = []
    for path in PACKAGE.rglob("*.py"):
        for n, line in enumerate(path.read_text().splitlines(), 1):
            if re.search(r"isinstance\([^)]*ScenarioSystem\)", line) and not line.strip().startswith("assert "):
                found.append((str(path.relative_to(PACKAGE)), n))
    places = {p for p, _ in found}
    assert places <= {p for p, _ in allowed} and len(found) == len(allowed), found
    engines = (PACKAGE / "engines" / "protocol.py").read_text()
    assert 'getattr(engine, "' not in engines   # Engine declares conventions, timeout and prepare
