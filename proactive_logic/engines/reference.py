"""The reference EqM engine: F^k, Bnf, Opp_0 .. Opp_6, Eq and Algorithm 2.

Definitions (Grosinger et al. 2019, as recalled in section 3.2 of the paper)::

    Opp_0(a,s,0) = min(1 - Des(s), Bnf(a,s))
    Opp_1(a,s,k) = min(1 - Des(s), max_{s' in F^k(s)} Bnf(a,s'))
    Opp_2(a,s,k) = min(1 - Des(s), min_{s' in F^k(s)} Bnf(a,s'))
    Opp_3(a,s,k) = max_{s' in F^k(s)} min(1 - Des(s'), Bnf(a,s'))
    Opp_4(a,s,k) = min_{s' in F^k(s)} min(1 - Des(s'), Bnf(a,s'))
    Opp_5(a,s,k) = min(max_{s' in F^k(s)} (1 - Des(s')), Bnf(a,s,k))
    Opp_6(a,s,k) = min(min_{s' in F^k(s)} (1 - Des(s')), Bnf(a,s,k))

with ``Bnf(a,s) = Bnf(a,s,0)``.  Empty sets, dead ends and ties follow
:mod:`proactive_logic.model.conventions`.  ``F^k`` sets and benefits are memoised per
engine, so futures shared by several states, actions or types are computed
once.  Everything is a :class:`~fractions.Fraction`.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Iterable, Iterator

from ..errors import ModelError
from ..exact import scale
from ..model.conventions import DEFAULT, INAPPLICABLE_BENEFIT, Conventions, DeadEnd, pool_indices
from ..model.opportunity import Evaluation, Opportunity, evaluation_from_ranked
from ..model.system import ActionName, DynamicSystem, StateKey


class ReferenceEngine:
    """Evaluates the definitions directly on a :class:`DynamicSystem`.

    Internally every degree is an integer over the system's common Des
    denominator ``D`` (``DynamicSystem.des_denominator()``), which keeps the
    arithmetic exact and fast; results are returned as ``Fraction``.
    """

    name = "reference"
    timeout: float | None = None

    def prepare(self, states: Iterable[StateKey], lookahead: int) -> None:
        """Nothing to do ahead: every state is evaluated on its own."""

    def __init__(self, system: DynamicSystem, conventions: Conventions = DEFAULT) -> None:
        self.system = system
        self.conventions = conventions
        self.denominator = d = system.des_denominator()
        self._one = d
        self._sup_empty = self._scaled(conventions.sup_empty, "conventions.sup_empty")
        self._inf_empty = self._scaled(conventions.inf_empty, "conventions.inf_empty")
        self._inapplicable = self._scaled(INAPPLICABLE_BENEFIT, "INAPPLICABLE_BENEFIT")
        self._futures: dict[tuple[StateKey, int], frozenset] = {}
        self._des: dict[StateKey, int] = {}
        self._scaled_des: dict[Fraction, int] = {}
        self._min_des: dict[tuple[StateKey, int], int | None] = {}
        self._bnf: dict[tuple[ActionName, StateKey, int], int] = {}
        self._bnf0: dict[ActionName, dict[StateKey, int]] = {}
        self._undes_agg: dict[tuple[StateKey, int], tuple[int, int]] = {}
        self._action_agg: dict[tuple[ActionName, StateKey, int], tuple[int, int, int, int]] = {}
        self._future_undes: dict[tuple[StateKey, int], list[tuple[StateKey, int]]] = {}
        self._evaluations: dict[tuple[StateKey, int], Evaluation] = {}

    def _scaled(self, value: Fraction, what: str) -> int:
        try:
            return scale(value, self.denominator)
        except ValueError as error:
            raise ModelError(what, f"{error}, the system's Des denominator") from None

    def _fraction(self, value: int) -> Fraction:
        return Fraction(value, self.denominator)

    # -- the pieces -------------------------------------------------------------
    def _des_int(self, state: StateKey) -> int:
        value = self._des.get(state)
        if value is None:
            des = self.system.des(state)
            value = self._scaled_des.get(des)      # a scenario's Des takes few distinct values
            if value is None:
                value = self._scaled_des[des] = self._scaled(des, f"Des({self.system.label(state)})")
            self._des[state] = value
        return value

    def des(self, state: StateKey) -> Fraction:
        return self._fraction(self._des_int(state))

    def successors(self, state: StateKey) -> frozenset:
        succ = self.system.successors(state)
        if not succ and self.conventions.dead_end is DeadEnd.STUTTER:
            return frozenset((state,))
        return succ

    def future(self, state: StateKey, k: int) -> frozenset:
        """``F^k(s)``, memoised: ``F^k(s)`` is the successors of ``F^(k-1)(s)``,
        computed upwards from the largest ``j <= k`` already known (no recursion)."""
        if k == 0:
            return frozenset((state,))
        found = self._futures.get((state, k))
        if found is not None:
            return found
        j = k - 1
        while j > 0 and (state, j) not in self._futures:
            j -= 1
        current = self._futures[(state, j)] if j else frozenset((state,))
        for step in range(j + 1, k + 1):
            out: set = set()
            for x in current:
                out.update(self.successors(x))
            current = self._futures[(state, step)] = frozenset(out)
        return current

    def _min_des_of_future(self, state: StateKey, k: int) -> int | None:
        """``min Des`` over ``F^k(state)``, ``None`` when it is empty; memoised."""
        if k == 0:
            return self._des_int(state)
        key = (state, k)
        if key in self._min_des:
            return self._min_des[key]
        des = self._des_int
        found = self._min_des[key] = min((des(x) for x in self.future(state, k)), default=None)
        return found

    def _bnf_now(self, action: ActionName) -> dict[StateKey, int]:
        """The memo of ``Bnf(action, s, 0)`` by state."""
        found = self._bnf0.get(action)
        if found is None:
            found = self._bnf0[action] = {}
        return found

    def _bnf_int(self, action: ActionName, state: StateKey, k: int) -> int:
        cache: dict = self._bnf_now(action) if k == 0 else self._bnf
        key = state if k == 0 else (action, state, k)
        found = cache.get(key)
        if found is None:
            results = self.system.results(action, state)
            if results is None:
                found = self._inapplicable
            elif k == 0:
                des_cache, des = self._des, self._des_int
                found = min(v if (v := des_cache.get(r)) is not None else des(r) for r in results)
            else:
                values = [m for r in results if (m := self._min_des_of_future(r, k)) is not None]
                found = min(values) if values else self._inf_empty
            cache[key] = found
        return found

    def bnf(self, action: ActionName, state: StateKey, k: int = 0) -> Fraction:
        """``Bnf(a, s, k)``, memoised."""
        return self._fraction(self._bnf_int(action, state, k))

    def _undesirability(self, state: StateKey, k: int) -> tuple[int, int]:
        """(max, min) of ``1 - Des`` over ``F^k(s)``."""
        key = (state, k)
        found = self._undes_agg.get(key)
        if found is None:
            values = [u for _, u in self._future_undesirability(state, k)]
            found = (max(values), min(values)) if values else (self._sup_empty, self._inf_empty)
            self._undes_agg[key] = found
        return found

    def _future_undesirability(self, state: StateKey, k: int) -> list[tuple[StateKey, int]]:
        """``(s', 1 - Des(s'))`` for ``s'`` in ``F^k(s)``, shared by every action."""
        key = (state, k)
        found = self._future_undes.get(key)
        if found is None:
            one, des = self._one, self._des_int
            found = self._future_undes[key] = [(x, one - des(x)) for x in self.future(state, k)]
        return found

    def _action_aggregates(self, action: ActionName, state: StateKey, k: int) -> tuple[int, int, int, int]:
        """(max, min) of ``Bnf(a, s')`` and (max, min) of ``min(1 - Des(s'), Bnf(a, s'))`` over ``F^k(s)``."""
        key = (action, state, k)
        found = self._action_agg.get(key)
        if found is not None:
            return found
        pairs = self._future_undesirability(state, k)
        if not pairs:
            found = (self._sup_empty, self._inf_empty, self._sup_empty, self._inf_empty)
        else:
            bnf_cache, des_cache, des = self._bnf_now(action), self._des, self._des_int
            results_of, inapplicable = self.system.results, self._inapplicable
            max_b = max_m = -1
            min_b = min_m = self._one + 1
            for x, u in pairs:
                b = bnf_cache.get(x)
                if b is None:  # Bnf(a, x, 0), as in _bnf_int, inlined: this is the hot loop
                    results = results_of(action, x)
                    if results is None:
                        b = inapplicable
                    else:
                        b = min(v if (v := des_cache.get(r)) is not None else des(r) for r in results)
                    bnf_cache[x] = b
                m = u if u < b else b
                if b > max_b:
                    max_b = b
                if b < min_b:
                    min_b = b
                if m > max_m:
                    max_m = m
                if m < min_m:
                    min_m = m
            found = (max_b, min_b, max_m, min_m)
        self._action_agg[key] = found
        return found

    # -- opportunities ----------------------------------------------------------
    def _degree(self, kind: int, action: ActionName, state: StateKey, k: int) -> tuple[int, int]:
        """``(degree, benefit term)`` of ``Opp_kind(action, state, k)``, as integers over ``D``."""
        undes_now = self._one - self._des_int(state)
        if kind == 0:
            if k != 0:
                raise ValueError("Opp_0 is defined for k = 0 only")
            benefit = self._bnf_int(action, state, 0)
            return min(undes_now, benefit), benefit
        if 1 <= kind <= 4:
            max_b, min_b, max_m, min_m = self._action_aggregates(action, state, k)
            if kind == 1:
                return min(undes_now, max_b), max_b
            if kind == 2:
                return min(undes_now, min_b), min_b
            return (max_m, max_b) if kind == 3 else (min_m, min_b)
        if kind in (5, 6):
            max_u, min_u = self._undesirability(state, k)
            benefit = self._bnf_int(action, state, k)
            return min(max_u if kind == 5 else min_u, benefit), benefit
        raise ValueError(f"there is no opportunity type {kind}")

    def opportunity(self, kind: int, action: ActionName, state: StateKey, k: int) -> Opportunity:
        """``Opp_kind(action, state, k)`` with its benefit term."""
        degree, benefit = self._degree(kind, action, state, k)
        return Opportunity(kind, action, state, k, self._fraction(degree), self._fraction(benefit))

    def degree(self, kind: int, action: ActionName, state: StateKey, k: int) -> Fraction:
        return self.opportunity(kind, action, state, k).degree

    def pool(self, state: StateKey, lookahead: int) -> Iterator[Opportunity]:
        """Every ``Opp_i(a, s, k)`` EqM looks at, zero degrees included."""
        for kind, k in pool_indices(lookahead):
            for action in self.system.actions:
                yield self.opportunity(kind, action, state, k)

    def _ranked(self, state: StateKey, lookahead: int) -> list[tuple]:
        """The inferred opportunities of the pool as integer records
        ``(-degree, kind, -benefit, k, action)``, best first: over the common
        denominator these order exactly as :meth:`Opportunity.sort_key` does
        (the source is EqM's for all).  The same degrees as :meth:`_degree`,
        computed per action and k once for the types that share their terms."""
        degree = self._degree
        records = []
        for action in self.system.actions:
            d, b = degree(0, action, state, 0)
            if d > 0:
                records.append((-d, 0, -b, 0, action))
            for k in range(1, lookahead + 1):
                for kind in range(1, 7):
                    d, b = degree(kind, action, state, k)
                    if d > 0:
                        records.append((-d, kind, -b, k, action))
        records.sort()
        return records

    def _opportunity_of(self, state: StateKey):
        fraction = self._fraction

        def make(record: tuple) -> Opportunity:
            neg_degree, kind, neg_benefit, k, action = record
            return Opportunity(kind, action, state, k, fraction(-neg_degree), fraction(-neg_benefit))
        return make

    def opportunities(self, state: StateKey, lookahead: int) -> list[Opportunity]:
        """The inferred opportunities (degree > 0), best first."""
        return list(self.evaluate(state, lookahead).opportunities)

    def eq(self, state: StateKey, lookahead: int) -> Fraction:
        """``Eq(s, K) = 1 - max`` degree (1 when nothing is inferred)."""
        return self.evaluate(state, lookahead).eq

    def evaluate(self, state: StateKey, lookahead: int) -> Evaluation:
        """The evaluation of the pool at ``state``, once per (state, K): the
        integer records are ranked, and an :class:`Opportunity` is made only
        for the chosen one until the others are read."""
        key = (state, lookahead)
        found = self._evaluations.get(key)
        if found is None:
            ranked = self._ranked(state, lookahead)
            found = self._evaluations[key] = evaluation_from_ranked(
                state, lookahead, ranked[0] if ranked else None, lambda: ranked, self._opportunity_of(state))
        return found

    def eqm(self, state: StateKey, lookahead: int) -> Opportunity | None:
        """Algorithm 2: the chosen opportunity when ``Eq(s, K) < 1``, else ``None``."""
        return self.evaluate(state, lookahead).chosen
