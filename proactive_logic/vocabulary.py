"""The toolkit's vocabularies, one enum each: every command-line choice, JSON
value and file keyword that names an engine, an encoding, a mode, a policy, a
checker, a picture format or a proof outcome comes from here.

The enums are :class:`~enum.StrEnum`: a member *is* its spelling (``Mode.EQM
== "eqm"``), so JSON and messages print the word and files compare directly.
:func:`words` is what help texts and error messages list.  The exit codes are
:class:`proactive_logic.errors.ExitCode`.
"""

from __future__ import annotations

from enum import StrEnum
from typing import Iterable


class EngineName(StrEnum):
    """The EqM engines (``--engine``; ``crosscheck --engines``)."""

    REFERENCE = "reference"
    VECTOR = "vector"
    ASP = "asp"
    ASP_FACTORED = "asp-factored"
    SMT = "smt"


class AspEncoding(StrEnum):
    """The ASP encodings (``--asp-encoding``, ``export-facts --encoding``).

    ``--engine asp --asp-encoding factored`` is the engine ``asp-factored``:
    :func:`engine_name` is the one place that says so."""

    EXPLICIT = "explicit"
    FACTORED = "factored"


def engine_name(engine: str, encoding: str = AspEncoding.EXPLICIT) -> EngineName:
    """The engine that ``--engine E --asp-encoding X`` names."""
    name = EngineName(engine)
    if name is EngineName.ASP and AspEncoding(encoding) is AspEncoding.FACTORED:
        return EngineName.ASP_FACTORED
    return name


CLI_ENGINES = (EngineName.REFERENCE, EngineName.VECTOR, EngineName.ASP, EngineName.SMT)
"""The spellings ``--engine`` takes (the factored encoding is ``--asp-encoding``)."""

ENGINE_DOES: dict[EngineName, str] = {
    EngineName.REFERENCE: "the definitions, exact, memoised (the reference)",
    EngineName.VECTOR: "the same definitions per state for all actions at once (numpy)",
    EngineName.ASP: "clingo on the explicit encoding (encodings/asp/)",
    EngineName.ASP_FACTORED: "clingo on the factored encoding, which reads a scenario's rules",
    EngineName.SMT: "z3 on exact reals (SMT-LIB)",
}
"""What each engine is, one line: ``--help`` and the registry
(:data:`proactive_logic.engines.protocol.ENGINES`) read it here, where the parser
can without importing an engine."""


class Mode(StrEnum):
    """The paper's three proactive systems (section 4) and early integration
    (its future work, ``docs/early-integration.md``): ``run --mode``, a run's ``mode``."""

    HIRR = "hirr"
    EQM = "eqm"
    INTEGRATED = "integrated"
    EARLY = "early"


class PolicyName(StrEnum):
    """Who acts in the closed loop (``check --policy``): nobody, or a mode."""

    NONE = "none"
    HIRR = "hirr"
    EQM = "eqm"
    INTEGRATED = "integrated"
    EARLY = "early"

    @property
    def mode(self) -> Mode | None:
        return None if self is PolicyName.NONE else Mode(self.value)


class Source(StrEnum):
    """Where an opportunity comes from: EqM's pool, or HIRR's proposal (Algorithm 3)."""

    EQM = "eqm"
    HIRR = "hirr"


class RecognitionMethod(StrEnum):
    """How HIRR recognises the intention (``recognize --method``, ``[hirr] method``)."""

    SHORTEST_PLAN = "shortest-plan"      # the paper's Algorithm 1: the unique cheapest remaining plan
    COST_DIFFERENCE = "cost-difference"  # Ramírez and Geffner (2010): the posterior from cost differences
    LANDMARK = "landmark"                # Pereira, Oren and Meneguzzi (2017): goal completion h_gc
    LANDMARK_UNIQUENESS = "landmark-uniqueness"  # the same paper: landmark uniqueness h_uniq
    RELAXED_PLAN = "relaxed-plan"        # after Ramírez and Geffner (2009): observations in a relaxed plan

    @property
    def reads_history(self) -> bool:
        """Whether the method reads the human's observed actions (an ordered
        subsequence of their plan from the run's first state), not only the state."""
        return self is not RecognitionMethod.SHORTEST_PLAN

    @property
    def heuristic(self) -> bool:
        """Whether it scores goals on the delete relaxation (:mod:`~proactive_logic.hirr.heuristic_recognition`)."""
        return self in (RecognitionMethod.LANDMARK, RecognitionMethod.LANDMARK_UNIQUENESS,
                        RecognitionMethod.RELAXED_PLAN)


class Checker(StrEnum):
    """The closed-loop property checkers (``check --checker``)."""

    ASP = "asp"
    EXPLICIT = "explicit"
    STORM = "storm"


CHECKER_DOES: dict[Checker, str] = {
    Checker.ASP: "clingo, encodings/asp/loop.lp (bounded, acyclic) and lasso.lp (cycles); shortest counterexamples",
    Checker.EXPLICIT: "Python, progression (bounded, acyclic) and the formula's automaton in product (cycles)",
    Checker.STORM: "Storm through stormpy (pip install 'proactive-logic[storm]'), the loop as an MDP and LTL "
                   "by its own automata; its verdict, the explicit checker's counterexample",
}
"""What each checker is, one line: ``--help`` and the registry
(:data:`proactive_logic.loop.check.CHECKERS`) read it here."""


def described(names: dict[str, str]) -> str:
    """``name: what it does; ...`` for a ``--help`` text."""
    return "; ".join(f"{n}: {does}" for n, does in names.items())


class PictureFormat(StrEnum):
    """``graph --format``."""

    SVG = "svg"
    PNG = "png"
    DOT = "dot"


class Outcome(StrEnum):
    """A theorem's outcome in ``proactive prove``."""

    PROVED = "proved"
    REFUTED = "refuted"
    UNKNOWN = "unknown"


def words(values: Iterable[str]) -> str:
    """``a, b, c``: the spellings of an enum (or any choices) for messages and help."""
    return ", ".join(str(v) for v in values)


COLLECTIVE = "+"
"""Joins the humans of a collective intention: ``ann+ben`` (``[hirr] collaboration``)."""

NO_INTENTION = "none"
"""How every table and answer writes "no unique intention" (the paper's tables write "?")."""


def count(n: int, word: str, plural: str | None = None) -> str:
    """``1 theorem``, ``2 theorems``, ``1,124 states``: a number and its noun, agreed."""
    return f"{n:,} {word if n == 1 else plural or word + 's'}"


class PlannerName(StrEnum):
    """HIRR's planners (``--planner``; any other unified-planning engine name is passed on)."""

    IN_PROCESS = "in-process"            # the task grounded once by Fast Downward's translator, searched here
    FAST_DOWNWARD = "fast-downward-opt"  # one Fast Downward process per query (unified-planning's engine)


class PlanStatus(StrEnum):
    """What a plan query answered: the one vocabulary of plan statuses."""

    SOLVED = "solved"
    FULFILLED = "fulfilled"    # the goal holds already: the empty plan, not an intention
    UNSOLVABLE = "unsolvable"  # proved by the search or the planner
    BUDGET = "budget"          # cut short (a node budget or a time limit): bounds only, never "unsolvable"
