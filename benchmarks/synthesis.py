"""Time of ``synthesize`` against one closed-loop check of the same property (the baseline,
in the same run): the ratio is roughly the number of checks plus the cost of the cells.

    python benchmarks/synthesis.py [--repeat 3] [--objects 10]

Cases: hiking with one and with two varied rules (a region of boxes, and one with a slanted
boundary), and a generated scenario (``generate_scenario.py``, 10 objects by default; about
70 times hiking's closed loop) with two.  Medians of ``--repeat`` runs, and the spread.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from fractions import Fraction
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from proactive_logic.loop.check import check  # noqa: E402
from proactive_logic.loop.closed_loop import Policy, loop_of  # noqa: E402
from proactive_logic.synthesis.synthesizer import Synthesizer  # noqa: E402
from proactive_logic.ltlf.syntax import parse  # noqa: E402
from proactive_logic.scenario.loading import load  # noqa: E402
from proactive_logic.scenario.values import parameter  # noqa: E402
from sensitivity import spread  # noqa: E402  (benchmarks/sensitivity.py: the same median (min-max))

DISHES_FIRST = "G (dishes_dirty & intends(hiking) -> did(clean))"
WARNED = "!(!did(warn) U (outside(user) & current_weather(hail)))"


def once(path: Path, formula: str, policy: str, names: list[str]) -> tuple[float, float, int, str]:
    loaded = load(path)
    start = loaded.state(loaded.scenario.initial)
    began = time.perf_counter()
    check(loop_of(loaded, Policy(policy, loaded.lookahead)), start, parse(formula), None)
    checked = time.perf_counter() - began
    ps = [parameter(loaded.scenario, n, "--vary") for n in names]
    began = time.perf_counter()
    result = Synthesizer(loaded, parse(formula), policy, ps, [(Fraction(0), Fraction(1))] * len(ps),
                         loaded.lookahead, None, start, "asp").run()
    return checked, time.perf_counter() - began, len(result.cells), result.status


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--objects", type=int, default=10)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        generated = Path(tmp) / f"generated-{args.objects}"
        subprocess.run([sys.executable, str(ROOT / "benchmarks" / "generate_scenario.py"), str(generated),
                        "--objects", str(args.objects)], check=True, capture_output=True)
        hiking = ROOT / "examples" / "hiking"
        cases = [("hiking", hiking, DISHES_FIRST, "integrated", ["dirty_dishes"]),
                 ("hiking", hiking, DISHES_FIRST, "integrated", ["dirty_dishes", "half_dirty_dishes"]),
                 ("hiking", hiking, DISHES_FIRST, "integrated", ["dirty_dishes", "e"]),
                 (generated.name, generated, WARNED, "eqm", ["outdoors_in_hail", "outdoors_in_rain"])]
        print(f"medians of {args.repeat} runs, (min-max) in s")
        print(f"{'scenario':<14} {'varied':<32} {'one check s':>20} {'synthesize s':>22} {'checks':>6} {'ratio':>7}  status")
        for name, path, formula, policy, names in cases:
            runs = [once(path, formula, policy, names) for _ in range(args.repeat)]
            checks, syntheses = [r[0] for r in runs], [r[1] for r in runs]
            ratio = statistics.median(syntheses) / statistics.median(checks)
            print(f"{name:<14} {','.join(names):<32} {spread(checks):>20} {spread(syntheses):>22} {runs[0][2]:>6} "
                  f"{ratio:>7.0f}  {runs[0][3]}")


if __name__ == "__main__":
    main()
