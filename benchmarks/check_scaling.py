"""Time to a verdict of ``proactive check`` as the horizon and the branching grow:
the ASP checker (clingo, incremental) beside the explicit checker, in one run.

    python benchmarks/check_scaling.py                       # docs/performance.md's table
    python benchmarks/check_scaling.py --branching 2 3 --horizons 4 8 --width 30

Systems are the layered systems of ``eqm_scaling.py`` (``--width`` states per
layer, ``branching`` free-run successors each, two action schemes), with the
atoms ``p`` and ``q`` in about a third of the states each.  The policy is EqM
with K = 1 and every action ignorable, so traces branch on the free-run, on
nondeterministic results and on the human.  The loop is explored once (not
timed); each checker is then timed on the same graph for each formula, and
both verdicts are compared.  The number of traces grows like
``(branching * outcomes)^H``; neither checker enumerates them.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from eqm_scaling import layered_system  # noqa: E402
from proactive_logic.loop import asp_check, explicit_check  # noqa: E402
from proactive_logic.loop.closed_loop import ClosedLoop, Policy  # noqa: E402
from proactive_logic.loop.graph import explore  # noqa: E402
from proactive_logic.ltlf.syntax import parse  # noqa: E402
from proactive_logic.model.system import ExplicitState, ExplicitSystem  # noqa: E402

FORMULAS = {
    "G des >= 0": "G des >= 0",                    # holds: every trace must be covered
    "G (p -> F q)": "G (p -> F q)",
    "!F (p & X (p & X p))": "!F (p & X (p & X p))",
}


def with_atoms(system: ExplicitSystem, seed: int) -> ExplicitSystem:
    rng = random.Random(seed)
    states = {}
    for name, s in system.states.items():
        atoms = {a for a in ("p", "q") if rng.random() < 0.33}
        states[name] = ExplicitState(name, frozenset(atoms), s.des)
    return ExplicitSystem(states, system.free_run, system.action_map, lookahead=1)


def timed(fn, repeat: int):
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--branching", type=int, nargs="+", default=[2, 3, 4])
    ap.add_argument("--horizons", type=int, nargs="+", default=[4, 8, 16, 32])
    ap.add_argument("--width", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    print(f"{'b':>2} {'H':>3} {'states':>6} {'traces':>10} {'formula':<22} {'verdict':<8} "
          f"{'asp (ms)':>9} {'explicit (ms)':>13} {'asp/explicit':>12}")
    for b in args.branching:
        for H in args.horizons:
            system = with_atoms(layered_system(args.width * (H + 1), b, 2, H + 1, seed=b * 100 + H), seed=H)
            loop = ClosedLoop(system, Policy("eqm", 1), ignorable=set(system.actions))
            graph = explore(loop, "l0_0", H)
            traces = graph.traces()
            for label, text in FORMULAS.items():
                f = parse(text)
                t_asp, cx_asp = timed(lambda: asp_check.find_violation(graph, f), args.repeat)
                t_exp, cx_exp = timed(lambda: explicit_check.find_violation(graph, f), args.repeat)
                if (cx_asp is None) != (cx_exp is None):
                    print(f"DISAGREEMENT at b={b} H={H} on {label}", file=sys.stderr)
                    return 1
                verdict = "holds" if cx_asp is None else "violated"
                print(f"{b:>2} {H:>3} {graph.states_covered():>6} {traces:>10.3g} {label:<22} {verdict:<8} "
                      f"{t_asp * 1000:>9.1f} {t_exp * 1000:>13.2f} {t_asp / t_exp:>12.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
