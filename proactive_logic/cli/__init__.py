"""The ``proactive`` command: :mod:`.arguments` (the parser), :mod:`.options`
(shared options, examples, exit codes), :mod:`.commands` and :mod:`.check`
(one thin function per command), :mod:`.common` (what commands share) and
:mod:`.main` (errors to one line and an exit code).

:func:`main` is the entry point: it installs the signal handlers before the
command's modules are imported, so that Ctrl-C (exit 130) or SIGTERM
(exit 143) at any moment, the imports included, ends the command with one
line and no traceback.
"""

from __future__ import annotations

import signal
import sys
from typing import Sequence


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the program is, like Ctrl-C (so every cleanup
    that runs on an interrupt -- temporary files, planner processes -- runs)."""


def _terminate(signum, frame) -> None:
    raise Terminated()


def main(argv: Sequence[str] | None = None) -> int:
    try:
        if signal.getsignal(signal.SIGTERM) is signal.SIG_DFL:
            signal.signal(signal.SIGTERM, _terminate)
    except ValueError:          # not the main thread: leave signals to the caller
        pass
    try:
        from .main import main as run

        return run(argv)
    except KeyboardInterrupt as interrupt:      # only before the command's own handler is reached
        terminated = isinstance(interrupt, Terminated)
        print(f"proactive: {'terminated' if terminated else 'interrupted'}", file=sys.stderr)
        from ..errors import ExitCode

        return int(ExitCode.TERMINATED if terminated else ExitCode.INTERRUPTED)


def __getattr__(name: str):
    if name == "EXAMPLES":          # the command's modules are imported only when asked for
        from .options import EXAMPLES

        return EXAMPLES
    raise AttributeError(name)


__all__ = ["main", "EXAMPLES", "Terminated"]
