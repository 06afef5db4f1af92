"""``proactive prove``: the catalogues' theorems chosen (:func:`theorems`) and proved
(:func:`prove_theorems`), the bounded ones one by one or, with ``--sweep``, one Dask task
per theorem (:func:`~proactive_logic.sweeps.cluster.run_cells`).

:func:`prove_cell` runs in a worker: it finds the theorem by name (a theorem's
property is a function, sent by name, not by value) and returns its record
as plain data; :func:`record_of` makes the :class:`ProofRecord` again, the
same as :func:`~proactive_logic.verify.prover.run_theorem` gives without
``--sweep``.  Counterexamples and unknown queries are written by the worker,
in the directory named (on a cluster of other machines: that path on theirs).
"""

from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from ..errors import ExitCode, InputError, ProactiveError, one_line
from ..progress import Progress
from .cluster import Crashed
from ..vocabulary import Outcome, count
from ..verify import catalogue
from ..verify.prover import ProofRecord, Theorem, run_theorem
from ..verify.unbounded_catalogue import UNBOUNDED, Unbounded
from ..verify.unbounded_prover import UnboundedRecord, run_unbounded, store

Scope = Literal["unbounded", "bounded", "all"]


def theorems(scope: Scope = "all", name: str | None = None) -> tuple[list[Unbounded], list[Theorem]]:
    """The unbounded and the bounded theorems of ``scope`` (only the one ``name``d, if given)."""
    unbounded = [t for t in UNBOUNDED if scope in ("unbounded", "all") and name in (None, t.name)]
    bounded = [t for t in catalogue.CATALOGUE if scope in ("bounded", "all") and name in (None, t.name)]
    if name is not None and not unbounded and not bounded:
        raise InputError(None, "--theorem", f"unknown theorem {name!r} in scope {scope} (see proactive prove --list)")
    return unbounded, bounded


@dataclass(frozen=True)
class ProofRun:
    """What ``prove`` did: a record per theorem (unbounded ones first) and the directory
    its queries, answers and countermodels are in (``None``: nothing was written)."""

    records: tuple[UnboundedRecord | ProofRecord, ...]
    output_dir: Path | None
    scopes: tuple[str, ...]

    @property
    def all_as_expected(self) -> bool:
        return all(r.as_expected for r in self.records)


def prove_theorems(unbounded: list[Unbounded], bounded: list[Theorem], bound: int, lookahead: int,
                   output_dir: Path | None = None, solver_timeout: float | None = None, sweep: bool = False,
                   workers: int | None = None, scheduler: str | None = None, progress: bool = False) -> ProofRun:
    """Prove ``unbounded`` and ``bounded`` (every system of ``bound`` states, K up to
    ``lookahead``), writing into ``output_dir``; without one, into a directory of its own
    (never the working directory), removed again if nothing was written or the run failed."""
    out = output_dir if output_dir is not None else Path(tempfile.mkdtemp(prefix="proactive-prove-"))
    records: list[UnboundedRecord | ProofRecord] = []
    try:
        with Progress(len(unbounded) + len(bounded), "prove", enabled_here=progress) as shown:
            for u in unbounded:
                shown.working_on(f"{u.name} (unbounded)")
                records.append(run_unbounded(u, out, solver_timeout))
                shown.advance()
            if sweep or workers is not None or scheduler is not None:
                records.extend(_on_dask(bounded, bound, lookahead, out, solver_timeout, workers, scheduler, shown))
            else:
                for t in bounded:
                    shown.working_on(t.name)
                    records.append(run_theorem(t, bound, lookahead, out, solver_timeout))
                    shown.advance()
        if unbounded:
            store(out, [r for r in records if isinstance(r, UnboundedRecord)])
    except BaseException:  # an error or a signal: the answer names no directory, so none is left behind
        if output_dir is None:
            shutil.rmtree(out, ignore_errors=True)
        raise
    if output_dir is None and not any(out.iterdir()):
        out.rmdir()
    scopes = tuple(s for s, ran in (("unbounded", unbounded), ("bounded", bounded)) if ran)
    return ProofRun(tuple(records), out if out.exists() else None, scopes)


def _on_dask(bounded: list[Theorem], bound: int, lookahead: int, out: Path, timeout: float | None,
             workers: int | None, scheduler: str | None, progress: Progress) -> list[ProofRecord]:
    """One Dask task per theorem; the records in the catalogue's order, as without Dask."""
    from .cluster import run_cells

    progress.working_on(f"{count(len(bounded), 'theorem')} on Dask")
    ran = run_cells(prove_cell, [(t.name, bound, lookahead, str(out), timeout) for t in bounded],
                    workers, scheduler, lambda i, _: progress.advance(note=f"{bounded[i].name} done"))
    return [record_of(t, r) for t, r in zip(bounded, ran.results)]

FIELDS = ("outcome", "scope", "z3", "cvc5", "seconds", "file", "states", "lookahead")


def prove_cell(name: str, bound: int, lookahead: int, out_dir: str, timeout: float | None) -> dict:
    """The bounded proof of the theorem ``name``, as a dict of :class:`ProofRecord`'s fields
    (``error``: the one line of a solver's failure, which ends ``prove`` without ``--sweep``)."""
    theorem = next(t for t in catalogue.CATALOGUE if t.name == name)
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
