"""EqM at every state of a large explicit system at once (``opps --all-states``, issue 34).

The array engine (:mod:`.arrays`) evaluates one state at a time; here every
quantity EqM reads is a table over all states, one per k, filled by dynamic
programming over the free-run's CSR arrays:

- an aggregate over ``F^k(s)`` (max or min of a per-state value) is the
  aggregate of the successors' aggregates over ``F^(k-1)`` (``F^k(s)`` is the
  union of ``F^(k-1)(t)`` over the successors ``t``), with ``F^k(s)`` empty where
  no path of k steps leaves s -- the conventions' sup/inf of the empty set
  then, as the reference engine;
- ``Bnf(a, x, 0)`` is the minimum of Des over a's results at x (segmented
  minima over each action's CSR rows), ``Bnf(a, s, k)`` the minimum over a's
  results r of ``min Des`` over ``F^k(r)`` (the results whose ``F^k`` is empty
  left out; all empty: the infimum of the empty set; not applicable: the
  inapplicable benefit).

The degrees are then the array engine's formulas, as integers over the common
denominator, and each state's inferred opportunities are ranked by one
``lexsort`` per chunk of states in the order of :meth:`Opportunity.sort_key`
(degree, type, benefit, k, action).  tests/test_every_state.py holds every
state's answer to the reference engine's on random systems.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator

import numpy as np

from ..model.conventions import pool_indices
from .arrays import ArrayEngine

_LOW, _HIGH = np.iinfo(np.int64).min, np.iinfo(np.int64).max


@dataclass(frozen=True)
class Ranked:
    """Each state's inferred opportunities of a chunk, best first: state ``states[i]``'s are
    ``rows[offsets[i]:offsets[i+1]]`` (with their columns, degrees and benefits)."""

    states: np.ndarray
    offsets: np.ndarray
    rows: np.ndarray            # index into pool_indices(K)
    columns: np.ndarray         # index into the engine's actions
    degrees: np.ndarray         # over the common denominator
    benefits: np.ndarray


class EveryState:
    """The tables of :class:`~.arrays.ArrayEngine`'s system at look-ahead ``lookahead``."""

    def __init__(self, engine: ArrayEngine, lookahead: int) -> None:
        assert engine._exact, "degrees beyond int64: evaluate state by state"
        self.engine, self.K = engine, lookahead
        self.indices = list(pool_indices(lookahead))
        e, n = engine, len(engine._names)
        self.n, self.d = n, engine.denominator
        des = e._des_int
        self.undes = e.denominator - des
        offsets, targets, _ = e._free
        lengths = np.diff(offsets)
        if e._stutter:       # a dead end stays where it is
            dead = np.flatnonzero(lengths == 0)
            offsets, targets = _with_loops(offsets, targets, dead)
        self._free = (offsets, targets)
        self.bnf0 = np.full((len(e.actions), n), e._inapplicable, dtype=np.int64)
        for a, (o, t, listed) in enumerate(e._acts):
            rows = np.flatnonzero(listed & (np.diff(o) > 0))
            self.bnf0[a, rows] = _segmented(des, o, t, rows, np.minimum, _HIGH)
        m = np.minimum(self.bnf0, self.undes[None, :])
        # F^0(s) = {s}: the aggregates at k = 0 are the values themselves
        self.levels: list[dict[str, np.ndarray]] = []
        level = {"max_b": self.bnf0, "min_b": self.bnf0, "max_m": m, "min_m": m, "max_u": self.undes,
                 "min_u": self.undes, "min_des": des, "some": np.ones(n, dtype=bool)}
        for _ in range(lookahead):
            level = self._next(level)
            self.levels.append(level)
        self.bnf = [self._bnf_k(k) for k in range(1, lookahead + 1)]   # Bnf(a, s, k), k = 1..K

    def _next(self, level: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        offsets, targets = self._free
        rows = np.flatnonzero(np.diff(offsets) > 0)
        out: dict[str, np.ndarray] = {}
        for key, value in level.items():
            if key == "some":
                continue
            op, empty = (np.maximum, _LOW) if key.startswith("max") else (np.minimum, _HIGH)
            masked = np.where(level["some"], value, empty)
            table: np.ndarray = np.full(masked.shape, empty, dtype=np.int64)
            table[..., rows] = _segmented(masked, offsets, targets, rows, op, empty)
            out[key] = table
        some = np.zeros(self.n, dtype=bool)
        some[rows] = _segmented(level["some"].astype(np.int64), offsets, targets, rows, np.maximum, 0) > 0
        out["some"] = some
        return out

    def _bnf_k(self, k: int) -> np.ndarray:
        e = self.engine
        level = self.levels[k - 1]
        worst = np.where(level["some"], level["min_des"], _HIGH)
        table = np.full((len(e.actions), self.n), e._inapplicable, dtype=np.int64)
        for a, (o, t, listed) in enumerate(e._acts):
            rows = np.flatnonzero(listed & (np.diff(o) > 0))
            found = _segmented(worst, o, t, rows, np.minimum, _HIGH)
            table[a, rows] = np.where(found == _HIGH, e._inf_empty, found)
        return table

    def tables(self, part: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """degrees and benefits, shape (rows of pool_indices, actions, states of ``part``: all if None)."""
        e = self.engine
        if part is None:
            part = np.arange(self.n)
        R, A, n = len(self.indices), len(e.actions), len(part)
        degrees = np.zeros((R, A, n), dtype=np.int64)
        benefits = np.zeros_like(degrees)
        undes = self.undes[None, part]
        bnf0 = self.bnf0[:, part]
        degrees[0], benefits[0] = np.minimum(bnf0, undes), bnf0
        sup, inf = e._sup_empty, e._inf_empty
        for k in range(1, self.K + 1):
            level, row = {key: value[..., part] for key, value in self.levels[k - 1].items()}, 1 + 6 * (k - 1)
            some = level["some"][None, :]
            max_b, min_b = np.where(some, level["max_b"], sup), np.where(some, level["min_b"], inf)
            max_m, min_m = np.where(some, level["max_m"], sup), np.where(some, level["min_m"], inf)
            max_u = np.where(level["some"], level["max_u"], sup)[None, :]
            min_u = np.where(level["some"], level["min_u"], inf)[None, :]
            bnf_k = self.bnf[k - 1][:, part]
            degrees[row], benefits[row] = np.minimum(max_b, undes), max_b           # Opp_1
            degrees[row + 1], benefits[row + 1] = np.minimum(min_b, undes), min_b   # Opp_2
            degrees[row + 2], benefits[row + 2] = max_m, max_b                      # Opp_3
            degrees[row + 3], benefits[row + 3] = min_m, min_b                      # Opp_4
            degrees[row + 4], benefits[row + 4] = np.minimum(bnf_k, max_u), bnf_k   # Opp_5
            degrees[row + 5], benefits[row + 5] = np.minimum(bnf_k, min_u), bnf_k   # Opp_6
        return degrees, benefits

    def ranked(self, states: np.ndarray, chunk: int = 2_000) -> Iterator[Ranked]:
        """The inferred opportunities of ``states`` (indices), best first, a chunk at a time (the
        degree tables are made a chunk at a time too)."""
        kinds = np.array([kind for kind, _ in self.indices], dtype=np.int64)
        ks = np.array([k for _, k in self.indices], dtype=np.int64)
        names = self.engine.actions
        action_rank = np.argsort(np.argsort(np.array(names, dtype=object)))
        for at in range(0, len(states), chunk):
            part = states[at:at + chunk]
            deg, ben = self.tables(part)
            r, c, s = np.nonzero(deg > 0)
            dv, bv = deg[r, c, s], ben[r, c, s]
            order = np.lexsort((action_rank[c], ks[r], -bv, kinds[r], -dv, s))
            r, c, s, dv, bv = r[order], c[order], s[order], dv[order], bv[order]
            offsets = np.searchsorted(s, np.arange(len(part) + 1))
            yield Ranked(part, offsets, r, c, dv, bv)


def _segmented(values: np.ndarray, offsets: np.ndarray, targets: np.ndarray, rows: np.ndarray, op,
               empty) -> np.ndarray:
    """``op`` over ``values[..., targets of row]`` for each of ``rows`` (all non-empty)."""
    if rows.size == 0:
        return np.zeros(values.shape[:-1] + (0,), dtype=np.int64)
    found, lengths = ArrayEngine._gather(offsets, targets, rows)
    starts = np.cumsum(lengths) - lengths
    return op.reduceat(values[..., found], starts, axis=-1)


def _with_loops(offsets: np.ndarray, targets: np.ndarray, dead: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The CSR arrays with a self-loop added at each of ``dead`` (rows with no target)."""
    lengths = np.diff(offsets)
    lengths[dead] = 1
    new_offsets = np.zeros_like(offsets)
    np.cumsum(lengths, out=new_offsets[1:])
    new_targets = np.empty(int(new_offsets[-1]), dtype=targets.dtype)
    alive = np.flatnonzero(np.diff(offsets) > 0)
    found, _ = ArrayEngine._gather(offsets, targets, alive)
    positions, _ = ArrayEngine._gather(new_offsets, np.arange(int(new_offsets[-1]), dtype=np.int64), alive)
    new_targets[positions] = found
    new_targets[new_offsets[dead]] = dead
    return new_offsets, new_targets
