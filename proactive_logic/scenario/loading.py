"""Opening what the user names on the command line: an explicit-system JSON
file, a scenario directory, or a scenario's ``scenario.toml``."""

from __future__ import annotations

import shlex
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError, ModelError
from ..io.explicit_json import read_explicit_system
from ..io.files import exists, is_dir
from ..model.slice import ExplicitSlice, numbered, outside_slice
from ..model.system import DynamicSystem, StateKey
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
        """Every named state (an explicit system's every state)."""
        return [self.system.state_named(n) for n in self.system.state_names()]

    def slice_states(self) -> list[StateKey]:
        """The states a slice (``proactive export --slice``) was made for; empty for a whole system."""
        return list(self.system.slice.states) if isinstance(self.system, ExplicitSlice) else []

    def inside_slice(self, states, lookahead: int, where: str, labels: dict | None = None) -> None:
        """On a slice, every state asked about must be answerable from what it lists
        (:func:`~proactive_logic.model.slice.outside_slice`); else one line that says so."""
        system = self.system
        if not isinstance(system, ExplicitSlice):
            return
        own = set(self.slice_states())
        for s in states:
            if outside_slice(system, s, lookahead):
                shown_as = (labels or {}).get(s, system.label(s))
                # the slice numbers u1, u2, ... within itself: the scenario knows such a state by its atoms
                again = shown_as if s in own or not numbered(shown_as) else \
                    "{" + ", ".join(sorted(system.atoms(s))) + "}"
                raise InputError(self.source, where,
                                 f"{shown_as} lies outside the exported slice (EqM there at K = {lookahead} reads "
                                 f"states whose free-run or actions the slice left out; export the whole system "
                                 f"without --slice, or a slice at this state with --slice --state {shlex.quote(again)})")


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
