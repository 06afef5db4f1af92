"""Checking a parsed TOML table key by key, each problem one
:class:`~proactive_logic.errors.InputError` naming the file and the key path
(``free_run[2].then[0]``).  Used for ``scenario.toml`` and ``properties.toml``."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from ..errors import InputError
from ..exact import parse_degree


class Reader:
    """Walks the TOML document, naming the key path in every error."""

    def __init__(self, file: str) -> None:
        self.file = file

    def fail(self, place: str, problem: str) -> InputError:
        return InputError(self.file, place, problem)

    def table(self, data: Any, place: str, allowed: set[str] | None, required: set[str] = frozenset()) -> dict:
        """``data`` if it is a table with only ``allowed`` keys (any keys: ``None``) and the ``required`` ones."""
        if not isinstance(data, dict):
            raise self.fail(place, f"expected a table, got {type(data).__name__}")
        for key in data:
            if allowed is not None and key not in allowed:
                raise self.fail(_join(place, key), f"unknown key (expected one of {', '.join(sorted(allowed))})")
        for key in sorted(required):
            if key not in data:
                raise self.fail(place or "top level", f"missing key {key!r}")
        return data

    def tables(self, value: Any, place: str) -> list:
        if not isinstance(value, list):
            raise self.fail(place, f"expected an array of tables ([[{place}]])")
        return value

    def string(self, value: Any, place: str) -> str:
        if not isinstance(value, str):
            raise self.fail(place, f"expected a string, got {type(value).__name__}")
        return value

    def strings(self, value: Any, place: str) -> list[str]:
        if not isinstance(value, list):
            raise self.fail(place, f"expected a list of strings, got {type(value).__name__}")
        return [self.string(v, f"{place}[{i}]") for i, v in enumerate(value)]

    def integer(self, value: Any, place: str, minimum: int | None = None, maximum: int | None = None) -> int:
        if not isinstance(value, int) or isinstance(value, bool):
            raise self.fail(place, f"expected a whole number, got {value!r}")
        if minimum is not None and value < minimum:
            raise self.fail(place, f"must be >= {minimum}, got {value}")
        if maximum is not None and value > maximum:
            raise self.fail(place, f"must be at most {maximum}, got {value}")
        return value

    def degree(self, value: Any, place: str) -> Fraction:
        try:
            return parse_degree(value)
        except ValueError as error:
            raise self.fail(place, str(error)) from None


def _join(place: str, key: object) -> str:
    return f"{place}.{key}" if place else str(key)
