"""Opening ``scenario.toml``: TOML parsed, ``extends`` chains merged (paths
made relative to the file that names them), then built section by section
(:mod:`.sections`).  :func:`read_scenario` is the entry point."""

from __future__ import annotations

import tomllib
from pathlib import Path

from ..errors import InputError, ModelError
from ..io.files import is_dir, read_text, reason
from .sections import build
from .spec import MERGED_BY_NAME, SCENARIO_FILE, Scenario


def read_scenario(path: Path | str) -> Scenario:
    """Read a scenario directory (or its ``scenario.toml``)."""
    path = Path(path)
    file = path / SCENARIO_FILE if is_dir(path) else path
    data = _load_toml(file, ())
    try:
        return build(data, file)
    except ModelError as error:
        raise InputError.from_model(str(file), error) from None


def _load_toml(file: Path, chain: tuple[Path, ...]) -> dict:
    """The file's TOML, merged over the scenario it ``extends`` (if any).

    Merging: tables merge key by key; ``[[free_run]]`` rules and
    ``[[desirability.rule]]`` rules replace the parent's rule of the same
    ``name`` (others are appended), ``[[runs]]`` likewise by ``label``; any
    other value replaces the parent's.  ``domain`` and ``problem`` stay
    relative to the file that names them.
    """
    if len(chain) >= MAX_EXTENDS:
        raise InputError(str(file), "extends", f"more than {MAX_EXTENDS} scenarios extend each other")
    text = read_text(file)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputError(str(file), None, f"malformed TOML: {error}") from None
    except RecursionError:
        raise InputError(str(file), None, "malformed TOML: nested too deeply") from None
    if _depth(data) > MAX_DEPTH:
        raise InputError(str(file), None, f"nested more than {MAX_DEPTH} deep (no scenario needs that)")
    for key in ("domain", "problem"):
        if isinstance(data.get(key), str):
            data[key] = str(file.parent / data[key])
    parent_name = data.pop("extends", None)
    if parent_name is None:
        return data
    if not isinstance(parent_name, str):
        raise InputError(str(file), "extends", "expected the path of a scenario file")
    try:
        parent = (file.parent / parent_name).resolve()
    except (OSError, ValueError) as error:       # a name too long, a null byte ...
        raise InputError(str(file), "extends", f"cannot read it: {reason(error)}") from None
    if is_dir(parent, "extends"):
        parent = parent / SCENARIO_FILE
    if parent in chain or parent == file.resolve():
        raise InputError(str(file), "extends", "scenarios extend each other in a cycle")
    return _merge(_load_toml(parent, (*chain, file.resolve())), data, "")


MAX_EXTENDS = 32
"""The longest chain of ``extends``."""
MAX_DEPTH = 32
"""The deepest nesting of tables and arrays in a scenario file (hiking's is 4)."""


def _depth(value, limit: int = MAX_DEPTH + 1) -> int:
    """How deeply ``value`` nests (counting stops past ``limit``)."""
    if limit <= 0 or not isinstance(value, (dict, list)):
        return 0
    children = value.values() if isinstance(value, dict) else value
    return 1 + max((_depth(v, limit - 1) for v in children), default=0)


def _merge(base: dict, over: dict, path: str) -> dict:
    out = dict(base)
    for key, value in over.items():
        here = f"{path}.{key}" if path else key
        old = out.get(key)
        by = MERGED_BY_NAME.get(here) or ("name" if here == "desirability.rule" else None)
        if by and isinstance(old, list) and isinstance(value, list):
            merged = list(old)
            for item in value:
                name = item.get(by) if isinstance(item, dict) else None
                index = next((i for i, o in enumerate(merged) if isinstance(o, dict) and name is not None and o.get(by) == name), None)
                if index is None:
                    merged.append(item)
                else:
                    merged[index] = item
            out[key] = merged
        elif isinstance(old, dict) and isinstance(value, dict):
            out[key] = _merge(old, value, here)
        else:
            out[key] = value
    return out
