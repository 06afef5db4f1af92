"""The three proactive systems of section 4: HIRR only, EqM only, HIRR + EqM.

Action selection (Algorithm 4): the HIRR opportunity (Algorithm 3) is pooled
with EqM's inferred opportunities and
:func:`~proactive_logic.model.opportunity.evaluation_from_pool` picks one.  In every mode ``eq`` is 1 minus the highest degree of the mode's
pool (for ``eqm`` that is Eq(s, K)).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from ..model.opportunity import Evaluation, Opportunity, evaluation_from_pool
from ..engines.reference import ReferenceEngine
from ..hirr.recognition import (
    Proposal, Recognition, hirr_opportunity, propose, recognize, recognize_by_cost_difference
)
from ..model.system import Atoms
from ..hirr.planner import DEFAULT_PLANNER, DEFAULT_TIMEOUT, Planner
from ..scenario.spec import Scenario
from ..scenario.system import ScenarioSystem
from ..vocabulary import Mode, RecognitionMethod

MODES = tuple(Mode)


@dataclass(frozen=True)
class Decision:
    mode: Mode
    state: Atoms
    eq: Fraction
    opportunities: tuple[Opportunity, ...]
    chosen: Opportunity | None
    recognition: Recognition | None
    proposal: Proposal | None
    eqm: Evaluation | None


class Pipeline:
    """Decides at scenario states; planner results and EqM values are cached.

    ``planner`` may be shared between pipelines (with other engines): its
    cache then serves them all."""

    def __init__(self, scenario: Scenario, system: ScenarioSystem, engine=None,
                 planner_name: str = DEFAULT_PLANNER, planner_timeout: float = DEFAULT_TIMEOUT,
                 planner: Planner | None = None) -> None:
        self.scenario = scenario
        self.system = system
        self.engine = engine or ReferenceEngine(system)
        self.planner = planner or Planner(scenario.pddl, scenario.human_actions, planner_name, planner_timeout,
                                          goals=scenario.goals)

    def with_engine(self, engine) -> "Pipeline":
        """The same pipeline with another EqM engine, sharing the planner and its cache."""
        return Pipeline(self.scenario, self.system, engine, planner=self.planner)

    def recognize(self, state: Atoms, history: tuple[Atoms, ...] = ()) -> tuple[Recognition, Proposal | None, Opportunity | None]:
        """HIRR at ``state``: the scenario's recognition method (``[hirr] method``);
        ``cost-difference`` reads the human's actions off ``history``, the observed
        run up to ``state`` (see :func:`~proactive_logic.hirr.recognition.observed_actions`)."""
        sc = self.scenario
        if sc.recognition is RecognitionMethod.COST_DIFFERENCE:
            recognition = recognize_by_cost_difference(self.planner, sc.goals, state, history or (state,))
        else:
            recognition = recognize(self.planner, sc.goals, state)
        proposal = propose(sc.pddl, sc.robot_actions, sc.goals, state, recognition)
        if proposal is None:
            return recognition, None, None
        opp = hirr_opportunity(proposal, state, self.system.des(state), self.system.des(proposal.result), sc.des_change)
        return recognition, proposal, opp

    def decide(self, state: Atoms, mode: str, lookahead: int, history: tuple[Atoms, ...] = ()) -> Decision:
        """Algorithm 4 in ``mode``: the mode's pool, its Eq and its choice
        (:func:`~proactive_logic.model.opportunity.evaluation_from_pool`)."""
        mode = Mode(mode)
        recognition = proposal = hirr_opp = evaluation = None
        pool: list[Opportunity] = []
        if mode in (Mode.HIRR, Mode.INTEGRATED):
            recognition, proposal, hirr_opp = self.recognize(state, history)
            if hirr_opp is not None:
                pool.append(hirr_opp)
        if mode in (Mode.EQM, Mode.INTEGRATED):
            evaluation = self.engine.evaluate(state, lookahead)
            pool.extend(evaluation.opportunities)
        pooled = evaluation_from_pool(state, lookahead, pool)
        return Decision(mode, state, pooled.eq, pooled.opportunities, pooled.chosen, recognition, proposal, evaluation)
