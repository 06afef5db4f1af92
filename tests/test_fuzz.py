"""The fuzz suite: valid inputs from the examples, mutated by hypothesis
(truncation, deletion, insertion of awkward bytes, duplicated slices, huge
and tiny numbers), run through ``main()``.  Every case must end with a
documented exit code other than 70, exactly one stderr line when the input
is refused (exit 2), no traceback, and no change to any file.

``PROACTIVE_FUZZ_EXAMPLES`` sets the examples per input kind: the default
(the CI profile) is 500 for each of the four kinds, 2,000 cases; the long
profile is ``PROACTIVE_FUZZ_EXAMPLES=5000`` (20,000 cases).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from proactive_logic.cli import main
from proactive_logic.errors import ExitCode

ROOT = Path(__file__).resolve().parent.parent
HIKING = ROOT / "examples" / "hiking"
EXAMPLES = int(os.environ.get("PROACTIVE_FUZZ_EXAMPLES", 500))
DOCUMENTED = {int(c) for c in ExitCode} - {int(ExitCode.INTERNAL)}

AWKWARD = [b"\x00", b"\n", b"\r", b"\t", b"\x7f", b"\xff", b"\xc3\xa9", "\u2028".encode(), b'"', b"'", b"\\", b"{", b"}",
           b"[", b"]", b"(", b")", b",", b":", b"=", b"#", b"$", b"%", b"?", b"!", b"-", b" ", b"1e999", b"-1",
           b"99999999999999999999999", b"0.000000000000000001", b"1/0", b"NaN", b"Infinity", b"true", b"null",
           b'"s0"', b"[[", b"]]", b"{{", b"}}"]


@st.composite
def mutated(draw, original: bytes) -> bytes:
    text = original
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, len(text)))
        op = draw(st.sampled_from(["truncate", "delete", "insert", "duplicate", "swap"]))
        if op == "truncate":
            text = text[:i]
        elif op == "delete":
            text = text[:i] + text[i + draw(st.integers(1, 40)):]
        elif op == "insert":
            text = text[:i] + draw(st.sampled_from(AWKWARD)) + text[i:]
        elif op == "duplicate":
            j = draw(st.integers(0, len(text)))
            text = text[:i] + text[min(i, j):max(i, j)][:200] + text[i:]
        else:
            j = draw(st.integers(0, len(text)))
            a, b = sorted((i, j))
            text = text[:a] + text[b:b + 20] + text[a + 20:b] + text[a:a + 20] + text[b + 20:]
    return text


def snapshot(directory: Path) -> dict:
    return {p: p.read_bytes() for p in directory.rglob("*") if p.is_file()}


def one_case(capsys, directory: Path, argv: list) -> None:
    before = snapshot(directory)
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert code in DOCUMENTED, err
    assert "Traceback" not in err and "internal error" not in err, err
    if code == ExitCode.BAD_INPUT:
        assert err.count("\n") == 1 and err.startswith("proactive"), err
    assert snapshot(directory) == before


FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow,
                                       HealthCheck.data_too_large])


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    root = tmp_path_factory.mktemp("fuzz")
    shutil.copytree(HIKING, root / "hiking")
    assert main(["export", str(HIKING), "-o", str(root / "hiking.json")]) == 0
    (root / "goals.txt").write_text("(gathered hat)\n(and (gathered dog) (outside user))\n(not (breakfast user))\n")
    return root


@FUZZ
@given(data=st.data())
def test_mutated_explicit_systems(capsys, workspace, data):
    original = (workspace / "hiking.json").read_bytes()
    case = workspace / "case.json"
    case.write_bytes(data.draw(mutated(original)))
    one_case(capsys, workspace / "hiking", ["opps", case, "--state", "s2.0", "--json"])


@FUZZ
@given(data=st.data())
def test_mutated_scenario_files(capsys, workspace, data):
    original = (HIKING / "scenario.toml").read_bytes()
    case = workspace / "case"
    case.mkdir(exist_ok=True)
    for name in ("domain.pddl", "problem.pddl"):
        if not (case / name).exists():
            shutil.copy(HIKING / name, case / name)
    (case / "scenario.toml").write_bytes(data.draw(mutated(original)))
    one_case(capsys, workspace / "hiking", ["opps", case, "--state", "s0"])


@FUZZ
@given(data=st.data())
def test_mutated_goal_files(capsys, workspace, data):
    original = (workspace / "goals.txt").read_bytes()
    case = workspace / "case-goals.txt"
    case.write_bytes(data.draw(mutated(original)))
    one_case(capsys, workspace / "hiking", ["recognize", "--domain", HIKING / "domain.pddl",
                                            "--problem", HIKING / "problem.pddl", "--goals", case])


@FUZZ
@given(data=st.data())
def test_mutated_formulas(capsys, workspace, data):
    formula = data.draw(mutated(b"G (outside(user) & current_weather(hail) -> warned(user)) & F des >= 0.5"))
    text = formula.decode("utf-8", errors="replace").replace("\x00", "")
    one_case(capsys, workspace / "hiking", ["check", workspace / "hiking.json", "--policy", "none", "--state", "s0",
                                            "--property", text])
