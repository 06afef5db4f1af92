"""Questions at a few states of a large explicit file read their cone through the file's index
(io/explicit_index.py, io/cone.py; issue 34): the same answers as the whole file, and a stale,
torn or tampered index is never believed."""

from __future__ import annotations

import json
import os

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from proactive_logic.cli import main
from proactive_logic.io import compact_json, explicit_index, explicit_json
from proactive_logic.io.explicit_json import dumps_explicit_system
from proactive_logic.scenario.loading import load_cone
from strategies import explicit_systems


@pytest.fixture
def small_thresholds(monkeypatch, tmp_path):
    """Every file is large: read by the compact reader, indexed, asked through its cone."""
    monkeypatch.setattr(explicit_json, "FAST_BYTES", 0)
    monkeypatch.setattr(compact_json, "INDEX_BYTES", 0)
    monkeypatch.setattr(explicit_index, "INDEX_BYTES", 0)
    monkeypatch.setenv("PROACTIVE_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path


def _opps(capsys, *argv) -> tuple[int, str]:
    code = main(["opps", *argv, "--json"])
    out = capsys.readouterr().out
    return code, out


def _indexes(tmp_path) -> list:
    return sorted((tmp_path / "cache" / "explicit-index").glob("*.idx"))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(system=explicit_systems(max_states=7, max_actions=3, max_horizon=3), K=st.integers(0, 3), data=st.data())
def test_the_cone_gives_the_whole_files_answer_at_every_state(small_thresholds, capsys, system, K, data):
    tmp = small_thresholds
    path = tmp / f"system-{abs(hash(dumps_explicit_system(system)))}.json"
    path.write_text(dumps_explicit_system(system))
    state = data.draw(st.sampled_from(sorted(system.states)))
    # the whole file, read once (and indexed): the reference answer
    whole = main(["opps", str(path), "--all-states", "--json", "-K", str(K)])
    everything = {s["state"]: s for s in json.loads(capsys.readouterr().out)["states"]}
    assert whole == 0
    first = _opps(capsys, str(path), "--state", state, "-K", str(K))   # reads it whole, writes the index
    assert _indexes(tmp)
    assert load_cone(path, state, K) is not None                        # the index is there and read
    second = _opps(capsys, str(path), "--state", state, "-K", str(K))  # through the index
    assert first == second and json.loads(second[1]) == everything[state]


def test_a_file_changed_after_its_index_is_read_as_it_is_now(small_thresholds, capsys):
    path = small_thresholds / "two.json"
    path.write_text(dumps_explicit_system(_two_states("1/2")))
    assert json.loads(_opps(capsys, str(path), "--state", "a")[1])["eq"] == "0.5"
    assert json.loads(_opps(capsys, str(path), "--state", "a")[1])["eq"] == "0.5"
    path.write_text(dumps_explicit_system(_two_states("1/4")))
    assert json.loads(_opps(capsys, str(path), "--state", "a")[1])["eq"] == "0.25"


@pytest.mark.parametrize("damage", ["rows", "truncated", "header", "garbage"])
def test_a_damaged_index_is_ignored(small_thresholds, capsys, damage):
    path = small_thresholds / "two.json"
    path.write_text(dumps_explicit_system(_two_states("1/2")))
    expected = _opps(capsys, str(path), "--state", "a")
    [index] = _indexes(small_thresholds)
    raw = bytearray(index.read_bytes())
    if damage == "rows":           # every entry points at another state's: the keys do not match
        head = raw.index(b"\n") + 1
        head += -head % 8
        n = json.loads(raw[:raw.index(b"\n")])["states"]
        rows = head + 16 * n
        width = (len(raw) - rows) // n
        raw[rows:rows + width], raw[rows + width:rows + 2 * width] = raw[rows + width:rows + 2 * width], raw[rows:rows + width]
    elif damage == "truncated":
        del raw[-5:]
    elif damage == "header":
        at = raw.index(b"explicit-index@1")
        raw[at:at + 16] = b"explicit-index@9"
    else:
        raw[:] = os.urandom(len(raw))
    index.write_bytes(bytes(raw))
    assert load_cone(path, "a", None) is None and _opps(capsys, str(path), "--state", "a") == expected


def test_export_writes_the_index_of_a_large_file(small_thresholds, capsys):
    out = small_thresholds / "hiking.json"
    assert main(["export", "hiking", "-o", str(out)]) == 0
    capsys.readouterr()
    [index] = _indexes(small_thresholds)
    assert index.stem == explicit_index.file_digest(out)
    code, through = _opps(capsys, str(out), "--state", "s1.0")
    assert code == 0 and json.loads(through)["state"] == "s1.0"


def _two_states(des: str):
    from fractions import Fraction
    from proactive_logic.model.system import ExplicitState, ExplicitSystem
    return ExplicitSystem({"a": ExplicitState("a", frozenset({"p"}), Fraction(1)),
                           "b": ExplicitState("b", frozenset(), Fraction(des))},
                          {"a": frozenset({"b"})}, {"fix": {"b": frozenset({"a"})}}, lookahead=1)
