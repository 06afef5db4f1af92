"""Homes that never stop (issue 28): cyclic time, one semantics for finite and
infinite traces, lassos replayed and drawn, the three checkers, PRISM and DRN."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from proactive_logic.cli import main
from proactive_logic.loop.closed_loop import ClosedLoop, Policy
from proactive_logic.loop.replay import ReplayFailure, replay
from proactive_logic.loop.trace import Trace, TraceStep
from proactive_logic.ltlf.syntax import parse
from proactive_logic.scenario.loading import load
from registry import ALL_CHECKERS  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
RING = ROOT / "tests" / "data" / "ring.json"


def check_json(capsys, *argv) -> dict:
    code = main(["check", *map(str, argv), "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == (0 if doc["verdict"] == "holds" else 1)
    return doc


def ring(capsys, formula: str, *extra) -> dict:
    return check_json(capsys, RING, "--state", "c0", "--policy", "none", "--property", formula, *extra)


# -- the ring of the issue ------------------------------------------------------------------------
@pytest.mark.parametrize("checker", ALL_CHECKERS)
def test_the_ring_is_decided_without_a_bound(capsys, checker):
    doc = ring(capsys, "G !alarm", "--checker", checker)
    cx = doc["counterexample"]
    assert doc["verdict"] == "violated" and doc["scope"] == {"kind": "unbounded"} and doc["cyclic"]
    assert cx["ends_by"] == "cycle" and cx["loop_start"] == 0 and doc["traces"] is None and doc["length"] is None
    assert [s["state"] for s in cx["steps"]] == [f"c{i}" for i in range(9)] + ["d0"]   # the alarm in 9 steps
    assert ring(capsys, "G F tick0", "--checker", checker)["verdict"] == "holds"    # the day always comes back
    assert ring(capsys, "F G tick0", "--checker", checker)["verdict"] == "violated"


def test_a_bounded_answer_says_it_is_bounded(capsys):
    doc = ring(capsys, "G !alarm", "-H", "5")
    assert doc["verdict"] == "holds" and doc["scope"] == {"kind": "bounded", "H": 5}
    assert main(["check", str(RING), "--state", "c0", "--policy", "none", "--property", "G !alarm", "-H", "5"]) == 0
    assert capsys.readouterr().out.startswith("holds for traces of at most 5 steps: G !alarm")
    # read at its cut, a finite trace of 31 positions ends at c0: G F tick0 "holds" bounded, and it does unbounded
    assert ring(capsys, "G F tick0", "-H", "30")["scope"] == {"kind": "bounded", "H": 30}


def test_the_lasso_table_marks_the_cycle(capsys):
    assert main(["check", str(RING), "--state", "c0", "--policy", "none", "--property", "G !alarm",
                 "--checker", "asp"]) == 1
    out = capsys.readouterr().out
    assert "\n0 *" in out and "the trace is infinite: steps 0-9 repeat forever" in out
    assert "*: the cycle starts here; after step 9 the free-run goes back to step 0's state" in out.replace("\n  ", " ")


# -- lassos: written, read, drawn, replayed ----------------------------------------------------------
def test_a_lasso_is_written_as_trace_2_and_drawn(tmp_path, capsys):
    trace = tmp_path / "ring-trace.json"
    assert main(["check", str(RING), "--state", "c0", "--policy", "none", "--property", "G !alarm",
                 "--trace-out", str(trace)]) == 1
    doc = json.loads(trace.read_text())
    assert doc["format"] == "proactive-logic/trace@2" and doc["loop_start"] == 0 and doc["scope"] == {"kind": "unbounded"}
    capsys.readouterr()
    assert main(["graph", str(RING), "--trace", str(trace), "-o", str(tmp_path / "ring.dot")]) == 0
    dot = (tmp_path / "ring.dot").read_text()
    assert "a lasso: back to step 0" in dot
    doc["loop_start"] = 5                                      # c5 does not follow d0
    trace.write_text(json.dumps(doc))
    assert main(["graph", str(RING), "--trace", str(trace), "-o", str(tmp_path / "bad.dot")]) == 2
    assert "loop_start" in capsys.readouterr().err


def test_a_finite_trace_of_the_earlier_format_is_still_read(tmp_path, capsys):
    trace = tmp_path / "hail.json"
    assert main(["check", "hiking", "--policy", "none", "--property", "G !(outside(user) & current_weather(hail))",
                 "--trace-out", str(trace)]) == 1
    doc = json.loads(trace.read_text())
    doc["format"] = "proactive-logic/trace@1"
    for key in ("loop_start", "scope"):
        del doc[key]
    trace.write_text(json.dumps(doc))
    capsys.readouterr()
    assert main(["graph", "hiking", "--trace", str(trace), "-o", str(tmp_path / "hail.dot")]) == 0


def test_a_lasso_that_does_not_close_does_not_replay():
    loaded = load(RING)
    loop = ClosedLoop(loaded.system, Policy("none", 0))
    steps = tuple(TraceStep(f"c{i}", f"c{i}") for i in range(5))
    with pytest.raises(ReplayFailure, match="is not a free-run successor"):
        replay(loop, "c0", None, Trace(steps, 0), parse("G !alarm"), "test")   # c4 does not lead to c0
    with pytest.raises(ReplayFailure, match="the formula holds"):
        ring_cycle = tuple(TraceStep(f"c{i}", f"c{i}") for i in range(10))
        replay(loop, "c0", None, Trace(ring_cycle, 0), parse("G !alarm"), "test")


# -- cyclic time ------------------------------------------------------------------------------------------
def test_a_wrapping_clock_goes_back_to_its_start():
    loaded = load("medication-daily")
    clock = loaded.scenario.clock
    assert clock.wrap and clock.after(4) == 0 and clock.after(3) == 4
    system = loaded.system
    night = next(s for s in system.successors(loaded.state("bedtime-done")))
    mornings = system.successors(night)
    assert mornings and all("time(0)" in m and "meal" in m and "pills_taken" not in m for m in mornings)
    assert any("plans_out(user)" in m for m in mornings) and any("plans_out(user)" not in m for m in mornings)


def test_a_rule_at_the_end_of_a_clock_that_does_not_wrap_is_refused(tmp_path, capsys):
    case = tmp_path / "daily"
    case.mkdir()
    text = (ROOT / "examples" / "medication-daily" / "scenario.toml").read_text()
    (case / "scenario.toml").write_text(text.replace("wrap = true", "wrap = false").replace(
        'extends = "../medication/scenario.toml"', f'extends = "{ROOT / "examples" / "medication" / "scenario.toml"}"'))
    assert main(["opps", str(case)]) == 2
    assert "unless the clock wraps" in capsys.readouterr().err


@pytest.mark.parametrize("checker", ALL_CHECKERS)
def test_the_daily_properties_are_as_expected_with_every_checker(capsys, checker):
    assert main(["check", "medication-daily", "--all", "--checker", checker]) == 0, capsys.readouterr().out


def test_the_factored_asp_engine_follows_a_wrapping_clock(capsys):
    # encodings/asp/factored.lp generates the successors itself: clock_wraps
    assert main(["crosscheck", "medication-daily", "-K", "2", "--engines", "reference,asp-factored"]) == 0


def test_history_reading_recognition_is_refused_in_one_line(tmp_path, capsys):
    case = tmp_path / "daily"
    case.mkdir()
    text = (ROOT / "examples" / "medication-daily" / "scenario.toml").read_text()
    (case / "scenario.toml").write_text(text.replace(
        'extends = "../medication/scenario.toml"',
        f'extends = "{ROOT / "examples" / "medication" / "scenario.toml"}"') + '\n[hirr]\nmethod = "cost-difference"\n')
    assert main(["check", str(case), "--policy", "hirr", "--property", "G F time(0)"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cost-difference reads the human's actions" in err


# -- the checkers ----------------------------------------------------------------------------------------
def test_storm_missing_is_one_line_and_exit_3(capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "stormpy", None)        # as if it were not installed
    assert main(["check", str(RING), "--state", "c0", "--policy", "none", "--property", "G !alarm",
                 "--checker", "storm"]) == 3
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "stormpy is not installed" in err and "[storm]" in err


def test_the_lasso_facts_run_on_clingo_alone(tmp_path, capsys):
    facts = tmp_path / "ring.lp"
    assert main(["check", str(RING), "--state", "c0", "--policy", "none", "--property", "G !alarm",
                 "--facts-out", str(facts)]) == 1
    hint = facts.read_text().splitlines()[2]
    assert "encodings/asp/lasso.lp" in facts.read_text().splitlines()[0] and "--lasso" in hint
    bound = hint.split()[-1]
    done = subprocess.run([sys.executable, "-m", "proactive_logic.loop.asp_check", "--lasso", str(facts), bound],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 1 and "10 positions" in done.stdout and "loop(0,9)" in done.stdout


def test_the_default_checker_is_chosen_by_the_check_and_its_size(capsys):
    unbounded = ring(capsys, "G !alarm")
    assert unbounded["checker"] == "explicit" and unbounded["checker_chosen_because"].startswith("the default without")
    small = ring(capsys, "G !alarm", "-H", "5")
    assert small["checker"] == "asp" and "at most 2,000 states" in small["checker_chosen_because"]
    assert check_json(capsys, "hiking", "--policy", "none", "--property", "G true")["checker"] == "explicit"
    given = check_json(capsys, "hiking", "--policy", "none", "--property", "G true", "-H", "3", "--checker", "explicit")
    assert given["checker"] == "explicit" and given["checker_chosen_because"] is None


# -- interchange -----------------------------------------------------------------------------------------
FORMULAS = {"G !\"pills_taken\"": "G !pills_taken", "G F \"pills_taken\"": "G F pills_taken",
            "F G \"pills_taken\"": "F G pills_taken", "G (!\"time_4\" | \"pills_taken\")": "G (time(4) -> pills_taken)",
            "G (!\"did_remind\" | X (!\"did_remind\" U \"time_0\"))": "G (did(remind) -> X (!did(remind) U time(0)))"}


@pytest.mark.parametrize("fmt", ["prism", "drn"])
@pytest.mark.parametrize("policy", ["none", "eqm"])
def test_the_exported_loop_gives_storm_the_verdicts_of_check(tmp_path, capsys, fmt, policy):
    stormpy = pytest.importorskip("stormpy")
    out = tmp_path / f"daily.{fmt}"
    assert main(["export", "medication-daily", "--loop", policy, "--format", fmt, "-o", str(out)]) == 0
    capsys.readouterr()
    text = out.read_text()
    assert "// label did_remind: did(remind)" in text or policy == "none"
    if fmt == "prism":
        program = stormpy.parse_prism_program(str(out))

        def value(f):
            props = stormpy.parse_properties(f"Pmin=? [ {f} ]", program)
            model = stormpy.build_model(program, props)
            return stormpy.model_checking(model, props[0]).get_value(model.initial_states[0])
    else:
        model = stormpy.build_model_from_drn(str(out))

        def value(f):
            return stormpy.model_checking(model, stormpy.parse_properties(f"Pmin=? [ {f} ]")[0]).get_value(
                model.initial_states[0])
    for storm_formula, ours in FORMULAS.items():
        if policy == "none" and "did_remind" in storm_formula:
            continue                                   # no robot: no label did_remind
        holds = check_json(capsys, "medication-daily", "--policy", policy, "--property", ours)["verdict"] == "holds"
        assert (value(storm_formula) == 1) == holds, (fmt, policy, ours)


def test_export_loop_bad_combinations_are_one_line(capsys):
    for argv, says in ((["--format", "prism"], "give --loop"), (["--loop", "eqm"], "prism or drn"),
                       (["--loop", "eqm", "--format", "drn", "--slice"], "--slice")):
        assert main(["export", "medication-daily", *argv, "-o", "x.prism"]) == 2
        assert says in capsys.readouterr().err
