"""Issue 13's fast paths against the definitions they replace:

* the compact reader of explicit-system JSON against the reader of small
  files (the same systems, the same one-line errors on mutated files);
* the vector engine on scenario views against the reference engine on the
  states themselves, at every state of the closed loop;
* the generated scenarios of benchmarks/ (their sizes are the issue's).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st
from budget import examples

from proactive_logic.engines.reference import ReferenceEngine
from proactive_logic.engines.vector import VectorEngine
from proactive_logic.errors import InputError
from proactive_logic.io.explicit_json import dumps_explicit_system, explicit_system_to_dict, parse_explicit_system
from proactive_logic.loop.closed_loop import ClosedLoop, Policy
from proactive_logic.loop.graph import explore
from proactive_logic.model.compact import CompactStates
from proactive_logic.model.conventions import DEFAULT, INF_EMPTY_ONE, STUTTERING
from proactive_logic.scenario.loading import load
from strategies import explicit_systems

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
from generate_scenario import free_run_states, generate  # noqa: E402


def both(text: str | bytes):
    """What each reader makes of ``text``: the system, or the error line."""
    out = []
    for fast in (False, True):
        try:
            out.append(parse_explicit_system(text, "f.json", fast=fast))
        except InputError as error:
            out.append(str(error))
    return out


# -- the compact reader ---------------------------------------------------------------------

@settings(max_examples=examples(150))
@given(explicit_systems(max_states=7, max_actions=3), st.sampled_from([None, 1, 2]), st.booleans())
def test_the_compact_reader_reads_every_system_as_the_small_reader_does(system, indent, spaced):
    data = explicit_system_to_dict(system)
    text = json.dumps(data, indent=indent, separators=(", ", " : ") if spaced else None)
    small, compact = both(text)
    assert isinstance(compact.states, CompactStates)
    assert small == compact == system
    assert dumps_explicit_system(compact) == dumps_explicit_system(system)
    for s in system.states:
        assert ReferenceEngine(compact).evaluate(s, system.lookahead) == ReferenceEngine(system).evaluate(s, system.lookahead)


VALID = json.dumps({
    "format": "proactive-logic/explicit-system@1",
    "states": {"s0": {"atoms": ["p(a,1)"], "des": "1"}, "s:1": {"atoms": [], "des": 0.25}, "s2": {"des": "1/3"}},
    "free_run": {"s0": ["s:1", "s2"], "s2": []},
    "actions": {"go": {"s0": ["s2"], "s:1": ["s0", "s0"]}, "stay(x)": {}},
    "lookahead": 2,
})

MUTATIONS = [
    ('"des": "1/3"', '"des": "4/3"'), ('"des": "1/3"', '"des": true'), ('"des": "1/3"', '"des": 1e999'),
    ('"des": "1/3"', '"des": "1/3", "des": "1"'), ('"s2": {"des"', '"s2": {"atom": 1, "des"'),
    ('"s2": {"des": "1/3"}', '"s2": {}'), ('["p(a,1)"]', '["p(a, 1)"]'), ('["p(a,1)"]', '["?x"]'),
    ('["p(a,1)"]', '[1]'), ('["p(a,1)"]', '"p"'), ('"free_run": {"s0": ["s:1", "s2"]', '"free_run": {"s0": ["s9"]'),
    ('"free_run": {"s0"', '"free_run": {"s9": [], "s0"'), ('"s2": []', '"s2": [], "s2": ["s0"]'),
    ('{"s0": ["s2"]', '{"s0": []'), ('{"s0": ["s2"]', '{"s0": ["zz"]'), ('"go"', '"bad name"'),
    ('"stay(x)": {}', '"stay(x)": []'), ('"stay(x)": {}', '"go": {}'), ('"lookahead": 2', '"lookahead": -1'),
    ('"lookahead": 2', '"lookahead": 2, "horizon": 2'), ('"lookahead": 2', '"lookahead": 2, "extra": 0'),
    ('"format": "proactive-logic/explicit-system@1"', '"format": "x"'), ('"lookahead": 2', '"lookahead": 2.5'),
    ('"format": "proactive-logic/explicit-system@1", ', '"format": "proactive-logic/explicit-system@1", "format": 1, '),
    ('"states": {', '"states": {"s0": {"des": "1"}, '), ('"s0": ["s:1", "s2"]', '"s0": "s2"'),
    ('"lookahead": 2', '"lookahead": NaN'), ('"s2": []', '"s2": [null]'), ('"actions": {', '"actions": ['),
    ('"lookahead": 2', '"lookahead": 22, "lookahead": 2'), ('"lookahead": 2', '"lookahead": 2, "lookahead": 22'),
    ('"go": {"s0": ["s2"]', '"go": 55, "go": {"s0": ["s2"]'), ('"lookahead": 2', '"lookahead": ' + "[" * 5000 + "]" * 5000),
    ('"des": "1/3"', '"des": ' + "[" * 200000 + "]" * 200000),
]


@pytest.mark.parametrize("old, new", MUTATIONS)
def test_the_two_readers_give_the_same_line_on_a_mutated_file(old, new):
    assert old in VALID
    small, compact = both(VALID.replace(old, new, 1))
    assert small == compact
    assert isinstance(small, str), "every mutation here is an error"


@settings(max_examples=examples(300))
@given(st.data())
def test_the_two_readers_agree_on_randomly_mutated_bytes(data):
    text = VALID.encode()
    for _ in range(data.draw(st.integers(1, 3))):
        i = data.draw(st.integers(0, len(text)))
        what = data.draw(st.sampled_from(["delete", "insert", "copy"]))
        if what == "delete":
            text = text[:i] + text[i + 1:]
        elif what == "insert":
            text = text[:i] + data.draw(st.sampled_from([b'"', b":", b",", b"{", b"}", b"[", b"]", b" ", b"\\", b"1", b"\xff"])) + text[i:]
        else:
            j = data.draw(st.integers(0, len(text)))
            text = text[:i] + text[min(i, j):max(i, j)] + text[i:]
    small, compact = both(text)
    assert small == compact


# -- the vector engine on scenario views ----------------------------------------------------------

SCENARIOS = ["hiking", "hiking-dirty-dishes", "hiking-sun-clouds", "medication"]


def loop_states(loaded, start, engine):
    loop = ClosedLoop(loaded.system, Policy("eqm", loaded.lookahead), engine, ignorable=loaded.scenario.ignorable)
    return loop, [s for layer in explore(loop, start, None).positions for s in layer]


@pytest.mark.parametrize("name", SCENARIOS)
@pytest.mark.parametrize("conventions", [DEFAULT, INF_EMPTY_ONE, STUTTERING], ids=lambda c: c.name)
def test_the_vector_engine_on_views_equals_the_reference_at_every_loop_state(name, conventions):
    loaded = load(ROOT / "examples" / name)
    assert loaded.system.eqm_view is not None
    start = loaded.state(loaded.scenario.initial)
    _, states = loop_states(loaded, start, ReferenceEngine(loaded.system, conventions))
    vector, reference = VectorEngine(loaded.system, conventions), ReferenceEngine(loaded.system, conventions)
    for s in states + [loaded.state(n) for n in loaded.scenario.states]:
        for K in (0, 1, 2, 3):
            assert list(vector.pool(s, K)) == list(reference.pool(s, K))
            a, b = vector.evaluate(s, K), reference.evaluate(s, K)
            assert (a.eq, a.chosen, a.opportunities, a.argmax) == (b.eq, b.chosen, b.opportunities, b.argmax)


@pytest.mark.parametrize("objects", [3, 5])
def test_generated_scenarios_loop_the_same_with_either_engine(tmp_path, objects):
    directory = generate(tmp_path / "g", objects)
    first, second = load(directory), load(directory)
    start = first.state("s0")
    loop_v, states_v = loop_states(first, start, VectorEngine(first.system))
    loop_r, states_r = loop_states(second, start, ReferenceEngine(second.system))
    assert states_v == states_r
    assert all(loop_v.turn(s) == loop_r.turn(s) for s in states_v)


def test_views_form_a_quotient_of_the_free_run_and_of_every_scheme(tmp_path):
    loaded = load(generate(tmp_path / "g", 4))
    system, view = loaded.system, loaded.system.eqm_view
    _, states = loop_states(loaded, loaded.state("s0"), None)
    for s in states:
        v = view(s)
        assert {view(y) for y in system.successors(s)} == {view(y) for y in system.successors(v)}
        assert system.des(s) == system.des(v)
        for a in system.actions:
            r, rv = system.results(a, s), system.results(a, v)
            assert (r is None) == (rv is None)
            assert r is None or {view(x) for x in r} == {view(x) for x in rv}


def test_the_closed_loop_decides_with_the_vector_engine_and_replays_with_the_reference():
    loaded = load(ROOT / "examples" / "hiking")
    loop = ClosedLoop(loaded.system, Policy("eqm", 2))
    assert isinstance(loop.engine, VectorEngine) and isinstance(loop.fresh().engine, ReferenceEngine)


def test_the_array_path_is_exact_beyond_int64_denominators():
    from proactive_logic.engines.arrays import ArrayEngine
    from test_engines import system

    big = system({"s0": "1/4294967311", "s1": "1/4294967357"}, {"s0": ["s1"]}, {"go": {"s0": ["s1"]}}, horizon=2)
    assert big.des_denominator() >= 2**62
    for s in ("s0", "s1"):
        assert ArrayEngine(big).evaluate(s, 2) == ReferenceEngine(big).evaluate(s, 2)
        assert list(ArrayEngine(big).pool(s, 2)) == list(ReferenceEngine(big).pool(s, 2))


def test_a_named_state_table_turns_views_off(tmp_path):
    from test_scenario import toy

    loaded = toy(tmp_path, table='[desirability.table]\ninit = "0.5"\n')
    assert loaded.system.eqm_view is None
    s = loaded.state("init")
    assert VectorEngine(loaded.system).evaluate(s, 2) == ReferenceEngine(loaded.system).evaluate(s, 2)


@pytest.mark.parametrize("objects, states", [(5, 101), (10, 596)])
def test_the_generator_gives_the_issues_sizes(tmp_path, objects, states):
    assert free_run_states(generate(tmp_path / "g", objects)) == states


# -- the parsed-PDDL cache -----------------------------------------------------------------------------

def cold_load(directory):
    """A load as a new process makes it (the in-process cache of parsed PDDL cleared)."""
    from proactive_logic.scenario import pddl

    pddl._LOADED.clear()
    return load(directory)


def test_the_pddl_cache_serves_a_second_load_and_follows_every_change(tmp_path, monkeypatch):
    from proactive_logic.scenario import pddl_data

    monkeypatch.setenv("PROACTIVE_CACHE_DIR", str(tmp_path / "cache"))
    directory = generate(tmp_path / "g", 3)
    first = cold_load(directory)
    entries = list((tmp_path / "cache").glob("pddl-*.json"))
    assert len(entries) == 1
    calls = []
    monkeypatch.setattr(pddl_data, "from_problem", lambda *a: calls.append(a) or None)   # a rebuild would fail
    second = cold_load(directory)
    assert not calls and second.scenario.pddl.data == first.scenario.pddl.data
    s = second.state("s0")
    assert VectorEngine(second.system).evaluate(s, 2) == ReferenceEngine(first.system).evaluate(s, 2)
    monkeypatch.undo()
    monkeypatch.setenv("PROACTIVE_CACHE_DIR", str(tmp_path / "cache"))
    # any change to a file is a new entry; the old one is left alone
    problem = directory / "problem.pddl"
    problem.write_text(problem.read_text().replace("o3", "o3 o4"))
    third = cold_load(directory)
    assert "o4" in third.scenario.pddl.objects and len(list((tmp_path / "cache").glob("pddl-*.json"))) == 2


def _broken_precondition(text: bytes) -> bytes:
    entry = json.loads(text)
    entry["actions"][0]["preconditions"] = [["atom", "outside"]]       # an atom without its arguments
    return json.dumps(entry).encode()


def _string_cost(text: bytes) -> bytes:
    entry = json.loads(text)
    entry["action_costs"] = {"gather": "1"}
    return json.dumps(entry).encode()


@pytest.mark.parametrize("corruption", [b"", b"{", b"[]", b'{"format": "proactive-logic/pddl-data@1"}', b"\xff\xfe",
                                        b'{"format": "proactive-logic/pddl-data@1", "actions": 3}',
                                        _broken_precondition, _string_cost])
def test_a_corrupt_cache_entry_is_ignored_and_rebuilt(tmp_path, monkeypatch, corruption):
    monkeypatch.setenv("PROACTIVE_CACHE_DIR", str(tmp_path / "cache"))
    directory = generate(tmp_path / "g", 3)
    expected = cold_load(directory).scenario.pddl.data
    (entry,) = (tmp_path / "cache").glob("pddl-*.json")
    entry.write_bytes(corruption(entry.read_bytes()) if callable(corruption) else corruption)
    assert cold_load(directory).scenario.pddl.data == expected
    assert json.loads(entry.read_text())["format"] == "proactive-logic/pddl-data@1"


def test_the_cache_can_be_off_or_unwritable(tmp_path, monkeypatch):
    directory = generate(tmp_path / "g", 3)
    monkeypatch.setenv("PROACTIVE_CACHE_DIR", "off")
    expected = cold_load(directory).scenario.pddl.data
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    monkeypatch.setenv("PROACTIVE_CACHE_DIR", str(blocker / "cache"))
    assert cold_load(directory).scenario.pddl.data == expected


def test_bad_pddl_is_reported_and_not_cached(tmp_path, monkeypatch):
    monkeypatch.setenv("PROACTIVE_CACHE_DIR", str(tmp_path / "cache"))
    directory = generate(tmp_path / "g", 3)
    (directory / "domain.pddl").write_text((directory / "domain.pddl").read_text().replace("(:action warn", "(:action"))
    with pytest.raises(InputError, match="domain.pddl"):
        cold_load(directory)
    assert not list((tmp_path / "cache").glob("pddl-*.json"))


# -- the loop's progress, the engines on the command line, the factored facts on views ---------------------

def test_exploration_reports_how_many_states_are_decided(monkeypatch):
    from proactive_logic.loop import closed_loop

    monkeypatch.setattr(closed_loop, "REPORT_EVERY", 1)
    loaded = load(ROOT / "examples" / "hiking")
    loop = ClosedLoop(loaded.system, Policy("eqm", 2), ignorable=loaded.scenario.ignorable)
    told = []
    loop.on_decide = told.append
    graph = explore(loop, loaded.state("s0"), None)
    decided = sum(len(layer) for layer in graph.positions)
    assert told == list(range(1, len(told) + 1)) and len(told) >= decided


def test_crosscheck_takes_the_vector_engine_and_its_array_path(tmp_path, capsys):
    from proactive_logic.cli.dispatch import main
    from proactive_logic.engines import arrays
    from proactive_logic.engines.protocol import make_engine

    assert main(["crosscheck", str(ROOT / "examples" / "hiking"), "--engines", "reference,vector", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["engines"] == ["reference", "vector"] and out["mismatches"] == []
    system = generate_layered(tmp_path / "l.json")
    assert isinstance(make_engine("vector", system), VectorEngine)
    arrays_min = arrays.ARRAY_STATES
    try:
        arrays.ARRAY_STATES = 1
        assert isinstance(make_engine("vector", system), arrays.ArrayEngine)
    finally:
        arrays.ARRAY_STATES = arrays_min
    assert main(["crosscheck", str(tmp_path / "l.json"), "--engines", "reference,vector", "--json"]) == 0


def generate_layered(path: Path):
    from explicit_scaling import write_layered

    write_layered(path, 300, actions=4, layers=6, lookahead=3)
    return parse_explicit_system(path.read_bytes(), str(path), fast=True)


@pytest.mark.parametrize("objects", [2, 4])
def test_the_factored_encoding_on_views_equals_the_reference(tmp_path, objects):
    from proactive_logic.engines.asp import AspEngine, factored_facts

    loaded = load(generate(tmp_path / "g", objects))
    s = loaded.state("s0")
    assert "gathered(" not in factored_facts(loaded.system, s)      # nothing reads them: not in the quotient
    factored, reference = AspEngine(loaded.system, encoding_name="factored"), ReferenceEngine(loaded.system)
    for state in [s, *loaded.system.successors(s)][:4]:
        assert sorted(factored.pool(state, 2), key=lambda o: (o.k, o.kind, o.action)) == \
            sorted(reference.pool(state, 2), key=lambda o: (o.k, o.kind, o.action))


def test_a_file_changed_while_it_was_read_is_not_cached(tmp_path, monkeypatch):
    from proactive_logic.scenario import pddl_data

    monkeypatch.setenv("PROACTIVE_CACHE_DIR", str(tmp_path / "cache"))
    built = object()
    assert pddl_data.cached(b"domain", b"problem", lambda: built, lambda: (b"domain, edited", b"problem")) is built
    assert not (tmp_path / "cache").exists() or not list((tmp_path / "cache").iterdir())


def test_the_light_environment_reads_pddl_as_unified_plannings_own(tmp_path):
    """What a scenario takes from PDDL read in the light environment (or, where that
    reader fails -- action costs: unified-planning's metric wants its global environment --
    in the full one) is what unified-planning's own environment gives, on every example
    and on generated IPC-style domains (type hierarchies, constants, costs)."""
    from unified_planning.io import PDDLReader

    import ipc_instances
    from proactive_logic.scenario.pddl import PddlModel, _type_name
    from proactive_logic.scenario.pddl_data import action_costs, from_problem

    pairs = [(d / "domain.pddl", d / "problem.pddl") for d in sorted((ROOT / "examples").iterdir())
             if (d / "domain.pddl").exists()]
    pairs += [(i.domain, i.problem) for i in ipc_instances.generate(tmp_path, small_only=True)]
    assert len(pairs) >= 7
    for domain, problem in pairs:
        full = PDDLReader().parse_problem(str(domain), str(problem))
        assert PddlModel(domain, problem).data == from_problem(full, _type_name, action_costs(full, str(domain))), domain
