"""What a picture shows: the free-run from a start state, laid out by time step,
with an observed run or a closed-loop trace drawn over it (the paper's Figure 3).

Nodes are states, labelled with their name, the atoms that distinguish them
(those not common to every node, the clock left out) and Des; free-run
transitions are edges; an overlay adds its states and its steps, each labelled
with what the robot did (a warning or message the human did not heed is
marked so: the step then goes on as the free-run would).  The free-run is
followed from the start and from every state of the overlay, so a state the
robot's action leads to shows what follows it; a state with no edge out is a
dead end of the free-run (nothing follows it, e.g. the clock's end).  Layers
are the clock's time steps, or the breadth-first depth from the start without
a clock.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from ..errors import InputError
from ..io.explicit_json import refuse_duplicate_keys
from ..io.files import read_text
from ..model.atoms import family
from ..model.naming import name_unnamed
from ..model.system import DynamicSystem, ExplicitSystem, StateKey

MAX_STATES = 400
COLOURS = ((0xD7, 0x30, 0x27), (0xFE, 0xE0, 0x8B), (0x1A, 0x98, 0x50))  # Des 0, 1/2, 1: red, yellow, green


def des_colour(des: Fraction) -> str:
    """The fixed scale of every picture: red (Des 0) through yellow (1/2) to green (1)."""
    x = min(max(float(des), 0.0), 1.0) * 2  # colour only; no decision is taken on it
    low, high = (COLOURS[0], COLOURS[1]) if x <= 1 else (COLOURS[1], COLOURS[2])
    t = x if x <= 1 else x - 1
    return "#" + "".join(f"{round(a + (b - a) * t):02x}" for a, b in zip(low, high))


@dataclass(frozen=True)
class Node:
    key: StateKey
    name: str
    layer: int
    atoms: tuple[str, ...]   # the atoms that distinguish this state
    des: Fraction
    overlaid: bool           # on the run or trace drawn over the free-run


@dataclass(frozen=True)
class Edge:
    source: StateKey
    target: StateKey
    kind: str                # "free" (free-run), "overlay" (a step of the run or trace), "robot" (the robot's action)
    label: str = ""
    heeded: bool | None = None  # False on a step whose robot action (a warning, a message) the human did not heed


@dataclass(frozen=True)
class Scene:
    title: str
    layer_title: str         # "t" (the clock) or "step"
    layers: tuple[tuple[Node, ...], ...]
    edges: tuple[Edge, ...]
    overlay: str | None      # what is drawn over the free-run, in words

    @property
    def nodes(self) -> list[Node]:
        return [n for layer in self.layers for n in layer]

    @property
    def dead_ends(self) -> list[Node]:
        """The states with no edge out: the free-run ends there (every drawn state's
        successors are drawn)."""
        sources = {e.source for e in self.edges}
        return [n for n in self.nodes if n.key not in sources]


@dataclass(frozen=True)
class OverlayStep:
    """One step drawn over the free-run: from ``state`` (via ``outcome`` when the
    robot changed the state) to ``next`` (``None`` at the end), labelled ``label``;
    ``heeded`` is False when the robot's action, done now, had no effect (the human
    did not heed a warning or a message), True when it had, None when there is
    nothing to heed."""

    state: StateKey
    outcome: StateKey
    next: StateKey | None
    label: str
    heeded: bool | None = None
    shown_as: str | None = None  # the name the state had where the step was shown (check's table: u1, u2, ...)


def build_scene(system: DynamicSystem, start: StateKey, title: str, overlay: list[OverlayStep] = (),
                overlay_title: str | None = None, names: dict | None = None) -> Scene:
    names = dict(names or {})
    for step in overlay:
        if step.shown_as is not None:
            names.setdefault(step.state, step.shown_as)
    clock = system.clock_atom
    depth: dict = {start: 0}
    edges: list[Edge] = []
    expanded: set = set()

    def explore(frontier: list) -> None:
        """The free-run from ``frontier``, breadth first: its edges, and a depth for each new state."""
        while frontier:
            nxt = []
            for s in frontier:
                if s in expanded:
                    continue
                expanded.add(s)
                for t in sorted(system.successors(s), key=lambda x: sorted(system.atoms(x))):
                    edges.append(Edge(s, t, "free"))
                    if t not in depth:
                        depth[t] = depth[s] + 1
                        if len(depth) > MAX_STATES:
                            raise InputError(None, "graph", f"the free-run from {system.label(start)} reaches more "
                                                            f"than {MAX_STATES} states; too many to draw")
                    if t not in expanded:
                        nxt.append(t)
            frontier = nxt

    explore([start])
    overlaid = set()
    for i, step in enumerate(overlay):
        overlaid.update(x for x in (step.state, step.outcome, step.next) if x is not None)
        base = depth.get(step.state, i)
        depth.setdefault(step.state, base)
        depth.setdefault(step.outcome, base)
        if step.outcome != step.state:
            edges.append(Edge(step.state, step.outcome, "robot", step.label))
        if step.next is not None:
            depth.setdefault(step.next, base + 1)
            edges.append(Edge(step.outcome, step.next, "overlay", "" if step.outcome != step.state else step.label,
                              step.heeded if step.outcome == step.state else None))
    explore([x for step in overlay for x in (step.state, step.outcome, step.next) if x is not None])

    def layer_of(s) -> int:
        time = system.time_of(s)
        return time if time is not None else depth[s]

    states = list(depth)
    hidden = (lambda a: family(a) == clock) if clock is not None else (lambda a: False)
    common = frozenset.intersection(*(frozenset(system.atoms(s)) for s in states))
    for s in states:
        if s not in names:
            own = getattr(system, "name_of", lambda _: None)(s)
            if own is None and not hasattr(system, "name_of"):
                own = system.label(s)
            if own is not None:
                names[s] = own
    names = name_unnamed(states, system.atoms, names)  # the rest: u1, u2, ... as tables and exports call them
    by_layer: dict[int, list] = {}
    for s in states:
        by_layer.setdefault(layer_of(s), []).append(s)
    order: dict = {}
    layers = []
    preds: dict = {}
    for e in edges:
        preds.setdefault(e.target, []).append(e.source)

    def weight(s) -> float:
        placed = [order[p] for p in preds.get(s, []) if p in order]
        return sum(placed) / len(placed) if placed else -1

    for layer in sorted(by_layer):
        # by the mean place of the predecessors in the layers before; a state reached only within its
        # layer (by the robot's action) goes right after the state it is reached from
        here = set(by_layer[layer])
        within = {s: [p for p in preds.get(s, []) if p in here and p != s]
                  for s in by_layer[layer] if not any(p in order for p in preds.get(s, []))}
        members = sorted((s for s in by_layer[layer] if not within.get(s)), key=lambda s: (weight(s), names[s]))
        waiting = sorted((s for s in by_layer[layer] if within.get(s)), key=lambda s: names[s])
        while waiting:
            ready = [s for s in waiting if any(p in members for p in within[s])]
            for s in ready or waiting[:1]:
                after = [members.index(p) for p in within[s] if p in members]
                members.insert(min(after) + 1 if after else len(members), s)
                waiting.remove(s)
        for i, s in enumerate(members):
            order[s] = i
        layers.append(tuple(
            Node(s, names[s], layer, tuple(sorted(a for a in system.atoms(s) if a not in common and not hidden(a))),
                 system.des(s), s in overlaid)
            for s in members))
    unique = list(dict.fromkeys(edges))
    overlay_pairs = {(e.source, e.target) for e in unique if e.kind != "free"}
    shown = [e for e in unique if e.kind != "free" or (e.source, e.target) not in overlay_pairs]
    return Scene(title, "t" if clock is not None else "step", tuple(layers), tuple(shown), overlay_title)


# -- overlays -----------------------------------------------------------------------------
def run_overlay(loaded, pipeline, run, lookahead: int) -> list[OverlayStep]:
    """An observed run, each step labelled with what the run's mode chooses there; at the
    run's last state the robot's action, if it acts now, is drawn to its result."""
    from ..pipeline.activity import decision_activity

    system = loaded.system
    states = [loaded.state(n) for n in run.states]
    steps = []
    for i, s in enumerate(states):
        label, outcome, heeded = "", s, None
        last = i + 1 == len(states)
        if run.mode is not None:
            decision = pipeline.decide(s, run.mode, lookahead)
            chosen = decision.chosen
            if chosen is not None:
                label = decision_activity(system, decision, chosen)
                if chosen.acts_in == 0:
                    proposal = decision.proposal_for(chosen)
                    results = {proposal.result} if proposal is not None else system.results(chosen.action, s) or ()
                    if last:
                        outcome = min(results, key=lambda x: sorted(system.atoms(x)), default=s)
                    elif results - {s}:
                        # the run goes on from the action's result (heeded) or, for a warning or a message
                        # the human may ignore, unchanged from s (not heeded)
                        nxt = states[i + 1]
                        if any(nxt in system.successors(r) for r in results):
                            heeded = True
                        elif _ignorable(loaded, decision, chosen) and nxt in system.successors(s):
                            heeded = False
                            label += " (not heeded)"
        steps.append(OverlayStep(s, outcome, None if last else states[i + 1], label, heeded))
    return steps


def _ignorable(loaded, decision, chosen) -> bool:
    """Whether the chosen action is one the human may ignore (``[loop] ignorable``), as the closed loop has it."""
    from ..model.atoms import names_action

    listed = loaded.scenario.ignorable if loaded.scenario is not None else ()
    proposal = decision.proposal_for(chosen)
    if proposal is not None:
        return bool(proposal.communication) and "tell" in listed
    return any(names_action(name, chosen.action) for name in listed)


def trace_overlay(path: Path | str, system: DynamicSystem) -> tuple[list[OverlayStep], str]:
    """A trace file written by ``proactive check --trace-out`` (format ``proactive-logic/trace@2``,
    or @1): a lasso's last step is drawn back to the step its cycle starts at."""
    from ..loop.trace import TRACE_FORMAT, TRACE_FORMATS

    file = str(path)
    try:
        data = json.loads(read_text(path), object_pairs_hook=refuse_duplicate_keys)
    except json.JSONDecodeError as error:
        raise InputError(file, f"line {error.lineno} column {error.colno}", f"not valid JSON: {error.msg}") from None
    except RecursionError:
        raise InputError(file, None, "nested too deeply") from None
    except InputError:                  # the file's own problem (missing, unreadable), already named
        raise
    except ValueError as error:         # a duplicate key, as the explicit-system reader refuses them
        raise InputError(file, None, str(error)) from None
    if not isinstance(data, dict) or data.get("format") not in TRACE_FORMATS:
        raise InputError(file, "format", f"expected a trace file of format {TRACE_FORMAT!r} (or "
                                         f"{TRACE_FORMATS[0]!r})")
    steps = data.get("steps")
    if not isinstance(steps, list) or not steps:
        raise InputError(file, "steps", "expected a non-empty list of steps")
    loop_start = data.get("loop_start")
    if loop_start is not None and (not isinstance(loop_start, int) or isinstance(loop_start, bool)
                                   or not 0 <= loop_start < len(steps)):
        raise InputError(file, "loop_start", f"expected null or a step of the trace (0 to {len(steps) - 1}), "
                                             f"got {loop_start!r}")
    explicit = isinstance(system, ExplicitSystem)

    def state_of(step: dict, key: str, place: str):
        if explicit:  # an explicit system's states are its names
            name = step.get("state" if key == "atoms" else "outcome")
            if name not in system.states:
                raise InputError(file, place, f"unknown state {name!r}")
            return name
        atoms = step.get(key)
        if not isinstance(atoms, list) or not all(isinstance(a, str) for a in atoms):
            raise InputError(file, f"{place}.{key}", "expected a list of atoms (strings)")
        return _match_state(system, frozenset(atoms), file, f"{place}.{key}")

    states, outcomes, labels, heeded = [], [], [], []
    for i, step in enumerate(steps):
        place = f"steps[{i}]"
        if not isinstance(step, dict):
            raise InputError(file, place, "expected an object")
        states.append(state_of(step, "atoms", place))
        outcomes.append(state_of(step, "outcome_atoms", place))
        enacted = step.get("enacted")
        label = enacted if isinstance(enacted, str) else ""
        heeded.append(step.get("heeded") if label and isinstance(step.get("heeded"), bool) else None)
        if heeded[-1] is False:
            label += " (not heeded)"
        labels.append(label)
    _check_links(system, steps, states, outcomes, file, loop_start)
    _check_choices(system, data, steps, states, file)
    shown = [step.get("shown_as") if isinstance(step.get("shown_as"), str) and step.get("name") is None else None
             for step in steps]  # the unnamed states as check's table called them
    following = states[1:] + [None if loop_start is None else states[loop_start]]
    overlay = [OverlayStep(s, r, following[i], labels[i], heeded[i], shown[i])
               for i, (s, r) in enumerate(zip(states, outcomes))]
    cycle = "" if loop_start is None else f" (a lasso: back to step {loop_start}, forever)"
    title = (f"counterexample trace, policy {data.get('policy', '?')}, K = {data.get('lookahead', '?')}: "
             f"{data.get('formula', '')}{cycle}")
    return overlay, title


def _check_links(system, steps: list, states: list, outcomes: list, file: str, loop_start: int | None = None) -> None:
    """Every step of the trace is one the loop can take: the robot's outcome is the state
    itself or a result of the action it enacted, the next state a free-run successor."""
    from ..errors import ModelError

    clock = system.clock_atom
    try:
        for i, (s, r) in enumerate(zip(states, outcomes)):
            if clock is not None:
                times = [a for a in system.atoms(s) if family(a) == clock]
                if len(times) != 1:
                    raise InputError(file, f"steps[{i}].atoms", f"a state has exactly one {clock}(t) atom, "
                                                               f"found {len(times)}")
            if r != s and r not in _results(system, steps[i].get("enacted"), s):
                raise InputError(file, f"steps[{i}].outcome_atoms",
                                 f"not a result of the robot's action {steps[i].get('enacted')!r} at this step's state")
            if i + 1 < len(states) and states[i + 1] not in system.successors(r):
                raise InputError(file, f"steps[{i + 1}]", f"not a free-run successor of the state step {i} left")
            if i + 1 == len(states) and loop_start is not None and states[loop_start] not in system.successors(r):
                raise InputError(file, "loop_start", f"step {loop_start}'s state is not a free-run successor of the "
                                                     f"state the last step left")
    except ModelError as error:
        raise InputError(file, f"steps[{i}].atoms", error.problem) from None


def _check_choices(system, data: dict, steps: list, states: list, file: str) -> None:
    """Every step's ``enacted`` is what the trace's policy enacts at its state
    (the closed loop decides again, with the trace's policy and K): an edited
    action is refused as an edited state is."""
    from ..loop.closed_loop import ClosedLoop, Policy
    from ..pipeline.decision import Pipeline
    from ..errors import ModelError

    name, lookahead = data.get("policy"), data.get("lookahead")
    if not isinstance(lookahead, int) or isinstance(lookahead, bool):
        raise InputError(file, "lookahead", f"expected a whole number, got {lookahead!r}")
    try:
        policy = Policy(name, lookahead)
        scenario = getattr(system, "scenario", None)
        pipeline = Pipeline(scenario, system) if scenario is not None and policy.uses_hirr else None
        loop = ClosedLoop(system, policy, pipeline=pipeline, ignorable=scenario.ignorable if scenario else ())
        for i, s in enumerate(states):
            enacted = steps[i].get("enacted")
            expected = loop.turn(s).enacted
            if enacted != expected:
                raise InputError(file, f"steps[{i}].enacted", f"policy {policy.name} with K = {lookahead} enacts "
                                                             f"{expected or 'nothing'} here, not {enacted!r}")
    except ModelError as error:
        raise InputError.from_model(file, error) from None


def _results(system, action, state) -> frozenset:
    """What ``action`` (an EqM scheme, a HIRR takeover or ``tell(...)``) can lead to from ``state``."""
    if not isinstance(action, str):
        return frozenset()
    found = frozenset(system.results(action, state) or ()) if action in system.actions else frozenset()
    scenario = getattr(system, "scenario", None)
    if scenario is None:
        return found
    from ..model.atoms import split_atom

    inner = action[5:-1] if action.startswith("tell(") and action.endswith(")") else action
    try:
        name, args = split_atom(inner)
    except ValueError:
        return found
    if name not in scenario.pddl.actions:
        return found
    return found | {g.apply(state) for g in scenario.pddl.ground(name) if g.args == args and g.applicable(state)}


def _match_state(system, atoms: frozenset, file: str, place: str):
    """A scenario state is its set of atoms; every atom must be one of the scenario's."""
    for a in sorted(atoms):
        problem = system.atom_problem(a)
        if problem:
            raise InputError(file, place, f"unknown atom {a!r}: {problem}")
    return atoms
