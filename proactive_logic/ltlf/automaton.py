"""The automaton of a formula's negation, on finite and infinite traces alike.

:class:`Automaton` accepts exactly the traces on which a formula ``f`` fails
(the semantics of :mod:`.semantics`: LTLf on a finite trace, LTL on an
infinite one).  It is built on the fly, by the tableau of Gerth, Peled, Vardi
and Wolper (1995) with the strong and weak next of LTLf (De Giacomo and
Vardi, 2013):

1. ``!f`` in negation normal form: negations on propositions only, with the
   duals ``X``/``N`` (strong and weak next: ``!X g = N !g``), ``U``/``R``
   (``!(g U h) = !g R !h``), ``F g = true U g``, ``G g = false R g``.
2. A *state* is a set of obligations, formulas that must hold from the
   current position on; the initial state is ``{nnf(!f)}``.
3. Reading a position expands the state into *cases* (a disjunction): each
   case asks some propositions to be true and some false at this position,
   and leaves obligations for the next one, strong (``X``, ``U`` deferred)
   or weak (``N``, ``R`` deferred).  ``g U h`` is ``h`` now, or ``g`` now and
   ``g U h`` deferred; ``g R h`` is ``h`` and ``g`` now, or ``h`` now and
   ``g R h`` deferred (weakly).
4. A finite trace may end after a case with no strong obligation (a weak
   one holds vacuously past the end): the finite traces accepted are those
   where ``f`` fails by LTLf.
5. An infinite run is accepted when, for every until ``g U h`` of the
   closure, infinitely many of its cases do not defer it (transition-based
   generalized Büchi acceptance): an until is never put off forever.

A case's acceptance is the bit mask of the untils it does not defer
(:attr:`Case.fulfils`); a cycle is accepting when its cases' masks together
cover :attr:`Automaton.full`.  Propositions are numbered
(:attr:`Automaton.propositions`), and a position is read as the bit mask of
the true ones (:meth:`Automaton.letter`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator

from .semantics import Observation, is_proposition, proposition
from .syntax import Always, And, Const, Eventually, Formula, Implies, Next, Not, Or, Until

State = frozenset
"""A set of node numbers: the obligations from the current position on."""


@dataclass(frozen=True)
class Case:
    """One way to meet a state's obligations at a position (step 3 of the module text)."""

    true: int                  # the propositions that must be true here (a bit mask)
    false: int                 # ... and false
    strong: frozenset          # obligations on the next position, which must exist
    weak: frozenset            # obligations on the next position, if there is one
    fulfils: int               # the untils this case does not defer (a bit mask over Automaton.untils)

    @property
    def next(self) -> State:
        return self.strong | self.weak

    @property
    def may_end(self) -> bool:
        """The trace may end after this position (step 4)."""
        return not self.strong

    def reads(self, letter: int) -> bool:
        return (letter & self.true) == self.true and not letter & self.false


class Automaton:
    """See the module text.  ``nodes[i]`` is a node of the negation normal form:
    ``("true",)``, ``("false",)``, ``("lit", p, positive)``, ``("and", a, b)``,
    ``("or", a, b)``, ``("X", a)``, ``("N", a)``, ``("U", a, b)``, ``("R", a, b)``
    with ``a``, ``b`` node numbers and ``p`` a proposition's number."""

    def __init__(self, formula: Formula) -> None:
        self.formula = formula
        self.propositions: tuple[Formula, ...] = tuple(dict.fromkeys(
            f for f in formula.subformulas() if is_proposition(f) and not isinstance(f, Const)))
        self._index = {p: i for i, p in enumerate(self.propositions)}
        self.nodes: list[tuple] = []
        self._numbers: dict[tuple, int] = {}
        self.root = self._nnf(formula, False)          # the negation of the formula
        self.untils: tuple[int, ...] = tuple(i for i, n in enumerate(self.nodes) if n[0] == "U")
        self._until_bit = {u: 1 << k for k, u in enumerate(self.untils)}
        self.full = (1 << len(self.untils)) - 1
        self.initial: State = frozenset((self.root,))
        self._cases: dict[State, tuple[Case, ...]] = {}

    # -- step 1: negation normal form ------------------------------------------------------
    def _node(self, *node) -> int:
        found = self._numbers.get(node)
        if found is None:
            found = self._numbers[node] = len(self.nodes)
            self.nodes.append(node)
        return found

    def _nnf(self, f: Formula, positive: bool) -> int:
        """``f`` (``positive``) or ``!f`` in negation normal form, as a node number."""
        if isinstance(f, Const):
            return self._node("true" if f.value == positive else "false")
        if is_proposition(f):
            return self._node("lit", self._index[f], positive)
        if isinstance(f, Not):
            return self._nnf(f.arg, not positive)
        if isinstance(f, (And, Or)):
            conj = isinstance(f, And) == positive
            return self._node("and" if conj else "or", self._nnf(f.left, positive), self._nnf(f.right, positive))
        if isinstance(f, Implies):                       # !a | b, and its negation a & !b
            return (self._node("or", self._nnf(f.left, False), self._nnf(f.right, True)) if positive else
                    self._node("and", self._nnf(f.left, True), self._nnf(f.right, False)))
        if isinstance(f, Next):
            return self._node("X" if positive else "N", self._nnf(f.arg, positive))
        if isinstance(f, Eventually):                    # true U g; !F g = false R !g
            return (self._node("U", self._node("true"), self._nnf(f.arg, True)) if positive else
                    self._node("R", self._node("false"), self._nnf(f.arg, False)))
        if isinstance(f, Always):                        # false R g; !G g = true U !g
            return (self._node("R", self._node("false"), self._nnf(f.arg, True)) if positive else
                    self._node("U", self._node("true"), self._nnf(f.arg, False)))
        if isinstance(f, Until):
            a, b = self._nnf(f.left, positive), self._nnf(f.right, positive)
            return self._node("U" if positive else "R", a, b)
        raise TypeError(f"{f!r} is not a formula")

    # -- steps 3-5 -----------------------------------------------------------------------------
    def letter(self, observation: Observation) -> int:
        """The propositions true at a position, as a bit mask."""
        mask = 0
        for i, p in enumerate(self.propositions):
            if proposition(p, observation):
                mask |= 1 << i
        return mask

    def cases(self, state: State) -> tuple[Case, ...]:
        """Every case of ``state`` (step 3), each once, in a fixed order."""
        found = self._cases.get(state)
        if found is None:
            found = self._cases[state] = tuple(dict.fromkeys(self._expand(state)))
        return found

    def _expand(self, state: State) -> Iterator[Case]:
        nodes, bit = self.nodes, self._until_bit
        # a branch: (to do, done, true, false, strong, weak, deferred untils)
        stack: list[tuple] = [(sorted(state), frozenset(), 0, 0, frozenset(), frozenset(), 0)]
        while stack:
            todo, done, true, false, strong, weak, deferred = stack.pop()
            while todo:
                i = todo.pop()
                if i in done:
                    continue
                done = done | {i}
                node = nodes[i]
                kind = node[0]
                if kind == "true":
                    continue
                if kind == "false":
                    break
                if kind == "lit":
                    mask = 1 << node[1]
                    if node[2]:
                        true |= mask
                    else:
                        false |= mask
                    if true & false:
                        break
                elif kind == "and":
                    todo = todo + [node[1], node[2]]
                elif kind == "or":
                    stack.append((todo + [node[2]], done, true, false, strong, weak, deferred))
                    todo = todo + [node[1]]
                elif kind == "X":
                    strong = strong | {node[1]}
                elif kind == "N":
                    weak = weak | {node[1]}
                elif kind == "U":                        # h now | g now and the until again, strongly
                    stack.append((todo + [node[1]], done, true, false, strong | {i}, weak, deferred | bit[i]))
                    todo = todo + [node[2]]
                else:                                    # R: h and g now | h now and the release again, weakly
                    stack.append((todo + [node[2]], done, true, false, strong, weak | {i}, deferred))
                    todo = todo + [node[2], node[1]]
            else:
                yield Case(true, false, strong, weak - strong, self.full & ~deferred)

    def step(self, state: State, letter: int) -> list[Case]:
        """The cases of ``state`` that a position of this ``letter`` admits."""
        return [c for c in self.cases(state) if c.reads(letter)]
