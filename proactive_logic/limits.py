"""The limits of the command line's numbers that have no home in the model.

Every number a user gives is bounded, so that no input makes a command run for
hours or take the machine's memory only because it was not refused
(``MAX_LOOKAHEAD`` and ``MAX_LENGTH`` are the model's:
:mod:`proactive_logic.model.conventions`; grid sizes are the sweep's:
:mod:`proactive_logic.scenario.values`).  Each is refused at once, with
exit 2 and the limit, before any work.
"""

from .errors import ModelError
from .vocabulary import PlannerName

DEFAULT_PLANNER = PlannerName.IN_PROCESS
"""``--planner``'s default (docs/planners.md)."""
DEFAULT_TIMEOUT = 60.0
"""``--planner-timeout``'s default: the seconds one plan query may take."""
DEFAULT_DEADLINE = 60.0
"""``recognize --deadline``'s default: the seconds a whole recognition may take."""

MAX_PROVE_STATES = 8
"""``prove --bound``: a bounded query grows as the states squared times K (N = 8, K = 2
takes about a minute a theorem; N = 100,000 took 6 GB before it was refused).  The
unbounded scope covers every size."""
MAX_PROVE_LOOKAHEAD = 6
"""``prove -K``: at N = 4, K = 6 takes about 75 s a theorem, K = 10 more than 300 s and 4 GB."""
MAX_WORKERS = 64
"""``sweep --workers``, ``prove --workers``: each is a process of its own."""
MAX_EXPORT_LIMIT = 10_000_000
"""``export --max-states``: about 10 KB of memory a state while the system is built."""
MAX_PICTURE_STATES = 400
"""``graph``: the most states the free-run may reach to be drawn at all, and ``--max-drawn``'s bound."""
MAX_CHECKS_LIMIT = 100_000
"""``synthesize --max-checks``."""
MAX_SENSITIVITY_LOOKAHEAD = 100
"""``explain --sensitivity``: K is walked value by value, each a run of the pipeline at that K
(hiking: 15 s at K = 100, growing as K squared; K = 10,000 gave no answer in 240 s)."""


def check_sensitivity_lookahead(lookahead: int) -> None:
    """:data:`MAX_SENSITIVITY_LOOKAHEAD`, before any work (:class:`ModelError` naming the limit)."""
    if lookahead > MAX_SENSITIVITY_LOOKAHEAD:
        raise ModelError("lookahead", f"sensitivity walks K value by value, each a run of the pipeline: at most "
                                      f"K = {MAX_SENSITIVITY_LOOKAHEAD}, got {lookahead}")
