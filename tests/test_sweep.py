"""``proactive sweep`` and ``prove --sweep`` on Dask: the table does not depend on
the workers, each cell is what ``run`` and ``check`` answer with its values, a
failed cell is reported and the others kept, the outputs parse, bad input is
one line before any cluster starts."""

from __future__ import annotations

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import uuid
from fractions import Fraction
from pathlib import Path

import pytest

from conftest import HIKING, SIGNAL_LIMIT, processes_marked
from proactive_logic.cli import main
from proactive_logic.engines.vector import VectorEngine
from proactive_logic.loop.check import check, mentions_intention
from proactive_logic.loop.closed_loop import Policy, loop_of
from proactive_logic.sweeps.cells import Question, axes_of, cells_of, sweep
from proactive_logic.ltlf.syntax import parse
from proactive_logic.sweeps import cluster
from proactive_logic.pipeline.decision import Pipeline
from proactive_logic.picture.heatmap import heatmap
from proactive_logic.scenario.loading import Loaded, load
from proactive_logic.scenario.system import ScenarioSystem
from proactive_logic.scenario.values import shown_value, with_values
from proactive_logic.vocabulary import Mode, PolicyName

WARNED = "!(!did(warn) U (outside(user) & current_weather(hail)))"

# A lamp that goes out; without a clock the loop is acyclic only when the robot
# does not switch it on again: when the dark is not undesirable (dark = 1).
LAMP_DOMAIN = """(define (domain lamp)
  (:requirements :strips :negative-preconditions)
  (:predicates (on) (seen))
  (:action switch_on :parameters () :precondition (not (on)) :effect (on))
  (:action look :parameters () :precondition (on) :effect (seen)))"""
LAMP_PROBLEM = "(define (problem lamp1) (:domain lamp) (:init (on)) (:goal (seen)))"
LAMP = """format = "proactive-logic/scenario@1"
name = "lamp"
domain = "domain.pddl"
problem = "problem.pddl"
lookahead = 0
[agents]
human = ["look"]
robot = ["switch_on"]
[[free_run]]
name = "lamp_goes_out"
if = ["on"]
then = [["!on"]]
[desirability]
combine = "first"
default = "1"
[[desirability.rule]]
name = "dark"
if = ["!on"]
des = "1/2"
[schemes.switch]
action = "switch_on"
[goals]
seen = ["seen"]
[states]
lit = { init = true }
[[runs]]
label = "r"
states = ["lit"]
"""


@pytest.fixture(scope="module")
def scheduler():
    """One cluster of two workers for the module's tests (``--scheduler``)."""
    import distributed

    directory = tempfile.mkdtemp(prefix="proactive-test-dask-")
    try:
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                      local_directory=directory, scheduler_port=0, host="127.0.0.1",
                                      scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}) as local:
            yield local.scheduler_address
    finally:
        shutil.rmtree(directory, ignore_errors=True)      # the cluster's working files go with it


def run_json(capsys, argv: list[str], code: int = 0) -> dict:
    assert main(argv) == code, capsys.readouterr().err
    return json.loads(capsys.readouterr().out)


def test_two_workers_give_the_table_of_one_and_of_run(capsys):
    argv = ["sweep", str(HIKING), "--grid", "dirty_dishes=0..1/2:2", "--grid", "K=1..2", "--json"]
    one = run_json(capsys, [*argv, "--workers", "1"])
    two = run_json(capsys, [*argv, "--workers", "2"])
    assert (one["workers"], two["workers"]) == (1, 2)
    assert one["cells"] == two["cells"] and one["failed"] == 0
    assert one["grid"] == [{"parameter": "dirty_dishes", "key": "desirability.rule.dirty_dishes.des",
                            "values": ["0", "1/4", "1/2"]},
                           {"parameter": "K", "key": "lookahead", "values": [1, 2]}]
    assert one["policy"] == "integrated" and one["states"] == ["s0", "s1.0", "s2.0'", "s3.0"]
    # each cell is the run of the changed scenario, decided here
    base = load(HIKING)
    for cell in one["cells"]:
        values = {"dirty_dishes": Fraction(cell["values"]["dirty_dishes"]), "K": cell["values"]["K"]}
        scenario = with_values(base.scenario, values)
        system = ScenarioSystem(scenario)
        pipeline = Pipeline(scenario, system)
        run = scenario.run(None, Mode.INTEGRATED)
        states = [system.state_named(label) for label in run.states]
        for i, (label, step) in enumerate(zip(run.states, cell["outcome"])):
            d = pipeline.decide(states[i], Mode.INTEGRATED, scenario.lookahead, tuple(states[: i + 1]))
            assert step["state"] == label and step["eq"] == shown_value(d.eq)
            got = step["chosen"]
            assert (got["type"], got["action"], got["k"], got["degree"]) == \
                   (d.chosen.kind, d.chosen.action, d.chosen.k, shown_value(d.chosen.degree))
    # the paper's discussion: at dirty_dishes = 1/2 EqM's clean ties HIRR's 0.5 at s1.0
    assert {c["outcome"][1]["chosen"]["action"] for c in one["cells"]} == {"clean"}


def test_a_property_sweep_gives_the_verdicts_of_check(capsys, scheduler, tmp_path):
    out = tmp_path / "warned.csv"
    doc = run_json(capsys, ["sweep", "hiking", "--grid", "K=0..2", "--grid", "e=1/4,1/2", "--policy", "integrated",
                            "--property", WARNED, "--scheduler", scheduler, "-o", str(out),
                            "--picture", str(tmp_path / "warned.svg"), "--json"])
    assert doc["format"] == "proactive-logic/sweep@1" and doc["scheduler"] == scheduler and doc["workers"] == 2
    assert doc["property"] == WARNED and doc["start"] == "s0" and doc["checker"] == "explicit"
    base = load(HIKING)
    formula = parse(WARNED)
    for cell in doc["cells"]:
        scenario = with_values(base.scenario, {"K": cell["values"]["K"], "e": Fraction(cell["values"]["e"])})
        loaded = Loaded(scenario.file, ScenarioSystem(scenario), scenario.lookahead, scenario)
        engine = VectorEngine(loaded.system)
        loop = loop_of(loaded, Policy("integrated", scenario.lookahead), engine,
                       Pipeline(scenario, loaded.system, engine), mentions_intention(formula))
        assert cell["outcome"] == check(loop, loaded.state("s0"), formula, None).word, cell
    # properties.toml: with K = 2 the warning comes in time; with K = 0 it does not
    by = {(c["values"]["K"], c["values"]["e"]): c["outcome"] for c in doc["cells"]}
    assert by[(2, "1/2")] == "holds" and by[(0, "1/2")] == "violated"
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["K", "e", "outcome", "error"]
    assert [r[:3] for r in rows[1:]] == [[str(c["values"]["K"]), c["values"]["e"], c["outcome"]] for c in doc["cells"]]
    svg = (tmp_path / "warned.svg").read_text()
    assert "holds" in svg and "violated" in svg and "1/4" in svg


def test_a_failed_cell_is_reported_and_the_others_kept(capsys, scheduler, tmp_path):
    lamp = tmp_path / "lamp"
    lamp.mkdir()
    (lamp / "domain.pddl").write_text(LAMP_DOMAIN)
    (lamp / "problem.pddl").write_text(LAMP_PROBLEM)
    (lamp / "scenario.toml").write_text(LAMP)
    table = tmp_path / "lamp.json"
    # dark = 1/2: the robot switches the lamp on again and again, a loop with cycles, whose traces to
    # H = 2,000 the explicit search walks past the step where it looks at its time limit (the 1,024th);
    # dark = 1: nothing to do, the lamp goes out, a trace of one step, checked before that step
    argv = ["sweep", str(lamp), "--grid", "dark=1/2,1", "--policy", "eqm", "--property", "G true", "-H", "2000",
            "--checker", "explicit", "--solver-timeout", "0.000001",
            "--scheduler", scheduler, "-o", str(table), "--picture", str(tmp_path / "lamp.png")]
    assert main(argv) == 4                                   # incomplete: one cell of two has no answer
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and captured.err.startswith("proactive: incomplete: 1 of 2 cells failed")
    assert "cell 0 (dark=1/2): check (explicit): the search took longer than 1e-06 s" in captured.err
    assert "2 cells, 1 failed" in captured.out
    doc = json.loads(table.read_text())
    failed, kept = doc["cells"]
    assert failed["outcome"] is None and "took longer" in failed["error"] and "\n" not in failed["error"]
    assert kept == {"index": 1, "values": {"dark": "1"}, "outcome": "holds", "error": None, "exit_code": None}
    assert doc["failed"] == 1 and doc["complete"] is False and failed["exit_code"] == 4
    assert (tmp_path / "lamp.png").read_bytes().startswith(b"\x89PNG")
    # with no time limit every cell runs, the cyclic one forever: exit 0 whatever the verdicts
    again = ["sweep", str(lamp), "--grid", "dark=1/2,1", "--policy", "eqm", "--property", "G F on",
             "--scheduler", scheduler]
    assert main(again) == 0
    assert "violated" in capsys.readouterr().out


def test_the_csv_and_json_tables_of_a_run_parse(capsys, scheduler, tmp_path):
    argv = ["sweep", "hiking", "--grid", "e=0,1/2", "--policy", "eqm", "--scheduler", scheduler]
    assert main([*argv, "-o", str(tmp_path / "t.csv")]) == 0
    assert main([*argv, "-o", str(tmp_path / "t.json")]) == 0
    capsys.readouterr()
    doc = json.loads((tmp_path / "t.json").read_text())
    rows = list(csv.DictReader((tmp_path / "t.csv").open()))
    assert doc["states"] == ["s0", "s1.0", "s2.0", "s3.0"] and doc["run"] is None and doc["property"] is None
    assert len(rows) == 2 * 4
    for row, (cell, step) in zip(rows, [(c, s) for c in doc["cells"] for s in c["outcome"]]):
        assert row["e"] == cell["values"]["e"] and row["state"] == step["state"] and row["eq"] == step["eq"]
        chosen = step["chosen"]
        assert (row["action"], row["degree"]) == ((chosen["action"], chosen["degree"]) if chosen else ("", ""))
    # EqM does not read e: both cells choose alike
    assert doc["cells"][0]["outcome"] == doc["cells"][1]["outcome"]


def test_every_cell_is_reported_as_it_finishes(scheduler):
    loaded = load(HIKING)
    axes = axes_of(loaded, ["K=0..3"])
    seen = []
    answer = sweep(loaded, Question(loaded.scenario.file, PolicyName.EQM, None, "s2.0", token="t"), axes,
                   scheduler=scheduler, on_done=lambda cell, result: seen.append(cell.index))
    assert sorted(seen) == [0, 1, 2, 3] and [c.index for c in answer.cells] == [0, 1, 2, 3]
    assert [r["outcome"][0]["state"] for r in answer.results] == ["s2.0"] * 4
    # at s2.0 the hail is two steps away: EqM warns from K = 2 on
    chosen = [r["outcome"][0]["chosen"] for r in answer.results]
    assert chosen[:2] == [None, None] and [(c["type"], c["action"], c["k"]) for c in chosen[2:]] == [(5, "warn", 2)] * 2
    svg = heatmap(answer, "svg")  # one panel, the exact values as ticks; the same sweep, the same bytes
    assert svg == heatmap(answer, "svg") and b">s2.0<" in svg and b"Opp_5(warn, k=2)" in svg and b">none<" in svg


@pytest.mark.parametrize("extra, message", [
    (["--grid", "dirty_dishes=0..1"], "give the number of steps"),
    (["--grid", "dirty_dishes=0..1/2"], "dirty_dishes=0..1:2 is 2 steps to 1"),   # the old form, and its new spelling
    (["--grid", "dirty_dishes=0..1:x"], "the number of steps after the colon"),
    (["--grid", "K=0..2:2"], "expected whole numbers"),
    (["--grid", "nope=0,1"], "unknown parameter 'nope'"),
    (["--grid", "K=1..2", "--grid", "K=3"], "K given more than once"),
    (["--grid", "dirty_dishes=0..2:4"], "outside [0, 1]"),
    (["--grid", "K=0,1", "--picture", "x.txt"], "give a name ending in .svg or .png"),
    (["--grid", "K=0,1", "-o", "x.txt"], "give a name ending in .csv or .json"),
    (["--grid", "K=0,1", "--grid", "e=0,1", "--grid", "dirty_dishes=0,1", "--picture", "x.svg"], "one or two parameters"),
    (["--grid", "K=0,1", "--property", "G nope(x)", "--policy", "eqm"], "unknown atom"),
    (["--grid", "K=0,1", "--policy", "none"], "policy none never acts"),
    (["--grid", "K=0,1", "-H", "2"], "works with --property"),
    (["--grid", "K=0,1", "--state", "nowhere"], "nowhere"),
    (["--grid", "K=0,1", "--scheduler", "localhost"], "expected a scheduler's address"),
    (["--grid", "K=0,1", "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"], "the cluster at --scheduler has its own"),
])
def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path, monkeypatch, extra, message):
    monkeypatch.chdir(tmp_path)
    if "--scheduler" not in extra:  # refused before any cell runs
        monkeypatch.setattr("proactive_logic.sweeps.executors.run", lambda *a, **k: pytest.fail("a cell ran"))
    assert main(["sweep", "hiking", *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err


def test_an_unreachable_scheduler_is_one_line_and_exit_3(capsys, monkeypatch):
    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", 0.5)
    assert main(["sweep", "hiking", "--grid", "K=0,1", "--scheduler", "tcp://127.0.0.1:9"]) == 3
    err = capsys.readouterr().err
    assert "cannot reach the scheduler at tcp://127.0.0.1:9" in err and err.count("\n") == 1, err


def test_cells_are_the_product_first_axis_slowest():
    loaded = load(HIKING)
    cells = cells_of(axes_of(loaded, ["e=0,1", "K=1..3"]))
    assert [c.shown() for c in cells[:4]] == [{"e": "0", "K": 1}, {"e": "0", "K": 2}, {"e": "0", "K": 3},
                                             {"e": "1", "K": 1}]


def test_prove_sweep_gives_the_outcomes_without(capsys, tmp_path):
    argv = ["prove", "--scope", "bounded", "--bound", "2", "-K", "1", "--json"]
    alone = run_json(capsys, [*argv, "--output-dir", str(tmp_path)])
    (tmp_path / "swept").mkdir()
    swept = run_json(capsys, [*argv, "--output-dir", str(tmp_path / "swept"), "--sweep", "--workers", "2"])

    def outcomes(doc, where):
        return [{**{k: v for k, v in t.items() if k != "seconds"},
                 "counterexample": t["counterexample"] and t["counterexample"].removeprefix(where)}
                for t in doc["theorems"]]

    assert outcomes(alone, str(tmp_path)) == outcomes(swept, str(tmp_path / "swept"))
    assert swept["all_as_expected"] and any(t["outcome"] == "refuted" for t in swept["theorems"])
    for t in swept["theorems"]:
        if t["counterexample"]:
            assert (tmp_path / "swept" / t["counterexample"].rpartition("/")[2]).is_file()


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads /proc")
@pytest.mark.parametrize("sig, code, word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
def test_a_signal_stops_the_cluster_at_once(tmp_path, sig, code, word):
    """As a terminal's Ctrl-C does: the signal to the command's process group, while cells run."""
    mark = uuid.uuid4().hex
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    env = dict(os.environ, PROACTIVE_TEST_MARK=mark, TMPDIR=str(temporary))
    process = subprocess.Popen([sys.executable, "-m", "proactive_logic", "sweep", "hiking", "--grid",
                                "dirty_dishes=0..1:1000", "--grid", "K=0..3", "--workers", "2"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env, cwd=tmp_path,
                               start_new_session=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        end = time.monotonic() + 60
        while not any(temporary.glob("proactive-dask-*/dask-scratch-space/worker-*")) and time.monotonic() < end:
            time.sleep(0.1)
        time.sleep(1.0)  # the workers at work
        assert process.poll() is None, "the sweep ended before the signal: give it more cells"
        sent = time.monotonic()
        os.killpg(process.pid, sig)
        _, err = process.communicate(timeout=600)
        seconds = time.monotonic() - sent
    finally:
        if process.poll() is None:
            process.kill()
    time.sleep(0.3)
    left = processes_marked(mark)
    for pid in left:
        os.kill(pid, signal.SIGKILL)
    assert (process.returncode, err) == (code, f"proactive: {word}\n")
    assert seconds < SIGNAL_LIMIT and not left and not list(temporary.iterdir())


def test_a_slash_is_only_a_fractions_in_a_grid(hiking):
    from proactive_logic.scenario.values import grid

    assert grid(hiking.scenario, "dirty_dishes=1/4..3/4:2")[1] == (Fraction(1, 4), Fraction(1, 2), Fraction(3, 4))
    assert grid(hiking.scenario, "dirty_dishes=0..1/2:2")[1] == (0, Fraction(1, 4), Fraction(1, 2))
    assert grid(hiking.scenario, "K=1..3")[1] == (1, 2, 3)
