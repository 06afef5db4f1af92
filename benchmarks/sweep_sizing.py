"""Sweeps sized to the work (issue 34): a 24-cell sweep by every executor, in one run.

    python benchmarks/sweep_sizing.py [--repeat 3]

Two grids of 24 cells: *light*, hiking's closed loop under EqM (``--property
"G des >= 0"``, a few milliseconds a cell), and *heavy*, the same on the
generated 20-object home (benchmarks/generate_scenario.py, 8,339 states a cell,
a tenth of a second or more a cell).  Each is
run as the command runs it, in a fresh process, by ``--executor auto``,
``in-process``, ``pool`` and ``dask`` (the embedded cluster), interleaved;
prints the median and spread (min-max) of the wall time over ``--repeat``
runs, the ratio of each to the best of in-process and Dask, the executor auto
chose, and checks that every executor gives the same cells.  The issue's
target: auto within 1.5x of the best of in-process and Dask.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
GRIDS = {
    "light": ["--grid", "dirty_dishes=0..1:7", "--grid", "K=0..2", "--policy", "eqm", "--property", "G des >= 0"],
    "heavy": ["--grid", "dirty_dishes=0..1:7", "--grid", "K=0..2", "--policy", "eqm", "--property", "G des >= 0"],
}
EXECUTORS = ("auto", "in-process", "pool", "dask")


def once(scenario: str, grid: list[str], executor: str) -> tuple[float, dict]:
    argv = [sys.executable, "-m", "proactive_logic", "sweep", scenario, *grid, "--executor", executor, "--json"]
    start = time.perf_counter()
    done = subprocess.run(argv, capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    seconds = time.perf_counter() - start
    assert done.returncode == 0, done.stderr
    return seconds, json.loads(done.stdout)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from generate_scenario import generate
    home = generate(Path(tempfile.mkdtemp(prefix="sweep-sizing-")) / "g20", 20)
    print("| grid | executor | wall, median (range) | / best of in-process and Dask | chosen |")
    print("|---|---|---:|---:|---|")
    for name, grid in GRIDS.items():
        scenario = "hiking" if name == "light" else str(home)
        times: dict[str, list[float]] = {e: [] for e in EXECUTORS}
        cells, chosen = {}, set()
        for _ in range(args.repeat):
            for e in EXECUTORS:
                seconds, doc = once(scenario, grid, e)
                times[e].append(seconds)
                cells[e] = doc["cells"]
                if e == "auto":
                    chosen.add(doc["executor"])
        assert all(c == cells["auto"] for c in cells.values()), "the executors disagree"
        best = min(statistics.median(times["in-process"]), statistics.median(times["dask"]))
        for e in EXECUTORS:
            m = statistics.median(times[e])
            print(f"| {name} | {e} | {m:.2f} s ({min(times[e]):.2f}-{max(times[e]):.2f}) | {m / best:.2f}x | "
                  f"{', '.join(sorted(chosen)) if e == 'auto' else ''} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
