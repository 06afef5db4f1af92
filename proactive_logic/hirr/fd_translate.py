"""Run Fast Downward's translator front end (parse, normalize, relaxed
exploration, instantiation) in-process and return its ground STRIPS output.

One job: talk to ``fast_downward.translate``.  Nothing here knows about
bitsets or search.  The translator keeps module-level state (options,
timers, printing), so calls are serialized by a lock and its stdout is
swallowed.

Soundness of ``extra_atoms`` (why query states other than init are covered):
FD's exploration (``build_model.compute_model``) computes the *relaxed*
reachable atoms and action instances (negative conditions ignored, deletes
ignored).  We run it from ``init ∪ extra_atoms``; relaxed reachability is
monotone, so every atom/action reachable (even non-relaxed) from any state
S ⊆ closure(init ∪ extra_atoms) is in the model.  Predicates that occur in
``extra_atoms`` are additionally treated as *fluent* (FD would otherwise
compile static predicates away using the problem's init), so their truth is
read from the query state, not from init.
"""
from __future__ import annotations

import contextlib
import io
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable

from fast_downward.translate import build_model, normalize, options, pddl, pddl_parser, pddl_to_prolog
from fast_downward.translate.pddl import conditions

from .atom_text import fd_action_name, format_atom, parse_atom
from .relevance import Relevant, Targets, restrict

_LOCK = threading.Lock()


class Unsupported(Exception):
    """The task uses a feature the in-process grounded search cannot handle."""


Lit = tuple[int, bool]  # (atom index into fluent_atoms, negated)


@dataclass(frozen=True)
class RawAction:
    """One ground action as produced by FD's instantiation (atom indices)."""
    name: str
    cost: int
    pre: tuple[Lit, ...]
    effects: tuple[tuple[tuple[Lit, ...], int, bool], ...]  # (condition, atom, is_delete)


@dataclass(frozen=True)
class RawGrounding:
    """FD's ground task before bit encoding."""
    fluent_atoms: tuple[str, ...]
    init: frozenset[str]           # fluent atoms true in the problem's init
    static_true: frozenset[str]    # static atoms true in init (compiled away)
    fluent_predicates: frozenset[str]
    predicates: frozenset[str]
    actions: tuple[RawAction, ...]
    metric: bool
    relevant: Relevant | None = None  # with targets: what the grounding was restricted to


def _to_fd_atom(text: str) -> pddl.Atom:
    pred, args = parse_atom(text)
    return pddl.Atom(pred, args)


def ground_with_fd(domain: str | Path, problem: str | Path,
                   actions: Iterable[str] | None = None,
                   extra_atoms: Iterable[str] = (), targets: Targets | None = None) -> RawGrounding:
    """Parse + normalize + explore + instantiate with FD's translator; with
    ``targets``, only the part relevant to them (:mod:`.relevance`)."""
    with _LOCK, contextlib.redirect_stdout(io.StringIO()):
        saved = options.options
        options.set_options([str(domain), str(problem), "--keep-no-ops"])
        try:
            return _ground(str(domain), str(problem), actions, tuple(extra_atoms), targets)
        finally:
            options.options = saved


def _ground(domain: str, problem: str, actions: Iterable[str] | None,
            extra_atoms: tuple[str, ...], targets: Targets | None) -> RawGrounding:
    task = pddl_parser.open(domain_filename=domain, problem_filename=problem)
    if task.axioms:
        raise Unsupported("derived predicates (:derived axioms) are not supported")
    predicates = frozenset(p.name for p in task.predicates if p.name != "=")
    # All effect predicates of the *whole* domain stay fluent even if only a
    # subset of actions is grounded, so query states may mention them.
    fluent_preds = set()
    for act in task.actions:
        _collect_effect_preds(act.effects, fluent_preds)
    extra = [_to_fd_atom(a) for a in extra_atoms]
    fluent_preds |= {a.predicate for a in extra if a.predicate in predicates}
    # The problem goal is irrelevant (queries bring their own); replacing it
    # avoids goal axioms introduced by normalization.
    task.goal = conditions.Conjunction([])
    if actions is not None:
        wanted = {a.lower() for a in actions}
        unknown = wanted - {a.name for a in task.actions}
        if unknown:
            raise ValueError("unknown action names: %s" % sorted(unknown))
        task.actions = [a for a in task.actions if a.name in wanted]
    orig_init = [e for e in task.init if isinstance(e, pddl.Atom)]
    task.init = list(task.init) + [a for a in extra if a.predicate in predicates]
    normalize.normalize(task)
    if task.axioms:
        raise Unsupported(
            "the translator introduced derived predicates/axioms (universal or "
            "negated-existential preconditions / effect conditions); not supported")
    relevant = restrict(task, targets) if targets is not None else None
    prog = pddl_to_prolog.translate(task)
    model = build_model.compute_model(prog)
    init_assign = {e.fluent: e.expression for e in task.init if isinstance(e, pddl.Assign)}
    fluent_facts = {f for f in model if isinstance(f, pddl.Atom) and f.predicate in fluent_preds}
    fluent_facts |= {a for a in orig_init if a.predicate in fluent_preds}
    # Static predicates are evaluated against the *original* init only.
    static_init = {a for a in orig_init if a.predicate not in fluent_preds}
    type_to_objects = _objects_by_type(task)
    fluent_atoms = sorted({format_atom(f.predicate, f.args) for f in fluent_facts})
    str_index = {a: i for i, a in enumerate(fluent_atoms)}
    index = {(f.predicate, tuple(f.args)): str_index[format_atom(f.predicate, f.args)]
             for f in fluent_facts}

    def lit(literal) -> Lit:
        return index[(literal.predicate, tuple(literal.args))], bool(literal.negated)

    raw_actions = []
    seen = set()  # copies of one schema (relevance) may give the same ground action twice
    for atom in model:
        if not isinstance(atom.predicate, pddl.Action):
            continue
        action = atom.predicate
        mapping = {par.name: arg for par, arg in zip(action.parameters, atom.args)}
        inst = action.instantiate(mapping, static_init,
                                  init_assign, fluent_facts, type_to_objects,
                                  task.use_min_cost_metric)
        if inst is None:
            continue
        effects = tuple((tuple(lit(c) for c in cond), lit(a)[0], False)
                        for cond, a in inst.add_effects)
        effects += tuple((tuple(lit(c) for c in cond), lit(a)[0], True)
                         for cond, a in inst.del_effects)
        raw = RawAction(fd_action_name(inst.name), int(inst.cost), tuple(lit(p) for p in inst.precondition), effects)
        if relevant is not None:  # only relevance's copies repeat an action; one name may still stand for
            if raw in seen:       # several different actions (a disjunction split): those all stay
                continue
            seen.add(raw)
        raw_actions.append(raw)
    raw_actions.sort(key=lambda a: a.name)
    return RawGrounding(
        fluent_atoms=tuple(fluent_atoms),
        init=frozenset(format_atom(a.predicate, a.args) for a in orig_init
                       if a.predicate in fluent_preds),
        static_true=frozenset(format_atom(a.predicate, a.args) for a in static_init
                              if a.predicate != "="),
        fluent_predicates=frozenset(fluent_preds),
        predicates=predicates,
        actions=tuple(raw_actions),
        metric=bool(task.use_min_cost_metric),
        relevant=relevant,
    )


def _collect_effect_preds(effects, out: set) -> None:
    for eff in effects:
        out.add(eff.literal.predicate)


def _objects_by_type(task) -> dict[str, list[str]]:
    result: dict[str, list[str]] = {}
    supertypes = {t.name: t.supertype_names for t in task.types}
    for obj in task.objects:
        result.setdefault(obj.type_name, []).append(obj.name)
        for t in supertypes.get(obj.type_name, ()):
            result.setdefault(t, []).append(obj.name)
    return result
