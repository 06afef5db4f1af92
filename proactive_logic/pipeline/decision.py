"""The three proactive systems of section 4: HIRR only, EqM only, HIRR + EqM.

Action selection (Algorithm 4): the HIRR opportunity (Algorithm 3) is pooled
with EqM's inferred opportunities and
:func:`~proactive_logic.model.opportunity.evaluation_from_pool` picks one.  In every mode ``eq`` is 1 minus the highest degree of the mode's
pool (for ``eqm`` that is Eq(s, K)).

The fourth mode, ``early`` (:mod:`.early`), has one pool: EqM's opportunities
in the intention-aware system ``Sigma_I``; those of HIRR's help ``h`` are the
HIRR opportunities (the ones that act now are named by the proposal's robot
action, as in the other modes; a deferred one keeps ``h``'s name).

Several humans (``docs/several-humans.md``): HIRR recognises each human's
intention with their own actions and goals (a :class:`Party` each), or,
when they collaborate, one collective intention over all their actions; the
pool holds an Algorithm 3 opportunity per party, each naming whom it serves.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import TYPE_CHECKING, Mapping

from ..model.opportunity import Evaluation, Opportunity, evaluation_from_pool
from ..engines.reference import ReferenceEngine
from ..model.system import Atoms, Goal
from ..limits import DEFAULT_PLANNER, DEFAULT_TIMEOUT
from ..scenario.spec import Scenario
from ..scenario.system import ScenarioSystem
from ..vocabulary import COLLECTIVE, Mode, Source
from .early import Intention, IntentionModel, early_lookahead, help_action
from ..engines.protocol import engine_like

if TYPE_CHECKING:         # HIRR (the planner, unified-planning's reader) is imported when a pipeline plans
    from ..hirr.planner import Planner
    from ..hirr.recognition import Proposal, Recognition

MODES = tuple(Mode)
PAPER_MODES = (Mode.HIRR, Mode.EQM, Mode.INTEGRATED)
"""The paper's three systems: what ``run`` runs unless ``--mode`` says otherwise."""


@dataclass(frozen=True)
class Party:
    """Whose intention HIRR recognises: the one human of a single-human scenario
    (``name`` None), one of several humans, or all of them together
    (``[hirr] collaboration``: ``name`` is ``ann+ben``)."""

    name: str | None
    members: tuple[str, ...]
    actions: tuple[str, ...]
    goals: tuple[Goal, ...]


def parties(scenario: Scenario) -> tuple[Party, ...]:
    humans = scenario.humans
    if not scenario.several_humans:
        return (Party(None, tuple(h.name for h in humans), scenario.human_actions, scenario.goals),)
    if scenario.collaboration:
        members = tuple(h.name for h in humans)
        return (Party(COLLECTIVE.join(members), members, scenario.human_actions, scenario.goals),)
    return tuple(Party(h.name, (h.name,), h.actions, h.goals) for h in humans)


@dataclass(frozen=True)
class Decision:
    mode: Mode
    state: Atoms
    eq: Fraction
    opportunities: tuple[Opportunity, ...]
    chosen: Opportunity | None
    recognition: Recognition | None
    """Algorithm 1's outcome (a single-human scenario; see :attr:`recognitions`)."""
    proposal: Proposal | None
    eqm: Evaluation | None
    lookahead: int | None = None
    """The K the decision used (the early mode's may follow the plan)."""
    model: "IntentionModel | None" = None
    """The early mode's intention-aware system ``Sigma_I``."""
    recognitions: Mapping[str | None, Recognition] = field(default_factory=dict)
    """Each party's recognition (:class:`Party`; the key ``None`` for a single human)."""
    proposals: Mapping[str | None, Proposal] = field(default_factory=dict)
    members: Mapping[str | None, tuple[str, ...]] = field(default_factory=dict)
    """Each party's humans (the one human of a single-human scenario: ``human``, or its name)."""

    @classmethod
    def of_eqm(cls, evaluation: Evaluation) -> "Decision":
        """EqM alone, as a decision: an explicit system's (it has no humans, no HIRR)."""
        return cls(Mode.EQM, evaluation.state, evaluation.eq, evaluation.opportunities, evaluation.chosen,
                   None, None, evaluation, evaluation.lookahead)

    def proposal_for(self, o: Opportunity) -> Proposal | None:
        """The HIRR proposal a HIRR opportunity stands for."""
        return self.proposals.get(o.human) if o.source == Source.HIRR else None

    def intentions(self) -> dict[str, str | None]:
        """Each human's recognised goal (a collective one for each member)."""
        return member_intentions(self.recognitions, self.members)


def member_intentions(recognitions: Mapping[str | None, Recognition],
                      members: Mapping[str | None, tuple[str, ...]]) -> dict[str, str | None]:
    """Each human's recognised goal, from each party's recognition: a collective
    intention is each member's."""
    return {member: recognition.intention for name, recognition in recognitions.items() for member in members[name]}


class Pipeline:
    """Decides at scenario states; planner results and EqM values are cached.

    ``planners`` may be shared between pipelines (with other engines): their
    caches then serve them all."""

    def __init__(self, scenario: Scenario, system: ScenarioSystem, engine=None,
                 planner_name: str = DEFAULT_PLANNER, planner_timeout: float = DEFAULT_TIMEOUT,
                 planner: Planner | None = None, planners: Mapping[str | None, Planner] | None = None) -> None:
        self.scenario = scenario
        self.system = system
        self.engine = engine or ReferenceEngine(system)
        self._models: dict[tuple, tuple] = {}
        self.parties = parties(scenario)
        if planners is None:
            from ..hirr.planner import Planner
            planners = {p.name: Planner(scenario.pddl, p.actions, planner_name, planner_timeout, goals=p.goals)
                        for p in self.parties}
            if planner is not None:
                planners[self.parties[0].name] = planner
        self.planners = dict(planners)
        self.planner = self.planners[self.parties[0].name]

    def with_engine(self, engine) -> "Pipeline":
        """The same pipeline with another EqM engine, sharing the planners and their caches."""
        return Pipeline(self.scenario, self.system, engine, planners=self.planners)

    @property
    def plans_computed(self) -> int:
        return sum(p.stats.queries for p in self.planners.values())

    @property
    def planning_seconds(self) -> float:
        return sum(p.stats.seconds for p in self.planners.values())

    def recognize(self, state: Atoms, history: tuple[Atoms, ...] = (), party: Party | None = None
                  ) -> tuple[Recognition, Proposal | None, Opportunity | None]:
        """HIRR at ``state`` for ``party`` (default: the first): the scenario's
        recognition method (``[hirr] method``); ``cost-difference`` reads the
        party's actions off ``history``, the observed run up to ``state`` (see
        :func:`~proactive_logic.hirr.recognition.observed_actions`)."""
        from ..hirr.recognition import hirr_opportunity, propose, recognize, recognize_from_observations
        sc = self.scenario
        party = party or self.parties[0]
        planner = self.planners[party.name]
        if sc.recognition.reads_history:
            recognition = recognize_from_observations(planner, party.goals, state, history or (state,), sc.recognition)
        else:
            recognition = recognize(planner, party.goals, state)
        proposal = propose(sc.pddl, sc.robot_actions, party.goals, state, recognition, party.name)
        if proposal is None:
            return recognition, None, None
        opp = hirr_opportunity(proposal, state, self.system.des(state), self.system.des(proposal.result), sc.des_change)
        return recognition, proposal, opp

    def recognize_all(self, state: Atoms, history: tuple[Atoms, ...] = ()
                      ) -> dict[str | None, tuple[Recognition, Proposal | None, Opportunity | None]]:
        """HIRR for every party (:class:`Party`)."""
        return {p.name: self.recognize(state, history, p) for p in self.parties}

    def intentions(self, state: Atoms) -> dict[str, str | None]:
        """Each human's recognised goal at ``state`` (:func:`member_intentions`)."""
        return member_intentions({name: found[0] for name, found in self.recognize_all(state).items()},
                                 {p.name: p.members for p in self.parties})

    def decide(self, state: Atoms, mode: str, lookahead: int, history: tuple[Atoms, ...] = ()) -> Decision:
        """Algorithm 4 in ``mode``: the mode's pool, its Eq and its choice
        (:func:`~proactive_logic.model.opportunity.evaluation_from_pool`)."""
        mode = Mode(mode)
        if mode is Mode.EARLY:
            return self._early(state, lookahead, history)
        evaluation = None
        found: dict = {}
        pool: list[Opportunity] = []
        if mode in (Mode.HIRR, Mode.INTEGRATED):
            found = self.recognize_all(state, history)
            pool.extend(opp for _, _, opp in found.values() if opp is not None)
        if mode in (Mode.EQM, Mode.INTEGRATED):
            evaluation = self.engine.evaluate(state, lookahead)
        pooled = evaluation_from_pool(state, lookahead, pool, evaluation.opportunities if evaluation else ())
        return self._decision(mode, state, pooled, found, evaluation, lookahead)

    def _decision(self, mode: Mode, state: Atoms, pooled: Evaluation, found: dict, evaluation: Evaluation | None,
                  lookahead: int, model: IntentionModel | None = None) -> Decision:
        recognitions = {name: rec for name, (rec, _, _) in found.items()}
        proposals = {name: prop for name, (_, prop, _) in found.items() if prop is not None}
        single = not self.scenario.several_humans
        return Decision(mode, state, pooled.eq, pooled.opportunities, pooled.chosen,
                        recognitions.get(None) if single else None, proposals.get(None) if single else None,
                        evaluation, lookahead, model, recognitions, proposals, {p.name: p.members for p in self.parties})

    def early_model(self, state: Atoms, lookahead: int, history: tuple[Atoms, ...] = ()) -> tuple[IntentionModel, int, dict]:
        """``Sigma_I`` at ``state``, its K, and each party's recognition and proposal there (:mod:`.early`)."""
        key = (state, lookahead, history if self.scenario.recognition.reads_history else ())
        cached = self._models.get(key)
        if cached is None:
            found = self.recognize_all(state, history)
            intentions = {}
            for name, (recognition, _, _) in found.items():
                intention = Intention.of(self.scenario.pddl, state, recognition, name)
                if intention is not None:
                    intentions[name] = intention
            K = early_lookahead(self.scenario, tuple(intentions.values()), lookahead)
            model = IntentionModel(self.system, state, tuple(intentions.values()), K, self.scenario.des_change)
            cached = self._models[key] = (model, K, found)
        return cached

    def _early(self, state: Atoms, lookahead: int, history: tuple[Atoms, ...]) -> Decision:
        model, K, found = self.early_model(state, lookahead, history)
        engine = engine_like(self.engine, model)
        evaluation = engine.evaluate(state, K)
        pooled = evaluation_from_pool(state, K, as_proposed(model, found, evaluation.opportunities))
        return self._decision(Mode.EARLY, state, pooled, found, None, K, model)


def as_proposed(model: IntentionModel, found: dict, opportunities) -> list[Opportunity]:
    """Early integration's pool as the robot sees it: an opportunity of HIRR's help action
    in Sigma_I is HIRR's, for its party, and acting now it is the proposal's own action."""
    helping = {help_action(i): i.party for i in model.intentions}
    pool = []
    for o in opportunities:
        if o.action in helping:
            party = helping[o.action]
            proposal = found[party][1]
            assert proposal is not None
            o = replace(o, action=proposal.robot_action if o.acts_in == 0 else o.action, source=Source.HIRR,
                        human=party)
        pool.append(o)
    return pool
