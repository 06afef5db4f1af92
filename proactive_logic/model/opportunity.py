"""Opportunities, the evaluation of a pool, Eq and the choice: defined once.

Every engine and the pipeline build a pool of :class:`Opportunity` values and
call :func:`evaluation_from_pool`; nothing else computes ``Eq`` or the
choice.  Ties are broken by :meth:`Opportunity.sort_key` (see
:mod:`proactive_logic.model.conventions`).
"""

from __future__ import annotations

import bisect

from dataclasses import dataclass, field
from functools import cached_property
from fractions import Fraction
from typing import Callable, Iterable, Sequence

from ..exact import ONE
from ..vocabulary import Source
from .system import ActionName, StateKey


@dataclass(frozen=True, order=False)
class Opportunity:
    """<alpha, s, Opp_kind, k, degree>, with the benefit used to break ties.

    ``benefit`` is the benefit term of the type's formula: ``Bnf(a,s)`` for
    type 0, ``max``/``min`` of ``Bnf(a,s')`` over ``F^k(s)`` for types 1, 3 /
    2, 4, and ``Bnf(a,s,k)`` for types 5 and 6.
    """

    kind: int
    action: ActionName
    state: StateKey
    k: int
    degree: Fraction
    benefit: Fraction
    source: Source = Source.EQM
    human: str | None = None
    """Several humans: whom a HIRR opportunity serves (a human's name, or
    ``ann+ben`` for a collective intention); ``None`` otherwise."""

    @property
    def acts_in(self) -> int:
        """When the robot acts: now (0) for types 0, 5 and 6 -- ``Bnf(a, s, k)``
        is the benefit of acting *now*, seen k steps later --, in k steps for
        types 1 to 4, whose benefit is that of acting in a state of ``F^k(s)``."""
        return self.k if 1 <= self.kind <= 4 else 0

    def sort_key(self) -> tuple:
        """Best first: degree, then type, benefit, k, action name (see conventions),
        then the source and whom it serves (several humans)."""
        return (-self.degree, self.kind, -self.benefit, self.k, self.action, self.source, self.human or "")


def best_first(pool: Iterable[Opportunity]) -> list[Opportunity]:
    """The inferred opportunities of a pool (degree > 0), best first."""
    return sorted((o for o in pool if o.degree > 0), key=Opportunity.sort_key)


def choose(pool: Iterable[Opportunity]) -> Opportunity | None:
    """The deterministic ``choose()``: the best inferred opportunity, or ``None``."""
    return evaluation_from_pool(None, 0, pool).chosen


@dataclass(frozen=True)
class Evaluation:
    """A pool evaluated at one state: Eq, the inferred opportunities (best
    first), the argmax set of Algorithm 2 and the chosen opportunity.

    For EqM's own pool ``eq`` is Eq(s, K); for a mode's pooled opportunities
    (HIRR's and EqM's) it is 1 minus the highest degree of that pool.
    ``opportunities`` and ``argmax`` are built when first read: an engine
    that ranks integer records (:func:`evaluation_from_ranked`) makes
    :class:`Opportunity` values only for what is reported.
    """

    state: StateKey
    lookahead: int
    eq: Fraction
    chosen: Opportunity | None
    _rank: Callable[[], Sequence] = field(repr=False, compare=False)
    _make: Callable[[object], Opportunity] = field(repr=False, compare=False)

    @cached_property
    def opportunities(self) -> tuple[Opportunity, ...]:
        make = self._make
        return tuple(make(r) for r in self._rank())

    @cached_property
    def argmax(self) -> tuple[Opportunity, ...]:
        return tuple(o for o in self.opportunities if o.degree == self.chosen.degree)  # type: ignore[union-attr]


def _identity(o):
    return o


def evaluation_from_pool(state: StateKey, lookahead: int, pool: Iterable[Opportunity],
                         ranked: Sequence[Opportunity] = ()) -> Evaluation:
    """The one definition of ``Eq(s, K) = 1 - max`` degree (1 when nothing is
    inferred) and of the choice (the best inferred opportunity); ``ranked``: more of
    the pool, inferred and best first already (an engine's evaluation), merged in."""
    inferred = best_first(pool)
    if ranked:
        merged = list(ranked)
        for o in reversed(inferred):       # where the order puts it, before equal keys: as a stable sort would
            merged.insert(bisect.bisect_left(merged, o.sort_key(), key=Opportunity.sort_key), o)
        inferred = merged
    return evaluation_from_ranked(state, lookahead, inferred[0] if inferred else None, lambda: inferred, _identity)


def evaluation_from_ranked(state: StateKey, lookahead: int, best: object, rank: Callable[[], Sequence],
                           make: Callable[[object], Opportunity]) -> Evaluation:
    """The evaluation whose best inferred entry is ``best`` (``None`` when
    nothing is inferred) and whose inferred entries, best first in the order
    of :meth:`Opportunity.sort_key`, are ``rank()`` (called when first read);
    ``make(entry)`` is the entry's :class:`Opportunity` (the identity for a
    pool of them; an engine may rank integer records ordered as ``sort_key``)."""
    chosen = make(best) if best is not None else None
    return Evaluation(state, lookahead, ONE - chosen.degree if chosen is not None else ONE, chosen, rank, make)
