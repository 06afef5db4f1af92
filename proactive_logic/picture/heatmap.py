"""A sweep's heat-map (``proactive sweep --picture``), SVG or PNG (matplotlib, Agg, no pyplot).

One panel per state of the run (or the one ``--state``), or one for a
property's verdicts; the first parameter runs along x, the second (if any)
up y, each cell coloured by its category -- the chosen opportunity
(``Opp_5(warn, k=2)``, ``none``), ``holds`` or ``violated`` -- with the
categories in a legend below; a failed cell is white, crossed.  The ticks
are the exact values (``1/10``).  As with the state graphs
(:mod:`.draw`), SVG keeps text as text, no text is read as math, and the same
sweep gives the same bytes.
"""

from __future__ import annotations

import io
import math

from ..errors import InputError
from ..sweeps.cells import FAILED, Sweep
from ..scenario.values import shown_value
from .marks import FONT, SIZE, TITLE_SIZE, fold_to, width

FORMATS = ("svg", "png")
DPI = 200
PALETTE = ("#2b6cb0", "#dd6b20", "#805ad5", "#d69e2e", "#319795", "#b83280", "#2f855a", "#c05621", "#553c9a",
           "#718096")
FIXED = {"holds": "#38a169", "violated": "#e53e3e", "none": "#e2e8f0", FAILED: "#ffffff"}
MAX_TICKS = 12
MAX_W = 7.0   # in: a page wide at the most
_RC = {"svg.fonttype": "none", "font.family": FONT, "svg.hashsalt": "proactive", "path.simplify": False,
       "font.size": SIZE, "hatch.color": "#4a5568"}


def picture_format(path: str) -> str:
    """``svg`` or ``png``, from the file's name; else one line."""
    fmt = path.rpartition(".")[2].lower() if "." in path else ""
    if fmt not in FORMATS:
        raise InputError(path, "--picture", "cannot tell the format from the name: give a name ending in .svg or .png")
    return fmt


def check_drawable(axes: int) -> None:
    """A heat-map shows one or two parameters (checked before the sweep runs)."""
    if axes > 2:
        raise InputError(None, "--picture", f"a heat-map shows one or two parameters; this grid has {axes} "
                                            "(write the table with -o and draw it yourself)")


def colours(sweep: Sweep, panels: list[str | None]) -> dict[str, str]:
    """Each category's colour: the fixed ones, then the palette in order of first appearance."""
    out: dict[str, str] = {}
    free = iter(PALETTE * (1 + len(sweep.results) * max(1, len(panels)) // len(PALETTE)))
    for state in panels:
        for result in sweep.results:
            category = sweep.category(result, state)
            if category not in out:
                out[category] = FIXED.get(category) or next(free)
    return out


def heatmap(sweep: Sweep, fmt: str) -> bytes:
    """The heat-map of ``sweep`` in ``fmt``, as bytes."""
    import matplotlib

    check_drawable(len(sweep.axes))
    with matplotlib.rc_context(_RC):
        fig = _figure(sweep)
        out = io.BytesIO()
        fig.savefig(out, format=fmt, dpi=DPI, metadata={"Date": None} if fmt == "svg" else None)
    return out.getvalue()


def _ticks(values: tuple) -> tuple[list[int], list[str]]:
    step = max(1, math.ceil(len(values) / MAX_TICKS))
    where = list(range(0, len(values), step))
    return where, [shown_value(values[i]) for i in where]


def _figure(sweep: Sweep):
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch, Rectangle

    panels: list[str | None] = list(sweep.states) if sweep.question.property is None else [None]
    palette = colours(sweep, panels)
    (px, xs), *rest = sweep.axes
    py, ys = rest[0] if rest else (None, (None,))
    across = 1 if len(panels) == 1 or len(xs) > MAX_TICKS else 2
    down = math.ceil(len(panels) / across)
    cell = min(0.4, 6.0 / across / len(xs))
    panel_w, panel_h = max(2.2, cell * len(xs) + 0.9), max(0.9, cell * len(ys) + 0.8)
    q = sweep.question
    what = f"{q.property}" if q.property is not None else f"the choice of policy {q.policy}"
    what += f", from {q.start}" if q.property is not None and q.start is not None else ""
    title = f"{sweep.scenario}: {what}"
    longest = max([width(k, SIZE) + 0.5 for k in palette] + [width(title, TITLE_SIZE) + 0.2])
    fig_w = min(MAX_W, max(panel_w * across + 0.3, longest))
    title_lines = fold_to(title, fig_w - 0.2, TITLE_SIZE, breaks=" (,&|")
    rows_of_legend = math.ceil(len(palette) / 2) if fig_w >= 2 * longest else len(palette)
    fig = Figure(figsize=(fig_w, panel_h * down + 0.3 + 0.2 * len(title_lines) + 0.2 * rows_of_legend),
                 layout="constrained")
    grid = fig.subplots(down, across, squeeze=False)
    for n, state in enumerate(panels):
        ax = grid[n // across][n % across]
        for i, result in enumerate(sweep.results):
            x, y = (i // len(ys), i % len(ys))
            category = sweep.category(result, state)
            failed = category == FAILED
            ax.add_patch(Rectangle((x - 0.5, y - 0.5), 1, 1, facecolor=palette[category],
                                   edgecolor="#4a5568" if failed else "white", linewidth=0.6,
                                   hatch="xx" if failed else None))
        ax.set_xlim(-0.5, len(xs) - 0.5)
        ax.set_ylim(-0.5, len(ys) - 0.5)
        where, names = _ticks(xs)
        ax.set_xticks(where, names, rotation=90 if len(xs) > 6 else 0, fontsize=SIZE)
        ax.set_xlabel(px.name, fontsize=SIZE, parse_math=False)
        if py is not None:
            where, names = _ticks(ys)
            ax.set_yticks(where, names, fontsize=SIZE)
            ax.set_ylabel(py.name, fontsize=SIZE, parse_math=False)
        else:
            ax.set_yticks([])
        ax.set_title(state if state is not None else f"the verdict, policy {q.policy}", fontsize=SIZE + 1,
                     parse_math=False)
        ax.set_aspect("equal" if py is not None else "auto")
        for side in ("top", "right"):
            ax.spines[side].set_visible(False)
    for n in range(len(panels), down * across):
        grid[n // across][n % across].set_visible(False)
    fig.suptitle("\n".join(title_lines), fontsize=TITLE_SIZE, parse_math=False)
    handles = [Patch(facecolor=c, edgecolor="#4a5568", hatch="xx" if k == FAILED else None, label=k)
               for k, c in palette.items()]
    legend = fig.legend(handles=handles, loc="outside lower center", ncols=2 if len(handles) > rows_of_legend else 1,
                        fontsize=SIZE,
                        frameon=False)
    for text in legend.get_texts():
        text.set_parse_math(False)
    return fig
