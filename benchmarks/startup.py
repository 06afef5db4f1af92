"""Start-up: the CPU time of commands that do little, against a bare Python and
against importing the solvers, in the same run (issue 34's item 3).

    python benchmarks/startup.py [--repeat 5]

Each command runs in a fresh process, the commands interleaved (a machine busy
with other work slows them alike); the CPU time is the child's user + system
time (``resource.getrusage``), so the figures hold on a shared machine.  Prints
the median and the spread (min-max) over ``--repeat`` runs of each, and the
ratio of each median to a bare Python's.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

COMMANDS = {
    "python -c pass (baseline)": [sys.executable, "-c", "pass"],
    "python -c 'import z3, clingo'": [sys.executable, "-c", "import z3, clingo"],
    "proactive --version": [sys.executable, "-m", "proactive_logic", "--version"],
    "proactive check --help": [sys.executable, "-m", "proactive_logic", "check", "--help"],
    "proactive opps hiking": [sys.executable, "-m", "proactive_logic", "opps", "hiking"],
}


def cpu_seconds(argv: list[str]) -> float:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, cwd=ROOT,
                   env={**os.environ, "PYTHONPATH": str(ROOT)})
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    times: dict[str, list[float]] = {name: [] for name in COMMANDS}
    for name, argv in COMMANDS.items():   # one warm-up each: the bytecode caches written
        cpu_seconds(argv)
    for _ in range(args.repeat):
        for name, argv in COMMANDS.items():
            times[name].append(cpu_seconds(argv))
    base = statistics.median(times["python -c pass (baseline)"])
    print(f"| command | CPU, median of {args.repeat} (min-max) | / bare Python |")
    print("|---|---:|---:|")
    for name, ts in times.items():
        m = statistics.median(ts)
        print(f"| `{name}` | {m:.2f} s ({min(ts):.2f}-{max(ts):.2f}) | {m / base:.1f}× |")


if __name__ == "__main__":
    main()
