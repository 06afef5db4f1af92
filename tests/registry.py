"""The tests' engines and checkers, read from the registries (never listed by hand):
a new engine or checker is then tested wherever its kind is."""

from proactive_logic.engines.protocol import ENGINES
from proactive_logic.loop.check import CHECKERS

ALL_CHECKERS = tuple(str(c) for c in CHECKERS)
"""Every closed-loop checker (``check --checker``)."""
TRACING_CHECKERS = tuple(str(c) for c, entry in CHECKERS.items() if entry.own_traces)
"""The checkers whose counterexamples are their own traces (Storm gives verdicts only)."""
EVERY_ENGINE = tuple(str(n) for n, entry in ENGINES.items() if not entry.scenarios_only)
"""Every engine that takes any system (the factored ASP encoding reads a scenario's rules)."""
