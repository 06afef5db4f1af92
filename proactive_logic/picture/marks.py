"""What a picture says and in which colours, shared by the drawing (``draw``) and the DOT
text (``dot``): the atoms a state shows, the legend's words, text folded into lines."""

from __future__ import annotations

import re
from functools import lru_cache

from .scene import Scene

FONT = "DejaVu Sans"           # bundled with matplotlib: the same glyphs and widths everywhere
SIZE, NAME_SIZE, TITLE_SIZE = 8, 9, 10   # pt; nothing is smaller than SIZE
MAX_ATOMS = 6
OVERLAY_COLOUR, ROBOT_COLOUR, FREE_COLOUR = "#2b6cb0", "#dd6b20", "#9a9a9a"
KIND_COLOURS = {"free": FREE_COLOUR, "overlay": OVERLAY_COLOUR, "robot": ROBOT_COLOUR}
NOT_HEEDED = "not heeded"


def shown_atoms(node) -> list[str]:
    atoms = list(node.atoms[:MAX_ATOMS])
    if len(node.atoms) > MAX_ATOMS:
        atoms.append(f"+{len(node.atoms) - MAX_ATOMS} more")
    return atoms


def line_h(size: float) -> float:
    """From one line of text to the next, in inches."""
    return size * 1.3 / 72


def text_h(size: float) -> float:
    """The height of one line of DejaVu Sans (ascent and descent), in inches."""
    return size * 1.17 / 72


@lru_cache(maxsize=8192)
def width(text: str, size: float, bold: bool = False) -> float:
    """The width of ``text`` in inches, from the font's outlines (no renderer needed)."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextToPath

    props = FontProperties(family=FONT, size=size, weight="bold" if bold else "normal")
    return TextToPath().get_text_width_height_descent(text, props, ismath=False)[0] / 72


def fold(text: str, fits, breaks: str = " ", indent: str = "") -> list[str]:
    """``text`` in lines that each ``fits``: broken after a character of ``breaks``
    (spaces at a break are dropped), continuation lines start with ``indent``, and
    a piece too long for a line is cut where it must be."""
    b = re.escape(breaks)
    pieces = re.findall(f"[^{b}]+[{b}]*|[{b}]+", text)
    lines: list[str] = []
    line = ""
    for piece in pieces:
        if line.strip() and not fits((line + piece).rstrip()):
            lines.append(line.rstrip())
            line = indent + piece.lstrip(" ")
        else:
            line += piece
        while not fits(line.rstrip()) and len(line.rstrip()) > len(indent) + 1:
            cut = max((k for k in range(len(indent) + 1, len(line)) if fits(line[:k])), default=len(indent) + 1)
            lines.append(line[:cut])
            line = indent + line[cut:]
    if line.strip() or not lines:
        lines.append(line.rstrip())
    return lines


def fold_to(text: str, wide: float, size: float, bold: bool = False, breaks: str = " ", indent: str = "") -> list[str]:
    """``text`` in lines at most ``wide`` inches wide in the picture's font."""
    limit = wide * 0.99  # the renderer's hinted widths differ from the outlines' by 1 % at most
    return fold(text, lambda s: width(s, size, bold) <= limit, breaks, indent)


def legend(scene: Scene) -> list[tuple[str, str]]:
    """What the picture's marks mean, for the marks it has: (sample, words)."""
    kinds = {e.kind for e in scene.edges}
    items = [("free", "free-run: what can happen next, without the robot")]
    if scene.overlay:
        items.append(("overlay", "a step of the run or trace (its states framed in bold blue), "
                                 "labelled with what the robot chose there"))
    if "robot" in kinds:
        items.append(("robot", "the robot's action, done now, to the state it leads to (for a warning or "
                               "a message: if the human heeds it)"))
    if any(e.heeded is False for e in scene.edges):
        items.append(("unheeded", f"{NOT_HEEDED}: the human ignored the robot's warning or message; "
                                  "the run goes on as the free-run, as if the robot had done nothing"))
    if scene.dead_ends:
        items.append(("end", "no arrow out: the end of the free-run (a dead end: nothing follows)"))
    return items
