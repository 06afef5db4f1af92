"""``proactive crosscheck``: every EqM value computed by every engine, compared.

For every evaluated state: each ``Opp_i(a, s, k)`` of the pool (its degree),
``Eq(s, K)`` and the chosen opportunity.  The first engine is the baseline; a
mismatch is any quantity on which some engine differs from it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from typing import Sequence

from ..engines.protocol import Engine
from ..errors import InputError
from ..exact import format_degree
from ..limits import DEFAULT_PLANNER, DEFAULT_TIMEOUT
from ..model.conventions import DEFAULT, Conventions
from ..model.system import DynamicSystem
from ..scenario.loading import Loaded
from ..scenario.system import ScenarioSystem
from ..vocabulary import EngineName


@dataclass(frozen=True)
class Mismatch:
    state: str
    action: str | None
    kind: str  # "0".."6", "eq" or "chosen"
    k: int | None
    values: dict[str, str]

    def to_json(self) -> dict:
        return {"state": self.state, "action": self.action, "type": int(self.kind) if self.kind.isdigit() else self.kind,
                "k": self.k, "values": self.values}


@dataclass
class Report:
    engines: list[str]
    states: int = 0
    quantities: int = 0
    mismatches: list[Mismatch] = field(default_factory=list)

    @property
    def values(self) -> int:
        return self.quantities * len(self.engines)

    def to_json(self) -> dict:
        return {"engines": self.engines, "states": self.states, "quantities": self.quantities, "values": self.values,
                "mismatches": [m.to_json() for m in self.mismatches]}


def _chosen_text(ev) -> str:
    c = ev.chosen
    return "none" if c is None else f"Opp_{c.kind}({c.action}, k={c.k}) = {format_degree(c.degree)}"


def crosscheck(system: DynamicSystem, engines: list[Engine], states: list, lookahead: int, progress=None) -> Report:
    report = Report([e.name for e in engines])
    if progress is not None:
        progress.working_on("solving every state")
    for engine in engines:
        engine.prepare(states, lookahead)
    for state in states:
        if progress is not None:
            progress.working_on(system.label(state))
        _compare(report, engines, state, system.label(state), lookahead)
        if progress is not None:
            progress.advance()
    return report


def crosscheck_early(pipeline, names: list[str], states: list, lookahead: int, conventions, timeout: float | None,
                     progress=None) -> Report:
    """The early mode: at each state, every engine on that state's
    intention-aware system ``Sigma_I`` with its K (:mod:`~proactive_logic.pipeline.early`)."""
    from ..engines.protocol import make_engine

    report = Report(list(names))
    for state in states:
        label = pipeline.system.label(state)
        if progress is not None:
            progress.working_on(f"{label} (planning)")
        model, K, _ = pipeline.early_model(state, lookahead)
        if progress is not None:
            progress.working_on(label)
        engines = [make_engine(n, model, conventions, timeout) for n in names]
        _compare(report, engines, state, label, K)
        if progress is not None:
            progress.advance()
    return report


def _compare(report: Report, engines: list[Engine], state, label: str, lookahead: int) -> None:
    """Every quantity at ``state`` by every engine, its mismatches added to ``report``."""
    report.states += 1
    tables = []
    evaluations = []
    for engine in engines:
        tables.append({(o.kind, o.action, o.k): o.degree for o in engine.pool(state, lookahead)})
        evaluations.append(engine.evaluate(state, lookahead))
    keys = sorted(set().union(*tables), key=lambda t: (t[2], t[0], t[1]))
    for key in keys:
        report.quantities += 1
        got = [t.get(key) for t in tables]
        if any(g != got[0] for g in got):
            kind, action, k = key
            report.mismatches.append(Mismatch(label, action, str(kind), k, {
                e.name: ("missing" if g is None else format_degree(g)) for e, g in zip(engines, got)}))
    report.quantities += 2
    eqs = [ev.eq for ev in evaluations]
    if any(q != eqs[0] for q in eqs):
        report.mismatches.append(Mismatch(label, None, "eq", lookahead, {e.name: format_degree(q) for e, q in zip(engines, eqs)}))
    chosen = [_chosen_text(ev) for ev in evaluations]
    if any(c != chosen[0] for c in chosen):
        report.mismatches.append(Mismatch(label, None, "chosen", None, dict(zip(report.engines, chosen))))


def crosscheck_loaded(loaded: Loaded, names: Sequence[str] | None = None, lookahead: int | None = None,
                      early: bool = False, conventions: Conventions = DEFAULT, solver_timeout: float | None = None,
                      planner: str = DEFAULT_PLANNER, planner_timeout: float = DEFAULT_TIMEOUT,
                      progress: bool = False) -> Report:
    """``proactive crosscheck`` on a loaded system: the engines ``names`` (default: every
    engine of the table that takes the system) at every named state (a slice's own
    states), at ``lookahead`` (default: the system's); ``early``: on each state's
    intention-aware system.  What cannot be cross-checked is refused before any work."""
    from ..engines.protocol import crosscheck_engines, make_engine, supports
    from ..pipeline.decision import Pipeline
    from ..progress import Progress

    system = loaded.system
    lookahead = loaded.lookahead if lookahead is None else lookahead
    names = list(names) if names is not None else list(crosscheck_engines(system))
    for n in names:
        refused = supports(EngineName(n), system) if n in tuple(EngineName) else None
        if refused is not None:
            raise InputError(None, "--engines", refused)
    states = loaded.slice_states() or loaded.all_states()
    loaded.inside_slice(states, lookahead, "-K")
    with Progress(len(states), "crosscheck", enabled_here=progress) as shown:
        if not early:
            engines = [make_engine(n, system, conventions, timeout=solver_timeout) for n in names]
            return crosscheck(system, engines, states, lookahead, shown)
        scenario = loaded.scenario
        if scenario is None or not isinstance(system, ScenarioSystem):
            raise InputError(loaded.source, "--mode", "the early mode needs a scenario directory (goals, PDDL)")
        if scenario.recognition.reads_history:
            raise InputError(loaded.source, "--mode", "the early crosscheck recognises at each state alone; [hirr] "
                                                      f"method = {scenario.recognition} reads the human's "
                                                      "actions off an observed run (use shortest-plan)")
        # Sigma_I is derived from the scenario: the factored encoding, which reads its rules, becomes the explicit one
        names = list(dict.fromkeys(EngineName.ASP if n == EngineName.ASP_FACTORED else n for n in names))
        pipeline = Pipeline(scenario, system, None, planner, planner_timeout)
        return crosscheck_early(pipeline, names, states, lookahead, conventions, solver_timeout, shown)
