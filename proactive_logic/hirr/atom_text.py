"""Ground-atom and ground-action name formatting and parsing.

One job: convert between the textual form used by the public API
(``"pred(a,b)"`` / ``"pred"``) and (predicate, args) tuples.
"""
from __future__ import annotations


def format_atom(predicate: str, args: tuple[str, ...] | list[str]) -> str:
    """Return ``"pred(a,b)"`` (or ``"pred"`` without arguments), lowercase."""
    predicate = predicate.lower()
    if not args:
        return predicate
    return "%s(%s)" % (predicate, ",".join(a.lower() for a in args))


def parse_atom(text: str) -> tuple[str, tuple[str, ...]]:
    """Parse ``"pred(a,b)"``, ``"pred"`` or ``"(pred a b)"`` into (pred, args)."""
    t = text.strip().lower()
    if t.startswith("(") and t.endswith(")"):
        parts = t[1:-1].split()
        if not parts:
            raise ValueError("empty atom %r" % text)
        return parts[0], tuple(parts[1:])
    if "(" in t:
        if not t.endswith(")"):
            raise ValueError("malformed atom %r" % text)
        head, rest = t.split("(", 1)
        args = tuple(a.strip() for a in rest[:-1].split(",") if a.strip())
        return head.strip(), args
    return t, ()


def normalize_atom(text: str) -> str:
    """Canonical textual form of an atom given in any accepted notation."""
    return format_atom(*parse_atom(text))


def fd_action_name(name: str) -> str:
    """Turn Fast Downward's ``"(move a b)"`` into ``"move(a,b)"``."""
    pred, args = parse_atom(name)
    return format_atom(pred, args)
