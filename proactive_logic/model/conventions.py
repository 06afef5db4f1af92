"""The conventions of the EqM definitions, decided once.

The paper's formulas leave some cases open; every engine reads them from a
:class:`Conventions` value, and :data:`DEFAULT` is what ``proactive`` uses.

``F^0``
    ``F^0(s) = {s}`` (always; not a choice).
``dead_end``
    A state with no free-run successor.  ``NO_FUTURE`` (default): it has no
    future, ``F^k(s) = {}`` for ``k >= 1``.  ``STUTTER``: it stays where it is,
    ``f(s, null, s)``.
``sup_empty`` / ``inf_empty``
    The value of ``max`` / ``min`` over an empty set of degrees.  Default 0 for
    both: "no future, no opportunity".  Fuzzy logic's usual ``inf {} = 1`` is
    the alternative ``inf_empty = 1``.
Benefit
    ``Bnf(a, s, k) = min { Des(s') : s' in F^k(a(s)) }`` where ``a(s)`` is the
    set of result states.  When ``a`` is not applicable in ``s`` the benefit is
    :data:`INAPPLICABLE_BENEFIT` (0) whatever the other conventions say; when
    ``F^k(a(s))`` is empty it is ``inf_empty``.
Look-ahead
    ``Opp_0`` is evaluated at ``k = 0``; ``Opp_1 .. Opp_6`` at ``1 <= k <= K``
    (:func:`pool_indices`).  An opportunity is *inferred* when its degree is > 0.
Equilibrium
    ``Eq(s, K) = 1 - max`` of the degrees of the pool; 1 when nothing is inferred.
Ties
    :func:`proactive_logic.model.opportunity.choose` takes the highest degree, then the lowest
    type, then the highest benefit, then the smallest ``k``, then the action
    name in code-point order: a total order, independent of iteration order.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from fractions import Fraction
from typing import Iterator

from ..exact import ONE, ZERO

INAPPLICABLE_BENEFIT = ZERO

MAX_LOOKAHEAD = 10_000
"""The largest look-ahead K accepted anywhere (files, command line, explicit
systems built in Python): K = 1000 takes seconds on a long chain, 10,000 about
a minute; beyond that a run only looks as if it never ends."""
MAX_LENGTH = 100_000
"""The largest trace length H of ``check`` (files and command line); the
checkers stop at the longest trace of an acyclic loop whatever H is."""


class DeadEnd(str, Enum):
    NO_FUTURE = "no-future"
    STUTTER = "stutter"


@dataclass(frozen=True)
class Conventions:
    """How empty sets and dead ends are read; see the module text."""

    name: str = "default"
    dead_end: DeadEnd = DeadEnd.NO_FUTURE
    sup_empty: Fraction = ZERO
    inf_empty: Fraction = ZERO


DEFAULT = Conventions()
INF_EMPTY_ONE = Conventions(name="inf-empty-one", inf_empty=ONE)
STUTTERING = Conventions(name="stutter", dead_end=DeadEnd.STUTTER)
NAMED = {c.name: c for c in (DEFAULT, INF_EMPTY_ONE, STUTTERING)}


def pool_indices(lookahead: int) -> Iterator[tuple[int, int]]:
    """The (type, k) pairs EqM looks at with look-ahead ``lookahead``."""
    yield 0, 0
    for k in range(1, lookahead + 1):
        for kind in range(1, 7):
            yield kind, k
