"""``proactive recognize``: intention recognition on PDDL domains as third parties write them.

GOALS: one goal per line, a conjunction of ground literals in PDDL syntax,
``(made_breakfast)`` or ``(and (taken bread) (not (hungry me)))``, or atoms
separated by commas as the public goal-recognition benchmark's ``hyps.dat``
writes them, ``(at p1 c3), (at p2 c1)``; blank lines and lines starting with
``;`` are skipped.  OBS: one ground action per line,
``(take bread)`` or ``take(bread)``; each is checked alone (its arity and
the types of its objects), nothing else is grounded for it.  With
``--method shortest-plan`` (the paper's) they are applied in order from the
problem's initial state; with the other methods (``cost-difference``,
``landmark``, ``landmark-uniqueness``, ``relaxed-plan``) they are an
ordered subsequence of the human's plan, with gaps, from the initial state
(:mod:`.posterior`, :mod:`.heuristic_recognition`).
PRIORS (``--priors``): ``<probability> <goal>`` per line.  Every domain
action is taken to be the human's.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Iterator

from fractions import Fraction

from ..errors import InputError
from ..exact import parse_fraction
from ..io.files import read_text
from ..model.atoms import ground_text, split_atom
from ..model.system import Goal, Literal
from ..progress import Progress
from ..scenario.pddl import GroundAction, PddlModel
from ..scenario.pddl_data import UNIFIED_PLANNING
from ..vocabulary import RecognitionMethod
from .planner import Planner
from .anytime import Deadline
from .heuristic_recognition import heuristic_recognition
from .posterior import cost_difference_recognition
from .recognition import recognize
from ..limits import DEFAULT_DEADLINE

_TOKEN = re.compile(r"\(|\)|[^\s()]+")
_COMMAS = re.compile(r"\)\s*,\s*\(")
MAX_GOALS = 500
"""The most goals a goals file may list."""
MAX_NESTING = 32
"""The deepest parentheses of a goal or an observation (a goal is a conjunction of literals)."""


def _sexp(text: str):
    tokens = _TOKEN.findall(text)
    if not tokens:
        raise ValueError("empty")
    stack: list[list] = [[]]
    for tok in tokens:
        if tok == "(":
            if len(stack) > MAX_NESTING:
                raise ValueError(f"nested more than {MAX_NESTING} deep")
            stack.append([])
        elif tok == ")":
            if len(stack) == 1:
                raise ValueError("unbalanced ')'")
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(tok.lower())
    if len(stack) != 1:
        raise ValueError("missing ')'")
    if len(stack[0]) != 1:
        raise ValueError("expected one expression")
    return stack[0][0]


def _literals(expr, pddl: PddlModel) -> list[Literal]:
    if not isinstance(expr, list) or not expr:
        raise ValueError(f"expected a parenthesised atom, got {expr!r}")
    head = expr[0]
    if head == "and":
        return [lit for part in expr[1:] for lit in _literals(part, pddl)]
    if head == "not":
        if len(expr) != 2:
            raise ValueError("(not ...) takes one atom")
        (inner,) = _literals(expr[1], pddl)
        if not inner.positive:
            raise ValueError("double negation")
        return [Literal(inner.atom, False)]
    if any(isinstance(a, list) for a in expr):
        raise ValueError(f"unsupported expression ({head} ...): goals are conjunctions of ground literals")
    atom = ground_text(head, tuple(expr[1:]))
    problem = pddl.check_atom(atom)
    if problem:
        raise ValueError(problem)
    return [Literal(atom, True)]


def _excerpt(text: str, width: int = 80) -> str:
    """A line as a message quotes it: at most ``width`` characters."""
    return text if len(text) <= width else text[:width - 3] + "..."


def _entries(path: str | Path) -> Iterator[tuple[int, str]]:
    """(line number, text) of the file's lines that are neither blank nor comments."""
    for number, line in enumerate(read_text(path).splitlines(), 1):
        text = line.strip()
        if text and not text.startswith(";"):
            yield number, text


def read_goals(path: str | Path, pddl: PddlModel) -> tuple[Goal, ...]:
    goals = []
    seen: dict[str, int] = {}
    for number, text in _entries(path):
        if _COMMAS.search(text):  # the public benchmark's hyps.dat: "(at a b), (at c d)" is a conjunction
            text = f"(and {text.replace(',', ' ')})"
        try:
            literals = _literals(_sexp(text), pddl)
        except ValueError as error:
            raise InputError(str(path), f"line {number}", f"bad goal {_excerpt(text)!r}: {error}") from None
        name = " ".join(_TOKEN.findall(text)).replace("( ", "(").replace(" )", ")")
        if name in seen:
            raise InputError(str(path), f"line {number}", f"goal {name} is already on line {seen[name]}")
        seen[name] = number
        goals.append(Goal(name, tuple(literals)))
        if len(goals) > MAX_GOALS:
            raise InputError(str(path), f"line {number}", f"more than {MAX_GOALS} goals (each is one planner search per state)")
    if not goals:
        raise InputError(str(path), None, "no goals")
    return tuple(goals)


def _ground_action(text: str) -> tuple[str, tuple[str, ...]]:
    if text.startswith("("):
        expr = _sexp(text)
        if not isinstance(expr, list) or not expr or any(isinstance(a, list) for a in expr):
            raise ValueError("expected (action arg ...)")
        return expr[0], tuple(expr[1:])
    return split_atom(text)


def read_observations(path: str | Path, pddl: PddlModel) -> tuple[tuple[int, str, GroundAction], ...]:
    """(line, ground name, action) of each observed action; only the named
    instance is built (its arity and the types of its objects checked)."""
    observed = []
    for number, text in _entries(path):
        try:
            name, args = _ground_action(text.lower())
        except ValueError as error:
            raise InputError(str(path), f"line {number}", f"bad action {_excerpt(text)!r}: {error}") from None
        if name not in pddl.actions:
            raise InputError(str(path), f"line {number}", f"unknown action {name!r}")
        try:
            action = pddl.instance(name, args)
        except ValueError as error:
            raise InputError(str(path), f"line {number}", f"{text}: no such ground action ({error})") from None
        observed.append((number, action.name, action))
    return tuple(observed)


def apply_observations(path: str | Path, pddl: PddlModel) -> frozenset[str]:
    """The state after the observed actions, applied in order from the initial state."""
    state = pddl.initial_atoms
    for number, text, action in read_observations(path, pddl):
        if not action.applicable(state):
            raise InputError(str(path), f"line {number}", f"{text} is not applicable after the observations before it")
        state = action.apply(state)
    return state


def read_priors(path: str | Path, goals: tuple[Goal, ...]) -> dict[str, Fraction]:
    """``P(G)`` by goal: one line per goal, ``<probability> <goal as in the goals file>``
    (a decimal or ``p/q`` > 0); every goal once; normalised to sum 1."""
    names = {" ".join(_TOKEN.findall(g.name)): g.name for g in goals}
    priors: dict[str, Fraction] = {}
    for number, text in _entries(path):
        value, _, goal_text = text.partition(" ")
        try:
            p = parse_fraction(value.strip())
        except ValueError as error:
            raise InputError(str(path), f"line {number}", f"bad probability {value!r}: {error}") from None
        key = " ".join(_TOKEN.findall(goal_text.strip()))
        name = names.get(key)
        if name is None:
            raise InputError(str(path), f"line {number}", f"unknown goal {goal_text.strip()!r} (the goals: {', '.join(names.values())})")
        if name in priors:
            raise InputError(str(path), f"line {number}", f"a second prior for {name}")
        if p <= 0:
            raise InputError(str(path), f"line {number}", f"a prior must be > 0, got {value}")
        priors[name] = p
    missing = [g.name for g in goals if g.name not in priors]
    if missing:
        raise InputError(str(path), None, f"no prior for {', '.join(missing)}")
    total = sum(priors.values())
    return {g: p / total for g, p in priors.items()}




def recognize_files(domain: str, problem: str, goals_file: str, observations: str | None,
                    planner_name: str, timeout: float, method: str = RecognitionMethod.SHORTEST_PLAN,
                    beta: Fraction = Fraction(1), priors_file: str | None = None,
                    deadline: float = DEFAULT_DEADLINE, threshold: Fraction = Fraction(0),
                    started: float | None = None) -> dict:
    """``proactive recognize``: the JSON document (see docs/cli.md).  ``deadline``
    counts from ``started`` (a ``time.monotonic()`` instant; default: now)."""
    due = Deadline.after(deadline, started)
    pddl = PddlModel.load(Path(domain), Path(problem))
    goals = read_goals(goals_file, pddl)
    method = RecognitionMethod(method)
    if priors_file and method is not RecognitionMethod.COST_DIFFERENCE:
        raise InputError(None, "--priors", "priors belong to --method cost-difference")
    if threshold and not method.heuristic:
        raise InputError(None, "--threshold", "a threshold belongs to the landmark and relaxed-plan methods")
    planner = Planner(pddl, tuple(pddl.actions), planner_name, min(timeout, deadline), goals=goals)
    reader = {} if pddl.data.reader == UNIFIED_PLANNING else {"reader": pddl.data.reader,
                                                              "reader_notes": list(pddl.data.notes)}
    if method.reads_history:
        observed = read_observations(observations, pddl) if observations else ()
        names = tuple(o[1] for o in observed)
        if method.heuristic:
            result = heuristic_recognition(planner.task_for(pddl.initial_atoms, goals, names), goals,
                                           pddl.initial_atoms, names, method, threshold, goals_file)
            return {**result.to_json(), **reader}
        priors = read_priors(priors_file, goals) if priors_file else None
        with Progress(len(goals), "recognize") as progress:
            result = cost_difference_recognition(planner, goals, pddl.initial_atoms, names, beta, priors, progress, due)
        return {**result.to_json(), **reader}
    state = apply_observations(observations, pddl) if observations else pddl.initial_atoms
    with Progress(len(goals), "recognize") as progress:
        rec = recognize(planner, goals, state, progress, due)
    return {
        "method": RecognitionMethod.SHORTEST_PLAN,
        "plan_lengths": rec.plan_lengths,
        "plan_costs": rec.plan_costs,
        "intention": rec.intention,
        "plan": list(rec.plan),
        "next_action": rec.next_action,
        **reader,
    }
