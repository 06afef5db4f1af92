"""Building a scenario in Python gives the same scenario as the files."""

import tomllib
from fractions import Fraction

import pytest

from conftest import HIKING
from proactive_logic.scenario.builder import ScenarioBuilder
from proactive_logic.errors import InputError


def tiny() -> ScenarioBuilder:
    b = ScenarioBuilder("tiny", horizon=1)
    b.pddl("(define (domain tiny) (:requirements :strips :negative-preconditions) (:predicates (hungry) (fed))"
           " (:action feed :parameters () :precondition (hungry) :effect (and (fed) (not (hungry)))))",
           "(define (problem p) (:domain tiny) (:init) (:goal (fed)))")
    b.agents(human=["feed"], robot=["feed"])
    b.free_run("gets_hungry", if_=["!hungry", "!fed"], then=[["hungry"]])
    b.desirability("first", "1").des_rule("hungry", ["hungry"], "1/3")
    b.scheme("feed", action="feed", describe="feed")
    b.goal("eat", ["fed"])
    b.state("start", init=True).state("hungry", atoms=["hungry"])
    b.run("day", ["start", "hungry"], mode="eqm")
    return b


def test_a_built_scenario_loads_with_every_check(tmp_path):
    loaded = tiny().load(tmp_path / "tiny")
    assert (tmp_path / "tiny" / "scenario.toml").is_file()
    system = loaded.system
    assert system.des(loaded.state("hungry")) == Fraction(1, 3)
    assert system.successors(loaded.state("start")) == {loaded.state("hungry")}


def test_a_mistake_is_reported_in_the_written_file(tmp_path):
    b = tiny().des_rule("bad", ["flying"], "0.5")
    with pytest.raises(InputError) as error:
        b.load(tmp_path / "bad")
    assert "scenario.toml" in str(error.value) and "desirability.rule.bad.if" in str(error.value)


def test_the_toml_is_the_format(tmp_path):
    data = tomllib.loads(tiny().toml())
    assert data["format"] == "proactive-logic/scenario@1" and data["free_run"][0]["then"] == [["hungry"]]
    hiking = tomllib.loads((HIKING / "scenario.toml").read_text())
    assert set(data) <= set(hiking) | {"loop"}
