"""A :class:`~proactive_logic.picture.scene.Scene` as SVG or PNG (matplotlib, Agg) or as DOT text.

matplotlib is used without pyplot (a ``Figure`` of its own, no global state,
no display), so pictures render the same in a terminal, a notebook or CI, on
a machine with no system graphics packages: its wheels bring their own
FreeType and Agg rasteriser.  SVG keeps text as text (``svg.fonttype =
none``), so the states' names can be searched in the file.  Every text is
drawn with ``parse_math=False``: a name with ``$...$`` is drawn as written,
never read by matplotlib's math-text parser.
"""

from __future__ import annotations

import io
import textwrap

from ..exact import format_decimal
from .scene import COLOURS, Scene, des_colour

FORMATS = ("svg", "png", "dot")
BOX_W, LINE_H, GAP_X, GAP_Y = 2.7, 0.26, 2.4, 0.45
MAX_ATOMS = 6
OVERLAY_COLOUR, ROBOT_COLOUR, FREE_COLOUR = "#2b6cb0", "#dd6b20", "#9a9a9a"


def _lines(node) -> list[str]:
    atoms = list(node.atoms[:MAX_ATOMS])
    if len(node.atoms) > MAX_ATOMS:
        atoms.append(f"+{len(node.atoms) - MAX_ATOMS} more")
    return atoms


def render(scene: Scene, fmt: str) -> bytes:
    """The picture in ``fmt`` (``svg``, ``png`` or ``dot``), as bytes."""
    if fmt == "dot":
        return to_dot(scene).encode()
    import matplotlib

    from matplotlib.colors import LinearSegmentedColormap
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    heights = {n.key: (2 + len(_lines(n))) * LINE_H + 0.2 for n in scene.nodes}
    columns = [sum(heights[n.key] for n in layer) + GAP_Y * (len(layer) - 1) for layer in scene.layers]
    total_h = max(columns, default=1.0)
    pos = {}
    for i, layer in enumerate(scene.layers):
        x = i * (BOX_W + GAP_X)
        y = total_h / 2 + columns[i] / 2
        for n in layer:
            pos[n.key] = (x, y - heights[n.key] / 2)
            y -= heights[n.key] + GAP_Y
    width = len(scene.layers) * (BOX_W + GAP_X) + 1.2
    with matplotlib.rc_context({"svg.fonttype": "none", "font.family": "DejaVu Sans", "svg.hashsalt": "proactive"}):
        fig = Figure(figsize=(max(width, 6) * 0.95, (total_h + 2.2) * 0.95))
        ax = fig.add_axes((0.02, 0.02, 0.86, 0.9))
        ax.set_xlim(-0.3, width - 1.2)
        ax.set_ylim(-0.3, total_h + 0.9)
        ax.axis("off")
        ax.set_title(scene.title, parse_math=False, fontsize=11, loc="left")
        for i, layer in enumerate(scene.layers):
            if layer:
                ax.text(i * (BOX_W + GAP_X) + BOX_W / 2, total_h + 0.55, f"{scene.layer_title} = {layer[0].layer}",
                        ha="center", parse_math=False, fontsize=9, color="#555555")
        for n in scene.nodes:
            x, y = pos[n.key]
            h = heights[n.key]
            ax.add_patch(FancyBboxPatch((x, y - h / 2), BOX_W, h, boxstyle="round,pad=0.02,rounding_size=0.12",
                                        facecolor=des_colour(n.des), edgecolor=OVERLAY_COLOUR if n.overlaid else "#444444",
                                        linewidth=2.4 if n.overlaid else 0.8, zorder=2))
            top = y + h / 2 - LINE_H * 0.9
            ax.text(x + 0.1, top, n.name, parse_math=False, fontsize=9, fontweight="bold", va="center", zorder=3)
            ax.text(x + BOX_W - 0.1, top, f"Des {format_decimal(n.des)}", parse_math=False, fontsize=8, ha="right", va="center", zorder=3)
            for j, line in enumerate(_lines(n)):
                ax.text(x + 0.1, top - (j + 1) * LINE_H, line, parse_math=False, fontsize=7, va="center", zorder=3)
        for e in scene.edges:
            (x1, y1), (x2, y2) = pos[e.source], pos[e.target]
            colour = {"free": FREE_COLOUR, "overlay": OVERLAY_COLOUR, "robot": ROBOT_COLOUR}[e.kind]
            if e.source == e.target:  # a self-loop: an arc over the box
                start, end = (x1 + BOX_W * 0.65, y1 + heights[e.source] / 2), (x1 + BOX_W * 0.35, y1 + heights[e.source] / 2)
                style = "arc3,rad=1.2"
            elif x1 == x2:  # the robot's action within a time step
                start, end = (x1 + BOX_W, y1), (x2 + BOX_W, y2)
                style = "arc3,rad=-0.5"
            elif x2 < x1:  # back in time (a cycle): around, above the boxes
                start, end = (x1, y1 + heights[e.source] / 2), (x2 + BOX_W, y2 + heights[e.target] / 2)
                style = "arc3,rad=0.3"
            else:
                start, end = (x1 + BOX_W, y1), (x2, y2)
                style = "arc3,rad=0.0"
            ax.add_patch(FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=11, connectionstyle=style,
                                         color=colour, linewidth=0.9 if e.kind == "free" else 2.0,
                                         linestyle="--" if e.kind == "robot" else "-",
                                         zorder=1 if e.kind == "free" and x2 > x1 else 4))
            if e.label:
                mx, my = (start[0] + end[0]) / 2 + (0.45 if x1 == x2 and e.source != e.target else 0), \
                    (start[1] + end[1]) / 2 + (0.45 if e.source == e.target else 0)
                ax.text(mx, my, textwrap.fill(e.label, 24), parse_math=False, fontsize=7, color=colour, ha="center", va="center", zorder=5,
                        bbox=dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor=colour, linewidth=0.6))
        cmap = LinearSegmentedColormap.from_list("des", [tuple(c / 255 for c in rgb) for rgb in COLOURS])
        bar = fig.add_axes((0.9, 0.25, 0.02, 0.5))
        bar.imshow([[v / 100] for v in range(100, -1, -1)], aspect="auto", cmap=cmap, vmin=0, vmax=1,
                   extent=(0, 1, 0, 1))
        bar.set_xticks([])
        bar.yaxis.tick_right()
        bar.set_yticks([0, 0.5, 1], ["0", "0.5", "1"], fontsize=8)
        bar.set_title("Des", parse_math=False, fontsize=9)
        handles = [Line2D([], [], color=FREE_COLOUR, label="free-run")]
        if scene.overlay:
            handles.append(Line2D([], [], color=OVERLAY_COLOUR, linewidth=2, label="run / trace"))
        if any(e.kind == "robot" for e in scene.edges):
            handles.append(Line2D([], [], color=ROBOT_COLOUR, linewidth=2, linestyle="--", label="robot's action"))
        fig.legend(handles=handles, loc="lower right", fontsize=8, frameon=False)
        if scene.overlay:
            fig.text(0.02, 0.005, scene.overlay, parse_math=False, fontsize=8, color=OVERLAY_COLOUR)
        out = io.BytesIO()
        fig.savefig(out, format=fmt, dpi=110, metadata={"Date": None} if fmt == "svg" else None)
    return out.getvalue()


def _q(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_dot(scene: Scene) -> str:
    """Graphviz DOT: one rank per layer, nodes filled on the Des scale, overlay edges in colour."""
    ids = {n.key: f"n{i}" for i, n in enumerate(scene.nodes)}
    out = [f"digraph {_q(scene.title)} {{", "  rankdir=LR;",
           '  node [shape=box, style="rounded,filled", fontname="Helvetica", fontsize=10];',
           '  edge [fontname="Helvetica", fontsize=9];']
    for layer in scene.layers:
        if not layer:
            continue
        out.append(f"  {{ rank=same; // {scene.layer_title} = {layer[0].layer}")
        for n in layer:
            label = "\\n".join([n.name, *_lines(n), f"Des {format_decimal(n.des)}"])
            pen = f', color="{OVERLAY_COLOUR}", penwidth=2.5' if n.overlaid else ""
            out.append(f'    {ids[n.key]} [label="{label.replace(chr(34), "")}", fillcolor="{des_colour(n.des)}"{pen}];')
        out.append("  }")
    for e in scene.edges:
        colour = {"free": FREE_COLOUR, "overlay": OVERLAY_COLOUR, "robot": ROBOT_COLOUR}[e.kind]
        attrs = [f'color="{colour}"'] + (["penwidth=2"] if e.kind != "free" else []) + \
                (["style=dashed"] if e.kind == "robot" else []) + ([f"label={_q(e.label)}"] if e.label else [])
        out.append(f"  {ids[e.source]} -> {ids[e.target]} [{', '.join(attrs)}];")
    out.append("}")
    return "\n".join(out) + "\n"
