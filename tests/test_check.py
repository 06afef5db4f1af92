"""Closed-loop property checks: the ASP and the explicit checker against brute force,
the loop's semantics, the replay, and the hiking scenario's properties."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest
from hypothesis import given, settings, strategies as st

from conftest import HIKING
from ltlf_strategies import formulas
from proactive_logic.cli import main
from proactive_logic.errors import InputError
from proactive_logic.ltlf.semantics import holds
from proactive_logic.ltlf.syntax import parse
from proactive_logic.loop import asp_check
from proactive_logic.loop.check import check
from proactive_logic.loop.closed_loop import ClosedLoop, Policy, loop_of
from proactive_logic.loop.graph import explore
from proactive_logic.loop.properties import read_properties
from proactive_logic.loop.replay import ReplayFailure, replay
from proactive_logic.loop.trace import Trace, TraceStep
from proactive_logic.model.system import ExplicitState, ExplicitSystem
from strategies import explicit_systems
from registry import ALL_CHECKERS, TRACING_CHECKERS  # noqa: E402


def all_traces(loop: ClosedLoop, start, horizon: int):
    """Every maximal trace, enumerated naively (the loop's turns, nothing else)."""
    out = []

    def walk(prefix, s, i):
        for r in loop.turn(s).outcomes:
            step = prefix + [TraceStep(s, r)]
            succ = loop.successors(r)
            if i >= horizon or not succ:
                out.append(Trace(tuple(step)))
            else:
                for t in succ:
                    walk(step, t, i + 1)

    walk([], start, 0)
    return out


@st.composite
def loops(draw):
    system = draw(explicit_systems(max_states=5, max_actions=2, max_horizon=2))
    policy = Policy(draw(st.sampled_from(["none", "eqm"])), draw(st.integers(0, 2)))
    ignorable = draw(st.sets(st.sampled_from(list(system.actions)))) if system.actions else set()
    loop = ClosedLoop(system, policy, ignorable=ignorable)
    start = draw(st.sampled_from(list(system.states)))
    horizon = draw(st.integers(0, 4))
    atoms = sorted(set().union(*(s.atoms for s in system.states.values())))
    formula = draw(formulas(atoms, list(system.actions), max_leaves=6))
    return loop, start, horizon, formula


@given(loops())
def test_both_checkers_agree_with_brute_force(case):
    loop, start, horizon, formula = case
    traces = all_traces(loop, start, horizon)
    violated = [t for t in traces if not holds(formula, [loop.observation(s.state) for s in t.steps])]
    graph = explore(loop, start, horizon)
    assert graph.traces() == len(traces)
    for checker in TRACING_CHECKERS:
        verdict = check(loop, start, formula, horizon, checker)
        assert verdict.holds == (not violated), checker
        if violated:  # check() has replayed it; the ASP one is a shortest one
            assert tuple(s.state for s in verdict.counterexample.steps) in {tuple(t.states) for t in violated}
            if checker == "asp":
                assert len(verdict.counterexample.steps) == min(len(t) for t in violated)


def _system(states, free, actions):
    return ExplicitSystem({n: ExplicitState(n, frozenset(a), Fraction(d)) for n, (a, d) in states.items()},
                          {k: frozenset(v) for k, v in free.items()},
                          {a: {k: frozenset(v) for k, v in m.items()} for a, m in actions.items()}, 2)


def test_the_turn_acts_now_defers_and_may_be_ignored():
    # s0 -> s1 (bad, Des 0); warn at s0 leads to w0 -> w1 (Des 1)
    system = _system({"s0": ((), "1"), "s1": (("bad",), "0"), "w0": (("warned",), "1"), "w1": (("warned",), "1")},
                     {"s0": ["s1"], "w0": ["w1"]}, {"warn": {"s0": ["w0"]}})
    loop = ClosedLoop(system, Policy("eqm", 1), ignorable={"warn"})
    turn = loop.turn("s0")
    assert (turn.chosen.kind, turn.chosen.action, turn.chosen.k) == (5, "warn", 1)  # acting now for the future
    assert turn.enacted == "warn" and turn.outcomes == {"w0", "s0"}                   # ignorable: s0 too
    assert ClosedLoop(system, Policy("eqm", 1)).turn("s0").outcomes == {"w0"}
    # without warn, only fix: an Opp_1 in one step, deferred
    system2 = _system({"s0": ((), "1"), "s1": (("bad",), "0"), "f1": (("fixed",), "1")}, {"s0": ["s1"]},
                      {"fix": {"s1": ["f1"]}})
    turn = ClosedLoop(system2, Policy("eqm", 1)).turn("s0")
    assert turn.chosen.acts_in == 1 and turn.enacted is None and turn.outcomes == {"s0"}
    assert ClosedLoop(system2, Policy("none", 1)).turn("s1").enacted is None
    assert ClosedLoop(system2, Policy("eqm", 0)).turn("s1").enacted == "fix"


def test_a_trace_that_does_not_replay_is_never_shown():
    system = _system({"s0": ((), "1"), "s1": (("bad",), "0"), "s2": (("ok",), "1")}, {"s0": ["s1", "s2"]}, {})
    loop = ClosedLoop(system, Policy("none", 0))
    f = parse("G !bad")
    good = Trace((TraceStep("s0", "s0"), TraceStep("s1", "s1")))
    assert replay(loop, "s0", 5, good, f, "test").reasons
    for bad in [Trace((TraceStep("s0", "s0"), TraceStep("s2", "s2"))),        # the formula holds on it
                Trace((TraceStep("s0", "s1"), TraceStep("s1", "s1"))),        # not an outcome of the turn
                Trace((TraceStep("s1", "s1"),)),                              # wrong start
                Trace((TraceStep("s0", "s0"),))]:                             # stops before the end
        with pytest.raises(ReplayFailure):
            replay(loop, "s0", 5, bad, f, "test")


def test_a_cycle_is_followed_forever_or_to_a_length():
    system = _system({"s0": ((), "1"), "s1": (("p",), "1")}, {"s0": ["s1"], "s1": ["s0"]}, {})
    loop = ClosedLoop(system, Policy("none", 0))
    with pytest.raises(InputError, match=r"cycle \(s0 -> s1 -> s0\)"):
        explore(loop, "s0", None)      # the positions of traces to their end: only an acyclic loop has them
    assert check(loop, "s0", parse("G !p"), 3).counterexample.steps[-1].state == "s1"
    unbounded = check(loop, "s0", parse("G !p"), None)
    assert unbounded.cyclic and unbounded.counterexample.loop_start == 0 and len(unbounded.counterexample.steps) == 2
    assert check(loop, "s0", parse("G F p"), None).holds and check(loop, "s0", parse("G F p"), 2).bounded


def test_asp_facts_carry_the_loop_not_its_answers():
    system = _system({"s0": ((), "1"), "s1": (("bad",), "1/3")}, {"s0": ["s1"]}, {})
    graph = explore(ClosedLoop(system, Policy("none", 0)), "s0", None)
    facts, states, den = asp_check.loop_facts(graph, parse("G des > 1/2"))
    assert den == 6 and "value(1,des,2)." in facts and "free(0,1)." in facts and "chooses" not in facts


# -- hiking ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def hiking_loops_session(hiking, hiking_loops):
    return hiking, hiking_loops


@pytest.fixture(scope="module")
def hiking_loops(hiking, hiking_pipeline):
    cache = {}

    def get(policy, K=2, intention=False):
        key = (policy, K, intention)
        if key not in cache:
            cache[key] = loop_of(hiking, Policy(policy, K), hiking_pipeline.engine, hiking_pipeline, intention)
        return cache[key]

    return get


def test_every_expected_outcome_of_the_hiking_properties(hiking, hiking_loops):
    properties = read_properties(HIKING / "properties.toml")
    names = {p.name for p in properties}
    assert {"warned-before-hail", "gathers-only-what-the-goal-needs", "integrated-covers-hike-and-weather"} <= names
    start = hiking.state("s0")
    checked = 0
    for prop in properties:
        intention = "intends(" in prop.text
        for e in prop.expectations:
            loop = hiking_loops(e.policy, 2 if e.lookahead is None else e.lookahead, intention)
            verdict = check(loop, start, prop.formula, e.length)
            assert verdict.word == e.outcome, (prop.name, e)
            checked += 1
    assert checked >= 15


def test_hail_without_warning_the_traces(hiking, hiking_loops):
    f = parse("!(!did(warn) U (outside(user) & current_weather(hail)))")
    start, label = hiking.state("s0"), hiking.system.label
    none = check(hiking_loops("none"), start, f, None)
    assert [label(s.state) for s in none.counterexample.steps] == ["s0", "s1.0", "s2.0", "s3.0", "s4.0"]
    hirr = check(hiking_loops("hirr"), start, f, None)
    steps = hirr.counterexample.steps
    # the hiker told at s2.0' that they are ready, heeding it (s3.0h) or at s3.0 after a second message
    assert [label(s.state) for s in steps][:3] == ["s0", "s1.0", "s2.0'"] and label(steps[-1].state) == "s4.0"
    assert [s.turn.enacted for s in steps][:3] == [None, "gather(water_bottle)", "tell(leave_home)"]
    eqm = check(hiking_loops("eqm"), start, f, None)
    # decided on every trace once EqM has warned: explored on the fly, not to the loop's end
    assert eqm.holds and not eqm.whole_loop and eqm.traces is None and eqm.length is None and not eqm.bounded
    whole = check(hiking_loops("eqm"), start, f, None, "asp")
    assert whole.holds and whole.whole_loop and whole.traces == 24 and whole.length == 4
    # K = 1 and K = 0: EqM still warns one step ahead; with K = 0 it sees the hail only once it is there
    assert check(hiking_loops("eqm", 1), start, f, None).holds
    assert not check(hiking_loops("eqm", 0), start, f, None).holds
    assert not check(hiking_loops("integrated", 1), start, f, None).holds


HIKING_ATOMS = ["outside(user)", "current_weather(hail)", "current_weather(rain)", "warned(user)", "dishes_dirty",
                "gathered(water_bottle)", "gathered(hat)", "time(3)"]
HIKING_ACTIONS = ["warn", "clean", "gather", "gather(water_bottle)", "tell(leave_home)", "tell"]


@settings(max_examples=40)
@given(formulas(HIKING_ATOMS, HIKING_ACTIONS, max_leaves=6, goals=["hiking", "promenade"]),
       st.sampled_from(["none", "eqm", "hirr", "integrated"]), st.sampled_from([None, 2, 3]))
def test_checkers_agree_on_hiking(hiking_loops_session, formula, policy, horizon):
    hiking, get = hiking_loops_session
    loop = get(policy, 2, True)
    start = hiking.state("s0")
    verdicts = [check(loop, start, formula, horizon, c) for c in TRACING_CHECKERS]
    assert verdicts[0].holds == verdicts[1].holds
    if all(v.whole_loop for v in verdicts):     # the explicit checker without a length may stop early
        assert verdicts[0].traces == verdicts[1].traces


def test_the_papers_observed_runs_are_traces_of_the_loop(hiking, hiking_loops):
    system = hiking.system
    for run in hiking.scenario.runs:
        loop = hiking_loops(run.mode)
        states = [hiking.state(n) for n in run.states]
        for here, there in zip(states, states[1:]):
            turn = loop.turn(here)
            assert any(there in loop.successors(r) for r in turn.outcomes), (run.label, system.label(here))


# -- the command --------------------------------------------------------------------------------
WARNED = "!(!did(warn) U (outside(user) & current_weather(hail)))"


def test_check_exit_codes_json_and_trace_file(tmp_path, capsys):
    out = tmp_path / "trace.json"
    assert main(["check", str(HIKING), "--policy", "none", "--property", WARNED, "--json", "--trace-out", str(out)]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc["verdict"] == "violated" and doc["counterexample"]["format"] == "proactive-logic/trace@2"
    assert doc["whole_loop"] is False and doc["traces"] is None and doc["checker"] == "explicit"
    assert doc["checker_chosen_because"] == "the default without a length: it explores the loop on the fly"
    trace = json.loads(out.read_text())
    assert trace == doc["counterexample"]
    assert [s["name"] for s in trace["steps"]] == ["s0", "s1.0", "s2.0", "s3.0", "s4.0"]
    assert {"step", "state", "atoms", "added", "removed", "des", "eq", "intends", "chosen", "activity", "enacted",
            "heeded", "outcome"} <= set(trace["steps"][0])
    assert trace["reasons"][-1] == {"step": 4, "formula": "current_weather(hail)", "value": True, "note": None}
    held = tmp_path / "none.json"
    assert main(["check", str(HIKING), "--policy", "eqm", "--property", WARNED, "--trace-out", str(held)]) == 0
    assert not held.exists()
    text = capsys.readouterr().out
    assert text.startswith("holds: ") and "traces not counted" in " ".join(text.split())
    assert "the formula was decided on every trace before its end" in " ".join(text.split())


def test_check_counterexample_table(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "250")  # cells whole (narrow terminals: test_cli's width tests)
    assert main(["check", str(HIKING), "--policy", "hirr", "--property", WARNED, "--checker", "explicit"]) == 1
    text = capsys.readouterr().out
    assert "violated" in text and "replayed by the reference simulator" in text
    lines = text.splitlines()
    top = next(i for i, line in enumerate(lines) if line.startswith("step "))
    header = " ".join(lines[top:next(i for i in range(top, len(lines)) if lines[i].startswith("-----"))])
    for column in ("step", "state", "changed", "Des", "Eq", "robot", "formula"):
        assert column in header
    assert "current_weather(hail) is true" in text and "HIRR Opp_0, degree 0.5" in text


@pytest.mark.parametrize("argv, message", [
    (["--policy", "eqm", "--property", "G outside(usr)"], "column 3: unknown atom 'outside(usr)'"),
    (["--policy", "eqm", "--property", "G did(dance)"], "column 3: did(dance): the robot has no action"),
    (["--policy", "eqm", "--property", "F intends(swimming)"], "column 3: intends(swimming): unknown goal"),
    (["--policy", "eqm", "--property", "G (a &)"], "column 7: unexpected ')'"),
    (["--policy", "eqm", "--property", "G time(9)"], "t in 0..4"),
    (["--property", "G true"], "--policy"),
    (["--policy", "eqm", "--property", "G true", "--state", "nowhere"], "unknown state"),
    (["--all", "--properties", "missing.toml"], "missing.toml"),
    (["--all", "--trace-out", "x.json"], "--trace-out: works with one --property"),
])
def test_check_bad_input_is_one_line(argv, message, capsys):
    assert main(["check", str(HIKING), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_check_bad_properties_files(tmp_path, capsys):
    cases = {
        'format = "proactive-logic/properties@1"\n[[property]]\nname = "x"\nformula = "G p &"\n[[property.expect]]\neqm = "holds"\n':
            "property[0].formula: column 6",
        'format = "proactive-logic/properties@1"\n[[property]]\nname = "x"\nformula = "G true"\n[[property.expect]]\neqm = "maybe"\n':
            "property[0].expect[0].eqm: expected holds or violated",
        'format = "proactive-logic/properties@1"\n[[property]]\nname = "x"\nformula = "G nothing"\n[[property.expect]]\neqm = "holds"\n':
            "property[0].formula: column 3: unknown atom",
        'format = "nope"\n[[property]]\n': "format: expected 'proactive-logic/properties@1'",
        'format = "proactive-logic/properties@1"\n': "missing key 'property'",
        "[[[": "not valid TOML",
    }
    for text, message in cases.items():
        file = tmp_path / "p.toml"
        file.write_text(text)
        assert main(["check", str(HIKING), "--all", "--properties", str(file)]) == 2
        err = capsys.readouterr().err
        assert message in err and str(file) in err and err.count("\n") == 1


def test_check_solver_timeout_is_not_an_answer(capsys):
    assert main(["check", str(HIKING), "--policy", "eqm", "--property", WARNED, "--solver-timeout", "0.000001"]) == 4
    assert "took longer" in capsys.readouterr().err


def test_check_all_reports_a_wrong_expectation(tmp_path, capsys):
    file = tmp_path / "p.toml"
    file.write_text('format = "proactive-logic/properties@1"\n[[property]]\nname = "x"\n'
                    'formula = "G !(outside(user) & current_weather(hail))"\n[[property.expect]]\nnone = "holds"\n')
    assert main(["check", str(HIKING), "--all", "--properties", str(file)]) == 1
    out = capsys.readouterr().out
    assert "NOT AS EXPECTED" in out and "| holds" in out


def test_facts_out_runs_with_nothing_but_clingo(tmp_path, capsys):
    import subprocess
    import sys

    facts = tmp_path / "hail.lp"
    for policy, expected in (("hirr", 1), ("eqm", 0)):
        assert main(["check", str(HIKING), "--policy", policy, "--property", WARNED, "--facts-out", str(facts)]) == expected
        header = facts.read_text().splitlines()[2]
        assert header == f"% run: python -m proactive_logic.loop.asp_check {facts} 4"
        done = subprocess.run([sys.executable, "-m", "proactive_logic.loop.asp_check", str(facts), "4"],
                              capture_output=True, text=True)
        assert done.returncode == expected, done.stderr
        assert ("shortest violating trace (5 positions)" if expected else "the formula holds") in done.stdout


# -- review fixes -----------------------------------------------------------------------------
def test_ignorable_is_decided_per_turn_in_both_checkers():
    from proactive_logic.loop.closed_loop import Turn

    S = lambda n, a=(): ExplicitState(n, frozenset(a), Fraction(1))  # noqa: E731
    system = ExplicitSystem({"a": S("a"), "b": S("b"), "ga": S("ga"), "gb": S("gb", ["done"]), "end": S("end")},
                            {"a": frozenset({"b"}), "ga": frozenset({"b"}), "b": frozenset({"end"}),
                             "gb": frozenset({"end"})},
                            {"gather(x)": {"a": frozenset({"ga"}), "b": frozenset({"gb"})}}, 1)
    loop = ClosedLoop(system, Policy("none", 0))
    # the same action name: ignorable at a (EqM's scheme), not at b (HIRR's takeover)
    loop._turns["a"] = Turn("a", None, "gather(x)", frozenset({"ga"}), True, Fraction(1), None, "eqm gather")
    loop._turns["b"] = Turn("b", None, "gather(x)", frozenset({"gb"}), False, Fraction(1), None, "hirr gather")
    loop.fresh = lambda: loop  # the replay decides with these same turns
    f = parse("F done")  # done holds in no decision state: every trace violates it
    for checker in TRACING_CHECKERS:
        verdict = check(loop, "a", f, None, checker)  # replayed: a trace the loop cannot take would raise
        assert [s.outcome for s in verdict.counterexample.steps][1] == "gb"


def test_a_huge_horizon_stops_at_the_longest_trace(capsys):
    # clingo is asked for traces up to the longest one (4 steps), not up to 100000
    assert main(["check", str(HIKING), "--policy", "eqm", "--property", "G true", "--horizon", "100000"]) == 0
    assert "H = 100000" in " ".join(capsys.readouterr().out.split())


@pytest.mark.parametrize("formula, message", [
    ("!" * 400 + "outside(user)", "nested too deeply"),
    (" & ".join(["outside(user)"] * 500), "nested too deeply"),
    ("F time(03)", "t in 0..4"),
    ("G (outside(user) &\n   (dishes_dirty | ))", "line 2, column 20"),
    ("G outside(usr)", "the agent objects: user"),
])
def test_more_bad_formulas(formula, message, capsys):
    assert main(["check", str(HIKING), "--policy", "eqm", "--property", formula]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_implication_needs_no_spaces():
    assert parse("dishes_dirty->F outside(user)") == parse("dishes_dirty -> F outside(user)")
    assert parse("water-bottle & a") == parse("(water-bottle) & a")


@pytest.mark.parametrize("argv, message", [
    (["--all", "-K", "2"], "--lookahead: works with one --property"),
    (["--all", "--horizon", "1"], "--length: works with one --property"),
    (["--all", "-H", "1"], "--length: works with one --property"),
    (["--all", "--state", "s1.0"], "--state: works with one --property"),
    (["--all", "--policy", "hirr", "--properties", str(HIKING.parent / "medication" / "properties.toml")],
     "no expected outcome for policy hirr"),
])
def test_all_refuses_what_would_change_the_expectations(argv, message, capsys):
    target = HIKING.parent / "medication" if "medication" in " ".join(argv) else HIKING
    assert main(["check", str(target), *argv]) == 2
    assert message in capsys.readouterr().err


def test_outputs_are_checked_before_the_work(tmp_path, capsys):
    facts = tmp_path / "f.lp"
    assert main(["check", str(HIKING), "--policy", "none", "--property", WARNED, "--facts-out", str(facts),
                 "--trace-out", str(tmp_path / "nodir" / "t.json")]) == 2
    assert "does not exist" in capsys.readouterr().err and not facts.exists()
    assert main(["check", str(HIKING), "--policy", "none", "--property", WARNED, "--trace-out", "-"]) == 1
    out = capsys.readouterr().out
    assert '"format": "proactive-logic/trace@2"' in out


def test_an_explicit_system_needs_its_properties_file_named(tmp_path, capsys):
    exported = tmp_path / "hiking.json"
    assert main(["export", str(HIKING), "-o", str(exported)]) == 0
    assert main(["check", str(exported), "--all", "--state", "s0"]) == 2  # --state refused with --all
    capsys.readouterr()
    assert main(["check", str(exported), "--all"]) == 2
    assert "give --properties FILE" in capsys.readouterr().err
    props = tmp_path / "p.toml"
    props.write_text('format = "proactive-logic/properties@1"\n[[property]]\nname = "x"\n'
                     'formula = "G !(outside(user) & current_weather(hail))"\n[[property.expect]]\nnone = "violated"\n')
    assert main(["check", str(exported), "--all", "--properties", str(props)]) == 2
    assert "property[0].expect: give start" in capsys.readouterr().err
    props.write_text(props.read_text() + 'start = "s0"\n')
    assert main(["check", str(exported), "--all", "--properties", str(props)]) == 0


def test_the_explicit_checker_obeys_the_time_limit(capsys):
    assert main(["check", str(HIKING), "--policy", "eqm", "--checker", "explicit", "--property", WARNED,
                 "--solver-timeout", "0.000001"]) in (0, 4)  # a tiny search may finish before the first check
    err = capsys.readouterr().err
    assert err == "" or "took longer" in err


def test_deep_alternations_agree():
    # G F G F ... p: the explanation of the violation explains each (subformula, position) once
    system = _system({"s0": ((), "1"), "s1": (("p",), "1"), "s2": ((), "1")},
                     {"s0": ["s1", "s2"], "s1": ["s0"], "s2": ["s0"]}, {})
    loop = ClosedLoop(system, Policy("none", 0))
    f = parse("G F " * 16 + "p")
    verdicts = [check(loop, "s0", f, 12, checker) for checker in TRACING_CHECKERS]
    assert not verdicts[0].holds and not verdicts[1].holds
    assert verdicts[0].counterexample.reasons


@pytest.mark.parametrize("checker", ALL_CHECKERS)
def test_did_names_a_robot_action_by_its_scheme_and_by_its_pddl_action_alike(checker):
    """EqM records a scheme (hiking's ``clean``, PDDL ``clean_dishes``; ``gather``, PDDL
    ``bring``), HIRR's takeover the PDDL action: ``did`` of either name means the action."""
    from proactive_logic.api import check as check_property

    for policy, scheme, pddl in (("eqm", "clean", "clean_dishes"), ("integrated", "gather", "bring")):
        for text in ("G !did({})", "F did({})", "G (dishes_dirty -> did({}))"):
            by_scheme = check_property("hiking", text.format(scheme), policy, start="s1.0", checker=checker)
            by_pddl = check_property("hiking", text.format(pddl), policy, start="s1.0", checker=checker)
            assert by_scheme.holds == by_pddl.holds, (policy, text, checker)
    assert not check_property("hiking", "G !did(clean_dishes)", "eqm", start="s1.0", checker=checker).holds
