"""Issue 14's reproductions (hostile inputs, outputs and signals), each run
through ``main()`` or the installed command: a documented exit code, one
stderr line, no traceback, no file changed that was not asked for."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from proactive_logic.cli import main

ROOT = Path(__file__).resolve().parent.parent
HIKING = ROOT / "examples" / "hiking"


def run(capsys, argv) -> tuple[int, str]:
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err
    return code, err


def one_line_error(capsys, argv, code=2) -> str:
    got, err = run(capsys, argv)
    assert got == code, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


@pytest.fixture
def hiking_copy(tmp_path):
    target = tmp_path / "hiking"
    shutil.copytree(HIKING, target)
    return target


def edit_scenario(directory: Path, old: str, new: str) -> None:
    file = directory / "scenario.toml"
    text = file.read_text()
    assert old in text
    file.write_text(text.replace(old, new, 1))


# D1 deep nesting, D2 types
def test_deeply_nested_toml_and_goals_are_bad_input(capsys, hiking_copy, tmp_path):
    edit_scenario(hiking_copy, 'lookahead = 2 ', "extra = " + "[" * 1000 + "]" * 1000 + "\nlookahead = 2 ")
    assert "nested" in one_line_error(capsys, ["opps", hiking_copy, "--state", "s0"])
    goals = tmp_path / "goals.txt"
    goals.write_text("(and " * 1000 + "(gathered hat)" + ")" * 1000 + "\n")
    err = one_line_error(capsys, ["recognize", "--domain", HIKING / "domain.pddl", "--problem", HIKING / "problem.pddl",
                                  "--goals", goals])
    assert "nested more than" in err and len(err) < 400


def test_a_long_extends_chain_is_refused(capsys, tmp_path):
    (tmp_path / "s0.toml").write_text((HIKING / "scenario.toml").read_text()
                                      .replace('domain = "domain.pddl"', f'domain = "{HIKING / "domain.pddl"}"')
                                      .replace('problem = "problem.pddl"', f'problem = "{HIKING / "problem.pddl"}"'))
    for i in range(1, 41):
        (tmp_path / f"s{i}.toml").write_text(f'extends = "s{i - 1}.toml"\n')
    assert "extend each other" in one_line_error(capsys, ["opps", tmp_path / "s40.toml", "--state", "s0"])


def test_states_given_as_an_array_are_bad_input(capsys, hiking_copy):
    text = (hiking_copy / "scenario.toml").read_text()
    start, end = text.index("[states]"), text.index("# ----------------------------------------------------------- observed runs")
    (hiking_copy / "scenario.toml").write_text(text[:start] + text[end:])
    edit_scenario(hiking_copy, "lookahead = 2 ", 'states = [["s0"]]\nlookahead = 2 ')
    assert "states: expected a table" in one_line_error(capsys, ["opps", hiking_copy, "--state", "s0"])


# D3 file names, D4 non-regular files
@pytest.mark.parametrize("name", ["x" * 300, "a\x00b"])
def test_impossible_file_names_are_bad_input(capsys, hiking_copy, tmp_path, name):
    escaped = name.replace(chr(0), "\\u0000")
    edit_scenario(hiking_copy, 'problem = "problem.pddl"', f'problem = "problem.pddl"\nextends = "{escaped}"')
    one_line_error(capsys, ["opps", hiking_copy, "--state", "s0"])
    one_line_error(capsys, ["export", HIKING, "-o", tmp_path / ("y" * 300)])
    (tmp_path / "file").write_text("")
    one_line_error(capsys, ["prove", "--theorem", "equilibrium-iff-no-opportunity", "--bound", "1",
                            "--output-dir", tmp_path / "file"])


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="FIFOs")
def test_fifos_and_devices_are_refused_before_they_are_opened(capsys, hiking_copy, tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    for argv in (["opps", fifo, "--state", "s0"], ["opps", "/dev/zero", "--state", "s0"],
                 ["check", HIKING, "--all", "--properties", fifo]):
        assert "not a regular file" in one_line_error(capsys, argv)
    edit_scenario(hiking_copy, 'problem = "problem.pddl"', 'problem = "problem.pddl"\nextends = "/dev/null"')
    assert "not a regular file" in one_line_error(capsys, ["opps", hiking_copy, "--state", "s0"])


# D5 one line
def test_a_newline_in_a_name_stays_on_one_line(capsys, tmp_path):
    system = tmp_path / "s.json"
    system.write_text('{"format": "proactive-logic/explicit-system@1", "states": {"s0": {"des": "1"}},'
                      ' "actions": {"a\\nb": {"s0": ["s0"]}}}')
    assert "\\n" in one_line_error(capsys, ["opps", system, "--state", "s0"])


# D7 describe
@pytest.mark.parametrize("describe, ok", [("gather {o}", True), ("{{braces}} for {o}", True), ("gather {o.zzz}", False),
                                          ("{o.__class__.__mro__}", False), ("{o:>300000000}", False), ("{x}", False),
                                          ("lone { brace", False)])
def test_describe_is_a_template_not_a_format_string(capsys, hiking_copy, describe, ok):
    edit_scenario(hiking_copy, 'describe = "gather {o}"', f'describe = "{describe}"')
    if ok:
        assert run(capsys, ["run", hiking_copy, "--mode", "eqm"])[0] == 0
    else:
        assert "schemes.gather.describe" in one_line_error(capsys, ["run", hiking_copy, "--mode", "eqm"])


# D8 generated files, D9 the facts runner
def test_a_file_name_never_becomes_a_clause(capsys, tmp_path):
    name = tmp_path / "h.lp\n:- at(0,0).\n%"
    code, _ = run(capsys, ["check", HIKING, "--policy", "none", "--property", "G des >= 0", "--facts-out", name])
    assert code == 0
    lines = name.read_text().splitlines()
    assert all(not line.startswith(":-") for line in lines[:3]) and lines[2].startswith("% run:")
    from proactive_logic.loop.asp_check import main as replay

    assert replay([str(name), "4"]) == 0


def test_the_facts_runner_reports_a_missing_file_on_one_line():
    done = subprocess.run([sys.executable, "-m", "proactive_logic.loop.asp_check", "missing.lp", "3"],
                          capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and "Traceback" not in done.stderr


# D10 bounds
@pytest.mark.parametrize("argv", [["opps", HIKING, "--state", "s0", "-K", "10000000000000000000"],
                                  ["check", HIKING, "--policy", "none", "--property", "G des >= 0", "-H", "2147483648"],
                                  ["crosscheck", HIKING, "--solver-timeout", "inf"],
                                  ["run", "--planner-timeout", "nan"]])
def test_numbers_beyond_the_bounds_are_refused(capsys, argv):
    one_line_error(capsys, argv)


def test_a_lookahead_beyond_the_bound_in_a_file_is_refused(capsys, hiking_copy):
    edit_scenario(hiking_copy, "lookahead = 2 ", "lookahead = 100001 ")
    assert "at most 10000" in one_line_error(capsys, ["opps", hiking_copy, "--state", "s0"])


# D11, D12 outputs
def test_an_output_never_replaces_an_input_or_another_output(capsys, hiking_copy, tmp_path):
    before = {p.name: p.read_bytes() for p in hiking_copy.iterdir()}
    one_line_error(capsys, ["export", hiking_copy, "-o", hiking_copy / "scenario.toml"])
    one_line_error(capsys, ["check", hiking_copy, "--policy", "none", "--property", "F des < 0",
                            "--trace-out", hiking_copy / "domain.pddl"])
    one_line_error(capsys, ["check", hiking_copy, "--policy", "none", "--property", "F des < 0",
                            "--trace-out", tmp_path / "t.json", "--facts-out", tmp_path / "t.json"])
    assert not (tmp_path / "t.json").exists()
    assert {p.name: p.read_bytes() for p in hiking_copy.iterdir()} == before


def test_a_symlink_output_writes_its_target_and_a_fifo_is_refused(capsys, tmp_path):
    target, link = tmp_path / "real.json", tmp_path / "link.json"
    link.symlink_to(target)
    assert run(capsys, ["export", HIKING, "--slice", "--state", "s1.0", "-o", link])[0] == 0
    assert link.is_symlink() and target.is_file()
    if hasattr(os, "mkfifo"):
        os.mkfifo(tmp_path / "fifo")
        assert "not a regular file" in one_line_error(capsys, ["export", HIKING, "--slice", "--state", "s1.0",
                                                               "-o", tmp_path / "fifo"])
    assert not list(tmp_path.glob(".*.tmp"))


# D13 signals
@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_ends_a_command_with_its_exit_code_and_no_traceback(tmp_path, sig, code):
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from generate_scenario import generate

    directory = generate(tmp_path / "g20", 20)
    env = dict(os.environ, PROACTIVE_CACHE_DIR="off")
    # the integrated policy on 20 objects: over a minute of planning and EqM in this process
    process = subprocess.Popen([sys.executable, "-m", "proactive_logic", "check", str(directory), "--policy", "integrated",
                                "--property", "G des >= 0"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env, cwd=tmp_path,
                               # a job started in the background inherits SIGINT ignored (as a shell's `&` does):
                               # give the command the disposition a terminal gives it
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(5)
    process.send_signal(sig)
    _, err = process.communicate(timeout=600)
    assert process.returncode == code, err
    assert "Traceback" not in err and err.count("\n") <= 1
    assert not list(tmp_path.rglob("*.tmp"))


# D14 trace files
def test_a_trace_file_with_duplicate_keys_is_refused(capsys, tmp_path):
    trace = tmp_path / "t.json"
    trace.write_text('{"format": "proactive-logic/trace@1", "format": "proactive-logic/trace@1", "steps": []}')
    assert "duplicate key" in one_line_error(capsys, ["graph", HIKING, "--trace", trace, "-o", tmp_path / "g.svg"])


# D6 names are not math text
def test_a_dollar_name_is_drawn_as_written(capsys, tmp_path):
    system = tmp_path / "s.json"
    system.write_text('{"format": "proactive-logic/explicit-system@1", "states": {"$\\\\frac$": {"des": "1"},'
                      ' "b": {"des": "0"}}, "free_run": {"$\\\\frac$": ["b"]}}')
    out = tmp_path / "g.svg"
    assert run(capsys, ["graph", system, "--state", "$\\frac$", "-o", out])[0] == 0
    assert "$\\frac$" in out.read_text()


# D15 the trace's choices are the policy's
def test_an_edited_action_in_a_trace_is_refused(capsys, tmp_path):
    import json

    trace = tmp_path / "t.json"
    assert run(capsys, ["check", HIKING, "--policy", "none", "--property", "G !outside(user)", "--trace-out", trace])[0] == 1
    assert run(capsys, ["graph", HIKING, "--trace", trace, "-o", tmp_path / "g.svg"])[0] == 0
    data = json.loads(trace.read_text())
    data["steps"][0]["enacted"] = "warn"
    trace.write_text(json.dumps(data))
    assert "steps[0].enacted" in one_line_error(capsys, ["graph", HIKING, "--trace", trace, "-o", tmp_path / "h.svg"])


# found by the fuzz suite: beta * Delta beyond decimal's exponent range
@pytest.mark.parametrize("priors", [False, True])
def test_a_huge_beta_is_a_posterior_not_an_overflow(capsys, tmp_path, priors):
    import json

    breakfast = ROOT / "examples" / "breakfast"
    argv = ["recognize", "--domain", breakfast / "domain.pddl", "--problem", breakfast / "problem.pddl",
            "--goals", breakfast / "goals.txt", "--observations", breakfast / "observations.txt",
            "--method", "cost-difference", "--json", "--beta", "1151293"]
    if priors:
        goals = [line for line in (breakfast / "goals.txt").read_text().splitlines() if line.strip() and not line.startswith(";")]
        (tmp_path / "priors.txt").write_text("".join(f"{p} {g}\n" for p, g in zip(["1/2", "1/4", "1/4"], goals)))
        argv += ["--priors", tmp_path / "priors.txt"]
    assert main([str(a) for a in argv]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["intention"] == "(made_breakfast)"
    assert result["posterior"]["(made_breakfast)"] == "1.000000000000"
    assert set(result["posterior"].values()) == {"1.000000000000", "0.000000000000"}
