"""The closed-loop check on generated homes of 20, 40 and 80 objects (issue 34), in one run.

    python benchmarks/streaming_check.py [--objects 20 40 80] [--repeat 3] [--asp-up-to 40]

For each home (benchmarks/generate_scenario.py) ``proactive check --policy eqm``
in a fresh process, CPU time (user + system, the child's rusage: it holds on a
shared machine) and peak memory, for two properties: one that holds (``G des
>= 0``: the whole loop is explored) and the issue's, which is violated at the
loop's end (``G (outside(user) & current_weather(hail) -> warned(user))``).
The default checker (the explicit one, on the fly) beside ``--checker asp``
(clingo over the explored loop: the default before issue 34) up to
``--asp-up-to`` objects; both verdicts are compared.  Medians of ``--repeat``
runs, interleaved, with the range; the time per decision state.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
from generate_scenario import generate  # noqa: E402

PROPERTIES = {"holds": "G des >= 0", "violated": "G (outside(user) & current_weather(hail) -> warned(user))"}


def once(home: Path, formula: str, checker: str | None) -> tuple[float, float, dict]:
    argv = [sys.executable, "-m", "proactive_logic", "check", str(home), "--policy", "eqm", "--property", formula,
            "--json", *(["--checker", checker] if checker else [])]
    with tempfile.TemporaryFile() as out:
        proc = subprocess.Popen(argv, stdout=out, stderr=subprocess.DEVNULL, env={**os.environ, "PYTHONPATH": str(ROOT)})
        _, status, usage = os.wait4(proc.pid, 0)      # this child's own CPU time and peak memory
        proc.returncode = os.waitstatus_to_exitcode(status)
        assert proc.returncode in (0, 1), proc.returncode
        out.seek(0)
        doc = json.loads(out.read())
    return usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024, doc


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--objects", type=int, nargs="+", default=[20, 40, 80])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--asp-up-to", type=int, default=40)
    args = ap.parse_args(argv)
    print("| objects | property | checker | decision states | CPU, median (range) | peak MB | µs a state | asp / default |")
    print("|---:|---|---|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.objects:
            home = generate(Path(tmp) / f"g{n}", n)
            for word, formula in PROPERTIES.items():
                checkers = [None] + (["asp"] if n <= args.asp_up_to else [])
                runs: dict = {c: [] for c in checkers}
                for _ in range(args.repeat):
                    for c in checkers:
                        runs[c].append(once(home, formula, c))
                verdicts = {r[2]["verdict"] for rs in runs.values() for r in rs}
                assert verdicts == {word}, (n, word, verdicts)
                medians = {c: statistics.median(r[0] for r in rs) for c, rs in runs.items()}
                for c, rs in runs.items():
                    cpu = [r[0] for r in rs]
                    states = rs[0][2]["decision_states"]
                    ratio = f"{medians['asp'] / medians[None]:.1f}x" if c == "asp" else ""
                    print(f"| {n} | {word} | {c or 'default (' + rs[0][2]['checker'] + ')'} | {states:,} | "
                          f"{statistics.median(cpu):.2f} s ({min(cpu):.2f}-{max(cpu):.2f}) | "
                          f"{max(r[1] for r in rs):.0f} | {1e6 * statistics.median(cpu) / states:.0f} | {ratio} |",
                          flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
