"""Reading text files and writing them atomically (nothing half-written)."""

from __future__ import annotations

import os
import stat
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


def reason(error: BaseException) -> str:
    """An ``OSError``'s or ``ValueError``'s reason in words (``File name too long``)."""
    return getattr(error, "strerror", None) or str(error)


def probe(path: Path | str, where: str | None = None) -> os.stat_result | None:
    """``os.stat(path)`` of a path a user gave: ``None`` when nothing is there, one
    :class:`InputError` naming the path when it cannot even be looked up (a name
    too long, a NUL byte, a loop of links, a directory it may not enter).  Every
    question about a user's path goes through here (:func:`exists`, :func:`is_dir`,
    :func:`is_file`): ``Path.exists()`` raises on a name too long."""
    try:
        return os.stat(path)
    except (FileNotFoundError, NotADirectoryError):
        return None
    except (OSError, ValueError) as error:
        raise InputError(str(path), where, f"cannot look it up: {reason(error)}") from None


def exists(path: Path | str, where: str | None = None) -> bool:
    return probe(path, where) is not None


def is_dir(path: Path | str, where: str | None = None) -> bool:
    info = probe(path, where)
    return info is not None and stat.S_ISDIR(info.st_mode)


def is_file(path: Path | str, where: str | None = None) -> bool:
    info = probe(path, where)
    return info is not None and stat.S_ISREG(info.st_mode)


MAX_INPUT_BYTES = 1 << 30
"""The largest input file read (1 GiB: a million-state explicit system is about 400 MB)."""


def _checked_input(path: Path | str) -> Path:
    """``path`` if it names a regular file of at most :data:`MAX_INPUT_BYTES`,
    else :class:`InputError`.  FIFOs, devices and sockets are refused before
    they are opened (reading one could block forever or never end)."""
    path = Path(path)
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise InputError(str(path), None, "no such file") from None
    except (OSError, ValueError) as error:     # a name too long, a null byte, a loop of links ...
        raise InputError(str(path), None, f"cannot read: {reason(error)}") from None
    if stat.S_ISDIR(info.st_mode):
        raise InputError(str(path), None, "is a directory, expected a file")
    if not stat.S_ISREG(info.st_mode):
        raise InputError(str(path), None, "is not a regular file (a FIFO, a device or a socket?)")
    if info.st_size > MAX_INPUT_BYTES:
        raise InputError(str(path), None, f"is {info.st_size} bytes, more than the limit of {MAX_INPUT_BYTES} bytes")
    return path


def read_bytes(path: Path | str) -> bytes:
    """The bytes of a regular input file (see :func:`_checked_input`), every problem one :class:`InputError`."""
    path = _checked_input(path)
    note_input(path)
    try:
        return path.read_bytes()
    except OSError as error:
        raise InputError(str(path), None, error.strerror or str(error)) from None


def read_text(path: Path | str) -> str:
    """The UTF-8 text of a regular input file (see :func:`read_bytes`)."""
    data = read_bytes(path)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise InputError(str(path), f"byte {error.start}", "not UTF-8 text") from None


_INPUTS: set[tuple[int, int]] = set()
_OUTPUTS: dict[tuple[int, int], str] = {}
_COMMAND = [False]


def begin_command() -> None:
    """A command starts (``main`` calls it): from now until :func:`end_command`
    its inputs and outputs are remembered, and no output may replace one of
    them.  Outside a command (the Python API) nothing is remembered."""
    _INPUTS.clear()
    _OUTPUTS.clear()
    _COMMAND[0] = True


def end_command() -> None:
    _INPUTS.clear()
    _OUTPUTS.clear()
    _COMMAND[0] = False


def note_input(path: Path | str) -> None:
    """Remember that this command reads ``path``: no output may replace it."""
    if not _COMMAND[0]:
        return
    try:
        info = os.stat(path)
    except (OSError, ValueError):
        return
    _INPUTS.add((info.st_dev, info.st_ino))


def output_target(path: Path | str) -> Path:
    """Where writing ``path`` writes: a symbolic link is followed (the file it
    names is replaced, the link stays).  A target that is not a regular file
    (a FIFO, a device, ``/proc/self/fd/1``), one of the command's inputs or
    an earlier output of the same command is refused."""
    path = Path(path)
    try:
        target = Path(os.path.realpath(path)) if path.is_symlink() else path
        info = os.stat(target) if target.exists() else None
    except (OSError, ValueError) as error:
        raise InputError(str(path), None, f"cannot write: {getattr(error, 'strerror', None) or error}") from None
    if info is not None and stat.S_ISDIR(info.st_mode):
        raise InputError(str(path), None, "is a directory, expected a file name")
    if info is not None and not stat.S_ISREG(info.st_mode):
        raise InputError(str(path), None, "is not a regular file (a FIFO, a device or a socket?): not replaced")
    if info is not None and (info.st_dev, info.st_ino) in _INPUTS:
        raise InputError(str(path), None, "is one of this command's inputs: not overwritten")
    if info is not None and (info.st_dev, info.st_ino) in _OUTPUTS:
        raise InputError(str(path), None, f"is already this command's output {_OUTPUTS[(info.st_dev, info.st_ino)]!r}")
    return target


def check_writable(path: Path | str) -> Path:
    """The directory of ``path``'s target (:func:`output_target`), after
    checking that a file can be written there (call it before long work, so
    that a bad output name fails first)."""
    target = output_target(path)
    directory = target.parent if str(target.parent) else Path(".")
    try:
        exists = directory.is_dir()
    except (OSError, ValueError):
        exists = False
    if not exists:
        raise InputError(str(path), None, f"directory {str(directory)!r} does not exist")
    if not os.access(directory, os.W_OK):
        raise InputError(str(path), None, f"cannot write in directory {str(directory)!r}")
    if len(target.name.encode()) > 255 - 16:     # room for the temporary file's prefix and suffix
        raise InputError(str(path), None, "the file name is too long")
    try:    # as write_atomically will: a private temporary file there (/proc, /sys, a read-only mount refuse it)
        fd, probe_file = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=directory)
    except OSError as error:
        raise InputError(str(path), None, f"cannot write here: {reason(error)}") from None
    os.close(fd)
    os.unlink(probe_file)
    return directory


def write_atomically(path: Path | str, text: str | bytes) -> None:
    """Write ``text`` (or bytes) to ``path`` (its target: :func:`output_target`)
    through a private temporary file and a rename; the temporary file never
    outlives the call, whatever interrupts it."""
    given = Path(path)
    directory = check_writable(given)
    path = output_target(given)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    except OSError as error:
        raise InputError(str(given), None, f"cannot write here: {error.strerror or error}") from None
    try:
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)  # as open() would create it, not mkstemp's 0600
        binary = isinstance(text, bytes)
        with (os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8")) as handle:
            handle.write(text)  # type: ignore[arg-type]  # bytes to the binary handle, str to the text one
        os.replace(tmp, path)
        if _COMMAND[0]:
            written = os.stat(path)
            _OUTPUTS[(written.st_dev, written.st_ino)] = str(given)
    except BaseException as error:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(error, OSError):
            raise InputError(str(given), None, f"cannot write: {error.strerror or error}") from None
        raise


def distinct_outputs(paths: list) -> None:
    """Refuse two outputs of one command that are the same file (checked before the work)."""
    seen: dict[str, str] = {}
    for path in paths:
        key = os.path.realpath(path)
        if key in seen:
            raise InputError(str(path), None, f"is the same file as the output {seen[key]!r}")
        seen[key] = str(path)


def output_directory(path: Path | str, create: bool = True) -> Path:
    """``path`` as a directory to write into, made if need be (``create=False``:
    only checked, before the work); one :class:`InputError` otherwise."""
    path = Path(path)
    try:
        if not create:
            if path.exists() and not path.is_dir():
                raise FileExistsError
            return path
        path.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise InputError(str(path), None, "is a file, expected a directory") from None
    except (OSError, ValueError) as error:
        raise InputError(str(path), None, f"cannot make this directory: {getattr(error, 'strerror', None) or error}") from None
    if not os.access(path, os.W_OK):
        raise InputError(str(path), None, "cannot write in this directory")
    return path


def cache_directory() -> Path | None:
    """Where entries go: ``PROACTIVE_CACHE_DIR``, else ``$XDG_CACHE_HOME/proactive-logic``,
    else ``~/.cache/proactive-logic``; ``None`` when ``PROACTIVE_CACHE_DIR=off``."""
    chosen = os.environ.get("PROACTIVE_CACHE_DIR")
    if chosen == "off":
        return None
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "proactive-logic"
