"""Early integration: one intention-aware system Sigma_I in which EqM weighs
helping the human's intention against preventing bad futures
(``docs/early-integration.md`` gives the definitions with the paper's notation).

Given a state ``s`` where HIRR recognises the intention ``g`` with the plan
``pi = a_1 ... a_n`` (the human's actions), let ``p_0 = s`` and
``p_j = a_j(p_{j-1})``, and ``Delta_j`` the atoms ``a_j`` adds to and deletes
from ``p_{j-1}``.

What is left of the plan, ``pending(x)``
    ``x`` *carries* a change (adds, deletes) when it holds every atom added
    and none deleted.  The plan's progress ``rho(x)`` is the largest ``j`` such
    that ``x`` carries ``C_j``, the change from ``p_0`` to ``p_j`` (so a later
    step may undo an earlier one's effect: picking up a key, then unlocking
    with it); ``pending(x)`` is the steps ``j > rho(x)`` whose own change
    ``Delta_j`` ``x`` does not carry (so independent steps may be done in any
    order, whoever does them).  The plan is done in ``x`` when nothing is
    pending.
Free-run ``F_I(x)``
    The free-run choices at ``x`` in which the human takes a pending step of
    the plan (a branch of a rule marked ``human = ...`` stands for that
    action); when no choice has the human take one, or the plan is done,
    every choice (the future is never empty where ``F`` is not).
Actions ``U_I = U + {h}``
    ``h = hirr(g)`` is HIRR's help: in ``x`` it does the plan's next step,
    the first pending one, ``a_{min pending(x)}`` (the robot takes it over, or
    tells the human, as Algorithm 3's proposal; the result is the action's
    effect).  It is not applicable once the plan is done or where that
    action is not.
Des_I
    Algorithm 3's change applied to the predicted states: ``P`` is every
    state ``F_I^j(s)``, ``j <= K``, with some of the plan still to do, and
    ``R = {h(x) : x in P} - {s}``, the states HIRR's help leads to from them.
    ``Des_I(x) = increase(Des(x))`` for ``x`` in ``R``, else
    ``decrease(Des(x))`` for ``x`` in ``P``, else ``Des(x)``.
No intention
    ``Sigma_I = Sigma``: no pruning, no ``h``, Des unchanged -- plain EqM.
Several humans
    One plan and one help per recognised intention; a free-run choice is
    kept when every human who may take a step of their plan takes one (when
    no choice does, every choice); ``P`` and ``R`` are over all the plans.

``Opp_0(h, s, 0)`` in ``Sigma_I`` is Algorithm 3's HIRR opportunity
(``s`` is in ``P``, ``h(s)`` in ``R``), so the early pool holds what the
integrated pool holds and more: the types 1 to 6 of ``h`` and of every scheme
over the intention-aware future.  ``Sigma_I`` is a system like any other, so
every engine evaluates it.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING

from ..errors import ModelError
from ..model.atoms import ground_text, split_atom
from ..model.des_change import DesChange
from ..model.system import ActionName, Atoms, ExplicitSystem
from ..scenario.pddl import PddlModel
from ..scenario.system import ScenarioSystem, named_slice_of

if TYPE_CHECKING:
    from ..hirr.recognition import Recognition


def help_action(intention: "Intention") -> ActionName:
    """The name of HIRR's help in ``Sigma_I``: ``hirr(hiking)``, with several
    humans ``hirr(ann,hiking)``."""
    if intention.party is None:
        return f"hirr({intention.goal})"
    return f"hirr({intention.party},{intention.goal})"


def normal(action: str) -> str:
    """An action as the free-run's marks write it: ``gather(compass)``."""
    name, args = split_atom(action)
    return ground_text(name, args)


@dataclass(frozen=True)
class Intention:
    """The recognised intention at the root: its goal and plan, and each plan step's change."""

    goal: str
    plan: tuple[str, ...]
    deltas: tuple[tuple[frozenset[str], frozenset[str]], ...]
    party: str | None = None
    cumulative: tuple[tuple[frozenset[str], frozenset[str]], ...] = ()
    """``C_1 .. C_n``: the change from the decision state to after each step."""
    """Whose (several humans: a name, or ``ann+ben``); ``None`` for the one human."""

    @classmethod
    def of(cls, pddl: PddlModel, state: Atoms, recognition: Recognition, party: str | None = None) -> "Intention | None":
        if recognition.intention is None or not recognition.plan:
            return None
        deltas, cumulative, here = [], [], state
        for step in recognition.plan:
            name, args = split_atom(step)
            try:
                ground = pddl.instance(name, args)
            except ValueError as error:
                raise ModelError("hirr", f"the planner's action {step}: {error}") from None
            if not ground.applicable(here):
                raise ModelError("hirr", f"the planner's action {step} is not applicable where its plan has it")
            after = ground.apply(here)
            deltas.append((after - here, here - after))
            cumulative.append((after - state, state - after))
            here = after
        return cls(recognition.intention, tuple(normal(a) for a in recognition.plan), tuple(deltas), party,
                   tuple(cumulative))

    def pending(self, atoms: Atoms) -> tuple[int, ...]:
        """``pending(x)``: the plan's steps (from 0) after its progress whose own change ``atoms`` does not carry."""
        progress = max((j + 1 for j, change in enumerate(self.cumulative) if _carries(atoms, change)), default=0)
        return tuple(j for j in range(progress, len(self.deltas)) if not _carries(atoms, self.deltas[j]))


def _carries(atoms: Atoms, change: tuple[frozenset[str], frozenset[str]]) -> bool:
    adds, deletes = change
    return adds <= atoms and not deletes & atoms


def early_lookahead(scenario, intentions: tuple[Intention, ...], lookahead: int) -> int:
    """K in the early mode: the remaining plan's length (the longest, with
    several humans), at most ``[eqm] max_lookahead``, under ``[eqm] lookahead
    = "plan"`` with an intention; ``lookahead`` otherwise."""
    if not scenario.plan_lookahead or not intentions:
        return lookahead
    return min(max(len(i.plan) for i in intentions), scenario.max_lookahead)


def lookahead_words(scenario, mode: str | None, lookahead: int) -> str:
    """``K = 2``, or how the early mode's K follows the plan: for titles and verdicts."""
    if mode == "early" and scenario is not None and scenario.plan_lookahead:
        return f"K = the remaining plan's length, at most {scenario.max_lookahead} ({lookahead} without an intention)"
    return f"K = {lookahead}"


class IntentionModel:
    """``Sigma_I`` at a root state (see the module text): a
    :class:`~proactive_logic.model.system.DynamicSystem` over the same states
    as the scenario's system.  With several humans each recognised intention
    has its plan and its help ``h``; a free-run choice is kept when every human
    who may take a step of their plan takes one (``docs/several-humans.md``)."""

    def __init__(self, base: ScenarioSystem, root: Atoms, intentions: tuple[Intention, ...], lookahead: int,
                 change: DesChange) -> None:
        self.base, self.root, self.intentions, self.change = base, root, tuple(intentions), change
        self.lookahead = lookahead
        self._pddl = base.scenario.pddl
        self._helps = {help_action(i): n for n, i in enumerate(self.intentions)}
        for name in self._helps:
            if name in base.actions:
                raise ModelError("schemes", f"a scheme is named {name}, the name of HIRR's help in the early mode")
        self._actions = base.actions + tuple(self._helps)
        self._succ: dict[Atoms, frozenset[Atoms]] = {}
        self._pending: dict[Atoms, tuple[frozenset[str], ...]] = {}
        self._next: dict[Atoms, tuple[str | None, ...]] = {}
        self.predicted: frozenset[Atoms] = frozenset()
        """The states ``F_I^j(s)``, ``j <= K``, where some plan is still to do."""
        self.helped: frozenset[Atoms] = frozenset()
        """``R``: the states HIRR's help leads to from the predicted states."""
        if self.intentions:
            predicted, layer = set(), {root}
            for _ in range(lookahead + 1):
                predicted |= {x for x in layer if any(self.pending(x))}
                layer = {y for x in layer for y in self.successors(x)}
            self.predicted = frozenset(predicted)
            self.helped = frozenset(y for x in predicted for n in range(len(self.intentions))
                                    for y in (self._helped(n, x) or ())) - {root}

    @property
    def intention(self) -> Intention | None:
        """The one intention (a single human), if any."""
        return self.intentions[0] if len(self.intentions) == 1 else None

    # the plans at a state ----------------------------------------------------------------
    def _plans_at(self, state: Atoms) -> None:
        pending, nexts = [], []
        for intention in self.intentions:
            steps = intention.pending(state)
            pending.append(frozenset(intention.plan[j] for j in steps))
            nexts.append(intention.plan[steps[0]] if steps else None)
        self._pending[state], self._next[state] = tuple(pending), tuple(nexts)

    def pending(self, state: Atoms) -> tuple[frozenset[str], ...]:
        """Each intention's actions still to do in ``state``."""
        if state not in self._pending:
            self._plans_at(state)
        return self._pending[state]

    def next_step(self, state: Atoms, n: int = 0) -> str | None:
        """Intention ``n``'s ``a_{min pending(x)}``, or ``None`` when its plan is done (or there is none)."""
        if not self.intentions:
            return None
        if state not in self._next:
            self._plans_at(state)
        return self._next[state][n]

    def _helped(self, n: int, state: Atoms) -> frozenset[Atoms] | None:
        step = self.next_step(state, n)
        if step is None:
            return None
        name, args = split_atom(step)
        ground = self._pddl.instance(name, args)
        if not ground.applicable(state):
            return None
        return frozenset((ground.apply(state),))

    # DynamicSystem ---------------------------------------------------------------------
    @property
    def actions(self) -> tuple[ActionName, ...]:
        return self._actions

    def successors(self, state: Atoms) -> frozenset[Atoms]:
        found = self._succ.get(state)
        if found is None:
            found = self._succ[state] = self._predicted_step(state)
        return found

    def free_run_distributions(self, state: Atoms) -> tuple[tuple[tuple[Atoms, Fraction], ...], ...]:
        """EqM's predicted world is not a probabilistic one: each successor a choice of its own."""
        return tuple(((t, Fraction(1)),) for t in sorted(self.successors(state), key=sorted))

    def _predicted_step(self, state: Atoms) -> frozenset[Atoms]:
        choices = self.base.labelled_successors(state)
        offered = [p for p in self.pending(state) if p and any(steps & p for _, steps in choices)]
        if offered:
            following = frozenset(successor for successor, steps in choices if all(steps & p for p in offered))
            if following:
                return following
        return frozenset(successor for successor, _ in choices)

    def results(self, action: ActionName, state: Atoms) -> frozenset[Atoms] | None:
        n = self._helps.get(action)
        if n is not None:
            return self._helped(n, state)
        return self.base.results(action, state)

    def des(self, state: Atoms) -> Fraction:
        des = self.base.des(state)
        if state in self.helped:
            return self.change.increase(des)
        if state in self.predicted:
            return self.change.decrease(des)
        return des

    def des_denominator(self) -> int:
        """Every Des_I value is a Des value changed by ``e``: a fraction over ``D`` times e's denominator."""
        return self.base.des_denominator() * self.change.effect.denominator

    def atoms(self, state: Atoms) -> Atoms:
        return state

    def label(self, state: Atoms) -> str:
        return self.base.label(state)

    def name_of(self, state: Atoms) -> str | None:
        return self.base.name_of(state)

    def state_named(self, name: str) -> Atoms:
        return self.base.state_named(name)

    # DynamicSystem: the scenario's, and the help actions by their names
    def describe(self, action: ActionName) -> str:
        return self.base.describe(action) if action in self.base.actions else action

    def atom_problem(self, atom: str) -> str | None:
        return self.base.atom_problem(atom)

    def did_names(self) -> frozenset[str]:
        return self.base.did_names() | frozenset(self._helps)

    def human_goals(self) -> dict[str, tuple[str, ...]]:
        return self.base.human_goals()

    def same_action(self, name: str) -> frozenset[str]:
        return self.base.same_action(name)

    @property
    def des_combine(self) -> str:
        return self.base.des_combine

    @property
    def fuses_des(self) -> bool:
        return self.base.fuses_des

    def state_names(self) -> tuple[str, ...]:
        return self.base.state_names()

    @property
    def initial_name(self) -> str | None:
        return self.base.initial_name

    @property
    def clock_atom(self) -> str | None:
        return self.base.clock_atom

    def time_of(self, state: Atoms) -> int | None:
        return self.base.time_of(state)

    @property
    def several_humans(self) -> bool:
        return self.base.several_humans

    def des_rules(self, state: Atoms) -> tuple[str, ...]:
        return self.base.des_rules(state)

    def named_slice(self, roots: list[str] | None, lookahead: int) -> ExplicitSystem:
        return named_slice_of(self, self.base.scenario, roots, lookahead)

