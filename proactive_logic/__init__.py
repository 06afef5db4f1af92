"""proactive-logic: proactive robots (HIRR, EqM and their integration), exact and solver-checked.

The most used names::

    from proactive_logic import load, ReferenceEngine, ExplicitSystem, Opportunity
"""

__version__ = "0.1.0"

from .scenario.builder import ScenarioBuilder  # noqa: E402
from .model.conventions import DEFAULT, Conventions, DeadEnd  # noqa: E402
from .model.opportunity import Evaluation, Opportunity, choose
from .engines.reference import ReferenceEngine  # noqa: E402
from .errors import ExitCode, InputError, ModelError, ProactiveError  # noqa: E402
from .io.explicit_json import read_explicit_system, write_explicit_system  # noqa: E402
from .scenario.loading import builtin_scenario, load  # noqa: E402
from .model.system import DynamicSystem, ExplicitState, ExplicitSystem, Goal, Literal  # noqa: E402
from .scenario.reading import read_scenario  # noqa: E402
from .scenario.spec import Scenario  # noqa: E402
from .scenario.system import ScenarioSystem
from .model.slice import explicit_slice  # noqa: E402

__all__ = [
    "DEFAULT", "Conventions", "DeadEnd", "Evaluation", "Opportunity", "ReferenceEngine", "choose",
    "ExitCode", "InputError", "ModelError", "ProactiveError", "read_explicit_system", "write_explicit_system",
    "builtin_scenario", "load", "DynamicSystem", "ExplicitState", "ExplicitSystem", "Goal", "Literal",
    "Scenario", "read_scenario", "ScenarioSystem", "explicit_slice", "ScenarioBuilder",
]
