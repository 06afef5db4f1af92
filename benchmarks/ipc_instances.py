"""IPC-style plan-recognition instances for ``benchmarks/planning.py``.

Each instance is a directory with ``domain.pddl``, ``problem.pddl`` and
``goals.txt`` (candidate goals, one ``(and ...)`` per line, in the format of
``proactive recognize --goals``); :func:`write_observations` adds
``obs-30.txt``, ``obs-50.txt``, ``obs-70.txt``: gapped, ordered subsequences
(30/50/70 % of the actions) of an optimal plan for the true goal, one ground
action per line (``proactive recognize --observations``).

    logistics   type hierarchy (truck airplane - vehicle - physobj), =, unit costs
    blocks      7 blocks, unit costs
    gripper     domain constants used in the actions, non-unit constant costs
    keygrid     type hierarchy (key - item), negative preconditions, non-unit costs
    robots      20x20 grid, 70 robots: about 10^5 ground actions, costs 1 or 3

The true goal is *not* always the first line (``Instance.true_goal`` says
which), so a recogniser that favours the first goal on ties is not rewarded.
Adapted from a prototype (proto12/ipc/generate.py).  Everything is written
under the directory given (a temporary one in the benchmark), never into the
repository.

    python benchmarks/ipc_instances.py OUTDIR [--small]
"""

from __future__ import annotations

import random
import sys
from dataclasses import dataclass, field
from pathlib import Path

PERCENTS = (30, 50, 70)


@dataclass
class Instance:
    name: str
    directory: Path
    goals: list[list[str]]            # each a list of PDDL atoms "(at p1 c2-l2)"
    true_goal: int                    # index into goals
    features: str
    big: bool = False
    observations: dict[int, Path] = field(default_factory=dict)   # percent -> file
    plan: tuple[str, ...] = ()       # the optimal plan the observations come from
    plan_cost: int | None = None

    @property
    def domain(self) -> Path:
        return self.directory / "domain.pddl"

    @property
    def problem(self) -> Path:
        return self.directory / "problem.pddl"

    @property
    def goals_file(self) -> Path:
        return self.directory / "goals.txt"

    def goal_line(self, index: int) -> str:
        return "(and %s)" % " ".join(self.goals[index])


def _atom(p, *args):
    return "(%s%s)" % (p, "".join(" " + a for a in args))


def _write(out: Path, name: str, domain: str, problem: str, goals: list[list[str]], true_goal: int,
           features: str, big: bool = False) -> Instance:
    d = out / name
    d.mkdir(parents=True, exist_ok=True)
    (d / "domain.pddl").write_text(domain)
    (d / "problem.pddl").write_text(problem)
    inst = Instance(name, d, goals, true_goal, features, big)
    (d / "goals.txt").write_text("".join(inst.goal_line(i) + "\n" for i in range(len(goals))))
    return inst


def _problem(name: str, domain: str, objects: str, init: list[str], goal: list[str], metric: bool) -> str:
    return ("(define (problem %s) (:domain %s)\n (:objects %s)\n (:init\n  %s)\n (:goal (and %s))%s)\n"
            % (name, domain, objects, "\n  ".join(init), " ".join(goal),
               "\n (:metric minimize (total-cost))" if metric else ""))


# ---------------------------------------------------------------- logistics
LOGISTICS = (Path(__file__).resolve().parent.parent / "tests" / "data" / "ipc" / "logistics" / "domain.pddl").read_text()
"""The logistics domain of the tests' instances (one copy of its text)."""


def logistics(out: Path) -> Instance:
    cities = ["c1", "c2"]
    locs = {c: ["%s-a" % c, "%s-l1" % c, "%s-l2" % c] for c in cities}
    packages = ["p1", "p2", "p3"]
    init = [_atom("in-city", loc, c) for c in cities for loc in locs[c]]
    init += [_atom("at", "t1", "c1-l1"), _atom("at", "t2", "c2-l1"), _atom("at", "a1", "c1-a")]
    start = {"p1": "c1-l2", "p2": "c1-l1", "p3": "c2-l2"}
    init += [_atom("at", p, loc) for p, loc in start.items()]
    objects = ("t1 t2 - truck a1 - airplane %s - package c1 c2 - city c1-a c2-a - airport %s - location"
               % (" ".join(packages), " ".join(loc for c in cities for loc in locs[c][1:])))
    goals = [["(at p1 c2-a)", "(at p3 c1-l2)"], ["(at p1 c2-l2)", "(at p2 c2-l1)"],
             ["(at p2 c1-l2)", "(at p3 c1-a)"]]
    true_goal = 1
    prob = _problem("log1", "logistics", objects, init, goals[true_goal], False)
    return _write(out, "logistics", LOGISTICS, prob, goals, true_goal, "type hierarchy, =, unit costs")


# ---------------------------------------------------------------- blocks
BLOCKS = (Path(__file__).resolve().parent.parent / "tests" / "data" / "ipc" / "blocks" / "domain.pddl").read_text()
"""The blocks-world domain of the tests' instances (one copy of its text)."""


def blocks(out: Path) -> Instance:
    b = ["b%d" % i for i in range(1, 8)]
    init = ["(handempty)", "(ontable b1)", "(on b2 b1)", "(on b3 b2)", "(clear b3)",
            "(ontable b4)", "(on b5 b4)", "(clear b5)", "(ontable b6)", "(on b7 b6)", "(clear b7)"]
    goals = [["(on b1 b5)", "(on b5 b7)", "(on b2 b3)"], ["(on b3 b1)", "(on b4 b2)"],
             ["(on b6 b3)", "(on b7 b4)", "(ontable b1)"]]
    true_goal = 0
    prob = _problem("bw7", "blocks", "%s - block" % " ".join(b), init, goals[true_goal], False)
    return _write(out, "blocks", BLOCKS, prob, goals, true_goal, "unit costs")


# ---------------------------------------------------------------- gripper with constants
GRIPPER = """(define (domain gripper-constants)
 (:requirements :strips :typing :negative-preconditions :action-costs)
 (:types room ball gripper - object heavy - ball)
 (:constants rooma roomb - room left right - gripper)
 (:predicates (at-robby ?r - room) (at ?b - ball ?r - room) (free ?g - gripper)
              (carry ?b - ball ?g - gripper))
 (:functions (total-cost) - number)
 (:action move :parameters (?from - room ?to - room)
  :precondition (and (at-robby ?from) (not (at-robby ?to)))
  :effect (and (not (at-robby ?from)) (at-robby ?to) (increase (total-cost) 3)))
 (:action go-home :parameters (?r - room)
  :precondition (and (at-robby ?r) (not (at-robby rooma)))
  :effect (and (not (at-robby ?r)) (at-robby rooma) (increase (total-cost) 1)))
 (:action pick :parameters (?b - ball ?r - room ?g - gripper)
  :precondition (and (at ?b ?r) (at-robby ?r) (free ?g))
  :effect (and (carry ?b ?g) (not (at ?b ?r)) (not (free ?g)) (increase (total-cost) 1)))
 (:action lift-heavy :parameters (?b - heavy ?r - room)
  :precondition (and (at ?b ?r) (at-robby ?r) (free left) (free right))
  :effect (and (carry ?b left) (not (at ?b ?r)) (not (free left)) (not (free right)) (increase (total-cost) 2)))
 (:action drop :parameters (?b - ball ?r - room ?g - gripper)
  :precondition (and (carry ?b ?g) (at-robby ?r))
  :effect (and (at ?b ?r) (free ?g) (not (carry ?b ?g)) (increase (total-cost) 1)))
 (:action drop-heavy :parameters (?b - heavy ?r - room)
  :precondition (and (carry ?b left) (at-robby ?r) (not (free right)))
  :effect (and (at ?b ?r) (free left) (free right) (not (carry ?b left)) (increase (total-cost) 1)))
 (:action pass :parameters (?b - ball)
  :precondition (and (carry ?b left) (free right))
  :effect (and (carry ?b right) (free left) (not (carry ?b left)) (not (free right)) (increase (total-cost) 2))))
"""


def gripper(out: Path) -> Instance:
    # two rooms are domain constants, the third an object of the problem
    balls = ["b%d" % i for i in range(1, 6)]
    init = ["(= (total-cost) 0)", "(at-robby rooma)", "(free left)", "(free right)"]
    init += ["(at b1 rooma)", "(at b2 rooma)", "(at b3 roomb)", "(at b4 roomc)", "(at h1 rooma)", "(at b5 roomb)"]
    goals = [["(at b1 roomb)", "(at h1 roomc)"], ["(at b3 rooma)", "(at b2 roomc)", "(carry b4 right)"],
             ["(at b1 roomc)", "(at b5 rooma)"]]
    true_goal = 1
    objects = "roomc - room %s - ball h1 - heavy" % " ".join(balls)
    prob = _problem("grip", "gripper-constants", objects, init, goals[true_goal], True)
    return _write(out, "gripper", GRIPPER, prob, goals, true_goal, "domain constants, subtype, non-unit costs")


# ---------------------------------------------------------------- keygrid
KEYGRID = (Path(__file__).resolve().parent.parent / "tests" / "data" / "ipc" / "keygrid" / "domain.pddl").read_text()
"""The keygrid domain of the tests' instances (one copy of its text)."""


def _grid_adjacent(n: int):
    for i in range(n):
        for j in range(n):
            for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                a, b = i + di, j + dj
                if 0 <= a < n and 0 <= b < n:
                    yield i, j, a, b


def keygrid(out: Path, n: int = 7) -> Instance:
    cells = ["x%dy%d" % (i, j) for i in range(n) for j in range(n)]
    init = ["(at x0y0)", "(= (total-cost) 0)"]
    init += ["(adj x%dy%d x%dy%d)" % t for t in _grid_adjacent(n)]
    locked = {"x3y3": "k1", "x6y6": "k2", "x0y6": "k1"}
    for c, k in locked.items():
        init += ["(locked %s)" % c, "(opens %s %s)" % (k, c)]
    init += ["(key-at k1 x2y5)", "(key-at k2 x5y1)"]
    init += ["(gem-at %s)" % g for g in ("x3y3", "x6y6", "x0y6", "x6y0")]
    goals = [["(got-gem x0y6)", "(at x6y0)"], ["(got-gem x6y0)", "(has k2)", "(at x0y0)"],
             ["(got-gem x6y6)", "(got-gem x3y3)"]]
    true_goal = 2
    prob = _problem("kg", "keygrid", "%s - cell k1 k2 - key" % " ".join(cells), init, goals[true_goal], True)
    return _write(out, "keygrid", KEYGRID, prob, goals, true_goal, "type hierarchy, negative preconditions, non-unit costs")


# ---------------------------------------------------------------- robots (big)
ROBOTS = """(define (domain robots)
 (:requirements :strips :typing :negative-preconditions :action-costs)
 (:types robot - agent agent cell - object)
 (:predicates (at ?r - robot ?c - cell) (adj ?a - cell ?b - cell) (wall ?c - cell) (rough ?c - cell)
              (visited ?r - robot ?c - cell))
 (:functions (total-cost) - number)
 (:action move :parameters (?r - robot ?a - cell ?b - cell)
  :precondition (and (at ?r ?a) (adj ?a ?b) (not (wall ?b)) (not (rough ?b)))
  :effect (and (not (at ?r ?a)) (at ?r ?b) (visited ?r ?b) (increase (total-cost) 1)))
 (:action move-rough :parameters (?r - robot ?a - cell ?b - cell)
  :precondition (and (at ?r ?a) (adj ?a ?b) (not (wall ?b)) (rough ?b))
  :effect (and (not (at ?r ?a)) (at ?r ?b) (visited ?r ?b) (increase (total-cost) 3))))
"""


def robots(out: Path, n: int = 20, k: int = 70, seed: int = 12) -> Instance:
    """Costs 1 or 3 by the kind of cell entered (the package's PDDL reader
    takes no numeric fluents, so no (dist ?a ?b))."""
    rng = random.Random(seed)
    cells = ["c%d_%d" % (i, j) for i in range(n) for j in range(n)]
    init = ["(= (total-cost) 0)"]
    init += ["(adj c%d_%d c%d_%d)" % t for t in _grid_adjacent(n)]
    walls = {"c%d_%d" % (i, n // 2) for i in range(n) if i % 9}
    init += ["(wall %s)" % w for w in sorted(walls)]
    rough = {"c%d_%d" % (i, j) for i in range(n) for j in range(n) if (i * 7 + j * 3) % 5 == 0} - walls
    init += ["(rough %s)" % c for c in sorted(rough)]
    rs = ["r%d" % i for i in range(k)]
    for r in rs:
        init.append("(at %s c%d_%d)" % (r, rng.randrange(n), rng.randrange(n // 2)))
    # every candidate goal is about r0, the robot observed: a goal about
    # another robot makes c(G, O) a search over both robots' positions
    goals = [["(at r0 c%d_%d)" % (3, n - 2)], ["(at r0 c%d_%d)" % (n - 5, n - 3)],
             ["(visited r0 c%d_%d)" % (n // 3, n - 6)]]
    true_goal = 1
    prob = _problem("rb", "robots", "%s - robot %s - cell" % (" ".join(rs), " ".join(cells)), init,
                    goals[true_goal], True)
    return _write(out, "robots", ROBOTS, prob, goals, true_goal,
                  "type hierarchy, non-unit costs, ~10^5 ground actions", big=True)


GENERATORS = {"logistics": logistics, "blocks": blocks, "gripper": gripper, "keygrid": keygrid, "robots": robots}


def generate(out: Path, small_only: bool = False) -> list[Instance]:
    """Write every instance under ``out`` (the big one unless ``small_only``)."""
    out = Path(out)
    made = [make(out) for make in GENERATORS.values()]
    return [i for i in made if not (small_only and i.big)]


def gapped(plan: tuple[str, ...], percent: int, rng: random.Random) -> list[str]:
    """An ordered subsequence of ``plan`` with ``percent`` % of its actions (at least one), with gaps."""
    if not plan:
        return []
    k = max(1, round(len(plan) * percent / 100))
    return [plan[i] for i in sorted(rng.sample(range(len(plan)), k))]


def write_observations(inst: Instance, plan: tuple[str, ...], cost: int | None, seed: int = 3) -> None:
    """``obs-P.txt`` for P in PERCENTS, from ``plan`` (an optimal plan for the true goal)."""
    rng = random.Random(f"{inst.name}-{seed}")
    inst.plan, inst.plan_cost = tuple(plan), cost
    for pct in PERCENTS:
        path = inst.directory / f"obs-{pct}.txt"
        path.write_text("".join(a + "\n" for a in gapped(inst.plan, pct, rng)))
        inst.observations[pct] = path


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for inst in generate(Path(sys.argv[1]), "--small" in sys.argv):
        print(inst.name, inst.directory, inst.features)
