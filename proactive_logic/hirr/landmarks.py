"""Fact landmarks of a grounded task and the best supporters of its delete relaxation.

One job: the two delete-relaxation analyses the fast recognisers
(:mod:`.heuristic_recognition`) are built on, over a
:class:`~.grounded.GroundTask` (deletes ignored; a conditional effect's
conditions are preconditions of what it adds).  A negative condition
``not p`` is read as a fact of its own, "p is false" (index ``n + i`` for
atom ``i`` of ``n``), true at the start when ``p`` is not and added by the
actions that delete ``p``, the usual compilation of negative conditions
(the facts of Fast Downward's finite-domain variables): a door that must
not be locked makes unlocking it a landmark.  Only the negations some
condition reads are facts (:func:`negations`).

Landmarks (:func:`fact_landmarks`)
    ``LM(p)``, for every atom ``p`` reachable in the relaxation, is the set of
    atoms true at some point before ``p`` (and ``p`` itself) in *every*
    relaxed plan from the start, hence in every real plan: the label
    propagation of Zhu and Givan (2003), the h^1 landmarks of Keyder, Richter
    and Helmert (2010), computed to its fixpoint

        LM(p) = {p}                                     p true at the start
        LM(p) = {p} ∪ ⋂ over achievers a of ⋃ over q ∈ pre(a) of LM(q)

    It finds every causal fact landmark of the delete relaxation, a superset
    of what Hoffmann, Porteous and Sebastia's (2004) back-chaining with
    verification finds (which Pereira, Oren and Meneguzzi 2017 use).  Sets
    are Python integers over atom indices.  ``None``: not reachable.

Best supporters (:func:`relaxed_plan`)
    h_add (Bonet and Geffner 2001) by a generalised Dijkstra from the start;
    a fact's best supporter is a cheapest achiever, among equally cheap ones
    the first that is in ``preferred`` (the observed actions), else the
    first in the task's order; a relaxed plan for a goal is the supporters
    collected backwards from its atoms.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass
from typing import Iterable, Sequence

from .grounded import GroundTask


@dataclass(frozen=True)
class _Supports:
    """Each (op, effect) that adds something, as (op index, preconditions, adds)."""
    ops: tuple[int, ...]
    pre: tuple[tuple[int, ...], ...]
    adds: tuple[tuple[int, ...], ...]
    by_pre: tuple[tuple[int, ...], ...]  # atom -> supports that read it


def negations(task: GroundTask) -> frozenset[int]:
    """The atoms whose negation some precondition or effect condition reads."""
    found = task.compiled.get("read negations")
    if found is None:
        found = task.compiled["read negations"] = frozenset(
            i for op in task.actions for i in (*op.pre_neg_atoms, *(j for e in op.effects for j in e.cond_neg_atoms)))
    return found


def facts_of(task: GroundTask, atoms: Iterable[int]) -> list[int]:
    """The relaxation's facts true in a state of these atoms: the atoms and the
    read negations of the atoms not in it."""
    n = len(task.atoms)
    true = set(atoms)
    return sorted(true | {n + i for i in negations(task) if i not in true})


def _supports(task: GroundTask) -> _Supports:
    cached = task.compiled.get("relaxed supports")
    if cached is not None:
        return cached
    n = len(task.atoms)
    negated = negations(task)
    ops, pre, adds = [], [], []
    by_pre: list[list[int]] = [[] for _ in range(2 * n)]
    for k, op in enumerate(task.actions):
        for e in op.effects:
            added = tuple(e.add_atoms) + tuple(n + d for d in e.delete_atoms if d in negated)
            if not added:
                continue
            needed = tuple(sorted(set(op.pre_pos_atoms) | set(e.cond_pos_atoms)
                                  | {n + j for j in (*op.pre_neg_atoms, *e.cond_neg_atoms)}))
            for q in needed:
                by_pre[q].append(len(ops))
            ops.append(k)
            pre.append(needed)
            adds.append(added)
    found = task.compiled["relaxed supports"] = _Supports(tuple(ops), tuple(pre), tuple(adds),
                                                          tuple(tuple(b) for b in by_pre))
    return found


def fact_landmarks(task: GroundTask, start: Iterable[int]) -> list[int | None]:
    """``LM(p)`` for every fact (see the module text; ``start``: the facts true at
    the start, :func:`facts_of`), as a bit set; ``None``: unreachable."""
    s = _supports(task)
    labels: list[int | None] = [None] * (2 * len(task.atoms))
    for i in start:
        labels[i] = 1 << i
    queue = list(range(len(s.ops)))
    waiting = set(queue)
    while queue:
        j = queue.pop()
        waiting.discard(j)
        label = 0
        for q in s.pre[j]:
            known = labels[q]
            if known is None:
                break
            label |= known
        else:
            for p in s.adds[j]:
                new = label | (1 << p)
                old = labels[p]
                merged = new if old is None else old & new
                if merged != old:
                    labels[p] = merged
                    for k in s.by_pre[p]:
                        if k not in waiting:
                            waiting.add(k)
                            queue.append(k)
    return labels


def hmax(task: GroundTask, start: Iterable[int]) -> list[int | None]:
    """h^max (Bonet and Geffner 2001) of every fact from the facts ``start``
    (:func:`facts_of`): the cost of the costliest chain of preconditions that
    reaches it, a lower bound on the cost of any plan that makes it true
    (``None``: unreachable even in the relaxation, so by no plan)."""
    s = _supports(task)
    missing = [len(p) for p in s.pre]
    cost: dict[int, int] = {}
    heap = [(0, i) for i in set(start)]
    settled: set[int] = set()

    def offer(j: int) -> None:
        c = task.actions[s.ops[j]].cost + max((cost[q] for q in s.pre[j]), default=0)
        for p in s.adds[j]:
            if p not in settled:
                heapq.heappush(heap, (c, p))

    for j, m in enumerate(missing):
        if m == 0:
            offer(j)
    while heap:
        c, p = heapq.heappop(heap)
        if p in settled:
            continue
        settled.add(p)
        cost[p] = c
        for j in s.by_pre[p]:
            missing[j] -= 1
            if missing[j] == 0:
                offer(j)
    return [cost.get(i) for i in range(2 * len(task.atoms))]


def relaxed_plan(task: GroundTask, start: Iterable[int], goal: Sequence[int],
                 preferred: frozenset[int] = frozenset()) -> frozenset[int] | None:
    """The ops of an h_add relaxed plan from the facts ``start`` (:func:`facts_of`) to
    the facts ``goal`` (``None``: some goal fact is unreachable), supporters chosen as
    the module text says."""
    supporter = _best_supporters(task, tuple(sorted(set(start))), preferred)
    s = _supports(task)
    plan: set[int] = set()
    done: set[int] = set()
    todo = list(goal)
    while todo:
        p = todo.pop()
        if p in done:
            continue
        done.add(p)
        j = supporter.get(p)
        if j is None:
            if p in supporter:  # true at the start
                continue
            return None
        plan.add(s.ops[j])
        todo.extend(s.pre[j])
    return frozenset(plan)


def _best_supporters(task: GroundTask, start: tuple[int, ...], preferred: frozenset[int]) -> dict[int, int | None]:
    key = ("best supporters", start, preferred)
    found = task.compiled.get(key)
    if found is not None:
        return found
    s = _supports(task)
    missing = [len(p) for p in s.pre]
    cost = {i: 0 for i in start}
    supporter: dict[int, int | None] = {i: None for i in start}
    heap = [(0, i) for i in start]
    settled: set[int] = set()
    pending = [j for j, m in enumerate(missing) if m == 0]

    def offer(j: int) -> None:
        c = task.actions[s.ops[j]].cost + sum(cost[q] for q in s.pre[j])
        for p in s.adds[j]:
            old = cost.get(p)
            better = old is None or c < old or (
                c == old and p not in settled and supporter.get(p) is not None
                and s.ops[j] in preferred and s.ops[supporter[p]] not in preferred)
            if better and p not in settled:
                cost[p] = c
                supporter[p] = j
                heapq.heappush(heap, (c, p))

    for j in pending:
        offer(j)
    while heap:
        c, p = heapq.heappop(heap)
        if p in settled or cost[p] != c:
            continue
        settled.add(p)
        for j in s.by_pre[p]:
            missing[j] -= 1
            if missing[j] == 0:
                offer(j)
    if len(task.compiled) > 256:
        task.compiled.clear()
    task.compiled[key] = supporter
    return supporter
