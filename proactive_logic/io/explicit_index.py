"""Where each state's entries are in an explicit-system file: a question at a few
states reads their K-step cone and nothing else (issue 34).

An *index* lists, for every state of a file and every section (``states``,
``free_run``, each action's map), the byte range of the state's entry, and the
states by a 64-bit digest of their names.  It is made from a file the compact
reader has read whole and checked (:func:`build`: when a question at one state
finds no index, and when ``export`` writes a file), and kept in the cache
directory (``PROACTIVE_CACHE_DIR``, as the PDDL cache) under the BLAKE2b digest
of the file's bytes: a file changed in any byte has another digest, so an index
always describes a file that was read whole and found correct.  An index that
does not read back -- torn, truncated, tampered, made for other bytes -- is
ignored, and the file read whole again (:func:`open_index` returns ``None``).

File layout: a JSON header line (format, digest, size, the number of states,
the sections, the raw ``lookahead`` and ``initial`` values), then, little
endian at 8-byte boundaries, ``hashes`` (uint64, sorted), ``numbers`` (int64:
the state of each hash), and a row per state of one int64 per section: ``start
<< 24 | length`` of the state's entry value, ``-1`` where the section lists no
entry.  A question reads the hashes and one row per state it meets (``pread``:
nothing else of the index or the file is brought into memory).
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .files import cache_directory

FORMAT = "proactive-logic/explicit-index@1"
INDEX_BYTES = 20_000_000
"""Files of at least this many bytes get an index (a smaller one is read whole in well under a second)."""


def _members(buf) -> dict:
    """An object's members as msgspec raw slices of ``buf`` (msgspec is imported when an index is made)."""
    import msgspec
    return msgspec.json.decode(buf, type=dict[str, msgspec.Raw])
_CHUNK = 1 << 22


def _digest(data: bytes = b""):
    """The digest that keys an index: BLAKE2b, 20 bytes."""
    return hashlib.blake2b(data, digest_size=20)


def file_digest(path: Path | str) -> str:
    """:func:`_digest` of the file's bytes, read in chunks (the file is not held in memory)."""
    digest = _digest()
    with open(path, "rb") as handle:
        while chunk := handle.read(_CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


def name_hash(name: str) -> int:
    return int.from_bytes(hashlib.blake2b(name.encode("utf-8"), digest_size=8).digest(), "little")


def _entry(digest: str) -> Path | None:
    directory = cache_directory()
    return None if directory is None else directory / "explicit-index" / f"{digest}.idx"


def build(buf: bytes, members: dict, digest: str | None = None) -> None:
    """Write the index of ``buf`` (a file the compact reader has just read whole and checked;
    ``members``: its top-level sections as msgspec raw slices of ``buf``) to the cache, if there
    is one; any failure to write only costs time."""
    entry = _entry(digest or _digest(buf).hexdigest())
    if entry is None or entry.exists():
        return
    states = _members(members["states"])
    names = list(states)
    number = {n: i for i, n in enumerate(names)}
    hashes = np.fromiter(map(name_hash, names), dtype=np.uint64, count=len(names))
    order = np.argsort(hashes, kind="stable")
    if len(names) and np.any(hashes[order][1:] == hashes[order][:-1]):
        return                                   # two names with one digest: no index, the file is read whole
    sections: list[tuple[str, object, dict | None]] = [("states", members["states"], states)]
    if "free_run" in members:
        sections.append(("free_run", members["free_run"], None))
    if "actions" in members:
        sections += [(f"actions.{a}", raw, None) for a, raw in _members(members["actions"]).items()]
    rows = np.stack([_ranges(buf, raw, decoded, number, name != "states") for name, raw, decoded in sections], axis=1)
    arrays = [hashes[order], order.astype(np.int64), rows]
    header = {"format": FORMAT, "digest": entry.stem, "size": len(buf), "states": len(names),
              "sections": [name for name, _, _ in sections],
              **{k: bytes(members[k]).decode("utf-8") for k in ("lookahead", "horizon", "initial") if k in members}}
    head = (json.dumps(header) + "\n").encode("utf-8")
    head += b" " * (-len(head) % 8)
    try:
        entry.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".index-", suffix=".tmp", dir=entry.parent)
        try:
            with os.fdopen(fd, "wb") as out:
                out.write(head)
                for a in arrays:
                    out.write(np.ascontiguousarray(a, dtype="<i8" if a.dtype != np.uint64 else "<u8").tobytes())
            os.replace(tmp, entry)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError:
        pass


def index_text(buf: bytes) -> None:
    """The index of a file's bytes that this process has just written from a checked system (``export``)."""
    build(buf, _members(buf))


def _ranges(buf: bytes, raw, members: dict | None, number: dict, relation: bool) -> np.ndarray:
    """``start << 24 | length`` of each state's entry value in ``raw`` (a section of ``buf``;
    ``members``: its members decoded already, or ``None``)."""
    out = np.full(len(number), -1, dtype=np.int64)
    section = bytes(raw)
    base = _address(raw) - _address(buf)          # msgspec's raw values are slices of the buffer it read
    if not 0 <= base <= len(buf) - len(section) or buf[base:base + len(section)] != section:
        raise ValueError("a section is not where the reader found it")
    members = _members(section) if members is None else members
    if relation and members:
        # a relation's values are lists of names, which hold no ':', '[' or ']' (the reader checked
        # them): the i-th colon ends the i-th key, the next '[' opens its value, the next ']' closes it
        text = np.frombuffer(section, dtype=np.uint8)
        colons = np.flatnonzero(text == ord(":"))
        opens, closes = np.flatnonzero(text == ord("[")), np.flatnonzero(text == ord("]"))
        if len(colons) == len(members) == len(opens) == len(closes):
            starts = opens[np.searchsorted(opens, colons)]
            ends = closes[np.searchsorted(closes, starts)] + 1
            following = np.append(colons[1:], len(section))
            if np.all(starts < following) and np.all(ends <= following):
                rows = np.fromiter(map(number.__getitem__, members), dtype=np.int64, count=len(members))
                out[rows] = ((base + starts) << 24) | (ends - starts)
                return out
    find, at = section.find, 0
    for name, value in members.items():
        text_of = bytes(value)
        at = find(text_of, at)
        out[number[name]] = ((base + at) << 24) | len(text_of)
        at += len(text_of)
    return out


def _address(buffer) -> int:
    return np.frombuffer(buffer, dtype=np.uint8).__array_interface__["data"][0] if len(buffer) else 0


@dataclass(frozen=True)
class Index:
    """An index read back (see the module text): entries by state name."""

    path: str
    header: dict
    hashes: np.ndarray
    numbers: np.ndarray
    rows_at: int                 # where the rows begin in the index file
    sections: tuple[str, ...]
    handle: object               # the index file, open for reading rows

    def number(self, name: str) -> int | None:
        h = np.uint64(name_hash(name))
        i = int(np.searchsorted(self.hashes, h))
        return int(self.numbers[i]) if i < len(self.hashes) and self.hashes[i] == h else None

    def close(self) -> None:
        self.handle.close()  # type: ignore[attr-defined]

    def row(self, state: int) -> np.ndarray:
        """``start << 24 | length`` of the state's entry in each section (-1: none)."""
        width = 8 * len(self.sections)
        raw = os.pread(self.handle.fileno(), width, self.rows_at + state * width)  # type: ignore[attr-defined]
        if len(raw) != width:
            raise ValueError("a truncated index")
        return np.frombuffer(raw, dtype="<i8")


def entry(handle, packed: int, quoted: bytes) -> bytes | None:
    """The entry value at ``packed`` in the open file ``handle``, if the key before it is ``quoted``
    (a name as JSON writes it; else ``None``: the index does not describe the file)."""
    start, length = packed >> 24, packed & 0xFFFFFF
    before = min(start, len(quoted) + 16)
    raw = os.pread(handle.fileno(), before + length, start - before)
    head = raw[:before].rstrip(b" \t\r\n")
    if not (head.endswith(b":") and head[:-1].rstrip(b" \t\r\n").endswith(quoted)):
        return None
    return raw[before:]


def open_index(path: Path | str) -> Index | None:
    """The index of this file's bytes, or ``None`` (none made, no cache, or it does not read back)."""
    try:
        size = os.path.getsize(path)
        if size < INDEX_BYTES:
            return None
        entry_path = _entry(file_digest(path))
        if entry_path is None or not entry_path.exists():
            return None
        handle = open(entry_path, "rb")
    except OSError:
        return None
    try:
        line = handle.readline(1 << 16)
        header = json.loads(line)
        n, sections = int(header["states"]), tuple(header["sections"])
        offset = len(line) + (-len(line) % 8)
        if header.get("format") == FORMAT and header.get("digest") == entry_path.stem and header.get("size") == size \
                and os.path.getsize(entry_path) == offset + 8 * n * (2 + len(sections)) and sections[:1] == ("states",):
            handle.seek(offset)
            hashes = np.frombuffer(handle.read(8 * n), dtype="<u8")
            numbers = np.frombuffer(handle.read(8 * n), dtype="<i8")
            return Index(str(path), header, hashes, numbers, offset + 16 * n, sections, handle)
    except (OSError, ValueError, KeyError, TypeError):
        pass
    handle.close()                       # it does not read back: not believed
    return None
