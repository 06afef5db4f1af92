"""cvc5's answers from a process of its own (:mod:`.cvc5_worker`).

cvc5's Python API keeps Python's lock while it checks, so in this process a
signal would wait for the check to end (24.7 s on one theorem).  Here the
command only waits for a line on a pipe, which a signal interrupts at once;
the cvc5 process is then killed.  One process serves every query of a command
(it starts at the first, in about 0.2 s, and ends with the command); it runs in
a session of its own, so a terminal's Ctrl-C reaches only the command, which
decides.  A cvc5 crash is a :class:`~proactive_logic.errors.SolverError`, never
an answer, and never the command's crash.
"""

from __future__ import annotations

import atexit
import json
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

from ..errors import SolverError

WORKER = Path(__file__).with_name("cvc5_worker.py")

_process: subprocess.Popen | None = None
_errors = None  # the process's standard error: an unnamed temporary file, its own
_turn = threading.Lock()


def answers(script: str, timeout_ms: int | None, options: dict | None = None) -> list[str]:
    """cvc5's answer to each ``check-sat`` of ``script`` up to the first that is not ``unsat``
    (one query at a time: threads that prove at once take turns); ``options``: cvc5's
    options by name (e.g. ``{"finite-model-find": "true"}``)."""
    return reply(script, timeout_ms, options)["answers"]


def reply(script: str, timeout_ms: int | None, options: dict | None = None, model: list[str] | None = None) -> dict:
    """The worker's whole reply (see :mod:`.cvc5_worker`): the answers, and with ``model``
    (function names) the countermodel's universes and tables when the last answer is sat."""
    with _turn:
        return _reply({"script": script, "timeout_ms": timeout_ms, "options": options or {}, "model": model or []})


def _reply(request: dict) -> dict:
    process = _running()
    try:
        process.stdin.write(json.dumps(request) + "\n")
        process.stdin.flush()
        line = process.stdout.readline()
    except BrokenPipeError:
        line = ""
    except BaseException:  # a signal (or anything else) while cvc5 works: it stops with the command
        stop()
        raise
    if not line:
        raise SolverError("cvc5", f"the cvc5 process ended without an answer{_last_words()}")
    try:
        got = json.loads(line)
    except ValueError:
        stop()
        raise SolverError("cvc5", f"the cvc5 process answered something else than its reply: {line[:80]!r}") from None
    if "error" in got:
        raise SolverError("cvc5", got["error"])
    return got


def _running() -> subprocess.Popen:
    global _process, _errors
    if _process is not None and _process.poll() is None:
        return _process
    stop()
    _errors = tempfile.TemporaryFile()
    try:
        _process = subprocess.Popen([sys.executable, str(WORKER)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                    stderr=_errors, text=True, start_new_session=True)
    except OSError as error:
        raise SolverError("cvc5", f"could not start the cvc5 process: {error.strerror or error}") from None
    return _process


def _last_words() -> str:
    """The ended process's exit code and the last line it wrote to its standard error."""
    process = _process
    if process is None:
        return ""
    code = process.wait()
    text = ""
    if _errors is not None:
        _errors.seek(0)
        text = " ".join((_errors.read().decode(errors="replace").strip().splitlines() or [""])[-1].split())
    stop()
    return f" (exit {code}{': ' + text if text else ''})"


def stop() -> None:
    """Kill the cvc5 process, if there is one (at a signal, and when the command ends)."""
    global _process, _errors
    process, _process = _process, None
    errors, _errors = _errors, None
    if process is not None:
        if process.poll() is None:
            process.kill()
        process.wait()
    for stream in (process.stdin, process.stdout) if process is not None else ():
        try:
            stream.close()
        except OSError:
            pass
    if errors is not None:
        errors.close()


atexit.register(stop)
