"""``proactive prove``'s table."""

from __future__ import annotations

from ..verify.prover import ProofRecord
from .table import render


def proof_table(records: list[ProofRecord]) -> str:
    """One row per theorem and scope (an unbounded record has the same fields)."""
    rows = []
    for r in records:
        outcome = r.outcome + ("" if r.as_expected else f" (EXPECTED {r.theorem.expected.upper()})")
        rows.append([r.theorem.name, r.scope, r.z3, r.cvc5, f"{r.seconds:.1f} s", outcome + (f"\n{r.file}" if r.file else "")])
    return render(["theorem", "scope", "z3", "cvc5", "time", "outcome"], rows)


def recheck_table(rows: list[dict]) -> str:
    body = [[r["query"], " / ".join(r["stored"]), " / ".join(r["now"]), "yes" if r["reproduced"] else "NO"] for r in rows]
    return render(["query", "stored (z3 / cvc5)", "now (z3 / cvc5)", "reproduced"], body)
