"""The compact reader of explicit-system JSON, for files of millions of states.

The format and every rule are those of :mod:`.explicit_json`; what differs is
how the file is read:

1. msgspec (a fast, well-kept JSON library) splits the top level into its
   sections without building them (``msgspec.Raw``: byte slices of the
   file), and checks the syntax of the whole file;
2. each section is decoded on its own by Python's ``json`` with the same
   hooks as the reader of small files (numbers kept as their text and read
   exactly, duplicate keys refused), and each action's map on its own, so
   only one section's objects are alive at a time;
3. names become indices, and relations CSR arrays
   (:mod:`proactive_logic.model.compact`), with checks made in bulk.

Whenever a bulk check fails, or msgspec refuses the file, the section (or
the file) is read again by the reader of small files, which reports the
first problem with the place and words it always uses: the two readers
cannot differ in what they accept.  A file of up to :data:`RECHECK_BYTES`
with a problem is read again by the reader of small files, so that of
several problems the same one is named.
"""

from __future__ import annotations

import gc
import itertools
import multiprocessing
import os
import json
import re
from fractions import Fraction
from typing import Any

import msgspec
import numpy as np

from ..errors import InputError, ModelError
from ..exact import parse_degree
from ..model.atoms import _NAME
from ..model.compact import CompactRelation, CompactStates
from ..model.system import ExplicitSystem
from . import explicit_json as slow
from .explicit_index import INDEX_BYTES, build

_GROUND_TERM = rf"(?:{_NAME}|-?[0-9]+)"
_GROUND_NAME = re.compile(rf"{_NAME}(?:\({_GROUND_TERM}(?:,{_GROUND_TERM})*\))?")
"""A ground atom or action name without spaces: what ``_ground_name`` accepts."""
_MISSING = msgspec.Raw(b"")
RECHECK_BYTES = 50_000_000
"""Up to this size a file with a problem is read again by the reader of small
files, so that of several problems the same one is named; larger files get
the compact reader's line (the same words, about a problem that is there)."""


class _Top(msgspec.Struct, forbid_unknown_fields=True):
    format: msgspec.Raw = _MISSING
    states: msgspec.Raw = _MISSING
    free_run: msgspec.Raw = _MISSING
    actions: msgspec.Raw = _MISSING
    lookahead: msgspec.Raw = _MISSING
    horizon: msgspec.Raw = _MISSING
    initial: msgspec.Raw = _MISSING


class _Body(msgspec.Struct, forbid_unknown_fields=True):
    des: msgspec.Raw
    atoms: list[str] | msgspec.UnsetType = msgspec.UNSET


_TOP = msgspec.json.Decoder(_Top)
_MEMBERS = msgspec.json.Decoder(dict[str, msgspec.Raw])
_STATES = msgspec.json.Decoder(dict[str, _Body])
_TARGETS = msgspec.json.Decoder(dict[str, list[str]])
_KEY = re.compile(rb'"[ \t\r\n]*:')
"""A string followed by a colon (see :func:`_no_duplicate_keys`)."""


class _Fallback(Exception):
    """A bulk check failed: let the reader of small files name the problem."""


def parse_compact(buf: bytes, file: str, index: bool = False) -> ExplicitSystem | None:
    """The system in ``buf``, stored compactly; ``None`` when msgspec refuses
    the file or it is not UTF-8 (the caller's reader then reports why).  The cyclic garbage
    collector is paused meanwhile: the millions of objects decoded hold no
    cycles, and its passes over them took a quarter of the time.  ``index``: once
    read and checked, a large file's index is written to the cache
    (:mod:`.explicit_index`), for questions at a few states to read their cone."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        return _parse(buf, file, index)
    except InputError:
        if len(buf) <= RECHECK_BYTES:
            return None     # of several problems, name the one the reader of small files names first
        raise
    except (UnicodeDecodeError, RecursionError, ValueError, IndexError):
        return None         # not UTF-8, nested too deeply, ...: the reader of small files names it
    finally:
        if enabled:
            gc.enable()


def _parse(buf: bytes, file: str, index: bool = False) -> ExplicitSystem | None:
    try:
        top = _TOP.decode(buf)
    except (msgspec.DecodeError, msgspec.ValidationError):
        return None
    members = {k: getattr(top, k) for k in _Top.__struct_fields__ if getattr(top, k) is not _MISSING}
    _refuse_duplicates(buf, members, file)
    small = {k: _decode(members[k], file) for k in ("format", "lookahead", "horizon", "initial") if k in members}
    if small.get("format") == slow.FORMAT_2:
        return None         # probabilities: the reader of small files
    if small.get("format") != slow.FORMAT:
        raise InputError(file, "format", f"expected {slow.FORMAT!r}, got {small.get('format')!r}")
    if "states" not in members:
        raise InputError(file, "top level", "missing key 'states'")
    states = _states(members["states"], file)
    maps: dict[str, msgspec.Raw] = {}
    if "actions" in members:
        raw_actions = bytes(members["actions"])
        if not raw_actions.lstrip().startswith(b"{"):
            slow._object(_decode(members["actions"], file), file, "actions")
        maps = _MEMBERS.decode(raw_actions)
        _refuse_duplicates(raw_actions, maps, file)
        for action in maps:
            slow._ground_name(action, file, f"actions.{action}", "action name")
    # free_run and each action map: in bulk (two processes for large files), then alone where that fails
    sections = [("free_run", members.get("free_run"), False)] + [(f"actions.{a}", raw, True) for a, raw in maps.items()]
    bulk = _in_parallel([(raw, results) for _, raw, results in sections], states)
    relations = [found if found is not None else _relation(raw, states, file, place, results)  # type: ignore[arg-type]
                 for (place, raw, results), found in zip(sections, bulk)]
    free_run, actions = relations[0], dict(zip(maps, relations[1:]))
    lookahead = slow._lookahead(small, file)
    try:
        system = ExplicitSystem(states, free_run, actions, lookahead, slow.initial_state(small, file), validated=True)
    except ModelError as error:
        raise InputError.from_model(file, error) from None
    if index and len(buf) >= INDEX_BYTES:
        build(buf, members)
    return system


def _decode(raw: msgspec.Raw, file: str) -> Any:
    return slow._loads(bytes(raw).decode("utf-8"), file)


def _no_duplicate_keys(text: bytes, members: int) -> bool:
    """Whether a section whose decoded objects have ``members`` members in
    all has no duplicate key.  Every member has one key followed by a colon,
    so there are at least as many colons (and as many :data:`_KEY` matches)
    as members in the text; as many as the decoded members leaves no room
    for a duplicate.  Colons inside names only send the section to the
    reader of small files."""
    return text.count(b":") == members or len(_KEY.findall(text)) == members


def _from_checked(states: dict) -> CompactStates:
    """Compact storage of states the reader of small files has checked."""
    names = list(states)
    values = sorted({s.des for s in states.values()})
    position = {v: i for i, v in enumerate(values)}
    des_index = np.fromiter((position[s.des] for s in states.values()), dtype=np.int32, count=len(names))
    return CompactStates(names, {n: i for i, n in enumerate(names)}, [s.atoms for s in states.values()], values,
                         des_index)


def _states(raw: msgspec.Raw, file: str) -> CompactStates:
    try:
        return _bulk_states(raw)
    except (_Fallback, msgspec.ValidationError, msgspec.DecodeError):
        return _from_checked(slow._states(_decode(raw, file), file))


def _bulk_states(raw: msgspec.Raw) -> CompactStates:
    text = bytes(raw)
    bodies_by_name = _STATES.decode(text)
    names = list(bodies_by_name)
    bodies = list(bodies_by_name.values())
    empty: list = []
    atom_lists = [empty if b.atoms is msgspec.UNSET else b.atoms for b in bodies]
    members = len(names) + len(bodies) + sum(1 for b in bodies if b.atoms is not msgspec.UNSET)
    if not _no_duplicate_keys(text, members):
        raise _Fallback
    distinct_atoms = set(itertools.chain.from_iterable(atom_lists))
    if not all(map(_GROUND_NAME.fullmatch, distinct_atoms)):
        raise _Fallback
    des_raw = [bytes(b.des) for b in bodies]
    values: list[Fraction] = []
    position: dict[bytes, int] = {}
    for token in set(des_raw):
        value = json.loads(token, parse_float=slow._Number, parse_int=slow._Number)
        if not isinstance(value, str):
            raise _Fallback
        try:
            degree = parse_degree(str(value))
        except ValueError:
            raise _Fallback from None
        position[token] = len(values)
        values.append(degree)
    des_index = np.fromiter(map(position.__getitem__, des_raw), dtype=np.int32, count=len(des_raw))
    atoms = list(map(frozenset, atom_lists))
    return CompactStates(names, {n: i for i, n in enumerate(names)}, atoms, values, des_index)


def _relation(raw: msgspec.Raw, states: CompactStates, file: str, place: str, results: bool) -> CompactRelation:
    """A relation section (``free_run`` or one action's map) that failed a
    bulk check, read by the reader of small files: its first problem, or
    the relation when the bulk check was only cautious."""
    mapping = _decode(raw, file)
    # the reader of small files names the problem: a type, then a name, then an empty result set
    checked = slow._relation(mapping, file, place)
    for source, targets in checked.items():
        for name in (source, *targets):
            if name not in states:
                raise InputError(file, f"{place}.{source}", f"unknown state {name!r}")
        if results and not targets:
            raise InputError(file, f"{place}.{source}", "the result set is empty")
    return _csr({source: sorted(targets) for source, targets in checked.items()}, states, results)


PARALLEL_BYTES = 50_000_000
"""Action maps of this many bytes in all are read by two processes (``fork``)."""
_SHARED: tuple = ()


def _in_parallel(raws: list[tuple[msgspec.Raw | None, bool]], states: CompactStates) -> list[CompactRelation | None]:
    """Each relation ``(raw, is an action map)`` in bulk (``None`` where a
    bulk check fails: the caller then reads it alone, as the reader of small
    files would), split over two forked processes when the relations are
    large and the machine has two cores; serially otherwise, or if the
    processes cannot be had."""
    global _SHARED
    arrays: list = []
    if (sum(len(r) for r, _ in raws if r is not None) >= PARALLEL_BYTES and len(raws) > 1 and (os.cpu_count() or 1) > 1
            and "fork" in multiprocessing.get_all_start_methods()):
        _SHARED = (raws, states)
        try:
            with multiprocessing.get_context("fork").Pool(2) as pool:
                arrays = pool.map(_bulk_action, range(len(raws)), chunksize=1)
        except (OSError, multiprocessing.ProcessError):
            arrays = []
        finally:
            _SHARED = ()
    if not arrays:
        _SHARED = (raws, states)
        try:
            arrays = [_bulk_action(i) for i in range(len(raws))]
        finally:
            _SHARED = ()
    return [CompactRelation(states, *a) if a is not None else None for a in arrays]


def _bulk_action(i: int) -> tuple | None:
    raws, states = _SHARED
    raw, results = raws[i]
    if raw is None:
        n = len(states)
        return np.zeros(n + 1, dtype=np.int64), np.zeros(0, dtype=np.int32), np.zeros(n, dtype=bool)
    text = bytes(raw)
    try:
        mapping = _TARGETS.decode(text)
        if not _no_duplicate_keys(text, len(mapping)):
            return None
        relation = _csr(mapping, states, results)
    except (_Fallback, msgspec.ValidationError, msgspec.DecodeError):
        return None
    return relation.arrays()


def _csr(mapping: dict[str, list[str]], states: CompactStates, results: bool) -> CompactRelation:
    index, n = states.index, len(states)
    targets = list(mapping.values())
    lengths = np.fromiter(map(len, targets), dtype=np.int64, count=len(targets))
    if results and lengths.size and lengths.min() == 0:
        raise _Fallback
    flat = list(itertools.chain.from_iterable(targets))
    try:
        sources = np.fromiter(map(index.__getitem__, mapping), dtype=np.int64, count=len(mapping))
        target_index = np.fromiter(map(index.__getitem__, flat), dtype=np.int32, count=len(flat))
    except KeyError:
        raise _Fallback from None
    rows = np.repeat(sources, lengths)
    order = np.argsort(rows, kind="stable")
    counts = np.bincount(rows, minlength=n)
    offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    listed = np.zeros(n, dtype=bool)
    listed[sources] = True
    return CompactRelation(states, offsets, target_index[order], listed)


def _refuse_duplicates(buf: bytes, members: dict[str, msgspec.Raw], file: str) -> None:
    """msgspec keeps the last of duplicate keys; walk the object's members
    (each value is skipped by its known length) and refuse a key seen twice,
    or a value that is not the one kept (an earlier duplicate), as the
    reader of small files does."""
    view = memoryview(buf)
    i = _skip(buf, 0)
    if buf[i:i + 1] != b"{":
        return
    i = _skip(buf, i + 1)
    seen: set[str] = set()
    while i < len(buf) and buf[i:i + 1] != b"}":
        end = i + 1
        while True:
            end = buf.index(b'"', end)
            backslashes = 0
            while buf[end - 1 - backslashes] == 0x5C:
                backslashes += 1
            if backslashes % 2 == 0:
                break
            end += 1
        key = json.loads(bytes(view[i:end + 1]))
        i = _skip(buf, buf.index(b":", end + 1) + 1)
        value = bytes(members[key]) if key in members else b""
        after = _skip(buf, i + len(value))
        # not the value kept (even one it begins, as 22 begins with 2): an earlier duplicate
        if key in seen or bytes(view[i:i + len(value)]) != value or buf[after:after + 1] not in (b",", b"}"):
            raise InputError(file, None, f"duplicate key {key!r}")
        seen.add(key)
        i = after
        if buf[i:i + 1] == b",":
            i = _skip(buf, i + 1)


_SPACE = re.compile(rb"[ \t\r\n]*")


def _skip(buf: bytes, i: int) -> int:
    found = _SPACE.match(buf, i)
    assert found is not None  # the pattern matches the empty string
    return found.end()
