"""``proactive reproduce``: every cell of the paper's tables beside the computed one.

The paper's values are in ``paper_tables.toml`` in the scenario directory,
typed in from the paper (see examples/hiking).  Each table names the mode it
was produced with; each row names the paper's state label and, with ``at``,
the named state of the scenario it is computed at when that differs (see
docs/reproduction.md).  ``gather(any)``-style entries expand to every ground
instance of the scheme listed under ``[any]``.
"""

from __future__ import annotations

import tomllib
from typing import Callable
from dataclasses import dataclass
from fractions import Fraction

from ..errors import InputError
from ..exact import format_decimal
from ..io.files import read_text
from ..scenario.loading import Loaded
from ..pipeline.decision import Decision, Pipeline
from ..vocabulary import NO_INTENTION
from ..pipeline.activity import decision_activity, grouped_lines

PAPER_FILE = "paper_tables.toml"
PAPER_NO_INTENTION = "?"
"""The paper's "no intention"; this toolkit writes :data:`~proactive_logic.vocabulary.NO_INTENTION`."""
TABLES = {"table2": "hirr", "table3": "eqm", "table4": "integrated"}


@dataclass(frozen=True)
class Cell:
    table: str
    row: str
    column: str
    paper: str
    computed: str
    match: bool
    note: str = ""

    def to_json(self) -> dict:
        return {"table": self.table, "row": self.row, "column": self.column, "paper": self.paper,
                "computed": self.computed, "match": self.match, "note": self.note}


def _expand(action: str, anys: dict[str, list[str]]) -> list[str]:
    if action.endswith("(any)"):
        scheme = action[: -len("(any)")]
        return [f"{scheme}({o})" for o in anys.get(scheme, [])]
    return [action]


def _paper_set(entries: list[dict], anys) -> set[tuple]:
    return {(t, a, e["k"], Fraction(e["degree"])) for e in entries for t in e["types"] for a in _expand(e["action"], anys)}


def _paper_text(entries: list[dict]) -> str:
    lines = []
    for e in entries:
        types = ",".join(str(t) for t in e["types"])
        label = f"Opp_{types}" if len(e["types"]) == 1 else f"Opp_{{{types}}}"
        lines.append(f"{label}({e['action']}, s, {e['k']}) = {e['degree']}")
    return "\n".join(lines) or "-"


def _chosen_cell(table: str, row: dict, label: str, loaded: Loaded, d: Decision) -> Cell:
    paper = row.get("chosen")
    computed = decision_activity(loaded.system, d, d.chosen) if d.chosen else "-"
    if d.chosen is not None:
        computed += f" [{d.chosen.source}: Opp_{d.chosen.kind}({d.chosen.action}, s, {d.chosen.k}) = {format_decimal(d.chosen.degree)}]"
    if not paper:
        return Cell(table, label, "chosen", "-", computed, d.chosen is None)
    ok = (
        d.chosen is not None
        and d.chosen.action == paper["action"]
        and d.chosen.kind in paper["types"]
        and d.chosen.k == paper["k"]
        and d.chosen.degree == Fraction(paper["degree"])
        and paper.get("source", d.chosen.source) == d.chosen.source
    )
    return Cell(table, label, "chosen", paper["text"], computed, ok)


def reproduce(loaded: Loaded, pipeline: Pipeline, starting: Callable[[str], None] = lambda table: None,
              finished: Callable[[], None] = lambda: None) -> list[Cell]:
    """Every cell of the paper's tables; ``starting(table)`` and ``finished()``
    are told as each table is begun and done (a progress bar)."""
    scenario = loaded.scenario
    assert scenario is not None
    path = scenario.directory / PAPER_FILE
    try:
        paper = tomllib.loads(read_text(path))
    except tomllib.TOMLDecodeError as error:
        raise InputError(str(path), None, f"malformed TOML: {error}") from None
    anys = paper.get("any", {})
    cells: list[Cell] = []
    for table, mode in TABLES.items():
        spec = paper.get(table)
        if spec is None:
            finished()
            continue
        starting(table)
        lookahead = spec.get("lookahead", spec.get("horizon", scenario.lookahead))  # horizon: the old spelling
        for i, row in enumerate(spec.get("row", [])):
            label = row["state"]
            at = row.get("at", label)
            if at not in scenario.states:
                raise InputError(str(path), f"{table}.row[{i}]", f"the scenario has no state {at!r}")
            d = pipeline.decide(loaded.state(at), mode, lookahead)
            shown = label if at == label else f"{label} (at {at})"
            if "intention" in row:
                rec = d.recognition
                got = rec.intention if rec and rec.intention else NO_INTENTION
                wanted = NO_INTENTION if row["intention"] == PAPER_NO_INTENTION else row["intention"]
                cells.append(Cell(table, shown, "intention", row["intention"], got, got == wanted))
            if "activity" in row:
                act = row["activity"]
                if act == "-":
                    ok = d.chosen is None
                    cells.append(Cell(table, shown, "activity", "-", _activity(loaded, d), ok))
                else:
                    ok = d.chosen is not None and d.chosen.action == act["action"]
                    cells.append(Cell(table, shown, "activity", act["text"], _activity(loaded, d), ok))
            if "opportunities" in row or "eqm" in row:
                entries = row.get("opportunities", row.get("eqm"))
                eqm = tuple(o for o in d.opportunities if o.source == "eqm")
                got = {(o.kind, o.action, o.k, o.degree) for o in eqm}
                column = "opportunities" if "opportunities" in row else "EqM"
                cells.append(Cell(table, shown, column, _paper_text(entries),
                                  "\n".join(grouped_lines(loaded.system, eqm)) or "-", got == _paper_set(entries, anys)))
            if "hirr" in row:
                hirr = [o for o in d.opportunities if o.source == "hirr"]
                got = {(o.action, o.degree) for o in hirr}
                want = {(e["action"], Fraction(e["degree"])) for e in row["hirr"]}
                paper_text = "\n".join(f"Opp_0({e['action']}, s, 0) = {e['degree']}" for e in row["hirr"]) or "-"
                got_text = "\n".join(f"Opp_0({o.action}, s, 0) = {format_decimal(o.degree)}" for o in hirr) or "-"
                cells.append(Cell(table, shown, "HIRR", paper_text, got_text, got == want))
            if "chosen" in row:
                cells.append(_chosen_cell(table, row, shown, loaded, d))
        finished()
    if not cells:
        raise InputError(str(path), None, "no table rows to compare")
    return cells


def _activity(loaded: Loaded, d: Decision) -> str:
    return decision_activity(loaded.system, d, d.chosen) if d.chosen else "-"
