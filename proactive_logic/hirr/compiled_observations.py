"""Ramírez & Geffner's compilation of observations, written for Fast Downward:
the fallback of a cost-difference search that outgrows its node budget.

One job: a grounded task, a state, a goal and an ordered observation
sequence O = o_1 ... o_m become a task in Fast Downward's translator output
format (SAS+) whose cheapest plan costs c(G, O) (goal ``k_m``) or
c(G, not O) (goal ``not k_m``); Fast Downward's search binary answers it in a
private temporary directory: A* with LM-cut for a cheapest plan (or a lower
bound when cut short), greedy best-first search with FF for a plan fast.  The task is ground
already: written as PDDL, Fast Downward's translator took 8–27 s to ground
it again (depots, 5,716 actions) where its search took 0.1 s.

The compilation is the in-process search's own (:mod:`.search`): a counter
``k_0 ... k_m`` (one true at a time, ``k_0`` at the start); a ground action
named o_i, executed while the counter is at i-1, advances it (whenever it
can: a plan embeds O exactly when the counter reaches m).  Each such action
becomes one copy per observation it can explain (precondition ``k_(i-1)``,
effect ``not k_(i-1)``, ``k_i``) and one copy for the other counter values
(precondition ``not k_(i-1)`` for each).  Atoms are variables ``f<index>``
and actions ``a<index>...``: the plan is read back by index and priced by
the task's own costs.  Conditional effects are not compiled (LM-cut takes
none): the caller checks ``task.conditional`` first.
"""

from __future__ import annotations

import functools
import importlib.util
import os
import re
import signal
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Iterable, Sequence

from .grounded import GroundTask, PlanAnswer
from ..vocabulary import PlanStatus

# Fast Downward's driver exit codes (driver/returncodes.py); A* stops at its first, optimal, plan
SOLVED = (0,)
UNSOLVABLE = (10, 11)  # proved by the translator or by the search
OUT_OF_TIME = (12, 21, 23)  # 12: the search's own max_time reached (an incomplete search that stopped)


def write(task: GroundTask, start: list[int], goal: tuple[list[int], list[int]],
          obs_ids: tuple[frozenset[int], ...], must: bool, directory: Path) -> tuple[Path, dict[str, int]]:
    """The compiled task in Fast Downward's translator output format (SAS+, version
    3: one binary variable per atom, value 0 true, 1 false; then ``k_0 ... k_m``),
    so that only its search runs; and the cost of each compiled action by name."""
    n, m = len(task.atoms), len(obs_ids)
    lines = ["begin_version", "3", "end_version", "begin_metric", "1", "end_metric", str(n + m + 1)]
    for v in range(n + m + 1):
        name = f"f{v}" if v < n else f"k{v - n}"
        lines += ["begin_variable", f"var{v}", "-1", "2", f"Atom {name}()", f"NegatedAtom {name}()", "end_variable"]
    true = set(start) | {n}  # k_0
    lines += ["0", "begin_state", *("0" if v in true else "1" for v in range(n + m + 1)), "end_state"]
    target = [(i, 0) for i in goal[0]] + [(i, 1) for i in goal[1]] + [(n + m, 0 if must else 1)]
    lines += ["begin_goal", str(len(target)), *(f"{v} {x}" for v, x in target), "end_goal"]
    operators, costs = [], {}
    for q, op in enumerate(task.actions):
        need = {i: 0 for i in op.pre_pos_atoms} | {i: 1 for i in op.pre_neg_atoms}
        post: dict[int, int] = {}
        for e in op.effects:  # unconditional (the caller checked): deletes, then adds
            post.update({i: 1 for i in e.delete_atoms})
        for e in op.effects:
            post.update({i: 0 for i in e.add_atoms})
        post = {i: x for i, x in post.items() if need.get(i) != x}
        explains = [i for i in range(m) if q in obs_ids[i]]
        copies = [(f"a{q}k{i}", {n + i: 0}, {n + i: 1, n + i + 1: 0}) for i in explains]
        copies.append((f"a{q}", {n + i: 1 for i in explains}, {}))
        for name, also_need, also_post in copies:
            pre, eff = need | also_need, post | also_post
            if not eff:
                continue  # changes nothing, so no cheapest plan needs it (and the format wants an effect)
            costs[name] = op.cost
            prevail = [(v, x) for v, x in sorted(pre.items()) if v not in eff]
            effects = [(v, pre.get(v, -1), x) for v, x in sorted(eff.items())]
            operators += ["begin_operator", name, str(len(prevail)), *(f"{v} {x}" for v, x in prevail),
                          str(len(effects)), *(f"0 {v} {p} {x}" for v, p, x in effects), str(op.cost), "end_operator"]
    lines += [str(operators.count("begin_operator")), *operators, "0"]  # the operators, no axioms
    path = directory / "compiled.sas"
    path.write_text("\n".join(lines) + "\n")
    return path, costs


def kill_group(process: subprocess.Popen | None) -> None:
    """Kill a planner started in a session of its own: the driver and every process
    it started (Fast Downward's translator and search), then reap it."""
    if process is None:
        return
    try:
        os.killpg(process.pid, signal.SIGKILL)  # the group outlives a driver that has already ended
    except (ProcessLookupError, PermissionError):
        if process.poll() is None:
            process.kill()
    process.wait()
    for stream in (process.stdout, process.stderr):
        if stream is not None:
            stream.close()


OPTIMAL = "astar(lmcut(){limit})"
"""A* with LM-cut: a plan it finds is a cheapest one; cut by its time limit,
the last f-layer it reached is a lower bound (LM-cut is admissible, so no
plan is cheaper than an f value A* takes from its open list)."""
SATISFICING = "lazy_greedy([ff()], preferred=[ff()]{limit})"
"""Greedy best-first search with the FF heuristic: a plan fast, an upper bound only."""
KILL_MARGIN = 0.5
"""Seconds past a run's own ``max_time`` after which it is killed (its search
checks the limit; reading the task and writing the plan are outside it)."""
_F_LAYER = re.compile(r"^\[t=[^\]]*\] f = (\d+)|^f = (\d+)", re.M)
_INITIAL_H = re.compile(r"Initial heuristic value for lmcut: (\d+)")


@functools.lru_cache(maxsize=1)
def downward_binary() -> Path:
    """Fast Downward's search binary as up-fast-downward installs it (its driver
    only passes a translated task to it on standard input).  Found without
    importing up-fast-downward, whose import loads unified-planning's engines
    (3-4 s)."""
    spec = importlib.util.find_spec("up_fast_downward")
    roots = list(spec.submodule_search_locations or ()) if spec is not None else []
    for root in roots:
        for name in ("downward", "downward.exe"):
            candidate = Path(root) / "downward" / "builds" / "release" / "bin" / name
            if candidate.is_file():
                return candidate
    raise RuntimeError("Fast Downward's search binary is not installed (up-fast-downward's "
                       "downward/builds/release/bin)")


def solve(task: GroundTask, start: list[int], goal: tuple[list[int], list[int]],
          obs_ids: tuple[frozenset[int], ...], must: bool, timeout: float, directory: Path,
          search: str = OPTIMAL) -> PlanAnswer:
    """c(G, O) (``must``) or c(G, not O) by Fast Downward's search on the compiled
    task, run in ``directory`` (the caller's private one): with :data:`OPTIMAL`
    a cheapest plan (``solved``) or, cut by ``timeout``, ``budget`` with the
    lower bound reached; with :data:`SATISFICING` a plan is ``budget`` with
    its cost as ``upper``.  Raises ``RuntimeError`` when Fast Downward fails."""
    t0 = time.perf_counter()
    sas, costs = write(task, start, goal, obs_ids, must, directory)
    plan_file = directory / "plan"
    limit = max(timeout, 0.01)
    command = [str(downward_binary()), "--search", search.format(limit=f", max_time={limit:.2f}"),
               "--internal-plan-file", str(plan_file)]
    with sas.open("rb") as given:
        process = subprocess.Popen(command, cwd=directory, stdin=given, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True, start_new_session=True)
        try:
            out, err = process.communicate(timeout=limit + KILL_MARGIN)  # its own limit first, ours as the last word
        except subprocess.TimeoutExpired:
            kill_group(process)
            return PlanAnswer(PlanStatus.BUDGET, None, None, 0, time.perf_counter() - t0)
        except BaseException:  # Ctrl-C or SIGTERM: stop Fast Downward too
            kill_group(process)
            raise
    seconds = time.perf_counter() - t0
    if process.returncode in UNSOLVABLE:
        return PlanAnswer(PlanStatus.UNSOLVABLE, None, None, 0, seconds)
    if process.returncode in OUT_OF_TIME:
        return PlanAnswer(PlanStatus.BUDGET, None, None, 0, seconds, _lower_bound(out) if search == OPTIMAL else None)
    if process.returncode not in SOLVED or not plan_file.is_file():
        last = next((line for line in reversed((err + out).splitlines()) if line.strip()), "")
        raise RuntimeError(f"Fast Downward exited with {process.returncode}" + (f": {last.strip()}" if last else ""))
    names = re.findall(r"^\((\S+?)\s*\)", plan_file.read_text(), re.M)
    plan = tuple(task.actions[int(re.match(r"a(\d+)", n).group(1))].name for n in names)
    cost = sum(costs[n] for n in names)
    if search == OPTIMAL:
        return PlanAnswer(PlanStatus.SOLVED, cost, plan, 0, seconds)
    return PlanAnswer(PlanStatus.BUDGET, None, plan, 0, seconds, None, cost)


def _lower_bound(output: str) -> int | None:
    """The last f-layer A* reported, else LM-cut's value of the initial state."""
    layers = [int(a or b) for a, b in _F_LAYER.findall(output)]
    if layers:
        return layers[-1]
    found = _INITIAL_H.search(output)
    return int(found.group(1)) if found else None


def solve_query(task: GroundTask, state: Iterable[str], goal_pos: Iterable[str], goal_neg: Iterable[str],
                observations: Sequence[str], must: bool, timeout: float, search: str = OPTIMAL) -> PlanAnswer:
    """:func:`solve` for a query in the in-process search's terms (atoms and
    action names), in a private temporary directory; the cases the search
    decides without a plan (a goal with p and not p, an observation no
    action produces) answered here."""
    state = frozenset(state)
    goal = task.goal_indices(goal_pos, goal_neg, state)
    obs_ids = task.observed_ops(observations)
    if goal is None or set(goal[0]) & set(goal[1]):
        return PlanAnswer(PlanStatus.UNSOLVABLE, None, None, 0, 0.0)
    if must and not all(obs_ids):
        return PlanAnswer(PlanStatus.UNSOLVABLE, None, None, 0, 0.0)  # an observation no action produces is never embedded
    if not must and not obs_ids:
        return PlanAnswer(PlanStatus.UNSOLVABLE, None, None, 0, 0.0)  # every plan embeds the empty sequence
    if not must and not all(obs_ids):
        obs_ids, must = (), True  # no plan embeds them: c(G, not O) = c(G)
    goal = (sorted(set(goal[0])), sorted(set(goal[1])))
    with tempfile.TemporaryDirectory(prefix="proactive-planner-") as here:
        return solve(task, task.state_indices(state), goal, obs_ids, must, timeout, Path(here), search)
