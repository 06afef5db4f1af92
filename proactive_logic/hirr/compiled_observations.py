"""Ramírez & Geffner's compilation of observations, written as PDDL for Fast
Downward: the fallback of a cost-difference search that outgrows its node
budget.

One job: a grounded task, a state, a goal and an ordered observation
sequence O = o_1 ... o_m become a propositional PDDL domain and problem
whose cheapest plan costs c(G, O) (goal ``k_m``) or c(G, not O) (goal
``not k_m``); ``fast-downward-opt``'s search (A* with LM-cut) answers it in
a private temporary directory.

The compilation is the in-process search's own (:mod:`.search`): a counter
``k_0 ... k_m`` (one true at a time, ``k_0`` at the start); a ground action
named o_i, executed while the counter is at i-1, advances it (whenever it
can: a plan embeds O exactly when the counter reaches m).  Each such action
becomes one copy per observation it can explain (precondition ``k_(i-1)``,
effect ``not k_(i-1)``, ``k_i``) and one copy for the other counter values
(precondition ``not k_(i-1)`` for each).  Atoms are ``(f<index>)`` and
actions ``(a<index>...)``: the plan is read back by index, its cost from Fast
Downward's plan file.  Conditional effects are not compiled (LM-cut takes
none): :func:`supported` says so first.
"""

from __future__ import annotations

import importlib.resources
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

from .grounded import GroundTask, PlanAnswer

# Fast Downward's driver exit codes (driver/returncodes.py); A* stops at its first, optimal, plan
SOLVED = (0,)
UNSOLVABLE = (10, 11)  # proved by the translator or by the search
OUT_OF_TIME = (21, 23)


def supported(task: GroundTask) -> bool:
    """Whether the compiled task is one ``astar(lmcut())`` takes (no conditional effects)."""
    return not any(e.conditional for op in task.actions for e in op.effects)


def _atom(i: int, positive: bool = True) -> str:
    return f"(f{i})" if positive else f"(not (f{i}))"


def _effects(op) -> list[str]:
    out = []
    for e in op.effects:
        out += [_atom(i, False) for i in e.delete_atoms if i not in e.add_atoms]
        out += [_atom(i) for i in e.add_atoms]
    return out


def write(task: GroundTask, start: list[int], goal: tuple[list[int], list[int]],
          obs_ids: tuple[frozenset[int], ...], must: bool, directory: Path) -> tuple[Path, Path, dict[str, int]]:
    """The domain and problem files, and the cost of each compiled action by name."""
    m = len(obs_ids)
    actions, costs = [], {}
    for q, op in enumerate(task.actions):
        pre = [_atom(i) for i in op.pre_pos_atoms] + [_atom(i, False) for i in op.pre_neg_atoms]
        eff = _effects(op) + [f"(increase (total-cost) {op.cost})"]
        explains = [i for i in range(m) if q in obs_ids[i]]
        copies = [(f"a{q}k{i}", pre + [f"(k{i})"], eff + [f"(not (k{i}))", f"(k{i + 1})"]) for i in explains]
        copies.append((f"a{q}", pre + [f"(not (k{i}))" for i in explains], eff))
        for name, p, e in copies:
            costs[name] = op.cost
            actions.append(f" (:action {name} :parameters () :precondition (and {' '.join(p)})\n"
                           f"  :effect (and {' '.join(e)}))")
    predicates = " ".join(f"(f{i})" for i in range(len(task.atoms))) + " " + " ".join(f"(k{i})" for i in range(m + 1))
    domain = ("(define (domain compiled) (:requirements :strips :negative-preconditions :action-costs)\n"
              f" (:predicates {predicates})\n (:functions (total-cost) - number)\n" + "\n".join(actions) + ")\n")
    init = " ".join(_atom(i) for i in sorted(set(start))) + " (k0) (= (total-cost) 0)"
    target = [_atom(i) for i in goal[0]] + [_atom(i, False) for i in goal[1]] + [f"(k{m})" if must else f"(not (k{m}))"]
    problem = (f"(define (problem compiled-observations) (:domain compiled)\n (:init {init})\n"
               f" (:goal (and {' '.join(target)}))\n (:metric minimize (total-cost)))\n")
    d, p = directory / "domain.pddl", directory / "problem.pddl"
    d.write_text(domain)
    p.write_text(problem)
    return d, p, costs


def solve(task: GroundTask, start: list[int], goal: tuple[list[int], list[int]],
          obs_ids: tuple[frozenset[int], ...], must: bool, timeout: float, directory: Path) -> PlanAnswer:
    """c(G, O) (``must``) or c(G, not O) by ``fast-downward-opt`` on the compiled task,
    run in ``directory`` (the caller's private one).  Raises ``RuntimeError`` when
    Fast Downward fails; a run cut by ``timeout`` is status ``budget``."""
    t0 = time.perf_counter()
    domain, problem, costs = write(task, start, goal, obs_ids, must, directory)
    plan_file = directory / "plan"
    driver = importlib.resources.files("up_fast_downward").joinpath("downward/fast-downward.py")
    with importlib.resources.as_file(driver) as script:
        command = [sys.executable, str(script), "--plan-file", str(plan_file), "--log-level", "warning",
                   str(domain), str(problem), "--search", "astar(lmcut())"]
        process = subprocess.Popen(command, cwd=directory, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                   text=True, start_new_session=True)
        try:
            out, err = process.communicate(timeout=max(timeout, 0.01))
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)  # the driver and the search it started
            process.communicate()
            return PlanAnswer("budget", None, None, 0, time.perf_counter() - t0)
        except BaseException:  # Ctrl-C: stop Fast Downward too
            os.killpg(process.pid, signal.SIGKILL)
            raise
    seconds = time.perf_counter() - t0
    done = subprocess.CompletedProcess(command, process.returncode, out, err)
    if done.returncode in UNSOLVABLE:
        return PlanAnswer("unsolvable", None, None, 0, seconds)
    if done.returncode in OUT_OF_TIME:
        return PlanAnswer("budget", None, None, 0, seconds)
    if done.returncode not in SOLVED or not plan_file.is_file():
        last = next((line for line in reversed((done.stderr + done.stdout).splitlines()) if line.strip()), "")
        raise RuntimeError(f"Fast Downward exited with {done.returncode}" + (f": {last.strip()}" if last else ""))
    names = re.findall(r"^\((\S+?)\s*\)", plan_file.read_text(), re.M)
    plan = tuple(task.actions[int(re.match(r"a(\d+)", n).group(1))].name for n in names)
    return PlanAnswer("solved", sum(costs[n] for n in names), plan, 0, seconds)
