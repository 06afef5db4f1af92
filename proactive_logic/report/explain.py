"""``proactive explain``'s output: the derivation trees as text and as JSON."""

from __future__ import annotations

from ..exact import format_decimal, format_degree
from ..model.opportunity import Opportunity
from ..pipeline.explain import Explanation, Term
from .decisions import opportunity_json
from .table import fill


def explanation_json(e: Explanation, source: str) -> dict:
    def one(found):
        if found is None:
            return None
        o, term = found
        return {**opportunity_json(o, True), "benefit": format_degree(o.benefit), "derivation": term.to_json()}

    return {"source": source, "state": e.state, "mode": e.mode, "lookahead": e.lookahead, "eq": format_degree(e.eq),
            "chosen": one(e.chosen), "runner_up": one(e.runner_up)}


def _head(o: Opportunity) -> str:
    whom = f", for {o.human}" if o.human else ""
    return f"Opp_{o.kind}({o.action}, s, {o.k}) = {format_decimal(o.degree)} [{o.source}{whom}]"


def _lines(term: Term, depth: int, out: list[str]) -> None:
    why = []
    if term.witness is not None and term.witness not in term.text:
        why.append(f"at {term.witness}")
    if term.des_rules:
        why.append("Des by " + ", ".join(term.des_rules))
    tail = f"   ({'; '.join(why)})" if why else ""
    value = "" if term.value is None else f" = {format_decimal(term.value)}"
    out.append(fill(f"{'  ' * depth}{term.text}{value}{tail}", indent="  " * depth + "    "))
    for child in term.children:
        _lines(child, depth + 1, out)


def explanation_text(e: Explanation, source: str) -> str:
    out = [fill(f"{source}: state {e.state}, mode {e.mode}, K = {e.lookahead}, Eq = {format_decimal(e.eq)}")]
    for title, found in (("chosen", e.chosen), ("runner-up (the best opportunity of another action)", e.runner_up)):
        if found is None:
            out.append(f"{title}: none")
            continue
        o, term = found
        out.append(f"{title}: {_head(o)}")
        _lines(term, 1, out)
    return "\n".join(out)
