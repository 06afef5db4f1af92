"""Ground a PDDL task once (Fast Downward's translator, in-process) and answer
many exact optimal-cost queries ``(state, goal)`` by in-process search.

Public API::

    ground_task(domain, problem, actions=None, extra_atoms=()) -> GroundTask
    Unsupported, UngroundedAtom

Query-state semantics (closed world over the task's atoms):

* atoms of the task (``task.atoms``) are true iff listed in the state;
* atoms of *static* predicates (changed by no action of the domain and not
  mentioned in ``extra_atoms``) were compiled away by the grounder using the
  problem's init: they are always as in init.  A state listing a static atom
  that is false in init raises ``ValueError``; omitting a true one is ignored;
* atoms of predicates unknown to the domain (e.g. a ``time(3)`` clock) cannot
  influence any action and are ignored (a goal on them is decided by the state);
* with ``targets`` (a grounding restricted by relevance), an atom that no
  relevant pattern matches is ignored: no action kept reads it;
* an atom of a fluent predicate that is not in ``task.atoms`` was not relaxed
  reachable from ``init ∪ extra_atoms`` -> ``UngroundedAtom`` (the grounding
  would be unsound for that state; pass it in ``extra_atoms``).

Soundness of ``extra_atoms``: see ``fd_grounder``; every state whose atoms lie
in the relaxed closure of ``init ∪ extra_atoms`` has all its successors,
recursively, covered by the ground actions.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Iterable

from ..vocabulary import PlanStatus

from .atom_text import normalize_atom, parse_atom
from .fd_translate import RawGrounding, Unsupported, ground_with_fd
from .relevance import Relevant, Targets

__all__ = ["GroundTask", "GroundOp", "Effect", "PlanAnswer", "ground_task",
           "Unsupported", "UngroundedAtom", "from_raw"]


class UngroundedAtom(ValueError):
    """A query mentions a fluent atom outside the grounded (reachable) atoms."""


@dataclass(frozen=True)
class Effect:
    """A (possibly conditional) effect, stored as atom-index tuples (the search
    builds compact bitmasks over the atoms relevant to a goal: :mod:`.search`)."""
    cond_pos_atoms: tuple[int, ...]
    cond_neg_atoms: tuple[int, ...]
    add_atoms: tuple[int, ...]
    delete_atoms: tuple[int, ...]

    @cached_property
    def conditional(self) -> bool:
        return bool(self.cond_pos_atoms or self.cond_neg_atoms)


@dataclass(frozen=True)
class GroundOp:
    """A ground action over ``GroundTask.atoms`` (indices).  ``effects``
    lists every effect (unconditional ones have empty conditions).
    Semantics: conditions read the old state; deletes, then adds (add wins).
    """
    name: str
    cost: int
    pre_pos_atoms: tuple[int, ...]
    pre_neg_atoms: tuple[int, ...]
    effects: tuple[Effect, ...]

    def touched_atoms(self) -> set[int]:
        """Every atom some effect of this op may change."""
        return {i for e in self.effects for i in e.add_atoms + e.delete_atoms}

    def read_atoms(self) -> set[int]:
        """Every atom the precondition or an effect condition reads."""
        out = set(self.pre_pos_atoms) | set(self.pre_neg_atoms)
        for e in self.effects:
            out.update(e.cond_pos_atoms)
            out.update(e.cond_neg_atoms)
        return out


SKIP, MISSING = -1, -2
"""How :meth:`GroundTask.state_indices` reads an atom the task has no index for."""


@dataclass(frozen=True, eq=False)
class GroundTask:
    """The grounded task.  Atoms are ``"pred(a,b)"`` strings, lowercase."""
    atoms: tuple[str, ...]
    actions: tuple[GroundOp, ...]
    init: frozenset[str]                 # fluent atoms true in the problem's init
    static_true: frozenset[str]          # static atoms (compiled away) true in init
    fluent_predicates: frozenset[str]
    predicates: frozenset[str]
    metric: bool                         # (:metric minimize (total-cost)) present
    atom_index: dict[str, int] = field(repr=False)
    touching: tuple[tuple[int, ...], ...] = field(repr=False)  # atom -> ops changing it
    ops_by_name: dict[str, tuple[int, ...]] = field(repr=False)
    compiled: dict = field(default_factory=dict, repr=False)  # search structures per goal (search.compile_for)
    relevant: Relevant | None = field(default=None, repr=False)  # restricted to these (relevance); None: whole
    _read: dict = field(default_factory=dict, repr=False)  # a query atom -> its index, SKIP or MISSING
    _goals: dict = field(default_factory=dict, repr=False)  # (pos, neg) -> their indices, when the state is not read

    def state_indices(self, state: Iterable[str]) -> list[int]:
        """Atom indices of a query state (see module docstring for the rules); what each
        atom is read as is decided once per atom text."""
        bits = []
        read = self._read
        missing = []
        for raw in state:
            i = read.get(raw)
            if i is None:
                i = read[raw] = self._read_atom(raw)
            if i >= 0:
                bits.append(i)
            elif i == MISSING:
                missing.append(normalize_atom(raw))
        if missing:
            raise UngroundedAtom("atoms not relaxed-reachable from init ∪ extra_atoms: %s"
                                 % sorted(missing))
        return bits

    def _read_atom(self, raw: str) -> int:
        idx = self.atom_index
        a = raw if raw in idx else normalize_atom(raw)
        i = idx.get(a)
        if i is not None:
            return i
        pred, args = parse_atom(a)
        if pred not in self.predicates or a in self.static_true:
            return SKIP
        if self.relevant is not None and not self.relevant.matches(pred, args):
            return SKIP  # nothing the grounding serves reads it
        if pred in self.fluent_predicates:
            return MISSING
        raise ValueError("static atom %s is false in the problem's init; "
                         "pass it in extra_atoms to make %s fluent" % (a, pred))

    def goal_indices(self, goal_pos: Iterable[str], goal_neg: Iterable[str],
                     state: frozenset[str]) -> tuple[list[int], list[int]] | None:
        """Goal atom indices (pos, neg), or None if statically unreachable; kept per goal when
        every goal atom has an index (the answer does not read the state then)."""
        key = (tuple(goal_pos), tuple(goal_neg))
        found = self._goals.get(key)
        if found is not None:
            return list(found[0]), list(found[1])
        gp: list[int] = []
        gn: list[int] = []
        pos, neg = [normalize_atom(a) for a in key[0]], [normalize_atom(a) for a in key[1]]
        if all(a in self.atom_index for a in (*pos, *neg)):
            gp, gn = [self.atom_index[a] for a in pos], [self.atom_index[a] for a in neg]
            self._goals[key] = (tuple(gp), tuple(gn))
            return gp, gn
        st = _Normalised(state)
        for atoms, found, wanted in ((goal_pos, gp, True), (goal_neg, gn, False)):
            for raw in atoms:
                a = normalize_atom(raw)
                i = self.atom_index.get(a)
                if i is not None:
                    found.append(i)
                elif self._constant_truth(a, st) != wanted:
                    return None
        return gp, gn

    def observed_ops(self, observations: Iterable[str]) -> tuple[frozenset[int], ...]:
        """For each observed action name, the ground ops of that name (none: it is not in the task)."""
        return tuple(frozenset(self.ops_by_name.get(normalize_atom(o), ())) for o in observations)

    @cached_property
    def conditional(self) -> bool:
        """Whether some op has a conditional effect (Fast Downward's LM-cut takes none)."""
        return any(e.conditional for op in self.actions for e in op.effects)

    def _constant_truth(self, a: str, state) -> bool:
        """Truth of an atom no ground action can change (outside ``atoms``)."""
        pred = parse_atom(a)[0]
        if pred not in self.predicates:
            return a in state
        if pred in self.fluent_predicates:
            return False        # unreachable fluent atom: never true
        return a in self.static_true



@dataclass(frozen=True)
class PlanAnswer:
    """Result of a search: ``solved`` (``plan`` is a cheapest one, of ``cost``),
    ``unsolvable`` (proved), or ``budget`` (stopped by its budget or time):
    then ``lower`` is a proved lower bound on the cheapest cost when the
    search has one, and ``upper`` the cost of the cheapest plan it found
    (``plan``), not proved cheapest."""
    status: PlanStatus  # solved, unsolvable or budget
    cost: int | None
    plan: tuple[str, ...] | None
    expanded: int
    seconds: float
    lower: int | None = None
    upper: int | None = None



def from_raw(raw: RawGrounding) -> GroundTask:
    """Wrap FD's ground output (already atom-indexed) into a GroundTask."""
    atoms = raw.fluent_atoms
    ops = []
    for ra in raw.actions:
        pre_pos = tuple(sorted({i for i, neg in ra.pre if not neg}))
        pre_neg = tuple(sorted({i for i, neg in ra.pre if neg}))
        if set(pre_pos) & set(pre_neg):
            continue
        grouped: dict[tuple, tuple[list[int], list[int]]] = {}
        for cond, atom, is_del in ra.effects:
            cp = tuple(sorted({i for i, neg in cond if not neg}))
            cn = tuple(sorted({i for i, neg in cond if neg}))
            if set(cp) & set(cn):
                continue
            grouped.setdefault((cp, cn), ([], []))[1 if is_del else 0].append(atom)
        effects = tuple(Effect(cp, cn, tuple(ad), tuple(de)) for (cp, cn), (ad, de) in grouped.items())
        ops.append(GroundOp(ra.name, ra.cost, pre_pos, pre_neg, effects))
    touching: list[list[int]] = [[] for _ in atoms]
    by_name: dict[str, list[int]] = {}
    for k, op in enumerate(ops):
        by_name.setdefault(op.name, []).append(k)
        for i in op.touched_atoms():
            touching[i].append(k)
    return GroundTask(
        atoms=atoms, actions=tuple(ops), init=raw.init, static_true=raw.static_true,
        fluent_predicates=raw.fluent_predicates, predicates=raw.predicates,
        metric=raw.metric, atom_index={a: i for i, a in enumerate(atoms)},
        touching=tuple(tuple(t) for t in touching),
        ops_by_name={n: tuple(v) for n, v in by_name.items()}, relevant=raw.relevant)


def ground_task(domain: str | Path, problem: str | Path,
                actions: Iterable[str] | None = None,
                extra_atoms: Iterable[str] = (), targets: Targets | None = None) -> GroundTask:
    """Ground once with Fast Downward's translator (in-process).

    ``actions``: restrict to these PDDL action schema names (None = all).
    ``extra_atoms``: atoms query states may contain beyond init; grounding is
    relaxed-reachable from ``init ∪ extra_atoms`` and their predicates are
    kept fluent.  ``targets``: only the part of the task relevant to these
    goal atoms and observed actions (:mod:`.relevance`; ``None``: all of it);
    queries for other goals or observations are not covered.  Raises
    ``Unsupported`` for derived predicates/axioms.
    """
    extra = tuple(normalize_atom(a) for a in extra_atoms)
    return from_raw(ground_with_fd(domain, problem, actions, extra, targets))


class _Normalised:
    """A query state's atoms in canonical text, computed only when an atom
    outside the task is asked about (the common case never needs it)."""

    def __init__(self, state: Iterable[str]) -> None:
        self._state, self._atoms = state, None

    def __contains__(self, atom: str) -> bool:
        if self._atoms is None:
            self._atoms = {normalize_atom(a) for a in self._state}
        return atom in self._atoms
