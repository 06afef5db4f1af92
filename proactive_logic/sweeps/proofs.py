"""``proactive prove --sweep``: the bounded catalogue, one Dask task per theorem
(:func:`~proactive_logic.sweeps.cluster.run_cells`).

:func:`prove_cell` runs in a worker: it finds the theorem by name (a theorem's
property is a function, sent by name, not by value) and returns its record
as plain data; :func:`record_of` makes the :class:`ProofRecord` again, the
same as :func:`~proactive_logic.verify.prover.run_theorem` gives without
``--sweep``.  Counterexamples and unknown queries are written by the worker,
in the directory named (on a cluster of other machines: that path on theirs).
"""

from __future__ import annotations

from pathlib import Path

from ..errors import ExitCode, ProactiveError, one_line
from .cluster import Crashed
from ..vocabulary import Outcome
from ..verify.catalogue import CATALOGUE
from ..verify.prover import ProofRecord, Theorem, run_theorem

FIELDS = ("outcome", "scope", "z3", "cvc5", "seconds", "file", "states", "lookahead")


def prove_cell(name: str, bound: int, lookahead: int, out_dir: str, timeout: float | None) -> dict:
    """The bounded proof of the theorem ``name``, as a dict of :class:`ProofRecord`'s fields
    (``error``: the one line of a solver's failure, which ends ``prove`` without ``--sweep``)."""
    theorem = next(t for t in CATALOGUE if t.name == name)
    try:
        record = run_theorem(theorem, bound, lookahead, Path(out_dir), timeout)
    except ProactiveError as error:
        return {"error": one_line(str(error)), "exit_code": int(error.exit_code)}
    return {f: (str(getattr(record, f)) if f == "outcome" else getattr(record, f)) for f in FIELDS} | {"error": None}


def record_of(theorem: Theorem, result: dict | Crashed) -> ProofRecord:
    """The record of a cell's result; a cell that failed raises its error here, as without ``--sweep``."""
    if isinstance(result, Crashed):
        raise CellFailed(theorem.name, result.problem, result.exit_code)
    if result["error"] is not None:
        raise CellFailed(theorem.name, result["error"], result["exit_code"])
    values = {f: result[f] for f in FIELDS}
    return ProofRecord(theorem, Outcome(values.pop("outcome")), **values)


class CellFailed(ProactiveError):
    """A theorem's task failed (a solver crashed, disagreed, or the worker died)."""

    def __init__(self, theorem: str, problem: str, code: int) -> None:
        super().__init__(theorem, problem)
        self.theorem, self.problem = theorem, problem
        self.exit_code = ExitCode(code)

    def __str__(self) -> str:
        return self.problem if self.problem.startswith(self.theorem) else f"{self.theorem}: {self.problem}"
