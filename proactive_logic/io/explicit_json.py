"""The explicit-system JSON format, ``proactive-logic/explicit-system@1``::

    {"format": "proactive-logic/explicit-system@1",
     "states":   {"s0": {"atoms": ["breakfast"], "des": "1"},
                  "s1": {"atoms": ["dishes_dirty"], "des": "0.6"}},
     "free_run": {"s0": ["s1"]},
     "actions":  {"clean": {"s1": ["s0"]}},
     "lookahead": 2}

``des`` is a decimal or ``p/q`` string, or a JSON number read exactly from its
text; a state missing from ``free_run`` has no successor; an action is
applicable exactly in the states its map lists; ``atoms`` may be empty, and
states are identified by their names (two may carry the same atoms); atoms
and action names are written ``name`` or ``name(arg1,arg2)`` without spaces;
``lookahead`` (K) is optional and defaults to 0; files written before it was
renamed say ``horizon``, which is read the same (both at once is an error).

A slice of a larger system (``proactive export --slice``) says so::

     "slice": {"states": ["s0"], "lookahead": 2,
               "cut": {"u7": ["actions"], "u9": ["free_run", "actions"]}}

``states`` (at least one) are the states it was made for and ``lookahead``
the K it was made with (0 to the largest K); ``cut`` (optional, default
none) marks every state where the file lists less than the system has:
``free_run``, its successors are not all listed; ``actions``, its actions'
results are not listed (an action missing there may apply).  At a state
not marked, the rules above hold.  ``proactive opps`` refuses a state
whose answer needs what a mark leaves out (``lies outside the exported
slice``).  Files without ``slice`` are whole systems, as before.
"""

from __future__ import annotations

import json
import os
from fractions import Fraction
from pathlib import Path
from typing import Any

from ..errors import InputError, ModelError
from ..exact import format_degree, parse_degree
from ..model.conventions import MAX_LOOKAHEAD
from ..model.slice import CUT_PARTS, ExplicitSlice, SliceInfo
from ..model.system import ExplicitState, ExplicitSystem
from ..model.atoms import split_atom
from .files import as_written, old_spelling, read_bytes, write_atomically

FORMAT = "proactive-logic/explicit-system@1"
FORMAT_2 = "proactive-logic/explicit-system@2"
"""@1 with probabilities: a state's ``free_run`` entry may be an object, successor ->
exact probability (summing to 1), instead of a list (docs/probabilities.md); @1 is still read."""
FORMATS = (FORMAT, FORMAT_2)
_KEYS = {"format", "states", "free_run", "actions", "lookahead", "horizon", "initial", "slice"}
_SLICE_KEYS = ("states", "lookahead", "cut")
FAST_BYTES = 2_000_000
"""From this size on a file is read by the compact reader (:mod:`.compact_json`)."""


class _Number(str):
    """The text of a JSON number, kept so that it is read exactly."""


def _loads(text: str, file: str) -> Any:
    try:
        return json.loads(
            text, parse_float=_Number, parse_int=_Number, parse_constant=_reject_constant, object_pairs_hook=refuse_duplicate_keys
        )
    except json.JSONDecodeError as error:
        raise InputError(file, f"line {error.lineno} column {error.colno}", f"malformed JSON: {error.msg}") from None
    except ValueError as error:
        raise InputError(file, None, str(error)) from None
    except RecursionError:
        raise InputError(file, None, "malformed JSON: nested too deeply") from None


def refuse_duplicate_keys(pairs: list[tuple[str, Any]]) -> dict:
    """``json``'s ``object_pairs_hook`` for every JSON input: ``ValueError`` on a duplicate key."""
    result = dict(pairs)
    if len(result) != len(pairs):
        seen: set = set()
        for key, _ in pairs:
            if key in seen:
                raise ValueError(f"duplicate key {key!r}")
            seen.add(key)
    return result


def _reject_constant(name: str) -> None:
    raise ValueError(f"malformed JSON: {name} is not a number")


def _object(value: Any, file: str, place: str) -> dict:
    if not isinstance(value, dict):
        raise InputError(file, place, f"expected an object, got {_kind(value)}")
    return value


def _list(value: Any, file: str, place: str) -> list:
    if not isinstance(value, list):
        raise InputError(file, place, f"expected a list, got {_kind(value)}")
    return value


def _string(value: Any, file: str, place: str) -> str:
    if isinstance(value, _Number) or not isinstance(value, str):
        raise InputError(file, place, f"expected a string, got {_kind(value)}")
    return value


def _kind(value: Any) -> str:
    if isinstance(value, _Number):
        return f"the number {value}"
    return {dict: "an object", list: "a list", str: "a string", bool: "a boolean", type(None): "null"}.get(
        type(value), type(value).__name__
    )


def parse_explicit_system(text: str | bytes, file: str = "<json>", fast: bool | None = None,
                          index: bool = False) -> ExplicitSystem:
    """The system in ``text``; :class:`InputError` naming the place of the first problem.

    Files of :data:`FAST_BYTES` or more (or ``fast=True``) are read by
    :func:`proactive_logic.io.compact_json.parse_compact`, which stores the
    system compactly and reports every problem in the same words
    (``PROACTIVE_READER=small`` in the environment keeps every file on the
    reader of small files: the benchmarks' baseline)."""
    if fast is None:
        fast = len(text) >= FAST_BYTES and os.environ.get("PROACTIVE_READER") != "small"
    if fast:
        from .compact_json import parse_compact

        found = parse_compact(text.encode("utf-8") if isinstance(text, str) else text, file, index)
        if found is not None:
            return found
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as error:
            raise InputError(file, f"byte {error.start}", "not UTF-8 text") from None
    data = _object(_loads(text, file), file, "top level")
    unknown = sorted(set(data) - _KEYS)
    if unknown:
        raise InputError(file, unknown[0], f"unknown key (expected one of {', '.join(sorted(_KEYS))})")
    if data.get("format") not in FORMATS:
        raise InputError(file, "format", f"expected {FORMAT!r} or {FORMAT_2!r}, got {data.get('format')!r}")
    if "states" not in data:
        raise InputError(file, "top level", "missing key 'states'")
    states = _states(data["states"], file)
    free_run, probabilities = {}, {}
    for source, targets in _object(data.get("free_run", {}), file, "free_run").items():
        if isinstance(targets, dict) and data["format"] == FORMAT_2:
            probabilities[source] = _distribution(targets, file, f"free_run.{source}")
            free_run[source] = frozenset(probabilities[source])
        else:
            free_run[source] = frozenset(_names(targets, file, f"free_run.{source}"))
    actions = {}
    for action, mapping in _object(data.get("actions", {}), file, "actions").items():
        _ground_name(action, file, f"actions.{action}", "action name")
        actions[action] = _relation(mapping, file, f"actions.{action}")
    lookahead = _lookahead(data, file)
    initial = initial_state(data, file)
    try:
        if "slice" in data:
            return ExplicitSlice(states, free_run, actions, lookahead, initial, slice=_slice(data["slice"], file),
                                 probabilities=probabilities)
        return ExplicitSystem(states, free_run, actions, lookahead, initial, probabilities=probabilities)
    except ModelError as error:
        raise InputError.from_model(file, error) from None


def _distribution(raw: dict, file: str, place: str) -> dict[str, Fraction]:
    """A free-run entry of @2 given as successor -> probability: exact, in [0, 1], summing to 1."""
    out = {}
    for name, value in raw.items():
        try:
            out[name] = parse_degree(value)
        except ValueError as error:
            raise InputError(file, f"{place}.{name}", str(error)) from None
    if not out:
        raise InputError(file, place, "an empty distribution (list no successor for a dead end)")
    total = sum(out.values(), Fraction(0))
    if total != 1:
        raise InputError(file, place, f"the probabilities sum to {format_degree(total)}, not 1")
    return out


def _slice(raw: Any, file: str) -> SliceInfo:
    """The ``slice`` object (its names are checked against the states by :class:`ExplicitSlice`)."""
    body = _object(raw, file, "slice")
    extra = sorted(set(body) - set(_SLICE_KEYS))
    if extra:
        raise InputError(file, f"slice.{extra[0]}", f"unknown key (expected {', '.join(_SLICE_KEYS)})")
    for key in ("states", "lookahead"):
        if key not in body:
            raise InputError(file, "slice", f"missing key {key!r}")
    roots = _names(body["states"], file, "slice.states")
    lookahead = _k(body["lookahead"], file, "slice.lookahead")
    cut = {}
    for name, parts in _object(body.get("cut", {}), file, "slice.cut").items():
        listed = _names(parts, file, f"slice.cut.{name}")
        for i, part in enumerate(listed):
            if part not in CUT_PARTS:
                raise InputError(file, f"slice.cut.{name}[{i}]", f"expected {' or '.join(CUT_PARTS)}, got {part!r}")
        if not listed:
            raise InputError(file, f"slice.cut.{name}", f"expected some of {', '.join(CUT_PARTS)}, got none")
        if len(set(listed)) != len(listed):
            raise InputError(file, f"slice.cut.{name}", "lists a part twice")
        cut[name] = frozenset(listed)
    return SliceInfo(tuple(roots), lookahead, cut)


def _relation(mapping: Any, file: str, place: str) -> dict[str, frozenset[str]]:
    return {source: frozenset(_names(targets, file, f"{place}.{source}"))
            for source, targets in _object(mapping, file, place).items()}


def _lookahead(data: dict, file: str) -> int:
    """K from the top level's ``lookahead`` (or its old spelling), 0 when absent."""
    key = as_written(data, "lookahead")
    data = old_spelling(data, "lookahead", "", lambda place, problem: InputError(file, place, problem))
    return _k(data.get("lookahead", _Number("0")), file, key)


def initial_state(data: dict, file: str) -> str | None:
    """The top level's ``initial`` (a state's name, checked against the states by the system), ``None`` when absent."""
    return _string(data["initial"], file, "initial") if "initial" in data else None


def _k(raw: Any, file: str, place: str) -> int:
    """A look-ahead: a whole number from 0 to :data:`MAX_LOOKAHEAD`."""
    if not isinstance(raw, _Number) or not raw.lstrip("-").isdigit():
        raise InputError(file, place, f"expected a whole number, got {_kind(raw)}")
    lookahead = int(raw)
    if lookahead < 0:
        raise InputError(file, place, f"must be >= 0, got {lookahead}")
    if lookahead > MAX_LOOKAHEAD:
        raise InputError(file, place, f"must be at most {MAX_LOOKAHEAD}, got {lookahead}")
    return lookahead


def _states(raw: Any, file: str) -> dict[str, ExplicitState]:
    """The ``states`` object, checked state by state."""
    states: dict[str, ExplicitState] = {}
    for name, body in _object(raw, file, "states").items():
        place = f"states.{name}"
        body = _object(body, file, place)
        extra = sorted(set(body) - {"atoms", "des"})
        if extra:
            raise InputError(file, f"{place}.{extra[0]}", "unknown key (expected atoms, des)")
        if "des" not in body:
            raise InputError(file, place, "missing des")
        atoms = [
            _ground_name(a, file, f"{place}.atoms[{i}]", "atom")
            for i, a in enumerate(_list(body.get("atoms", []), file, f"{place}.atoms"))
        ]
        raw = body["des"]
        if isinstance(raw, (dict, list)) or raw is None or isinstance(raw, bool):
            raise InputError(file, f"{place}.des", f"expected a number, got {_kind(raw)}")
        try:
            des = parse_degree(str(raw))
        except ValueError as error:
            raise InputError(file, f"{place}.des", str(error)) from None
        states[name] = ExplicitState(name, frozenset(atoms), des)
    return states


def _ground_name(value: Any, file: str, place: str, what: str) -> str:
    """An atom or action name: ``name`` or ``name(arg1,arg2)``, no spaces, no variables."""
    text = _string(value, file, place)
    try:
        _, args = split_atom(text)
    except ValueError:
        raise InputError(file, place, f"{what} {text!r} is not of the form name or name(arg1,arg2)") from None
    if text != text.strip() or " " in text or any(a.startswith("?") for a in args):
        raise InputError(file, place, f"{what} {text!r} must be ground and written without spaces")
    return text


def _names(targets: Any, file: str, place: str) -> list[str]:
    return [_string(t, file, f"{place}[{i}]") for i, t in enumerate(_list(targets, file, place))]


def read_explicit_system(path: Path | str, index: bool = False) -> ExplicitSystem:
    """The system of a file; ``index``: a large file, once read, gets its index (:mod:`.explicit_index`)."""
    return parse_explicit_system(read_bytes(path), str(path), index=index)


def explicit_system_to_dict(system: ExplicitSystem) -> dict:
    marked = {"slice": _slice_to_dict(system.slice)} if isinstance(system, ExplicitSlice) else {}
    given = system.probabilities
    return {
        "format": FORMAT_2 if given else FORMAT,
        **marked,
        "states": {
            name: {"atoms": sorted(state.atoms), "des": format_degree(state.des)}
            for name, state in system.states.items()
        },
        "free_run": {s: ({t: format_degree(p) for t, p in sorted(given[s].items())} if s in given else sorted(t))
                     for s, t in system.free_run.items() if t},
        "actions": {a: {s: sorted(t) for s, t in m.items()} for a, m in system.action_map.items()},
        "lookahead": system.lookahead,
        **({"initial": system.initial} if system.initial is not None else {}),
    }


def _slice_to_dict(info: SliceInfo) -> dict:
    return {"states": list(info.states), "lookahead": info.lookahead,
            "cut": {name: [p for p in CUT_PARTS if p in parts] for name, parts in info.cut.items()}}


def dumps_explicit_system(system: ExplicitSystem) -> str:
    """The JSON text of ``system``: one line per state, per free-run entry and
    per action's entry, so that a whole system's file stays a few bytes a
    name and can be read (and compared) line by line."""
    data = explicit_system_to_dict(system)
    q = _Quoted()
    lines = ["{", f' "format": {q(data["format"])},']
    if "slice" in data:
        info = data["slice"]
        lines.append(f' "slice": {{"states": {q.names(info["states"])}, "lookahead": {info["lookahead"]}, "cut": '
                     f'{_members(info["cut"], 1, q.names)}}},')
    lines.append(f' "states": {_members(data["states"], 1, q.state)},')
    lines.append(f' "free_run": {_members(data["free_run"], 1, q.names)},')
    actions = ",\n".join(f"  {q(a)}: {_members(m, 2, q.names)}" for a, m in data["actions"].items())
    lines.append(f' "actions": {{\n{actions}\n }},' if actions else ' "actions": {},')
    lines.append(f' "lookahead": {data["lookahead"]}' + (f',\n "initial": {q(data["initial"])}' if "initial" in data else ""))
    lines.append("}")
    return "\n".join(lines) + "\n"


class _Quoted(dict):
    """JSON strings, each quoted once (a name recurs in every edge that reaches it)."""

    def __missing__(self, text: str) -> str:
        quoted = self[text] = json.dumps(text)
        return quoted

    def __call__(self, text: str) -> str:
        return self[text]

    def names(self, names: list[str] | dict[str, str]) -> str:
        if isinstance(names, dict):     # @2: successor -> probability
            return "{" + ", ".join(f"{self[t]}: {self[p]}" for t, p in names.items()) + "}"
        return "[" + ", ".join(map(self.__getitem__, names)) + "]"

    def state(self, body: dict) -> str:
        return f'{{"atoms": {self.names(body["atoms"])}, "des": {self[body["des"]]}}}'


def _members(members: dict, depth: int, value) -> str:
    """The value of a key indented ``depth`` spaces: an object with a member a line."""
    if not members:
        return "{}"
    pad = " " * (depth + 1)
    body = ",\n".join(f"{pad}{json.dumps(k)}: {value(v)}" for k, v in members.items())
    return f"{{\n{body}\n{pad[1:]}}}"


def write_explicit_system(system: ExplicitSystem, path: Path | str) -> None:
    write_atomically(path, dumps_explicit_system(system))

