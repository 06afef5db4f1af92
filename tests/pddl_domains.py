"""PDDL test material for tests/test_planning.py: random small typed domains
with a reference interpreter, the IPC-style instances of tests/data/ipc, and a
few hand-made domains (issue 12, a switch board with a huge state space).

The random domains (adapted from the proto12 prototype, tests/randdom.py) are
built as a small syntax tree, printed as PDDL and interpreted here by
:func:`holds` / :meth:`RandomDomain.apply`, independently of the package and
of Fast Downward: plans returned by the planners are replayed with it.

Regenerate the IPC instances with ``python tests/pddl_domains.py``.
"""

from __future__ import annotations

import itertools
import random
import sys
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Iterable

# -- random typed domains ---------------------------------------------------------------------

TYPES = "(:types thing place - object box - thing)"
SUPERTYPES = {"box": ("box", "thing", "object"), "thing": ("thing", "object"),
              "place": ("place", "object"), "object": ("object",)}
PREDS = {  # name -> parameter types
    "on": ("thing", "place"),
    "held": ("box",),
    "free": ("place",),
    "mark": (),
    "link": ("thing", "thing"),
    "seen": ("object",),
    "adj": ("place", "place"),      # static: no effect ever changes it
}
STATIC = ("adj",)
CONSTANTS = {"home": "place", "c0": "box"}
OBJECTS = {"t1": "thing", "t2": "thing", "b1": "box", "p1": "place", "p2": "place"}
ALL_OBJECTS = {**CONSTANTS, **OBJECTS}
STATIC_INIT = ("adj(p1,p2)", "adj(p2,home)")


def objects_of(type_name: str) -> list[str]:
    return sorted(o for o, t in ALL_OBJECTS.items() if type_name in SUPERTYPES[t])


def atom_text(pred: str, args: Iterable[str]) -> str:
    args = tuple(args)
    return f"{pred}({','.join(args)})" if args else pred


def pddl_atom(atom: str) -> str:
    """``on(t1,p1)`` -> ``(on t1 p1)``."""
    pred, _, rest = atom.partition("(")
    return f"({pred} {rest[:-1].replace(',', ' ')})" if rest else f"({pred})"


def all_atoms(fluent_only: bool = False) -> list[str]:
    out = []
    for p, ts in PREDS.items():
        if fluent_only and p in STATIC:
            continue
        out.extend(atom_text(p, args) for args in itertools.product(*(objects_of(t) for t in ts)))
    return out


FLUENT_ATOMS = tuple(all_atoms(fluent_only=True))
ALL_ATOMS = tuple(all_atoms())

# Conditions: ("atom", pred, terms) ("not", c) ("and", cs) ("or", cs) ("eq", t1, t2)
# ("exists", var, type, c).  Effects: ("add"|"del", pred, terms) ("when", c, lits)
# ("forall", var, type, lits).  Terms are variables ("?x0") or object names.


def show_cond(c) -> str:
    kind = c[0]
    if kind == "atom":
        return "(%s%s)" % (c[1], "".join(" " + t for t in c[2]))
    if kind == "not":
        return "(not %s)" % show_cond(c[1])
    if kind in ("and", "or"):
        return "(%s %s)" % (kind, " ".join(show_cond(x) for x in c[1]))
    if kind == "eq":
        return "(= %s %s)" % (c[1], c[2])
    if kind == "exists":
        return "(exists (%s - %s) %s)" % (c[1], c[2], show_cond(c[3]))
    raise ValueError(c)


def show_eff(e) -> str:
    kind = e[0]
    if kind == "add":
        return show_cond(("atom", e[1], e[2]))
    if kind == "del":
        return "(not %s)" % show_cond(("atom", e[1], e[2]))
    if kind == "when":
        return "(when %s (and %s))" % (show_cond(e[1]), " ".join(show_eff(x) for x in e[2]))
    if kind == "forall":
        return "(forall (%s - %s) (and %s))" % (e[1], e[2], " ".join(show_eff(x) for x in e[3]))
    raise ValueError(e)


def _value(term: str, binding: dict) -> str:
    return binding[term] if term.startswith("?") else term


def holds(c, state: frozenset[str], binding: dict) -> bool:
    """The reference semantics of a condition (closed world)."""
    kind = c[0]
    if kind == "atom":
        return atom_text(c[1], (_value(t, binding) for t in c[2])) in state
    if kind == "not":
        return not holds(c[1], state, binding)
    if kind == "and":
        return all(holds(x, state, binding) for x in c[1])
    if kind == "or":
        return any(holds(x, state, binding) for x in c[1])
    if kind == "eq":
        return _value(c[1], binding) == _value(c[2], binding)
    if kind == "exists":
        return any(holds(c[3], state, {**binding, c[1]: o}) for o in objects_of(c[2]))
    raise ValueError(c)


def _effects(e, state, binding, adds: set, dels: set) -> None:
    kind = e[0]
    if kind in ("add", "del"):
        (adds if kind == "add" else dels).add(atom_text(e[1], (_value(t, binding) for t in e[2])))
    elif kind == "when":
        if holds(e[1], state, binding):
            for x in e[2]:
                _effects(x, state, binding, adds, dels)
    elif kind == "forall":
        for o in objects_of(e[2]):
            for x in e[3]:
                _effects(x, state, {**binding, e[1]: o}, adds, dels)
    else:
        raise ValueError(e)


@dataclass(frozen=True)
class Action:
    name: str
    params: tuple[tuple[str, str], ...]
    pre: tuple
    eff: tuple
    cost: int


@dataclass(frozen=True)
class GroundStep:
    """A ground action of a random domain, interpreted here."""
    name: str
    action: Action
    binding: tuple[tuple[str, str], ...]

    @property
    def cost(self) -> int:
        return self.action.cost

    def applicable(self, state: frozenset[str]) -> bool:
        return holds(("and", self.action.pre), state, dict(self.binding))

    def apply(self, state: frozenset[str]) -> frozenset[str]:
        adds: set[str] = set()
        dels: set[str] = set()
        for e in self.action.eff:
            _effects(e, state, dict(self.binding), adds, dels)
        return (state - dels) | adds  # PDDL: deletes first, then adds


@dataclass(frozen=True)
class RandomDomain:
    actions: tuple[Action, ...]
    init: frozenset[str]
    costs: str                       # "none" (no :action-costs), "unit", "mixed"
    features: frozenset[str]

    @property
    def domain(self) -> str:
        reqs = [":strips", ":typing", ":negative-preconditions", ":equality", ":disjunctive-preconditions",
                ":existential-preconditions", ":conditional-effects"]
        if self.costs != "none":
            reqs.append(":action-costs")
        preds = " ".join("(%s%s)" % (p, "".join(" ?a%d - %s" % (i, t) for i, t in enumerate(ts)))
                         for p, ts in PREDS.items())
        acts = []
        for a in self.actions:
            eff = [show_eff(e) for e in a.eff]
            if self.costs != "none":
                eff.append("(increase (total-cost) %d)" % a.cost)
            acts.append(" (:action %s\n  :parameters (%s)\n  :precondition (and %s)\n  :effect (and %s))"
                        % (a.name, " ".join("%s - %s" % pt for pt in a.params),
                           " ".join(show_cond(c) for c in a.pre), " ".join(eff)))
        constants = " ".join(f"{o} - {t}" for o, t in CONSTANTS.items())
        functions = "\n (:functions (total-cost) - number)" if self.costs != "none" else ""
        return ("(define (domain rnd)\n (:requirements %s)\n %s\n (:constants %s)\n (:predicates %s)%s\n%s)\n"
                % (" ".join(reqs), TYPES, constants, preds, functions, "\n".join(acts)))

    @property
    def problem(self) -> str:
        objects = " ".join(f"{o} - {t}" for o, t in OBJECTS.items())
        init = " ".join(pddl_atom(a) for a in sorted(self.init))
        if self.costs != "none":
            init += " (= (total-cost) 0)"
        metric = "\n (:metric minimize (total-cost))" if self.costs != "none" else ""
        return ("(define (problem r) (:domain rnd)\n (:objects %s)\n (:init %s)\n (:goal (and (mark)))%s)\n"
                % (objects, init, metric))

    def write(self, directory: Path) -> tuple[Path, Path]:
        domain, problem = Path(directory) / "domain.pddl", Path(directory) / "problem.pddl"
        domain.write_text(self.domain)
        problem.write_text(self.problem)
        return domain, problem

    def ground(self) -> list[GroundStep]:
        """Every ground action, in name order."""
        return self._steps

    @cached_property
    def _steps(self) -> list[GroundStep]:
        out = []
        for a in self.actions:
            for values in itertools.product(*(objects_of(t) for _, t in a.params)):
                out.append(GroundStep(atom_text(a.name, values), a, tuple(zip((v for v, _ in a.params), values))))
        return sorted(out, key=lambda g: g.name)

    @cached_property
    def steps_by_name(self) -> dict[str, GroundStep]:
        return {g.name: g for g in self.ground()}

    def walk(self, rng: random.Random, state: frozenset[str], length: int) -> tuple[frozenset[str], list[str]]:
        """A random walk of at most ``length`` applicable actions: (last state, the action names)."""
        steps = self.ground()
        names = []
        for _ in range(length):
            options = [g for g in steps if g.applicable(state)]
            if not options:
                break
            g = rng.choice(options)
            state = g.apply(state)
            names.append(g.name)
        return state, names

    def cheapest(self, state: frozenset[str], goal, limit: int = 50_000) -> int | None:
        """The cheapest cost from ``state`` to a state where ``goal(state)`` holds
        (Dijkstra over the interpreted ground actions; ``None``: unreachable)."""
        import heapq

        steps = self.ground()
        unit = self.costs == "none"
        best = {state: 0}
        heap = [(0, sorted(state), state)]
        while heap:
            c, _, s = heapq.heappop(heap)
            if best[s] < c:
                continue
            if goal(s):
                return c
            for g in steps:
                if g.applicable(s):
                    t = g.apply(s)
                    c2 = c + (1 if unit else g.cost)
                    if c2 < best.get(t, c2 + 1):
                        best[t] = c2
                        heapq.heappush(heap, (c2, sorted(t), t))
            if len(best) > limit:
                raise RuntimeError("state space too large for the reference search")
        return None

    def replay(self, state: frozenset[str], plan: Iterable[str]) -> tuple[frozenset[str], int]:
        """The state after ``plan`` (each action checked applicable) and its cost."""
        table = self.steps_by_name
        cost = 0
        for name in plan:
            g = table[name]
            assert g.applicable(state), (name, sorted(state))
            state = g.apply(state)
            cost += g.cost if self.costs != "none" else 1
        return state, cost


def _term(rng: random.Random, params, type_name: str) -> str:
    """A variable of a compatible type, sometimes a constant of the domain."""
    candidates = [v for v, t in params if type_name in SUPERTYPES[t]]
    if not candidates or rng.random() < 0.2:
        return rng.choice(sorted(o for o, t in CONSTANTS.items() if type_name in SUPERTYPES[t]))
    return rng.choice(candidates)


def _atom(rng, params, fluent_only: bool):
    names = [p for p in PREDS if not (fluent_only and p in STATIC)]
    p = rng.choice(names)
    return ("atom", p, tuple(_term(rng, params, t) for t in PREDS[p]))


def _literal(rng, params, negative: float = 0.35):
    c = _atom(rng, params, False)
    return ("not", c) if rng.random() < negative else c


def _effect_literal(rng, params):
    _, p, terms = _atom(rng, params, True)
    return ("del" if rng.random() < 0.35 else "add", p, terms)


def _move(rng: random.Random):
    """A move-like action, ``(on ?x0 ?x1)`` becomes ``(on ?x0 ?x2)``: it gives
    the random domains plans of several steps."""
    params = (("?x0", rng.choice(["thing", "box"])), ("?x1", "place"), ("?x2", "place"))
    pre = [("atom", "on", ("?x0", "?x1"))]
    r = rng.random()
    if r < 0.4:
        pre.append(("atom", "adj", ("?x1", "?x2")))
    elif r < 0.8:
        pre.append(("not", ("eq", "?x1", "?x2")))
    pre += [_literal(rng, params, 0.5) for _ in range(rng.randint(0, 1))]
    eff = [("del", "on", ("?x0", "?x1")), ("add", "on", ("?x0", "?x2"))]
    eff += [_effect_literal(rng, params) for _ in range(rng.randint(0, 1))]
    return params, pre, eff


def generate(seed: int, costs: str = "mixed", conditional: bool = True, quantifiers: bool = True,
             zero_costs: bool = True) -> RandomDomain:
    """A random domain with 3-5 actions over :data:`PREDS`.  ``conditional``:
    conditional effects (which fast-downward-opt does not take); ``quantifiers``:
    existential preconditions and universal effects (which PddlModel's own
    grounding does not take); ``zero_costs``: "mixed" costs may be 0."""
    rng = random.Random(seed)
    features = set()
    actions = []
    for k in range(rng.randint(3, 5)):
        if rng.random() < 0.4:
            params, pre, eff = _move(rng)
            features.add("move")
        else:
            params = tuple(("?x%d" % i, rng.choice(["thing", "box", "place", "place", "object"]))
                           for i in range(rng.randint(0, 2)))
            pre = [_literal(rng, params, 0.5) for _ in range(rng.randint(0, 2))]
            eff = [_effect_literal(rng, params) for _ in range(rng.randint(1, 3))]
            if len(params) == 2 and rng.random() < 0.4:
                eq = ("eq", params[0][0], params[1][0])
                pre.append(("not", eq) if rng.random() < 0.7 else eq)
                features.add("equality")
        if params and rng.random() < 0.2:  # a parameter against a constant
            var, var_type = rng.choice(params)
            eq = ("eq", var, _term(rng, (), var_type))
            pre.append(("not", eq) if rng.random() < 0.7 else eq)
            features.add("equality")
        if rng.random() < 0.25:
            pre.append(("or", (_literal(rng, params), _literal(rng, params))))
            features.add("disjunction")
        if quantifiers and rng.random() < 0.25:
            var_type = rng.choice(["box", "thing", "place"])
            pre.append(("exists", "?e", var_type, _literal(rng, params + (("?e", var_type),), negative=0.2)))
            features.add("exists")
        if conditional and rng.random() < 0.4:
            eff.append(("when", _literal(rng, params), (_effect_literal(rng, params),)))
            features.add("conditional")
        if quantifiers and conditional and rng.random() < 0.15:
            eff.append(("forall", "?u", "box", (_effect_literal(rng, params + (("?u", "box"),)),)))
            features.add("forall")
        if costs == "mixed":
            cost = rng.randint(0 if zero_costs else 1, 4)
        else:
            cost = 1
        actions.append(Action("a%d" % k, params, tuple(pre), tuple(eff), cost))
    init = frozenset(a for a in FLUENT_ATOMS if rng.random() < 0.3) | frozenset(STATIC_INIT)
    return RandomDomain(tuple(actions), init, costs, frozenset(features))


# -- IPC-style instances (tests/data/ipc/<name>) -------------------------------------------------

LOGISTICS = """(define (domain logistics)
 (:requirements :strips :typing :equality)
 (:types truck airplane - vehicle package vehicle - physobj
         airport location - place city place physobj - object)
 (:predicates (in-city ?loc - place ?city - city) (at ?obj - physobj ?loc - place)
              (in ?pkg - package ?veh - vehicle))
 (:action load-truck :parameters (?pkg - package ?truck - truck ?loc - place)
  :precondition (and (at ?truck ?loc) (at ?pkg ?loc))
  :effect (and (not (at ?pkg ?loc)) (in ?pkg ?truck)))
 (:action load-airplane :parameters (?pkg - package ?airplane - airplane ?loc - airport)
  :precondition (and (at ?pkg ?loc) (at ?airplane ?loc))
  :effect (and (not (at ?pkg ?loc)) (in ?pkg ?airplane)))
 (:action unload-truck :parameters (?pkg - package ?truck - truck ?loc - place)
  :precondition (and (at ?truck ?loc) (in ?pkg ?truck))
  :effect (and (not (in ?pkg ?truck)) (at ?pkg ?loc)))
 (:action unload-airplane :parameters (?pkg - package ?airplane - airplane ?loc - airport)
  :precondition (and (in ?pkg ?airplane) (at ?airplane ?loc))
  :effect (and (not (in ?pkg ?airplane)) (at ?pkg ?loc)))
 (:action drive-truck :parameters (?truck - truck ?loc-from - place ?loc-to - place ?city - city)
  :precondition (and (at ?truck ?loc-from) (in-city ?loc-from ?city) (in-city ?loc-to ?city)
                     (not (= ?loc-from ?loc-to)))
  :effect (and (not (at ?truck ?loc-from)) (at ?truck ?loc-to)))
 (:action fly-airplane :parameters (?airplane - airplane ?loc-from - airport ?loc-to - airport)
  :precondition (and (at ?airplane ?loc-from) (not (= ?loc-from ?loc-to)))
  :effect (and (not (at ?airplane ?loc-from)) (at ?airplane ?loc-to))))
"""

BLOCKS = """(define (domain blocks)
 (:requirements :strips :typing)
 (:types block)
 (:predicates (on ?x - block ?y - block) (ontable ?x - block) (clear ?x - block)
              (handempty) (holding ?x - block))
 (:action pick-up :parameters (?x - block)
  :precondition (and (clear ?x) (ontable ?x) (handempty))
  :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))
 (:action put-down :parameters (?x - block)
  :precondition (holding ?x)
  :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)))
 (:action stack :parameters (?x - block ?y - block)
  :precondition (and (holding ?x) (clear ?y))
  :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)))
 (:action unstack :parameters (?x - block ?y - block)
  :precondition (and (on ?x ?y) (clear ?x) (handempty))
  :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty)) (not (on ?x ?y)))))
"""

KEYGRID = """(define (domain keygrid)
 (:requirements :strips :typing :negative-preconditions :action-costs)
 (:types cell - object key - item item - object)
 (:predicates (at ?c - cell) (adj ?a - cell ?b - cell) (locked ?c - cell) (key-at ?k - key ?c - cell)
              (has ?k - key) (opens ?k - key ?c - cell) (gem-at ?c - cell) (got-gem ?c - cell))
 (:functions (total-cost) - number)
 (:action move :parameters (?a - cell ?b - cell)
  :precondition (and (at ?a) (adj ?a ?b) (not (locked ?b)))
  :effect (and (not (at ?a)) (at ?b) (increase (total-cost) 1)))
 (:action unlock :parameters (?a - cell ?b - cell ?k - key)
  :precondition (and (at ?a) (adj ?a ?b) (locked ?b) (has ?k) (opens ?k ?b))
  :effect (and (not (locked ?b)) (increase (total-cost) 3)))
 (:action pick :parameters (?c - cell ?k - key)
  :precondition (and (at ?c) (key-at ?k ?c))
  :effect (and (not (key-at ?k ?c)) (has ?k) (increase (total-cost) 2)))
 (:action grab :parameters (?c - cell)
  :precondition (and (at ?c) (gem-at ?c))
  :effect (and (not (gem-at ?c)) (got-gem ?c) (increase (total-cost) 1))))
"""


def _and(atoms: Iterable[str]) -> str:
    atoms = list(atoms)
    return atoms[0] if len(atoms) == 1 else "(and %s)" % " ".join(atoms)


def _logistics():
    cities = ["c1", "c2"]
    locs = {c: ["%s-a" % c, "%s-l1" % c] for c in cities}
    init = ["(in-city %s %s)" % (l, c) for c in cities for l in locs[c]]
    init += ["(at t1 c1-l1)", "(at t2 c2-l1)", "(at a1 c1-a)", "(at p1 c1-l1)", "(at p2 c2-l1)"]
    objects = "t1 t2 - truck a1 - airplane p1 p2 - package c1 c2 - city c1-a c2-a - airport c1-l1 c2-l1 - location"
    goals = [["(at p1 c2-l1)"], ["(at p2 c1-l1)"], ["(at p1 c2-a)", "(at p2 c2-a)"]]
    problem = "(define (problem log1) (:domain logistics)\n (:objects %s)\n (:init %s)\n (:goal %s))\n" % (
        objects, " ".join(init), _and(goals[0]))
    # an optimal plan for goals[0] is load-truck(p1,t1,c1-l1) drive-truck(t1,c1-l1,c1-a,c1)
    # unload-truck(p1,t1,c1-a) load-airplane(p1,a1,c1-a) fly-airplane(a1,c1-a,c2-a)
    # unload-airplane(p1,a1,c2-a) drive-truck(t2,c2-l1,c2-a,c2) load-truck(p1,t2,c2-a)
    # drive-truck(t2,c2-a,c2-l1,c2) unload-truck(p1,t2,c2-l1): observed with gaps
    observations = ["; gapped: every other action of an optimal plan",
                    "(load-truck p1 t1 c1-l1)", "(unload-truck p1 t1 c1-a)",
                    "(fly-airplane a1 c1-a c2-a)", "(load-truck p1 t2 c2-a)"]
    return LOGISTICS, problem, goals, observations


def _blocks():
    b = ["b%d" % i for i in range(1, 6)]
    init = ["(handempty)", "(ontable b1)", "(on b2 b1)", "(clear b2)", "(ontable b3)", "(on b4 b3)",
            "(clear b4)", "(ontable b5)", "(clear b5)"]
    goals = [["(on b1 b4)", "(on b4 b5)"], ["(on b3 b2)"], ["(on b5 b1)", "(ontable b4)"]]
    problem = "(define (problem bw5) (:domain blocks)\n (:objects %s - block)\n (:init %s)\n (:goal %s))\n" % (
        " ".join(b), " ".join(init), _and(goals[0]))
    # optimal: unstack(b4,b3) stack(b4,b5) unstack(b2,b1) put-down(b2) pick-up(b1) stack(b1,b4)
    observations = ["(unstack b4 b3)", "(unstack b2 b1)", "(pick-up b1)"]
    return BLOCKS, problem, goals, observations


def _keygrid(n: int = 4):
    cells = ["x%dy%d" % (i, j) for i in range(n) for j in range(n)]
    init = ["(at x0y0)", "(= (total-cost) 0)"]
    for i in range(n):
        for j in range(n):
            for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                a, b = i + di, j + dj
                if 0 <= a < n and 0 <= b < n:
                    init.append("(adj x%dy%d x%dy%d)" % (i, j, a, b))
    locked = {"x3y3": "k1", "x0y3": "k2"}
    for c, k in locked.items():
        init += ["(locked %s)" % c, "(opens %s %s)" % (k, c)]
    init += ["(key-at k1 x2y0)", "(key-at k2 x1y2)"]
    gems = ["x3y3", "x0y3", "x3y0"]
    init += ["(gem-at %s)" % g for g in gems]
    goals = [["(got-gem x3y3)"], ["(got-gem x0y3)"], ["(got-gem x3y0)", "(at x0y0)"]]
    problem = ("(define (problem kg) (:domain keygrid)\n (:objects %s - cell k1 k2 - key)\n (:init %s)\n"
               " (:goal %s)\n (:metric minimize (total-cost)))\n" % (" ".join(cells), " ".join(init), _and(goals[0])))
    # towards x3y3: via x2y0 for key k1, then up the right side and unlock x3y3
    observations = ["(move x0y0 x1y0)", "(pick x2y0 k1)", "(move x3y1 x3y2)", "(unlock x3y2 x3y3 k1)"]
    return KEYGRID, problem, goals, observations


IPC = {"logistics": _logistics, "blocks": _blocks, "keygrid": _keygrid}
IPC_DIR = Path(__file__).resolve().parent / "data" / "ipc"


def write_ipc_instances(out: Path = IPC_DIR) -> None:
    """Write <out>/<name>/{domain,problem}.pddl, goals.txt (the true goal first), observations.txt."""
    for name, make in IPC.items():
        domain, problem, goals, observations = make()
        d = out / name
        d.mkdir(parents=True, exist_ok=True)
        (d / "domain.pddl").write_text(domain)
        (d / "problem.pddl").write_text(problem)
        (d / "goals.txt").write_text("".join(_and(g) + "\n" for g in goals))
        (d / "observations.txt").write_text("".join(o + "\n" for o in observations))


# -- hand-made domains --------------------------------------------------------------------------

ISSUE_12_DOMAIN = """(define (domain boxes)
 (:requirements :strips :typing)
 (:types thing - object box - thing)
 (:predicates (held ?t - thing) (opened ?b - box))
 (:action pick :parameters (?t - thing) :precondition (not (held ?t)) :effect (held ?t))
 (:action open :parameters (?b - box) :precondition (held ?b) :effect (opened ?b)))
"""
ISSUE_12_PROBLEM = """(define (problem p) (:domain boxes)
 (:objects t1 - thing b1 - box)
 (:init)
 (:goal (opened b1)))
"""


def switches_domain(n: int) -> tuple[str, str]:
    """``n`` independent switches and a parity bit ``(odd)`` (the number of
    switches on, mod 2).  ``(done)`` needs every switch on and ``(odd)``: relaxed
    reachable, but reachable only when ``n`` is odd (the plan: n switch-ons and
    finish); with ``n`` even, proving it unreachable means visiting all 2^n states."""
    domain = """(define (domain switches)
 (:requirements :strips :typing :negative-preconditions)
 (:types switch)
 (:constants %s - switch)
 (:predicates (on ?s - switch) (odd) (done))
 (:action on-even :parameters (?s - switch) :precondition (and (not (on ?s)) (not (odd))) :effect (and (on ?s) (odd)))
 (:action on-odd :parameters (?s - switch) :precondition (and (not (on ?s)) (odd)) :effect (and (on ?s) (not (odd))))
 (:action off-even :parameters (?s - switch) :precondition (and (on ?s) (not (odd))) :effect (and (not (on ?s)) (odd)))
 (:action off-odd :parameters (?s - switch) :precondition (and (on ?s) (odd)) :effect (and (not (on ?s)) (not (odd))))
 (:action finish :parameters () :precondition (and (odd) %s) :effect (done)))
""" % (" ".join("s%d" % i for i in range(n)), " ".join("(on s%d)" % i for i in range(n)))
    problem = """(define (problem board) (:domain switches)
 (:init)
 (:goal (done)))
"""
    return domain, problem


if __name__ == "__main__":
    write_ipc_instances(Path(sys.argv[1]) if len(sys.argv) > 1 else IPC_DIR)
