"""Fast goal recognisers on the delete relaxation: landmarks and relaxed plans.

Both read the observations as the cost-difference method does (an ordered
subsequence of the human's plan, with gaps, from the problem's initial
state), score every goal with an exact rational, and rank the goals by it;
``most_likely`` is every goal whose score is at least the best score minus
``threshold`` (default 0: the best ones); the intention is that goal when it
is one.  Goals are conjunctions of positive atoms (a negative literal has
no landmark: refused).  The grounded task is Fast Downward's, as the exact
methods'.

``landmark`` -- goal completion, h_gc (Pereira, Oren and Meneguzzi,
    "Landmark-based heuristics for goal recognition", AAAI 2017)
    The fact landmarks L_g of each goal atom g (:func:`~.landmarks.fact_landmarks`;
    facts are atoms and the negations conditions read).
    A landmark is achieved when an observed fact is, or precedes one: the
    observed facts are the initial state's, and for each observation in
    turn the precondition and add effects of the observed action and the
    atoms of the state its effects lead to (applied in order from the
    initial state, as Pereira et al.'s recogniser does; an action with
    several ground forms of one name: those applicable there, else all);
    every landmark of an observed fact is achieved.  Then

        h_gc(G) = (1 / |G|) * sum over g in G of |achieved ∩ L_g| / |L_g|

``landmark-uniqueness`` -- h_uniq (the same paper)
    A landmark's uniqueness is 1 / (the number of goals whose landmarks
    include it); h_uniq(G) is the uniqueness of G's achieved landmarks
    over the uniqueness of all of G's landmarks.

``relaxed-plan`` -- after Ramírez and Geffner ("Plan recognition as
    planning", IJCAI 2009), their heuristic approximation
    For each goal an h_add relaxed plan from the initial state, supporters
    chosen cheapest first and, among equally cheap ones, observed actions
    first (:func:`~.landmarks.relaxed_plan`); the score is the fraction of
    the observations whose action is in the goal's relaxed plan.

A goal whose atoms are unreachable even in the relaxation scores 0 and is
listed as ``unreachable``; it is never most likely unless every goal is.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Sequence

from ..errors import InputError
from ..model.system import Atoms, Goal
from ..vocabulary import RecognitionMethod
from .atom_text import normalize_atom
from .grounded import GroundTask
from .landmarks import fact_landmarks, facts_of, relaxed_plan


@dataclass(frozen=True)
class GoalScore:
    goal: str
    score: Fraction
    reachable: bool
    landmarks: int | None = None        # |L_G| (landmark methods)
    achieved: int | None = None         # |achieved ∩ L_G|
    explained: int | None = None        # observations in the relaxed plan (relaxed-plan)


@dataclass(frozen=True)
class HeuristicRecognition:
    method: RecognitionMethod
    scores: tuple[GoalScore, ...]
    most_likely: tuple[str, ...]
    threshold: Fraction
    observations: int

    @property
    def intention(self) -> str | None:
        return self.most_likely[0] if len(self.most_likely) == 1 else None

    def to_json(self) -> dict:
        out: dict = {"method": str(self.method), "threshold": str(self.threshold),
                     "scores": {s.goal: str(s.score) for s in self.scores}}
        if self.method is RecognitionMethod.RELAXED_PLAN:
            out["observations_explained"] = {s.goal: s.explained for s in self.scores}
            out["observations"] = self.observations
        else:
            out["landmarks"] = {s.goal: {"total": s.landmarks, "achieved": s.achieved} for s in self.scores}
        out["unreachable"] = [s.goal for s in self.scores if not s.reachable]
        out["most_likely"] = list(self.most_likely)
        out["intention"] = self.intention
        return out


def positive_atoms(task: GroundTask, goal: Goal, where: str) -> tuple[list[int], bool]:
    """The task's atom indices of a goal's atoms, and whether they can all be
    true (an atom compiled away is true when it is in the initial state)."""
    found, possible = [], True
    for lit in goal.literals:
        if not lit.positive:
            raise InputError(where, None, f"goal {goal.name} has the negative literal (not {lit.atom}): "
                                          "the landmark and relaxed-plan methods take conjunctions of atoms")
        atom = normalize_atom(lit.atom)
        i = task.atom_index.get(atom)
        if i is not None:
            found.append(i)
        elif atom not in task.static_true:
            possible = False
    return found, possible


def _progress(op, state: set[int]) -> set[int]:
    """The state after ``op``'s effects (their conditions read the old state; deletes, then adds)."""
    fired = [e for e in op.effects if set(e.cond_pos_atoms) <= state and state.isdisjoint(e.cond_neg_atoms)]
    after = set(state)
    for e in fired:
        after -= set(e.delete_atoms)
    for e in fired:
        after |= set(e.add_atoms)
    return after


def _observed_facts(task: GroundTask, observations: Sequence[str], start: list[int]) -> int:
    """The observed facts of the relaxation (:func:`~.landmarks.facts_of`) as a bit set (see the module text)."""
    n = len(task.atoms)
    state = set(start)
    facts = set(facts_of(task, state))
    for ops in task.observed_ops(observations):
        candidates = sorted(ops)
        picked = [k for k in candidates if set(task.actions[k].pre_pos_atoms) <= state
                  and state.isdisjoint(task.actions[k].pre_neg_atoms)] or candidates
        for k in picked:
            op = task.actions[k]
            facts.update(op.pre_pos_atoms)
            facts.update(n + j for j in op.pre_neg_atoms)
            facts.update(a for e in op.effects for a in e.add_atoms)
            facts.update(n + d for e in op.effects for d in e.delete_atoms)
        if picked:
            state = _progress(task.actions[picked[0]], state)
            facts.update(facts_of(task, state))
    bits = 0
    for i in facts:
        bits |= 1 << i
    return bits


def _ranked(method: RecognitionMethod, scores: list[GoalScore], threshold: Fraction, m: int) -> HeuristicRecognition:
    reachable = [s for s in scores if s.reachable] or scores
    best = max(s.score for s in reachable)
    most = tuple(s.goal for s in reachable if s.score >= best - threshold)
    return HeuristicRecognition(method, tuple(scores), most, threshold, m)


def landmark_recognition(task: GroundTask, goals: Sequence[Goal], state: Atoms, observations: Sequence[str],
                         method: RecognitionMethod = RecognitionMethod.LANDMARK,
                         threshold: Fraction = Fraction(0), where: str = "--goals") -> HeuristicRecognition:
    start = task.state_indices(state)
    labels = fact_landmarks(task, facts_of(task, start))
    observed = _observed_facts(task, observations, start)
    achieved_all = 0
    for i in range(len(labels)):
        if observed >> i & 1 and labels[i] is not None:
            achieved_all |= labels[i]
    per_goal = []
    for goal in goals:
        atoms, possible = positive_atoms(task, goal, where)
        subgoals = [labels[i] for i in atoms]
        possible = possible and all(l is not None for l in subgoals)
        per_goal.append((goal, subgoals if possible else None))
    uniqueness: dict[int, int] = {}
    if method is RecognitionMethod.LANDMARK_UNIQUENESS:
        for _, subgoals in per_goal:
            if subgoals is not None:
                union = 0
                for l in subgoals:
                    union |= l
                for i in _bits(union):
                    uniqueness[i] = uniqueness.get(i, 0) + 1
    scores = []
    for goal, subgoals in per_goal:
        if subgoals is None:
            scores.append(GoalScore(goal.name, Fraction(0), False))
            continue
        union = 0
        for l in subgoals:
            union |= l
        done = union & achieved_all
        if method is RecognitionMethod.LANDMARK_UNIQUENESS:
            total = sum((Fraction(1, uniqueness[i]) for i in _bits(union)), Fraction(0))
            score = sum((Fraction(1, uniqueness[i]) for i in _bits(done)), Fraction(0)) / total if total else Fraction(1)
        elif subgoals:
            score = sum((Fraction((l & achieved_all).bit_count(), l.bit_count()) for l in subgoals), Fraction(0)) \
                / len(subgoals)
        else:
            score = Fraction(1)  # every atom of the goal was compiled away, true from the start
        scores.append(GoalScore(goal.name, score, True, union.bit_count(), done.bit_count()))
    return _ranked(method, scores, threshold, len(observations))


def relaxed_plan_recognition(task: GroundTask, goals: Sequence[Goal], state: Atoms, observations: Sequence[str],
                             threshold: Fraction = Fraction(0), where: str = "--goals") -> HeuristicRecognition:
    start = facts_of(task, task.state_indices(state))
    observed = task.observed_ops(observations)
    preferred = frozenset().union(*observed) if observed else frozenset()
    scores = []
    for goal in goals:
        atoms, possible = positive_atoms(task, goal, where)
        plan = relaxed_plan(task, start, atoms, preferred) if possible else None
        if plan is None:
            scores.append(GoalScore(goal.name, Fraction(0), False, explained=0))
            continue
        explained = sum(1 for ops in observed if ops & plan)
        score = Fraction(explained, len(observed)) if observed else Fraction(1)
        scores.append(GoalScore(goal.name, score, True, explained=explained))
    return _ranked(RecognitionMethod.RELAXED_PLAN, scores, threshold, len(observations))


def _bits(x: int):
    while x:
        low = x & -x
        yield low.bit_length() - 1
        x ^= low


def heuristic_recognition(task: GroundTask, goals: Sequence[Goal], state: Atoms, observations: Sequence[str],
                          method: RecognitionMethod, threshold: Fraction = Fraction(0),
                          where: str = "--goals") -> HeuristicRecognition:
    """The method's ranking (one of :attr:`RecognitionMethod.heuristic`)."""
    if method is RecognitionMethod.RELAXED_PLAN:
        return relaxed_plan_recognition(task, goals, state, observations, threshold, where)
    return landmark_recognition(task, goals, state, observations, method, threshold, where)
