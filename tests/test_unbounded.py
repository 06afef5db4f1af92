"""The unbounded proof layer (issue 15): every theorem for every finite system,
by z3 and cvc5; refutations with solver-found finite countermodels, replayed;
the axiomatised definitions tied to the engines' values on concrete systems;
the stored artefacts rechecked."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest
import z3
from hypothesis import example, given, settings, strategies as st
from budget import examples

from proactive_logic.cli import main
from proactive_logic.engines.reference import ReferenceEngine
from proactive_logic.io.explicit_json import read_explicit_system
from proactive_logic.model.conventions import NAMED
from proactive_logic.model.system import ExplicitState, ExplicitSystem
from proactive_logic.verify.catalogue import INF_EMPTY_ONE_STUTTER
from proactive_logic.verify.smtlib import read_script, same_query
from proactive_logic.verify.catalogue import CATALOGUE
from proactive_logic.verify.unbounded import Definitions
from proactive_logic.verify.unbounded_catalogue import UNBOUNDED
from proactive_logic.verify.unbounded_prover import run_unbounded
from proactive_logic.vocabulary import Outcome
from strategies import explicit_systems

ROOT = Path(__file__).resolve().parent.parent
STORED = ROOT / "proofs" / "unbounded"


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    out = tmp_path_factory.mktemp("unbounded")
    return out, {e.name: run_unbounded(e, out, timeout=60) for e in UNBOUNDED}


def test_every_unbounded_theorem_has_its_expected_outcome_by_both_solvers(records):
    _, got = records
    proved = [r for r in got.values() if r.outcome is Outcome.PROVED]
    refuted = [r for r in got.values() if r.outcome is Outcome.REFUTED]
    assert all(r.as_expected for r in got.values()), {n: r.outcome for n, r in got.items() if not r.as_expected}
    assert len(proved) >= 10 and len(refuted) >= 2
    for r in proved:
        assert all((a.z3, a.cvc5) == ("unsat", "unsat") for a in r.answers), r.entry.name
    for r in refuted:
        assert [(a.z3, a.cvc5) for a in r.answers] == [("confirmed", "sat")]


def test_every_true_bounded_theorem_is_proved_unbounded():
    unbounded = {e.name for e in UNBOUNDED}
    assert {t.name for t in CATALOGUE} <= unbounded


def test_induction_theorems_prove_a_base_and_a_step(records):
    _, got = records
    for name in ("deterministic-pairs-equal", "opp6-below-opp5-inf-empty-one-stutter"):
        queries = [a.query.name for a in got[name].answers]
        assert [q.rsplit(".", 1)[-1] for q in queries[:-1]] == ["base", "step"] and queries[-1] == name


@pytest.mark.parametrize("name", ["desirable-state-in-equilibrium", "opp6-below-opp5-inf-empty-one",
                                  "future-types-below-present"])
def test_each_countermodel_is_a_finite_explicit_system_that_violates_the_conjecture(records, name):
    _, got = records
    record = got[name]
    system = read_explicit_system(Path(record.file))
    entry = record.entry
    engine = ReferenceEngine(system, entry.conventions)
    assert any(not entry.bounded.holds(engine, s, entry.refute_at) for s in system.states)


@pytest.mark.parametrize("name", ["desirable-state-in-equilibrium", "opp6-below-opp5-inf-empty-one",
                                  "future-types-below-present"])
def test_each_stored_countermodel_refutes_as_written(name, capsys):
    """The stored file, read as it is: its own K and start state violate the bounded statement (issue 27,
    item 11: it said lookahead 0 and named no state, and refuted only at K = 1)."""
    entry = next(e for e in UNBOUNDED if e.name == name)
    file = STORED / f"{name}.json"
    system = read_explicit_system(file)
    assert (system.lookahead, system.initial) == (entry.refute_at, "x0")
    assert not entry.bounded.holds(ReferenceEngine(system, entry.conventions), system.initial, system.lookahead)
    if entry.conventions.name == "default":   # the command with nothing but the file
        assert main(["opps", str(file), "--json"]) == 0
        shown = json.loads(capsys.readouterr().out)
        assert shown["state"] == "x0" and shown["lookahead"] == entry.refute_at


def test_a_false_statement_is_not_proved():
    """The axioms are not contradictory: a false statement (Opp_3 <= Opp_1 for all k) is
    neither unsat for z3 nor for cvc5 in the proofs' (symbolic look-ahead) setting."""
    from proactive_logic.verify.unbounded_catalogue import Unbounded, future_types_below_present

    entry = Unbounded("false", "", NAMED["default"], Outcome.PROVED, future_types_below_present)
    assert run_unbounded(entry, Path("/nonexistent-never-written"), timeout=5).outcome is not Outcome.PROVED


# -- item 3: the axiomatised definitions are the engines' -----------------------------------------
def _check(facts: list) -> str:
    solver = z3.Solver()
    solver.set("timeout", 60000)
    solver.add(*facts)
    return str(solver.check())


def _system(des: dict, free: dict, actions: dict, lookahead: int) -> ExplicitSystem:
    states = {n: ExplicitState(n, frozenset((n,)), Fraction(v)) for n, v in des.items()}
    return ExplicitSystem(states, {n: frozenset(ts) for n, ts in free.items()},
                          {a: {n: frozenset(ts) for n, ts in m.items()} for a, m in actions.items()}, lookahead)


# the cases the conventions tell apart: a dead end (stutter), an empty look-ahead (inf {} = 1),
# an action applicable nowhere but one state, a look-ahead beyond the free-run
DEAD_END = _system({"x0": "1/2", "x1": "0"}, {"x0": ["x1"]}, {"a": {"x0": ["x0"]}, "b": {"x1": ["x0", "x1"]}}, 2)
BRANCHING = _system({"x0": "1", "x1": "1/4", "x2": "3/4"}, {"x0": ["x1", "x2"], "x2": ["x2"]},
                    {"a": {"x1": ["x2"]}}, 2)
# a dead end (s0) under every action's self-loop, entered from both other states: z3 took over a minute on
# it before the instances carried the domain closure at the witnesses
DEAD_END_ENTERED = ExplicitSystem(
    {"s0": ExplicitState("s0", frozenset(), Fraction(0)), "s1": ExplicitState("s1", frozenset({"p1"}), Fraction(0)),
     "s2": ExplicitState("s2", frozenset({"p2"}), Fraction(0))},
    {"s1": frozenset({"s0", "s1", "s2"}), "s2": frozenset({"s0", "s1"})},
    {"a0": {"s0": frozenset({"s0"}), "s1": frozenset({"s1"}), "s2": frozenset({"s0", "s1"})},
     "a1": {"s0": frozenset({"s0"}), "s1": frozenset({"s1"})}}, 2)
CONVENTIONS = {**NAMED, INF_EMPTY_ONE_STUTTER.name: INF_EMPTY_ONE_STUTTER}
HIRR_DEGREE = Fraction(1, 2)


@settings(max_examples=int(os.environ.get("PROACTIVE_REFINEMENT_EXAMPLES", 4)), deadline=None)
@given(system=explicit_systems(max_states=3, max_actions=2, max_horizon=2).filter(lambda s: s.actions),
       conventions=st.sampled_from(sorted(CONVENTIONS)), fixed=st.booleans(), at=st.integers(0, 2))
@example(system=DEAD_END, conventions="stutter", fixed=False, at=0)
@example(system=DEAD_END, conventions="inf-empty-one", fixed=False, at=0)
@example(system=DEAD_END, conventions="inf-empty-one+stutter", fixed=True, at=0)
@example(system=BRANCHING, conventions="default", fixed=False, at=0)
@example(system=BRANCHING, conventions="inf-empty-one", fixed=True, at=0)
@example(system=DEAD_END_ENTERED, conventions="stutter", fixed=False, at=0)
def test_the_unbounded_definitions_give_the_reference_values_on_a_concrete_system(system, conventions, fixed, at):
    """Instantiate the sorts by an explicit system's states and actions (the proofs'
    axioms, with a symbolic look-ahead, instantiated at them and at k = -1 .. K + 1; or
    the refutations' axioms, one symbol per look-ahead up to K): at every state they
    entail exactly the reference engine's value of every degree of the pool, of Eq and of
    the integrated pool's best degree (a HIRR degree of 1/2 added) -- at every state with
    the refutations' axioms, at one (``at``) with the proofs', whose instances are many
    more; they are consistent with the system; and they do not entail Eq plus 1/3."""
    conv = CONVENTIONS[conventions]
    K = system.lookahead
    reference = ReferenceEngine(system, conv)
    d = Definitions(conv, lookaheads=K if fixed else None)
    facts, states, actions = d.concrete(system)
    claims, eqs = [], []
    names = sorted(system.states)
    for state in names if fixed else [names[at % len(names)]]:
        pool = list(reference.pool(state, K))
        claims += [d.opp(o.kind, actions[o.action], states[state], o.k) == z3.RealVal(str(o.degree)) for o in pool]
        eq = reference.eq(state, K)
        eqs.append((d.eq(states[state], K), eq))
        claims.append(eqs[-1][0] == z3.RealVal(str(eq)))
        best = max([o.degree for o in pool] + [Fraction(0)])
        claims.append(d.pool_max(states[state], K, extra=z3.RealVal(str(HIRR_DEGREE))) ==
                      z3.RealVal(str(max(best, HIRR_DEGREE))))
    # after the claims: their terms make the aggregates' axioms, which the instances must include
    facts = facts + d.instances(list(states.values()), list(actions.values()), K)
    assert _check(facts) == "sat"
    assert _check(facts + [z3.Not(z3.And(claims))]) == "unsat"
    term, value = eqs[0]
    assert _check(facts + [term == z3.RealVal(str(value + Fraction(1, 3)))]) == "unsat"


# -- item 4: the stored artefacts -------------------------------------------------------------------
def test_the_stored_queries_are_the_ones_prove_writes(tmp_path):
    # as they are made: by the command, in a process of its own (z3's printer shares
    # subterms by what else its context holds, so a process that built other queries
    # first prints the same query with other lets)
    done = subprocess.run([sys.executable, "-m", "proactive_logic", "prove", "--scope", "unbounded",
                           "--output-dir", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    written = {p.name: p.read_text() for p in (tmp_path / "unbounded").glob("*.smt2")}
    stored = {p.name: p.read_text() for p in STORED.glob("*.smt2")}
    assert set(written) == set(stored), "regenerate with proactive prove --scope unbounded --output-dir proofs"
    # the same assertions, term for term; z3's printer shares subterms in lets as the history of the context
    # the query was built in suggests (which solver attempts ran before, and how long they took), so the text
    # may differ in its lets alone
    differ = [name for name in written if not same_query(read_script(written[name], name), read_script(stored[name], name))]
    assert not differ, f"{differ}: regenerate with proactive prove --scope unbounded --output-dir proofs"

    def entries(directory: Path) -> list[dict]:  # the digests are of the text, which may differ in its lets alone
        return [{k: v for k, v in q.items() if k != "sha256"}
                for q in json.loads((directory / "manifest.json").read_text())["queries"]]

    assert entries(tmp_path / "unbounded") == entries(STORED)
    assert all(q["sha256"] == hashlib.sha256((STORED / q["query"]).read_bytes()).hexdigest()
               for q in json.loads((STORED / "manifest.json").read_text())["queries"])


def test_the_json_scope_of_each_record(tmp_path, capsys):
    assert main(["prove", "--theorem", "k-zero-is-opp0", "--bound", "2", "--json", "--output-dir", str(tmp_path)]) == 0
    scopes = [t["scope"] for t in json.loads(capsys.readouterr().out)["theorems"]]
    assert scopes == [{"kind": "unbounded"}, {"kind": "bounded", "states": 2, "lookahead": 0}]


unit_fractions = st.fractions(min_value=0, max_value=1, max_denominator=12)


@settings(max_examples=examples(200), deadline=None)
@given(mode=st.sampled_from(["clamp", "set", "additive", "multiplicative"]), d=unit_fractions, e=unit_fractions)
def test_the_proofs_des_changes_are_the_codes(mode, d, e):
    from proactive_logic.model.des_change import DesChange
    from proactive_logic.verify.unbounded_catalogue import DES_CHANGES

    change = DesChange(mode, e)
    decrease, increase = DES_CHANGES[mode]
    value = lambda term: z3.simplify(term).as_fraction()  # noqa: E731
    q = lambda x: z3.RealVal(str(x))  # noqa: E731
    assert (value(decrease(q(d), q(e))), value(increase(q(d), q(e)))) == (change.decrease(d), change.increase(d))


def test_prove_writes_over_its_own_earlier_artefacts(tmp_path, capsys):
    for _ in range(2):  # the second run reads the first's manifest and replaces it
        assert main(["prove", "--scope", "unbounded", "--theorem", "k-zero-is-opp0", "--output-dir", str(tmp_path)]) == 0
    manifest = json.loads((tmp_path / "unbounded" / "manifest.json").read_text())
    assert [q["theorem"] for q in manifest["queries"]] == ["k-zero-is-opp0"]
