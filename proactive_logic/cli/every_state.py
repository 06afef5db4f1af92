"""``opps --all-states`` on a large explicit system: every state at once, the answer streamed.

The tables are :class:`~proactive_logic.engines.every_state.EveryState`'s; the
answer is written a chunk of states at a time as it is ranked, never held
whole.  With ``--json`` each state's object is the one ``opps`` writes for a
state (:func:`~proactive_logic.report.decisions.evaluation_json`, the same keys
and values), one state a line inside ``{"states": [...]}``; an opportunity's
text is made once per distinct (type, k, action, degree).  The text answer is
one line a state -- Des, Eq, the choice and how many opportunities are inferred
(the JSON lists them): a table of every opportunity of 10,000 states or more is
not one a person reads.
"""

from __future__ import annotations

import json
import sys
from fractions import Fraction

import numpy as np

from ..engines.arrays import ArrayEngine
from ..engines.every_state import EveryState
from ..exact import format_decimal, format_degree
from ..model.opportunity import Opportunity
from ..pipeline.activity import activity
from ..report.table import fill

CHUNK = 2_000


def stream(loaded, engine: ArrayEngine, states: list, lookahead: int, as_json: bool, source: str) -> None:
    every = EveryState(engine, lookahead)
    index = engine._index
    numbers = [index[s] for s in states]
    chunks = every.ranked(np.array(numbers, dtype=np.int64), CHUNK)
    out = sys.stdout
    if as_json:
        _json(out, every, engine, chunks, lookahead)
    else:
        out.write(fill(f"{source}: K = {lookahead}, engine {engine.name}; a state a line: Des, Eq, the choice, "
                       f"the opportunities inferred (--json lists them)") + "\n")
        for ranked in chunks:
            out.write("\n".join(_lines(loaded.system, every, engine, ranked, lookahead)) + "\n")
    out.flush()


def _json(out, every: EveryState, engine: ArrayEngine, chunks, K: int) -> None:
    d, names, actions = every.d, engine._names, engine.actions
    texts: dict[tuple[int, int, int], str] = {}
    degree_text: dict[int, str] = {}

    def degree(value: int) -> str:
        found = degree_text.get(value)
        if found is None:
            found = degree_text[value] = json.dumps(format_degree(Fraction(value, d)))
        return found

    def opportunity(row: int, column: int, value: int) -> str:
        key = (row, column, value)
        found = texts.get(key)
        if found is None:
            kind, k = every.indices[row]
            found = texts[key] = (f'{{"type": {kind}, "action": {json.dumps(actions[column])}, "k": {k}, '
                                  f'"degree": {degree(value)}}}')
        return found

    head = f'"lookahead": {K}, "horizon": {K}, "engine": {json.dumps(engine.name)}'
    out.write('{"states": [')
    first = True
    width = len(actions)
    for ranked in chunks:
        lines = []
        # each distinct (row, column, degree) of the chunk made into text once, then looked up in bulk
        if len(every.indices) * width * (d + 1) < 2**62:         # one int64 code a (row, column, degree)
            codes = (ranked.rows * width + ranked.columns) * (d + 1) + ranked.degrees
            distinct, inverse = np.unique(codes, return_inverse=True)
            made = [opportunity(c // (d + 1) // width, c // (d + 1) % width, c % (d + 1)) for c in distinct.tolist()]
            inferred_all = list(map(made.__getitem__, inverse.reshape(-1).tolist()))
        else:
            inferred_all = list(map(opportunity, ranked.rows.tolist(), ranked.columns.tolist(),
                                    ranked.degrees.tolist()))
        degrees = ranked.degrees
        for i, s in enumerate(ranked.states.tolist()):
            a, b = int(ranked.offsets[i]), int(ranked.offsets[i + 1])
            inferred = inferred_all[a:b]
            eq = degree(d - int(degrees[a])) if b > a else degree(d)
            lines.append(f'{{"state": {json.dumps(names[s])}, {head}, "eq": {eq}, '
                         f'"opportunities": [{", ".join(inferred)}], "chosen": {inferred[0] if inferred else "null"}}}')
        out.write(("\n" if first else ",\n") + ",\n".join(lines))
        first = False
    out.write("\n]}\n")


def _lines(system, every: EveryState, engine: ArrayEngine, ranked, K: int):
    d, names, actions = every.d, engine._names, engine.actions
    for i, s in enumerate(ranked.states.tolist()):
        a, b = int(ranked.offsets[i]), int(ranked.offsets[i + 1])
        state = names[s]
        choice = "nothing inferred"
        eq = Fraction(1)
        if b > a:
            kind, k = every.indices[int(ranked.rows[a])]
            degree = Fraction(int(ranked.degrees[a]), d)
            chosen = Opportunity(kind, actions[int(ranked.columns[a])], state, k, degree,
                                 Fraction(int(ranked.benefits[a]), d))
            eq = 1 - degree
            choice = f"{activity(system, chosen)} [Opp_{kind}, k = {k}, degree {format_decimal(degree)}]"
        yield (f"{state}: Des {format_decimal(system.des(state))}, Eq {format_decimal(eq)}, {choice}; "
               f"{b - a:,} inferred")
