"""Size and time of ``proactive export``: the whole system (the default) and
the slice (``--slice``), each end to end in a fresh process, and the time to
read the whole file back (``opps FILE --state S --json``).

    python benchmarks/export.py [--repeat 3] [SCENARIO ...]   (default: hiking medication)

Prints, per scenario, the states and bytes written and the median and
spread (min-max) over ``--repeat`` runs of the wall time, with the largest
peak memory (RSS) of the runs.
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


def run(argv: list[str]) -> tuple[float, int]:
    """Wall time (s) and peak RSS (MB) of ``python -m proactive_logic ARGV`` in a fresh process."""
    with tempfile.TemporaryFile() as err:
        start = time.perf_counter()
        child = subprocess.Popen([sys.executable, "-m", "proactive_logic", *argv], stdout=subprocess.DEVNULL,
                                 stderr=err)
        _, status, usage = os.wait4(child.pid, 0)
        wall = time.perf_counter() - start
        child.returncode = os.waitstatus_to_exitcode(status)
        if child.returncode != 0:
            err.seek(0)
            raise SystemExit(f"{' '.join(argv)}: exit {child.returncode}: {err.read().decode().strip()}")
    return wall, usage.ru_maxrss // 1024


def spread(values: list[float]) -> str:
    return f"{statistics.median(values):.2f} s ({min(values):.2f}-{max(values):.2f})"


def measure(argv: list[str], repeat: int) -> tuple[list[float], int]:
    walls, peak = [], 0
    for _ in range(repeat):
        wall, rss = run(argv)
        walls.append(wall)
        peak = max(peak, rss)
    return walls, peak


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("scenarios", nargs="*", default=["hiking", "medication"])
    args = parser.parse_args()
    print(f"medians of {args.repeat} runs, (min-max); the largest peak RSS of the runs")
    print(f"{'scenario':<12} {'what':<22} {'states':>8} {'bytes':>12} {'time':>22} {'peak':>8}")
    with tempfile.TemporaryDirectory() as tmp:
        for scenario in args.scenarios:
            for what, extra in (("export", []), ("export --slice", ["--slice"])):
                out = Path(tmp) / f"{scenario}{'-slice' if extra else ''}.json"
                walls, peak = measure(["export", scenario, *extra, "-o", str(out)], args.repeat)
                data = json.loads(out.read_bytes())
                print(f"{scenario:<12} {what:<22} {len(data['states']):>8,} {out.stat().st_size:>12,} "
                      f"{spread(walls):>22} {peak:>5} MB")
            whole = Path(tmp) / f"{scenario}.json"
            first = next(iter(json.loads(whole.read_bytes())["states"]))
            walls, peak = measure(["opps", str(whole), "--state", first, "--json"], args.repeat)
            print(f"{scenario:<12} {'opps FILE --state ' + first:<22} {'':>8} {'':>12} {spread(walls):>22} {peak:>5} MB")


if __name__ == "__main__":
    main()
