"""The pill reminder (Grosinger, Pecora and Saffiotti, IJCAI 2016): the robot's choice in each situation."""

from __future__ import annotations

from fractions import Fraction

import pytest

from conftest import ROOT
from proactive_logic.cli import main
from proactive_logic.scenario.loading import load
from proactive_logic.loop.check import check
from proactive_logic.loop.closed_loop import Policy, loop_of
from proactive_logic.loop.properties import read_properties
from proactive_logic.engines.reference import ReferenceEngine
from registry import TRACING_CHECKERS  # noqa: E402

MEDICATION = ROOT / "examples" / "medication"


@pytest.fixture(scope="module")
def medication():
    return load(MEDICATION)


@pytest.mark.parametrize("state, action, kind, degree", [
    ("breakfast", None, None, None),                 # reminding at breakfast would be pedantic: no opportunity
    ("lunch", "remind", 0, Fraction(3, 10)),         # adequate
    ("dinner", "remind", 0, Fraction(3, 5)),         # needed: a larger degree
    ("bedtime", "bring_pills", 0, Fraction(1)),      # to bed without them: bring the pills
    ("breakfast-out", "bring_pills", 0, Fraction(1, 2)),  # out all day: bring them at breakfast
    ("lunch-out", None, None, None),                 # she has them with her
])
def test_the_robots_choice_in_each_situation(medication, state, action, kind, degree):
    evaluation = ReferenceEngine(medication.system).evaluate(medication.state(state), medication.lookahead)
    chosen = evaluation.chosen
    if action is None:
        assert chosen is None and evaluation.eq == 1
    else:
        assert (chosen.action, chosen.kind, chosen.degree) == (action, kind, degree)


def test_out_all_day_bring_beats_a_pedantic_reminder(medication):
    ev = ReferenceEngine(medication.system).evaluate(medication.state("breakfast-out"), 0)
    remind, bring = sorted((o for o in ev.opportunities), key=lambda o: o.action)[::-1]
    assert remind.degree == bring.degree == Fraction(1, 2)
    assert bring.benefit == 1 and remind.benefit == Fraction(4, 5)  # the tie goes to the larger benefit


def test_every_expected_outcome_of_the_medication_properties(medication):
    properties = read_properties(MEDICATION / "properties.toml")
    for prop in properties:
        for e in prop.expectations:
            loop = loop_of(medication, Policy(e.policy, medication.lookahead if e.lookahead is None else e.lookahead))
            start = medication.state(e.start or "breakfast")
            for checker in TRACING_CHECKERS:
                assert check(loop, start, prop.formula, e.length, checker).word == e.outcome, (prop.name, e, checker)


def test_the_observed_days_are_traces_of_the_loop(medication):
    loop = loop_of(medication, Policy("eqm", 0))
    for label in ("forgetful-day", "day-out"):
        states = [medication.state(n) for n in medication.scenario.run(label).states]
        for here, there in zip(states, states[1:]):
            assert any(there in loop.successors(r) for r in loop.turn(here).outcomes), (label, here)


def test_all_properties_and_the_graph_from_the_command_line(tmp_path, capsys):
    assert main(["check", str(MEDICATION), "--all"]) == 0
    assert "all as expected" in capsys.readouterr().out
    out = tmp_path / "medication.svg"
    assert main(["graph", str(MEDICATION), "--run", "forgetful-day", "-o", str(out)]) == 0
    assert "lunch" in out.read_text() and "remind her" in out.read_text()
