"""Slices and whole systems: the finite parts of a system that are written out.

A slice is an :class:`~proactive_logic.model.system.ExplicitSystem`; engines
that need the whole system listed (ASP, SMT) evaluate a slice
(:func:`explicit_slice`).  ``proactive export`` writes the whole system
reachable from the scenario's states (:func:`reachable_system`), or with
``--slice`` a :class:`ExplicitSlice` (:func:`marked_slice`): a slice that
says so, with the states it was made for, its look-ahead and, for every
state whose free-run or actions it leaves out, a mark, so that a question
whose answer needs what was left out is refused (:func:`outside_slice`)
instead of answered as if nothing followed or nothing applied.
"""

from __future__ import annotations

import gc
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Callable, Hashable, Iterable, Iterator, Mapping

from ..errors import ModelError
from .conventions import MAX_LOOKAHEAD
from .naming import (  # noqa: F401 (re-exported)
    SHORT, UNNAMED_PREFIX, atoms_of_label, digest_digits, key_named, name_unnamed, unnamed_form,
)
from .system import DynamicSystem, ExplicitState, ExplicitSystem, StateName

FREE_RUN = "free_run"
ACTIONS = "actions"
CUT_PARTS = (FREE_RUN, ACTIONS)
"""What a slice may leave out at a state: its free-run successors, the results of its actions."""

MAX_EXPORT_STATES = 250_000
"""``proactive export`` refuses, before writing, a whole system of more states
(``--max-states N`` raises the limit; ``--slice`` writes a slice instead).
Hiking's 59,905 states make a 29 MB file, written in about 5 s (``benchmarks/export.py``)."""


class TooManyStates(ModelError):
    """More states are reachable than a whole export may have (:data:`MAX_EXPORT_STATES`)."""


# -- the slice EqM needs ----------------------------------------------------------

@dataclass
class _Walk:
    """What :func:`_walk_slice` found: the states, the edges listed, and from
    which states the actions were listed."""

    roots: list
    states: set
    free_edges: dict
    action_edges: dict
    acted: set


def _walk_slice(system: DynamicSystem, roots: Iterable, lookahead: int, roots_free_run: bool = False) -> _Walk:
    roots = list(dict.fromkeys(roots))
    free_edges: dict = {}
    action_edges: dict = {a: {} for a in system.actions}
    states: set = set(roots)
    acted: set = set()

    def walk(starts: Iterable, with_actions: bool) -> None:
        layer = set(starts)
        for depth in range(lookahead + 1):
            nxt = set()
            for s in layer:
                states.add(s)
                if with_actions and s not in acted:
                    acted.add(s)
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
    if roots_free_run:  # a root's own successors, even at K = 0: whether it is a dead end is part of its answer
        for r in roots:
            if r not in free_edges:
                free_edges[r] = system.successors(r)
                states.update(free_edges[r])
    return _Walk(roots, states, free_edges, action_edges, acted)


def _listed(system: DynamicSystem, names: dict, order: list, free_edges: dict, action_edges: dict) -> dict:
    """The keyword arguments of an :class:`ExplicitSystem` listing ``order``
    under ``names``, every relation in the order of ``order``."""
    return dict(
        states={names[s]: ExplicitState(names[s], frozenset(system.atoms(s)), system.des(s)) for s in order},
        free_run={names[s]: frozenset(names[t] for t in succ) for s in order if (succ := free_edges.get(s))},
        action_map={
            a: {names[s]: frozenset(names[t] for t in res) for s in order if (res := m.get(s)) is not None}
            for a, m in action_edges.items()
        },
    )


def _listing_order(states: Iterable, roots: list, names: dict) -> list:
    """The roots, then the other named states by name, then the unnamed ones by name."""
    position = {r: i for i, r in enumerate(roots)}

    def key(s):
        name = names[s]
        if s in position:
            return (0, position[s], "")
        return (2 if unnamed_form(name) else 1, 0, name)
    return sorted(states, key=key)


def explicit_slice(
    system: DynamicSystem, roots: Iterable, lookahead: int, names: dict | None = None
) -> ExplicitSystem:
    """The part of ``system`` that EqM needs at ``roots`` with look-ahead ``lookahead``.

    Contains ``F^k(r)`` and ``F^k(a(r))`` for ``k <= lookahead``, and ``a(s')``
    for every ``s'`` in those ``F^k(r)``; free-run edges are listed from the
    states less than ``lookahead`` steps out, action edges from ``F^k(r)``.  EqM
    at a root with a look-ahead up to ``lookahead`` gives the same values on the
    slice as on ``system``; other states may be cut short.  States are named
    by ``names`` (atoms -> name) where given, else by the digests of their
    atoms (:mod:`~proactive_logic.model.naming`).
    """
    walk = _walk_slice(system, roots, lookahead)
    names = name_unnamed(walk.states, system.atoms, dict(names or {}))
    roots = set(walk.roots)
    ordered = sorted(walk.states, key=lambda s: (s not in roots, names[s]))
    return ExplicitSystem(**_listed(system, names, ordered, walk.free_edges, walk.action_edges), lookahead=lookahead)


# -- a slice that says so ---------------------------------------------------------

@dataclass(frozen=True)
class SliceInfo:
    """What a slice says of itself: the ``"slice"`` object of the file.

    ``states``: the states it was made for; ``lookahead``: the K it was made
    with; ``cut``: for every state where it lists less than the system has,
    what it leaves out (``free_run``, ``actions`` or both).  A state not in
    ``cut`` is listed whole: its successors and the results of every action
    applicable there (an action not listed there does not apply)."""

    states: tuple[StateName, ...]
    lookahead: int
    cut: Mapping[StateName, frozenset[str]] = field(default_factory=dict)

    def cut_free_run(self, state: StateName) -> bool:
        return FREE_RUN in self.cut.get(state, ())

    def cut_actions(self, state: StateName) -> bool:
        return ACTIONS in self.cut.get(state, ())


@dataclass(frozen=True)
class ExplicitSlice(ExplicitSystem):
    """An :class:`ExplicitSystem` that is a slice of a larger system (:class:`SliceInfo`)."""

    slice: SliceInfo = field(default_factory=lambda: SliceInfo((), 0))

    def __post_init__(self) -> None:
        super().__post_init__()
        info = self.slice
        if not isinstance(info.lookahead, int) or isinstance(info.lookahead, bool) or not 0 <= info.lookahead <= MAX_LOOKAHEAD:
            raise ModelError("slice.lookahead", f"must be a whole number from 0 to {MAX_LOOKAHEAD}, got {info.lookahead!r}")
        if not info.states:
            raise ModelError("slice.states", "a slice is made for at least one state")
        for i, name in enumerate(info.states):
            if name not in self.states:
                raise ModelError(f"slice.states[{i}]", f"unknown state {name!r}")
        for name, parts in info.cut.items():
            if name not in self.states:
                raise ModelError(f"slice.cut.{name}", f"unknown state {name!r}")
            if not parts or not set(parts) <= set(CUT_PARTS):
                raise ModelError(f"slice.cut.{name}", f"expected some of {', '.join(CUT_PARTS)}, got {sorted(parts)}")


def marked_slice(system: DynamicSystem, roots: Iterable, lookahead: int, names: dict | None = None,
                 keys_are_names: bool = False) -> ExplicitSlice:
    """:func:`explicit_slice` at ``roots``, as an :class:`ExplicitSlice`: each
    root's successors listed even at ``lookahead`` 0, and every state where
    the slice lists less than ``system`` has marked cut (a state whose
    successors were not asked for but has none, or where no action applies,
    is listed whole; ``keys_are_names``: the system's states are their names, an explicit system's)."""
    walk = _walk_slice(system, roots, lookahead, roots_free_run=True)
    names = {s: s for s in walk.states} if keys_are_names else name_unnamed(walk.states, system.atoms, dict(names or {}))
    ordered = _listing_order(walk.states, walk.roots, names)
    cut: dict[StateName, frozenset[str]] = {}
    for s in ordered:
        parts = []
        if s not in walk.free_edges and system.successors(s):
            parts.append(FREE_RUN)
        if s not in walk.acted and any(system.results(a, s) is not None for a in system.actions):
            parts.append(ACTIONS)
        if parts:
            cut[names[s]] = frozenset(parts)
    info = SliceInfo(tuple(names[r] for r in walk.roots), lookahead, cut)
    return ExplicitSlice(**_listed(system, names, ordered, walk.free_edges, walk.action_edges), lookahead=lookahead,
                         slice=info)


def outside_slice(system: ExplicitSystem, state: StateName, lookahead: int) -> bool:
    """Whether EqM at ``state`` with ``lookahead`` (or whether ``state`` is a
    dead end) reads something a slice left out: the successors of ``F^k(s)``
    for ``k < K`` (and of ``s`` itself), the actions at ``F^k(s)`` for
    ``k <= K``, the successors of ``F^k(a(s))`` for ``k < K``.  Never for a
    system that is not a slice, nor at the states a slice was made for with
    a look-ahead up to its own."""
    if not isinstance(system, ExplicitSlice):
        return False
    info = system.slice
    if not info.cut:
        return False
    if info.cut_free_run(state):
        return True

    def reads_cut(starts: Iterable[StateName], actions: bool) -> bool:
        # a state met again further out needs no more than where it was first met
        layer, seen = set(starts), set()
        for depth in range(lookahead + 1):
            for x in layer:
                if (actions and info.cut_actions(x)) or (depth < lookahead and info.cut_free_run(x)):
                    return True
            seen |= layer
            layer = {y for x in layer for y in system.successors(x)} - seen
        return False

    if reads_cut([state], actions=True):
        return True
    results = {x for a in system.actions for x in (system.results(a, state) or ())}
    return reads_cut(results, actions=False)


# -- the whole system ----------------------------------------------------------------

@contextmanager
def paused_gc() -> Iterator[None]:
    """The cyclic garbage collector paused: the hundreds of thousands of sets
    and strings a whole system is made of hold no cycles, and the
    collector's passes over them took most of the time."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _explore(system: DynamicSystem, roots: Iterable, max_states: int,
             on_progress: Callable[[int, int], None] | None = None) -> tuple[list, dict, dict]:
    """Every state reachable from ``roots`` by the free-run and every action,
    in the order found, with the edges met (each result computed once, each
    state kept once); :class:`TooManyStates` as soon as there are more than
    ``max_states``.  ``on_progress(done, found)`` is told every 1,000 states."""
    order = list(dict.fromkeys(roots))
    seen = {s: s for s in order}   # each state as first met: equal sets found again are not kept
    actions = system.actions
    free_edges: dict = {}
    action_edges: dict = {a: {} for a in actions}

    def kept(found: frozenset) -> tuple:
        out = []
        for t in found:
            known = seen.get(t)
            if known is None:
                known = seen[t] = t
                order.append(t)
                if len(order) > max_states:
                    raise TooManyStates("states", f"more than {max_states:,} states are reachable")
            out.append(known)
        return tuple(out)

    i = 0
    while i < len(order):
        s = order[i]
        i += 1
        if on_progress is not None and i % 1000 == 0:
            on_progress(i, len(order))
        free_edges[s] = kept(system.successors(s))
        for a in actions:
            res = system.results(a, s)
            if res is not None:
                action_edges[a][s] = kept(res)
    return order, free_edges, action_edges


def _whole_names(system: DynamicSystem, found: list, names: dict) -> tuple[list, dict]:
    present = set(found)
    given = {s: n for s, n in names.items() if s in present}
    names = name_unnamed(found, system.atoms, given)
    position = {s: i for i, s in enumerate(given)}
    ordered = sorted(found, key=lambda s: (0, position[s], "") if s in position else (1, 0, names[s]))
    return ordered, names


def reachable_names(system: DynamicSystem, roots: Iterable, names: dict,
                    max_states: int = MAX_EXPORT_STATES) -> dict:
    """The names :func:`reachable_system` gives the states reachable from
    ``roots`` (state -> name): ``names`` where given, the others by the
    digests of their atoms (:mod:`~proactive_logic.model.naming`)."""
    with paused_gc():
        found, _, _ = _explore(system, roots, max_states)
        return _whole_names(system, found, names)[1]


def reachable_system(system: DynamicSystem, roots: Iterable, lookahead: int, names: dict | None = None,
                     max_states: int = MAX_EXPORT_STATES,
                     on_progress: Callable[[int, int], None] | None = None) -> ExplicitSystem:
    """The whole part of ``system`` reachable from ``roots`` by the free-run and
    every action, each state listed whole (its successors, the results of
    every action applicable there): every question about one of its states
    has the answer ``system`` gives.  States are named by ``names`` (state ->
    name) where given (and listed first, in that order), the others by the
    digests of their atoms (and listed by name), as every table and picture
    names them.  :class:`TooManyStates` past ``max_states`` states,
    before anything is built."""
    with paused_gc():
        found, free_edges, action_edges = _explore(system, roots, max_states, on_progress)
        ordered, names = _whole_names(system, found, dict(names or {}))
        return ExplicitSystem(**_listed(system, names, ordered, free_edges, action_edges), lookahead=lookahead)


# -- naming a state ------------------------------------------------------------------

def state_with_atoms(system: ExplicitSystem, atoms: frozenset[str]) -> StateName:
    """The one state of ``system`` that carries exactly ``atoms``; :class:`ModelError` otherwise."""
    found = [name for name, state in system.states.items() if state.atoms == atoms]
    if not found:
        raise ModelError("state", f"no state carries the atoms {{{', '.join(sorted(atoms))}}}")
    if len(found) > 1:
        raise ModelError("state", f"the atoms {{{', '.join(sorted(atoms))}}} are those of several states "
                                  f"({', '.join(found[:5])}{', ...' if len(found) > 5 else ''}): name one")
    return found[0]


def state_by_name(system: DynamicSystem, text: str, names: Mapping | None = None, roots: Iterable = (),
                  max_states: int = MAX_EXPORT_STATES) -> tuple[Hashable, str] | None:
    """A state its system does not know by ``text`` but that ``text`` names
    all the same, with the name answers call it; ``None`` when ``text`` is
    of no such form (the caller's "unknown state" stands).

    In an :class:`ExplicitSystem`: ``{a, b}``, the one state that carries
    exactly those atoms.  In another system (a scenario) whose states are
    named by ``names`` (state -> name): an unnamed state's name (``u`` and
    eight or more digits, :mod:`~proactive_logic.model.naming`) or ``{a,
    b}``, the state so called or so made among those reachable from
    ``roots``; a name with the digits of one state's longer name is that
    state's.  :class:`ModelError` when there is none, when several states
    have those digits, or when the reachable system has more than
    ``max_states`` states."""
    atoms = atoms_of_label(text)
    if isinstance(system, ExplicitSystem):
        if atoms is None:
            return None
        name = state_with_atoms(system, atoms)
        return name, name
    if atoms is None and not unnamed_form(text):
        if text.startswith(UNNAMED_PREFIX) and text[len(UNNAMED_PREFIX):].isdigit():   # an older export's u136
            raise ModelError("state", f"unknown state {text!r}: a state the scenario does not name is called "
                                      f"{UNNAMED_PREFIX} and {SHORT} digits of its atoms' digest, as tables print "
                                      f"it, or by its atoms {{a, b}}")
        return None
    try:
        whole = reachable_names(system, roots, dict(names or {}), max_states)
    except TooManyStates as error:
        raise ModelError("state", f"{text} names a state of the whole system, and {error.problem}: name the "
                                  f"state by the scenario's name for it") from None
    if atoms is not None:
        key = next((s for s in whole if frozenset(system.atoms(s)) == atoms), None)
        if key is None:
            raise ModelError("state", f"no state reachable from the scenario's states carries the atoms {text}")
        return key, whole[key]
    key = key_named(whole, text)
    if key is not None:
        return key, whole[key]
    digits = text[len(UNNAMED_PREFIX):]
    alike = [s for s, n in whole.items() if unnamed_form(n) and digest_digits(system.atoms(s)).startswith(digits)]
    if len(alike) == 1:
        return alike[0], whole[alike[0]]
    if alike:
        raise ModelError("state", f"{text} is the start of the names of {len(alike)} states: "
                                  f"{', '.join(sorted(whole[s] for s in alike))}; give the whole name")
    raise ModelError("state", f"no state reachable from the scenario's states is called {text} (of "
                              f"{len(whole):,} reachable states)")
