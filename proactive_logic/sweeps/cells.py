"""``proactive sweep``: ``run`` or ``check`` for every cell of a parameter grid.

A grid is one or more axes (``--grid``, read by
:func:`~proactive_logic.scenario.values.grid`); its cells are every
combination of their values, the first axis varying slowest, numbered from 0
in that order.  Each cell is one task (:func:`sweep_cell`, run on Dask by
:func:`~proactive_logic.sweeps.cluster.run_cells`): it loads the scenario
where it runs, changes the cell's values
(:func:`~proactive_logic.scenario.values.with_values`) and answers with a
plain dict -- the verdict of ``--property`` on the policy's closed loop, or
else the choice of the policy's mode at each state of the scenario's observed
run -- or with the error that stopped it, one line; the other cells go on.
The cells come back in their order, whatever the number of workers or the
order they finish in: the table is a function of the grid alone.

A worker keeps the scenario it loaded and HIRR's planners (their plans do not
depend on a Des value, ``e`` or K) for the next cells of the same sweep.
"""

from __future__ import annotations

import itertools
import threading
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Callable

from ..engines.protocol import make_engine
from ..errors import ExitCode, InputError, ProactiveError, one_line
from ..ltlf.syntax import parse
from ..loop.queries import parse_query
from ..pipeline.activity import decision_activity
from . import executors
from .cluster import Crashed
from ..pipeline.decision import Pipeline
from ..scenario.loading import Loaded, load_scenario
from ..scenario.system import ScenarioSystem
from ..scenario.values import Parameter, grid, shown_value, with_values
from ..vocabulary import Checker, EngineName, Mode, PolicyName, count
from ..loop.check import check, check_vocabulary, mentions_intention
from ..loop.closed_loop import Policy, loop_of

FORMAT = "proactive-logic/sweep@1"
MAX_CELLS = 10_000
"""The most cells one sweep may have (each is a run or a check of the closed loop)."""
FAILED = "failed"
"""The outcome category of a cell that raised an error (the tables, the heat-map)."""

Value = Fraction | int
Axis = tuple[Parameter, tuple]


@dataclass(frozen=True)
class Cell:
    """One combination of the grid's values; ``index`` is its place in the table."""

    index: int
    values: tuple[tuple[str, Value], ...]

    def shown(self) -> dict[str, str | int]:
        """The values as the JSON contract gives them: ``"p/q"``, K as a number."""
        return {name: shown_json(v) for name, v in self.values}


@dataclass(frozen=True)
class Question:
    """What every cell asks, the same for all: picklable, sent to each worker."""

    source: str                  # the scenario as the workers open it: a path, or a built-in's name
    policy: PolicyName
    property: str | None = None  # None: the run's choices
    start: str | None = None     # --state: the check's start; for a run, the one state decided
    length: int | None = None
    checker: Checker | None = None    # None: check's default for the loop (asp bounded or acyclic, explicit with cycles)
    run: str | None = None       # the observed run (default: the mode's run, else the first)
    planner: str | None = None
    planner_timeout: float | None = None
    solver_timeout: float | None = None
    token: str = ""              # which sweep: a worker's cache serves one sweep's cells
    quantitative: bool = False   # ``property`` is a query (sweep --query): the cell's value, exact


def question_of(loaded: Loaded, opened: str, policy: str | None = None, property: str | None = None,
                state: str | None = None, length: int | None = None, checker: str | None = None,
                run: str | None = None, planner: str | None = None, planner_timeout: float | None = None,
                solver_timeout: float | None = None, quantitative: bool = False) -> Question:
    """What every cell of a sweep of ``loaded`` asks (opened by the workers as ``opened``),
    checked before a cluster starts: a property's names and start state, a run or a state
    that exists, options that go together."""
    import os

    chosen = PolicyName(policy) if policy else default_policy(loaded)
    start = state
    if property is None:
        for option, value in (("--length", length), ("--checker", checker)):
            if value is not None:
                raise InputError(None, option, "works with --property (a check of the closed loop)")
        if chosen is PolicyName.NONE:
            raise InputError(None, "--policy", "policy none never acts: give --property to sweep its loop's verdicts")
    else:
        if run is not None:
            raise InputError(None, "--run", "a run's choices are swept without --property; a check starts at --state")
        formula = parse_query(property, (None, "--query")).formula if quantitative else parse(property)
        check_vocabulary(formula, loop_of(loaded, Policy(chosen, loaded.lookahead), None, None,
                                          mentions_intention(formula)), (None, "--query" if quantitative else "--property"),
                         property)
        start = state or loaded.initial
        if start is None:
            raise InputError(loaded.source, "--state", "give the start state with --state (this scenario has no "
                                                       "initial state)")
        loaded.state(start)
    q = Question(opened, chosen, property, start, length, Checker(checker) if checker else None, run, planner,
                 planner_timeout, solver_timeout, os.urandom(6).hex(), quantitative)
    if property is None:
        run_states(loaded, q)   # the run or the state exists
    return q


@dataclass
class Sweep:
    """A sweep's answer: every cell in order, with its outcome or its error."""

    question: Question
    scenario: str
    source: str                  # the scenario.toml the command read
    axes: list[Axis]
    cells: list[Cell]
    results: list[dict]
    workers: int = 0
    scheduler: str | None = None
    states: list[str] = field(default_factory=list)
    executor: str = "dask"         # where the cells ran (:mod:`.executors`)
    usage: list = field(default_factory=list)   # each worker's CPU seconds and peak memory (executors.Usage)

    def where(self) -> str:
        """The workers in words, with what they spent."""
        kind = {"in-process": "in this process", "pool": "a process pool",
                "dask": self.scheduler or "an embedded Dask cluster"}[self.executor]
        if not self.usage:
            return f"{count(self.workers, 'worker')} ({kind})"
        cpu = ", ".join(f"{u.cpu_seconds:.1f}" for u in self.usage)
        memory = ", ".join(f"{u.max_rss_mb:.0f}" for u in self.usage)
        return f"{count(self.workers, 'worker')} ({kind}; CPU {cpu} s; peak memory {memory} MB)"

    @property
    def checker(self) -> str | None:
        """The checker the cells ran: the one asked for, else the loop's default (with --property)."""
        if self.question.property is None:
            return None
        if self.question.checker is not None:
            return str(self.question.checker)
        return next((r["checker"] for r in self.results if r.get("checker")), None)

    @property
    def failed(self) -> list[dict]:
        return [r for r in self.results if r["error"] is not None]

    def to_json(self) -> dict:
        q = self.question
        return {
            "format": FORMAT, "scenario": self.scenario, "source": self.source,
            "grid": [{"parameter": p.name, "key": p.key, "values": [shown_json(v) for v in values]}
                     for p, values in self.axes],
            "policy": q.policy, "property": q.property,
            "run": None if q.property is not None else q.run, "states": None if q.property is not None else self.states,
            "start": q.start if q.property is not None else None,
            "length": q.length, "checker": self.checker,
            "cells": [{"index": c.index, "values": c.shown(), "outcome": r["outcome"], "error": r["error"],
                       "exit_code": r.get("exit_code") if r["error"] is not None else None}
                      for c, r in zip(self.cells, self.results)],
            "failed": len(self.failed), "complete": not self.failed, "workers": self.workers,
            "scheduler": self.scheduler, "executor": self.executor,
            # what each worker process spent (this process for in-process): CPU seconds, peak memory
            "worker_usage": [{"cpu_seconds": round(u.cpu_seconds, 3), "max_rss_mb": round(u.max_rss_mb, 1)}
                             for u in self.usage],
        }

    def csv_rows(self) -> list[list[str]]:
        """The table: one row per cell (per cell and state for a run), the parameters first."""
        names = [p.name for p, _ in self.axes]
        if self.question.property is not None:
            rows = [[*names, "outcome", "error"]]
            for c, r in zip(self.cells, self.results):
                rows.append([*map(shown_value, dict(c.values).values()), r["outcome"] or FAILED * (r["error"] is not None),
                             r["error"] or ""])
            return rows
        rows = [[*names, "state", "chosen", "source", "type", "action", "k", "degree", "eq", "activity", "error"]]
        for c, r in zip(self.cells, self.results):
            values = [shown_value(v) for _, v in c.values]
            if r["error"] is not None:
                rows.append([*values, "", FAILED, "", "", "", "", "", "", "", r["error"]])
                continue
            for step in r["outcome"]:
                o = step["chosen"]
                if o is None:
                    rows.append([*values, step["state"], "none", "", "", "", "", "", step["eq"], "", ""])
                else:
                    rows.append([*values, step["state"], label(o), o["source"], str(o["type"]), o["action"],
                                 str(o["k"]), o["degree"], step["eq"], o["activity"], ""])
        return rows

    def category(self, result: dict, state: str | None) -> str:
        """A cell's outcome as the heat-map colours it: the verdict, the chosen
        opportunity at ``state`` (``none``), or :data:`FAILED`."""
        if result["error"] is not None:
            return FAILED
        if self.question.property is not None:
            return result["outcome"]
        step = next(s for s in result["outcome"] if s["state"] == state)
        return "none" if step["chosen"] is None else label(step["chosen"])


def shown_json(value: Value) -> str | int:
    return value if isinstance(value, int) else shown_value(value)


def label(chosen: dict) -> str:
    """``Opp_5(warn, k=2)``; a HIRR opportunity of several humans names whom it serves."""
    whom = f" [{chosen['human']}]" if chosen.get("human") else ""
    return f"Opp_{chosen['type']}({chosen['action']}, k={chosen['k']}){whom}"


# -- the grid ------------------------------------------------------------------------------
def axes_of(loaded: Loaded, texts: list[str]) -> list[Axis]:
    """Each ``--grid`` read on the scenario; a parameter given twice, or too many cells, is one line."""
    assert loaded.scenario is not None
    axes = [grid(loaded.scenario, text, "--grid") for text in texts]
    names = [p.name for p, _ in axes]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise InputError(None, "--grid", f"{', '.join(twice)} given more than once")
    total = 1
    for _, values in axes:
        total *= len(values)
    if total > MAX_CELLS:
        raise InputError(None, "--grid", f"{total:,} cells (at most {MAX_CELLS:,})")
    return axes


def cells_of(axes: list[Axis]) -> list[Cell]:
    names = [p.name for p, _ in axes]
    return [Cell(i, tuple(zip(names, combination)))
            for i, combination in enumerate(itertools.product(*(values for _, values in axes)))]


def default_policy(loaded: Loaded) -> PolicyName:
    """As ``run`` has it for a scenario: integrated with HIRR's goals, else EqM alone."""
    assert loaded.scenario is not None
    return PolicyName.INTEGRATED if loaded.scenario.goals else PolicyName.EQM


def run_states(loaded: Loaded, q: Question) -> list[str]:
    """The states a run sweep decides at: the mode's observed run's, or ``--state``."""
    assert loaded.scenario is not None
    if q.start is not None:
        loaded.state(q.start)
        return [q.start]
    return list(loaded.scenario.run(q.run, q.policy.mode).states)


# -- one cell, in a worker -----------------------------------------------------------------
_BASES = threading.local()
"""Each worker thread's cache (a worker of several threads runs cells side by side; a planner is one thread's)."""


def _base(q: Question) -> tuple[Loaded, dict]:
    """The scenario as loaded and HIRR's planners, once per sweep and worker thread."""
    key = (q.source, q.token)
    if getattr(_BASES, "key", None) != key:
        loaded = load_scenario(q.source)
        assert loaded.scenario is not None and isinstance(loaded.system, ScenarioSystem)
        planners = Pipeline(loaded.scenario, loaded.system, None, *_planner(q)).planners
        _BASES.key, _BASES.value = key, (loaded, planners)   # one sweep at a time
    return _BASES.value


def _planner(q: Question) -> tuple:
    return tuple(x for x in (q.planner, q.planner_timeout) if x is not None)


def sweep_cell(q: Question, values: tuple[tuple[str, Value], ...]) -> dict:
    """The outcome of one cell (see the module), or its error: a plain dict."""
    try:
        base, planners = _base(q)
        assert base.scenario is not None
        scenario = with_values(base.scenario, dict(values))
        system = ScenarioSystem(scenario)
        loaded = Loaded(base.source, system, scenario.lookahead, scenario)
        if q.property is not None and q.quantitative:
            return {"outcome": _value(loaded, q), "error": None, "exit_code": ExitCode.OK}
        if q.property is not None:
            verdict = _verdict(loaded, q, planners)
            return {"outcome": verdict.word, "checker": str(verdict.checker), "error": None, "exit_code": ExitCode.OK}
        return {"outcome": _choices(loaded, q, planners), "error": None, "exit_code": ExitCode.OK}
    except ProactiveError as error:
        return {"outcome": None, "error": one_line(str(error)), "exit_code": int(error.exit_code)}
    except Exception as error:  # a bug: this cell's, reported with it; the others go on
        return {"outcome": None, "error": one_line(f"internal error: {type(error).__name__}: {error}"),
                "exit_code": int(ExitCode.INTERNAL)}


def _verdict(loaded: Loaded, q: Question, planners: dict):
    assert loaded.scenario is not None and q.property is not None
    engine = make_engine(EngineName.VECTOR, loaded.system, timeout=q.solver_timeout)
    pipeline = Pipeline(loaded.scenario, loaded.system, engine, planners=planners)
    formula = parse(q.property)
    loop = loop_of(loaded, Policy(q.policy, loaded.lookahead), engine, pipeline, mentions_intention(formula))
    check_vocabulary(formula, loop, (None, "--property"), q.property)
    start = q.start or loaded.scenario.initial
    if start is None:
        raise InputError(loaded.source, "--state", "give the start state with --state (this scenario has no initial state)")
    return check(loop, loaded.state(start), formula, q.length, q.checker, q.solver_timeout)


def _value(loaded: Loaded, q: Question) -> str:
    """A query's answer in a cell: its exact value (``lo..hi`` on an MDP), or holds/violated."""
    from ..loop.quantitative import evaluate, range_text

    query = parse_query(q.property or "", (None, "--query"))
    loop = loop_of(loaded, Policy(q.policy, loaded.lookahead), observe_intention=mentions_intention(query.formula))
    start = q.start or loaded.initial
    assert start is not None
    result = evaluate(loop, loaded.state(start), query, q.length, q.checker or Checker.EXPLICIT)
    return result.word if result.holds is not None else range_text(result.low, result.high)


def _choices(loaded: Loaded, q: Question, planners: dict) -> list[dict]:
    scenario = loaded.scenario
    assert scenario is not None
    mode = q.policy.mode
    if mode is None:
        raise InputError(None, "--policy", "policy none never acts: give --property to sweep its loop's verdicts")
    engine = make_engine(EngineName.REFERENCE, loaded.system, timeout=q.solver_timeout)
    pipeline = Pipeline(scenario, loaded.system, engine, planners=planners)
    run = scenario.run(q.run, mode)
    labels = list(run.states)
    if q.start is not None and q.start not in labels:
        labels = [q.start]   # a state off the run: decided alone
    states = [loaded.state(label) for label in labels]
    steps = []
    for i, (name, s) in enumerate(zip(labels, states)):
        if q.start is not None and name != q.start:
            continue
        d = pipeline.decide(s, Mode(mode), loaded.lookahead, tuple(states[: i + 1]))
        steps.append({"state": name, "eq": shown_value(d.eq), "chosen": _chosen(loaded, d)})
    return steps


def _chosen(loaded: Loaded, decision) -> dict | None:
    o = decision.chosen
    if o is None:
        return None
    body = {"source": str(o.source), "type": o.kind, "action": o.action, "k": o.k, "degree": shown_value(o.degree),
            "activity": decision_activity(loaded.system, decision, o)}
    if o.human is not None:
        body["human"] = o.human
    return body


# -- every cell ----------------------------------------------------------------------------
def sweep(loaded: Loaded, q: Question, axes: list[Axis], workers: int | None = None, scheduler: str | None = None,
          on_done: Callable[[Cell, dict], None] | None = None, executor: str = "auto") -> Sweep:
    """Every cell of the grid, in order, where :mod:`.executors` sizes them to run."""
    assert loaded.scenario is not None
    cells = cells_of(axes)
    states = run_states(loaded, q) if q.property is None else []

    def done(i: int, result) -> None:
        if on_done is not None:
            on_done(cells[i], _result(result))

    ran, way, usage = executors.run(sweep_cell, [(q, c.values) for c in cells], workers, scheduler, executor, done)
    return Sweep(q, loaded.scenario.name, loaded.scenario.file, axes, cells, [_result(r) for r in ran.results],
                 ran.workers, ran.scheduler, states, way, usage)


def _result(result) -> dict:
    if isinstance(result, Crashed):
        return {"outcome": None, "error": result.problem, "exit_code": int(result.exit_code)}
    return result
