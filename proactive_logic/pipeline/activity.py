"""The paper's words and notation: the activity chosen (the last column of
Tables 2-4) and the opportunities as the tables write them
(``Opp_{3,4}(clean, s, 1) = 0.4``).

``reproduce`` compares these with the paper's cells; the closed loop records
the activity in each turn; tables and pictures show both.
"""

from __future__ import annotations

from collections import defaultdict

from ..exact import format_decimal
from ..model.atoms import family
from ..model.opportunity import Opportunity
from ..model.system import DynamicSystem
from ..vocabulary import COLLECTIVE
from .decision import Decision


def decision_activity(system: DynamicSystem, decision: Decision, o: Opportunity) -> str:
    proposal = decision.proposal_for(o)
    if proposal is not None and o.acts_in == 0:
        # a takeover of an action a scheme of the robot's also is: in the scheme's words
        schemes = sorted(a for a in system.same_action(proposal.robot_action) if a in system.actions)
        if schemes and not proposal.communication and proposal.human is None:
            return f"{system.describe(schemes[0])} now"
        return proposal.activity()
    if proposal is not None:            # the early mode's help with a later step of the plan
        whom = "" if o.human is None else " for " + " and ".join(o.human.split(COLLECTIVE))
        steps = f"{o.k} step" + ("s" if o.k != 1 else "")
        return f"help with the next step of {proposal.goal.replace('_', ' ')}{whom} in {steps}"
    return activity(system, o)


def activity(system: DynamicSystem, o: Opportunity) -> str:
    """What the robot does, in words: "clean the dishes now", "warn ..., effect seen in 2 steps"."""
    text = system.describe(o.action)
    steps = f"{o.k} step" + ("s" if o.k != 1 else "")
    if o.kind == 0 or o.k == 0:
        return f"{text} now"
    if o.acts_in:
        return f"{text} in {steps}"
    return f"{text} now, effect seen in {steps}"


def grouped_lines(system: DynamicSystem, opportunities: tuple[Opportunity, ...]) -> list[str]:
    """Paper-style lines: ``Opp_{3,4}(clean, s, 1) = 0.4``; ground instances of
    one scheme with identical rows are shown as ``scheme(any)``."""
    instances: dict[str, set[str]] = defaultdict(set)
    for action in system.actions:
        instances[family(action)].add(action)
    by_row: dict[tuple, set[str]] = defaultdict(set)
    for o in opportunities:
        by_row[(o.kind, o.k, o.degree, family(o.action))].add(o.action)
    shown: dict[tuple, set[int]] = defaultdict(set)
    for (kind, k, degree, scheme), actions in by_row.items():
        if len(instances[scheme]) > 1 and actions == instances[scheme]:
            shown[(f"{scheme}(any)", k, degree)].add(kind)
        else:
            for action in actions:
                shown[(action, k, degree)].add(kind)
    lines = []
    for (action, k, degree), kinds in sorted(shown.items(), key=lambda item: (-item[0][2], min(item[1]), item[0][1], item[0][0])):
        types = ",".join(str(t) for t in sorted(kinds))
        label = f"Opp_{types}" if len(kinds) == 1 else f"Opp_{{{types}}}"
        lines.append(f"{label}({action}, s, {k}) = {format_decimal(degree)}")
    return lines
