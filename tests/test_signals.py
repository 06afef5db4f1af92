"""Signals end any command (issue 14, part 2; issue 27, item 13): inside a z3
check, a cvc5 check, a clingo grounding or search and a planner process,
Ctrl-C (exit 130) and SIGTERM (exit 143) end the command with one line, no
traceback, no temporary file and no process left behind.

Every verdict here is about correctness, not speed (:data:`conftest.SIGNAL_LIMIT`):
the work interrupted takes minutes on an idle machine, so a signal acted on ends
it long before the limit and one ignored does not.  How fast, idle and loaded,
is measured by ``benchmarks/signals.py``.

The in-process tests raise ``KeyboardInterrupt`` from a timer's signal handler,
as Python's own SIGINT handler does, while the solver works on a problem that
takes it far longer than the test waits (a pigeonhole formula)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
import uuid
from contextlib import contextmanager
from pathlib import Path

import pytest

from conftest import SIGNAL_LIMIT as PROMPT, handlers_installed, processes_marked

from proactive_logic.errors import SolverError

ROOT = Path(__file__).resolve().parent.parent
LONG_PROOF = ["prove", "--scope", "bounded", "--theorem", "equilibrium-monotone-in-K", "--bound", "4", "-K", "6"]
"""About 75 s of z3 and cvc5 checks on an idle machine, each of several seconds."""


def pigeonhole(n: int) -> str:
    """n + 1 pigeons in n holes, in SMT-LIB (unsatisfiable; hard for CDCL solvers)."""
    p = [[f"p{i}_{j}" for j in range(n)] for i in range(n + 1)]
    lines = ["(set-logic QF_UF)"] + [f"(declare-const {x} Bool)" for row in p for x in row]
    lines += [f"(assert (or {' '.join(row)}))" for row in p]
    lines += [f"(assert (not (and {p[i][j]} {p[k][j]})))" for j in range(n) for i in range(n + 1) for k in range(i + 1, n + 1)]
    return "\n".join(lines) + "\n"


@contextmanager
def interrupted_after(seconds: float):
    """A ``KeyboardInterrupt`` raised in this (main) thread ``seconds`` from now; yields
    a list that receives the moment it was raised."""
    raised: list[float] = []

    def interrupt(signum, frame):
        raised.append(time.perf_counter())
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGALRM, interrupt)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield raised
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def test_a_z3_check_is_interrupted_at_once():
    import z3

    from proactive_logic import interruptible

    solver = z3.Solver()
    solver.from_string(pigeonhole(13))  # minutes for z3
    with interrupted_after(0.5) as raised, pytest.raises(KeyboardInterrupt):
        interruptible.z3_check(solver)
    assert time.perf_counter() - raised[0] < PROMPT


def test_a_cvc5_check_is_interrupted_at_once_and_its_process_killed():
    from proactive_logic.verify import cvc5_process

    script = pigeonhole(11) + "(check-sat)\n"  # minutes for cvc5
    with interrupted_after(1.0) as raised, pytest.raises(KeyboardInterrupt):
        cvc5_process.answers(script, None)
    assert time.perf_counter() - raised[0] < PROMPT
    assert cvc5_process._process is None
    assert cvc5_process.answers("(set-logic QF_UF)\n(declare-const x Bool)\n(assert x)\n(check-sat)\n", None) == ["sat"]


def test_cvc5_process_failures_are_solver_errors_never_answers():
    from proactive_logic.verify import cvc5_process

    with pytest.raises(SolverError, match="cvc5"):
        cvc5_process.answers("(set-logic QF_UF)\n(assert (undeclared))\n(check-sat)\n", None)
    cvc5_process.answers("(check-sat)\n", None)
    process = cvc5_process._process
    assert process is not None
    os.kill(process.pid, signal.SIGKILL)  # a crash between two queries
    process.wait()
    assert cvc5_process.answers("(check-sat)\n", None) == ["sat"]  # a new process serves the next
    os.kill(cvc5_process._process.pid, signal.SIGSEGV)
    cvc5_process._process.wait()
    cvc5_process._process = _replaced_by_dead_process()
    with pytest.raises(SolverError, match="ended without an answer"):
        cvc5_process.answers("(check-sat)\n", None)


def _replaced_by_dead_process():
    """A process that takes the query and ends without answering (as cvc5 does when it crashes mid-check)."""
    return subprocess.Popen([sys.executable, "-c", "import sys; sys.stdin.readline(); sys.exit(134)"],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)


GROUND_FOREVER = """
import sys, time, signal
from proactive_logic import interruptible
from proactive_logic.cli import _end_if_left_behind
from proactive_logic.engines import clingo_run

interruptible.end_process_on_interrupt()       # as the proactive command does
ctl, _ = clingo_run.control([], "test")
ctl.add("base", [], "n(1..500). p(X,Y,Z) :- n(X), n(Y), n(Z), X + Y > Z * 2, X < Y.")
def interrupt(signum, frame):
    global raised
    raised = time.perf_counter()
    raise KeyboardInterrupt
signal.signal(signal.SIGALRM, interrupt)
signal.setitimer(signal.ITIMER_REAL, 0.5)
try:
    clingo_run.ground(ctl, [("base", [])])
except KeyboardInterrupt:
    print(time.perf_counter() - raised, interruptible.left_behind())
_end_if_left_behind(130)
"""


def test_a_clingo_grounding_is_interrupted_at_once_and_the_process_ends_cleanly():
    # clingo cannot stop a grounding: the command leaves it and ends by os._exit (a normal
    # exit with clingo still working crashes in its static destructors)
    done = subprocess.run([sys.executable, "-c", GROUND_FOREVER], capture_output=True, text=True, timeout=600)
    seconds, left = done.stdout.split()
    assert (done.returncode, left, done.stderr) == (130, "True", "")
    assert float(seconds) < PROMPT


def test_a_clingo_search_is_interrupted_at_once():
    from proactive_logic.deadline import Deadline
    from proactive_logic.engines import clingo_run

    ctl, _ = clingo_run.control([], "test")  # pigeonhole: 13 pigeons, 12 holes
    ctl.add("base", [], "p(1..13). h(1..12). 1 { in(P, H) : h(H) } 1 :- p(P). :- in(P, H), in(Q, H), P < Q.")
    clingo_run.ground(ctl, [("base", [])])
    with interrupted_after(0.5) as raised, pytest.raises(KeyboardInterrupt):
        clingo_run.solve(ctl, Deadline(None, "test"), lambda model: None)
    assert time.perf_counter() - raised[0] < PROMPT


# -- the installed command -----------------------------------------------------------------------
def _signalled(tmp_path: Path, argv: list[str], sig: int, after: float) -> tuple[int, str, float, list[int]]:
    """Run ``proactive argv``, send ``sig`` ``after`` s after its ``main()`` has begun
    (:func:`conftest.handlers_installed`); its exit code, standard error, the seconds
    from the signal to its end, and the processes it left behind."""
    mark = f"PROACTIVE_TEST_MARK={uuid.uuid4().hex}"
    temporary = tmp_path / "tmp"
    temporary.mkdir(exist_ok=True)
    env = dict(os.environ, PROACTIVE_TEST_MARK=mark.partition("=")[2], TMPDIR=str(temporary), PROACTIVE_CACHE_DIR="off")
    process = subprocess.Popen([sys.executable, "-m", "proactive_logic", *argv], stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True, env=env, cwd=tmp_path,
                               # a background job inherits SIGINT ignored: give it a terminal's disposition
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    handlers_installed(process.pid)
    time.sleep(after)
    assert process.poll() is None, "the command ended before the signal: give it more work"
    sent = time.perf_counter()
    process.send_signal(sig)
    _, err = process.communicate(timeout=600)
    seconds = time.perf_counter() - sent
    time.sleep(0.2)
    left = processes_marked(mark)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert not list(temporary.iterdir()), "a temporary file was left behind"
    return process.returncode, err, seconds, left


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_prove_ends_promptly_inside_the_solvers(tmp_path, sig, code):
    got, err, seconds, left = _signalled(tmp_path, LONG_PROOF, sig, 4.0)
    assert (got, err.count("\n"), "Traceback" in err) == (code, 1, False), err
    assert seconds < PROMPT and not left


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_recognize_ends_promptly_and_kills_the_planner(tmp_path, sig, code):
    data = ROOT / "tests" / "data" / "ipc" / "logistics"
    places = ["c1-l1", "c1-a", "c2-l1", "c2-a"]
    goals = tmp_path / "goals.txt"       # 16 conjunctions: a planner process each, about a minute idle
    goals.write_text("".join(f"(and (at p1 {a}) (at p2 {b}))\n" for a in places for b in places))
    argv = ["recognize", "--domain", str(data / "domain.pddl"), "--problem", str(data / "problem.pddl"),
            "--goals", str(goals), "--planner", "fast-downward-opt"]
    got, err, seconds, left = _signalled(tmp_path, argv, sig, 2.0)
    assert (got, err.count("\n"), "Traceback" in err) == (code, 1, False), err
    assert seconds < PROMPT and not left


def test_the_command_imports_nothing_heavy_before_its_signal_handlers():
    # the moment before ``main()`` installs its handlers is the import of proactive_logic.cli: keep it tiny
    out = subprocess.run([sys.executable, "-c", "import sys, proactive_logic.cli; "
                          "print(sorted(m for m in sys.modules if m.startswith('proactive_logic') or m in "
                          "('z3', 'clingo', 'cvc5', 'unified_planning', 'typing', 'fractions')))"],
                         capture_output=True, text=True, check=True).stdout
    assert out.strip() == "['proactive_logic', 'proactive_logic.cli']"


@pytest.mark.parametrize("after", [0.0, 0.05, 0.15, 0.3, 0.6])
def test_ctrl_c_during_the_start_is_one_line(tmp_path, after):
    # from main()'s first moment: the imports of the command's modules (about 0.6 s idle), then the proof.
    # Before it the interpreter is still starting, and a Ctrl-C is Python's own (docs/cli.md, signals).
    got, err, seconds, left = _signalled(tmp_path, LONG_PROOF, signal.SIGINT, after)
    assert (got, err.strip(), seconds < PROMPT, left) == (130, "proactive: interrupted", True, [])


_HALF_BUILT = """
import importlib
import sys
import time

from proactive_logic.cli import main as entry

command = importlib.import_module("proactive_logic.cli.dispatch")


class HalfBuilt:                     # like z3's Context when Ctrl-C lands inside its __init__
    def __init__(self, cycle):
        if cycle:
            self.me = self           # collected only at the interpreter's end
        raise KeyboardInterrupt

    def __del__(self):
        return self.owner


CYCLE = sys.argv[2] == "cycle"
IN_A_DESTRUCTOR = sys.argv[2] == "in-a-destructor"
IN_CTYPES = sys.argv[2] == "in-ctypes"


class Landing:                       # as if Ctrl-C landed while ctypes converted a z3 call's argument
    @classmethod
    def from_param(cls, value):
        raise KeyboardInterrupt


class InterruptedWhileCollected:     # as if Ctrl-C landed while the collector ran z3's AstRef.__del__
    def __del__(self):
        raise KeyboardInterrupt


def interrupted(args):
    if IN_CTYPES:
        import ctypes

        ctypes.CFUNCTYPE(None, ctypes.c_int, Landing)(lambda a, b: None)(1, 2)
    if IN_A_DESTRUCTOR:
        InterruptedWhileCollected()      # collected at once: the interrupt is raised in __del__
        time.sleep(900)                  # the rest of the command: far longer than the test waits
        return 0
    HalfBuilt(cycle=CYCLE)


build = command.build_parser


def build_parser():
    parser = build()
    parse = parser.parse_args

    def parse_args(argv=None):
        args = parse(argv)
        args.func = interrupted
        return args

    parser.parse_args = parse_args
    return parser


command.build_parser = build_parser
if sys.argv[1] == "before":          # an object that fails before any interrupt is still reported
    try:
        HalfBuilt(cycle=False)
    except KeyboardInterrupt:
        pass
sys.argv[1:] = ["scenarios"]
sys.exit(entry())
"""


@pytest.mark.parametrize("cycle", ["frame", "cycle"])
def test_an_object_the_interrupt_left_half_built_is_let_go_quietly(cycle):
    done = subprocess.run([sys.executable, "-c", _HALF_BUILT, "after", cycle], capture_output=True, text=True)
    assert (done.returncode, done.stderr) == (130, "proactive: interrupted\n")


def test_an_interrupt_raised_in_a_destructor_is_delivered_again():
    # swallowed, the command would sleep 900 s: the run's time limit (300 s) would end the test
    done = subprocess.run([sys.executable, "-c", _HALF_BUILT, "after", "in-a-destructor"], capture_output=True,
                          text=True, timeout=300)
    assert (done.returncode, done.stderr) == (130, "proactive: interrupted\n")


def test_an_interrupt_wrapped_by_ctypes_is_an_interrupt():
    # ctypes turns it into "ArgumentError: argument 2: KeyboardInterrupt: "
    done = subprocess.run([sys.executable, "-c", _HALF_BUILT, "after", "in-ctypes"], capture_output=True, text=True,
                          timeout=300)
    assert (done.returncode, done.stderr) == (130, "proactive: interrupted\n")


def test_an_object_that_fails_before_any_interrupt_is_reported():
    done = subprocess.run([sys.executable, "-c", _HALF_BUILT, "before", "frame"], capture_output=True, text=True)
    assert done.returncode == 130 and "Exception ignored in" in done.stderr and "owner" in done.stderr


_LATE = """
import os, signal, sys, time
sys.argv = ["proactive", "scenarios"]
from proactive_logic.cli import main
code = main()
os.kill(os.getpid(), signal.{sig})   # the answer is out: as a signal landing in the interpreter's teardown
time.sleep(0.2)
sys.exit(code)
"""


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_a_signal_after_the_answer_changes_nothing(sig):
    # it killed the process silently (exit -2) when it landed after the atexit handlers: 8 runs in 60 under load
    done = subprocess.run([sys.executable, "-c", _LATE.format(sig=sig)], capture_output=True, text=True, timeout=300,
                          preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    assert (done.returncode, done.stderr) == (0, ""), done.stderr
    assert "hiking" in done.stdout
