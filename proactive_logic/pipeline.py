"""The three proactive systems of section 4: HIRR only, EqM only, HIRR + EqM.

Action selection (Algorithm 4): the HIRR opportunity (Algorithm 3) is pooled
with EqM's inferred opportunities and :func:`proactive_logic.eqm.choose`
picks one.  In every mode ``eq`` is 1 minus the highest degree of the mode's
pool (for ``eqm`` that is Eq(s, K)).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from .eqm import Evaluation, Opportunity, ReferenceEngine, choose
from .exact import ONE
from .hirr import Proposal, Recognition, hirr_opportunity, propose, recognize
from .model import Atoms
from .planner import DEFAULT_PLANNER, DEFAULT_TIMEOUT, Planner
from .scenario.spec import Scenario
from .scenario.system import ScenarioSystem

MODES = ("hirr", "eqm", "integrated")


@dataclass(frozen=True)
class Decision:
    mode: str
    state: Atoms
    eq: Fraction
    opportunities: tuple[Opportunity, ...]
    chosen: Opportunity | None
    recognition: Recognition | None
    proposal: Proposal | None
    eqm: Evaluation | None


class Pipeline:
    """Decides at scenario states; planner results and EqM values are cached."""

    def __init__(self, scenario: Scenario, system: ScenarioSystem, engine: ReferenceEngine | None = None,
                 planner_name: str = DEFAULT_PLANNER, planner_timeout: float = DEFAULT_TIMEOUT) -> None:
        self.scenario = scenario
        self.system = system
        self.engine = engine or ReferenceEngine(system)
        self.planner = Planner(scenario.pddl, scenario.human_actions, planner_name, planner_timeout)

    def with_engine(self, engine) -> "Pipeline":
        """The same pipeline with another EqM engine, sharing the planner and its cache."""
        other = Pipeline.__new__(Pipeline)
        other.scenario, other.system, other.engine, other.planner = self.scenario, self.system, engine, self.planner
        return other

    def recognize(self, state: Atoms) -> tuple[Recognition, Proposal | None, Opportunity | None]:
        sc = self.scenario
        recognition = recognize(self.planner, sc.goals, state)
        proposal = propose(sc.pddl, sc.robot_actions, sc.goals, state, recognition)
        if proposal is None:
            return recognition, None, None
        opp = hirr_opportunity(proposal, state, self.system.des(state), self.system.des(proposal.result), sc.des_change)
        return recognition, proposal, opp

    def decide(self, state: Atoms, mode: str, horizon: int) -> Decision:
        if mode not in MODES:
            raise ValueError(f"unknown mode {mode!r}")
        recognition = proposal = hirr_opp = evaluation = None
        pool: list[Opportunity] = []
        if mode in ("hirr", "integrated"):
            recognition, proposal, hirr_opp = self.recognize(state)
            if hirr_opp is not None and hirr_opp.degree > 0:
                pool.append(hirr_opp)
        if mode in ("eqm", "integrated"):
            evaluation = self.engine.evaluate(state, horizon)
            pool.extend(evaluation.opportunities)
        pool.sort(key=Opportunity.sort_key)
        chosen = choose(pool)
        top = pool[0].degree if pool else Fraction(0)
        return Decision(mode, state, ONE - top, tuple(pool), chosen, recognition, proposal, evaluation)
