"""Reading who acts and what they want: ``[agents]`` (one human or several),
``[goals]`` (per human, or collective), the human steps of the free-run
(``human`` on a rule), ``[hirr] collaboration`` and ``[eqm]``'s look-ahead
(``docs/scenario-format.md``; several humans: ``docs/several-humans.md``)."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

from ..model.atoms import Pattern, parse_literal
from ..model.conventions import MAX_LOOKAHEAD
from ..model.system import Goal, Literal
from .pddl import PddlModel
from .toml_checks import Reader
from .spec import SINGLE_HUMAN, Human

if TYPE_CHECKING:
    from .sections import _Atoms

HUMAN_NAME = re.compile(r"[a-z][a-z0-9_]*")
PLAN_LOOKAHEAD = "plan"
"""``[eqm] lookahead = "plan"``: the early mode's K follows the recognised plan."""


def read_agents(r: Reader, top: dict, pddl: PddlModel) -> tuple[dict[str, tuple[str, ...]], tuple[str, ...]]:
    """``[agents]``: ``human = [...]`` (one human, named ``human``) or a table
    ``[agents.humans]`` of NAME = [...], and ``robot = [...]``."""
    agents = r.table(top["agents"], "agents", {"human", "humans", "robot"}, {"robot"})
    if ("human" in agents) == ("humans" in agents):
        raise r.fail("agents", "give the human's actions (human = [...]) or each human's ([agents.humans] NAME = [...]), once")
    robot = tuple(r.strings(agents["robot"], "agents.robot"))
    _known_actions(r, pddl, robot, "agents.robot")
    if "human" in agents:
        actions = tuple(r.strings(agents["human"], "agents.human"))
        _known_actions(r, pddl, actions, "agents.human")
        return {SINGLE_HUMAN: actions}, robot
    table = r.table(agents["humans"], "agents.humans", None)
    if not table:
        raise r.fail("agents.humans", "name at least one human")
    humans: dict[str, tuple[str, ...]] = {}
    for name, raw in table.items():
        if not HUMAN_NAME.fullmatch(name):
            raise r.fail(f"agents.humans.{name}", "a human's name is a lower-case letter, then lower-case letters, "
                                                  "digits and _ (as intends(HUMAN, GOAL) writes it)")
        humans[name] = tuple(r.strings(raw, f"agents.humans.{name}"))
        _known_actions(r, pddl, humans[name], f"agents.humans.{name}")
    return humans, robot


def check_own_actions(r: Reader, humans: dict[str, tuple[str, ...]], collaboration: bool) -> None:
    """Without collaboration each action schema is one human's: HIRR tracks each one
    through their own actions (a shared schema would let one plan with the other's)."""
    if collaboration:
        return
    owner: dict[str, str] = {}
    for name, actions in humans.items():
        for i, action in enumerate(actions):
            if owner.setdefault(action, name) != name:
                raise r.fail(f"agents.humans.{name}[{i}]", f"{action!r} is also {owner[action]}'s: without [hirr] "
                                                            f"collaboration each action schema is one human's")


def _known_actions(r: Reader, pddl: PddlModel, names: tuple[str, ...], place: str) -> None:
    for i, name in enumerate(names):
        if name not in pddl.actions:
            raise r.fail(f"{place}[{i}]", f"unknown PDDL action {name!r} (the domain has {', '.join(sorted(pddl.actions))})")


def read_collaboration(r: Reader, top: dict, humans: dict) -> bool:
    """``[hirr] collaboration``: the humans pursue one collective intention."""
    value = top.get("hirr", {}).get("collaboration", False) if isinstance(top.get("hirr"), dict) else False
    if not isinstance(value, bool):
        raise r.fail("hirr.collaboration", f"expected true or false, got {value!r}")
    if value and len(humans) < 2:
        raise r.fail("hirr.collaboration", "collaboration needs several humans ([agents.humans])")
    check_own_actions(r, humans, value)
    return value


def read_humans(r: Reader, top: dict, atoms: "_Atoms", actions: dict[str, tuple[str, ...]],
                collaboration: bool) -> tuple[Human, ...]:
    """Each human with their goals: ``[goals]`` NAME = [literals] for one human
    or a collective intention, ``[goals.HUMAN]`` tables for several humans
    pursuing their own."""
    raw = r.table(top.get("goals", {}), "goals", None)
    several = len(actions) > 1 and not collaboration
    if not several:
        goals = _goal_table(r, raw, "goals", atoms)
        return tuple(Human(name, acts, goals) for name, acts in actions.items())
    humans = []
    for name, value in raw.items():
        if name not in actions:
            known = ", ".join(actions)
            raise r.fail(f"goals.{name}", f"several humans: the goals are per human, [goals.HUMAN] with HUMAN one of "
                                          f"{known} (or [hirr] collaboration = true for collective goals)")
        if not isinstance(value, dict):
            raise r.fail(f"goals.{name}", "expected a table of goals, [goals.HUMAN] NAME = [literals]")
    for name, acts in actions.items():
        humans.append(Human(name, acts, _goal_table(r, raw.get(name, {}), f"goals.{name}", atoms)))
    return tuple(humans)


def _goal_table(r: Reader, raw: Any, section: str, atoms: "_Atoms") -> tuple[Goal, ...]:
    goals = []
    for name, value in r.table(raw, section, None).items():
        place = f"{section}.{name}"
        if isinstance(value, dict):
            raise r.fail(place, "per-human goal tables need several humans ([agents.humans]) that do not collaborate"
                         if section == "goals" else "a goal is a list of literals, not a table")
        literals = []
        for i, text in enumerate(r.strings(value, place)):
            lit = parse_literal(text, f"{place}[{i}]")
            if lit.pattern.variables:
                raise r.fail(f"{place}[{i}]", "goal literals must be ground")
            atoms.check_atom(lit.pattern, f"{place}[{i}]", False)
            literals.append(Literal(str(lit.pattern), lit.positive))
        if not literals:
            raise r.fail(place, "a goal needs at least one literal")
        goals.append(Goal(name, tuple(literals)))
    return tuple(goals)


def read_eqm(r: Reader, top: dict, lookahead: int) -> tuple[bool, int | None]:
    """``[eqm]``: ``lookahead`` (a number, the same as the top-level key, or
    ``"plan"``) and ``max_lookahead`` (the bound on a plan's K)."""
    if "eqm" not in top:
        return False, None
    eqm = r.table(top["eqm"], "eqm", {"lookahead", "max_lookahead"})
    plan = False
    if "lookahead" in eqm:
        value = eqm["lookahead"]
        if value == PLAN_LOOKAHEAD:
            plan = True
        elif isinstance(value, str):
            raise r.fail("eqm.lookahead", f'expected a whole number or "plan", got {value!r}')
        elif r.integer(value, "eqm.lookahead", minimum=0, maximum=MAX_LOOKAHEAD) != lookahead:
            raise r.fail("eqm.lookahead", f"{value} differs from the top-level lookahead = {lookahead}: give one")
    bound = None
    if "max_lookahead" in eqm:
        if not plan:
            raise r.fail("eqm.max_lookahead", 'bounds the plan\'s look-ahead: it needs [eqm] lookahead = "plan"')
        bound = r.integer(eqm["max_lookahead"], "eqm.max_lookahead", minimum=0, maximum=MAX_LOOKAHEAD)
    return plan, bound


def read_human_steps(r: Reader, rule: dict, place: str, branches: int, bound: frozenset[str], pddl: PddlModel,
                     human: tuple[str, ...]) -> tuple[Pattern | None, ...]:
    """A free-run rule's ``human``: the human action each branch stands for,
    ``""`` for none of them (a string alone for a rule of one branch)."""
    raw = rule["human"]
    texts = [raw] if isinstance(raw, str) else r.strings(raw, f"{place}.human")
    if len(texts) != branches:
        raise r.fail(f"{place}.human", f"expected one human action per branch ({branches}), got {len(texts)}")
    steps: list[Pattern | None] = []
    for j, text in enumerate(texts):
        where = f"{place}.human[{j}]" if not isinstance(raw, str) else f"{place}.human"
        if text == "":
            steps.append(None)
            continue
        if not text.strip():
            raise r.fail(where, 'write "" for a branch in which the human does none of their actions')
        lit = parse_literal(text, where)
        pattern = lit.pattern
        if not lit.positive:
            raise r.fail(where, f"expected a human action such as gather(?o), got {text!r}")
        if pattern.predicate not in human:
            raise r.fail(where, f"{pattern.predicate!r} is not a human action (the humans' actions: {', '.join(human)})")
        arity = len(pddl.actions[pattern.predicate].parameters)
        if len(pattern.args) != arity:
            raise r.fail(where, f"{pattern.predicate} takes {arity} argument(s), got {len(pattern.args)}")
        free = pattern.variables - bound
        if free:
            raise r.fail(where, f"variable {sorted(free)[0]} is not bound by the condition")
        unknown = [a for a in pattern.args if not a.startswith("?") and a not in pddl.objects]
        if unknown:
            raise r.fail(where, f"unknown object {unknown[0]!r}")
        steps.append(pattern)
    return tuple(steps)
