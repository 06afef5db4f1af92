"""A scenario as a :class:`~proactive_logic.model.DynamicSystem`.

States are frozen sets of ground atoms, computed on demand from the rules, so
that a state the robot changed evolves like any other:

Free-run step from ``s``
    Every rule whose ``at`` admits the time of ``s`` fires once per way its
    condition holds in ``s``.  A successor picks one branch of every firing
    rule and applies all picked effects together (deletes first, then adds);
    with a clock, the clock atom advances by one.  A state at the clock's end
    has no successor, unless the clock wraps (then it goes back to its start,
    and the rules at the end fire too); without a clock, a state where no rule
    fires has none.
Action scheme ``a(args)`` in ``s``
    Applicable when the PDDL precondition holds; its results are the states
    its outcomes (default: the PDDL effect) produce from ``s``, at the same
    time step.
Des(s)
    The table value of a named state, else the rules combined as the
    scenario says (``first``, ``min`` or ``product``), else the default.
    With several humans and ``fuse``: each human's Des is the shared rules
    and theirs, combined so; Des is their ``min``, ``mean`` or ``weighted`` sum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from ..errors import ModelError
from ..model.slice import explicit_slice
from ..model.system import ActionName, Atoms, ExplicitSystem
from .pddl import GroundAction
from ..model.atoms import Condition, names_action
from .free_run import branches_of, clock_moved, distributions_at, free_run_choices, ticking
from .spec import Scenario, fill


@dataclass(frozen=True)
class GroundScheme:
    name: ActionName
    scheme: str
    pddl: GroundAction
    outcomes: tuple[tuple[frozenset[str], frozenset[str]], ...] | None

    def results(self, atoms: Atoms) -> frozenset[Atoms] | None:
        changes = self.changes(atoms)
        return None if changes is None else frozenset((atoms - delete) | add for add, delete in changes)

    def changes(self, atoms: Atoms) -> tuple[tuple[frozenset[str], frozenset[str]], ...] | None:
        """(adds, deletes) of each outcome at ``atoms`` (``None``: not applicable); a function
        of the atoms the PDDL action :attr:`~.pddl.GroundAction.mentions`."""
        if not self.pddl.applicable(atoms):
            return None
        return (self.pddl.change(atoms),) if self.outcomes is None else self.outcomes


class Projection:
    """The part of a state that a set of conditions reads: the ground atoms
    they name and every atom of the predicates they match with variables.
    Whatever depends on those conditions alone is a function of the
    projection, so it is computed once per distinct projection."""

    def __init__(self, conditions: list[Condition], atoms: frozenset[str] = frozenset(),
                 predicates: frozenset[str] = frozenset()) -> None:
        ground, predicates = set(atoms), set(predicates)
        for condition in conditions:
            for lit in condition.literals:
                if lit.pattern.variables:
                    predicates.add(lit.pattern.predicate)
                else:
                    ground.add(str(lit.pattern))
        self.atoms, self.predicates = frozenset(ground), frozenset(predicates)

    def keeps(self, atom: str) -> bool:
        return atom in self.atoms or atom.partition("(")[0] in self.predicates

    def __call__(self, state: Atoms) -> frozenset[str]:
        if not self.predicates:
            return state & self.atoms
        atoms, predicates = self.atoms, self.predicates
        return frozenset(a for a in state if a in atoms or a.partition("(")[0] in predicates)


class ScenarioSystem:
    """The lazily evaluated system of a :class:`Scenario` (see the module text).

    Des and the free-run's choices are computed once per distinct
    *projection* of a state (:class:`Projection`) rather than once per state:
    Des on the part its rules read (not when named states have table
    values), the choices on the part the rules' conditions read and the time
    (the chosen effects are then applied to the state itself).
    :attr:`eqm_view` is the projection an engine may evaluate EqM on.
    """

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        self._succ: dict[Atoms, frozenset[Atoms]] = {}
        self._des: dict[Atoms, Fraction] = {}
        self._names = {atoms: name for name, atoms in scenario.states.items()}
        schemes: dict[ActionName, GroundScheme] = {}
        for spec in scenario.schemes:
            for ground in scenario.pddl.ground(spec.action):
                name = spec.name if not ground.args else f"{spec.name}({','.join(ground.args)})"
                outcomes = None
                if spec.outcomes is not None:
                    params = scenario.pddl.actions[spec.action].parameters
                    binding = {"?" + p.name: v for p, v in zip(params, ground.args)}
                    outcomes = tuple(effect.ground(binding) for effect in spec.outcomes)
                schemes[name] = GroundScheme(name, spec.name, ground, outcomes)
        self._schemes = dict(sorted(schemes.items()))
        self._same: dict[str, frozenset[str]] = {}   # same_action's answers, once per name
        self._actions = tuple(self._schemes)
        # a rule without variables has the same ground branches wherever it fires
        self._ground_branches = {i: branches_of(rule, {}) for i, rule in enumerate(scenario.free_run)
                                 if not rule.condition.variables}
        d = scenario.desirability
        self._des_view = None if d.table else Projection([r.condition for r in d.rules])
        self._des_by_view: dict[frozenset[str], Fraction] = {}
        self._rule_view = Projection([r.condition for r in scenario.free_run])
        self._changes: dict[tuple, tuple] = {}
        self._distributions: dict[Atoms, tuple] = {}
        self._change_dists: dict[tuple, tuple | None] = {}
        read = [g.pddl.mentions for g in self._schemes.values()]
        self._eqm_view = None
        if self._des_view is not None and all(m is not None for m in read):
            clock = frozenset((scenario.clock.atom,)) if scenario.clock is not None else frozenset()
            self._eqm_view = Projection([r.condition for r in d.rules] + [r.condition for r in scenario.free_run],
                                        frozenset().union(*read), clock)

    # DynamicSystem ------------------------------------------------------------
    @property
    def actions(self) -> tuple[ActionName, ...]:
        return self._actions

    def scheme_of(self, action: ActionName) -> GroundScheme:
        return self._schemes[action]

    def successors(self, state: Atoms) -> frozenset[Atoms]:
        found = self._succ.get(state)
        if found is None:
            found = self._succ[state] = self._free_run_step(state)
        return found

    def _free_run_step(self, state: Atoms) -> frozenset[Atoms]:
        return frozenset((state - removed) | added for removed, added, _ in self.free_run_changes(state))

    def labelled_successors(self, state: Atoms) -> tuple[tuple[Atoms, frozenset[str]], ...]:
        """Each free-run choice at ``state``: its successor and the human actions
        its branches stand for (the rules' ``human`` marks, ground), in a fixed
        order.  Two choices may lead to the same successor."""
        return tuple(((state - removed) | added, steps) for removed, added, steps in self.free_run_changes(state))

    def free_run_changes(self, state: Atoms) -> tuple[tuple[frozenset[str], frozenset[str], frozenset[str]], ...]:
        """Each free-run choice at ``state`` as (removed, added, human actions): its successor
        is ``(state - removed) | added`` (the clock's tick included); none at a dead end.  A
        function of the time and of :attr:`rule_view`, computed once per such pair."""
        times = ticking(self.scenario, state)
        if times is None:
            return ()
        time, _ = times
        key = (time, self._rule_view(state))
        found = self._changes.get(key)
        if found is None:
            choices = self._free_run_choices(state, time)
            (base, tick), found = clock_moved(self.scenario, state, times), ()
            if choices is not None:
                moved = state - base
                found = tuple((deletes | moved, adds | tick, steps) for adds, deletes, steps in choices)
            self._changes[key] = found
        return found

    @property
    def rule_view(self) -> Projection:
        """What the free-run's rules read (with the time, what their choices depend on)."""
        return self._rule_view

    def _free_run_choices(self, state: Atoms, time: int | None) -> list[tuple[frozenset[str], frozenset[str], frozenset[str]]] | None:
        """Each way to pick one branch of every firing rule, as (adds, deletes,
        human actions); ``None`` when nothing fires and there is no clock (a dead
        end).  A function of the time and of what the rules' conditions read."""
        return free_run_choices(self.scenario, self._ground_branches, state, time)

    def free_run_distributions(self, state: Atoms) -> tuple[tuple[tuple[Atoms, Fraction], ...], ...]:
        """The free-run at ``state`` as a Markov decision (:func:`~.free_run.change_distributions`
        applied to the state; a successor that several draws make once, their probabilities summed)."""
        found = self._distributions.get(state)
        if found is None:
            found = self._distributions[state] = distributions_at(
                self.scenario, self._ground_branches, self._rule_view, self._change_dists, state)
        return found

    def results(self, action: ActionName, state: Atoms) -> frozenset[Atoms] | None:
        return self._schemes[action].results(state)

    def des(self, state: Atoms) -> Fraction:
        if self._des_view is not None:
            view = self._des_view(state)
            found = self._des_by_view.get(view)
            if found is None:
                found = self._des_by_view[view] = self._desirability(state)
            return found
        found = self._des.get(state)
        if found is None:
            found = self._des[state] = self._desirability(state)
        return found

    @property
    def eqm_view(self) -> Projection | None:
        """The part of a state that EqM at the state depends on: the atoms the
        Des rules, the free-run rules' conditions, the clock and the schemes'
        preconditions and effect conditions read.  Nothing reads the other
        atoms, and rules and schemes only add and delete atoms, so the view of
        a successor (of a result) is the view of the corresponding successor
        (result) of the view: the views form a quotient of the system with the
        same Des, and every ``F^k``, ``Bnf`` and ``Opp_i`` at a state equals its
        value at the state's view.  ``None`` when that is not known (Des by
        table, which names whole states, or a precondition the reader cannot
        list)."""
        return self._eqm_view

    def des_denominator(self) -> int:
        """Every Des value is a rule, table or default value (``first``, ``min``) or
        a product of distinct rule values (``product``); a fused Des is the min,
        the mean or the weighted sum of such values."""
        d = self.scenario.desirability
        dens = [d.default.denominator, *(v.denominator for v in d.table.values())]
        rule_dens = [r.value.denominator for r in d.rules]
        if d.combine == "product":
            base = math.lcm(*dens, math.prod(rule_dens))
        else:
            base = math.lcm(*dens, *rule_dens)
        if d.fuse == "mean":
            return base * len(d.humans)
        if d.fuse == "weighted":
            return base * math.lcm(*(w.denominator for w in d.weights.values()))
        return base

    def _desirability(self, state: Atoms) -> Fraction:
        d = self.scenario.desirability
        name = self._names.get(state)
        if name is not None and name in d.table:
            return d.table[name]
        if d.fuse is None:
            return self._combined(state, None)
        values = [self._combined(state, human) for human in d.humans]
        if d.fuse == "min":
            return min(values)
        if d.fuse == "mean":
            return sum(values, Fraction(0)) / len(values)
        return sum((d.weights[h] * v for h, v in zip(d.humans, values)), Fraction(0))

    def des_rules(self, state: Atoms) -> tuple[str, ...]:
        """The Des rules that give ``state`` its Des (``proactive explain``): the first
        that holds (``first``), one with the lowest value (``min``), every one that
        holds (``product``); ``default`` when none holds, ``table`` for a table value;
        with a fused Des each human's, as ``human: rule``."""
        d = self.scenario.desirability
        name = self._names.get(state)
        if name is not None and name in d.table:
            return ("table",)
        if d.fuse is None:
            return self._deciding(state, None)
        return tuple(f"{h}: {rule}" for h in d.humans for rule in self._deciding(state, h))

    def _deciding(self, state: Atoms, human: str | None) -> tuple[str, ...]:
        d = self.scenario.desirability
        holding = [r for r in d.rules if (r.human is None or r.human == human) and r.condition.holds(state)]
        if not holding:
            return ("default",)
        if d.combine == "first":
            return (holding[0].name,)
        if d.combine == "min":
            return (min(holding, key=lambda r: r.value).name,)
        return tuple(r.name for r in holding)

    def _combined(self, state: Atoms, human: str | None) -> Fraction:
        """The rules that hold (everyone's, and ``human``'s), combined."""
        d = self.scenario.desirability
        matches = (rule.value for rule in d.rules
                   if (rule.human is None or rule.human == human) and rule.condition.holds(state))
        if d.combine == "first":
            return next(matches, d.default)
        values = list(matches)
        if not values:
            return d.default
        if d.combine == "min":
            return min(values)
        product = Fraction(1)
        for v in values:
            product *= v
        return product

    def atoms(self, state: Atoms) -> Atoms:
        return state

    def label(self, state: Atoms) -> str:
        name = self._names.get(state)
        return name if name is not None else "{" + ", ".join(sorted(state)) + "}"

    def name_of(self, state: Atoms) -> str | None:
        return self._names.get(state)

    def state_named(self, name: str) -> Atoms:
        if name not in self.scenario.states:
            raise ModelError("state", f"unknown state {name!r} (named states: {', '.join(self.scenario.states)})")
        return self.scenario.states[name]

    # DynamicSystem -----------------------------------------------------------
    def describe(self, action: ActionName) -> str:
        """The scheme's ``describe`` text with the ground arguments filled in."""
        ground = self.scheme_of(action)
        spec = next(s for s in self.scenario.schemes if s.name == ground.scheme)
        params = [p.name for p in self.scenario.pddl.actions[spec.action].parameters]
        return fill(spec.describe, {p: v.replace("_", " ") for p, v in zip(params, ground.pddl.args)})

    def atom_problem(self, atom: str) -> str | None:
        """The clock atom's time must be in range; any other atom must be one of the PDDL model's."""
        clock = self.scenario.clock
        name, _, rest = atom.partition("(")
        if clock is not None and name == clock.atom:
            arg = rest[:-1] if rest.endswith(")") else "?"
            if not arg.lstrip("-").isdigit() or str(int(arg)) != arg or not clock.start <= int(arg) <= clock.end:
                return f"the clock atom is {clock.atom}(t) with t in {clock.start}..{clock.end}"
            return None
        return self.scenario.pddl.check_atom(atom)

    def did_names(self) -> frozenset[str]:
        pddl = self.scenario.pddl
        names = set(self.actions)
        for name in self.scenario.robot_actions:
            names.update(g.name for g in pddl.ground(name))
        for name in self.scenario.human_actions:
            names.update(f"tell({g.name})" for g in pddl.ground(name))
        return frozenset(names)

    def human_goals(self) -> dict[str, tuple[str, ...]]:
        return {h.name: tuple(dict.fromkeys(g.name for g in h.goals)) for h in self.scenario.humans}

    def same_action(self, name: str) -> frozenset[str]:
        """A scheme's ground name and its PDDL action's, each for the other (``name`` may be a family)."""
        found = self._same.get(name)
        if found is None:
            hits: set[str] = set()
            for g in self._schemes.values():
                if names_action(name, g.name):
                    hits.add(g.pddl.name)
                if names_action(name, g.pddl.name):
                    hits.add(g.name)
            found = self._same[name] = frozenset(hits - {name})
        return found

    @property
    def des_combine(self) -> str:
        return self.scenario.desirability.combine

    @property
    def fuses_des(self) -> bool:
        return self.scenario.desirability.fuse is not None

    def state_names(self) -> tuple[str, ...]:
        return tuple(self.scenario.states)

    @property
    def initial_name(self) -> str | None:
        return self.scenario.initial

    @property
    def clock_atom(self) -> str | None:
        return self.scenario.clock.atom if self.scenario.clock is not None else None

    def time_of(self, state: Atoms) -> int | None:
        return self.scenario.clock.time_of(state) if self.scenario.clock is not None else None

    @property
    def several_humans(self) -> bool:
        return self.scenario.several_humans

    def named_slice(self, roots: list[str] | None, lookahead: int) -> ExplicitSystem:
        """The slice EqM needs at the named states ``roots`` (default: every named
        state) with look-ahead ``lookahead``, its states named as the scenario names them."""
        return named_slice_of(self, self.scenario, roots, lookahead)


def named_slice_of(system, scenario: Scenario, roots: list[str] | None, lookahead: int) -> ExplicitSystem:
    """``system``'s slice at ``scenario``'s named states ``roots`` (default: all of them),
    its states named as the scenario names them."""
    names = {atoms: name for name, atoms in scenario.states.items()}
    chosen = [system.state_named(n) for n in (roots if roots is not None else scenario.states)]
    return explicit_slice(system, chosen, lookahead, names)
