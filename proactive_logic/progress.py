"""A progress bar on standard error, for work that takes more than a couple of seconds.

It draws only when standard error is a terminal, and only once the work has
run for ``delay`` seconds (2 by default), so quick commands, pipes, files and
CI logs never see it; it erases itself when done.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

WIDTH = 28


class Progress:
    def __init__(self, total: int, what: str, stream: TextIO | None = None, delay: float = 2.0,
                 enabled_here: bool = True) -> None:
        self.total = max(total, 1)
        self.what = what
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled_here and bool(getattr(self.stream, "isatty", lambda: False)())
        self.delay = delay
        self.start = time.monotonic()
        self.done = 0
        self.drawn = False

    def __enter__(self) -> "Progress":
        return self

    def advance(self, step: int = 1, note: str = "") -> None:
        self.done = min(self.done + step, self.total)
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.start
        if elapsed < self.delay:
            return
        filled = WIDTH * self.done // self.total
        bar = "#" * filled + "." * (WIDTH - filled)
        line = f"\r{self.what} [{bar}] {self.done}/{self.total} {elapsed:.0f} s {note}"[:100]
        self.stream.write(line.ljust(100))
        self.stream.flush()
        self.drawn = True

    def __exit__(self, *exc) -> None:
        if self.drawn:
            self.stream.write("\r" + " " * 100 + "\r")
            self.stream.flush()
