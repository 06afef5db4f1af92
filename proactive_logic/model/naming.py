"""The one spelling of a state the model does not name: ``u1, u2, ...``.

Tables, pictures and exported systems number the unnamed states they show
in the order of their sorted atoms, skipping names already taken; the
numbering is that of one table, picture or file (the atoms say which state
it is).
"""

from __future__ import annotations

from typing import Callable, Hashable, Iterable

UNNAMED_PREFIX = "u"

UNNAMED_LEGEND = "u1, u2, ...: states the scenario does not name (their atoms are in the JSON)"


def name_unnamed(states: Iterable[Hashable], atoms: Callable[[Hashable], Iterable[str]],
                 names: dict) -> dict:
    """``names`` (state -> name) completed with ``u1, u2, ...`` for the other ``states``."""
    names = dict(names)
    taken = set(names.values())
    counter = 0
    for s in sorted({s for s in states if s not in names}, key=lambda s: sorted(atoms(s))):
        counter += 1
        while f"{UNNAMED_PREFIX}{counter}" in taken:
            counter += 1
        names[s] = f"{UNNAMED_PREFIX}{counter}"
    return names
