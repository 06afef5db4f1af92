"""Probabilistic plan recognition from cost differences (Ramírez and Geffner 2010,
"Probabilistic plan recognition using off-the-shelf classical planners").

The observations ``O`` are an ordered subsequence of the human's plan, with
gaps.  For each goal G the planner finds ``c(G, O)``, the cheapest plan to G
that embeds O in order, and ``c(G, not O)``, the cheapest that does not (the
observations are compiled into the search: :mod:`.cost_difference`).  Then

    Delta(G) = c(G, O) - c(G, not O)
    P(O | G) = 1 / (1 + exp(beta * Delta(G)))
    P(G | O) = P(O | G) P(G) / sum over goals

with uniform priors ``P(G)`` unless given.  Infinite costs: no plan embeds O
(``c(G, O)`` infinite) gives ``P(O | G) = 0``; every plan embeds O
(``c(G, not O)`` infinite) gives ``P(O | G) = 1``; no plan at all gives 0.
``Delta`` is reported only when both costs are finite (else ``null``).

Exactness: the ranking is decided on exact values, never on floats.  With
uniform priors the most likely goals are those of least ``Delta`` (an
infinite cost placed as above).  With priors, ``ln(P(O | G) P(G))`` are
compared in 60-digit decimal arithmetic, in logarithms so that no beta * Delta
overflows (``exp`` is transcendental, so two different exact values never meet
there in practice).  The posterior printed is a
decimal string, the one place of the toolkit where a probability is rounded.
"""

from __future__ import annotations

import decimal
from dataclasses import dataclass, replace
from fractions import Fraction
from typing import Sequence

from ..model.system import Atoms, Goal
from ..progress import Progress
from ..vocabulary import RecognitionMethod
from .anytime import CostBound, Deadline, Query, bounds
from .planner import Planner

PRECISION = 60
SHOWN = 12  # decimal places of the printed posterior


@dataclass(frozen=True)
class GoalEvidence:
    goal: str
    cost_with: int | None      # c(G, O); None: no plan embeds the observations
    cost_without: int | None   # c(G, not O); None: every plan embeds them
    bounds_with: CostBound | None = None     # within a deadline: what is known of c(G, O) (None: exact)
    bounds_without: CostBound | None = None  # the same of c(G, not O)

    @classmethod
    def of_bounds(cls, goal: str, with_: CostBound, without: CostBound) -> "GoalEvidence":
        return cls(goal, with_.estimate, without.estimate, with_, without)

    @property
    def exact(self) -> bool:
        return all(b is None or b.exact for b in (self.bounds_with, self.bounds_without))

    def extremes(self) -> tuple["GoalEvidence", "GoalEvidence"]:
        """The most and the least likely this goal can be given the bounds: the
        evidence with c(G, O) least and c(G, not O) most, and the reverse."""
        w = self.bounds_with or CostBound.exact_value(self.cost_with)
        wo = self.bounds_without or CostBound.exact_value(self.cost_without)
        return GoalEvidence(self.goal, w.least, wo.most), GoalEvidence(self.goal, w.most, wo.least)

    @property
    def delta(self) -> int | None:
        if self.cost_with is None or self.cost_without is None:
            return None
        return self.cost_with - self.cost_without

    def rank(self) -> tuple[int, int]:
        """An exact order key, smaller is more likely: (class, Delta)."""
        if self.cost_with is None:
            return (2, 0)           # P(O | G) = 0
        if self.cost_without is None:
            return (0, 0)           # P(O | G) = 1
        return (1, self.delta)      # 1 / (1 + exp(beta Delta)), decreasing in Delta

    def log_likelihood(self, beta: Fraction, context: decimal.Context) -> decimal.Decimal | None:
        """ln P(O | G), or ``None`` when P(O | G) = 0.  In logarithms, so that no
        beta * Delta overflows: ln(1 / (1 + e^x)) = -(x + ln(1 + e^-x)) for x > 0."""
        kind, delta = self.rank()
        if kind == 2:
            return None
        if kind == 0:
            return decimal.Decimal(0)
        x = context.multiply(_decimal(beta, context), decimal.Decimal(delta))
        if x > 0:
            return context.minus(context.add(x, context.ln(context.add(1, context.exp(context.minus(x))))))
        return context.minus(context.ln(context.add(1, context.exp(x))))


@dataclass(frozen=True)
class CostDifferenceRecognition:
    evidence: tuple[GoalEvidence, ...]
    posterior: dict[str, decimal.Decimal]
    most_likely: tuple[str, ...]
    beta: Fraction

    certainty: str = "exact"
    deadline: float | None = None
    complete: bool = True

    @property
    def intention(self) -> str | None:
        return self.most_likely[0] if len(self.most_likely) == 1 else None

    def to_json(self) -> dict:
        quantum = decimal.Decimal(1).scaleb(-SHOWN)
        out = {
            "method": RecognitionMethod.COST_DIFFERENCE,
            "beta": str(self.beta),
            "costs": {e.goal: {"with_observations": e.cost_with, "without_observations": e.cost_without}
                      for e in self.evidence},
            "cost_status": {e.goal: "exact" if e.exact else "bounded" for e in self.evidence},
            "cost_difference": {e.goal: e.delta for e in self.evidence},
            "posterior": {g: f"{p.quantize(quantum):f}" for g, p in self.posterior.items()},
            "most_likely": list(self.most_likely),
            "intention": self.intention,
            "certainty": self.certainty,
            "certainty_note": CERTAINTY[self.certainty],
        }
        if any(e.bounds_with is not None for e in self.evidence):
            out["cost_bounds"] = {e.goal: {"with_observations": e.bounds_with.to_json(),
                                           "without_observations": e.bounds_without.to_json()}
                                  for e in self.evidence}
        if self.deadline is not None:
            out["deadline"] = self.deadline
            out["complete"] = self.complete
        return out


def _decimal(value: Fraction, context: decimal.Context) -> decimal.Decimal:
    return context.divide(decimal.Decimal(value.numerator), decimal.Decimal(value.denominator))


def cost_difference_recognition(planner: Planner, goals: Sequence[Goal], state: Atoms, observations: Sequence[str],
                                beta: Fraction = Fraction(1),
                                priors: dict[str, Fraction] | None = None,
                                progress: Progress | None = None,
                                deadline: Deadline | None = None) -> CostDifferenceRecognition:
    """The posterior; with ``deadline`` from
    the bounds found by then (:mod:`.anytime`), else from exact costs (each
    goal's searches within the planner's timeout)."""
    if deadline is None:
        evidence = [GoalEvidence(g.name, *planner.costs_with_and_without(state, g, observations))
                    for g in Progress.each_of(progress, goals, lambda g: g.name)]
        return ranked(evidence, goals, beta, priors)
    queries = [Query(g, must, planner.observed_task(state, g, observations)) for g in goals for must in (True, False)]
    found = bounds(queries, planner.pddl_state(state), observations, deadline,
                   None if progress is None else progress.working_on, planner.timeout)
    complete = all(b is not None for b in found)
    unknown = CostBound(0, None)
    evidence = [GoalEvidence.of_bounds(g.name, found[2 * i] or unknown, found[2 * i + 1] or unknown)
                for i, g in enumerate(goals)]
    result = ranked(evidence, goals, beta, priors)
    return replace(result, deadline=deadline.seconds, complete=complete)


def ranked(evidence: list[GoalEvidence], goals: Sequence[Goal], beta: Fraction,
           priors: dict[str, Fraction] | None) -> CostDifferenceRecognition:
    """The posterior and the most likely goals of the evidence, and how certain they are."""
    context = decimal.Context(prec=PRECISION, Emax=decimal.MAX_EMAX, Emin=decimal.MIN_EMIN)
    prior = priors or {g.name: Fraction(1, len(goals)) for g in goals}
    # ln(P(O | G) P(G)) per goal (None: probability 0), then the posterior relative to the largest
    logs: dict[str, decimal.Decimal | None] = {}
    for e in evidence:
        likelihood = e.log_likelihood(beta, context)
        logs[e.goal] = None if likelihood is None or prior[e.goal] == 0 else \
            context.add(likelihood, context.ln(_decimal(prior[e.goal], context)))
    top = max((w for w in logs.values() if w is not None), default=None)
    weights = {g: decimal.Decimal(0) if w is None or top is None else context.exp(context.subtract(w, top))
               for g, w in logs.items()}
    total = sum(weights.values(), decimal.Decimal(0))
    posterior = {g: (context.divide(w, total) if total else decimal.Decimal(0)) for g, w in weights.items()}
    if priors is None:  # exact: the least Delta
        possible = [e for e in evidence if e.rank()[0] < 2]
        best = min((e.rank() for e in possible), default=None)
        most_likely = tuple(e.goal for e in possible if e.rank() == best)
    else:
        most_likely = tuple(g for g, w in logs.items() if w is not None and w == top)
    certainty = _certainty(evidence, most_likely, beta, prior, context)
    return CostDifferenceRecognition(tuple(evidence), posterior, most_likely, beta, certainty)


CERTAINTY = {
    "exact": "every cost is exact",
    "certain": "some costs are bounded, and the most likely goals are the same for every cost within the bounds",
    "uncertain": "some costs are bounded, and other costs within the bounds would make other goals most likely",
}


def _certainty(evidence: list[GoalEvidence], most_likely: tuple[str, ...], beta: Fraction,
               prior: dict[str, Fraction], context: decimal.Context) -> str:
    """``exact``, or whether the most likely goals stay so for every cost within the bounds:
    each of them at its least likely must stay above every other goal at its most likely
    (and tied ones must be exact, so that the tie is)."""
    if all(e.exact for e in evidence):
        return "exact"

    def weight(e: GoalEvidence) -> decimal.Decimal | None:
        likelihood = e.log_likelihood(beta, context)
        return None if likelihood is None else context.add(likelihood, context.ln(_decimal(prior[e.goal], context)))

    def above(a: decimal.Decimal | None, b: decimal.Decimal | None) -> bool:
        return a is not None and (b is None or a > b)

    top = [e for e in evidence if e.goal in most_likely]
    others = [e for e in evidence if e.goal not in most_likely]
    if len(top) > 1 and not all(e.exact for e in top):
        return "uncertain"
    if not top:
        return "uncertain"
    lowest = [weight(e.extremes()[1]) for e in top]
    highest = [weight(e.extremes()[0]) for e in others]
    if all(above(low, high) for low in lowest for high in highest):
        return "certain"
    return "uncertain"
