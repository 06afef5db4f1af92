"""Many at once: several `proactive run --mode hirr` processes in one working
directory give each the answer of a run alone (no planner file is shared)."""

import json
import subprocess
import sys

import pytest

from conftest import HIKING


def command(planner: str) -> list[str]:
    return [sys.executable, "-m", "proactive_logic", "run", str(HIKING), "--mode", "hirr", "--json", "--planner", planner]


@pytest.mark.parametrize("planner", ["fast-downward-opt", "in-process"])
def test_concurrent_runs_in_one_directory_agree_with_a_run_alone(tmp_path, planner):
    alone = subprocess.run(command(planner), cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert alone.returncode == 0, alone.stderr
    expected = json.loads(alone.stdout)
    assert expected["steps"][1]["intention"]["goal"] == "hiking"
    processes = [subprocess.Popen(command(planner), cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for _ in range(4)]
    for process in processes:
        out, err = process.communicate(timeout=600)
        assert process.returncode == 0, err
        assert json.loads(out) == expected
    assert not any(tmp_path.iterdir()), "a planner left files in the working directory"
