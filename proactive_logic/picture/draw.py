"""A :class:`~proactive_logic.picture.scene.Scene` as SVG or PNG (matplotlib, Agg), or as DOT text (``dot``).

matplotlib is used without pyplot (a ``Figure`` of its own, no global state,
no display), so pictures render the same in a terminal, a notebook or CI, on
a machine with no system graphics packages: its wheels bring their own
FreeType, Agg rasteriser and the DejaVu fonts used here.  SVG keeps text as
text (``svg.fonttype = none``), so the states' names can be searched in the
file.  Every text is drawn with ``parse_math=False``: a name with ``$...$`` is
drawn as written, never read by matplotlib's math-text parser.

Pictures are sized for a page: time runs down the page, one row of boxes per
layer (a wide layer in staggered rows), at most about 7 in (18 cm) wide, so
that the text -- 8 pt at the least -- is read at the picture's own size; long
atoms and labels are folded into lines to fit.  The figure is exactly as
large as what is drawn (no empty margins), in inches of the data coordinates,
and the same scene gives the same bytes.  ``dot`` writes the same scene as Graphviz text.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass
from fractions import Fraction

from ..exact import format_decimal
from .marks import (FONT, KIND_COLOURS, NAME_SIZE, NOT_HEEDED, OVERLAY_COLOUR, ROBOT_COLOUR, SIZE, TITLE_SIZE,
                    fold_to, legend, line_h, shown_atoms, text_h, width)
from .scene import COLOURS, Edge, Scene, des_colour

FORMATS = ("svg", "png", "dot")
DPI = 200                      # a 17 cm (6.7 in) picture is 1340 px wide: sharp on a page
MAX_W = 7.0                    # in (17.8 cm): the widest picture
BOX_W, GAP_X = 1.5, 0.18       # in: a box at the most (less if the layer labels are long), the room between two
ACROSS = 4                     # boxes side by side at most: 4 x 1.5 in and the gaps, 6.5 in
PAD = 0.045                    # in, inside a box
LAYER_GAP, ROW_GAP = 0.36, 0.14  # in: between layers (more where a label must fit), between a layer's rows
ARC_DEPTH = 0.15               # in: how far an arc between two boxes of a row dips below them
LABEL_W = 1.9                  # in: an edge's label is folded to this width
MIN_W = 6.3                    # in (16 cm): every picture is a page wide, so its text is 8 pt when shown so
MARGIN = 0.06                  # in, around everything drawn


# -- layout ------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Box:
    x: float          # left
    top: float        # y grows upwards; the picture's top is 0
    w: float
    h: float
    head: tuple[str, ...]   # the name, folded
    body: tuple[str, ...]   # the atoms, folded

    @property
    def bottom(self) -> float:
        return self.top - self.h

    @property
    def cx(self) -> float:
        return self.x + self.w / 2


@dataclass(frozen=True)
class _Route:
    start: tuple[float, float]
    end: tuple[float, float]
    rad: float
    label_at: tuple[float, float]
    label_ha: str = "center"
    label_va: str = "center"


def _content(node, box_w: float) -> tuple[tuple[str, ...], tuple[str, ...], float]:
    inner = box_w - 2 * PAD
    des = f"Des {format_decimal(node.des)}"
    head = fold_to(node.name, inner - width(des, SIZE) - 0.08, NAME_SIZE, True, breaks=" ,._-")
    body = [line for atom in shown_atoms(node) for line in fold_to(atom, inner, SIZE, breaks="(,_ ", indent="  ")]
    return tuple(head), tuple(body), 2 * PAD + len(head) * line_h(NAME_SIZE) + len(body) * line_h(SIZE)


def _route(a: _Box, b: _Box, self_loop: bool, gap_y: float | None) -> _Route:
    """Where an edge from box ``a`` to box ``b`` runs (arc3 bends right of the direction of travel
    for rad > 0 going up and for rad < 0 going down)."""
    if self_loop:  # a loop on the box's right side
        start, end = (a.x + a.w, a.top - 0.3 * a.h), (a.x + a.w, a.top - 0.7 * a.h)
        rad = -1.4
        bulge = 0.5 * abs(rad) * 0.4 * a.h
        return _Route(start, end, rad, (a.x + a.w + bulge + 0.04, a.top - a.h / 2), "left")
    if b.top <= a.bottom + 1e-9:  # down the page: a later layer, or a lower row of the same layer
        start, end = (a.cx, a.bottom), (b.cx, b.top)
        y = gap_y if gap_y is not None and end[1] <= gap_y <= start[1] else (start[1] + end[1]) / 2
        t = (start[1] - y) / (start[1] - end[1]) if start[1] != end[1] else 0.5
        return _Route(start, end, 0.0, (start[0] + t * (end[0] - start[0]), y))
    if b.bottom >= a.top - 1e-9:  # up the page (a cycle): on the right of the boxes
        start, end = (a.x + a.w, a.top - a.h / 2), (b.x + b.w, b.top - b.h / 2)
        dx, dy = end[0] - start[0], end[1] - start[1]
        rad = min(0.5, 0.5 / max(dy, 0.01))
        apex = ((start[0] + end[0]) / 2 + 0.5 * rad * dy, (start[1] + end[1]) / 2 - 0.5 * rad * dx)
        return _Route(start, end, rad, (apex[0] + 0.04, apex[1]), "left")
    # side by side in one row (the robot's action within a time step): an arc under the boxes
    right = b.x > a.x
    start = (a.x + (0.7 if right else 0.3) * a.w, a.bottom)
    end = (b.x + (0.3 if right else 0.7) * b.w, b.bottom)
    dx, dy = end[0] - start[0], end[1] - start[1]
    rad = min(0.35, 2 * ARC_DEPTH / max(abs(dx), 0.01)) * (1 if right else -1)
    apex = ((start[0] + end[0]) / 2 + 0.5 * rad * dy, (start[1] + end[1]) / 2 - 0.5 * rad * dx)
    return _Route(start, end, rad, (apex[0], apex[1] - 0.03), "center", "top")


def _label_lines(e: Edge) -> list[str]:
    """An edge's label folded, "(not heeded)" kept in one piece."""
    suffix = f" ({NOT_HEEDED})"
    base = e.label[:-len(suffix)] if e.heeded is False and e.label.endswith(suffix) else e.label
    lines = fold_to(base, LABEL_W, SIZE, breaks=" ")
    if base != e.label:
        if width(lines[-1] + suffix, SIZE) <= LABEL_W * 0.99:
            lines[-1] += suffix
        else:
            lines.append(suffix.strip())
    return lines


def _label_h(lines: list[str]) -> float:
    return len(lines) * line_h(SIZE) + 0.05


def figure(scene: Scene):
    """The picture as a matplotlib ``Figure`` (no pyplot), sized in inches as it is to be shown."""
    import matplotlib

    with matplotlib.rc_context(_RC):
        return _figure(scene)


_RC = {"svg.fonttype": "none", "font.family": FONT, "svg.hashsalt": "proactive", "path.simplify": False}


@dataclass
class _Plan:
    """Where everything goes, in inches (y up, the top at 0): computed before anything is drawn."""

    texts: list           # (x, y, text, size, keywords)
    boxes: dict           # state -> _Box
    routes: list          # (edge, _Route, label lines)
    bar: tuple            # the Des scale: x0, x1, top, bottom
    samples: list         # (kind, x, y): the legend's marks
    box_w: float
    left: float           # where the boxes' column starts
    right: float          # and ends
    extent: tuple         # x_min, x_max, y_min, y_max of everything drawn


def _plan(scene: Scene, box_w: float) -> _Plan:
    layer_labels = [f"{scene.layer_title} = {layer[0].layer}" if layer else "" for layer in scene.layers]
    left = max((width(t, SIZE) for t in layer_labels), default=0.3) + 0.12
    box_w = min(box_w, (MAX_W - 2 * MARGIN - left - (ACROSS - 1) * GAP_X) / ACROSS)
    shapes = []
    for layer in scene.layers:
        m = len(layer)
        rows = 1 if m <= ACROSS else math.ceil((m - 1) / (ACROSS - 1))
        # a wide layer in staggered rows, spread over the full width: a row's boxes are >= one box apart
        step = box_w + GAP_X if rows == 1 else (ACROSS - 1) * (box_w + GAP_X) / (m - 1)
        shapes.append((rows, step, (m - 1) * step + box_w))
    content_w = max(max((s[2] for s in shapes), default=box_w), MIN_W - left)
    right = left + content_w
    texts: list = []

    def text(x, y, s, size=SIZE, **kw):
        texts.append((x, y, s, size, kw))

    # the title and what is drawn over the free-run
    y = 0.0
    for line in fold_to(scene.title, right, TITLE_SIZE, breaks=" "):
        text(0, y, line, TITLE_SIZE, va="top")
        y -= line_h(TITLE_SIZE)
    for line in fold_to(scene.overlay, right, SIZE, breaks=" ") if scene.overlay else ():
        text(0, y, line, SIZE, va="top", color=OVERLAY_COLOUR)
        y -= line_h(SIZE)
    y -= 0.18

    # the room below each layer: the labels of the edges from it sit there
    layer_of = {n.key: i for i, layer in enumerate(scene.layers) for n in layer}
    labels = {e: _label_lines(e) for e in scene.edges if e.label}
    gaps: dict = {}
    for e, lines in labels.items():
        i = layer_of[e.source]
        need = _label_h(lines) + (ARC_DEPTH + 0.12 if layer_of[e.target] == i else 0.14)
        gaps[i] = max(gaps.get(i, LAYER_GAP), need)

    # the boxes, layer by layer
    boxes: dict = {}
    bands = []  # (top, bottom) of each layer
    for index, (layer, (rows, step, row_w), label) in enumerate(zip(scene.layers, shapes, layer_labels)):
        x0 = left + (content_w - row_w) / 2
        contents = [_content(n, box_w) for n in layer]
        top = y
        text(0, top - PAD, label, SIZE, va="top", color="#555555")
        for r in range(rows):
            members = range(r, len(layer), rows)
            for i in members:
                head, body, h = contents[i]
                boxes[layer[i].key] = _Box(x0 + i * step, y, box_w, h, head, body)
            y -= max(contents[i][2] for i in members) + (ROW_GAP if r + 1 < rows else 0)
        bands.append((top, y))
        y -= gaps.get(index, LAYER_GAP)
    low, high = (bands[-1][1] if bands else y), right  # the lowest and the rightmost point drawn

    # the edges and their labels (a label beside an arc kept inside the picture's width if it can be)
    routes = []
    for e in scene.edges:
        a, b = boxes[e.source], boxes[e.target]
        i = layer_of[e.source]
        route = _route(a, b, e.source == e.target, (bands[i][1] + bands[i + 1][0]) / 2 if i + 1 < len(bands) else None)
        lines = labels.get(e, [])
        low = min(low, route.start[1], route.end[1], route.label_at[1] - 0.05)
        high = max(high, route.label_at[0])
        if lines:
            w, h = max(width(line, SIZE) for line in lines) + 0.06, _label_h(lines)
            x, y = route.label_at
            if route.label_ha == "center":  # inside the boxes' column
                x = min(max(x, left + w / 2), right - w / 2)
            else:
                x = max(min(x, right - w), left)
                high = max(high, x + w)
            route = _Route(route.start, route.end, route.rad, (x, y), route.label_ha, route.label_va)
            low = min(low, y - (h if route.label_va == "top" else h / 2))
        routes.append((e, route, lines))

    # the legend: the Des scale on the left, the marks' meanings beside it
    y = low - 0.28
    bar_w = 1.25
    text(0, y, "Des", NAME_SIZE, va="top", fontweight="bold")
    bar = (0.0, bar_w, y - 0.22, y - 0.34)
    for value, ha in ((0, "left"), (Fraction(1, 2), "center"), (1, "right")):
        text(bar[0] + float(value) * bar_w, bar[3] - 0.03, format_decimal(Fraction(value)), SIZE, va="top", ha=ha)
    bottom = bar[3] - 0.03 - text_h(SIZE)
    sample_x, words_x = bar_w + 0.3, bar_w + 1.1
    samples = []
    for kind, words in legend(scene):
        samples.append((kind, sample_x, y - line_h(SIZE) / 2))
        for line in fold_to(words, right - words_x, SIZE, breaks=" "):
            text(words_x, y, line, SIZE, va="top")
            bottom = min(bottom, y - text_h(SIZE))
            y -= line_h(SIZE)
        y -= 0.04
    return _Plan(texts, boxes, routes, bar, samples, box_w, left, right, (-MARGIN, high + MARGIN, bottom - MARGIN, MARGIN))


def _figure(scene: Scene):
    from matplotlib.colors import LinearSegmentedColormap
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    plan = _plan(scene, BOX_W)
    for _ in range(3):  # an arc or a label beside the rightmost box sticks out: narrower boxes
        over = plan.extent[1] - plan.extent[0] - MAX_W
        if over <= 1e-9:
            break
        plan = _plan(scene, max(plan.box_w - over / ACROSS - 0.01, 0.9))

    # the figure: 1 data unit = 1 inch, exactly what is drawn with a small margin, whole pixels at DPI
    # (a hair more, so that Agg's truncation to int keeps the last one)
    x_min, x_max, y_min, y_max = plan.extent
    fig_w = (math.ceil((x_max - x_min) * DPI) + 1e-6) / DPI
    fig_h = (math.ceil((y_max - y_min) * DPI) + 1e-6) / DPI
    fig = Figure(figsize=(fig_w, fig_h), dpi=DPI)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_axis_off()

    for x, y, s, size, kw in plan.texts:  # above everything; the states' texts are at zorder 3, in their boxes
        ax.text(x, y, s, fontsize=size, fontfamily=FONT, parse_math=False, zorder=6, **kw)
    for n in scene.nodes:
        box = plan.boxes[n.key]
        ax.add_patch(FancyBboxPatch((box.x, box.bottom), box.w, box.h, boxstyle="round,pad=0,rounding_size=0.06",
                                    facecolor=des_colour(n.des), edgecolor=OVERLAY_COLOUR if n.overlaid else "#444444",
                                    linewidth=2.0 if n.overlaid else 0.7, zorder=2))
        y = box.top - PAD
        for line in box.head:
            ax.text(box.x + PAD, y, line, fontsize=NAME_SIZE, fontweight="bold", va="top", parse_math=False, zorder=3)
            y -= line_h(NAME_SIZE)
        ax.text(box.x + box.w - PAD, box.top - PAD - 0.01, f"Des {format_decimal(n.des)}", fontsize=SIZE, ha="right",
                va="top", parse_math=False, zorder=3)
        for line in box.body:
            ax.text(box.x + PAD, y, line, fontsize=SIZE, va="top", parse_math=False, zorder=3)
            y -= line_h(SIZE)
    for e, route, lines in plan.routes:
        colour = KIND_COLOURS[e.kind]
        ax.add_patch(FancyArrowPatch(route.start, route.end, arrowstyle="-|>", mutation_scale=9,
                                     connectionstyle=f"arc3,rad={route.rad}", color=colour,
                                     linewidth=0.8 if e.kind == "free" else 1.8, shrinkA=0, shrinkB=1,
                                     linestyle="--" if e.kind == "robot" else "-", zorder=1 if e.kind == "free" else 4))
        if lines:
            unheeded = e.heeded is False
            ax.text(*route.label_at, "\n".join(lines), fontsize=SIZE, color=ROBOT_COLOUR if unheeded else colour,
                    ha=route.label_ha, va=route.label_va, linespacing=1.1, parse_math=False, zorder=5,
                    bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor=ROBOT_COLOUR if unheeded else colour,
                              linewidth=0.9 if unheeded else 0.6, linestyle="--" if unheeded else "-"))
    cmap = LinearSegmentedColormap.from_list("des", [tuple(c / 255 for c in rgb) for rgb in COLOURS])
    bar = plan.bar
    ax.imshow([[v / 100 for v in range(101)]], extent=bar, aspect="auto", cmap=cmap, vmin=0, vmax=1,
              interpolation="bilinear", zorder=2)
    ax.add_patch(FancyBboxPatch((bar[0], bar[3]), bar[1] - bar[0], bar[2] - bar[3], boxstyle="square,pad=0",
                                fill=False, edgecolor="#444444", linewidth=0.5, zorder=3))
    for kind, x0, y in plan.samples:
        x1 = x0 + 0.6
        if kind in KIND_COLOURS:
            ax.add_line(Line2D([x0, x1], [y, y], color=KIND_COLOURS[kind], linewidth=0.8 if kind == "free" else 1.8,
                               linestyle="--" if kind == "robot" else "-"))
        elif kind == "unheeded":
            ax.text((x0 + x1) / 2, y, NOT_HEEDED, fontsize=SIZE, color=ROBOT_COLOUR, ha="center", va="center",
                    parse_math=False, zorder=6, bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor=ROBOT_COLOUR,
                                                linewidth=0.9, linestyle="--"))
        else:  # a box with nothing after it
            ax.add_patch(FancyBboxPatch((x0 + 0.15, y - 0.06), 0.3, 0.12, boxstyle="round,pad=0,rounding_size=0.03",
                                        facecolor="#eeeeee", edgecolor="#444444", linewidth=0.7))
    ax.set_xlim(x_min, x_min + fig_w)  # after imshow, which sets them too
    ax.set_ylim(y_max - fig_h, y_max)
    return fig


def render(scene: Scene, fmt: str) -> bytes:
    """The picture in ``fmt`` (``svg``, ``png`` or ``dot``), as bytes: the same scene, the same bytes."""
    if fmt == "dot":
        from .dot import to_dot

        return to_dot(scene).encode()
    import matplotlib

    with matplotlib.rc_context(_RC):
        fig = _figure(scene)
        out = io.BytesIO()
        fig.savefig(out, format=fmt, dpi=DPI, metadata={"Date": None} if fmt == "svg" else None)
    return out.getvalue()
