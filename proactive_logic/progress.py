"""A progress bar on standard error, for work that takes more than a couple of seconds.

It draws only when standard error is a terminal, and only once the work has
run for ``delay`` seconds (2 by default, or ``PROACTIVE_PROGRESS_DELAY``), so quick commands, pipes, files and
CI logs never see it.  A background ticker redraws it twice a second, so a
single long item (one proof at a large bound, the planner calls of a loop)
still shows time passing; it erases itself when done.  ``done/total`` counts
finished items; the note names the one in progress.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from typing import Callable, Iterable, Iterator, TextIO, TypeVar

T = TypeVar("T")

WIDTH = 28
LINE = 100
"""The longest bar line; one column less than the terminal when it is narrower."""


class Progress:
    def __init__(self, total: int, what: str, stream: TextIO | None = None, delay: float | None = None,
                 enabled_here: bool = True, tick: float = 0.5) -> None:
        self.total = max(total, 1)
        self.what = what
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled_here and bool(getattr(self.stream, "isatty", lambda: False)())
        self.line = max(20, min(LINE, terminal_columns(self.stream, LINE + 1) - 1))
        self.delay = delay if delay is not None else _delay()
        self.tick = tick
        self.start = time.monotonic()
        self.done = 0
        self.note = ""
        self.drawn = False
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    @classmethod
    def silent(cls) -> "Progress":
        """A bar that never draws: for callers that show no progress."""
        return cls(1, "", enabled_here=False)

    def __enter__(self) -> "Progress":
        if self.enabled:
            self._thread = threading.Thread(target=self._ticker, daemon=True)
            self._thread.start()
        return self

    @staticmethod
    def each_of(progress: "Progress | None", items: Iterable[T], name: Callable[[T], str]) -> Iterator[T]:
        """The items in order, ``progress`` (if any) naming the one being worked on
        and counting it done when the next is asked for."""
        for item in items:
            if progress is not None:
                progress.working_on(name(item))
            yield item
            if progress is not None:
                progress.advance()

    def part(self, name: str) -> "Part":
        """A bar for one item of this one's: its notes shown here after ``name``
        (its own counts are not: this bar counts the items)."""
        return Part(self, name)

    def working_on(self, note: str) -> None:
        """Name the item now in progress."""
        self.note = note
        self._draw()

    def advance(self, step: int = 1, note: str | None = None) -> None:
        """One more item finished (``note``: the next one, if known)."""
        self.done = min(self.done + step, self.total)
        if note is not None:
            self.note = note
        self._draw()

    def _ticker(self) -> None:
        while not self._stop.wait(self.tick):
            self._draw()

    def _draw(self) -> None:
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.start
        if elapsed < self.delay:
            return
        filled = WIDTH * self.done // self.total
        bar = "#" * filled + "." * (WIDTH - filled)
        line = f"{self.what} [{bar}] {self.done}/{self.total} {elapsed:.0f} s {self.note}"[: self.line]
        with self._lock:
            if self._stop.is_set():
                return
            self.stream.write("\r" + line.ljust(self.line))
            self.stream.flush()
            self.drawn = True

    def __exit__(self, *exc) -> None:
        with self._lock:
            self._stop.set()
            if self.drawn:
                self.stream.write("\r" + " " * self.line + "\r")
                self.stream.flush()
        if self._thread is not None:
            self._thread.join()


def _delay() -> float:
    """``PROACTIVE_PROGRESS_DELAY`` seconds (default 2): how long work runs before its bar shows."""
    try:
        return max(0.0, float(os.environ.get("PROACTIVE_PROGRESS_DELAY", "2")))
    except ValueError:
        return 2.0


class Part:
    """What :meth:`Progress.part` gives: the interface of a bar, whose notes go
    to the bar of the whole (``check --all``: each check's phase and counts)."""

    def __init__(self, whole: Progress, name: str) -> None:
        self.whole, self.name = whole, name
        self.total = self.done = 0

    def working_on(self, note: str) -> None:
        self.whole.working_on(f"{self.name}: {note}")

    def advance(self, step: int = 1, note: str | None = None) -> None:
        self.done += step
        if note is not None:
            self.working_on(note)


def terminal_columns(stream: TextIO, fallback: int) -> int:
    """The width of the terminal ``stream`` writes to: ``COLUMNS`` if set, else
    that terminal's (a bar on standard error is sized by its own terminal, not by
    standard output's, which may be a file), else ``fallback``.  The one width
    every table, paragraph, help text and bar is fitted to."""
    given = os.environ.get("COLUMNS", "")
    if given.isdigit() and int(given) > 0:
        return int(given)
    try:
        return os.get_terminal_size(stream.fileno()).columns or fallback
    except (AttributeError, OSError, ValueError):
        return fallback
