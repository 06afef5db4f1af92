"""Sweeps sized to the work (sweeps/executors.py, issue 34): every executor gives the same cells,
auto decides by the estimated work against the thresholds (never by the machine's speed here: the
thresholds are set to the ends), workers report their CPU and memory, and a pool worker that dies
fails its own cell only."""

from __future__ import annotations

import json
import os

import pytest

from proactive_logic.cli import main
from proactive_logic.sweeps import executors

GRID = ["sweep", "hiking", "--grid", "dirty_dishes=0..1:3", "--grid", "K=1..2", "--policy", "eqm",
        "--property", "G des >= 0", "--json"]


def sweep_json(capsys, *extra) -> dict:
    assert main([*GRID, *extra]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("executor", ["in-process", "pool", "dask"])
def test_every_executor_gives_the_cells_of_the_others(capsys, executor):
    base = sweep_json(capsys, "--executor", "in-process")
    doc = sweep_json(capsys, "--executor", executor)
    assert doc["cells"] == base["cells"] and doc["executor"] == executor
    assert doc["worker_usage"] and len(doc["worker_usage"]) <= max(1, doc["workers"])
    assert all(u["cpu_seconds"] >= 0 and u["max_rss_mb"] > 0 for u in doc["worker_usage"])


@pytest.mark.parametrize("pool, dask, chosen", [(float("inf"), float("inf"), "in-process"),
                                                (0.0, float("inf"), "pool"), (0.0, 0.0, "dask")])
def test_auto_chooses_by_the_estimated_work(capsys, monkeypatch, pool, dask, chosen):
    monkeypatch.setattr(executors, "POOL_SECONDS", pool)
    monkeypatch.setattr(executors, "DASK_SECONDS", dask)
    doc = sweep_json(capsys)
    assert doc["executor"] == chosen and doc["failed"] == 0 and len(doc["cells"]) == 8


def test_workers_or_a_scheduler_mean_dask(capsys):
    assert sweep_json(capsys, "--workers", "1")["executor"] == "dask"


def dies_at_three(n: int) -> int:
    if n == 3:
        os._exit(9)
    return n * n


def test_a_pool_worker_that_dies_fails_its_own_cell_only():
    ran, way, usage = executors.run(dies_at_three, [(n,) for n in range(8)], executor="pool")
    assert way == "pool" and [r for i, r in enumerate(ran.results) if i != 3] == [n * n for n in range(8) if n != 3]
    assert isinstance(ran.results[3], executors.Crashed) and "died" in ran.results[3].problem
