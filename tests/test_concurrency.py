"""Many at once: several `proactive run --mode hirr` processes in one working
directory give each the answer of a run alone (no planner file is shared)."""

import json
import subprocess
import sys

import pytest

from conftest import HIKING
from proactive_logic.cli import main


def command(planner: str) -> list[str]:
    return [sys.executable, "-m", "proactive_logic", "run", str(HIKING), "--mode", "hirr", "--json", "--planner", planner]


@pytest.mark.parametrize("planner, at_once", [("fast-downward-opt", 3), ("in-process", 2)])
def test_concurrent_runs_in_one_directory_agree_with_a_run_alone(tmp_path, monkeypatch, capsys, planner, at_once):
    monkeypatch.chdir(tmp_path)
    # the run alone, in this process, with the in-process planner: its answer is Fast Downward's
    # (test_planning checks every plan cost on hiking against it), in a tenth of the time
    assert main(command("in-process")[3:]) == 0
    expected = json.loads(capsys.readouterr().out)
    assert expected["steps"][1]["intention"]["goal"] == "hiking"
    processes = [subprocess.Popen(command(planner), cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for _ in range(at_once)]
    for process in processes:
        out, err = process.communicate(timeout=600)
        assert process.returncode == 0, err
        assert json.loads(out) == expected
    assert not any(tmp_path.iterdir()), "a planner left files in the working directory"
