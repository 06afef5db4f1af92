"""The K-step cone of some states of a large explicit-system file, read through its
index (:mod:`.explicit_index`) without decoding the rest (issue 34).

:class:`IndexedSystem` is the file as a :class:`~proactive_logic.model.system.DynamicSystem`
whose entries are read and checked when first asked for -- by the rules of the
reader of small files, entry by entry -- and :func:`read_cone` the slice EqM
needs at the roots (:func:`~proactive_logic.model.slice.marked_slice`): the same
values at the roots as the whole file gives, and a slice's refusal anywhere else.
An entry that is not where the index says (a key that is not the state's) makes
the index unusable: :func:`read_cone` then returns ``None`` and the caller reads
the file whole.
"""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import msgspec

from ..errors import InputError, ModelError
from ..model.slice import ExplicitSlice, marked_slice
from ..model.system import ExplicitState
from . import explicit_json as small
from ..exact import parse_degree
from .explicit_index import Index, entry, open_index


class _Body(msgspec.Struct):
    des: msgspec.Raw
    atoms: list[str] = []


_BODY = msgspec.json.Decoder(_Body)
_NAMES = msgspec.json.Decoder(list[str])


class _Stale(Exception):
    """The index does not describe the file: read it whole."""


class IndexedSystem:
    """The system of an indexed file, entries decoded on demand (see the module text).  The
    file's bytes are those an index was made of after the whole file was read and checked
    (the index is keyed by their digest), so an entry is decoded, not checked again; that it
    is the named state's is checked (its key precedes it)."""

    def __init__(self, index: Index, handle) -> None:
        self.index, self.handle, self.file = index, handle, index.path
        self._rows: dict[str, tuple[tuple[int, ...], bytes]] = {}
        self._states: dict[str, ExplicitState] = {}
        self._degrees: dict[bytes, Fraction] = {}
        self._relations: dict[tuple[int, str], frozenset | None] = {}
        self._column = {s: k for k, s in enumerate(index.sections)}
        self.actions = tuple(s.partition(".")[2] for s in index.sections if s.startswith("actions."))

    def _row(self, name: str) -> tuple[tuple[int, ...], bytes]:
        found = self._rows.get(name)
        if found is None:
            i = self.index.number(name)
            if i is None:
                raise _Stale
            found = self._rows[name] = (tuple(self.index.row(i).tolist()), json.dumps(name).encode("utf-8"))
        return found

    def _value(self, column: int, name: str, decoder):
        row, quoted = self._row(name)
        packed = row[column]
        if packed < 0:
            return None
        raw = entry(self.handle, packed, quoted)
        if raw is None:
            raise _Stale
        try:
            return decoder.decode(raw)
        except (msgspec.DecodeError, msgspec.ValidationError):
            raise _Stale from None

    def state(self, name: str) -> ExplicitState:
        found = self._states.get(name)
        if found is None:
            body = self._value(0, name, _BODY)
            if body is None:
                raise _Stale
            des = bytes(body.des).strip()
            degree = self._degrees.get(des)
            if degree is None:
                degree = self._degrees[des] = parse_degree(des[1:-1].decode("utf-8") if des[:1] == b'"'
                                                           else des.decode("utf-8"))
            found = self._states[name] = ExplicitState(name, frozenset(body.atoms), degree)
        return found

    def _relation(self, section: str, name: str) -> frozenset | None:
        column = self._column.get(section)
        if column is None:
            return None
        key = (column, name)
        if key not in self._relations:
            targets = self._value(column, name, _NAMES)
            self._relations[key] = None if targets is None else frozenset(targets)
        return self._relations[key]

    # -- what the slice's walk asks -------------------------------------------------------
    def successors(self, s: str) -> frozenset:
        return self._relation("free_run", s) or frozenset()

    def results(self, action: str, s: str) -> frozenset | None:
        return self._relation(f"actions.{action}", s)

    def atoms(self, s: str) -> frozenset:
        return self.state(s).atoms

    def des(self, s: str) -> Fraction:
        return self.state(s).des


def read_cone(path: Path | str, root: str | None, lookahead: int | None) -> ExplicitSlice | None:
    """The slice EqM needs at ``root`` (a state's name; ``None``: the file's initial state) with
    look-ahead ``lookahead`` (``None``: the file's); ``None`` when the file has no usable index, or
    no such state (the caller reads the file whole and says why)."""
    index = open_index(path)
    if index is None:
        return None
    file = str(path)
    header = index.header
    try:
        top = {k: small._loads(header[k], file) for k in ("lookahead", "horizon", "initial") if k in header}
        K = lookahead if lookahead is not None else small._lookahead(top, file)
        initial = small.initial_state(top, file)
        root = root if root is not None else initial
        if root is None:
            return None
        with open(path, "rb") as handle:
            system = IndexedSystem(index, handle)
            system.state(root)
            # the slice's walk asks what IndexedSystem answers: actions, successors, results, atoms, des
            cone = marked_slice(system, [root], K, keys_are_names=True)  # type: ignore[arg-type]
    except (_Stale, OSError, UnicodeDecodeError, ValueError, TypeError, InputError):
        return None
    except ModelError as error:
        raise InputError.from_model(file, error) from None
    finally:
        index.close()
    if initial is None or initial not in cone.states:
        return cone
    return ExplicitSlice(dict(cone.states), dict(cone.free_run), dict(cone.action_map), K, initial,
                         slice=cone.slice)
