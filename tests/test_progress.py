"""The progress bar: drawn on a terminal after a delay, never in a pipe or a file."""

import io

from proactive_logic.progress import Progress


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_drawn_on_a_terminal_and_erased():
    stream = Terminal()
    with Progress(4, "prove", stream=stream, delay=0) as p:
        for _ in range(4):
            p.advance(note="x")
    text = stream.getvalue()
    assert "prove [" in text and "4/4" in text and text.endswith("\r")


def test_silent_when_not_a_terminal_or_quick():
    stream = io.StringIO()
    with Progress(3, "check", stream=stream, delay=0) as p:
        p.advance()
    assert stream.getvalue() == ""
    tty = Terminal()
    with Progress(3, "check", stream=tty, delay=60) as p:
        p.advance()
    assert tty.getvalue() == ""


def test_a_single_long_item_still_shows_time_passing():
    import time

    stream = Terminal()
    with Progress(1, "prove", stream=stream, delay=0, tick=0.01) as p:
        p.working_on("one long theorem")
        time.sleep(0.1)
    assert stream.getvalue().count("one long theorem") >= 3  # redrawn by the ticker, not only by advance()
