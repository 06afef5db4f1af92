"""EqM(s, K) on layered synthetic systems, in one run:

1. the memoised reference engine beside the naive transcription of the
   formulas (tests/naive_eqm.py);
2. the ASP (clingo) and SMT (z3) engines beside the reference engine, as
   ratios, on the same kind of systems (--solver-states, --solver-horizons).

    python benchmarks/eqm_scaling.py                 # docs/performance.md's tables
    python benchmarks/eqm_scaling.py --states 1000 --horizons 1 2 3 --actions 5 --solver-states

A layered system has ``layers`` layers of equal width; every state has
``branching`` free-run successors in the next layer (the last layer is a dead
end); each action scheme is applicable in about half of the states, with one
or two results in the same layer; Des takes values k/100.  EqM is timed from
a state of the first layer with a fresh engine (no warm cache); the naive
transcription is skipped where its estimated time exceeds ``--naive-budget``.
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from fractions import Fraction
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from naive_eqm import NaiveEqM  # noqa: E402
from proactive_logic.engines.arrays import ArrayEngine  # noqa: E402
from proactive_logic.engines.reference import ReferenceEngine  # noqa: E402
from proactive_logic.model.opportunity import choose  # noqa: E402
from proactive_logic.model.system import ExplicitState, ExplicitSystem  # noqa: E402
from proactive_logic.model.opportunity import Opportunity  # noqa: E402


def layered_system(states: int, branching: int, actions: int, layers: int, seed: int = 0) -> ExplicitSystem:
    rng = random.Random(seed)
    width = max(1, states // layers)
    names = [[f"l{i}_{j}" for j in range(width)] for i in range(layers)]
    des_values = [Fraction(k, 100) for k in range(101)]
    table = {
        n: ExplicitState(n, frozenset((n,)), rng.choice(des_values)) for layer in names for n in layer
    }
    free_run = {}
    for i in range(layers - 1):
        for n in names[i]:
            free_run[n] = frozenset(rng.sample(names[i + 1], min(branching, width)))
    action_map = {}
    for a in range(actions):
        mapping = {}
        for layer in names:
            for n in layer:
                if rng.random() < 0.5:
                    mapping[n] = frozenset(rng.sample(layer, min(rng.randint(1, 2), width)))
        action_map[f"a{a:02d}"] = mapping
    return ExplicitSystem(table, free_run, action_map, lookahead=0)


def time_memoised(system: ExplicitSystem, state: str, horizon: int, repeat: int) -> tuple[float, object]:
    return _median_time(lambda: ReferenceEngine(system), state, horizon, repeat)


def time_naive(system: ExplicitSystem, state: str, horizon: int) -> tuple[float, object]:
    start = time.perf_counter()
    naive = NaiveEqM(system)
    values = naive.all_opps(state, horizon)
    opportunities = [Opportunity(i, a, state, k, d, Fraction(0)) for (i, a, k), d in values.items() if d > 0]
    chosen = choose(opportunities)
    eq = 1 - max(values.values(), default=Fraction(0))
    return time.perf_counter() - start, (eq, chosen)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--states", type=int, nargs="+", default=[1_000, 10_000, 100_000])
    parser.add_argument("--branching", type=int, default=3)
    parser.add_argument("--actions", type=int, default=20)
    parser.add_argument("--layers", type=int, default=10)
    parser.add_argument("--horizons", type=int, nargs="+", default=[1, 2, 3, 4, 5, 6])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--naive-budget", type=float, default=120.0, help="seconds the naive run may take, estimated")
    parser.add_argument("--solver-states", type=int, nargs="*", default=[1_000, 10_000])
    parser.add_argument("--solver-horizons", type=int, nargs="+", default=[1, 2, 3, 4])
    args = parser.parse_args()
    memo_versus_naive(args)
    if args.solver_states:
        solvers_versus_reference(args)


def _median_time(make, state, horizon, repeat):
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = make().evaluate(state, horizon)
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def solvers_versus_reference(args) -> None:
    from proactive_logic.engines.asp import AspEngine
    from proactive_logic.engines.smt import SmtEngine

    print()
    print(f"solver engines, fresh engine per run (no cache), medians of {args.repeat}")
    print(f"{'states':>8} {'K':>2} {'reference s':>12} {'asp s':>8} {'asp/ref':>8} {'smt s':>8} {'smt/ref':>8}")
    for n in args.solver_states:
        system = layered_system(n, args.branching, args.actions, args.layers)
        state = next(iter(system.states))
        for k in args.solver_horizons:
            ref_t, ref = _median_time(lambda: ReferenceEngine(system), state, k, args.repeat)
            asp_t, asp = _median_time(lambda: AspEngine(system), state, k, args.repeat)
            smt_t, smt = _median_time(lambda: SmtEngine(system), state, k, args.repeat)
            assert ref.opportunities == asp.opportunities == smt.opportunities
            print(f"{n:>8} {k:>2} {ref_t:>12.4f} {asp_t:>8.3f} {asp_t / ref_t:>7.1f}x {smt_t:>8.3f} {smt_t / ref_t:>7.1f}x",
                  flush=True)


def compact_copy(system: ExplicitSystem) -> ExplicitSystem:
    """The same system in the compact storage of large files (written and read back, not timed)."""
    from proactive_logic.io.explicit_json import dumps_explicit_system, parse_explicit_system

    return parse_explicit_system(dumps_explicit_system(system), fast=True)


def memo_versus_naive(args) -> None:

    print(f"branching {args.branching}, {args.actions} action schemes, {args.layers} layers; times are medians of {args.repeat} "
          "(naive: 1 run); the array path on the compact storage of large files, a fresh engine per run")
    print(f"{'states':>8} {'K':>2} {'|F^K(s)|':>9} {'memoised s':>11} {'array s':>9} {'naive s':>10} {'naive/memo':>11} "
          f"{'naive/array':>12}")
    for n in args.states:
        system = layered_system(n, args.branching, args.actions, args.layers)
        compact = compact_copy(system)
        start_state = next(iter(system.states))
        last_naive = None
        for k in args.horizons:
            memo_t, ev = time_memoised(system, start_state, k, args.repeat)
            array_t, ev_a = _median_time(lambda: ArrayEngine(compact), start_state, k, args.repeat)
            assert (ev_a.eq, ev_a.chosen, ev_a.opportunities) == (ev.eq, ev.chosen, ev.opportunities)
            size = len(ReferenceEngine(system).future(start_state, k))
            naive_cell, ratio_cell, array_ratio = "skipped", "", ""
            estimate = None if last_naive is None else last_naive * args.branching * 4
            if estimate is None or estimate < args.naive_budget:
                naive_t, (eq, chosen) = time_naive(system, start_state, k)
                assert eq == ev.eq and (chosen is None) == (ev.chosen is None)
                assert chosen is None or chosen.degree == ev.chosen.degree
                last_naive = naive_t
                naive_cell, ratio_cell = f"{naive_t:10.3f}", f"{naive_t / memo_t:10.1f}x"
                array_ratio = f"{naive_t / array_t:11.1f}x"
            print(f"{n:>8} {k:>2} {size:>9} {memo_t:>11.4f} {array_t:>9.4f} {naive_cell:>10} {ratio_cell:>11} {array_ratio:>12}",
                  flush=True)


if __name__ == "__main__":
    main()
