"""Goal recognition on a benchmark in the public dataset's layout (issue 29).

    python benchmarks/goal_recognition.py DATASET_DIR [--methods landmark,cost-difference]
        [--deadline 10] [--sample N] [--seed S] [--levels 10,50] [--jobs 1] [--json results.json]
        [--markdown table.md]

DATASET_DIR holds instances as the public goal-recognition benchmark of
Pereira, Pereira and Meneguzzi (pucrs-automated-planning/goal-plan-recognition-dataset)
ships them: one ``.tar.bz2`` per instance, anywhere below DATASET_DIR, each
with ``domain.pddl``, ``template.pddl`` (the problem, its goal the
placeholder ``<HYPOTHESIS>``), ``hyps.dat`` (the candidate goals, one per
line, atoms separated by commas), ``obs.dat`` (the observed actions) and
``real_hyp.dat`` (the true goal).  They are read directly: each member is
extracted by name alone (no path in the archive is followed, nothing in it is
run) into a private temporary directory, the placeholder is replaced by the
first candidate goal (``recognize`` ignores the problem's goal), a
candidate listed twice is kept once (``recognize`` refuses a goals file
that repeats a goal; the benchmark's blocks-world p03 does), and
``proactive recognize`` is run on the files as a user would run it, one
process per instance and method, with ``--deadline``.  The domain of an
instance is its first directory below DATASET_DIR; its observability level
its directory's name when that is a number (``logistics/30/``), else the
number in its name (``..._30_2.tar.bz2``: 30 %; ``..._full.tar.bz2``: 100).

Scored as the field scores it (Wilken et al., ECAI 2024): an instance counts
``1/k`` when the true goal is among the ``k`` goals returned as most likely,
0 when it is not or the run failed; accuracy is the mean over every
instance; spread the mean ``k`` over the answered ones.  "answered": exit 0.
"exact": a cost-difference answer with every cost exact.  Times are wall
clock of the whole command (Python's start included).  The table, per domain
and level and per level over every domain, is printed (and written with
``--markdown``); ``--json`` keeps every run.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import re
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
METHODS = ("landmark", "landmark-uniqueness", "relaxed-plan", "cost-difference", "shortest-plan")
MEMBERS = ("domain.pddl", "template.pddl", "hyps.dat", "obs.dat", "real_hyp.dat")
LEVEL = re.compile(r"_(\d+|full)(?:_\d+)?\.tar\.bz2$")
SLACK = 60.0
"""Seconds past the deadline after which a run is stopped and counted failed."""


@dataclass(frozen=True)
class Instance:
    path: Path
    domain: str
    level: int


@dataclass(frozen=True)
class Run:
    instance: str
    domain: str
    level: int
    method: str
    exit_code: int
    seconds: float
    score: float            # 1/k when the true goal is among the k most likely, else 0
    spread: int | None      # k
    exact: bool | None      # cost-difference: every cost exact
    error: str


def instances(root: Path) -> list[Instance]:
    found = []
    for path in sorted(root.rglob("*.tar.bz2")):
        match = LEVEL.search(path.name)
        if path.parent.name.isdigit():
            level = int(path.parent.name)
        elif match is not None:
            level = 100 if match.group(1) == "full" else int(match.group(1))
        else:
            continue
        found.append(Instance(path, path.relative_to(root).parts[0], level))
    return found


def sample(found: list[Instance], per_cell: int | None, seed: int) -> list[Instance]:
    if per_cell is None:
        return found
    cells: dict[tuple[str, int], list[Instance]] = {}
    for i in found:
        cells.setdefault((i.domain, i.level), []).append(i)
    rng = random.Random(seed)
    chosen = []
    for key in sorted(cells):
        group = cells[key]
        chosen += sorted(rng.sample(group, min(per_cell, len(group))), key=lambda i: i.path)
    return chosen


def extract(archive: Path, into: Path) -> dict[str, str]:
    """The five members' texts, found by base name (a member's path is never used)."""
    texts: dict[str, str] = {}
    with tarfile.open(archive, "r:bz2") as tar:
        for member in tar.getmembers():
            name = Path(member.name).name
            if member.isfile() and name in MEMBERS and name not in texts:
                handle = tar.extractfile(member)
                texts[name] = handle.read().decode("utf-8", "replace") if handle else ""
    missing = [m for m in MEMBERS if m not in texts]
    if missing:
        raise ValueError(f"{archive}: no {', '.join(missing)}")
    hypotheses = list(dict.fromkeys(h.strip() for h in texts["hyps.dat"].splitlines() if h.strip()))
    goal = " ".join(hypotheses[0].replace(",", " ").split()) if hypotheses else ""
    (into / "domain.pddl").write_text(texts["domain.pddl"])
    (into / "problem.pddl").write_text(texts["template.pddl"].replace("<HYPOTHESIS>", goal))
    (into / "hyps.dat").write_text("\n".join(hypotheses) + "\n")  # a line listed twice once (blocks-world p03 has one)
    (into / "obs.dat").write_text(texts["obs.dat"])
    return texts


def atoms(line: str) -> frozenset[str]:
    return frozenset(" ".join(a.lower().split()) for a in re.findall(r"\([^()]*\)", line))


def goal_name(line: str) -> str:
    """The name ``recognize`` gives a hyps.dat line (its goals reader's normal form)."""
    text = f"(and {line.replace(',', ' ')})" if re.search(r"\)\s*,\s*\(", line) else line
    tokens = re.findall(r"\(|\)|[^\s()]+", text)
    return " ".join(tokens).replace("( ", "(").replace(" )", ")")


def run(instance: Instance, method: str, deadline: float, root: Path) -> Run:
    name = str(instance.path.relative_to(root))
    with tempfile.TemporaryDirectory(prefix="proactive-gr-") as here:
        work = Path(here)
        try:
            texts = extract(instance.path, work)
        except (OSError, ValueError, tarfile.TarError, EOFError) as error:
            return Run(name, instance.domain, instance.level, method, -1, 0.0, 0.0, None, None, str(error))
        truth = atoms(texts["real_hyp.dat"])
        names = {goal_name(h): atoms(h) for h in texts["hyps.dat"].splitlines() if h.strip()}
        argv = [sys.executable, "-m", "proactive_logic", "recognize", "--domain", "domain.pddl", "--problem",
                "problem.pddl", "--goals", "hyps.dat", "--observations", "obs.dat", "--method", method,
                "--deadline", f"{deadline:g}", "--json"]
        start = time.perf_counter()
        try:
            done = subprocess.run(argv, cwd=work, capture_output=True, text=True, timeout=deadline + SLACK,
                                  env={**os.environ, "PYTHONPATH": str(ROOT)})
        except subprocess.TimeoutExpired:
            return Run(name, instance.domain, instance.level, method, -9, time.perf_counter() - start, 0.0, None,
                       None, "no answer long after the deadline")
        seconds = time.perf_counter() - start
        error = (done.stderr.strip().splitlines() or [""])[-1]
        try:
            answer = json.loads(done.stdout) if done.stdout.strip() else None
        except json.JSONDecodeError:
            answer = None
        if done.returncode != 0 or answer is None:
            return Run(name, instance.domain, instance.level, method, done.returncode, seconds, 0.0, None, None, error)
        likely = answer.get("most_likely")
        if likely is None:  # shortest-plan: the intention alone
            likely = [answer["intention"]] if answer.get("intention") else []
        k = len(likely)
        hit = any(names.get(g) == truth for g in likely)
        exact = answer.get("certainty") == "exact" if method == "cost-difference" else None
        return Run(name, instance.domain, instance.level, method, 0, seconds, 1.0 / k if hit else 0.0, k, exact, "")


def table(runs: list[Run], methods: list[str]) -> list[str]:
    levels = sorted({r.level for r in runs})
    domains = sorted({r.domain for r in runs})
    lines = []
    for method in methods:
        mine = [r for r in runs if r.method == method]
        if not mine:
            continue
        lines += [f"### {method}", "",
                  "| domain | level | instances | answered | exact | accuracy | spread | median s | max s |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for domain in domains + ["all"]:
            for level in levels:
                cell = [r for r in mine if r.level == level and (domain == "all" or r.domain == domain)]
                if cell:
                    lines.append(row(domain, level, cell))
        lines.append("")
    return lines


def row(domain: str, level: int, cell: list[Run]) -> str:
    answered = [r for r in cell if r.exit_code == 0]
    exact = [r for r in cell if r.exact]
    accuracy = sum(r.score for r in cell) / len(cell)
    spread = statistics.mean(r.spread for r in answered) if answered else float("nan")
    times = [r.seconds for r in cell]
    exact_text = f"{len(exact)}" if any(r.exact is not None for r in cell) else "-"
    return (f"| {domain} | {level} | {len(cell)} | {len(answered)} | {exact_text} | {accuracy:.2f} | {spread:.2f} | "
            f"{statistics.median(times):.2f} | {max(times):.2f} |")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dataset", type=Path, metavar="DATASET_DIR")
    parser.add_argument("--methods", default="landmark,landmark-uniqueness,relaxed-plan,cost-difference,shortest-plan")
    parser.add_argument("--deadline", type=float, default=10.0)
    parser.add_argument("--sample", type=int, default=None, metavar="N", help="N instances per domain and level")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--levels", help="only these observability levels, e.g. 10,50,100")
    parser.add_argument("--jobs", type=int, default=1, help="runs at once (1: times undisturbed)")
    parser.add_argument("--json", type=Path, help="every run, as JSON")
    parser.add_argument("--markdown", type=Path, help="the table, as Markdown")
    args = parser.parse_args()
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    unknown = [m for m in methods if m not in METHODS]
    if unknown:
        parser.error(f"unknown methods {', '.join(unknown)} (known: {', '.join(METHODS)})")
    if not args.dataset.is_dir():
        parser.error(f"{args.dataset}: not a directory")
    found = instances(args.dataset)
    if args.levels:
        wanted = {int(level) for level in args.levels.split(",")}
        found = [i for i in found if i.level in wanted]
    chosen = sample(found, args.sample, args.seed)
    if not chosen:
        parser.error(f"{args.dataset}: no instance (<domain>/<level>/*.tar.bz2, or *_<level>_<n>.tar.bz2)")
    jobs = [(i, m) for i in chosen for m in methods]
    print(f"{len(chosen)} instances, {len(methods)} methods, deadline {args.deadline:g} s", file=sys.stderr)
    runs: list[Run] = []
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for n, result in enumerate(pool.map(lambda job: run(job[0], job[1], args.deadline, args.dataset), jobs), 1):
            runs.append(result)
            if n % 20 == 0:
                print(f"{n}/{len(jobs)} runs", file=sys.stderr)
    lines = table(runs, methods)
    print("\n".join(lines))
    if args.markdown:
        args.markdown.write_text("\n".join(lines) + "\n")
    if args.json:
        args.json.write_text(json.dumps([asdict(r) for r in runs], indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
