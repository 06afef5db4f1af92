"""The SMT engine: EqM computed by z3 from the SMT-LIB encoding of
:mod:`proactive_logic.engines.smt_encoding`.

Per evaluated state, the slice of the system EqM needs is written as
constants (``des_i``) and every pool value as a constant defined by the
formulas; z3 solves the script and its model gives the values as exact
rationals.  ``unknown`` — a timeout (``--solver-timeout``) or any other reason
— raises; it is never read as "no opportunity".
"""

from __future__ import annotations

import time
from fractions import Fraction
from typing import Iterable

import z3

from .. import interruptible
from ..model.conventions import DEFAULT, Conventions, pool_indices
from ..model.opportunity import Evaluation, Opportunity, evaluation_from_pool
from ..errors import SolverError, SolverTimeout
from ..model.system import DynamicSystem, StateKey
from ..model.slice import explicit_slice
from .smt_encoding import ConcreteSmtSystem, SmtLibEncoder


def fraction_of(value: z3.ExprRef) -> Fraction:
    if not z3.is_rational_value(value):
        raise ValueError(f"not an exact rational: {value}")
    return value.as_fraction()


class SmtEngine:
    name = "smt"

    def __init__(self, system: DynamicSystem, conventions: Conventions = DEFAULT, timeout: float | None = None) -> None:
        self.system = system
        self.conventions = conventions
        self.timeout = timeout
        self._cache: dict = {}

    def prepare(self, states: Iterable[StateKey], lookahead: int) -> None:
        """Nothing to do ahead: one query per state."""

    def script(self, state: StateKey, lookahead: int) -> tuple[str, list[tuple[int, str, int, str, str]]]:
        """The SMT-LIB script for EqM at ``state``, and the pool's (type, action, k, degree, benefit) constants."""
        sliced = explicit_slice(self.system, [state], lookahead, {state: "x0"})
        concrete = ConcreteSmtSystem(sliced)
        encoder = SmtLibEncoder(concrete, self.conventions)
        s = concrete.index["x0"]
        pool = []
        for kind, k in pool_indices(lookahead):
            for action in concrete.actions:
                degree, benefit = encoder.opportunity(kind, action, s, k)
                pool.append((kind, action, k, encoder.constant(degree, "opp"), encoder.constant(benefit, "ben")))
        text = "\n".join(["(set-logic QF_LRA)", *concrete.declarations(), *encoder.lines])
        return text, pool

    def pool(self, state: StateKey, lookahead: int) -> list[Opportunity]:
        key = (state, lookahead)
        found = self._cache.get(key)
        if found is not None:
            return found
        start = time.perf_counter()
        text, pool = self.script(state, lookahead)
        # the system's constants determine every defined value: simplify and eliminate, then solve
        solver = z3.Then("simplify", "propagate-values", "solve-eqs", "simplify", "smt").solver()
        try:
            solver.from_string(text)
        except z3.Z3Exception as error:
            raise SolverError("smt (z3)", f"could not read the encoding: {error}") from None
        if self.timeout is not None:
            remaining = self.timeout - (time.perf_counter() - start)
            if remaining <= 0:
                raise SolverTimeout("smt (z3)", f"writing the encoding took longer than {self.timeout:g} s (--solver-timeout)")
            solver.set("timeout", max(1, int(remaining * 1000)))
        verdict = interruptible.z3_check(solver)  # a signal interrupts z3 and ends the command
        if verdict == z3.unknown:
            reason = solver.reason_unknown()
            if "timeout" in reason or "canceled" in reason:
                raise SolverTimeout("smt (z3)", f"no answer within {self.timeout:g} s (--solver-timeout)")
            raise SolverError("smt (z3)", f"unknown: {reason}")
        if verdict != z3.sat:
            raise SolverError("smt (z3)", "the encoding is unsatisfiable (a bug)")
        model = solver.model()
        values: dict[str, Fraction] = {}

        def value(name: str) -> Fraction:
            found = values.get(name)
            if found is None:
                found = values[name] = fraction_of(model.eval(z3.Real(name)))
            return found

        try:
            found = [Opportunity(kind, action, state, k, value(dn), value(bn)) for kind, action, k, dn, bn in pool]
        except ValueError as error:
            raise SolverError("smt (z3)", f"the model has no exact value: {error}") from None
        self._cache[key] = found
        return found

    def evaluate(self, state: StateKey, lookahead: int) -> Evaluation:
        return evaluation_from_pool(state, lookahead, self.pool(state, lookahead))
