"""How many cases a property test draws in the test profile (``PROACTIVE_TEST_PROFILE``,
tests/conftest.py): the long profile's number, a third of it by default."""

import os

PROFILE = os.environ.get("PROACTIVE_TEST_PROFILE", "default")
LONG = PROFILE == "long"


def examples(n: int) -> int:
    """``n`` cases in the long profile, ``n // 3`` (at least 1) in the default one."""
    return n if LONG else max(1, n // 3)
