"""Time of ``explain --sensitivity`` per state, against the decision alone
(the baseline, in the same run): on the hiking scenario's observed run and on
a generated scenario (``generate_scenario.py``, 10 objects by default).

    python benchmarks/sensitivity.py [--repeat 3] [--objects 10] [--mode integrated]

Prints, per state, the median and spread (min-max) of each over ``--repeat``
runs, each from a fresh pipeline, and the ratio of the medians.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from proactive_logic.pipeline.decision import Pipeline  # noqa: E402
from proactive_logic.pipeline.sensitivity import sensitivity  # noqa: E402
from proactive_logic.scenario.loading import load  # noqa: E402


def measure(loaded, label: str, mode: str, repeat: int) -> tuple[list[float], list[float], int]:
    decide, sense, count = [], [], 0
    for _ in range(repeat):
        scenario = loaded.scenario
        pipeline = Pipeline(scenario, type(loaded.system)(scenario))
        state = loaded.state(label)
        start = time.perf_counter()
        decision = pipeline.decide(state, mode, scenario.lookahead)
        decide.append(time.perf_counter() - start)
        start = time.perf_counter()
        count = len(sensitivity(pipeline, decision, mode, scenario.lookahead))
        sense.append(time.perf_counter() - start)
    return decide, sense, count


def spread(values: list[float]) -> str:
    return f"{statistics.median(values):7.3f} ({min(values):.3f}-{max(values):.3f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--objects", type=int, default=10)
    parser.add_argument("--mode", default="integrated")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        generated = Path(tmp) / f"generated-{args.objects}"
        subprocess.run([sys.executable, str(ROOT / "benchmarks" / "generate_scenario.py"), str(generated),
                        "--objects", str(args.objects)], check=True, capture_output=True)
        hiking = load(ROOT / "examples" / "hiking")
        cases = [(hiking, label) for label in hiking.scenario.run(None, args.mode).states]
        big = load(generated)
        cases.append((big, big.scenario.initial))
        print(f"mode {args.mode}; medians of {args.repeat} runs, (min-max) in s")
        print(f"{'scenario':<14} {'state':<6} {'decision s':>22} {'sensitivity s':>22} {'params':>6} {'ratio':>7}")
        for loaded, label in cases:
            decide, sense, count = measure(loaded, label, args.mode, args.repeat)
            ratio = statistics.median(sense) / statistics.median(decide)
            print(f"{loaded.scenario.name:<14} {label:<6} {spread(decide):>22} {spread(sense):>22} {count:>6} {ratio:>7.1f}")


if __name__ == "__main__":
    main()
