"""``proactive sweep``: cells on Dask (docs/sweep.md; ``prove --sweep`` is :mod:`proactive_logic.sweeps.proofs`).

The command checks everything it can before a cluster starts -- the grid,
the policy, the formula's vocabulary, the run and the state, the output
names and formats -- so that a mistake is one line and exit 2 at once.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import sys
from pathlib import Path

from ..errors import ExitCode, InputError, one_line
from ..io.files import check_writable, distinct_outputs, write_atomically
from ..io.resources import DEFAULT_SCENARIO, resolve
from ..sweeps.cells import Sweep, axes_of, cells_of, label, question_of, sweep
from ..progress import Progress
from ..report.table import fill, render
from ..scenario.loading import load_scenario
from ..scenario.values import shown_value
from ..vocabulary import count
from .common import incomplete, print_json

TABLES = ("csv", "json")


def _table_format(path: str) -> str:
    fmt = Path(path).suffix.lstrip(".").lower()
    if fmt not in TABLES:
        raise InputError(path, "--output", "cannot tell the format from the name: give a name ending in .csv or .json")
    return fmt


def cmd_sweep(args: argparse.Namespace) -> int:
    from ..picture.heatmap import check_drawable, heatmap, picture_format

    loaded = load_scenario(args.scenario)
    scenario = loaded.scenario
    assert scenario is not None
    axes = axes_of(loaded, args.grid)
    outputs = [o for o in (args.output, args.picture) if o is not None]
    if args.output is not None:
        _table_format(args.output)
    if args.picture is not None:
        picture_format(args.picture)
        check_drawable(len(axes))
    for output in outputs:
        check_writable(output)
    distinct_outputs(outputs)
    given = args.scenario if args.scenario is not None else DEFAULT_SCENARIO
    opened = given if resolve(given) != Path(given) else str(Path(scenario.file).resolve())  # a built-in by name
    q = question_of(loaded, opened, args.policy, args.property or args.query, args.state, args.length, args.checker,
                    args.run, args.planner, args.planner_timeout, args.solver_timeout, args.query is not None)
    total = len(cells_of(axes))
    failed = [0]
    with Progress(total, "sweep") as progress:
        progress.working_on(f"{count(total, 'cell')}")

        def done(cell, result) -> None:
            failed[0] += result["error"] is not None
            progress.advance(note=f"cell {cell.index} done ({failed[0]} failed)")

        answer = sweep(loaded, q, axes, args.workers, args.scheduler, done, args.executor)
    written = []
    if args.output is not None:
        write_atomically(args.output, _table_text(answer, _table_format(args.output)))
        written.append(args.output)
    if args.picture is not None:
        write_atomically(args.picture, heatmap(answer, picture_format(args.picture)))
        written.append(args.picture)
    if not answer.failed:
        for name in written:
            print(one_line(f"wrote {name}"), file=sys.stderr)
    if args.json:
        print_json(answer.to_json())
    elif args.output is None:
        print(text_table(answer))
    else:
        print(_summary(answer))
    if answer.failed:
        return incomplete(_failures(answer, written))
    return ExitCode.OK


def _summary(answer: Sweep) -> str:
    return fill(f"{answer.scenario}: {count(len(answer.cells), 'cell')}, {count(len(answer.failed), 'failed', 'failed')}; "
                f"{answer.where()}")


def _failures(answer: Sweep, written: list[str]) -> str:
    """The incomplete line of a sweep with failed cells: how many, the first one's error, where the rest is."""
    failed = [(c, r) for c, r in zip(answer.cells, answer.results) if r["error"] is not None]
    cell, result = failed[0]
    where = f"; written to {', '.join(written)}, failed cells marked" if written else "; the table marks them"
    return (f"{len(failed)} of {count(len(answer.cells), 'cell')} failed (the first, cell {cell.index} "
            f"({_values_text(cell)}): {result['error']}){where}")


def _values_text(cell) -> str:
    return ", ".join(f"{name}={shown_value(v)}" for name, v in cell.values)


def _table_text(answer: Sweep, fmt: str) -> str:
    if fmt == "json":
        return json.dumps(answer.to_json(), indent=2) + "\n"
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows(answer.csv_rows())
    return out.getvalue()


def text_table(answer: Sweep) -> str:
    """The readable table: a row per cell, the parameters, then the verdict or each state's choice."""
    names = [p.name for p, _ in answer.axes]
    q = answer.question
    failures = any(r["error"] is not None for r in answer.results)
    headers = [*names, *([("value" if q.quantitative else "verdict")] if q.property is not None else answer.states),
               *(["error"] if failures else [])]
    rows = []
    for cell, result in zip(answer.cells, answer.results):
        row = [shown_value(v) for _, v in cell.values]
        if result["error"] is not None:
            row += ["failed"] * (1 if q.property is not None else len(answer.states)) + [result["error"]]
        elif q.property is not None:
            row += [result["outcome"]] + ([""] if failures else [])
        else:
            row += [("none" if s["chosen"] is None else f"{label(s['chosen'])} = {s['chosen']['degree']}")
                    for s in result["outcome"]] + ([""] if failures else [])
        rows.append(row)
    what = (f"{q.property}: policy {q.policy}, from {q.start}" if q.property is not None
            else f"the choice of policy {q.policy} at {', '.join(answer.states)}")
    head = fill(f"{answer.scenario}: {what}; {count(len(answer.cells), 'cell')}, "
                f"{count(len(answer.failed), 'failed', 'failed')}, {answer.where()}")
    return head + "\n" + render(headers, rows, keep=tuple(range(len(names))))
