"""Reading text files and writing them atomically (nothing half-written)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from ..errors import InputError


OLD_SPELLINGS = {"lookahead": "horizon", "length": "horizon"}
"""Keys renamed in input files, new -> old: K is the *look-ahead* everywhere,
H (a trace's length) is the *length*; files written before say ``horizon``."""


def as_written(data: dict, new: str) -> str:
    """The spelling of key ``new`` that ``data`` uses, for messages about its value."""
    old = OLD_SPELLINGS[new]
    return old if old in data and new not in data else new


def old_spelling(data: dict, new: str, place: str, fail) -> dict:
    """``data`` with the old spelling of key ``new`` read as ``new``; both at
    once is an error, raised as ``fail(place, problem)``."""
    old = OLD_SPELLINGS[new]
    if old not in data:
        return data
    if new in data:
        raise fail(f"{place}.{old}" if place else old, f"give {new} or its old spelling {old}, not both")
    return {(new if key == old else key): value for key, value in data.items()}


def read_text(path: Path | str) -> str:
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(str(path), None, "no such file") from None
    except IsADirectoryError:
        raise InputError(str(path), None, "is a directory, expected a file") from None
    except UnicodeDecodeError as error:
        raise InputError(str(path), f"byte {error.start}", "not UTF-8 text") from None
    except OSError as error:
        raise InputError(str(path), None, error.strerror or str(error)) from None


def read_bytes(path: Path | str) -> bytes:
    """The bytes of a file (JSON readers decode them), with :func:`read_text`'s errors."""
    path = Path(path)
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise InputError(str(path), None, "no such file") from None
    except IsADirectoryError:
        raise InputError(str(path), None, "is a directory, expected a file") from None
    except OSError as error:
        raise InputError(str(path), None, error.strerror or str(error)) from None


def check_writable(path: Path | str) -> Path:
    """The directory of ``path``, after checking that a file can be written there
    (call it before long work, so that a bad output name fails first)."""
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise InputError(str(path), None, f"directory {str(directory)!r} does not exist")
    if path.is_dir():
        raise InputError(str(path), None, "is a directory, expected a file name")
    if not os.access(directory, os.W_OK):
        raise InputError(str(path), None, f"cannot write in directory {str(directory)!r}")
    return directory


def write_atomically(path: Path | str, text: str | bytes) -> None:
    """Write ``text`` (or bytes) to ``path`` through a temporary file and a rename."""
    path = Path(path)
    directory = check_writable(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    except OSError as error:
        raise InputError(str(path), None, f"cannot write here: {error.strerror or error}") from None
    try:
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)  # as open() would create it, not mkstemp's 0600
        binary = isinstance(text, bytes)
        with os.fdopen(fd, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8"})) as handle:
            handle.write(text)
        os.replace(tmp, path)
    except BaseException as error:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(error, OSError):
            raise InputError(str(path), None, f"cannot write: {error.strerror or error}") from None
        raise
