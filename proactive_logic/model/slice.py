"""Slices: the finite part of a system that EqM needs at some states.

A slice is an :class:`~proactive_logic.model.system.ExplicitSystem`; engines
that need the whole system listed (ASP, SMT) evaluate a slice, and
``proactive export`` writes one.
"""

from __future__ import annotations

from typing import Iterable

from .naming import name_unnamed
from .system import DynamicSystem, ExplicitState, ExplicitSystem


def explicit_slice(
    system: DynamicSystem, roots: Iterable, lookahead: int, names: dict | None = None
) -> ExplicitSystem:
    """The part of ``system`` that EqM needs at ``roots`` with look-ahead ``lookahead``.

    Contains ``F^k(r)`` and ``F^k(a(r))`` for ``k <= lookahead``, and ``a(s')``
    for every ``s'`` in those ``F^k(r)``; free-run edges are listed from the
    states less than ``lookahead`` steps out, action edges from ``F^k(r)``.  EqM
    at a root with a look-ahead up to ``lookahead`` gives the same values on the
    slice as on ``system``; other states may be cut short.  States are named
    by ``names`` (atoms -> name) where given, else ``u1, u2, ...`` in the
    order of their sorted atoms (:mod:`~proactive_logic.model.naming`).
    """
    names = dict(names or {})
    roots = list(dict.fromkeys(roots))
    free_edges: dict = {}
    action_edges: dict = {a: {} for a in system.actions}
    states: set = set(roots)

    def walk(starts: Iterable, with_actions: bool) -> None:
        layer = set(starts)
        for depth in range(lookahead + 1):
            nxt = set()
            for s in layer:
                states.add(s)
                if with_actions:
                    for a in system.actions:
                        res = system.results(a, s)
                        if res is not None:
                            action_edges[a][s] = res
                            states.update(res)
                if depth < lookahead and s not in free_edges:
                    free_edges[s] = system.successors(s)
                    nxt.update(free_edges[s])
                elif depth < lookahead:
                    nxt.update(free_edges[s])
            layer = nxt

    walk(roots, with_actions=True)
    walk({x for a in system.actions for r in roots for x in (system.results(a, r) or ())}, with_actions=False)

    names = name_unnamed(states, system.atoms, names)
    ordered = sorted(states, key=lambda s: (s not in roots, names[s]))
    return ExplicitSystem(
        states={names[s]: ExplicitState(names[s], frozenset(system.atoms(s)), system.des(s)) for s in ordered},
        free_run={names[s]: frozenset(names[t] for t in succ) for s, succ in free_edges.items() if succ},
        action_map={
            a: {names[s]: frozenset(names[t] for t in res) for s, res in m.items()} for a, m in action_edges.items()
        },
        lookahead=lookahead,
    )
