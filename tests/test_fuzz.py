"""The fuzz suite: valid inputs from the examples, mutated by hypothesis
(truncation, deletion, insertion of awkward bytes, duplicated slices, huge
and tiny numbers), run through ``main()``.  Every case must end with a
documented exit code other than 70, exactly one stderr line when the input
is refused (exit 2), no traceback, and no change to any file.

Every input kind is mutated: explicit-system JSON, scenario.toml, the
scenario's PDDL domain and problem, goals and observations files,
properties.toml, trace files, formulas, the command line's numbers (every
numeric option and grid specs, each against its bound), a stored proof
directory for ``prove --recheck`` (its queries and manifest), and standard
output that fails (full, a closed pipe, a reader that goes away).

``PROACTIVE_FUZZ_EXAMPLES`` sets the scale: each kind runs that many
examples times its weight (:data:`WEIGHTS`: fewer of the kinds whose cases
are slow, such as PDDL, which unified-planning parses in about 0.25 s).  The
default (the CI profile) is 250, 2,225 cases; the long profile is
``PROACTIVE_FUZZ_EXAMPLES=2500`` (22,250 cases).
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from proactive_logic.cli import main
from proactive_logic.errors import ExitCode

ROOT = Path(__file__).resolve().parent.parent
HIKING = ROOT / "examples" / "hiking"
BREAKFAST = ROOT / "examples" / "breakfast"
EXAMPLES = int(os.environ.get("PROACTIVE_FUZZ_EXAMPLES",
                              250 if os.environ.get("PROACTIVE_TEST_PROFILE") == "long" else 60))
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


WEIGHTS = {"explicit": 1.2, "scenario": 1.2, "goals": 1.2, "formulas": 1.2, "observations": 1.1, "traces": 1.1,
           "properties": 0.4, "numbers": 0.6, "pddl": 0.1, "recheck": 0.3, "stdout": 0.2, "grids": 0.3}


def fuzz(kind: str):
    return settings(max_examples=max(1, round(EXAMPLES * WEIGHTS[kind])), deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow,
                                           HealthCheck.data_too_large])


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    root = tmp_path_factory.mktemp("fuzz")
    shutil.copytree(HIKING, root / "hiking")
    assert main(["export", str(HIKING), "--slice", "-o", str(root / "hiking.json")]) == 0
    (root / "goals.txt").write_text("(gathered hat)\n(and (gathered dog) (outside user))\n(not (breakfast user))\n")
    trace = root / "trace.json"
    assert main(["check", str(HIKING), "--policy", "eqm", "--property", "G !outside(user)", "--trace-out", str(trace)]) == 1
    return root


@fuzz("explicit")
@given(data=st.data())
def test_mutated_explicit_systems(capsys, workspace, data):
    original = (workspace / "hiking.json").read_bytes()
    case = workspace / "case.json"
    case.write_bytes(data.draw(mutated(original)))
    one_case(capsys, workspace / "hiking", ["opps", case, "--state", "s2.0", "--json"])


@fuzz("scenario")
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


@fuzz("goals")
@given(data=st.data())
def test_mutated_goal_files(capsys, workspace, data):
    original = (workspace / "goals.txt").read_bytes()
    case = workspace / "case-goals.txt"
    case.write_bytes(data.draw(mutated(original)))
    one_case(capsys, workspace / "hiking", ["recognize", "--domain", HIKING / "domain.pddl",
                                            "--problem", HIKING / "problem.pddl", "--goals", case])


@fuzz("formulas")
@given(data=st.data())
def test_mutated_formulas(capsys, workspace, data):
    formula = data.draw(mutated(b"G (outside(user) & current_weather(hail) -> warned(user)) & F des >= 0.5"))
    text = formula.decode("utf-8", errors="replace").replace("\x00", "")
    one_case(capsys, workspace / "hiking", ["check", workspace / "hiking.json", "--policy", "none", "--state", "s0",
                                            "--property", text])


@fuzz("pddl")
@given(data=st.data(), name=st.sampled_from(["domain.pddl", "problem.pddl"]))
def test_mutated_pddl(capsys, workspace, data, name):
    case = workspace / "case-pddl"
    if not case.exists():
        shutil.copytree(HIKING, case)
    for kept in ("domain.pddl", "problem.pddl"):
        shutil.copy(HIKING / kept, case / kept)
    (case / name).write_bytes(data.draw(mutated((HIKING / name).read_bytes())))
    cache = os.environ.get("PROACTIVE_CACHE_DIR")
    os.environ["PROACTIVE_CACHE_DIR"] = "off"  # every case is read, none is kept
    try:
        one_case(capsys, workspace / "hiking", ["opps", case, "--state", "s0"])
    finally:
        os.environ["PROACTIVE_CACHE_DIR"] = cache if cache is not None else "off"


@fuzz("observations")
@given(data=st.data())
def test_mutated_observations(capsys, workspace, data):
    case = workspace / "case-observations.txt"
    case.write_bytes(data.draw(mutated((BREAKFAST / "observations.txt").read_bytes())))
    method = data.draw(st.sampled_from(["shortest-plan", "cost-difference"]))
    one_case(capsys, workspace / "hiking", ["recognize", "--domain", BREAKFAST / "domain.pddl", "--problem",
                                            BREAKFAST / "problem.pddl", "--goals", BREAKFAST / "goals.txt",
                                            "--observations", case, "--method", method])


@fuzz("properties")
@given(data=st.data())
def test_mutated_properties_files(capsys, workspace, data):
    case = workspace / "case-properties.toml"
    case.write_bytes(data.draw(mutated((HIKING / "properties.toml").read_bytes())))
    policy = data.draw(st.sampled_from(["none", "eqm"]))
    one_case(capsys, workspace / "hiking", ["check", workspace / "hiking", "--all", "--properties", case,
                                            "--policy", policy])


@fuzz("traces")
@given(data=st.data())
def test_mutated_traces(capsys, workspace, data):
    case = workspace / "case-trace.json"
    case.write_bytes(data.draw(mutated((workspace / "trace.json").read_bytes())))
    one_case(capsys, workspace / "hiking", ["graph", workspace / "hiking", "--trace", case,
                                            "-o", workspace / "case-trace.dot"])


NUMBERS = st.one_of(st.integers(-10**30, 10**30).map(str), st.floats(allow_nan=True, allow_infinity=True).map(repr),
                    st.sampled_from(["", " ", "0", "-0", "1e999", "nan", "inf", "-inf", "0x10", "1_000", "\u0661",
                                     "١", "2.", ".5", "1/2", "10001", "100001", "2147483648", "9" * 400]))
OPTIONS = {"opps": ["-K", "--solver-timeout"], "check": ["-K", "-H", "--solver-timeout", "--planner-timeout"],
           "recognize": ["--beta", "--planner-timeout"], "prove": ["--bound", "-K", "--solver-timeout"],
           "sweep": ["--workers"], "export": ["--max-states", "-K"], "synthesize": ["--max-checks", "-K", "-H"]}
"""Every numeric option; the commands around them end right after the number is read (an
output that is not a file, a formula that does not parse, --workers beside --scheduler)."""


@fuzz("numbers")
@given(data=st.data())
def test_command_line_numbers(capsys, workspace, data):
    command = data.draw(st.sampled_from(sorted(OPTIONS)))
    option = data.draw(st.sampled_from(OPTIONS[command]))
    value = data.draw(NUMBERS)
    argv = {"opps": ["opps", workspace / "hiking.json", "--state", "s2.0"],
            "check": ["check", workspace / "hiking", "--policy", "none", "--property", "G des >= 0"],
            "recognize": ["recognize", "--domain", BREAKFAST / "domain.pddl", "--problem", BREAKFAST / "problem.pddl",
                          "--goals", BREAKFAST / "goals.txt", "--observations", BREAKFAST / "observations.txt",
                          "--method", "cost-difference"],
            "prove": ["prove", "--list"],
            "sweep": ["sweep", workspace / "hiking", "--grid", "K=1..2", "--scheduler", "tcp://127.0.0.1:1"],
            "export": ["export", workspace / "hiking", "--slice", "-o", "/dev/null"],
            "synthesize": ["synthesize", workspace / "hiking", "--policy", "eqm", "--vary", "e", "--property", "G ("],
            }[command]
    one_case(capsys, workspace / "hiking", [*argv, option, value])


GRIDS = st.one_of(st.text(max_size=30), NUMBERS.map(lambda n: f"K=0..{n}"), NUMBERS.map(lambda n: f"e=0..1:{n}"),
                  NUMBERS.map(lambda n: f"e=0..1/{n}"),      # the old form: refused with its new spelling
                  st.tuples(NUMBERS, NUMBERS).map(lambda t: f"dirty_dishes={t[0]}..{t[1]}:3"),
                  st.lists(NUMBERS, max_size=4).map(lambda xs: "e=" + ",".join(xs)))


@fuzz("grids")
@given(text=GRIDS)
def test_grid_specs(capsys, workspace, text):
    # the sweep ends right after the grid is read (a run with --property is refused): only the reading is tried
    one_case(capsys, workspace / "hiking", ["sweep", workspace / "hiking", "--grid", text, "--property", "G true",
                                            "--run", "nosuch"])


STDOUT_COMMANDS = [["opps", "hiking", "--state", "s2.0", "--json"], ["export", "medication", "-o", "-"],
                   ["scenarios"], ["prove", "--list"], ["export-facts", "medication", "-o", "-"], ["--version"],
                   ["run", "medication", "--mode", "eqm"]]


@fuzz("stdout")
@given(argv=st.sampled_from(STDOUT_COMMANDS), failure=st.sampled_from(["full", "closed pipe", "reader stops"]),
       after=st.integers(0, 5000))
def test_standard_output_that_fails(capsys, workspace, argv, failure, after):
    """The command's answer to a standard output that fails (the checked writer the command
    installs, over a real descriptor: /dev/full, a pipe whose reader is gone or goes away after
    ``after`` bytes): exit 0 having written it all, or exit 2 with the one line; nothing else."""
    import io
    import threading

    from proactive_logic.cli import output

    reader = None
    if failure == "full":
        fd = os.open("/dev/full", os.O_WRONLY)
    else:
        r, fd = os.pipe()
        if failure == "closed pipe":
            os.close(r)
        else:
            def read_then_close() -> None:
                os.read(r, after) if after else None
                os.close(r)
            reader = threading.Thread(target=read_then_close)
            reader.start()
    stream = io.TextIOWrapper(io.BufferedWriter(output._Descriptor(fd, False)), encoding="utf-8")
    saved = sys.stdout
    sys.stdout = stream
    try:
        code = main([str(a) for a in argv])
        try:
            stream.flush()
        except output.OutputFailed:
            raise AssertionError("main() returned with a failed answer still buffered") from None
    finally:
        sys.stdout = saved
        if reader is not None:
            reader.join()
        os.close(fd)
    err = capsys.readouterr().err
    assert code in (0, 2), err
    assert "Traceback" not in err and "internal error" not in err, err
    if code == 2:
        assert err.count("\n") == 1 and err.startswith("proactive: standard output: cannot write:"), err


STORED_PROOFS = ROOT / "proofs" / "unbounded"


@fuzz("recheck")
@given(data=st.data())
def test_mutated_recheck_artefacts(tmp_path_factory, data):
    """A stored query or the manifest mutated (a query's digest updated as a careful attacker
    would): recheck's checks refuse it in one line, or what they accept is exactly the
    catalogue's own query.  Only the checks run (no solver: what they accept is the
    catalogue's, which the rest of the suite rechecks)."""
    import hashlib
    import json

    from proactive_logic.errors import InputError
    from proactive_logic.verify.recheck import catalogue_queries, verified
    from proactive_logic.verify.smtlib import read_script, same_query

    directory = tmp_path_factory.mktemp("recheck") / "unbounded"
    shutil.copytree(STORED_PROOFS, directory)
    own = {f"{q.name}.smt2": q for _, q in catalogue_queries()}
    name = data.draw(st.sampled_from(["manifest.json", "k-zero-is-opp0.smt2", "desirable-state-in-equilibrium.smt2"]))
    text = data.draw(mutated((directory / name).read_bytes()))
    (directory / name).write_bytes(text)
    if name != "manifest.json":
        manifest = json.loads((directory / "manifest.json").read_text())
        for entry in manifest["queries"]:
            if entry["query"] == name:
                entry["sha256"] = hashlib.sha256(text).hexdigest()
        (directory / "manifest.json").write_text(json.dumps(manifest))
    try:
        checked = verified(directory)
    except InputError as error:
        assert "\n" not in str(error)
        return
    for entry, query, stored in checked:
        assert same_query(read_script(stored, "stored"), read_script(own[entry["query"]].text, "own"))
