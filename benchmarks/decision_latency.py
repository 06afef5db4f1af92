"""Time of the integrated decision (HIRR + EqM, Algorithm 4) per observed state
of the hiking scenario: cold (a fresh pipeline: every plan is planned, by the
in-process search or, with --planner fast-downward-opt, a Fast Downward call) and warm (the same pipeline again: plans and EqM values cached), with the
share of the cold time spent in the planner.

    python benchmarks/decision_latency.py [--repeat 3] [--scenario examples/hiking]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from proactive_logic.scenario.loading import load  # noqa: E402
from proactive_logic.pipeline.decision import Pipeline  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", default=str(ROOT / "examples" / "hiking"))
    parser.add_argument("--run", default=None, help="observed run (default: the integrated mode's)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--planner", default="in-process", help="in-process (default) or fast-downward-opt")
    args = parser.parse_args()
    loaded = load(args.scenario)
    scenario = loaded.scenario
    run = scenario.run(args.run, "integrated")
    print(f"{scenario.name}, run {run.label}, K = {scenario.lookahead}; medians of {args.repeat}")
    print(f"{'state':>6} {'cold s':>8} {'planner calls':>13} {'planner share':>13} {'warm s':>9} {'cold/warm':>10}")
    for label in run.states:
        state = loaded.state(label)
        colds, shares, warms, calls = [], [], [], 0
        for _ in range(args.repeat):
            pipeline = Pipeline(scenario, type(loaded.system)(scenario), planner_name=args.planner)
            start = time.perf_counter()
            pipeline.decide(state, "integrated", scenario.lookahead)
            cold = time.perf_counter() - start
            colds.append(cold)
            shares.append(pipeline.planner.stats.seconds / cold)
            calls = pipeline.planner.stats.calls + pipeline.planner.stats.searches
            start = time.perf_counter()
            pipeline.decide(state, "integrated", scenario.lookahead)
            warms.append(time.perf_counter() - start)
            assert pipeline.planner.stats.calls + pipeline.planner.stats.searches == calls  # warm: no planning
        cold, warm = statistics.median(colds), statistics.median(warms)
        print(f"{label:>6} {cold:8.3f} {calls:13d} {statistics.median(shares):12.0%} {warm:9.5f} {cold / warm:9.0f}x")


if __name__ == "__main__":
    main()
