"""How many benchmark instances any exact cost-difference recogniser built on
Fast Downward's A* with LM-cut can answer exactly within a deadline (issue 29).

    python benchmarks/recognition_ceiling.py DATASET_DIR [--deadline 60] [--domains dwr,zeno-travel]
        [--json ceiling.json]

An exact cost difference needs, for every candidate goal G, both c(G, O) and
c(G, not O) exactly, and the smaller of the two is c(G), the cheapest plan to G
with the observations aside.  So an instance can be answered exactly within
the deadline only if c(G) of *every* candidate goal can be found in that total
time; this script measures that necessary condition, the ceiling, with the
toolkit's reader and grounding and Fast Downward's A* with LM-cut
(:data:`proactive_logic.hirr.compiled_observations.OPTIMAL`) on the grounded
task, the goals one after the other, each with the time left, the whole
deadline for one problem.  c(G) does not depend on the observations: the
instances of a domain that share domain, problem and candidate goals (one
per observability level and observation sample) share the answer, so each
such problem is searched once and counts for all its instances.

Printed: per domain, the problems and instances, the instances within the
ceiling and their share, and the median seconds of the problems that
finished.  The ceiling is optimistic (the second cost of each goal, the
harder one, is not searched); an instance above it is out of reach for the
exact method whatever its schedule.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import goal_recognition as gr  # noqa: E402  (the benchmark's own reading of an instance)

from proactive_logic.hirr import compiled_observations  # noqa: E402
from proactive_logic.hirr.files import read_goals  # noqa: E402
from proactive_logic.hirr.planner import Planner  # noqa: E402
from proactive_logic.scenario.pddl import PddlModel  # noqa: E402


def problems(root: Path, domains: set[str] | None) -> dict[tuple[str, str], list[gr.Instance]]:
    """The instances grouped by domain and the digest of domain, problem and candidate goals."""
    grouped: dict[tuple[str, str], list[gr.Instance]] = {}
    for instance in gr.instances(root):
        if domains and instance.domain not in domains:
            continue
        with tempfile.TemporaryDirectory(prefix="proactive-ceiling-") as here:
            gr.extract(instance.path, Path(here))
            digest = hashlib.sha256(b"\0".join((Path(here) / n).read_bytes()
                                               for n in ("domain.pddl", "problem.pddl", "hyps.dat"))).hexdigest()
        grouped.setdefault((instance.domain, digest), []).append(instance)
    return grouped


def every_plain_cost(instance: gr.Instance, deadline: float) -> tuple[bool, float, str]:
    """Whether c(G) of every candidate goal is found within ``deadline`` seconds in all."""
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="proactive-ceiling-") as here:
        work = Path(here)
        gr.extract(instance.path, work)
        pddl = PddlModel.load(work / "domain.pddl", work / "problem.pddl")
        goals = read_goals(work / "hyps.dat", pddl)
        planner = Planner(pddl, tuple(pddl.actions), "in-process", deadline, goals=goals)
        state = planner.pddl_state(pddl.initial_atoms)
        task = planner.task_for(pddl.initial_atoms, goals, ())
        for goal in goals:
            left = deadline - (time.monotonic() - start)
            if left <= compiled_observations.KILL_MARGIN:
                return False, time.monotonic() - start, goal.name
            pos = [l.atom for l in goal.literals if l.positive]
            neg = [l.atom for l in goal.literals if not l.positive]
            answer = compiled_observations.solve_query(task, state, pos, neg, (), True,
                                                       left - compiled_observations.KILL_MARGIN)
            if answer.status == "budget":
                return False, time.monotonic() - start, goal.name
    return True, time.monotonic() - start, ""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dataset", type=Path, metavar="DATASET_DIR")
    parser.add_argument("--deadline", type=float, default=60.0)
    parser.add_argument("--domains", help="only these domains, e.g. dwr,zeno-travel")
    parser.add_argument("--json", type=Path, help="every problem's result, as JSON")
    args = parser.parse_args()
    domains = set(args.domains.split(",")) if args.domains else None
    grouped = problems(args.dataset, domains)
    print(f"{len(grouped)} problems, {sum(map(len, grouped.values()))} instances, "
          f"deadline {args.deadline:g} s", file=sys.stderr)
    results = []
    for (domain, digest), group in sorted(grouped.items()):
        ok, seconds, stuck = every_plain_cost(group[0], args.deadline)
        results.append({"domain": domain, "problem": str(group[0].path.relative_to(args.dataset)),
                        "instances": len(group), "within": ok, "seconds": seconds, "stuck_on": stuck})
    lines = ["| domain | problems | instances | within the ceiling | share | median s (finished) |",
             "|---|---|---|---|---|---|"]
    for domain in sorted({r["domain"] for r in results}) + ["all"]:
        mine = [r for r in results if domain in ("all", r["domain"])]
        total = sum(r["instances"] for r in mine)
        within = sum(r["instances"] for r in mine if r["within"])
        done = [r["seconds"] for r in mine if r["within"]]
        median = f"{statistics.median(done):.2f}" if done else "-"
        lines.append(f"| {domain} | {len(mine)} | {total} | {within} | {within / total:.0%} | {median} |")
    print("\n".join(lines))
    if args.json:
        args.json.write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
