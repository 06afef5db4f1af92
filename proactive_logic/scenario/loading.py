"""Opening what the user names on the command line: an explicit-system JSON
file, a scenario directory, or a scenario's ``scenario.toml``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError, ModelError
from ..io.explicit_json import read_explicit_system
from ..io.files import exists, is_dir
from ..model.system import DynamicSystem, ExplicitSystem, StateKey
from ..io.resources import builtin_scenario, missing, resolve
from .scenario_toml import read_scenario
from .spec import Scenario
from .system import ScenarioSystem


@dataclass(frozen=True)
class Loaded:
    """A system with what the commands need to know about where it came from."""

    source: str
    system: DynamicSystem
    lookahead: int
    scenario: Scenario | None = None

    @property
    def initial(self) -> str | None:
        """The name of the state commands start at unless told another: the scenario's
        initial state, or an explicit system's ``initial``."""
        return self.system.initial_name

    def state(self, name: str) -> StateKey:
        try:
            return self.system.state_named(name)
        except ModelError as error:
            raise InputError.from_model(self.source, error) from None

    def all_states(self) -> list[StateKey]:
        if isinstance(self.system, ExplicitSystem):
            return list(self.system.states)
        return [self.system.state_named(n) for n in self.scenario.states]  # type: ignore[union-attr]


def load(path: str | Path) -> Loaded:
    """A scenario directory, its ``scenario.toml`` or an explicit-system JSON file,
    or a built-in example by name (:func:`~proactive_logic.io.resources.resolve`)."""
    path = resolve(path)
    if not exists(path):
        raise InputError(str(path), None, missing())
    if is_dir(path) or path.suffix == ".toml":
        scenario = read_scenario(path)
        return Loaded(scenario.file, ScenarioSystem(scenario), scenario.lookahead, scenario)
    system = read_explicit_system(path)
    return Loaded(str(path), system, system.lookahead)


def load_scenario(path: str | Path | None) -> Loaded:
    loaded = load(path if path is not None else builtin_scenario())
    if loaded.scenario is None:
        raise InputError(loaded.source, None, "expected a scenario directory, got an explicit system")
    return loaded
