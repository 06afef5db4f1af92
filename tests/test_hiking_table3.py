"""Golden test: Table 3 of the paper (EqM only, K = 2), typed in from the paper."""

import json
import tomllib
from fractions import Fraction

import pytest

from conftest import HIKING
from proactive_logic.cli import main
from proactive_logic.engines.reference import ReferenceEngine

PAPER = tomllib.loads((HIKING / "paper_tables.toml").read_text())
OBJECTS = PAPER["any"]["gather"]
ROWS = PAPER["table3"]["row"]


def expand(action: str) -> list[str]:
    if action == "gather(any)":
        return [f"gather({o})" for o in OBJECTS]
    return [action]


def paper_set(row) -> set[tuple[int, str, int, Fraction]]:
    return {
        (t, a, entry["k"], Fraction(entry["degree"]))
        for entry in row["opportunities"]
        for t in entry["types"]
        for a in expand(entry["action"])
    }


@pytest.mark.parametrize("row", ROWS, ids=[r["state"] for r in ROWS])
def test_table3_row(hiking, row):
    engine = ReferenceEngine(hiking.system)
    ev = engine.evaluate(hiking.state(row["state"]), PAPER["table3"]["lookahead"])
    computed = {(o.kind, o.action, o.k, o.degree) for o in ev.opportunities}
    assert computed == paper_set(row)
    chosen = row["chosen"]
    assert ev.chosen is not None
    assert ev.chosen.action == chosen["action"]
    assert ev.chosen.kind in chosen["types"]
    assert ev.chosen.k == chosen["k"]
    assert ev.chosen.degree == Fraction(chosen["degree"])


def test_table3_through_the_command(capsys):
    assert main(["run", str(HIKING), "--mode", "eqm", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["scenario"] == "hiking" and out["mode"] == "eqm"
    assert [s["label"] for s in out["steps"]] == [r["state"] for r in ROWS]
    for step, row in zip(out["steps"], ROWS):
        computed = {(o["type"], o["action"], o["k"], Fraction(o["degree"])) for o in step["opportunities"]}
        assert computed == paper_set(row)
        assert all(o["source"] == "eqm" for o in step["opportunities"])
        assert (step["chosen"]["action"], step["chosen"]["k"]) == (row["chosen"]["action"], row["chosen"]["k"])


def test_readable_table_groups_like_the_paper(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "250")  # cells whole
    assert main(["run", str(HIKING)]) == 0
    out = capsys.readouterr().out
    assert "Opp_{3,4,5,6}(gather(any), s, 1) = 0.01" in out
    assert "Opp_{3,4}(clean, s, 1) = 0.4" in out
    assert "clean the dishes in 1 step" in out
    assert "warn the human of the weather now, effect seen in 2 steps" in out


def test_paper_des_values(hiking):
    des = {"s0": "1", "s1.0": "0.6", "s1.1": "0.6", "s2.0": "1", "s4.0": "0", "s4.1": "0.4"}
    for name, value in des.items():
        assert hiking.system.des(hiking.state(name)) == Fraction(value), name


def test_free_run_of_figure3(hiking):
    sys_, st = hiking.system, hiking.state
    assert sys_.successors(st("s0")) == {st("s1.0"), st("s1.1")}
    assert sys_.successors(st("s1.0")) == {st("s2.0")}
    assert sys_.successors(st("s1.1")) == {st("s2.1")}
    assert sys_.successors(st("s2.0")) == {st("s3.0")}
    assert sys_.successors(st("s3.0")) == {st("s4.0"), st("s4.1")}
    assert sys_.successors(st("s4.0")) == frozenset()  # time 4: the scenario ends
