"""The contract breaks of the second hostile campaign (issue 27, items 3-5, 9, 10), each
fixed as a class: every test here failed before the fix.

- a name the system cannot look up (too long, NUL) is one line, exit 2, wherever a file is named;
- standard output that fails (full, too large, closed, a closed pipe) is one line and exit 2,
  never exit 0 with a truncated answer;
- every unbounded number is refused at once with its limit;
- running out of memory is one line saying what to lower (exit 6);
- ``proactive_logic.cli.main`` serves more than one call in a process.
"""

from __future__ import annotations

import json
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from proactive_logic.cli import main

ROOT = Path(__file__).resolve().parent.parent
HIKING = ROOT / "examples" / "hiking"
MEDICATION = ROOT / "examples" / "medication"
LONG = "d" * 300


def one_line(capsys, argv: list[str], code: int = 2) -> str:
    got = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert got == code, err
    assert err.count("\n") == 1 and err.startswith("proactive") and "internal error" not in err, err
    return err


# -- item 3: names too long, wherever a file is named ------------------------------------------------
@pytest.mark.parametrize("key", ["domain", "problem"])
def test_a_pddl_name_too_long_in_a_scenario_is_one_line(tmp_path, capsys, key):
    case = tmp_path / "case"
    shutil.copytree(MEDICATION, case)
    text = (case / "scenario.toml").read_text()
    (case / "scenario.toml").write_text(text.replace(f'{key} = "{key}.pddl"', f'{key} = "{LONG}"'))
    err = one_line(capsys, ["opps", case, "--state", "breakfast"])
    assert f"{key}:" in err and "too long" in err


@pytest.mark.parametrize("argv", [
    ["opps", LONG],
    ["opps", f"x/{LONG}/y.json"],
    ["check", "hiking", "--all", "--properties", LONG],
    ["graph", "hiking", "--trace", LONG, "-o", "x.svg"],
    ["recognize", "--domain", LONG, "--problem", LONG, "--goals", LONG],
    ["prove", "--recheck", LONG],
    ["export", "hiking", "-o", f"{LONG}.json"],
    ["export", "hiking", "-o", f"{LONG}/x.json"],
], ids=lambda argv: " ".join(argv[:3])[:40])
def test_a_name_too_long_anywhere_is_one_line(tmp_path, capsys, monkeypatch, argv):
    monkeypatch.chdir(tmp_path)
    one_line(capsys, argv)


def test_an_extends_too_long_is_one_line(tmp_path, capsys):
    case = tmp_path / "case"
    shutil.copytree(MEDICATION, case)
    (case / "scenario.toml").write_text(f'extends = "{LONG}"\n' + (case / "scenario.toml").read_text())
    assert "extends" in one_line(capsys, ["opps", case, "--state", "breakfast"])


# -- item 4: standard output that fails --------------------------------------------------------------
def _run(argv: list[str], **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "proactive_logic", *argv], capture_output=False, text=True,
                          stderr=subprocess.PIPE, timeout=300, **kwargs)


@pytest.mark.parametrize("argv", [["export", "medication", "-o", "-"], ["opps", "medication", "--state", "breakfast"],
                                  ["--version"], ["scenarios", "--json"]])
def test_a_full_standard_output_is_one_line_and_exit_2(argv):
    with open("/dev/full", "w") as full:
        done = _run(argv, stdout=full)
    assert done.returncode == 2, done.stderr
    assert done.stderr == "proactive: standard output: cannot write: No space left on device (nothing more was written)\n"


def test_a_file_size_limit_is_not_exit_0_with_truncated_json(tmp_path):
    # ulimit -f 1: the write that crosses 1 KB is short, the next one fails (EFBIG); it exited 0 before
    out = tmp_path / "medication.json"
    with open(out, "w") as target:
        done = _run(["export", "medication", "-o", "-"], stdout=target,
                    preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (1024, 1024)))
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and "File too large" in done.stderr, done.stderr
    with pytest.raises(ValueError):
        json.loads(out.read_text())          # what reached the file is not taken for the answer


def test_a_pipe_closed_before_the_first_write_is_one_line_and_exit_2():
    process = subprocess.Popen([sys.executable, "-m", "proactive_logic", "export", "medication", "-o", "-"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    process.stdout.close()                   # long before the command has started: its first write finds no reader
    err = process.stderr.read()
    assert process.wait(timeout=300) == 2
    assert err == "proactive: standard output: cannot write: Broken pipe (its reader closed it) (nothing more was written)\n"


def test_a_closed_pipe_is_one_line_and_exit_2():
    process = subprocess.Popen([sys.executable, "-m", "proactive_logic", "export", "hiking", "-o", "-"],  # 29 MB
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    process.stdout.read(10)
    process.stdout.close()                   # the reader goes away, as `| head -c 10` does
    err = process.stderr.read()
    assert process.wait(timeout=300) == 2
    assert err == "proactive: standard output: cannot write: Broken pipe (its reader closed it) (nothing more was written)\n"


def test_a_closed_standard_output_is_one_line_and_no_file_takes_its_place(tmp_path):
    out = tmp_path / "m.json"
    done = subprocess.run(f"{sys.executable} -m proactive_logic export medication -o {out} >&- && "
                          f"{sys.executable} -m proactive_logic opps medication --state breakfast >&-",
                          shell=True, stderr=subprocess.PIPE, text=True, timeout=300, cwd=tmp_path)
    assert done.returncode == 2 and "it was closed when the command started" in done.stderr, done.stderr
    assert json.loads(out.read_text())["format"] == "proactive-logic/explicit-system@1"


# -- item 5: every number bounded, refused at once -----------------------------------------------------
@pytest.mark.parametrize("argv, says", [
    (["prove", "--bound", "100000", "--scope", "bounded"], "at most 8"),
    (["prove", "-K", "10", "--scope", "bounded"], "at most 6"),
    (["sweep", "hiking", "--grid", "K=1..2", "--workers", "1000000"], "at most 64"),
    (["sweep", "hiking", "--grid", "K=0..10000", "--workers", "1"], "at most 1001"),
    (["sweep", "hiking", "--grid", "dirty_dishes=0..1:1000", "--grid", "e=0..1:1000"], "at most 10,000"),
    (["sweep", "hiking", "--grid", "dirty_dishes=0..1:" + "1" * 5001], "from 1 to 1000"),
    (["sweep", "hiking", "--grid", "K=0.." + "1" * 5001], "5,001 characters"),
    (["explain", "hiking", "--state", "s1.0", "-K", "10000", "--sensitivity"], "at most K = 100"),
    (["opps", "hiking", "-K", "1" * 5001], "5001 digits"),
    (["export", "hiking", "-o", "x.json", "--max-states", "100000000000"], "at most 10,000,000"),
    (["synthesize", "hiking", "--policy", "eqm", "--property", "G true", "--vary", "e", "--max-checks", "10000000"],
     "at most 100,000"),
    (["check", "hiking", "--policy", "eqm", "--property", "G true", "--solver-timeout", "1" * 400], "seconds"),
    (["recognize", "--domain", "breakfast/domain.pddl", "--problem", "breakfast/problem.pddl", "--goals",
      "breakfast/goals.txt", "--method", "cost-difference", "--beta", "1" * 5001], "characters"),
], ids=lambda v: " ".join(v)[:50] if isinstance(v, list) else v)
def test_an_unbounded_number_is_refused_at_once_with_its_limit(tmp_path, capsys, monkeypatch, argv, says):
    monkeypatch.chdir(tmp_path)
    started = time.perf_counter()
    err = one_line(capsys, argv)
    assert says in err
    assert time.perf_counter() - started < 60     # "at once": no work was done (generous: a loaded machine)


@pytest.mark.parametrize("target", ["/proc/x.json", "/sys/x.json", "/proc/self/x.json"])
def test_an_output_where_no_file_can_be_written_is_refused_before_the_work(capsys, monkeypatch, target):
    # the whole of hiking is 59,905 states (seconds to build): refused before, not after
    import proactive_logic.model.slice as slice_module

    def never(*args, **kwargs):
        raise AssertionError("the system was built before the output was checked")

    monkeypatch.setattr(slice_module, "reachable_system", never)
    assert "cannot write" in one_line(capsys, ["export", "hiking", "-o", target])


# -- item 9: memory --------------------------------------------------------------------------------------
def test_running_out_of_memory_is_one_line_saying_what_to_lower(capsys, monkeypatch):
    import proactive_logic.cli.systems as systems

    def exhausted(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(systems, "load_scenario", exhausted)
    err = one_line(capsys, ["export", "hiking", "-o", "-"], code=6)
    assert err.startswith("proactive: out of memory in export:") and "--slice" in err


def test_a_real_memory_limit_is_one_line_and_exit_6(tmp_path):
    # the whole of a generated home of 12 objects takes 12 GB (224 s) unlimited; under 1 GB of address space
    # the command starts (opps on hiking needs less than 400 MB) and then runs out
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from generate_scenario import generate

    home = generate(tmp_path / "home", 12)
    limit = 2**30
    out = tmp_path / "home.json"
    done = _run(["export", str(home), "--max-states", "10000000", "-o", str(out)], stdout=subprocess.DEVNULL,
                preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_AS, (limit, limit)))
    assert done.returncode == 6, done.stderr
    assert done.stderr.count("\n") == 1 and done.stderr.startswith("proactive: out of memory in export:"), done.stderr
    assert not out.exists() and not [p for p in tmp_path.iterdir() if p.name.startswith(".home.json")]


# -- item 10: the entry point, twice ---------------------------------------------------------------------
def test_the_entry_point_serves_every_call_of_a_process(capsys):
    for _ in range(3):
        assert main(["scenarios", "--json"]) == 0
        assert "hiking" in [e["name"] for e in json.loads(capsys.readouterr().out)["examples"]]
    import proactive_logic.cli as cli

    assert callable(cli.main) and cli.main(["--version"]) == 0
    assert capsys.readouterr().out.startswith("proactive-logic")
