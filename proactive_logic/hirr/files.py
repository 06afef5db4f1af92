"""``proactive recognize``: intention recognition on any STRIPS-style PDDL domain.

GOALS: one goal per line, a conjunction of ground literals in PDDL syntax,
``(made_breakfast)`` or ``(and (taken bread) (not (hungry me)))``; blank lines
and lines starting with ``;`` are skipped.  OBS: one ground action per line,
``(take bread)`` or ``take(bread)``, applied in order from the problem's
initial state.  Every domain action is taken to be the human's.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Iterator

from ..errors import InputError
from .recognition import recognize
from ..io.files import read_text
from ..model.system import Goal, Literal
from .planner import Planner
from ..model.atoms import ground_text, split_atom
from ..scenario.pddl import PddlModel

_TOKEN = re.compile(r"\(|\)|[^\s()]+")


def _sexp(text: str):
    tokens = _TOKEN.findall(text)
    if not tokens:
        raise ValueError("empty")
    stack: list[list] = [[]]
    for tok in tokens:
        if tok == "(":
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
        try:
            literals = _literals(_sexp(text), pddl)
        except ValueError as error:
            raise InputError(str(path), f"line {number}", f"bad goal {text!r}: {error}") from None
        name = " ".join(_TOKEN.findall(text)).replace("( ", "(").replace(" )", ")")
        if name in seen:
            raise InputError(str(path), f"line {number}", f"goal {name} is already on line {seen[name]}")
        seen[name] = number
        goals.append(Goal(name, tuple(literals)))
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


def apply_observations(path: str | Path, pddl: PddlModel) -> frozenset[str]:
    state = pddl.initial_atoms
    for number, text in _entries(path):
        try:
            name, args = _ground_action(text.lower())
        except ValueError as error:
            raise InputError(str(path), f"line {number}", f"bad action {text!r}: {error}") from None
        if name not in pddl.actions:
            raise InputError(str(path), f"line {number}", f"unknown action {name!r}")
        ground = next((g for g in pddl.ground(name) if g.args == args), None)
        if ground is None:
            raise InputError(str(path), f"line {number}", f"{text}: no such ground action (wrong objects or arity)")
        if not ground.applicable(state):
            raise InputError(str(path), f"line {number}", f"{text} is not applicable after the observations before it")
        state = ground.apply(state)
    return state


def recognize_files(domain: str, problem: str, goals_file: str, observations: str | None,
                    planner_name: str, timeout: float) -> dict:
    pddl = PddlModel(Path(domain), Path(problem))
    goals = read_goals(goals_file, pddl)
    state = apply_observations(observations, pddl) if observations else pddl.initial_atoms
    planner = Planner(pddl, tuple(pddl.actions), planner_name, timeout)
    rec = recognize(planner, goals, state)
    return {
        "plan_lengths": rec.plan_lengths,
        "intention": rec.intention,
        "plan": list(rec.plan),
        "next_action": rec.next_action,
    }
