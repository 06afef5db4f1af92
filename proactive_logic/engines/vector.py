"""The vector engine: the reference engine's definitions, computed per state
for every action at once, and by recursion on ``k`` instead of over ``F^k`` sets.

Every aggregate the definitions take over ``F^k(s)`` is a ``max`` or ``min``,
and ``F^k(s)`` is the union of ``F^(k-1)(y)`` over the successors ``y`` of
``s`` (the engine's successors: a dead end has none under ``no-future`` and
itself under ``stutter``).  So for ``k >= 1``::

    agg_k(s) = combine { agg_(k-1)(y) : y in succ(s) }     (empty when every part is)

with ``agg_0(x)`` the value at ``x`` itself.  The engine keeps, per state,

* ``Des(x)`` as an integer over the common denominator ``D``;
* the vector ``Bnf(., x, 0)`` over the system's actions (numpy, int64 when
  ``D`` allows it, exact Python integers otherwise) and ``min(1 - Des(x), Bnf(., x, 0))``;
* their max and min over ``F^k(x)`` (types 1 to 4), ``max``/``min`` of
  ``1 - Des`` over ``F^k(x)`` (types 5 and 6) and ``min Des`` over ``F^k(x)``
  (``Bnf(a, s, k)`` of the results),

each computed once per state and ``k`` and shared by every state whose
future reaches it: a closed loop evaluates EqM at thousands of states whose
futures overlap.  No ``F^k`` set is built.  On a scenario the states are
first mapped to their views (:attr:`ScenarioSystem.eqm_view`: the atoms
that Des, the free-run rules, the clock and the schemes read), on which
every value is the same; states that differ in atoms nothing reads (which
objects the human has gathered, when only the robot's fetching counts) then
share one evaluation.  Degrees, benefits, empty sets,
dead ends and ties are exactly the reference engine's
(:mod:`proactive_logic.model.conventions`); the shared engine tests and a
hypothesis cross-check hold the two to the same value on every
``Opp_i(a, s, k)``.  Opportunities are made only for what is read: EqM's
choice at once, the ranked rest when asked.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Callable, Iterable, Iterator, Sequence

import numpy as np

from ..model.conventions import DEFAULT, INAPPLICABLE_BENEFIT, Conventions, DeadEnd, pool_indices
from ..model.opportunity import Evaluation, Opportunity, evaluation_from_ranked
from ..model.system import ActionName, DynamicSystem, StateKey
from .reference import ReferenceEngine

_INT64_SAFE = 2**62
"""Degrees are at most ``D``; below this bound int64 arithmetic is exact."""

_MAX_B, _MIN_B, _MAX_M, _MIN_M = range(4)


def _combine_rows(parts: list) -> np.ndarray:
    """The rows of several ``agg`` tables combined: max of the max rows, min of the min rows."""
    if len(parts) == 1:
        return parts[0]
    stacked = np.stack(parts)
    found = np.empty_like(parts[0])
    found[_MAX_B] = stacked[:, _MAX_B].max(axis=0)
    found[_MIN_B] = stacked[:, _MIN_B].min(axis=0)
    found[_MAX_M] = stacked[:, _MAX_M].max(axis=0)
    found[_MIN_M] = stacked[:, _MIN_M].min(axis=0)
    return found


class VectorEngine:
    """EqM on any :class:`DynamicSystem`, per state for all actions (see the module text)."""

    name = "vector"
    timeout: float | None = None

    def prepare(self, states: Iterable[StateKey], lookahead: int) -> None:
        """Nothing to do ahead: every state is evaluated on its own."""

    def __init__(self, system: DynamicSystem, conventions: Conventions = DEFAULT) -> None:
        self.system = system
        self.conventions = conventions
        self._scalar = ReferenceEngine(system, conventions)   # Des as integers, the conventions scaled
        self.denominator = d = self._scalar.denominator
        self._dtype = np.int64 if d < _INT64_SAFE else object
        self.actions: tuple[ActionName, ...] = tuple(system.actions)
        self._sup_empty = self._scalar._sup_empty
        self._inf_empty = self._scalar._inf_empty
        self._inapplicable = self._scalar._scaled(INAPPLICABLE_BENEFIT, "INAPPLICABLE_BENEFIT")
        self._stutter = conventions.dead_end is DeadEnd.STUTTER
        self._succ: dict[StateKey, tuple] = {}
        self._level0: dict[object, np.ndarray] = {}
        # a scenario's states are evaluated on their views (ScenarioSystem.eqm_view)
        self._view = getattr(system, "eqm_view", None)
        self._agg: dict[tuple[StateKey, int], np.ndarray | None] = {}
        self._undes: dict[tuple[StateKey, int], tuple[int, int] | None] = {}
        self._min_des: dict[tuple[StateKey, int], int | None] = {}
        self._bnf_k: dict[tuple[StateKey, int], np.ndarray] = {}
        self._evaluations: dict[tuple[StateKey, int], Evaluation] = {}
        self._rankings: dict[tuple[StateKey, int], tuple] = {}

    # -- per state ----------------------------------------------------------------
    def _des(self, state: StateKey) -> int:
        return self._scalar._des_int(state)

    def _successors(self, state: StateKey) -> tuple:
        found = self._succ.get(state)
        if found is None:
            succ = self.system.successors(state)
            if not succ and self._stutter:
                succ = frozenset((state,))
            view = self._view
            found = self._succ[state] = tuple(succ) if view is None else tuple({view(y) for y in succ})
        return found

    def _results(self, action: ActionName, state: StateKey):
        results = self.system.results(action, state)
        view = self._view
        return results if results is None or view is None else {view(r) for r in results}

    def _bnf0(self, state: StateKey) -> np.ndarray:
        """Rows ``Bnf(., x, 0)`` and ``min(1 - Des(x), Bnf(., x, 0))``: ``agg_0(x)`` (4 rows)."""
        found = self._level0.get(state)
        if found is None:
            des, results_of, inapplicable = self._des, self._results, self._inapplicable
            values = []
            for action in self.actions:
                results = results_of(action, state)
                values.append(inapplicable if results is None else min(des(r) for r in results))
            b = np.array(values, dtype=self._dtype)
            m = np.minimum(b, self.denominator - des(state))
            found = self._level0[state] = np.stack((b, b, m, m))
        return found

    def _over_future(self, memo: dict, state: StateKey, k: int, at_state, combine):
        """``combine`` of the parts ``at_state(x)`` over ``F^k(state)``, by recursion on
        k through the successors (the module text), memoised in ``memo``; ``None``
        when ``F^k(state)`` is empty."""
        if k == 0:
            return at_state(state)
        key = (state, k)
        if key in memo:
            return memo[key]
        parts = [p for y in self._successors(state)
                 if (p := self._over_future(memo, y, k - 1, at_state, combine)) is not None]
        found = memo[key] = combine(parts) if parts else None
        return found

    def _aggregates(self, state: StateKey, k: int) -> np.ndarray | None:
        """Rows max/min of ``Bnf(., x, 0)`` and of ``min(1 - Des(x), Bnf(., x, 0))``
        over ``F^k(state)``; ``None`` when ``F^k(state)`` is empty."""
        return self._over_future(self._agg, state, k, self._bnf0, _combine_rows)

    def _undesirability(self, state: StateKey, k: int) -> tuple[int, int] | None:
        """(max, min) of ``1 - Des`` over ``F^k(state)``; ``None`` when it is empty."""
        def at(x):
            u = self.denominator - self._des(x)
            return u, u
        return self._over_future(self._undes, state, k, at,
                                 lambda parts: (max(p[0] for p in parts), min(p[1] for p in parts)))

    def _min_des_of_future(self, state: StateKey, k: int) -> int | None:
        """``min Des`` over ``F^k(state)``; ``None`` when it is empty."""
        return self._over_future(self._min_des, state, k, self._des, min)

    def _benefits(self, state: StateKey, k: int) -> np.ndarray:
        """``Bnf(., state, k)`` for every action, ``k >= 1``."""
        key = (state, k)
        found = self._bnf_k.get(key)
        if found is None:
            values = []
            for action in self.actions:
                results = self._results(action, state)
                if results is None:
                    values.append(self._inapplicable)
                    continue
                mins = [m for r in results if (m := self._min_des_of_future(r, k)) is not None]
                values.append(min(mins) if mins else self._inf_empty)
            found = self._bnf_k[key] = np.array(values, dtype=self._dtype)
        return found

    # -- the pool -------------------------------------------------------------------
    def _arrays(self, state: StateKey, lookahead: int, complete: bool = True
                ) -> tuple[list[tuple[int, int]], np.ndarray, np.ndarray, np.ndarray]:
        """The pool's (type, k) rows in :func:`pool_indices` order, its degrees
        and benefit terms (one row per (type, k), one column per action), and
        which rows were computed.

        With ``complete=False`` the rows of Opp_5 and Opp_6 at a ``k`` are left
        out when they cannot decide EqM's choice or Eq: their degrees are at
        most ``max(1 - Des)`` over ``F^k(s)``, and when the best degree of types
        0 to 4 is at least that, a type 5 or 6 opportunity is below it or ties
        it with a higher type, which the order of choice puts after it.  Their
        benefits -- ``F^k`` of every action's results -- are the costly part."""
        d = self.denominator
        undes_now = d - self._des(state)
        indices = list(pool_indices(lookahead))
        n = len(self.actions)
        degrees = np.zeros((len(indices), n), dtype=self._dtype)
        benefits = np.zeros_like(degrees)
        computed = np.ones(len(indices), dtype=bool)
        level0 = self._bnf0(state)
        degrees[0] = np.minimum(level0[_MAX_B], undes_now)
        benefits[0] = level0[_MAX_B]
        spread = []
        for k in range(1, lookahead + 1):
            row = 1 + 6 * (k - 1)
            agg = self._aggregates(state, k)
            if agg is None:
                sup, inf = self._sup_empty, self._inf_empty
                agg = np.array([[sup] * n, [inf] * n, [sup] * n, [inf] * n], dtype=self._dtype)
            degrees[row] = np.minimum(agg[_MAX_B], undes_now)       # Opp_1
            benefits[row] = agg[_MAX_B]
            degrees[row + 1] = np.minimum(agg[_MIN_B], undes_now)   # Opp_2
            benefits[row + 1] = agg[_MIN_B]
            degrees[row + 2] = agg[_MAX_M]                          # Opp_3
            benefits[row + 2] = agg[_MAX_B]
            degrees[row + 3] = agg[_MIN_M]                          # Opp_4
            benefits[row + 3] = agg[_MIN_B]
            undes = self._undesirability(state, k)
            spread.append(undes if undes is not None else (self._sup_empty, self._inf_empty))
        best_low = degrees.max() if degrees.size else 0
        for k in range(1, lookahead + 1):
            row = 1 + 6 * (k - 1)
            max_u, min_u = spread[k - 1]
            if not complete and best_low >= max_u:
                computed[row + 4] = computed[row + 5] = False
                continue
            bnf_k = self._benefits(state, k)
            degrees[row + 4] = np.minimum(bnf_k, max_u)             # Opp_5
            benefits[row + 4] = bnf_k
            degrees[row + 5] = np.minimum(bnf_k, min_u)             # Opp_6
            benefits[row + 5] = bnf_k
        return indices, degrees, benefits, computed

    def _records(self, indices, degrees, benefits, rows, columns) -> list[tuple]:
        """``(-degree, kind, -benefit, k, action)`` of the given cells: the order
        of :meth:`Opportunity.sort_key` over the common denominator."""
        actions = self.actions
        return [(-int(degrees[r, c]), indices[r][0], -int(benefits[r, c]), indices[r][1], actions[c])
                for r, c in zip(rows.tolist(), columns.tolist())]

    def evaluate(self, state: StateKey, lookahead: int) -> Evaluation:
        key = (state, lookahead)
        found = self._evaluations.get(key)
        if found is None:
            view = self._view(state) if self._view is not None else state
            best, rank = self._ranking(view, lookahead)
            found = self._evaluations[key] = evaluation_from_ranked(state, lookahead, best, rank, self._make(state))
        return found

    def _ranking(self, view: StateKey, lookahead: int) -> tuple[tuple | None, Callable[[], Sequence]]:
        """The best inferred record at ``view`` and a function ranking them all,
        once per view and K (the records do not name the state)."""
        key = (view, lookahead)
        found = self._rankings.get(key)
        if found is not None:
            return found
        indices, degrees, benefits, computed = self._arrays(view, lookahead, complete=False)
        best = None
        if degrees.size:
            top = degrees.max()
            if top > 0:
                rows, columns = np.nonzero(degrees == top)
                best = min(self._records(indices, degrees, benefits, rows, columns))
        ranked: list = []

        def rank() -> list[tuple]:
            if not ranked:
                arrays = (indices, degrees, benefits) if computed.all() else self._arrays(view, lookahead)[:3]
                rows, columns = np.nonzero(arrays[1] > 0)
                ranked.append(sorted(self._records(*arrays, rows, columns)))
            return ranked[0]

        found = self._rankings[key] = (best, rank)
        return found

    def _make(self, state: StateKey):
        d = self.denominator

        def make(record: tuple) -> Opportunity:
            neg_degree, kind, neg_benefit, k, action = record
            return Opportunity(kind, action, state, k, Fraction(-neg_degree, d), Fraction(-neg_benefit, d))
        return make

    def pool(self, state: StateKey, lookahead: int) -> Iterator[Opportunity]:
        """Every ``Opp_i(a, s, k)`` EqM looks at, zero degrees included, in the reference engine's order."""
        indices, degrees, benefits, _ = self._arrays(self._view(state) if self._view is not None else state, lookahead)
        d = self.denominator
        for r, (kind, k) in enumerate(indices):
            for c, action in enumerate(self.actions):
                yield Opportunity(kind, action, state, k, Fraction(int(degrees[r, c]), d), Fraction(int(benefits[r, c]), d))

    def opportunities(self, state: StateKey, lookahead: int) -> list[Opportunity]:
        return list(self.evaluate(state, lookahead).opportunities)

    def eq(self, state: StateKey, lookahead: int) -> Fraction:
        return self.evaluate(state, lookahead).eq

    def eqm(self, state: StateKey, lookahead: int) -> Opportunity | None:
        return self.evaluate(state, lookahead).chosen

    def des(self, state: StateKey) -> Fraction:
        return self._scalar.des(state)
