"""Issue 13's scale targets, each against its baseline in the same run:

1. ``check --policy eqm --property P`` on generated hiking-like scenarios
   (benchmarks/generate_scenario.py, N = 10, 20, 40 objects): the default
   engine (vector) beside ``--engine reference`` and beside the toolkit as it
   was before issue 13 (``--baseline-rev``, extracted with ``git archive``
   into a temporary directory), wall time and peak memory of a fresh process;
2. ``opps --state s0`` with ``--engine asp --asp-encoding factored`` beside
   ``--engine reference`` on the same scenarios (N = 10, 20);
3. start-up: each command on ``examples/hiking`` beside the same command on
   its exported JSON (``export --slice`` for the questions at the named
   states, the whole export for the closed loop), and ``proactive run`` (all modes) beside the baseline
   revision; the scenario with the PDDL cache warm (a first run fills it,
   not timed) and off (``PROACTIVE_CACHE_DIR=off``).

Every figure is the median of ``--runs`` fresh processes with the range;
ratios are of medians.  A run past ``--cap`` seconds is killed and reported.

    python benchmarks/scale.py                  # all sections, --runs 3
    python benchmarks/scale.py --sections 3 --runs 5
"""

from __future__ import annotations

import argparse
import os
import shlex
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
from generate_scenario import generate  # noqa: E402

HIKING = ROOT / "examples" / "hiking"
PROPERTY = "G (outside(user) & current_weather(hail) -> warned(user))"


def run(argv: list[str], cap: float, env: dict | None = None, source: Path = ROOT) -> dict | None:
    """One fresh ``python -m proactive_logic ARGV`` with the package at ``source``:
    wall seconds, peak MB and exit code; ``None`` past the cap."""
    environment = dict(os.environ, PYTHONPATH=str(source), **(env or {}))
    start = time.perf_counter()
    # run from a directory of its own: ``-m`` puts the working directory first on sys.path
    proc = subprocess.Popen([sys.executable, "-m", "proactive_logic", *argv], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, env=environment, start_new_session=True, cwd=tempfile.gettempdir())
    deadline = start + cap
    while True:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        if time.perf_counter() > deadline:
            os.killpg(proc.pid, 9)
            os.wait4(proc.pid, 0)
            return None
        time.sleep(0.02)
    wall = time.perf_counter() - start
    out = proc.stdout.read().decode() if proc.stdout else ""
    return {"wall": wall, "mb": usage.ru_maxrss / 1024, "exit": os.waitstatus_to_exitcode(status), "out": out}


def measure(argv, runs, cap, env=None, source=ROOT, expect=(0, 1)):
    """``runs`` runs; a run that exits with a code outside ``expect`` stops the benchmark."""
    results = []
    for _ in range(runs):
        r = run(argv, cap, env, source)
        if r is None:
            return results, True
        if r["exit"] not in expect:
            raise SystemExit(f"{shlex.join(argv)} exited with {r['exit']}")
        results.append(r)
    return results, False


def cell(results, over) -> str:
    if not results:
        return f"did not finish in {over:g} s"
    walls = [r["wall"] for r in results]
    return f"{statistics.median(walls):.2f} s ({min(walls):.2f}-{max(walls):.2f}), {max(r['mb'] for r in results):.0f} MB"


def ratio(slow, fast) -> str:
    if not slow or not fast:
        return ""
    return f"{statistics.median(r['wall'] for r in slow) / statistics.median(r['wall'] for r in fast):.1f}x"


def baseline_tree(rev: str, tmp: Path) -> Path | None:
    target = tmp / "baseline"
    target.mkdir()
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev], capture_output=True)
    if archive.returncode != 0:
        return None
    subprocess.run(["tar", "-x", "-C", str(target)], input=archive.stdout, check=True)
    return target


def section_check(args, tmp, base):
    print(f"\n1. check --policy eqm --property {PROPERTY!r}, medians of {args.runs}")
    for n in args.objects:
        directory = generate(tmp / f"g{n}", n)
        argv = ["check", str(directory), "--policy", "eqm", "--property", PROPERTY]
        now, over = measure(argv, args.runs, args.cap)
        print(f"  N = {n:>2}  vector (default)      {cell(now, args.cap)}", flush=True)
        if n <= 20:
            ref, _ = measure(argv + ["--engine", "reference"], args.runs, args.cap)
            print(f"  N = {n:>2}  --engine reference    {cell(ref, args.cap)}   reference/vector {ratio(ref, now)}", flush=True)
        if base is not None and n <= 20:
            old, _ = measure(argv, args.runs, args.cap, source=base)
            print(f"  N = {n:>2}  before issue 13       {cell(old, args.cap)}   before/now {ratio(old, now)}", flush=True)
        if now:
            print(f"          {now[-1]['out'].strip().splitlines()[-1].strip()[:150]}")


def section_factored(args, tmp):
    print(f"\n2. opps --state s0, factored ASP beside the reference engine, medians of {args.runs}")
    for n in [n for n in args.objects if n <= 20]:
        directory = generate(tmp / f"f{n}", n)
        argv = ["opps", str(directory), "--state", "s0", "--json"]
        ref, _ = measure(argv, args.runs, args.cap)
        asp, _ = measure(argv + ["--engine", "asp", "--asp-encoding", "factored"], args.runs, args.cap)
        print(f"  N = {n:>2}  reference {cell(ref, args.cap)}   factored {cell(asp, args.cap)}   factored/reference {ratio(asp, ref)}",
              flush=True)


def section_startup(args, tmp, base):
    print(f"\n3. start-up, medians of {args.runs}")
    # the questions at the named states against the slice made for them; the closed loop against the
    # whole export (a loop leaves any slice, and is refused there)
    sliced, whole = tmp / "hiking-slice.json", tmp / "hiking.json"
    for target, extra in ((sliced, ["--slice"]), (whole, [])):
        subprocess.run([sys.executable, "-m", "proactive_logic", "export", str(HIKING), *extra, "-o", str(target)],
                       env=dict(os.environ, PYTHONPATH=str(ROOT)), check=True, capture_output=True)
    cache = {"PROACTIVE_CACHE_DIR": str(tmp / "cache")}
    pairs = [
        ("opps --state s2.0", ["opps", "{}", "--state", "s2.0"]),
        ("opps --all-states", ["opps", "{}", "--all-states"]),
        ("crosscheck --engines reference", ["crosscheck", "{}", "--engines", "reference"]),
        ("check --policy eqm", ["check", "{}", "--policy", "eqm", "--state", "s0", "--property", PROPERTY]),
        ("check --policy none", ["check", "{}", "--policy", "none", "--state", "s0", "--property", "G des >= 0"]),
    ]
    run(["opps", str(HIKING), "--state", "s0"], args.cap, cache)      # fills the cache
    for label, template in pairs:
        scenario = [str(HIKING) if a == "{}" else a for a in template]
        exported = whole if template[0] == "check" else sliced
        explicit = [str(exported) if a == "{}" else a for a in template]
        a, _ = measure(scenario, args.runs, args.cap, cache)
        c, _ = measure(scenario, args.runs, args.cap, {"PROACTIVE_CACHE_DIR": "off"})
        b, _ = measure(explicit, args.runs, args.cap, cache)
        print(f"  {label:<32} scenario {cell(a, args.cap)}   cache off {cell(c, args.cap)}   JSON {cell(b, args.cap)}   "
              f"scenario/JSON {ratio(a, b)}, cache off {ratio(c, b)}", flush=True)
    warm, _ = measure(["run"], args.runs, args.cap, cache)
    cold, _ = measure(["run"], args.runs, args.cap, {"PROACTIVE_CACHE_DIR": "off"})
    print(f"  run (all modes), cache warm       {cell(warm, args.cap)}")
    print(f"  run (all modes), cache off        {cell(cold, args.cap)}")
    if base is not None:
        old, _ = measure(["run"], args.runs, args.cap, source=base)
        print(f"  run (all modes), before issue 13  {cell(old, args.cap)}   before/warm {ratio(old, warm)}   "
              f"before/off {ratio(old, cold)}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sections", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--objects", type=int, nargs="+", default=[10, 20, 40])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--cap", type=float, default=300.0)
    ap.add_argument("--baseline-rev", default="8e04968", help="the toolkit before issue 13 (a git revision)")
    args = ap.parse_args(argv)
    load = os.getloadavg()
    print(f"{os.cpu_count()} cores, load average {load[0]:.2f}; {shlex.join(sys.argv)}")
    with tempfile.TemporaryDirectory() as name:
        tmp = Path(name)
        base = baseline_tree(args.baseline_rev, tmp) if args.baseline_rev else None
        if 1 in args.sections:
            section_check(args, tmp, base)
        if 2 in args.sections:
            section_factored(args, tmp)
        if 3 in args.sections:
            section_startup(args, tmp, base)
    return 0


if __name__ == "__main__":
    sys.exit(main())
