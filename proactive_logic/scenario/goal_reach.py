"""Goals HIRR cannot plan for because only the free-run makes one of their atoms.

HIRR plans the human's way to a goal with the human's PDDL actions alone; the
free-run (what the world does by itself) is not an action, so a goal atom that
no human action adds but a free-run rule does has a plan only from states where
it already holds (docs/scenario-format.md, "What HIRR plans with").  ``run`` and
``check`` say so in one line for each such goal rather than leave "unsolvable"
unexplained.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..model.atoms import split_atom
from .spec import Scenario


@dataclass(frozen=True)
class FreeRunOnly:
    goal: str
    atom: str
    rules: tuple[str, ...]      # the free-run rules that add it

    def text(self) -> str:
        return (f"goal {self.goal} needs {self.atom}, which only the free-run makes ({', '.join(self.rules)}): "
                f"HIRR's planner does not see the free-run, so the goal has no plan where {self.atom} is false "
                f"(docs/scenario-format.md, What HIRR plans with)")


def free_run_only(scenario: Scenario) -> list[FreeRunOnly]:
    """Each goal atom no human action adds and some free-run rule does (by predicate and arguments)."""
    pddl = scenario.pddl
    added = {atom for name in scenario.human_actions for g in pddl.ground(name) for _, atom in g.add}
    found: dict[tuple[str, str], FreeRunOnly] = {}
    for goal in scenario.goals:
        for literal in goal.literals:
            if not literal.positive or literal.atom in added:
                continue
            predicate, args = split_atom(literal.atom)
            rules = tuple(r.name for r in scenario.free_run if any(
                p.predicate == predicate and len(p.args) == len(args)
                and all(a.startswith("?") or a == b for a, b in zip(p.args, args))
                for branch in r.branches for p in branch.add))
            if rules and (goal.name, literal.atom) not in found:
                found[(goal.name, literal.atom)] = FreeRunOnly(goal.name, literal.atom, rules)
    return list(found.values())
