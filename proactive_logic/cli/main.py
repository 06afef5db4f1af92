"""``proactive``'s entry point: parse, run the command, turn every error into
one line and its exit code (:mod:`proactive_logic.errors`)."""

from __future__ import annotations

import os
import sys
from typing import Sequence

from ..errors import ExitCode, InputError, ModelError, ProactiveError, one_line
from ..io.files import begin_command, end_command
from . import note_interrupt
from .arguments import build_parser

FLAGS = {"state": "--state", "policy": "--policy", "lookahead": "--lookahead", "length": "--length",
         "engine": "--engine", "checker": "--checker"}
"""Errors of the layers below name a parameter (``state``); on the command line
the user gave it as a flag.  A file's key of the same name is not a flag: only
errors that name no file are rewritten, and ``state`` (no file has a key of
that name: it is the state a command was asked about)."""


def _as_given(error: ProactiveError) -> ProactiveError:
    if isinstance(error, ModelError) and error.place in FLAGS:
        return ModelError(FLAGS[error.place], error.problem)
    if isinstance(error, InputError) and (error.file is None or error.place == "state") and error.place in FLAGS:
        return type(error)(error.file, FLAGS[error.place], error.problem)
    return error


def main(argv: Sequence[str] | None = None) -> int:
    begin_command()
    try:
        return _main(argv)
    finally:
        end_command()


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as done:  # --help, --version, or a usage error (already printed)
        return int(done.code or 0)
    if args.command is None:
        parser.print_help()
        return ExitCode.BAD_INPUT
    try:
        return int(args.func(args))
    except ProactiveError as error:
        print(f"proactive: {one_line(str(_as_given(error)))}", file=sys.stderr)
        return int(error.exit_code)
    except KeyboardInterrupt as interrupt:
        return _interrupted(type(interrupt).__name__)
    except BrokenPipeError:
        return int(ExitCode.OK)
    except Exception as error:  # a bug: one line, unless debugging
        wrapped = _wrapped_interrupt(error)
        if wrapped is not None:
            return _interrupted(wrapped)
        if os.environ.get("PROACTIVE_DEBUG"):
            raise
        print(one_line(f"proactive: internal error: {type(error).__name__}: {error}") +
              " (set PROACTIVE_DEBUG=1 for a traceback)", file=sys.stderr)
        return int(ExitCode.INTERNAL)


def _interrupted(name: str) -> int:
    note_interrupt()
    if name == "Terminated":    # SIGTERM (proactive_logic.cli.Terminated)
        print("proactive: terminated", file=sys.stderr)
        return int(ExitCode.TERMINATED)
    print("proactive: interrupted", file=sys.stderr)
    return int(ExitCode.INTERRUPTED)


def _wrapped_interrupt(error: BaseException) -> str | None:
    """The interrupt an error stands for, if any: a Ctrl-C that lands while
    ctypes converts a solver call's arguments comes out as ``ArgumentError:
    argument 2: KeyboardInterrupt: ``, with the interrupt only in its text;
    elsewhere it is the error's cause or context."""
    seen = set()
    while error is not None and id(error) not in seen:
        seen.add(id(error))
        if isinstance(error, KeyboardInterrupt):
            return type(error).__name__
        if type(error).__name__ == "ArgumentError":
            for name in ("Terminated", "KeyboardInterrupt"):
                if f": {name}:" in str(error) or str(error).startswith(f"{name}:"):
                    return name
        error = error.__cause__ or error.__context__
    return None
