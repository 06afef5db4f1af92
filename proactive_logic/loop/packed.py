"""The closed loop as numbered states, expanded on demand: what the streaming checker walks.

A *stepper* numbers the decision states it meets (the start is 0) and the
outcomes of the robot's turns, and gives for a state number ``i``

- :meth:`expand` -- its steps ``(outcome number, successor number)`` and its
  ends (outcomes with no free-run successor), in a fixed order, as
  :mod:`.reachable` defines them;
- :meth:`letter` -- the propositions of an automaton true at the state;
- :meth:`state` / :meth:`outcome` -- the states themselves, for a trace.

Nothing is computed before it is asked for, and an expansion is kept in flat
integer arrays (a few dozen bytes a step), so a search that stops early has
paid only for what it looked at.  Two steppers, one semantics
(:mod:`.closed_loop`):

:class:`LoopSteps`
    any closed loop: the policy's turns and the free-run as the loop gives
    them, states in :meth:`ClosedLoop.order`'s order.
:class:`PackedSteps`
    a scenario's loop under ``none`` or ``eqm`` when the system has an EqM
    view (:attr:`~proactive_logic.scenario.system.ScenarioSystem.eqm_view`):
    states are bit sets over the atoms met so far (an atom's bit is given in
    sorted order as it first appears), hash-consed to numbers.  EqM's choice
    and Eq are the view's (the loop decides once per distinct view, whatever
    the number of states sharing it), a free-run choice's change and an
    action's outcomes are masks computed once per distinct part of the state
    they read, and a state's letter once per distinct (formula's atoms, view).
    The states are ordered named first, by name, then by their bits: a fixed order.  Every answer equals
    :class:`LoopSteps`' up to the order (tests/test_streaming.py).
"""

from __future__ import annotations

from array import array
from dataclasses import dataclass
from typing import Callable, Protocol

from ..ltlf.automaton import Automaton
from ..ltlf.semantics import Observation
from ..ltlf.syntax import Atom
from ..model.atoms import split_atom
from ..model.system import StateKey
from ..vocabulary import PolicyName
from ..scenario.system import ScenarioSystem
from .closed_loop import ClosedLoop

END = -1


class Stepper(Protocol):
    loop: ClosedLoop

    def expand(self, i: int) -> tuple[list[tuple[int, int]], list[int]]: ...

    def letter(self, i: int) -> int: ...

    def state(self, i: int) -> StateKey: ...

    def outcome(self, o: int) -> StateKey: ...

    automaton: Automaton

    def expanded(self) -> int: ...

    def is_expanded(self, i: int) -> bool: ...

    def discovered(self) -> int: ...


class _Expansions:
    """Each state's steps and ends in one flat array: ``offset[i]`` points at the number of
    pairs, the pairs ``(outcome, successor)`` (successor :data:`END` for an end)."""

    def __init__(self) -> None:
        self.offset = array("q")
        self.flat = array("q")
        self.count = 0

    def grow(self, n: int) -> None:
        while len(self.offset) < n:
            self.offset.append(-1)

    def get(self, i: int) -> tuple[list[tuple[int, int]], list[int]] | None:
        at = self.offset[i]
        if at < 0:
            return None
        n = self.flat[at]
        return split(zip(self.flat[at + 1:at + 1 + 2 * n:2], self.flat[at + 2:at + 2 + 2 * n:2]))

    def put(self, i: int, pairs: list[tuple[int, int]]) -> None:
        self.offset[i] = len(self.flat)
        self.flat.append(len(pairs))
        for o, j in pairs:
            self.flat.append(o)
            self.flat.append(j)
        self.count += 1


def split(pairs) -> tuple[list[tuple[int, int]], list[int]]:
    """Steps ``(outcome, successor)`` and ends (outcomes whose successor is :data:`END`)."""
    steps, ends = [], []
    for o, j in pairs:
        if j == END:
            ends.append(o)
        else:
            steps.append((o, j))
    return steps, ends


class _Numbered:
    """States and outcomes numbered as met, with their expansions and letters."""

    def __init__(self, loop: ClosedLoop, automaton: Automaton) -> None:
        self.loop, self.automaton = loop, automaton
        self._states: list = []
        self._index: dict = {}
        self._outcomes: list = []
        self._outcome_index: dict = {}
        self._expansions = _Expansions()
        self._letters = array("q")
        self.on_expand: Callable[[int], None] | None = None
        """Told the number of states expanded, at powers of two and every 1,024 (a progress bar)."""

    def _number(self, key, keys: list, index: dict) -> int:
        found = index.get(key)
        if found is None:
            found = index[key] = len(keys)
            keys.append(key)
        return found

    def _state_number(self, key) -> int:
        n = self._number(key, self._states, self._index)
        if n == len(self._letters):
            self._letters.append(-1)
            self._expansions.grow(n + 1)
        return n

    def expand(self, i: int) -> tuple[list[tuple[int, int]], list[int]]:
        found = self._expansions.get(i)
        if found is None:
            pairs = self._pairs(i)
            self._expansions.put(i, pairs)
            found = split(pairs)
            n = self._expansions.count
            if self.on_expand is not None and (n & (n - 1) == 0 or n % 1024 == 0):
                self.on_expand(n)
        return found

    def letter(self, i: int) -> int:
        found = self._letters[i]
        if found < 0:
            found = self._letters[i] = self._letter(i)
        return found

    def expanded(self) -> int:
        return self._expansions.count

    def is_expanded(self, i: int) -> bool:
        return self._expansions.offset[i] >= 0

    def discovered(self) -> int:
        return len(self._states)

    def outcome_count(self) -> int:
        return len(self._outcomes)

    def state_keys(self) -> list:
        return self._states

    def outcome_keys(self) -> list:
        return self._outcomes

    def _pairs(self, i: int) -> list[tuple[int, int]]:
        raise NotImplementedError

    def _letter(self, i: int) -> int:
        raise NotImplementedError


class LoopSteps(_Numbered):
    """Any closed loop, as the loop gives its turns and free-run (see the module text)."""

    def __init__(self, loop: ClosedLoop, start: StateKey, automaton: Automaton) -> None:
        super().__init__(loop, automaton)
        self._state_number(start)

    def _pairs(self, i: int) -> list[tuple[int, int]]:
        loop, s = self.loop, self._states[i]
        pairs = []
        for r in loop.order(loop.turn(s).outcomes):
            o = self._number(r, self._outcomes, self._outcome_index)
            successors = loop.order(loop.successors(r))
            if not successors:
                pairs.append((o, END))
            pairs.extend((o, self._state_number(t)) for t in successors)
        return pairs

    def _letter(self, i: int) -> int:
        return self.automaton.letter(self.loop.observation(self._states[i]))

    def state(self, i: int) -> StateKey:
        return self._states[i]

    def outcome(self, o: int) -> StateKey:
        return self._outcomes[o]


def packs(loop: ClosedLoop) -> bool:
    """Whether :class:`PackedSteps` serves this loop: a scenario's, policy ``none`` or ``eqm``,
    no intention observed, the system with an EqM view."""
    return (isinstance(loop.system, ScenarioSystem) and loop.system.eqm_view is not None and not loop.observe_intention
            and loop.policy.name in (PolicyName.NONE, PolicyName.EQM))


class PackedSteps(_Numbered):
    """A scenario's loop on bit sets (see the module text)."""

    def __init__(self, loop: ClosedLoop, start: StateKey, automaton: Automaton) -> None:
        super().__init__(loop, automaton)
        assert isinstance(loop.system, ScenarioSystem)
        system = self.system = loop.system
        assert system.eqm_view is not None
        self._view, self._rules = system.eqm_view, system.rule_view
        clock = system.scenario.clock
        self._clock = clock.atom if clock is not None else None
        self._bits: dict[str, int] = {}
        self._atoms: list[str] = []
        self.view_mask = self.rule_mask = self.time_mask = self.formula_mask = 0
        self._mentions: dict[str, int] = {}
        self._decisions: dict[int, tuple] = {}        # view -> (enacted, ignorable, eq, des)
        self._free_runs: dict[tuple[int, int], tuple[tuple[int, int], ...]] = {}
        self._results: dict[tuple[str, int], tuple[tuple[int, int], ...]] = {}
        self._letter_of: dict[tuple[int, int], int] = {}
        self.formula_mask = self._mask(p.name for p in automaton.propositions if isinstance(p, Atom))
        self._names = {self._mask(atoms): name for name, atoms in sorted(system.scenario.states.items())}
        self._state_number(self._mask(start))

    # -- bit sets ---------------------------------------------------------------------------
    def _mask(self, atoms) -> int:
        bits, mask, atoms = self._bits, 0, tuple(atoms)
        new = [a for a in atoms if a not in bits]
        for a in sorted(new):
            self._register(a)
        for a in atoms:
            mask |= 1 << bits[a]
        return mask

    def _register(self, atom: str) -> None:
        bit = self._bits[atom] = len(self._atoms)
        self._atoms.append(atom)
        if self._view.keeps(atom):
            self.view_mask |= 1 << bit
        if self._rules.keeps(atom):
            self.rule_mask |= 1 << bit
        if self._clock is not None and split_atom(atom)[0] == self._clock:
            self.time_mask |= 1 << bit

    def atoms_of(self, mask: int) -> frozenset[str]:
        atoms, out = self._atoms, []
        while mask:
            low = mask & -mask
            out.append(atoms[low.bit_length() - 1])
            mask ^= low
        return frozenset(out)

    def state(self, i: int) -> StateKey:
        return self.atoms_of(self._states[i])

    def outcome(self, o: int) -> StateKey:
        return self.atoms_of(self._outcomes[o])

    # -- one state's turn and free-run ------------------------------------------------------
    def _decision(self, s: int) -> tuple:
        view = s & self.view_mask
        found = self._decisions.get(view)
        if found is None:
            at = self.atoms_of(view)
            turn = self.loop.turn(at)        # EqM at a state is EqM at its view
            found = self._decisions[view] = (turn.enacted, turn.ignorable, turn.eq, self.system.des(at))
        return found

    def _outcomes_of(self, s: int) -> list[int]:
        enacted, ignorable, _, _ = self._decision(s)
        if enacted is None:
            return [s]
        mentions = self._mentions.get(enacted)
        if mentions is None:
            mentions = self._mentions[enacted] = self._mask(self.system.scheme_of(enacted).pddl.mentions or ())
        key = (enacted, s & mentions)
        changes = self._results.get(key)
        if changes is None:
            found = self.system.scheme_of(enacted).changes(self.atoms_of(s))
            assert found is not None, "EqM chose an inapplicable action"
            changes = self._results[key] = tuple((~self._mask(deletes), self._mask(adds)) for adds, deletes in found)
        results = {(s & keep) | add for keep, add in changes}
        if ignorable:
            results.add(s)
        return self._ordered(results)

    def _ordered(self, states: set[int]) -> list[int]:
        """Named states first, by name (as :meth:`ClosedLoop.order` puts them), then by bits."""
        names = self._names
        if len(states) < 2:
            return list(states)
        if not any(s in names for s in states):
            return sorted(states)
        return sorted(states, key=lambda s: (0, names[s], 0) if s in names else (1, "", s))

    def _successors_of(self, r: int) -> list[int]:
        key = (r & self.time_mask, r & self.rule_mask)
        changes = self._free_runs.get(key)
        if changes is None:
            found = self.system.free_run_changes(self.atoms_of(r))
            changes = self._free_runs[key] = tuple((~self._mask(removed), self._mask(added))
                                                    for removed, added, _ in found)
        return self._ordered({(r & keep) | add for keep, add in changes})

    def _pairs(self, i: int) -> list[tuple[int, int]]:
        pairs = []
        for r in self._outcomes_of(self._states[i]):
            o = self._number(r, self._outcomes, self._outcome_index)
            successors = self._successors_of(r)
            if not successors:
                pairs.append((o, END))
            pairs.extend((o, self._state_number(t)) for t in successors)
        return pairs

    def _letter(self, i: int) -> int:
        s = self._states[i]
        key = (s & self.formula_mask, s & self.view_mask)
        found = self._letter_of.get(key)
        if found is None:
            enacted, _, eq, des = self._decision(s)
            found = self._letter_of[key] = self.automaton.letter(
                Observation(self.atoms_of(key[0]), enacted, None, des, eq))
        return found


@dataclass(frozen=True)
class Explored:
    """What a stepper explored: the counts a verdict reports."""

    decision_states: int         # states expanded (the policy decided there)
    states: int                  # distinct states among them and their turns' outcomes
    whole: bool                  # every state met was expanded: the loop from the start, whole
    cycles: bool | None          # the explored part has a cycle (None: none seen, the loop not whole)
    longest: int | None          # an acyclic whole loop's longest trace, in steps
    traces: int | None           # ... and its number of maximal traces


def explored(steps: "LoopSteps | PackedSteps", cycles: bool) -> Explored:
    """The counts of ``steps`` after a search; ``cycles``: whether its expanded states have a cycle."""
    expanded = [i for i in range(steps.discovered()) if steps.is_expanded(i)]
    keys = steps.state_keys()
    states = len({keys[i] for i in expanded} | set(steps.outcome_keys()))
    whole = len(expanded) == steps.discovered()
    longest = traces = None
    if whole and not cycles:
        longest, traces = _longest_and_count(steps)
    return Explored(len(expanded), states, whole, True if cycles else (False if whole else None), longest, traces)


def _longest_and_count(steps) -> tuple[int, int]:
    """The longest trace (steps) and the number of maximal traces of an acyclic whole loop,
    by a post-order walk from the start."""
    longest: dict[int, int] = {}
    traces: dict[int, int] = {}
    stack = [(0, False)]
    while stack:
        i, done = stack.pop()
        if i in longest:
            continue
        pairs, ends = steps.expand(i)
        if not done:
            stack.append((i, True))
            stack.extend((j, False) for _, j in pairs if j not in longest)
            continue
        longest[i] = max((1 + longest[j] for _, j in pairs), default=0)
        traces[i] = len(ends) + sum(traces[j] for _, j in pairs)
    return longest[0], traces[0]


def stepper(loop: ClosedLoop, start: StateKey, automaton: Automaton) -> LoopSteps | PackedSteps:
    """The fastest stepper that serves ``loop`` (:func:`packs`)."""
    return PackedSteps(loop, start, automaton) if packs(loop) else LoopSteps(loop, start, automaton)
