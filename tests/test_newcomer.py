"""A newcomer's first hour (issue 16): progress on a terminal, tables that fit
it, built-in examples by name from any directory, ``prove`` writing nowhere
unasked, scenarios that run before they are complete."""

from __future__ import annotations

import json
import os
import pty
import re
import select
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from conftest import HIKING, ROOT
from proactive_logic.cli import EXAMPLES, main
from proactive_logic.report.table import render

PROPERTY = "!(!did(warn) U (outside(user) & current_weather(hail)))"


def in_a_terminal(argv: list[str], cwd: Path, columns: int = 100, timeout: float = 120) -> tuple[int, str, str]:
    """``proactive ARGV`` with standard error on a pseudo-terminal (the bar shows
    at once: PROACTIVE_PROGRESS_DELAY=0); its exit code, standard output and what
    the terminal saw."""
    leader, follower = pty.openpty()
    env = {**os.environ, "PROACTIVE_PROGRESS_DELAY": "0", "COLUMNS": str(columns)}
    proc = subprocess.Popen([sys.executable, "-m", "proactive_logic", *argv], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=follower, stdin=subprocess.DEVNULL)
    os.close(follower)
    seen = b""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        ready, _, _ = select.select([leader], [], [], 0.1)
        if ready:
            try:
                chunk = os.read(leader, 65536)
            except OSError:  # the other end closed: the process is done
                break
            if not chunk:
                break
            seen += chunk
        elif proc.poll() is not None:
            break
    out = proc.stdout.read().decode()
    code = proc.wait(timeout=timeout)
    os.close(leader)
    return code, out, seen.decode(errors="replace")


def test_run_shows_its_progress_on_a_terminal(tmp_path):
    code, out, terminal = in_a_terminal(["run"], tmp_path)
    assert code == 0 and "mode integrated" in out
    assert re.search(r"run \[[#.]+\] \d+/12 ", terminal), terminal
    assert "mode hirr, state s0" in terminal and "\r" in terminal
    assert all(len(line) <= 100 for line in terminal.replace("\r", "\n").splitlines())


def test_the_loop_exploration_shows_states_and_plans(tmp_path):
    code, out, terminal = in_a_terminal(["check", "--policy", "hirr", "--property", PROPERTY], tmp_path)
    assert code == 1 and out.startswith("violated")
    assert re.search(r"exploring the loop: \d+ states? decided, \d+ plans? computed", terminal), terminal
    # the summary splits the time: the loop (deciding, planning) and the checker's search
    assert re.search(r"loop\s+explored\s+in\s+product\s+in\s+[\d.]+\s+s\s+\(9\s+states\s+decided,\s+\d+\s+plans\s+"
                     r"computed\),\s+checked\s+by\s+the\s+explicit\s+checker\s+\(the\s+default", out), out


@pytest.mark.long   # the whole of hiking's 59,905 states (5 s)
def test_export_shows_how_far_its_exploration_is(tmp_path):
    code, _, terminal = in_a_terminal(["export", "hiking", "-o", "h.json"], tmp_path)
    assert code == 0 and re.search(r"the reachable states: [\d,]+ explored of [\d,]+ found", terminal), terminal


def test_no_bar_without_a_terminal(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "proactive_logic", "run", "--mode", "eqm"], cwd=tmp_path,
                          capture_output=True, text=True, env={**os.environ, "PROACTIVE_PROGRESS_DELAY": "0"})
    assert proc.returncode == 0 and proc.stderr == ""


@pytest.mark.parametrize("argv, code", [
    (["run"], 0),
    (["reproduce"], 0),
    (["check", "--policy", "hirr", "--property", PROPERTY], 1),
    (["check", "--policy", "none", "--property", "G !(outside(user) & current_weather(hail))"], 1),
    (["check", "--all"], 0),
    (["prove", "--theorem", "future-types-below-present"], 0),
    (["crosscheck", "hiking", "--engines", "reference,vector"], 0),
    (["opps", "hiking", "--all-states"], 0),
    (["scenarios"], 0),
    (["explain", "hiking", "--state", "s2.0"], 0),
    (["explain", "cooking", "--state", "stove-on", "--mode", "eqm", "--sensitivity"], 0),
    (["run", "cooking"], 0),
    (["check", "cooking", "--all"], 0),
    (["check", "cooking", "--policy", "eqm", "--state", "stove-on", "--property", "G (stove_on -> did(turn_off))"], 1),
    (["synthesize", "hiking", "--policy", "eqm", "--property", "G (des >= 1/10 | did(warn))", "--vary", "dirty_dishes"], 1),
    (["synthesize", "hiking", "--policy", "integrated", "--property", "G (dishes_dirty & intends(hiking) -> did(clean))",
      "--vary", "dirty_dishes"], 0),
    (["recognize", "--domain", "breakfast/domain.pddl", "--problem", "breakfast/problem.pddl",
      "--goals", "breakfast/goals.txt"], 0),
    (["run", "hiking", "--mode", "early"], 0),
])
@pytest.mark.parametrize("columns", [80, 100, 120])
def test_no_line_is_wider_than_the_terminal(argv, code, columns, tmp_path, monkeypatch, capsys):
    """Every command's output, in this process (``COLUMNS`` read as a terminal's width)."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("COLUMNS", str(columns))
    assert main(argv) == code
    captured = capsys.readouterr()
    wide = [line for line in (captured.out + captured.err).splitlines() if len(line) > columns]
    assert not wide, wide
    assert not (tmp_path / "proofs-out").exists() and not any(tmp_path.iterdir())


def test_a_table_wraps_at_words_and_keeps_what_it_says():
    rows = [["s0", "warn the human of the weather now, effect seen in 2 steps", "Opp_0(gather(water_bottle), s, 0) = 0.5"]]
    text = render(["state", "activity chosen", "HIRR"], rows, width=40)
    assert all(len(line) <= 40 for line in text.splitlines())
    lines = text.splitlines()
    body = lines[next(i for i, line in enumerate(lines) if line.startswith("---")) + 1:]
    cells = [[c.strip() for c in line.split("|")] for line in body]
    assert " ".join(row[1] for row in cells if row[1]) == rows[0][1]  # no word lost or broken
    assert "".join(row[2] for row in cells if row[2]).replace(" ", "") == rows[0][2].replace(" ", "")
    cut = render(["a"], [["x" * 30]], width=10).splitlines()[2:]              # a word too long is cut, and says so
    assert cut[0].endswith("\\") and "".join(line.strip().rstrip("\\") for line in cut) == "x" * 30
    assert render(["a", "b"], [["1"]], width=100) == "a | b\n--+--\n1 |"      # a short row is padded
    assert render(["a", "b"], [["1", "2"]], width=100) == "a | b\n--+--\n1 | 2"      # a table that fits is as it was


def test_one_spelling_for_no_intention_and_unnamed_states(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "250")
    assert main(["run", "hiking", "--mode", "hirr"]) == 0
    out = capsys.readouterr().out
    assert "| none " in out and "| ? " not in out and "none: no unique intention" in out
    assert main(["recognize", "--domain", "breakfast/domain.pddl", "--problem", "breakfast/problem.pddl",
                 "--goals", "breakfast/goals.txt"]) == 0
    assert "intention: " in capsys.readouterr().out
    # a trace through states the scenario does not name: u and 8 digits of their atoms' digest, as everywhere
    assert main(["check", "hiking", "--policy", "eqm", "--property", "G !gathered(water_bottle)", "--checker", "asp"]) == 1
    out = capsys.readouterr().out
    assert re.search(r"\| u\d{8} ", out) and "u and 8 digits: a state the scenario does not name" in out
    assert " - " not in [line.split("|")[1] for line in out.splitlines() if line[:1].isdigit()]


def test_a_dead_end_says_it_has_no_future(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "250")
    assert main(["opps", "hiking", "--state", "s4.0"]) == 0
    out = capsys.readouterr().out
    assert "dead end: the free-run ends here" in out and "a dead end has no future" in out


def test_expected_and_verdict_columns(capsys, monkeypatch, tmp_path):
    monkeypatch.setenv("COLUMNS", "250")
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    assert main(["check", "hiking", "--all", "--policy", "none"]) == 0
    out = capsys.readouterr().out
    header = next(line for line in out.splitlines() if line.startswith("property"))
    assert re.search(r"expected\s+\|\s+outcome\s+\|\s+verdict", header)
    rows = [line for line in out.splitlines() if "| none " in line]
    assert rows and all("as expected" in line for line in rows)
    assert main(["prove", "--theorem", "future-types-below-present", "--scope", "unbounded"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"expected\s+\|\s+outcome\s+\|\s+verdict", out) and "| refuted  | refuted | as expected" in out
    assert "1 theorem, all as expected" in out


def test_prove_writes_where_told_or_into_a_directory_it_names(tmp_path, monkeypatch, capsys):
    temporary = tmp_path.parent / f"{tmp_path.name}-tmp"
    temporary.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(temporary))  # the directories prove makes go here
    monkeypatch.chdir(tmp_path)
    assert main(["prove", "--theorem", "future-types-below-present", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    written = Path(doc["output_dir"])
    assert written.is_dir() and written.parent == temporary and (written / "unbounded" / "manifest.json").is_file()
    assert not any(tmp_path.iterdir())
    assert main(["prove", "--theorem", "k-zero-is-opp0", "--scope", "bounded", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["output_dir"] is None  # nothing written: no directory left
    assert main(["prove", "--theorem", "future-types-below-present", "--output-dir", "mine"]) == 0
    assert (tmp_path / "mine" / "unbounded").is_dir()


def test_builtin_examples_by_name_and_a_path_wins(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["scenarios", "--json"]) == 0
    names = {e["name"]: e for e in json.loads(capsys.readouterr().out)["examples"]}
    assert {"hiking", "medication", "breakfast", "hiking-sun-clouds", "hiking-dirty-dishes", "errand", "two-hikers",
            "breakfast-together"} <= set(names)
    assert names["breakfast"]["kind"] != "scenario" and names["hiking"]["kind"] == "scenario"
    for argv in (["opps", "medication", "--state", "breakfast"], ["crosscheck", "hiking-sun-clouds", "--engines",
                 "reference,vector"], ["export", "hiking", "--slice", "--state", "s0", "-o", "h.json"], ["export-facts", "hiking", "-o", "h.lp"],
                 ["graph", "medication", "-o", "m.dot"], ["check", "medication", "--all", "--policy", "none"]):
        assert main(argv) == 0, argv
    capsys.readouterr()
    assert main(["opps", "nowhere"]) == 2
    assert "nor a built-in example of that name (breakfast, breakfast-together, cooking, errand, hiking" in capsys.readouterr().err
    mine = tmp_path / "hiking"  # a directory of that name here: the path wins
    mine.mkdir()
    assert main(["opps", "hiking", "--state", "s0"]) == 2
    assert "hiking" in capsys.readouterr().err


def test_the_readme_examples_run_outside_the_clone(tmp_path):
    """Every command in the README and in the command reference, docs/cli.md."""
    readme = (ROOT / "README.md").read_text() + (ROOT / "docs" / "cli.md").read_text()
    commands = [line[2:] for block in re.findall(r"```(?:text|sh)\n(.*?)```", readme, re.S)
                for line in map(str.strip, block.splitlines()) if line.startswith("$ proactive ")]
    # inline examples: a command with arguments and no placeholder (FILE, [--run LABEL], ...)
    commands += [c for c in re.findall(r"`(proactive [^`]+)`", readme)
                 if len(c.split()) >= 4 and not re.search(r"[\[A-Z]{2,}|\.\.\.|…", c)]
    commands = list(dict.fromkeys(commands))   # a command shown twice is run once
    assert len(commands) >= 5, commands
    # prove reads no file (the whole bounded sweep takes a minute); where it writes: test_prove_writes_...
    for command in [c for c in commands if not c.startswith("proactive prove ")]:
        argv = shlex.split(command)
        proc = subprocess.run([sys.executable, "-m", "proactive_logic", *argv[1:]], cwd=tmp_path, capture_output=True,
                              text=True)
        assert proc.returncode in (0, 1), (command, proc.stderr)
        assert "no such file" not in proc.stderr, command


def test_the_help_examples_name_no_path_of_the_clone():
    for command, examples in EXAMPLES.items():
        for example in examples:
            assert "examples/" not in example, example


def test_a_scenario_runs_before_it_has_goals_states_or_runs(tmp_path, capsys, monkeypatch):
    text = (HIKING / "scenario.toml").read_text()
    cut = min(text.index(marker) for marker in ("\n[goals]", "\n[states]", "\n[[runs]]"))
    kept = re.sub(r"\n\[hirr[^\n]*\n(?:[^\[\n][^\n]*\n|\n)*", "\n", text[:cut])  # HIRR's des change names goals
    (tmp_path / "scenario.toml").write_text(kept)
    for name in ("domain.pddl", "problem.pddl"):
        (tmp_path / name).write_text((HIKING / name).read_text())
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("COLUMNS", "250")
    assert main(["opps", "."]) == 0
    assert "init " in capsys.readouterr().out  # the problem's initial state, named init
    assert main(["export", ".", "--slice", "--state", "init", "-o", "x.json"]) == 0
    assert main(["run", "."]) == 2
    assert "no observed runs: add [[runs]]" in capsys.readouterr().err
    (tmp_path / "scenario.toml").write_text(kept.replace('problem = "problem.pddl"', 'problem = "nope.pddl"'))
    assert main(["opps", "."]) == 2
    assert "relative to the directory of the file that names it" in capsys.readouterr().err


def test_the_scenario_format_marks_the_required_keys():
    from proactive_logic.scenario.sections import REQUIRED

    doc = (ROOT / "docs" / "scenario-format.md").read_text()
    for key in REQUIRED:
        assert re.search(rf"`\[*{key}(\.NAME)?\]*`[^\n|]*\|\s*required", doc), key
    for key in ("goals", "states", "runs"):
        assert re.search(rf"`\[*{key}\]*`[^\n|]*\|\s*optional", doc), key


def test_the_tutorial_says_in_plain_text_where_each_block_goes():
    text = (ROOT / "docs" / "tutorial.md").read_text()
    for marker in re.finditer(r"<!-- (file|append): (\S+) -->", text):
        before = text[max(0, marker.start() - 300):marker.start()]
        assert marker.group(2) in before.split("\n\n")[-1], marker.group(0)


def test_a_path_is_never_mixed_with_a_builtin(tmp_path, monkeypatch):
    from proactive_logic.io.resources import builtin_examples, resolve

    monkeypatch.chdir(tmp_path)
    assert resolve("hiking") == builtin_examples()["hiking"]
    assert resolve("breakfast/domain.pddl") == builtin_examples()["breakfast"] / "domain.pddl"
    for written in ("./hiking", "../hiking", "/hiking", "hiking/../medication"):
        assert resolve(written) == Path(written)
    (tmp_path / "breakfast").mkdir()  # a local directory of the name: none of its files come from the built-in
    (tmp_path / "breakfast" / "goals.txt").write_text("(made_breakfast)\n")
    assert resolve("breakfast/domain.pddl") == Path("breakfast/domain.pddl")


def test_the_bar_fits_the_terminal_it_is_drawn_on(monkeypatch):
    from proactive_logic.progress import Progress

    monkeypatch.delenv("COLUMNS", raising=False)
    leader, follower = pty.openpty()
    try:
        os.set_blocking(leader, False)
        import fcntl
        import struct
        import termios

        fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 60, 0, 0))
        with open(follower, "w", closefd=False) as stream:
            with Progress(3, "work", stream=stream, delay=0) as bar:
                bar.working_on("a note " * 30)
        seen = os.read(leader, 65536).decode()
    finally:
        os.close(leader)
        os.close(follower)
    assert seen and all(len(part) <= 59 for part in seen.split("\r"))


def test_check_all_shows_each_checks_phase(tmp_path):
    code, out, terminal = in_a_terminal(["check", "--all", "--policy", "hirr"], tmp_path)
    assert code == 0 and "as expected" in out
    assert re.search(r"\((hirr)\): exploring the loop", terminal), terminal


def test_a_trace_and_its_picture_call_unnamed_states_alike(tmp_path, capsys, monkeypatch):
    from proactive_logic.picture.overlays import trace_overlay
    from proactive_logic.picture.scene import build_scene
    from proactive_logic.scenario.loading import load

    monkeypatch.setenv("COLUMNS", "250")
    trace = tmp_path / "t.json"
    assert main(["check", "medication", "--policy", "none", "--property", "G pills_taken", "--trace-out", str(trace)]) == 1
    table = capsys.readouterr().out
    steps = json.loads(trace.read_text())["steps"]
    unnamed = [s for s in steps if s["name"] is None]
    assert unnamed and all(re.search(rf"^{s['step']}\s+\| {s['shown_as']} ", table, re.M) for s in unnamed)
    loaded = load("medication")
    overlay, title = trace_overlay(trace, loaded.system)
    scene = build_scene(loaded.system, overlay[0].state, title, overlay, title)
    drawn = {n.key: n.name for n in scene.nodes}
    assert all(drawn[o.state] == s["shown_as"] for o, s in zip(overlay, steps))
