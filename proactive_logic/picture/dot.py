"""A :class:`~proactive_logic.picture.scene.Scene` as Graphviz DOT text, sized for a page as the
pictures are: time down the page (one rank per layer), at most 7 in wide, long atoms and
labels folded, and the legend's words in the graph's label."""

from __future__ import annotations

from ..exact import format_decimal
from .marks import KIND_COLOURS, OVERLAY_COLOUR, ROBOT_COLOUR, fold, legend, shown_atoms
from .scene import Scene, des_colour

DOT_ATOM_CHARS, DOT_LABEL_CHARS = 24, 30  # Graphviz measures its own fonts; fold by characters


def _q(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _dot_lines(text: str, chars: int, breaks: str = " ", indent: str = "") -> list[str]:
    return fold(text, lambda s: len(s) <= chars, breaks, indent)


def to_dot(scene: Scene) -> str:
    """Graphviz DOT: one rank per layer, time down the page, at most 7 in wide (``size``),
    nodes filled on the Des scale, overlay edges in colour, long atoms and labels folded."""
    ids = {n.key: f"n{i}" for i, n in enumerate(scene.nodes)}
    notes = [scene.title, *([scene.overlay] if scene.overlay else [])]
    marks = {"free": "grey arrow", "overlay": "blue arrow", "robot": "orange dashed arrow"}
    notes += [f"{marks[kind]} -- {words}" if kind in marks else words for kind, words in legend(scene)]
    caption = "".join(line.replace('"', "") + "\\l" for note in notes for line in _dot_lines(note, 90))
    out = [f"digraph {_q(scene.title)} {{", "  rankdir=TB;", '  size="7,9.5";', "  nodesep=0.2; ranksep=0.45;",
           f'  label="{caption}"; labelloc=t; labeljust=l; fontname="Helvetica"; fontsize=10;',
           '  node [shape=box, style="rounded,filled", fontname="Helvetica", fontsize=10];',
           '  edge [fontname="Helvetica", fontsize=9];']
    for layer in scene.layers:
        if not layer:
            continue
        out.append(f"  {{ rank=same; // {scene.layer_title} = {layer[0].layer}")
        for n in layer:
            atoms = [line for atom in shown_atoms(n) for line in _dot_lines(atom, DOT_ATOM_CHARS, "(,_ ", "  ")]
            label = "\\n".join([n.name, *atoms, f"Des {format_decimal(n.des)}"])
            pen = f', color="{OVERLAY_COLOUR}", penwidth=2.5' if n.overlaid else ""
            out.append(f'    {ids[n.key]} [label="{label.replace(chr(34), "")}", fillcolor="{des_colour(n.des)}"{pen}];')
        out.append("  }")
    for e in scene.edges:
        attrs = [f'color="{KIND_COLOURS[e.kind]}"'] + (["penwidth=2"] if e.kind != "free" else []) + \
                (["style=dashed"] if e.kind == "robot" else []) + \
                ([f"fontcolor=\"{ROBOT_COLOUR}\""] if e.heeded is False else []) + \
                ([f"label={_q(chr(10).join(_dot_lines(e.label, DOT_LABEL_CHARS)))}".replace("\n", "\\n")]
                 if e.label else [])
        out.append(f"  {ids[e.source]} -> {ids[e.target]} [{', '.join(attrs)}];")
    out.append("}")
    return "\n".join(out) + "\n"
