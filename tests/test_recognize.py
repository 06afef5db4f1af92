"""`proactive recognize` and the planner's failures, with the real planner."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT
from proactive_logic.cli import main

BREAKFAST = ROOT / "examples" / "breakfast"


def args(*extra, goals=None, observations=None, domain=None):
    out = ["recognize", "--domain", str(domain or BREAKFAST / "domain.pddl"), "--problem", str(BREAKFAST / "problem.pddl"),
           "--goals", str(goals or BREAKFAST / "goals.txt")]
    if observations:
        out += ["--observations", str(observations)]
    return out + list(extra)


def test_json_contract(capsys):
    assert main(args("--json", observations=BREAKFAST / "observations.txt")) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"method", "plan_lengths", "plan_costs", "intention", "plan", "next_action"}
    assert out["method"] == "shortest-plan"
    assert out["plan_lengths"] == {"(made_breakfast)": 2, "(made_sandwich)": 3, "(and (taken bread) (taken butter))": 1}
    assert out["plan_costs"] == out["plan_lengths"]  # unit costs
    assert out["intention"] == "(and (taken bread) (taken butter))"
    assert out["plan"] == ["take(butter)"] and out["next_action"] == "take(butter)"


def test_tie_means_no_intention(tmp_path, capsys):
    goals = tmp_path / "goals.txt"
    goals.write_text("(taken ham)\n(taken jam)\n")
    assert main(args("--json", goals=goals)) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["intention"] is None and out["plan"] == [] and out["next_action"] is None


def test_fulfilled_goal_is_not_the_intention(tmp_path, capsys):
    goals, obs = tmp_path / "goals.txt", tmp_path / "obs.txt"
    goals.write_text("(taken bread)\n(made_sandwich)\n")
    obs.write_text("take(bread)\n")
    assert main(args("--json", goals=goals, observations=obs)) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["plan_lengths"]["(taken bread)"] == 0 and out["intention"] == "(made_sandwich)"


def one_line_error(capsys, argv, code, *expected):
    assert main(argv) == code
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0]
    for text in expected:
        assert text in err[0], (text, err[0])


@pytest.mark.parametrize(
    "content, expected",
    [("(made_breakfast)\n(taken bred)\n", ["line 2", "unknown object 'bred'"]),
     ("(eaten bread)\n", ["line 1", "unknown predicate 'eaten'"]),
     ("(and (taken bread)\n", ["line 1", "missing ')'"]),
     ("(or (taken bread) (taken jam))\n", ["line 1", "unsupported expression"]),
     ("; nothing\n", ["no goals"]),
     ("(taken bread)\n(taken  bread)\n", ["line 2", "already on line 1"])],
)
def test_bad_goals(tmp_path, capsys, content, expected):
    goals = tmp_path / "goals.txt"
    goals.write_text(content)
    one_line_error(capsys, args(goals=goals), 2, str(goals), *expected)


def test_inapplicable_observation_names_its_line(tmp_path, capsys):
    obs = tmp_path / "obs.txt"
    obs.write_text("(take bread)\n(take bread)\n")
    one_line_error(capsys, args(observations=obs), 2, "line 2", "not applicable")
    obs.write_text("(fly away)\n")
    one_line_error(capsys, args(observations=obs), 2, "line 1", "unknown action 'fly'")


def test_unsupported_pddl_is_not_unsolvable(tmp_path, capsys):
    domain = tmp_path / "domain.pddl"
    text = (BREAKFAST / "domain.pddl").read_text()
    domain.write_text(text.replace(":effect (toasted ?f))", ":effect (when (taken jam) (toasted ?f)))"))
    one_line_error(capsys, args("--planner", "fast-downward-opt", domain=domain), 5, "does not support")
    assert main(args("--json", domain=domain)) == 0  # the in-process planner takes conditional effects


def test_planner_timeout(capsys):
    one_line_error(capsys, args("--planner", "fast-downward-opt", "--planner-timeout", "0.001"), 4, "no answer within 0.001 s")


def test_unknown_planner(capsys):
    one_line_error(capsys, args("--planner", "no-such-planner"), 3, "no planner named 'no-such-planner'")


@pytest.fixture(scope="module")
def broken_fast_downward(tmp_path_factory):
    """A copy of up_fast_downward whose search binary we can break or remove."""
    import up_fast_downward

    source = Path(up_fast_downward.__file__).parent
    root = tmp_path_factory.mktemp("fd")
    target = root / "up_fast_downward"
    shutil.copytree(source, target, copy_function=os.symlink, ignore=shutil.ignore_patterns("__pycache__"))
    for real in ("downward/fast-downward.py", "downward/driver"):
        (target / real).unlink() if (target / real).is_symlink() else shutil.rmtree(target / real)
        copy = shutil.copytree if (source / real).is_dir() else shutil.copy
        copy(source / real, target / real)
    return root, target / "downward" / "builds" / "release" / "bin" / "downward"


def run_with(root, *argv):
    env = dict(os.environ, PYTHONPATH=str(root))
    return subprocess.run([sys.executable, "-m", "proactive_logic", *argv], capture_output=True, text=True, env=env, cwd=ROOT)


def test_broken_and_missing_planner_binary(broken_fast_downward):
    root, binary = broken_fast_downward
    binary.unlink()
    binary.write_text("#!/bin/sh\necho 'Segmentation fault' >&2\nexit 139\n")
    binary.chmod(0o755)
    proc = run_with(root, *args("--planner", "fast-downward-opt"))
    assert proc.returncode == 3 and proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "INTERNAL_ERROR" in proc.stderr and "Segmentation fault" in proc.stderr
    binary.unlink()
    proc = run_with(root, *args("--planner", "fast-downward-opt"))
    assert proc.returncode == 3 and proc.stderr.count("\n") == 1 and "Could not find 'downward'" in proc.stderr


def test_run_reports_planner_failures_too(capsys):
    one_line_error(capsys, ["run", "--mode", "hirr", "--planner", "fast-downward-opt", "--planner-timeout", "0.001"], 4,
                   "--planner-timeout")


def test_numeric_fluents_are_unsupported_not_bad_input(tmp_path, capsys):
    domain = tmp_path / "domain.pddl"
    text = (BREAKFAST / "domain.pddl").read_text()
    text = text.replace("(:action take ", "(:functions (cost))\n  (:action take ").replace(
        ":effect (taken ?f))", ":effect (and (taken ?f) (increase (cost) 1)))").replace(
        ":requirements :strips", ":requirements :strips :numeric-fluents")
    domain.write_text(text)
    one_line_error(capsys, args(domain=domain), 5, "numeric fluents are not supported")
