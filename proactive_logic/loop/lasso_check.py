"""The ASP checker without a bound: clingo searches the loop's maximal traces,
finite or lassos, for a violation, one length at a time (``encodings/asp/lasso.lp``).

The facts are those of the bounded checker (:func:`.asp_check.loop_facts`) over every
decision state the loop reaches; clingo grounds ``step(t)`` and ``check(t)`` for
t = 0, 1, ... and asks each time for a trace of t + 1 positions that ends at t or
loops back from t, on which the formula fails.  The first answer is a shortest
counterexample (fewest positions).  The search is complete: it stops at the
bound the encoding's header justifies, (m + 2) N positions for a product of N
nodes and m untils (:func:`.product.product_size`); no answer by then means the
formula holds on every maximal trace.
"""

from __future__ import annotations

from ..errors import SolverError
from ..ltlf.syntax import Formula
from .asp_check import ENGINE, loop_facts, solve_incrementally
from .product import product_size
from .reachable import Reachable
from .trace import Trace, TraceStep

PROGRAM = "asp/lasso.lp"


def bound(graph: Reachable, formula: Formula) -> int:
    """The number of positions up to which a violation must show (the encoding's header)."""
    nodes, untils = product_size(graph.loop, graph.start, formula)
    return (untils + 2) * nodes


def find_violation(graph: Reachable, formula: Formula, timeout: float | None = None, progress=None) -> Trace | None:
    """A shortest maximal trace (finite, or a lasso) on which ``formula`` fails, or ``None``."""
    facts, states, _ = loop_facts(graph, formula)
    positions = bound(graph, formula)
    if progress is not None:
        progress.total = positions
    found = solve_incrementally(facts, positions - 1, timeout, progress, program=PROGRAM, constant="bound")
    return None if found is None else _trace(found[1], states, found[0])


def _trace(symbols, states: list, last: int) -> Trace:
    at: dict[int, int] = {}
    post: dict[int, int] = {}
    loop_start = None
    for sym in symbols:
        a, b = (x.number for x in sym.arguments)
        if sym.name == "loop":
            loop_start = a
        else:
            (at if sym.name == "at" else post)[a] = b
    if sorted(at) != list(range(last + 1)) or sorted(post) != list(range(last + 1)):
        raise SolverError(ENGINE, f"the answer set is not a trace of {last + 1} positions")
    return Trace(tuple(TraceStep(states[at[i]], states[post[i]]) for i in range(last + 1)), loop_start)
