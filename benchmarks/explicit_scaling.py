"""Reading a large explicit system and EqM at one state (issue 13), in one run:

    python benchmarks/explicit_scaling.py                     # 100,000 and 1,000,000 states
    python benchmarks/explicit_scaling.py --states 100000 --runs 3

For each size a layered system (benchmarks/eqm_scaling.py: branching 3, 20
action schemes, 10 layers, Des in hundredths) is written as explicit-system
JSON to a temporary directory (streamed, not timed); then, each in a fresh
child process, ``proactive opps FILE --state l0_0 -K 6 --json`` end to end
(CPU time and peak memory, from the child's rusage): the first time (the
whole file read and indexed, issue 34), then interleaved through the index
(the K-step cone) and with the cache off (the whole file read: the baseline);
and ``--all-states --json`` (every state at once, streamed).  Times are
medians of ``--runs`` with the range; every answer is compared.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def write_layered(path: Path, states: int, branching: int = 3, actions: int = 20, layers: int = 10,
                  lookahead: int = 6, seed: int = 0) -> None:
    """The layered system of eqm_scaling.layered_system (same draws), streamed to ``path``."""
    rng = random.Random(seed)
    width = max(1, states // layers)
    names = [[f"l{i}_{j}" for j in range(width)] for i in range(layers)]
    des_values = [f"{k / 100:.2f}".rstrip("0").rstrip(".") if k % 100 else str(k // 100) for k in range(101)]
    with path.open("w") as out:
        out.write('{"format": "proactive-logic/explicit-system@1",\n "states": {')
        first = True
        for layer in names:
            for n in layer:
                out.write(("" if first else ",") + f'\n  "{n}": {{"atoms": ["{n}"], "des": "{rng.choice(des_values)}"}}')
                first = False
        out.write('},\n "free_run": {')
        first = True
        for i in range(layers - 1):
            for n in names[i]:
                targets = rng.sample(names[i + 1], min(branching, width))
                out.write(("" if first else ",") + f'\n  "{n}": {json.dumps(sorted(targets))}')
                first = False
        out.write('},\n "actions": {')
        for a in range(actions):
            out.write(("" if a == 0 else ",") + f'\n  "a{a:02d}": {{')
            first = True
            for layer in names:
                for n in layer:
                    if rng.random() < 0.5:
                        targets = rng.sample(layer, min(rng.randint(1, 2), width))
                        out.write(("" if first else ",") + f'"{n}": {json.dumps(sorted(targets))}')
                        first = False
            out.write("}")
        out.write(f'}},\n "lookahead": {lookahead}}}\n')


def child(file: Path, argv: list[str], env: dict, keep: bool = True) -> dict:
    """One fresh ``proactive opps FILE ARGV``: its CPU time (user + system), wall time, peak memory
    (this child's own rusage) and answer (``keep=False``: its size only -- an answer of a gigabyte
    held here would be counted in every later child's peak, which Linux starts at its parent's)."""
    environment = dict(os.environ, PYTHONPATH=str(ROOT), **env)
    start = time.perf_counter()
    with tempfile.TemporaryFile() as out:
        proc = subprocess.Popen([sys.executable, "-m", "proactive_logic", "opps", str(file), *argv], stdout=out,
                                stderr=subprocess.DEVNULL, env=environment)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - start
        out.seek(0, 2)
        size = out.tell()
        out.seek(0)
        text = out.read() if keep else str(size)
    return {"cpu": usage.ru_utime + usage.ru_stime, "wall": wall, "rss_mb": usage.ru_maxrss / 1024,
            "rc": os.waitstatus_to_exitcode(status), "out": text}


def cell(values) -> str:
    return f"{statistics.median(values):.2f} ({min(values):.2f}-{max(values):.2f})"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--states", type=int, nargs="+", default=[100_000, 1_000_000])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--all-states-up-to", type=int, default=100_000, help="largest size asked --all-states")
    args = ap.parse_args(argv)
    one = ["--state", "l0_0", "--json"]
    print(f"proactive opps FILE, fresh process per run, CPU s medians of {args.runs} (range), peak MB")
    print("| states | file MB | question | CPU s | peak MB | / cone |")
    print("|---:|---:|---|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.states:
            path = Path(tmp) / f"layered-{n}.json"
            write_layered(path, n)
            size = path.stat().st_size / 1e6
            cache = Path(tmp) / f"cache-{n}"
            first = child(path, one, {"PROACTIVE_CACHE_DIR": str(cache)})          # reads it whole, indexes it
            whole, cone = [], []
            for _ in range(args.runs):                                              # interleaved
                whole.append(child(path, one, {"PROACTIVE_CACHE_DIR": "off"}))
                cone.append(child(path, one, {"PROACTIVE_CACHE_DIR": str(cache)}))
            answers = {json.loads(r["out"])["chosen"]["degree"] for r in [first, *whole, *cone]}
            assert len(answers) == 1 and all(r["rc"] == 0 for r in [first, *whole, *cone]), answers
            m = statistics.median(r["cpu"] for r in cone)
            rows = [("`--state l0_0`, the cone through the index", cone),
                    ("`--state l0_0`, the whole file (no cache: the baseline)", whole),
                    ("`--state l0_0`, the first time (the whole file read, then indexed)", [first])]
            if n <= args.all_states_up_to:
                rows.append(("`--all-states --json` (every state at once, streamed)",
                             [child(path, ["--all-states", "--json"], {"PROACTIVE_CACHE_DIR": str(cache)}, False)
                              for _ in range(args.runs)]))
            for what, runs in rows:
                print(f"| {n:,} | {size:.0f} | {what} | {cell([r['cpu'] for r in runs])} | "
                      f"{max(r['rss_mb'] for r in runs):.0f} | {statistics.median(r['cpu'] for r in runs) / m:.1f}x |",
                      flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
