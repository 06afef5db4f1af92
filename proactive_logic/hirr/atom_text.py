"""Atom and action names between Fast Downward's text and ours.

Ours is :func:`proactive_logic.model.atoms.ground_text` (``pred(a,b)``,
lowercase, as unified-planning and the scenarios write them); Fast Downward
names an action ``(move a b)``.
"""
from __future__ import annotations

from ..model.atoms import ground_text, split_atom


def format_atom(predicate: str, args: tuple[str, ...] | list[str]) -> str:
    """``pred(a,b)`` (or ``pred``), lowercase."""
    return ground_text(predicate.lower(), tuple(a.lower() for a in args))


def parse_atom(text: str) -> tuple[str, tuple[str, ...]]:
    """``pred(a,b)``, ``pred`` or ``(pred a b)`` into (pred, args), lowercase."""
    t = text.strip().lower()
    if t.startswith("(") and t.endswith(")"):
        parts = t[1:-1].split()
        if not parts:
            raise ValueError("empty atom %r" % text)
        return parts[0], tuple(parts[1:])
    return split_atom(t)


def normalize_atom(text: str) -> str:
    """Canonical textual form of an atom given in any accepted notation."""
    return format_atom(*parse_atom(text))


def fd_action_name(name: str) -> str:
    """Turn Fast Downward's ``"(move a b)"`` into ``"move(a,b)"``."""
    return normalize_atom(name)
