"""The command's JSON contracts."""

import json
import shlex

import pytest
from fractions import Fraction

from conftest import HIKING
from proactive_logic.cli import EXAMPLES, main
from proactive_logic.io.explicit_json import read_explicit_system


def run_json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_opps_json_contract(capsys):
    out = run_json(capsys, ["opps", str(HIKING), "--state", "s2.0", "--json"])
    assert set(out) == {"state", "lookahead", "horizon", "engine", "eq", "opportunities", "chosen"}
    assert out["state"] == "s2.0" and out["lookahead"] == out["horizon"] == 2 and out["engine"] == "reference"
    assert out["eq"] == "0"
    assert out["chosen"] == {"type": 5, "action": "warn", "k": 2, "degree": "1"}
    for o in out["opportunities"]:
        assert set(o) == {"type", "action", "k", "degree"}
        assert isinstance(o["type"], int) and " " not in o["action"]
        assert Fraction(o["degree"]) > 0


def test_opps_all_states_and_horizon(capsys):
    out = run_json(capsys, ["opps", str(HIKING), "--all-states", "--horizon", "1", "--json"])
    assert [s["state"] for s in out["states"]][:3] == ["s0", "s1.0", "s1.1"]
    assert all(s["horizon"] == 1 for s in out["states"])
    s20 = next(s for s in out["states"] if s["state"] == "s2.0")
    assert s20["chosen"] is None and s20["eq"] == "1"  # the hail is 2 steps away


def test_run_json_contract(capsys):
    out = run_json(capsys, ["run", "--mode", "eqm", "--json"])
    assert set(out) == {"scenario", "mode", "steps"}
    for step in out["steps"]:
        assert set(step) == {"label", "atoms", "des", "eq", "intention", "opportunities", "chosen"}
        assert set(step["chosen"]) == {"source", "type", "action", "k", "degree", "activity"}
        assert step["intention"] is None  # HIRR does not run in eqm mode


def test_default_run_shows_all_three_modes(capsys):
    out = run_json(capsys, ["run", "--json"])
    assert [m["mode"] for m in out["modes"]] == ["hirr", "eqm", "integrated"]
    hirr, _, integrated = out["modes"]
    s10 = hirr["steps"][1]
    assert s10["intention"] == {
        "goal": "hiking",
        "plan": ["gather(water_bottle)", "gather(compass)", "leave_home"],
        "plan_lengths": {"hiking": 3, "promenade": 4, "watch_tv": 4, "read_book": 4},
    }
    assert s10["chosen"]["activity"] == "gather water bottle now" and s10["chosen"]["source"] == "hirr"
    assert hirr["steps"][2]["chosen"]["activity"] == "tell the human they are ready to leave home for hiking"
    assert [s["label"] for s in integrated["steps"]] == ["s0", "s1.0", "s2.0'", "s3.0"]
    sources = {o["source"] for s in integrated["steps"] for o in s["opportunities"]}
    assert sources == {"hirr", "eqm"}
    assert integrated["steps"][2]["chosen"]["activity"] == "warn the human of the weather now, effect seen in 2 steps"


def test_export_then_opps_on_the_file(tmp_path, capsys):
    path = tmp_path / "hiking.json"
    assert main(["export", str(HIKING), "-o", str(path)]) == 0
    capsys.readouterr()
    system = read_explicit_system(path)
    assert {"s0", "s1.0", "s2.0", "s3.0", "s4.0", "s4.1"} <= set(system.states)
    for state in ("s0", "s1.0", "s2.0", "s3.0"):
        a = run_json(capsys, ["opps", str(HIKING), "--state", state, "--json"])
        b = run_json(capsys, ["opps", str(path), "--state", state, "--json"])
        assert a == b


def test_explicit_example_from_the_issue(tmp_path, capsys):
    path = tmp_path / "s.json"
    path.write_text(
        '{"format": "proactive-logic/explicit-system@1",'
        ' "states": {"s0": {"atoms": ["breakfast"], "des": "1"}, "s1": {"atoms": ["dishes_dirty"], "des": "0.6"}},'
        ' "free_run": {"s0": ["s1"]}, "actions": {"clean": {"s1": ["s0"]}}, "horizon": 2}'
    )
    out = run_json(capsys, ["opps", str(path), "--state", "s0", "--json"])
    assert out["opportunities"] == [{"type": 3, "action": "clean", "k": 1, "degree": "0.4"},
                                    {"type": 4, "action": "clean", "k": 1, "degree": "0.4"}]
    assert out["eq"] == "0.6" and out["chosen"]["type"] == 3


def test_help_of_every_subcommand(capsys):
    for command in EXAMPLES:
        assert main([command, "--help"]) == 0
        out = capsys.readouterr().out
        joined = " ".join(out.replace(" \\\n", " ").split())  # a long example is continued with " \\"
        assert all(" ".join(example.split()) in joined for example in EXAMPLES[command])


@pytest.mark.parametrize("example", [e for examples in EXAMPLES.values() for e in examples])
def test_every_help_example_runs(example, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # outside the clone: built-in examples by name
    command, _, comment = example.partition("#")
    expected = int(comment.split("exit")[1].strip()) if "exit" in comment else 0
    argv = shlex.split(command)
    assert argv[0] == "proactive"
    assert main(argv[1:]) == expected, example
    capsys.readouterr()
    for word in argv:
        if word.endswith((".json", ".lp", ".svg", ".png", ".dot")) and "examples/" not in word and "--trace-out" not in argv:
            assert (tmp_path / word).is_file(), word
