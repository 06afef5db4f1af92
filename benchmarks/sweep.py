"""Time of ``proactive sweep`` with 1 and 2 workers on the same grid, against
the cells computed one after the other in this process (the baseline, no
Dask, in the same run): the choices of the integrated mode on hiking's
observed run, and a property's verdicts.

    python benchmarks/sweep.py [--repeat 3] [--steps 40] [--workers 1,2]

Each sweep is timed whole, as the command runs it -- the embedded
LocalCluster started, the cells run, the cluster closed -- from a fresh
cluster each time, the settings interleaved (a machine busy with other
work slows them alike); prints the median and spread (min-max) over ``--repeat``
runs, the ratio of each median to the baseline's, and checks that every
setting gives the same table.  The one-cell sweep is what the cluster costs:
starting it (its workers importing the package and loading the scenario)
and stopping it.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from proactive_logic.sweeps.cells import Question, _result, axes_of, cells_of, sweep, sweep_cell  # noqa: E402
from proactive_logic.scenario.loading import load  # noqa: E402
from proactive_logic.vocabulary import PolicyName  # noqa: E402

WARNED = "!(!did(warn) U (outside(user) & current_weather(hail)))"


def in_process(question: Question, axes) -> list[dict]:
    return [_result(sweep_cell(question, cell.values)) for cell in cells_of(axes)]


def spread(values: list[float]) -> str:
    return f"{statistics.median(values):7.2f} ({min(values):.2f}-{max(values):.2f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--steps", type=int, default=40, help="dirty_dishes=0..1:STEPS (default 40: 164 cells)")
    parser.add_argument("--workers", default="1,2")
    args = parser.parse_args()
    loaded = load(ROOT / "examples" / "hiking")
    source = loaded.scenario.file
    grids = [("one cell", None, ["K=2"]),
             ("run, integrated", None, [f"dirty_dishes=0..1:{args.steps}", "K=0..3"]),
             ("check, integrated", WARNED, [f"dirty_dishes=0..1:{args.steps}", "K=0..3"])]
    busy = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"hiking; {os.cpu_count()} cores, load {busy:.1f} at the start; medians of {args.repeat} runs, "
          f"(min-max) in s; ratio: to the baseline")
    print(f"{'sweep':<18} {'cells':>5} {'how':<16} {'seconds':>20} {'ratio':>6}")
    for name, formula, texts in grids:
        axes = axes_of(loaded, texts)
        cells = len(cells_of(axes))

        def question(tag: str) -> Question:
            return Question(source, PolicyName.INTEGRATED, formula, "s0" if formula else None,
                            token=f"{tag}-{time.perf_counter_ns()}")  # a fresh cache each run

        counts = [int(w) for w in args.workers.split(",")]
        runs = {"in process": lambda: in_process(question("base"), axes)}
        runs.update({f"{w} worker" + "s" * (w > 1): (lambda w=w: sweep(loaded, question(f"w{w}"), axes, w).results)
                     for w in counts})
        seconds: dict[str, list[float]] = {how: [] for how in runs}
        tables = {}
        for _ in range(args.repeat):  # interleaved: a machine busy with other work slows every setting alike
            for how, run in runs.items():
                start = time.perf_counter()
                tables[how] = run()
                seconds[how].append(time.perf_counter() - start)
        base = statistics.median(seconds["in process"])
        for n, (how, values) in enumerate(seconds.items()):
            assert tables[how] == tables["in process"], f"{how}: another table"
            print(f"{name if n == 0 else '':<18} {cells if n == 0 else '':>5} {how:<16} {spread(values):>20} "
                  f"{statistics.median(values) / base:>6.2f}")


if __name__ == "__main__":
    main()
