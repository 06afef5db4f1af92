"""The array path of the vector engine, for large explicit systems.

An explicit system's free-run and action maps are CSR arrays (row offsets
and target indices over the states; :mod:`proactive_logic.model.compact`
stores large files that way, and :func:`relation_arrays` builds them for any
other).  ``F^k(s)`` is then ``k`` vectorised expansions of an index array
(gather every row, ``unique``), ``Bnf(., x, 0)`` a segmented minimum of Des
over each action's rows, and the types 1 to 4 maxima and minima over
``F^k(s)`` reductions of one (actions x states) matrix -- the reference
engine's definitions, with its conventions (:mod:`proactive_logic.model.conventions`),
computed by numpy.  The pool, the ranking and the choice are the vector
engine's (:class:`~.vector.VectorEngine`), so the two differ only in how
the degree table is filled; both are held to the reference engine by the
shared engine tests and by hypothesis.
"""

from __future__ import annotations

import numpy as np

from ..model.compact import CompactRelation
from ..model.conventions import DEFAULT, Conventions, pool_indices
from ..model.system import ExplicitSystem, StateKey
from .vector import _INT64_SAFE, VectorEngine

ARRAY_STATES = 10_000
"""``--engine vector`` takes the array path for explicit systems of at least this
many states stored compactly (files read by the compact reader); building
the arrays from dictionaries would cost more than the path saves."""


def relation_arrays(mapping, index: dict, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(offsets, targets, listed)`` of a relation ``name -> names`` over states indexed by ``index``."""
    if isinstance(mapping, CompactRelation):
        return mapping.arrays()
    lengths = np.zeros(n, dtype=np.int64)
    listed = np.zeros(n, dtype=bool)
    rows: list[list[int]] = [[] for _ in range(n)]
    for source, targets in mapping.items():
        i = index[source]
        rows[i] = sorted(index[t] for t in targets)
        lengths[i] = len(rows[i])
        listed[i] = True
    offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(lengths, out=offsets[1:])
    flat = [t for row in rows for t in row]
    return offsets, np.array(flat, dtype=np.int64), listed


class ArrayEngine(VectorEngine):
    """EqM on an :class:`ExplicitSystem` by array operations (see the module text)."""

    name = "vector"

    def __init__(self, system: ExplicitSystem, conventions: Conventions = DEFAULT) -> None:
        super().__init__(system, conventions)
        states = system.states
        names = list(states)
        self._names = names
        self._index = getattr(states, "index", None) or {n: i for i, n in enumerate(names)}
        n = len(names)
        self._exact = self.denominator < _INT64_SAFE
        if not self._exact:
            return          # degrees beyond int64: the vector engine's exact Python integers (_arrays)
        d = self.denominator
        values = getattr(states, "_des_values", None)
        if values is not None:
            scaled = np.array([v.numerator * (d // v.denominator) for v in values], dtype=np.int64)
            self._des_int = scaled[getattr(states, "_des_index")] if len(values) else np.zeros(n, dtype=np.int64)
        else:
            self._des_int = np.array([self._des(x) for x in names], dtype=np.int64)
        self._free = relation_arrays(system.free_run, self._index, n)
        self._acts = [relation_arrays(system.action_map[a], self._index, n) for a in self.actions]

    # -- array pieces ---------------------------------------------------------------------------
    @staticmethod
    def _gather(offsets: np.ndarray, targets: np.ndarray, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The targets of ``rows`` concatenated, and each row's length."""
        starts, ends = offsets[rows], offsets[rows + 1]
        lengths = ends - starts
        total = int(lengths.sum())
        if total == 0:
            return np.zeros(0, dtype=np.int64), lengths
        first = np.cumsum(lengths) - lengths
        positions = np.arange(total, dtype=np.int64) - np.repeat(first, lengths) + np.repeat(starts, lengths)
        return targets[positions], lengths

    def _step(self, front: np.ndarray) -> np.ndarray:
        """The engine's successors of a set of states (a sorted index array)."""
        found, lengths = self._gather(self._free[0], self._free[1], front)
        if self._stutter:
            found = np.concatenate((found, front[lengths == 0]))
        return np.unique(found)

    def _futures(self, start: int, lookahead: int) -> list[np.ndarray]:
        """``F^0(s) .. F^K(s)`` as sorted index arrays."""
        out = [np.array([start], dtype=np.int64)]
        for _ in range(lookahead):
            out.append(self._step(out[-1]) if out[-1].size else out[-1])
        return out

    def _bnf0_columns(self, columns: np.ndarray) -> np.ndarray:
        """``Bnf(a, x, 0)`` for every action (rows) and state ``x`` of ``columns``."""
        table = np.full((len(self.actions), columns.size), self._inapplicable, dtype=np.int64)
        for a, (offsets, targets, listed) in enumerate(self._acts):
            rows = columns[listed[columns]]
            if rows.size:
                found, lengths = self._gather(offsets, targets, rows)
                starts = np.cumsum(lengths) - lengths
                table[a, listed[columns]] = np.minimum.reduceat(self._des_int[found], starts)
        return table

    def _benefit_k(self, state: int, k: int) -> np.ndarray:
        """``Bnf(., s, k)`` for ``k >= 1``: min Des over ``F^k`` of each action's results."""
        values = np.full(len(self.actions), self._inapplicable, dtype=np.int64)
        for a, (offsets, targets, listed) in enumerate(self._acts):
            if not listed[state]:
                continue
            mins = [int(self._des_int[f].min()) for r in targets[offsets[state]:offsets[state + 1]].tolist()
                    if (f := self._futures(r, k)[k]).size]
            values[a] = min(mins) if mins else self._inf_empty
        return values

    def _arrays(self, state: StateKey, lookahead: int, complete: bool = True):
        if not self._exact:
            return super()._arrays(state, lookahead, complete)
        d, n = self.denominator, len(self.actions)
        s = self._index[state]
        undes_now = d - int(self._des_int[s])
        futures = self._futures(s, lookahead)
        union = np.unique(np.concatenate(futures))
        table = self._bnf0_columns(union)
        indices = list(pool_indices(lookahead))
        degrees = np.zeros((len(indices), n), dtype=np.int64)
        benefits = np.zeros_like(degrees)
        computed = np.ones(len(indices), dtype=bool)
        now = table[:, np.searchsorted(union, s)]
        degrees[0], benefits[0] = np.minimum(now, undes_now), now
        spread = []
        for k in range(1, lookahead + 1):
            row, future = 1 + 6 * (k - 1), futures[k]
            if future.size:
                b = table[:, np.searchsorted(union, future)]
                u = d - self._des_int[future]
                m = np.minimum(b, u[None, :])
                max_b, min_b, max_m, min_m = b.max(axis=1), b.min(axis=1), m.max(axis=1), m.min(axis=1)
                spread.append((int(u.max()), int(u.min())))
            else:
                sup, inf = self._sup_empty, self._inf_empty
                max_b = max_m = np.full(n, sup, dtype=np.int64)
                min_b = min_m = np.full(n, inf, dtype=np.int64)
                spread.append((sup, inf))
            degrees[row], benefits[row] = np.minimum(max_b, undes_now), max_b          # Opp_1
            degrees[row + 1], benefits[row + 1] = np.minimum(min_b, undes_now), min_b  # Opp_2
            degrees[row + 2], benefits[row + 2] = max_m, max_b                         # Opp_3
            degrees[row + 3], benefits[row + 3] = min_m, min_b                         # Opp_4
        best_low = degrees.max() if degrees.size else 0
        for k in range(1, lookahead + 1):
            row = 1 + 6 * (k - 1)
            max_u, min_u = spread[k - 1]
            if not complete and best_low >= max_u:     # see VectorEngine._arrays
                computed[row + 4] = computed[row + 5] = False
                continue
            bnf_k = self._benefit_k(s, k)
            degrees[row + 4], benefits[row + 4] = np.minimum(bnf_k, max_u), bnf_k     # Opp_5
            degrees[row + 5], benefits[row + 5] = np.minimum(bnf_k, min_u), bnf_k     # Opp_6
        return indices, degrees, benefits, computed
