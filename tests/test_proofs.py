"""The theorem catalogue at the default bound: every outcome as expected, every
counterexample replayed through `proactive opps`."""

import json
from fractions import Fraction
from pathlib import Path

import pytest

from conftest import ROOT
from proactive_logic.cli import main
from proactive_logic.model.conventions import NAMED
from proactive_logic.verify.catalogue import CATALOGUE
from proactive_logic.verify.prover import Refuted, prove, query, run_theorem

REFUTED = {t.name for t in CATALOGUE if t.expected == "refuted"}
RECORD = json.loads((ROOT / "proofs" / "outcomes.json").read_text())


def opps(capsys, path, conventions, lookahead):
    assert main(["opps", str(path), "--state", "x0", "--json", "-K", str(lookahead), "--conventions", conventions]) == 0
    return json.loads(capsys.readouterr().out)


def replays(capsys, name: str, file: Path) -> bool:
    """The counterexample, read back by ``proactive opps``, shows the violation the theorem names."""
    if name == "desirable-state-in-equilibrium":
        system = json.loads(file.read_text())
        assert Fraction(system["states"]["x0"]["des"]) == 1
        return Fraction(opps(capsys, file, "default", system["lookahead"])["eq"]) < 1  # fully desirable, not in equilibrium
    low, high, conventions = {"opp6-below-opp5-inf-empty-one": (5, 6, "inf-empty-one"),
                              "future-types-below-present": (1, 3, "default")}[name]
    deg = {(o["type"], o["action"], o["k"]): Fraction(o["degree"]) for o in opps(capsys, file, conventions, 1)["opportunities"]}
    return any(d > deg.get((low, a, k), 0) for (t, a, k), d in deg.items() if t == high)


def test_the_record_covers_the_catalogue():
    assert list(RECORD["theorems"]) == [t.name for t in CATALOGUE] and len(CATALOGUE) >= 10
    assert (RECORD["bound"], RECORD["lookahead"]) == (4, 3)


@pytest.mark.parametrize("theorem", CATALOGUE, ids=lambda t: t.name)
def test_each_theorem_at_the_full_bound(theorem, tmp_path, capsys):
    """The catalogue at the default bound (N = 4, K <= 3), each theorem once: the
    expected outcome, the recorded solver answers, every counterexample replayed."""
    record = run_theorem(theorem, RECORD["bound"], RECORD["lookahead"], tmp_path)
    assert record.outcome == theorem.expected
    assert (record.z3, record.cvc5) == (("sat", "sat") if record.outcome == "refuted" else ("unsat", "unsat"))
    assert {"scope": record.scope, "z3": record.z3, "cvc5": record.cvc5, "outcome": record.outcome} \
        == RECORD["theorems"][theorem.name]
    if theorem.name in REFUTED:
        assert record.file is not None and replays(capsys, theorem.name, Path(record.file))


def test_the_json_report_at_a_small_bound(tmp_path, capsys):
    assert main(["prove", "--json", "--scope", "bounded", "--bound", "2", "--lookahead", "1",
                 "--output-dir", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["all_as_expected"] and data["bound"] == 2 and data["lookahead"] == data["horizon"] == 1
    assert [t["theorem"] for t in data["theorems"]] == [t.name for t in CATALOGUE]
    for t in data["theorems"]:
        assert t["outcome"] == t["expected"]
        assert (t["counterexample"] is not None) == (t["outcome"] == "refuted")


def test_a_wrong_expectation_fails_the_command(tmp_path, capsys, monkeypatch):
    import dataclasses

    import proactive_logic.verify.catalogue as catalogue

    wrong = [dataclasses.replace(t, expected="proved") if t.name == "desirable-state-in-equilibrium" else t for t in CATALOGUE]
    monkeypatch.setattr(catalogue, "CATALOGUE", wrong)
    assert main(["prove", "--theorem", "desirable-state-in-equilibrium", "--scope", "bounded",
                 "--output-dir", str(tmp_path)]) == 1
    assert "NOT AS EXPECTED" in capsys.readouterr().out


def test_refuted_raises_with_the_countermodel(tmp_path):
    theorem = next(t for t in CATALOGUE if t.name == "future-types-below-present")
    with pytest.raises(Refuted) as caught:
        prove(theorem, 3, 1, tmp_path)
    assert caught.value.system.des("x0") >= 0 and caught.value.file.exists()


def test_queries_are_smt_lib_for_both_solvers():
    """A theorem given as steps is one script: a push/pop scope per lemma, the lemmas
    asserted, the last step checked; z3 run on the text as written says unsat to every check."""
    import z3

    theorem = CATALOGUE[0]  # degrees-in-unit-interval: the degrees' bounds, then Eq's
    text, _ = query(theorem, 3, 1)
    checks = text.count("(check-sat)")
    assert text.startswith("(set-logic QF_LRA)") and text.rstrip().endswith("(pop 1)") and checks == 2 * 6 + 2 + 1
    assert z3.Z3_eval_smtlib2_string(z3.main_ctx().ref(), text).split() == ["unsat"] * checks


@pytest.mark.parametrize("false_step", [0, 1])
def test_a_false_step_refutes_the_theorem(false_step, tmp_path):
    """Splitting a property into steps keeps its meaning: a false lemma, or a false last
    step checked with the lemmas asserted, is refuted with a countermodel that replays."""
    import dataclasses

    from proactive_logic.verify.catalogue import opp3_le_opp1_holds

    def prop(ctx):
        if ctx.lookahead == 0:
            return []  # the empty conjunction: Opp_3 <= Opp_1 is about k >= 1
        true, false = f"(<= 0.0 {ctx.deg(1, 'a', 1)})", f"(<= {ctx.deg(3, 'a', 1)} {ctx.deg(1, 'a', 1)})"
        return [false, true] if false_step == 0 else [true, false]

    theorem = dataclasses.replace(CATALOGUE[0], name="split", prop=prop, holds=opp3_le_opp1_holds)
    with pytest.raises(Refuted) as caught:
        prove(theorem, 3, 1, tmp_path)
    assert caught.value.file.exists()


def test_unknown_theorem(capsys):
    assert main(["prove", "--theorem", "nope"]) == 2
    assert "unknown theorem 'nope'" in capsys.readouterr().err


def test_conventions_are_named():
    assert set(NAMED) == {"default", "inf-empty-one", "stutter"}


def test_unknown_is_reported_with_its_query(tmp_path, capsys):
    assert main(["prove", "--theorem", "degrees-in-unit-interval", "--scope", "bounded", "--solver-timeout", "0.001",
                 "--json", "--output-dir", str(tmp_path)]) == 1
    (t,) = json.loads(capsys.readouterr().out)["theorems"]
    assert t["outcome"] == "unknown" and t["query"].endswith(".smt2") and t["counterexample"] is None
    assert (tmp_path / t["query"].rsplit("/", 1)[-1]).read_text().startswith("(set-logic QF_LRA)")


def test_a_solver_that_times_out_says_unknown_not_something_else():
    """cvc5 answers ``unknown (TIMEOUT)``: that is unknown (exit 1 with the query), never a disagreement (exit 3)."""
    from proactive_logic.verify.prover import _verdict

    assert _verdict("unknown (TIMEOUT)") == ("unknown", "TIMEOUT")
    assert _verdict("unsat") == ("unsat", "") and _verdict("sat") == ("sat", "")


def test_a_time_limit_of_a_fraction_of_a_millisecond_is_a_timeout_not_ctrl_c(tmp_path):
    """z3, after push, says ``canceled`` when its limit (whole milliseconds) runs out: with
    --solver-timeout 0.0109 that is 11 ms, and the answer is unknown, never an interrupt."""
    from proactive_logic.verify.prover import Context, Script, _milliseconds, _z3

    assert _milliseconds(0.0109) == 11 and _milliseconds(0.0001) == 1 and _milliseconds(2) == 2000
    theorem = CATALOGUE[0]
    answers, model, reason = _z3(Script.of(theorem, Context(4, 3, theorem.conventions)), 0.0109)
    assert answers[-1] == "unknown" and reason == "timeout" and model is None
