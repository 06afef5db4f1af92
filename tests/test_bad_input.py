"""Bad input: one line naming the file, the place and the problem; exit code 2;
no traceback; nothing half-written."""

import shutil
import subprocess
import sys

import pytest

from conftest import HIKING, ROOT
from proactive_logic.cli import main

GOOD_JSON = """{"format": "proactive-logic/explicit-system@1",
 "states": {"s0": {"atoms": ["a"], "des": "1"}, "s1": {"atoms": ["b"], "des": "0.6"}},
 "free_run": {"s0": ["s1"]}, "actions": {"clean": {"s1": ["s0"]}}, "horizon": 2}"""


def run(capsys, argv):
    code = main(argv)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def check(capsys, argv, *expected):
    code, out, err = run(capsys, argv)
    assert code == 2, (code, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for text in expected:
        assert text in lines[0], (text, lines[0])
    return lines[0]


JSON_CASES = {
    "malformed": ('{"format": ', ["line 1 column", "malformed JSON"]),
    "unknown-state-in-free-run": (GOOD_JSON.replace('"s0": ["s1"]', '"s0": ["zz"]'), ["free_run.s0", "unknown state 'zz'"]),
    "unknown-state-in-action": (GOOD_JSON.replace('"s1": ["s0"]', '"s1": ["s9"]'), ["actions.clean.s1", "unknown state 's9'"]),
    "des-out-of-range": (GOOD_JSON.replace('"0.6"', '"1.5"'), ["states.s1.des", "outside [0, 1]"]),
    "des-negative": (GOOD_JSON.replace('"0.6"', "-0.2"), ["states.s1.des", "outside [0, 1]"]),
    "des-not-a-number": (GOOD_JSON.replace('"0.6"', '"high"'), ["states.s1.des", "not a decimal"]),
    "des-missing": (GOOD_JSON.replace(', "des": "0.6"', ""), ["states.s1", "missing des"]),
    "empty-result-set": (GOOD_JSON.replace('"s1": ["s0"]', '"s1": []'), ["actions.clean.s1", "result set is empty"]),
    "negative-horizon": (GOOD_JSON.replace('"horizon": 2', '"horizon": -1'), ["horizon", ">= 0"]),
    "fractional-horizon": (GOOD_JSON.replace('"horizon": 2', '"horizon": 1.5'), ["horizon", "whole number"]),
    "wrong-format": (GOOD_JSON.replace("explicit-system@1", "explicit-system@9"), ["format"]),
    "huge-exponent": (GOOD_JSON.replace('"0.6"', "1e999999999"), ["states.s1.des", "exponent"]),
    "huge-exponent-string": (GOOD_JSON.replace('"0.6"', '"1e-99999999"'), ["states.s1.des", "exponent"]),
    "underscore-in-number": (GOOD_JSON.replace('"0.6"', '"0_6"'), ["states.s1.des", "not a decimal"]),
    "deeply-nested": ('{"states": ' + "[" * 100000 + "]" * 100000 + "}", ["nested too deeply"]),
    "missing-states": ('{"format": "proactive-logic/explicit-system@1"}', ["missing key 'states'"]),
    "action-name-with-space": (GOOD_JSON.replace('"clean"', '"clean up"'), ["actions.clean up", "not of the form"]),
    "action-name-empty": (GOOD_JSON.replace('"clean"', '""'), ["actions.", "not of the form"]),
    "atom-with-variable": (GOOD_JSON.replace('["b"]', '["p(?x)"]'), ["states.s1.atoms[0]", "ground"]),
    "unknown-key": (GOOD_JSON.replace('"horizon"', '"horizn"'), ["horizn", "unknown key"]),
    "atoms-not-strings": (GOOD_JSON.replace('["b"]', "[1]"), ["states.s1.atoms[0]", "expected a string"]),
    "nan": (GOOD_JSON.replace('"0.6"', "NaN"), ["NaN"]),
    "duplicate-key": (GOOD_JSON.replace('"horizon": 2', '"horizon": 2, "horizon": 3'), ["duplicate key 'horizon'"]),
}


@pytest.mark.parametrize("name", JSON_CASES)
def test_bad_explicit_json(tmp_path, capsys, name):
    text, expected = JSON_CASES[name]
    path = tmp_path / "sys.json"
    path.write_text(text)
    check(capsys, ["opps", str(path), "--state", "s0"], str(path), *expected)


def test_unknown_state_on_the_command_line(tmp_path, capsys):
    path = tmp_path / "sys.json"
    path.write_text(GOOD_JSON)
    check(capsys, ["opps", str(path), "--state", "nowhere"], "--state", "unknown state 'nowhere'")
    check(capsys, ["opps", str(HIKING), "--state", "s9"], "scenario.toml", "unknown state 's9'")


def test_missing_file(tmp_path, capsys):
    check(capsys, ["opps", str(tmp_path / "none.json"), "--state", "s0"], "none.json", "no such file")


def test_bad_command_line(capsys):
    check(capsys, ["opps", str(HIKING), "--state", "s0", "--horizon", "-1"], "--horizon", ">= 0")
    check(capsys, ["run", str(HIKING), "--mode", "dance"], "--mode")
    check(capsys, ["run", str(HIKING), "--run", "nope"], "no observed run labelled 'nope'")


def scenario_copy(tmp_path, file="scenario.toml", old=None, new=None):
    target = tmp_path / "scn"
    shutil.copytree(HIKING, target)
    if old is not None:
        path = target / file
        text = path.read_text()
        assert old in text, old
        path.write_text(text.replace(old, new, 1))
    return target


SCENARIO_CASES = {
    "malformed-toml": ("scenario.toml", 'lookahead = 2', "lookahead = = 2", ["scenario.toml", "malformed TOML", "line"]),
    "unknown-predicate": ("scenario.toml", 'if = ["breakfast(user)"]', 'if = ["brekfast(user)"]', ["free_run.breakfast_ends.if[0]", "unknown predicate 'brekfast'"]),
    "unknown-object": ("scenario.toml", '"gathered(compass)", "gathered(water_bottle)", "outside(user)"]', '"gathered(kompass)"]', ["goals.hiking[1]", "unknown object 'kompass'"]),
    "wrong-arity": ("scenario.toml", 'if = ["dishes_dirty"]', 'if = ["dishes_dirty(user)"]', ["free_run.human_cleans.if[0]", "takes 0 argument"]),
    "des-out-of-range": ("scenario.toml", 'des = "0.4"', 'des = "4"', ["desirability.rule.outdoors_in_rain.des", "outside [0, 1]"]),
    "des-float": ("scenario.toml", 'des = "0.4"', "des = 0.4", ["desirability.rule.outdoors_in_rain.des", "floats are not exact"]),
    "unknown-scheme-action": ("scenario.toml", 'action = "warn"', 'action = "shout"', ["schemes.warn.action", "unknown PDDL action 'shout'"]),
    "unknown-state-in-run": ("scenario.toml", 'states = ["s0", "s1.0"', 'states = ["s0", "s1.9"', ["runs[0].states[1]", "unknown state 's1.9'"]),
    "negative-lookahead": ("scenario.toml", "lookahead = 2", "lookahead = -2", ["lookahead", ">= 0"]),
    "negative-horizon": ("scenario.toml", "lookahead = 2", "horizon = -2", ["horizon", ">= 0"]),  # the old spelling
    "both-spellings": ("scenario.toml", "lookahead = 2", "lookahead = 2\nhorizon = 2", ["horizon", "not both"]),
    "unknown-key": ("scenario.toml", "[clock]\natom", "[clock]\nclock_speed = 2\natom", ["clock.clock_speed", "unknown key"]),
    "unbound-variable": ("scenario.toml", 'if = ["brought(?o)"]', 'if = ["!brought(?o)"]', ["desirability.rule.unrequested_fetch.if[0]", "variable ?o"]),
    "empty-outcomes": ("scenario.toml", 'outcomes = [["!dishes_dirty", "!dishes_half_dirty"],\n            ["!dishes_dirty", "dishes_half_dirty"]]', "outcomes = []", ["schemes.clean.outcomes", "non-empty"]),
    "bad-atom-syntax": ("scenario.toml", 'if = ["dishes_dirty"]', 'if = ["dishes dirty("]', ["free_run.human_cleans.if[0]", "not an atom"]),
    "malformed-domain": ("domain.pddl", "(:action warn", "(:action warn (((", ["domain.pddl", "cannot read PDDL"]),
    "malformed-problem": ("problem.pddl", "(:init", "(:inot", ["problem.pddl", "cannot read PDDL"]),
    "unknown-pddl-type": ("problem.pddl", "- weather)", "- weathr)", ["problem.pddl", "undefined name 'weathr'"]),
    "other-domain": ("problem.pddl", "(:domain hiking)", "(:domain cooking)", ["problem.pddl", "line 4", "'cooking'"]),
    "des-underscore": ("scenario.toml", 'des = "0.4"', 'des = "0_4"', ["desirability.rule.outdoors_in_rain.des", "not a decimal"]),
    "domain-is-a-directory": ("scenario.toml", 'domain = "domain.pddl"', 'domain = "."', ["is a directory"]),
}


@pytest.mark.parametrize("name", SCENARIO_CASES)
def test_bad_scenario(tmp_path, capsys, name):
    file, old, new, expected = SCENARIO_CASES[name]
    target = scenario_copy(tmp_path, file, old, new)
    check(capsys, ["run", str(target)], *expected)


def test_missing_pddl_file(tmp_path, capsys):
    target = scenario_copy(tmp_path)
    (target / "problem.pddl").unlink()
    check(capsys, ["run", str(target)], "problem.pddl", "no such file")


def test_nothing_half_written(tmp_path, capsys):
    target = scenario_copy(tmp_path, "scenario.toml", 'des = "0.4"', 'des = "4"')
    out = tmp_path / "out.json"
    check(capsys, ["export", str(target), "-o", str(out)], "outside [0, 1]")
    assert not out.exists()
    check(capsys, ["export", str(HIKING), "-o", str(tmp_path / "no" / "dir" / "x.json")], "does not exist")
    check(capsys, ["export", str(HIKING), "-o", str(tmp_path)], "is a directory")
    check(capsys, ["export", str(HIKING), "-o", "/proc/x.json"], "/proc/x.json", "cannot write")
    assert list(tmp_path.glob("**/*.tmp")) == []


def test_no_traceback_from_the_installed_command(tmp_path):
    path = tmp_path / "sys.json"
    path.write_text(GOOD_JSON.replace('"0.6"', '"7"'))
    proc = subprocess.run(
        [sys.executable, "-m", "proactive_logic", "opps", str(path), "--state", "s0"],
        capture_output=True, text=True, cwd=ROOT,
    )
    assert proc.returncode == 2
    assert proc.stdout == "" and proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "states.s1.des" in proc.stderr
