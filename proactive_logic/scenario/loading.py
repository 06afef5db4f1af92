"""Opening what the user names on the command line: an explicit-system JSON
file, a scenario directory, or a scenario's ``scenario.toml``."""

from __future__ import annotations

import os
import shlex
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError, ModelError
from ..io.explicit_json import read_explicit_system
from ..io.files import exists, is_dir
from ..model.slice import ExplicitSlice, outside_slice, state_by_name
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
    _found: dict = field(default_factory=dict, compare=False, repr=False)   # unnamed states looked up by name

    @property
    def initial(self) -> str | None:
        """The name of the state commands start at unless told another: the scenario's
        initial state, or an explicit system's ``initial``."""
        return self.system.initial_name

    @property
    def roots(self) -> list[StateKey]:
        """The states a scenario's whole system is reached from: its initial state, then its named states."""
        scenario = self.scenario
        if scenario is None:
            return []
        return list(dict.fromkeys([*([scenario.states[scenario.initial]] if scenario.initial else []),
                                   *scenario.states.values()]))

    def state_and_name(self, name: str, max_states: int | None = None) -> tuple[StateKey, str]:
        """The state ``name`` names and the name answers call it: a state the
        system names, or one it does not name by the name every table gives
        it (``u`` and digits) or by its atoms (``{a, b}``, among the states
        reachable from :attr:`roots`, at most ``max_states`` of them,
        :func:`~proactive_logic.model.slice.state_by_name`)."""
        try:
            return self.system.state_named(name), name
        except ModelError as unknown:
            if name in self._found:
                return self._found[name]
            scenario = self.scenario
            named = {} if scenario is None else {atoms: n for n, atoms in scenario.states.items()}
            try:
                found = state_by_name(self.system, name, named, self.roots,
                                      *([max_states] if max_states is not None else []))
            except ModelError as error:
                raise InputError.from_model(self.source, error) from None
            if found is None:
                raise InputError.from_model(self.source, unknown) from None
            self._found[name] = found
            return found

    def state(self, name: str) -> StateKey:
        return self.state_and_name(name)[0]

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
        for s in states:
            if outside_slice(system, s, lookahead):
                shown_as = (labels or {}).get(s, system.label(s))
                raise InputError(self.source, where,
                                 f"{shown_as} lies outside the exported slice (EqM there at K = {lookahead} reads "
                                 f"states whose free-run or actions the slice left out; export the whole system "
                                 f"without --slice, or a slice at this state with --slice --state {shlex.quote(shown_as)})")


def load(path: str | Path, index: bool = False) -> Loaded:
    """A scenario directory, its ``scenario.toml`` or an explicit-system JSON file,
    or a built-in example by name (:func:`~proactive_logic.io.resources.resolve`);
    ``index``: a large explicit file gets its index once read (:mod:`~proactive_logic.io.explicit_index`)."""
    path = resolve(path)
    if not exists(path):
        raise InputError(str(path), None, missing())
    if is_dir(path) or path.suffix == ".toml":
        scenario = read_scenario(path)
        return Loaded(scenario.file, ScenarioSystem(scenario), scenario.lookahead, scenario)
    system = read_explicit_system(path, index)
    return Loaded(str(path), system, system.lookahead)


def load_cone(path: str | Path, state: str | None, lookahead: int | None) -> Loaded | None:
    """The K-step cone of ``state`` (``None``: the file's initial state) of a large indexed explicit
    file (:mod:`~proactive_logic.io.cone`), as a slice; ``None`` when there is no usable index, or
    ``path`` is not such a file: then :func:`load` it (with ``index=True``)."""
    path = resolve(path)
    if not exists(path) or is_dir(path) or path.suffix == ".toml":
        return None
    from ..io.explicit_index import INDEX_BYTES
    if os.path.getsize(path) < INDEX_BYTES:
        return None
    from ..io.cone import read_cone
    system = read_cone(path, state, lookahead)
    return None if system is None else Loaded(str(path), system, system.lookahead)


def load_scenario(path: str | Path | None) -> Loaded:
    loaded = load(path if path is not None else builtin_scenario())
    if loaded.scenario is None:
        raise InputError(loaded.source, None, "expected a scenario directory, got an explicit system")
    return loaded
