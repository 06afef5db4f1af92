"""`proactive crosscheck`, `--engine`, `export-facts`, and the solvers' failures."""

import json
import shlex
import subprocess
import sys
from fractions import Fraction

import pytest

from proactive_logic.io.resources import encoding

from conftest import HIKING, ROOT
from proactive_logic.engines import protocol
from proactive_logic.engines.asp import AspEngine
from proactive_logic.cli import main
from proactive_logic.model.opportunity import Opportunity
from proactive_logic.errors import SolverError, SolverTimeout
from proactive_logic.io.explicit_json import parse_explicit_system

SMALL = """{"format": "proactive-logic/explicit-system@1",
 "states": {"s0": {"atoms": ["a"], "des": "1"}, "s1": {"atoms": ["b"], "des": "1/3"}, "s2": {"atoms": [], "des": "7/10"}},
 "free_run": {"s0": ["s1", "s2"], "s1": ["s1"]}, "actions": {"fix": {"s1": ["s0", "s2"]}, "go": {"s0": ["s2"]}},
 "horizon": 2}"""


def run_json(capsys, argv, code=0):
    assert main(argv) == code
    return json.loads(capsys.readouterr().out)


def test_hiking_cross_checks_clean_in_every_engine_and_both_encodings(capsys):
    out = run_json(capsys, ["crosscheck", str(HIKING), "--json"])
    assert out["engines"] == ["reference", "asp", "asp-factored", "smt"]
    assert out["states"] == 13 and out["mismatches"] == []
    assert out["values"] == out["quantities"] * 4 and out["quantities"] == 13 * (1 + 6 * 2) * 13 + 13 * 2


def test_explicit_file_default_engines(tmp_path, capsys):
    path = tmp_path / "s.json"
    path.write_text(SMALL)
    out = run_json(capsys, ["crosscheck", str(path), "--json"])
    assert out["engines"] == ["reference", "asp", "smt"] and out["mismatches"] == [] and out["states"] == 3


def test_a_mismatch_is_printed_and_exits_1(tmp_path, capsys, monkeypatch):
    path = tmp_path / "s.json"
    path.write_text(SMALL)
    real_make = protocol.make_engine

    class OffByOne:
        """The reference engine with one value changed, to see the report of a mismatch."""

        def __init__(self, system):
            self.inner, self.name = real_make("reference", system), "broken"

        def pool(self, state, horizon):
            pool = list(self.inner.pool(state, horizon))
            if state == "s1":
                o = pool[0]
                pool[0] = Opportunity(o.kind, o.action, o.state, o.k, o.degree + Fraction(1, 100), o.benefit)
            return pool

        def evaluate(self, state, horizon):
            return self.inner.evaluate(state, horizon)

        def prepare(self, states, horizon):
            pass

    monkeypatch.setattr(protocol, "make_engine", lambda name, system, conventions=None, timeout=None: (
        OffByOne(system) if name == "broken" else real_make(name, system, conventions, timeout=timeout)))
    out = run_json(capsys, ["crosscheck", str(path), "--engines", "reference,broken", "--json"], code=1)
    (m,) = out["mismatches"]
    assert m["state"] == "s1" and m["type"] == 0 and m["k"] == 0 and set(m["values"]) == {"reference", "broken"}
    assert main(["crosscheck", str(path), "--engines", "reference,broken"]) == 1
    assert "compared: 1 mismatch\n" in capsys.readouterr().out


@pytest.mark.parametrize("engine", ["asp", "smt"])
def test_engine_flag_gives_identical_json(capsys, engine):
    ref = run_json(capsys, ["opps", str(HIKING), "--all-states", "--json"])
    other = run_json(capsys, ["opps", str(HIKING), "--all-states", "--json", "--engine", engine])
    for a, b in zip(ref["states"], other["states"]):
        assert b.pop("engine") == engine and a.pop("engine") == "reference"
        assert a == b
    assert run_json(capsys, ["run", "--mode", "eqm", "--json"]) == run_json(capsys, ["run", "--mode", "eqm", "--json", "--engine", engine])


def test_factored_encoding_on_the_command_line(capsys):
    a = run_json(capsys, ["opps", str(HIKING), "--state", "s2.0", "--json", "--engine", "asp", "--asp-encoding", "factored"])
    b = run_json(capsys, ["opps", str(HIKING), "--state", "s2.0", "--json"])
    assert a["opportunities"] == b["opportunities"] and a["engine"] == "asp-factored"


@pytest.mark.parametrize("engine", ["asp", "smt"])
def test_solver_timeout_is_reported_not_read_as_no_opportunity(capsys, engine):
    assert main(["opps", str(HIKING), "--state", "s2.0", "--engine", engine, "--solver-timeout", "0.000001"]) == 4
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and engine in err[0] and "--solver-timeout" in err[0]


def test_clingo_errors_are_solver_errors():
    engine = AspEngine(parse_explicit_system(SMALL))
    with pytest.raises(SolverError, match="clingo"):
        engine._solve(["asp/eqm.lp"], "state(.", 2)
    with pytest.raises(SolverTimeout):
        AspEngine(parse_explicit_system(SMALL), timeout=1e-9).evaluate("s0", 2)


def test_factored_needs_a_scenario(tmp_path, capsys):
    path = tmp_path / "s.json"
    path.write_text(SMALL)
    assert main(["crosscheck", str(path), "--engines", "reference,asp-factored"]) == 2
    assert "asp-factored needs a scenario" in capsys.readouterr().err


def clingo_values(programs, facts, horizon, den):
    proc = subprocess.run([sys.executable, "-m", "clingo", *programs, str(facts), "-c", f"horizon={horizon}", "-c", f"den={den}",
                           "--outf=2"], capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode in (0, 10, 30), proc.stderr  # 10/30: the clingo binary's codes for SAT
    out = json.loads(proc.stdout)
    assert out["Result"] == "SATISFIABLE"
    (witness,) = out["Call"][0]["Witnesses"]
    return sorted(witness["Value"])


def test_export_facts_runs_with_the_plain_clingo_application(tmp_path, capsys):
    facts = tmp_path / "hiking.lp"
    assert main(["export-facts", str(HIKING), "-o", str(facts)]) == 0
    header = facts.read_text().splitlines()[1]
    assert header.startswith("% run: python -m clingo ")
    # the hint runs as printed from any directory: it names the installed encoding's real path
    command = shlex.split(header[len("% run: "):])
    assert command[3] == str(encoding("asp/eqm.lp"))
    proc = subprocess.run([sys.executable, *command[1:], "--outf=2"], capture_output=True, text=True, cwd=tmp_path)
    assert json.loads(proc.stdout)["Result"] == "SATISFIABLE", proc.stderr
    values = clingo_values(["encodings/asp/eqm.lp"], facts, 2, 100)
    assert 'opp(5,"warn","s2.0",2,100,100)' in values and 'eq("s2.0",0)' in values
    factored = tmp_path / "s20.lp"
    assert main(["export-facts", str(HIKING), "--encoding", "factored", "--state", "s2.0", "-o", str(factored)]) == 0
    values = clingo_values(["encodings/asp/factored.lp", "encodings/asp/eqm.lp"], factored, 2, 100)
    assert 'opp(5,"warn",r,2,100,100)' in values and "eq(r,0)" in values
    capsys.readouterr()


def test_asp_scales_a_slice_by_the_whole_models_denominator(tmp_path, capsys):
    # s0's slice has Des values in tenths only; the model's denominator (30) comes from s9, out of reach
    text = SMALL.replace('"des": "1/3"', '"des": "3/10"').replace('"s2": {"atoms": [], "des": "7/10"}',
                                                                    '"s2": {"atoms": [], "des": "7/10"}, "s9": {"atoms": ["z"], "des": "1/3"}')
    path = tmp_path / "s.json"
    path.write_text(text)
    system = parse_explicit_system(text)
    assert system.des_denominator() == 30
    ref = run_json(capsys, ["opps", str(path), "--state", "s0", "--horizon", "1", "--json"])
    asp = run_json(capsys, ["opps", str(path), "--state", "s0", "--horizon", "1", "--json", "--engine", "asp"])
    assert ref["opportunities"] == asp["opportunities"] and ref["eq"] == asp["eq"]
    facts = tmp_path / "s.lp"
    assert main(["export-facts", str(HIKING), "--state", "s0", "--horizon", "0", "-o", str(facts)]) == 0
    assert "-c den=100" in facts.read_text().splitlines()[1]
