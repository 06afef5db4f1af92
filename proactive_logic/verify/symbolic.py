"""A symbolic system for the proofs: every relation and every Des value unknown.

Over a domain of ``n`` states and the given actions, ``des_i`` are reals in
[0, 1], ``f_i_j`` says the free-run may go from i to j, ``r_a_i_j`` that j is a
result of action ``a`` in i, and ``app_a_i`` (applicable) holds exactly when
some ``r_a_i_j`` does (result sets are non-empty).  Any system with at most
``n`` states is one of these (extra states unreachable).  A model of a query
is turned back into an :class:`~proactive_logic.model.ExplicitSystem`.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Callable, Sequence

from ..model.system import ExplicitState, ExplicitSystem


class SymbolicSmtSystem:
    def __init__(self, n: int, actions: Sequence[str]) -> None:
        self.n = n
        self.domain = list(range(n))
        self.actions = list(actions)

    def des(self, x: int) -> str:
        return f"des_{x}"

    def free(self, x: int, y: int) -> str:
        return f"f_{x}_{y}"

    def result(self, action: str, x: int, y: int) -> str:
        return f"r_{action}_{x}_{y}"

    def applicable(self, action: str, x: int) -> str:
        return f"app_{action}_{x}"

    def possible_successors(self, x: int) -> Sequence[int]:
        return self.domain

    def possible_results(self, action: str, x: int) -> Sequence[int]:
        return self.domain

    def declarations(self) -> list[str]:
        out = []
        for x in self.domain:
            out.append(f"(declare-const des_{x} Real)\n(assert (and (<= 0.0 des_{x}) (<= des_{x} 1.0)))")
            out.extend(f"(declare-const f_{x}_{y} Bool)" for y in self.domain)
            for a in self.actions:
                out.extend(f"(declare-const r_{a}_{x}_{y} Bool)" for y in self.domain)
                results = " ".join(f"r_{a}_{x}_{y}" for y in self.domain)
                out.append(f"(declare-const app_{a}_{x} Bool)\n(assert (= app_{a}_{x} (or {results})))")
        return out

    def deterministic(self) -> str:
        """Every state has exactly one free-run successor."""
        parts = []
        for x in self.domain:
            count = " ".join(f"(ite f_{x}_{y} 1.0 0.0)" for y in self.domain)
            parts.append(f"(= (+ {count} 0.0) 1.0)")
        return f"(and {' '.join(parts)})"

    def explicit(self, value: Callable[[str], object], lookahead: int) -> ExplicitSystem:
        """The system a model describes; ``value(name)`` gives a constant's value (Fraction or bool)."""
        names = [f"x{i}" for i in self.domain]
        states = {names[i]: ExplicitState(names[i], frozenset((names[i],)), Fraction(value(self.des(i)))) for i in self.domain}
        free_run = {names[x]: frozenset(names[y] for y in self.domain if value(self.free(x, y))) for x in self.domain}
        actions = {
            a: {names[x]: frozenset(names[y] for y in self.domain if value(self.result(a, x, y)))
                for x in self.domain if value(self.applicable(a, x))}
            for a in self.actions
        }
        return ExplicitSystem(states, {s: t for s, t in free_run.items() if t}, actions, lookahead)
