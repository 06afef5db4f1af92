"""The one spelling of a state the model does not name: ``u1, u2, ...``.

Tables, pictures and exported systems number the unnamed states they show
in the order of their sorted atoms, skipping names already taken; the
numbering is that of one table, picture or file (the atoms say which state
it is).
"""

from __future__ import annotations

from typing import Callable, Hashable, Iterable, Mapping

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


def atoms_of_label(text: str) -> frozenset[str] | None:
    """The atoms of a state written as a scenario labels a state it does not
    name, ``{a, b(c,d)}``; ``None`` when ``text`` is not of that form."""
    text = text.strip()
    if not (text.startswith("{") and text.endswith("}")):
        return None
    inner = text[1:-1].strip()
    if not inner:
        return frozenset()
    atoms, depth, start = [], 0, 0
    for i, ch in enumerate(inner):
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        elif ch == "," and depth == 0:
            atoms.append(inner[start:i].strip())
            start = i + 1
    atoms.append(inner[start:].strip())
    if depth != 0 or not all(atoms):
        return None
    return frozenset(atoms)


def key_named(names: Mapping[Hashable, str], name: str) -> Hashable | None:
    """The state that ``names`` (state -> name) calls ``name``, or ``None``."""
    for key, value in names.items():
        if value == name:
            return key
    return None


def numbered(name: str) -> bool:
    """Whether ``name`` is of the form of an unnamed state's: ``u1, u2, ...``."""
    number = name[len(UNNAMED_PREFIX):]
    return name.startswith(UNNAMED_PREFIX) and number.isdigit() and not number.startswith("0")
