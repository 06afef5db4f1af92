"""How fast a signal ends a command, idle and under load (issue 27, item 12).

    python benchmarks/signals.py [--runs 3] [--loads 0,2,8]

For each load (busy processes per core: ``yes > /dev/null``, started before the
runs and stopped after), each command below is started, given time to reach its
work (its ``main()`` has begun -- its SIGTERM handler is installed -- and then
the delay in the table), sent SIGINT (to its process group, as a terminal's
Ctrl-C is), and the seconds from the signal to its exit are recorded.  Also the
time a sweep takes to give up on a ``--scheduler`` that accepts connections and
never answers (from the command's start to its exit 3).  Each figure is the
median of ``--runs`` runs and the largest; docs/performance.md quotes them.

Commands: ``prove`` inside z3 and cvc5, ``recognize`` with a Fast Downward
process per goal, ``check --policy integrated`` (planning and EqM in the
process) on a generated 20-object home, ``sweep`` on the embedded Dask cluster.
"""

from __future__ import annotations

import argparse
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))

from conftest import handlers_installed  # noqa: E402
from generate_scenario import generate  # noqa: E402


def commands(work: Path) -> dict[str, tuple[list[str], float]]:
    data = ROOT / "tests" / "data" / "ipc" / "logistics"
    places = ["c1-l1", "c1-a", "c2-l1", "c2-a"]
    goals = work / "goals.txt"
    goals.write_text("".join(f"(and (at p1 {a}) (at p2 {b}))\n" for a in places for b in places))
    home = generate(work / "home20", 20)          # over a minute of planning and EqM: longer than the delay
    return {
        "prove (z3, cvc5)": (["prove", "--scope", "bounded", "--theorem", "equilibrium-monotone-in-K", "--bound", "4",
                              "-K", "6"], 3.0),
        "recognize (Fast Downward)": (["recognize", "--domain", str(data / "domain.pddl"), "--problem",
                                       str(data / "problem.pddl"), "--goals", str(goals), "--planner",
                                       "fast-downward-opt"], 3.0),
        "check integrated (20 objects)": (["check", str(home), "--policy", "integrated", "--property", "G des >= 0"],
                                          3.0),
        "sweep (embedded Dask)": (["sweep", "hiking", "--grid", "dirty_dishes=0..1:1000", "--grid", "K=0..3",
                                   "--workers", "2"], 8.0),
    }


def interrupted(argv: list[str], delay: float, cwd: Path) -> float:
    process = subprocess.Popen([sys.executable, "-m", "proactive_logic", *argv], stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True, cwd=cwd, start_new_session=True,
                               env=dict(os.environ, PROACTIVE_CACHE_DIR="off"),
                               # a job started in the background inherits SIGINT ignored: a terminal's disposition
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    handlers_installed(process.pid)
    time.sleep(delay)
    if process.poll() is not None:
        raise SystemExit(f"{argv[0]} ended before the signal")
    sent = time.perf_counter()
    os.killpg(process.pid, signal.SIGINT)
    _, err = process.communicate(timeout=900)
    seconds = time.perf_counter() - sent
    if process.returncode != 130 or err != "proactive: interrupted\n":
        raise SystemExit(f"{argv[0]}: exit {process.returncode}, expected 130 and one line; stderr:\n{err}")
    return seconds


def silent_scheduler() -> tuple[str, socket.socket]:
    """An endpoint that accepts connections and never answers."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(16)
    held: list = []

    def accept() -> None:
        while True:
            try:
                held.append(server.accept())
            except OSError:
                return

    threading.Thread(target=accept, daemon=True).start()
    return f"tcp://127.0.0.1:{server.getsockname()[1]}", server


def gives_up(address: str, cwd: Path) -> float:
    started = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "proactive_logic", "sweep", "hiking", "--grid", "K=1..2",
                           "--scheduler", address], capture_output=True, text=True, cwd=cwd, timeout=900)
    if done.returncode != 3:
        raise SystemExit(f"--scheduler: exit {done.returncode}, expected 3: {done.stderr}")
    return time.perf_counter() - started


def load(per_core: int) -> list[subprocess.Popen]:
    return [subprocess.Popen(["yes"], stdout=subprocess.DEVNULL) for _ in range(per_core * (os.cpu_count() or 1))]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--loads", default="0,2,8", help="busy processes per core, comma-separated")
    args = ap.parse_args()
    loads = [int(x) for x in args.loads.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        table = commands(work)
        address, server = silent_scheduler()
        rows = []
        for per_core in loads:
            busy = load(per_core)
            try:
                time.sleep(1)
                for name, (argv, delay) in table.items():
                    xs = [interrupted(argv, delay, work) for _ in range(args.runs)]
                    rows.append((per_core, name, statistics.median(xs), max(xs)))
                    print(f"RESULT load={per_core}/core {name}: median {rows[-1][2]:.2f} s, max {rows[-1][3]:.2f} s",
                          flush=True)
                xs = [gives_up(address, work) for _ in range(args.runs)]
                rows.append((per_core, "sweep --scheduler (silent endpoint), from the start", statistics.median(xs),
                             max(xs)))
                print(f"RESULT load={per_core}/core {rows[-1][1]}: median {rows[-1][2]:.2f} s, max {rows[-1][3]:.2f} s",
                      flush=True)
            finally:
                for p in busy:
                    p.kill()
                    p.wait()
        server.close()
    print(f"\n| busy processes per core | command | signal to exit, median of {args.runs} | largest |")
    print("|---|---|---|---|")
    for per_core, name, median, largest in rows:
        print(f"| {per_core} | {name} | {median:.2f} s | {largest:.2f} s |")


if __name__ == "__main__":
    main()
