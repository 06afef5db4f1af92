"""The unbounded proof layer against the bounded sweep (issue 15), in one run:

    python benchmarks/unbounded_proofs.py            # 3 runs of each
    python benchmarks/unbounded_proofs.py --runs 5

Each run is a fresh ``proactive prove --scope unbounded --json`` (every
theorem for every finite system, z3 and cvc5) and, as the baseline, a fresh
``proactive prove --scope bounded --json`` (every system of up to 4 states,
K <= 3), each in a temporary directory.  Reported: the median wall time of
each with its range, the ratio of the medians, and the unbounded set's
slowest theorem; both must end with every outcome as expected.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time


def run(scope: str) -> tuple[float, dict]:
    with tempfile.TemporaryDirectory() as directory:
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "proactive_logic", "prove", "--scope", scope, "--json",
                               "--output-dir", directory], capture_output=True, text=True, cwd=directory)
        seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"prove --scope {scope} exited {done.returncode}: {done.stderr.strip()[-300:]}")
    return seconds, json.loads(done.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    times: dict[str, list[float]] = {"unbounded": [], "bounded": []}
    slowest = None
    for _ in range(args.runs):
        for scope in times:
            seconds, report = run(scope)
            times[scope].append(seconds)
            assert report["all_as_expected"], scope
            if scope == "unbounded":
                slowest = max(report["theorems"], key=lambda t: t["seconds"])
    for scope, values in times.items():
        print(f"{scope:9}  median {statistics.median(values):6.1f} s  range {min(values):.1f}-{max(values):.1f} s"
              f"  ({len(values)} runs)")
    ratio = statistics.median(times["bounded"]) / statistics.median(times["unbounded"])
    print(f"bounded / unbounded: {ratio:.1f}x; slowest unbounded theorem: {slowest['theorem']} ({slowest['seconds']} s)")


if __name__ == "__main__":
    main()
