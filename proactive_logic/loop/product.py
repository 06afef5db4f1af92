"""The explicit checker without a bound: the loop in product with the automaton
of the formula's negation (:mod:`~proactive_logic.ltlf.automaton`), explored on
the fly: a state of the loop is expanded (the policy decides there) when the
search first reaches a product node of it (:mod:`.packed`).

A product node is ``(decision state, automaton state)``; from ``(s, q)`` each
case of ``q`` that the observation at ``s`` admits leads, for every step
``(r, t)`` of ``s`` (:mod:`.reachable`), to ``(t, case.next)``.  The formula
fails on some maximal trace iff the product has

- a *finite violation*: a node ``(s, q)`` where ``s`` has an end (an outcome
  with no free-run successor) and a case of ``q`` that the observation at
  ``s`` admits may end the trace; or
- an *accepting cycle*: a reachable strongly connected component whose inner
  edges together fulfil every until of the automaton (generalized Büchi);
  the trace is then a lasso, a stem into the component and a cycle through
  it that meets every until; or
- a node whose automaton state has no obligation left (the formula has
  failed for good: a safety property's violation): every maximal
  continuation of the trace from there is a violation, the search stops as
  at a finite violation, and the trace goes on along the loop's first steps
  until it ends or comes back to a state of its continuation.

The search is breadth-first from ``(start, initial)``, so the stem to any
node is a shortest one; the components are Tarjan's (iterative).  What is
returned: the shortest finite violation, or a lasso whose stem is a
shortest path to the component's nearest node and whose cycle visits the
untils' edges one after the other by shortest paths (short, not always the
shortest lasso: the ASP checker's is), whichever has fewer positions; a
lasso is then cut to its shortest prefix that still closes a cycle of the
loop and violates the formula (the product's cycle must come back to the same
automaton state, the trace's only to the same decision state).  Once
a finite violation of d + 1 positions is found, no node deeper than d is
expanded: every shorter lasso lies in what was expanded.

A product node is a number; its state, automaton state, depth and parent
are kept in integer arrays and its edges are recomputed from the state's
expansion when the components are searched (never stored): with the
stepper's arrays, a few hundred bytes a product node.
"""

from __future__ import annotations

import time
from array import array
from collections import deque

from ..deadline import Deadline
from ..ltlf.automaton import Automaton, Case
from ..ltlf.semantics import holds
from ..ltlf.syntax import Formula
from ..model.system import StateKey
from .closed_loop import ClosedLoop
from .exact_solve import has_cycle
from .packed import Stepper, stepper
from .trace import Trace, TraceStep

WIDTH = 1 << 24          # a node's key: state number * WIDTH + automaton state number


class Product:
    """The product, explored breadth-first (see the module text)."""

    def __init__(self, steps: Stepper, automaton: Automaton, deadline: Deadline | None = None,
                 stop_at_violation: bool = True) -> None:
        self.steps, self.automaton = steps, automaton
        self._q: dict[frozenset, int] = {}
        self.q_states: list[frozenset] = []
        self._index: dict[int, int] = {}
        self.node_state, self.node_q = array("q"), array("q")
        self.depth, self.parent, self.parent_outcome = array("q"), array("q"), array("q")
        self._cases: dict[tuple[int, int], list[Case]] = {}
        self.expanded = 0
        self.finite: tuple[int, int] | None = None              # (node, the end's outcome)
        self.settled: int | None = None                         # the first node with no obligation left
        self.stopped_early = False                              # a violation ended the search before the product did
        self._may_cycle: bool | None = None
        self._node(0, self._q_number(automaton.initial), 0, -1, -1)
        self.deadline = deadline
        self._build(deadline, stop_at_violation)

    def __len__(self) -> int:
        return len(self.node_state)

    def _q_number(self, q: frozenset) -> int:
        found = self._q.get(q)
        if found is None:
            found = self._q[q] = len(self.q_states)
            self.q_states.append(q)
        return found

    def _node(self, i: int, q: int, depth: int, parent: int, outcome: int) -> tuple[int, bool]:
        key = i * WIDTH + q
        found = self._index.get(key)
        if found is not None:
            return found, False
        found = self._index[key] = len(self.node_state)
        self.node_state.append(i)
        self.node_q.append(q)
        self.depth.append(depth)
        self.parent.append(parent)
        self.parent_outcome.append(outcome)
        return found, True

    def cases(self, node: int) -> list[Case]:
        """The cases of the node's automaton state that its state's letter admits."""
        q, letter = self.node_q[node], self.steps.letter(self.node_state[node])
        found = self._cases.get((q, letter))
        if found is None:
            found = self._cases[(q, letter)] = self.automaton.step(self.q_states[q], letter)
        return found

    def _build(self, deadline: Deadline | None, stop_at_violation: bool) -> None:
        steps = self.steps
        queue = deque([0])
        while queue:
            node = queue.popleft()
            hit = self.finite[0] if self.finite is not None else self.settled
            if hit is not None and stop_at_violation and self.depth[node] >= self.depth[hit]:
                self.stopped_early = True
                break                                          # deeper lassos are longer than the violation found
            if deadline is not None and node % 1024 == 0:
                deadline.remaining("the product's search")
            cases = self.cases(node)
            pairs, ends = steps.expand(self.node_state[node])
            if self.finite is None and ends and any(c.may_end for c in cases):
                self.finite = (node, ends[0])
            depth = self.depth[node] + 1
            for case in cases:
                q = self._q_number(case.next)
                for o, j in pairs:
                    target, new = self._node(j, q, depth, node, o)
                    if new:
                        queue.append(target)
                        if not case.next and self.settled is None:
                            self.settled = target
            self.expanded = node + 1
        self.built_at = time.perf_counter()

    def edges(self, node: int) -> list[tuple[int, int, int]]:
        """(target, fulfils, outcome) of an expanded node, recomputed from its state's expansion."""
        pairs, _ = self.steps.expand(self.node_state[node])
        out: list[tuple[int, int, int]] = []
        for case in self.cases(node):
            q = self._q[case.next]
            out.extend((self._index[j * WIDTH + q], case.fulfils, o) for o, j in pairs)
        return out

    def may_cycle(self) -> bool:
        """Whether the expanded states have a cycle (no cycle: no accepting one either); asked once."""
        if self._may_cycle is None:
            self._may_cycle = self._has_cycle()
        return self._may_cycle

    def _has_cycle(self) -> bool:
        steps = self.steps

        def successors(i: int) -> list[int]:
            return list(dict.fromkeys(j for _, j in steps.expand(i)[0] if steps.is_expanded(j)))
        return has_cycle(successors, [0])

    # -- accepting cycles ------------------------------------------------------------------
    def components(self) -> list[list[int]]:
        """The strongly connected components among the expanded nodes (Tarjan, iterative)."""
        n = self.expanded
        index = array("q", [-1]) * n
        low = array("q", [0]) * n
        on_stack = bytearray(n)
        stack: list[int] = []
        out: list[list[int]] = []
        counter = 0
        for root in range(n):
            if self.deadline is not None and root % 1024 == 0:
                self.deadline.remaining("the product's search")
            if index[root] >= 0:
                continue
            work = [(root, self.edges(root), 0)]
            index[root] = low[root] = counter
            counter += 1
            stack.append(root)
            on_stack[root] = 1
            while work:
                v, edges, k = work[-1]
                if k < len(edges):
                    work[-1] = (v, edges, k + 1)
                    w = edges[k][0]
                    if w >= n:
                        continue
                    if index[w] < 0:
                        index[w] = low[w] = counter
                        counter += 1
                        stack.append(w)
                        on_stack[w] = 1
                        work.append((w, self.edges(w), 0))
                    elif on_stack[w]:
                        low[v] = min(low[v], index[w])
                    continue
                work.pop()
                if work:
                    u = work[-1][0]
                    low[u] = min(low[u], low[v])
                if low[v] == index[v]:
                    component = []
                    while True:
                        w = stack.pop()
                        on_stack[w] = 0
                        component.append(w)
                        if w == v:
                            break
                    if len(component) > 1 or any(e[0] == v for e in self.edges(v)):
                        out.append(component)
        return out

    def accepting(self, component: list[int]) -> bool:
        inside = set(component)
        mask, edges = 0, False
        for v in component:
            for w, fulfils, _ in self.edges(v):
                if w in inside:
                    mask |= fulfils
                    edges = True
        return edges and mask == self.automaton.full

    def cycle(self, component: list[int], entry: int) -> list[tuple[int, int, int]]:
        """A cycle from ``entry`` back to it inside ``component`` whose edges fulfil every
        until: shortest paths to an edge of each until in turn, then home."""
        inside = set(component)
        path: list[tuple[int, int, int]] = []            # (from, outcome, to)
        here, covered = entry, 0
        for k in range(len(self.automaton.untils)):
            bit = 1 << k
            if covered & bit:
                continue
            segment = self._path(here, inside, lambda fulfils: fulfils & bit)
            path += segment
            covered |= self._covered(segment)
            here = segment[-1][2]
        if here != entry or not path:
            segment = self._path(here, inside, None, goal=entry)
            path += segment
        return path

    def _covered(self, segment) -> int:
        mask = 0
        for u, o, v in segment:
            mask |= max((f for w, f, oo in self.edges(u) if w == v and oo == o), default=0)
        return mask

    def _path(self, start: int, inside: set, wanted, goal: int | None = None) -> list[tuple[int, int, int]]:
        """Breadth-first inside the component: to an edge whose mask ``wanted`` accepts, or to ``goal``
        (at least one edge)."""
        previous: dict[int, tuple[int, int, int]] = {}
        queue = deque([start])
        seen = {start}
        while queue:
            v = queue.popleft()
            for w, fulfils, o in self.edges(v):
                if w not in inside:
                    continue
                if (wanted is not None and wanted(fulfils)) or (goal is not None and w == goal):
                    edge = (v, o, w)
                    back = []
                    while v != start:
                        back.append(previous[v])
                        v = previous[v][0]
                    return back[::-1] + [edge]
                if w not in seen:
                    seen.add(w)
                    previous[w] = (v, o, w)
                    queue.append(w)
        raise AssertionError("no path inside a strongly connected component")

    # -- the trace ---------------------------------------------------------------------------
    def stem(self, node: int) -> list[tuple[int, int, int]]:
        """The breadth-first tree's path from the initial node to ``node``."""
        path = []
        while self.parent[node] >= 0:
            parent = self.parent[node]
            path.append((parent, self.parent_outcome[node], node))
            node = parent
        return path[::-1]

    def continuation(self, node: int) -> tuple[list[TraceStep], int | None]:
        """From ``node``'s state on, the loop's first steps until the trace ends or comes back
        to a state of this continuation: the steps, and the position (within them) it loops to."""
        steps = self.steps
        i, seen = self.node_state[node], {}
        out: list[TraceStep] = []
        while True:
            seen[i] = len(out)
            pairs, ends = steps.expand(i)
            if ends:
                out.append(TraceStep(steps.state(i), steps.outcome(ends[0])))
                return out, None
            o, j = pairs[0]
            out.append(TraceStep(steps.state(i), steps.outcome(o)))
            if j in seen:
                return out, seen[j]
            i = j

    def trace(self, edges: list[tuple[int, int, int]], last: tuple[int, int] | None,
              loop_start: int | None) -> Trace:
        steps = self.steps
        out = [TraceStep(steps.state(self.node_state[u]), steps.outcome(o)) for u, o, _ in edges]
        if last is not None:
            node, o = last
            out.append(TraceStep(steps.state(self.node_state[node]), steps.outcome(o)))
        return Trace(tuple(out), loop_start)


def search(steps: Stepper, formula: Formula, timeout: float | None = None) -> tuple[Trace | None, Product]:
    """A maximal trace (finite, or a lasso) from the start on which ``formula`` fails, or ``None``
    (see the module text), and the product searched; past ``timeout`` seconds ``SolverTimeout``
    (never read as an answer)."""
    product = Product(steps, steps.automaton, Deadline(timeout, "check (explicit)"))
    best: tuple[int, Trace] | None = None
    if product.finite is not None:
        node, o = product.finite
        best = (product.depth[node] + 1, product.trace(product.stem(node), (node, o), None))
    if product.settled is not None and (best is None or product.depth[product.settled] < best[0]):
        node = product.settled
        stem = product.trace(product.stem(node), None, None).steps
        rest, back = product.continuation(node)
        best = (len(stem) + len(rest), Trace(stem + tuple(rest), None if back is None else len(stem) + back))
    for component in product.components() if product.may_cycle() else ():
        if not product.accepting(component):
            continue
        entry = min(component, key=lambda v: (product.depth[v], v))
        cycle = product.cycle(component, entry)
        positions = product.depth[entry] + len(cycle)
        if best is None or positions < best[0]:
            best = (positions, product.trace(product.stem(entry) + cycle, None, product.depth[entry]))
    return (None if best is None else shortest_prefix(steps.loop, formula, best[1])), product


def find_violation(loop: ClosedLoop, start: StateKey, formula: Formula, timeout: float | None = None) -> Trace | None:
    """:func:`search` from ``start`` on the fastest stepper for the loop."""
    return search(stepper(loop, start, Automaton(formula)), formula, timeout)[0]


def shortest_prefix(loop: ClosedLoop, formula: Formula, trace: Trace) -> Trace:
    """The shortest lasso ``steps[:k]`` looping back to some ``l < k`` (the loop's free-run
    leads from step k-1's outcome to step l's state) on which ``formula`` still fails."""
    if trace.loop_start is None:
        return trace
    observations = [loop.observation(step.state) for step in trace.steps]
    for k in range(1, len(trace.steps) + 1):
        successors = loop.successors(trace.steps[k - 1].outcome)
        for l in range(k):
            if trace.steps[l].state in successors and not holds(formula, observations[:k], 0, l):
                return Trace(trace.steps[:k], l)
    return trace


def product_size(loop: ClosedLoop, start: StateKey, formula: Formula) -> tuple[int, int]:
    """The number of product nodes reachable (the whole product) and of the automaton's untils:
    what the ASP checker's completeness bound is made of (:mod:`.lasso_check`)."""
    automaton = Automaton(formula)
    return len(Product(stepper(loop, start, automaton), automaton, stop_at_violation=False)), len(automaton.untils)
