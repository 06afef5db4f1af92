"""The theorem catalogue at the default bound: every outcome as expected, every
counterexample replayed through `proactive opps`."""

import json
from fractions import Fraction

import pytest

from proactive_logic.cli import main
from proactive_logic.model.conventions import NAMED
from proactive_logic.verify.catalogue import CATALOGUE
from proactive_logic.verify.prover import Refuted, prove, query

REFUTED = {t.name for t in CATALOGUE if t.expected == "refuted"}


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("proofs")
    import contextlib
    import io

    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        code = main(["prove", "--json", "--output-dir", str(out)])
    return code, json.loads(buffer.getvalue()), out


def test_every_outcome_is_the_expected_one(report):
    code, data, _ = report
    assert code == 0 and data["all_as_expected"] and data["bound"] == 4 and data["horizon"] == 3
    assert [t["theorem"] for t in data["theorems"]] == [t.name for t in CATALOGUE]
    assert len(CATALOGUE) >= 10
    for t in data["theorems"]:
        assert t["outcome"] == t["expected"]
        assert (t["z3"], t["cvc5"]) == (("sat", "sat") if t["outcome"] == "refuted" else ("unsat", "unsat"))


def opps(capsys, path, conventions, horizon):
    assert main(["opps", str(path), "--state", "x0", "--json", "--horizon", str(horizon), "--conventions", conventions]) == 0
    return json.loads(capsys.readouterr().out)


def test_counterexamples_replay_through_proactive_opps(report, capsys):
    _, data, out = report
    by_name = {t["theorem"]: t for t in data["theorems"]}
    for name in REFUTED:
        assert by_name[name]["counterexample"] is not None
    system = json.loads((out / "desirable-state-in-equilibrium.json").read_text())
    assert Fraction(system["states"]["x0"]["des"]) == 1
    result = opps(capsys, out / "desirable-state-in-equilibrium.json", "default", system["lookahead"])
    assert Fraction(result["eq"]) < 1  # fully desirable, not in equilibrium

    result = opps(capsys, out / "opp6-below-opp5-inf-empty-one.json", "inf-empty-one", 1)
    deg = {(o["type"], o["action"], o["k"]): Fraction(o["degree"]) for o in result["opportunities"]}
    assert any(d > deg.get((5, a, k), 0) for (t, a, k), d in deg.items() if t == 6)

    result = opps(capsys, out / "future-types-below-present.json", "default", 1)
    deg = {(o["type"], o["action"], o["k"]): Fraction(o["degree"]) for o in result["opportunities"]}
    assert any(d > deg.get((1, a, k), 0) for (t, a, k), d in deg.items() if t == 3)


def test_a_wrong_expectation_fails_the_command(tmp_path, capsys, monkeypatch):
    import dataclasses

    import proactive_logic.verify.catalogue as catalogue

    wrong = [dataclasses.replace(t, expected="proved") if t.name == "desirable-state-in-equilibrium" else t for t in CATALOGUE]
    monkeypatch.setattr(catalogue, "CATALOGUE", wrong)
    assert main(["prove", "--theorem", "desirable-state-in-equilibrium", "--output-dir", str(tmp_path)]) == 1
    assert "EXPECTED PROVED" in capsys.readouterr().out


def test_refuted_raises_with_the_countermodel(tmp_path):
    theorem = next(t for t in CATALOGUE if t.name == "future-types-below-present")
    with pytest.raises(Refuted) as caught:
        prove(theorem, 3, 1, tmp_path)
    assert caught.value.system.des("x0") >= 0 and caught.value.file.exists()


def test_queries_are_smt_lib_for_both_solvers():
    text, _ = query(CATALOGUE[0], 3, 1)
    assert text.startswith("(set-logic QF_LRA)") and text.rstrip().endswith("(check-sat)")


def test_unknown_theorem(capsys):
    assert main(["prove", "--theorem", "nope"]) == 2
    assert "unknown theorem 'nope'" in capsys.readouterr().err


def test_conventions_are_named():
    assert set(NAMED) == {"default", "inf-empty-one", "stutter"}


def test_unknown_is_reported_with_its_query(tmp_path, capsys):
    assert main(["prove", "--theorem", "degrees-in-unit-interval", "--solver-timeout", "0.001", "--json",
                 "--output-dir", str(tmp_path)]) == 1
    (t,) = json.loads(capsys.readouterr().out)["theorems"]
    assert t["outcome"] == "unknown" and t["query"].endswith(".smt2") and t["counterexample"] is None
    assert (tmp_path / t["query"].rsplit("/", 1)[-1]).read_text().startswith("(set-logic QF_LRA)")
