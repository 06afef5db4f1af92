"""Checking a property of the closed loop: the verdict, its coverage, its counterexample.

``check`` explores the loop from the start -- to the length H when one is given
(:func:`~proactive_logic.loop.graph.explore`: traces of at most H steps, LTLf on
each), else every state it reaches (:func:`~proactive_logic.loop.reachable.reachable`):
an acyclic loop to the end of its longest trace (LTLf), a loop with cycles as a
graph whose infinite traces are lassos (LTL) -- asks a checker for a violating
trace -- ``asp`` (clingo: ``encodings/asp/loop.lp``, ``lasso.lp``), ``explicit``
(Python: progression, the automaton product) or ``storm`` (Storm's verdict, the
explicit checker's trace) -- and replays any counterexample through the
reference simulator before returning it.
"""

from __future__ import annotations

import time
from typing import Callable
from dataclasses import dataclass

from ..errors import InputError
from ..progress import Progress
from ..vocabulary import CHECKER_DOES, Checker, count, words
from ..ltlf.rewrite import named_alike
from ..ltlf.syntax import Atom, Did, Formula, Intends, position
from ..model.atoms import family
from ..model.system import StateKey
from . import asp_check, explicit_check, lasso_check, product, storm_check
from ..ltlf.automaton import Automaton
from .packed import explored, stepper
from .closed_loop import ClosedLoop
from .graph import LoopGraph, explore
from .mdp import of_positions, of_reachable
from .reachable import Reachable, reachable
from .replay import Counterexample, ReplayFailure, replay
from .trace import Trace

@dataclass(frozen=True)
class Verdict:
    formula: Formula
    policy: str
    lookahead: int
    length: int | None         # H: given, or the longest trace of an acyclic loop; None for a loop with cycles
    bounded: bool              # the length was given: the answer is about traces of at most H steps
    checker: str
    holds: bool
    decision_states: int       # distinct states where the policy decides, over all traces
    states: int                # distinct states on the traces (decision states and the robot's outcomes)
    traces: int | None         # maximal traces (None: infinitely many, the loop has cycles)
    counterexample: Counterexample | None
    seconds: float             # all of it: exploring, searching, replaying
    explore_seconds: float = 0.0   # exploring the loop (the policy deciding at every state, HIRR planning)
    search_seconds: float = 0.0    # the checker's search for a violating trace
    plans: int | None = None       # HIRR's plans computed while exploring (None: the policy plans nothing)
    whole_loop: bool = True
    """Every state the loop reaches was explored.  Without a length the explicit checker explores
    on the fly and stops where the formula is decided: at a violation, or on every trace where
    the formula can no longer fail; the counts are then of what it explored, and ``length`` and
    ``traces`` are ``None`` (not known)."""
    loop_cycles: bool | None = None
    """The loop has cycles (``None``: not known, the loop was not explored whole; left ``None``
    by the checks that explore it whole, where :attr:`cyclic` says)."""
    chosen_because: str | None = None
    """Why the checker was the default one (:func:`default_checker`); ``None``: the user chose it."""

    @property
    def word(self) -> str:
        return "holds" if self.holds else "violated"

    @property
    def cyclic(self) -> bool | None:
        """The loop has cycles (an unbounded check on lassos); ``None``: not known."""
        if self.loop_cycles is not None or not self.whole_loop:
            return self.loop_cycles
        return not self.bounded and self.length is None

    @property
    def scope(self) -> dict:
        """``{"kind": "bounded", "H": H}`` -- traces of at most H steps -- or ``{"kind": "unbounded"}``:
        every maximal trace, finite or infinite."""
        return {"kind": "bounded", "H": self.length} if self.bounded else {"kind": "unbounded"}


ASP_UP_TO = 2_000
"""A bounded check's default checker is clingo up to this many decision states (its
counterexamples are the shortest), the explicit checker above (docs/performance.md)."""


def default_checker(bounded: bool, decision_states: int = 0) -> tuple[Checker, str]:
    """The checker ``check`` uses when none is given, and why, by the check's kind and size:
    without a length the explicit checker (it explores the loop on the fly, in product with
    the formula's automaton, and stops where the formula is decided; clingo and Storm need the
    whole loop first); with a length H clingo on a loop of at most :data:`ASP_UP_TO` decision
    states (shortest counterexamples), the explicit checker on a larger one."""
    if not bounded:
        return Checker.EXPLICIT, "the default without a length: it explores the loop on the fly"
    if decision_states <= ASP_UP_TO:
        return Checker.ASP, f"the default for a bounded loop of at most {ASP_UP_TO:,} states"
    return Checker.EXPLICIT, f"the default for a bounded loop of more than {ASP_UP_TO:,} states"


def _asp(graph: LoopGraph | Reachable, formula: Formula, timeout: float | None, progress) -> Trace | None:
    if isinstance(graph, LoopGraph):
        return asp_check.find_violation(graph, formula, timeout, progress)
    return lasso_check.find_violation(graph, formula, timeout, progress)


def _explicit(graph: LoopGraph | Reachable, formula: Formula, timeout: float | None, progress) -> Trace | None:
    if isinstance(graph, LoopGraph):
        return explicit_check.find_violation(graph, formula, timeout)
    return product.find_violation(graph.loop, graph.start, formula, timeout)


def _storm(graph: LoopGraph | Reachable, formula: Formula, timeout: float | None, progress) -> Trace | None:
    mdp = of_positions(graph) if isinstance(graph, LoopGraph) else of_reachable(graph)
    if storm_check.holds(mdp, graph.loop, formula):
        return None
    found = _explicit(graph, formula, timeout, None)     # Storm gives verdicts only
    if found is None:
        raise ReplayFailure("storm", "Storm says the formula is violated, the explicit checker finds no "
                                     "violating trace")
    return found


@dataclass(frozen=True)
class CheckerEntry:
    """One checker of the registry: its search and what it gives."""

    name: Checker
    find: Callable[[LoopGraph | Reachable, Formula, float | None, object], Trace | None]
    own_traces: bool = True      # its counterexamples are its own (Storm's verdict is its own, the trace the explicit checker's)

    @property
    def does(self) -> str:
        """One line, for ``--help`` and the docs (:data:`~proactive_logic.vocabulary.CHECKER_DOES`)."""
        return CHECKER_DOES[self.name]


CHECKERS: dict[Checker, CheckerEntry] = {c.name: c for c in (
    CheckerEntry(Checker.ASP, _asp),
    CheckerEntry(Checker.EXPLICIT, _explicit),
    CheckerEntry(Checker.STORM, _storm, own_traces=False),
)}
"""The closed-loop checkers (``check --checker``): the one table the CLI, the façade and the tests read."""


def find_violation(graph: LoopGraph | Reachable, formula: Formula, checker: str, timeout: float | None = None,
                   progress=None) -> Trace | None:
    """A violating trace of ``graph`` (the loop to H or to its acyclic end: :class:`LoopGraph`;
    with cycles: :class:`Reachable`), or ``None``."""
    try:
        entry = CHECKERS[Checker(checker)]
    except ValueError:
        raise InputError(None, "checker", f"unknown checker {checker!r} (expected one of {words(Checker)})") from None
    return entry.find(graph, formula, timeout, progress)


def check(loop: ClosedLoop, start: StateKey, formula: Formula, length: int | None, checker: str | None = None,
          timeout: float | None = None, progress: Progress | None = None) -> Verdict:
    """The verdict; a ``progress`` bar is told the phase -- exploring the loop,
    searching, replaying -- and counts the trace lengths clingo has cleared.
    Without a length the loop is followed to the end of every trace: on an acyclic
    loop to its longest trace (LTLf), with cycles forever (LTL on lassos)."""
    began = time.perf_counter()
    progress = progress if progress is not None else Progress.silent()
    progress.working_on("exploring the loop (the policy decides at every state)")
    planner = loop.pipeline.planner if loop.pipeline is not None and loop.policy.uses_hirr else None
    planned = planner.stats.queries if planner is not None else 0

    def exploring(n: int) -> None:
        plans = "" if planner is None else f", {count(planner.stats.queries - planned, 'plan')} computed"
        progress.working_on(f"exploring the loop: {count(n, 'state')} decided{plans}")

    def plans() -> int | None:
        return None if planner is None else planner.stats.queries - planned

    searched_for = named_alike(formula, loop.system.same_action)   # did(a): a's scheme and PDDL names alike
    chosen = Checker(checker) if checker is not None else None
    if length is None and chosen in (None, Checker.EXPLICIT):
        because = None if chosen is not None else default_checker(False)[1]
        return _streamed(loop, start, formula, searched_for, timeout, progress, exploring, began, because, plans)
    loop.on_decide = exploring
    try:
        graph = loop_graph(loop, start, length)
    finally:
        loop.on_decide = None
    explored = time.perf_counter()
    cyclic = isinstance(graph, Reachable)
    because = None
    if chosen is None:
        chosen, because = default_checker(length is not None, len(graph.decision_states))
    if not cyclic:
        progress.total = len(graph.positions)
    progress.working_on(f"searching ({chosen})")
    trace = find_violation(graph, searched_for, chosen, timeout, progress)
    searched = time.perf_counter()
    progress.working_on("replaying the counterexample")
    counterexample = None if trace is None else replay(loop, start, None if cyclic else graph.length, trace,
                                                       searched_for, chosen)
    return Verdict(formula, loop.policy.name, loop.policy.lookahead, None if cyclic else graph.length,
                   length is not None, chosen, trace is None, len(graph.decision_states),
                   graph.outcome_states() if cyclic else graph.states_covered(), None if cyclic else graph.traces(),
                   counterexample, time.perf_counter() - began, explored - began, searched - explored, plans(),
                   chosen_because=because)


def _streamed(loop: ClosedLoop, start: StateKey, formula: Formula, searched_for: Formula, timeout: float | None,
              progress: Progress, exploring: Callable[[int], None], began: float, because: str | None,
              plans: Callable[[], int | None]) -> Verdict:
    """The explicit checker without a length, on the fly (:mod:`.product`, :mod:`.packed`):
    exploring and searching interleave; ``explore_seconds`` is the product's breadth-first
    build (every decision), ``search_seconds`` the cycles' search and the trace."""
    progress.working_on("exploring the loop in product with the formula (the policy decides on the way)")
    steps = stepper(loop, start, Automaton(searched_for))
    steps.on_expand = exploring
    trace, searched_product = product.search(steps, searched_for, timeout)
    explored_at, seen = searched_product.built_at, explored(steps, searched_product.may_cycle())
    searched = time.perf_counter()
    progress.working_on("replaying the counterexample")
    counterexample = None if trace is None else replay(loop, start, None, trace, searched_for, Checker.EXPLICIT)
    return Verdict(formula, loop.policy.name, loop.policy.lookahead, seen.longest, False, Checker.EXPLICIT,
                   trace is None, seen.decision_states, seen.states, seen.traces, counterexample,
                   time.perf_counter() - began, explored_at - began, searched - explored_at, plans(),
                   whole_loop=seen.whole, loop_cycles=seen.cycles, chosen_because=because)


def loop_graph(loop: ClosedLoop, start: StateKey, length: int | None) -> LoopGraph | Reachable:
    """What the checkers search: the loop to H (a length given); else every state it reaches,
    as positions to the longest trace when it is acyclic, as a graph with its cycles when not."""
    if length is not None:
        return explore(loop, start, length)
    found = reachable(loop, start)
    return explore(loop, start, None) if found.acyclic else found


def reached(loop: ClosedLoop, start: StateKey, length: int | None) -> list:
    """The decision states a check from ``start`` covers."""
    return list(loop_graph(loop, start, length).decision_states)


# -- the vocabulary of a formula ------------------------------------------------------------
def check_vocabulary(formula: Formula, loop: ClosedLoop, where: tuple[str | None, str], text: str = "") -> None:
    """Every atom, action and goal the formula names exists; else one line with the column
    (and the line, for a formula ``text`` of several lines)."""
    file, place = where

    def at(f) -> str:
        return position(text, f.line, f.column)

    system = loop.system
    actions = system.did_names()
    families = {family(a) for a in actions}
    human_goals = system.human_goals()
    for f in formula.subformulas():
        if isinstance(f, Atom):
            problem = system.atom_problem(f.name)
            if problem:
                raise InputError(file, place, f"{at(f)}: unknown atom {f.name!r}: {problem}")
        elif isinstance(f, Did):
            if f.action not in actions and f.action not in families:
                shown = ", ".join(sorted(families))
                raise InputError(file, place, f"{at(f)}: did({f.action}): the robot has no action "
                                              f"{f.action!r} (expected one of {shown}, or one of their instances)")
        elif isinstance(f, Intends):
            if f.human is not None and f.human not in human_goals:
                known = f"the humans: {', '.join(human_goals)}" if human_goals else "this system has no humans"
                raise InputError(file, place, f"{at(f)}: {f}: unknown human {f.human!r} ({known})")
            chosen = [human_goals[f.human]] if f.human is not None else list(human_goals.values())
            goals = list(dict.fromkeys(g for names in chosen for g in names))
            if f.goal not in goals:
                expected = f"expected one of {', '.join(goals)}" if goals else "this system has no goals"
                raise InputError(file, place, f"{at(f)}: {f}: unknown goal ({expected})")


def mentions_intention(formula: Formula) -> bool:
    return any(isinstance(f, Intends) for f in formula.subformulas())
