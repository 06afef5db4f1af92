"""The scenario file (TOML): what PDDL cannot say.

A scenario directory holds ``scenario.toml`` next to the PDDL domain and
problem it names.  The format, key by key, is documented in
``docs/scenario-format.md``; :func:`read_scenario` checks every key, every
atom against the PDDL predicates and objects, and every name, and reports
the first problem as one :class:`~proactive_logic.errors.InputError`.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any, Mapping

from ..des_change import DesChange
from ..errors import InputError, ModelError
from ..exact import parse_degree
from ..io.files import read_text
from ..model import Atoms, Goal, Literal
from .atoms import Condition, Effect, Pattern, ground_text, parse_literal, split_atom
from .pddl import PddlModel

FORMAT = "proactive-logic/scenario@1"
SCENARIO_FILE = "scenario.toml"
COMBINE_MODES = ("first", "min", "product")
RUN_MODES = ("hirr", "eqm", "integrated")
MERGED_BY_NAME = {"free_run": "name", "runs": "label"}


@dataclass(frozen=True)
class Clock:
    """A step counter carried by every state as the atom ``atom(t)``.

    The free-run advances it by one per step from ``start``; a state at time
    ``end`` has no free-run successor (the scenario ends there).
    """

    atom: str
    start: int
    end: int

    def atom_at(self, t: int) -> str:
        return ground_text(self.atom, (str(t),))

    def time_of(self, atoms: Atoms) -> int:
        for atom in atoms:
            predicate, args = split_atom(atom)
            if predicate == self.atom:
                return int(args[0])
        raise ModelError("state", f"has no {self.atom}(t) atom")


@dataclass(frozen=True)
class FreeRunRule:
    """``if`` condition holds (at one of the times ``at``): one of the ``then`` branches happens."""

    name: str
    at: frozenset[int] | None
    condition: Condition
    branches: tuple[Effect, ...]


@dataclass(frozen=True)
class DesRule:
    name: str
    condition: Condition
    value: Fraction


@dataclass(frozen=True)
class Desirability:
    """Des from rules: ``combine`` is ``first`` (the first matching rule's value),
    ``min`` or ``product`` (of all matching values); ``default`` when none matches.
    ``table`` gives the value of named states outright."""

    combine: str
    default: Fraction
    rules: tuple[DesRule, ...]
    table: Mapping[str, Fraction]


@dataclass(frozen=True)
class SchemeSpec:
    """An EqM action scheme: a robot PDDL action, optionally with several outcomes."""

    name: str
    action: str
    outcomes: tuple[Effect, ...] | None
    describe: str


@dataclass(frozen=True)
class ObservedRun:
    """A labelled sequence of named states; ``mode`` is the proactive system
    (``hirr``, ``eqm``, ``integrated``) whose run it records, if any."""

    label: str
    states: tuple[str, ...]
    mode: str | None = None


@dataclass(frozen=True)
class Scenario:
    name: str
    file: str
    directory: Path
    pddl: PddlModel
    horizon: int
    human_actions: tuple[str, ...]
    robot_actions: tuple[str, ...]
    clock: Clock | None
    free_run: tuple[FreeRunRule, ...]
    desirability: Desirability
    schemes: tuple[SchemeSpec, ...]
    goals: tuple[Goal, ...]
    states: Mapping[str, Atoms]
    runs: tuple[ObservedRun, ...]
    des_change: DesChange
    ignorable: tuple[str, ...] = ()
    initial: str | None = None
    """The name of the state given as ``init = true`` (the PDDL problem's initial state)."""
    """Communications the human may ignore in the closed loop: scheme names, and
    ``tell`` for HIRR's messages (see :mod:`proactive_logic.loop.closed_loop`)."""

    def run(self, label: str | None, mode: str | None = None) -> ObservedRun:
        if label is None:
            for run in self.runs:
                if mode is not None and run.mode == mode:
                    return run
            return self.runs[0]
        for run in self.runs:
            if run.label == label:
                return run
        raise InputError(self.file, "runs", f"no observed run labelled {label!r} (have {', '.join(r.label for r in self.runs)})")


class _Reader:
    """Walks the TOML document, naming the key path in every error."""

    def __init__(self, file: str) -> None:
        self.file = file

    def fail(self, place: str, problem: str) -> InputError:
        return InputError(self.file, place, problem)

    def table(self, data: Any, place: str, allowed: set[str], required: set[str] = frozenset()) -> dict:
        if not isinstance(data, dict):
            raise self.fail(place, f"expected a table, got {type(data).__name__}")
        for key in data:
            if key not in allowed:
                raise self.fail(_join(place, key), f"unknown key (expected one of {', '.join(sorted(allowed))})")
        for key in sorted(required):
            if key not in data:
                raise self.fail(place or "top level", f"missing key {key!r}")
        return data

    def tables(self, value: Any, place: str) -> list:
        if not isinstance(value, list):
            raise self.fail(place, f"expected an array of tables ([[{place}]])")
        return value

    def string(self, value: Any, place: str) -> str:
        if not isinstance(value, str):
            raise self.fail(place, f"expected a string, got {type(value).__name__}")
        return value

    def strings(self, value: Any, place: str) -> list[str]:
        if not isinstance(value, list):
            raise self.fail(place, f"expected a list of strings, got {type(value).__name__}")
        return [self.string(v, f"{place}[{i}]") for i, v in enumerate(value)]

    def integer(self, value: Any, place: str, minimum: int | None = None) -> int:
        if not isinstance(value, int) or isinstance(value, bool):
            raise self.fail(place, f"expected a whole number, got {value!r}")
        if minimum is not None and value < minimum:
            raise self.fail(place, f"must be >= {minimum}, got {value}")
        return value

    def degree(self, value: Any, place: str) -> Fraction:
        try:
            return parse_degree(value)
        except ValueError as error:
            raise self.fail(place, str(error)) from None


def _join(place: str, key: object) -> str:
    return f"{place}.{key}" if place else str(key)


def read_scenario(path: Path | str) -> Scenario:
    """Read a scenario directory (or its ``scenario.toml``)."""
    path = Path(path)
    file = path / SCENARIO_FILE if path.is_dir() else path
    data = _load_toml(file, ())
    try:
        return _build(data, file)
    except ModelError as error:
        raise InputError.from_model(str(file), error) from None


def _load_toml(file: Path, chain: tuple[Path, ...]) -> dict:
    """The file's TOML, merged over the scenario it ``extends`` (if any).

    Merging: tables merge key by key; ``[[free_run]]`` rules and
    ``[[desirability.rule]]`` rules replace the parent's rule of the same
    ``name`` (others are appended), ``[[runs]]`` likewise by ``label``; any
    other value replaces the parent's.  ``domain`` and ``problem`` stay
    relative to the file that names them.
    """
    text = read_text(file)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputError(str(file), None, f"malformed TOML: {error}") from None
    for key in ("domain", "problem"):
        if isinstance(data.get(key), str):
            data[key] = str(file.parent / data[key])
    parent_name = data.pop("extends", None)
    if parent_name is None:
        return data
    if not isinstance(parent_name, str):
        raise InputError(str(file), "extends", "expected the path of a scenario file")
    parent = (file.parent / parent_name).resolve()
    if parent.is_dir():
        parent = parent / SCENARIO_FILE
    if parent in chain or parent == file.resolve():
        raise InputError(str(file), "extends", "scenarios extend each other in a cycle")
    return _merge(_load_toml(parent, (*chain, file.resolve())), data, "")


def _merge(base: dict, over: dict, path: str) -> dict:
    out = dict(base)
    for key, value in over.items():
        here = f"{path}.{key}" if path else key
        old = out.get(key)
        by = MERGED_BY_NAME.get(here) or ("name" if here == "desirability.rule" else None)
        if by and isinstance(old, list) and isinstance(value, list):
            merged = list(old)
            for item in value:
                name = item.get(by) if isinstance(item, dict) else None
                index = next((i for i, o in enumerate(merged) if isinstance(o, dict) and name is not None and o.get(by) == name), None)
                if index is None:
                    merged.append(item)
                else:
                    merged[index] = item
            out[key] = merged
        elif isinstance(old, dict) and isinstance(value, dict):
            out[key] = _merge(old, value, here)
        else:
            out[key] = value
    return out


def _build(data: dict, file: Path) -> Scenario:
    r = _Reader(str(file))
    top = r.table(
        data,
        "",
        {"format", "name", "domain", "problem", "horizon", "agents", "clock", "free_run", "desirability",
         "schemes", "goals", "states", "runs", "hirr", "loop", "extends"},
        {"format", "domain", "problem", "horizon", "agents", "desirability", "schemes", "goals", "states", "runs"},
    )
    if top["format"] != FORMAT:
        raise r.fail("format", f"expected {FORMAT!r}, got {top['format']!r}")
    directory = file.parent
    # _load_toml has made both paths relative to the file that names them
    pddl = PddlModel(Path(r.string(top["domain"], "domain")), Path(r.string(top["problem"], "problem")))
    horizon = r.integer(top["horizon"], "horizon", minimum=0)

    agents = r.table(top["agents"], "agents", {"human", "robot"}, {"human", "robot"})
    human = tuple(r.strings(agents["human"], "agents.human"))
    robot = tuple(r.strings(agents["robot"], "agents.robot"))
    for who, names in (("human", human), ("robot", robot)):
        for i, name in enumerate(names):
            if name not in pddl.actions:
                raise r.fail(f"agents.{who}[{i}]", f"unknown PDDL action {name!r} (the domain has {', '.join(sorted(pddl.actions))})")

    clock = None
    if "clock" in top:
        c = r.table(top["clock"], "clock", {"atom", "start", "end"}, {"atom", "end"})
        atom = r.string(c["atom"], "clock.atom")
        if atom in pddl.predicates:
            raise r.fail("clock.atom", f"{atom!r} is a PDDL predicate; the clock needs a name of its own")
        start = r.integer(c.get("start", 0), "clock.start")
        end = r.integer(c["end"], "clock.end")
        if end < start:
            raise r.fail("clock.end", f"must be >= clock.start ({start}), got {end}")
        clock = Clock(atom, start, end)

    def check_atom(pattern: Pattern, place: str, variables_ok: bool) -> None:
        text = str(pattern)
        if clock is not None and pattern.predicate == clock.atom:
            if len(pattern.args) != 1 or not pattern.args[0].lstrip("-").isdigit():
                raise r.fail(place, f"the clock atom is {clock.atom}(t) with a whole number t, got {text}")
            return
        problem = pddl.check_atom(text, variables_ok=variables_ok)
        if problem:
            raise r.fail(place, problem)

    def condition(items: Any, place: str) -> Condition:
        cond = Condition.parse(items, place)
        for i, item in enumerate(items if isinstance(items, list) else [items]):
            check_atom(parse_literal(item, f"{place}[{i}]").pattern, f"{place}[{i}]", True)
        return cond

    def effect(items: Any, place: str, bound: frozenset[str]) -> Effect:
        eff = Effect.parse(items, place, bound)
        for i, item in enumerate(items if isinstance(items, list) else [items]):
            pattern = parse_literal(item, f"{place}[{i}]").pattern
            if clock is not None and pattern.predicate == clock.atom:
                raise r.fail(f"{place}[{i}]", f"effects may not change the clock atom {clock.atom}")
            check_atom(pattern, f"{place}[{i}]", True)
        return eff

    rules = []
    for i, raw in enumerate(r.tables(top.get("free_run", []), "free_run")):
        place = f"free_run[{i}]"
        rule = r.table(raw, place, {"name", "at", "if", "then"}, {"then"})
        name = r.string(rule.get("name", f"rule{i}"), f"{place}.name")
        at = None
        if "at" in rule:
            if clock is None:
                raise r.fail(f"{place}.at", "time-indexed rules need a [clock]")
            times = rule["at"] if isinstance(rule["at"], list) else [rule["at"]]
            at = frozenset(r.integer(t, f"{place}.at") for t in times)
            for t in at:
                if not clock.start <= t < clock.end:
                    raise r.fail(f"{place}.at", f"time {t} is outside the clock's steps {clock.start}..{clock.end - 1}")
        cond = condition(rule.get("if", []), f"{place}.if")
        branches = rule["then"]
        if not isinstance(branches, list) or not branches or not all(isinstance(b, list) for b in branches):
            raise r.fail(f"{place}.then", "expected a non-empty list of branches, each a list of literals")
        effects = tuple(effect(b, f"{place}.then[{j}]", cond.variables) for j, b in enumerate(branches))
        rules.append(FreeRunRule(name, at, cond, effects))

    des = r.table(top["desirability"], "desirability", {"combine", "default", "rule", "table"})
    combine = r.string(des.get("combine", "min"), "desirability.combine")
    if combine not in COMBINE_MODES:
        raise r.fail("desirability.combine", f"expected one of {', '.join(COMBINE_MODES)}, got {combine!r}")
    default = r.degree(des.get("default", "1"), "desirability.default")
    des_rules = []
    for i, raw in enumerate(r.tables(des.get("rule", []), "desirability.rule")):
        place = f"desirability.rule[{i}]"
        rule = r.table(raw, place, {"name", "if", "des"}, {"if", "des"})
        des_rules.append(
            DesRule(
                r.string(rule.get("name", f"rule{i}"), f"{place}.name"),
                condition(rule["if"], f"{place}.if"),
                r.degree(rule["des"], f"{place}.des"),
            )
        )
    raw_table = r.table(des.get("table", {}), "desirability.table", set(des.get("table", {})))
    table = {name: r.degree(v, f"desirability.table.{name}") for name, v in raw_table.items()}

    schemes = []
    for name, raw in r.table(top["schemes"], "schemes", set(top["schemes"])).items():
        place = f"schemes.{name}"
        spec = r.table(raw, place, {"action", "outcomes", "describe"}, {"action"})
        action = r.string(spec["action"], f"{place}.action")
        if action not in pddl.actions:
            raise r.fail(f"{place}.action", f"unknown PDDL action {action!r}")
        if action not in robot:
            raise r.fail(f"{place}.action", f"{action!r} is not a robot action (see agents.robot)")
        params = frozenset("?" + p.name for p in pddl.actions[action].parameters)
        outcomes = None
        if "outcomes" in spec:
            raw_out = spec["outcomes"]
            if not isinstance(raw_out, list) or not raw_out or not all(isinstance(o, list) for o in raw_out):
                raise r.fail(f"{place}.outcomes", "expected a non-empty list of outcomes, each a list of literals")
            outcomes = tuple(effect(o, f"{place}.outcomes[{j}]", params) for j, o in enumerate(raw_out))
        describe = r.string(spec.get("describe", name), f"{place}.describe")
        schemes.append(SchemeSpec(name, action, outcomes, describe))
    if not schemes:
        raise r.fail("schemes", "there must be at least one action scheme")

    goals = []
    for name, raw in r.table(top["goals"], "goals", set(top["goals"])).items():
        place = f"goals.{name}"
        literals = []
        for i, text in enumerate(r.strings(raw, place)):
            lit = parse_literal(text, f"{place}[{i}]")
            if lit.pattern.variables:
                raise r.fail(f"{place}[{i}]", "goal literals must be ground")
            check_atom(lit.pattern, f"{place}[{i}]", False)
            literals.append(Literal(str(lit.pattern), lit.positive))
        if not literals:
            raise r.fail(place, "a goal needs at least one literal")
        goals.append(Goal(name, tuple(literals)))

    states: dict[str, Atoms] = {}
    initial = None
    raw_states = r.table(top["states"], "states", set(top["states"]))
    pending = dict(raw_states)
    while pending:
        progressed = False
        for name, raw in list(pending.items()):
            place = f"states.{name}"
            spec = r.table(raw, place, {"init", "atoms", "base", "add", "remove"})
            kinds = [k for k in ("init", "atoms", "base") if k in spec]
            if len(kinds) != 1:
                raise r.fail(place, "give exactly one of init = true, atoms = [...], base = \"state\"")
            if "base" in spec:
                base = r.string(spec["base"], f"{place}.base")
                if base not in raw_states:
                    raise r.fail(f"{place}.base", f"unknown state {base!r}")
                if base not in states:
                    continue
                atoms = set(states[base])
            elif "atoms" in spec:
                atoms = set(r.strings(spec["atoms"], f"{place}.atoms"))
            else:
                if spec["init"] is not True:
                    raise r.fail(f"{place}.init", "expected true")
                initial = name
                atoms = set(pddl.initial_atoms)
                if clock is not None:
                    atoms.add(clock.atom_at(clock.start))
            for key, positive in (("remove", False), ("add", True)):
                for i, text in enumerate(r.strings(spec.get(key, []), f"{place}.{key}")):
                    (atoms.add if positive else atoms.discard)(text.strip())
            for atom in sorted(atoms):
                lit = parse_literal(atom, place)
                if not lit.positive or lit.pattern.variables:
                    raise r.fail(place, f"state atoms must be ground and positive, got {atom!r}")
                check_atom(lit.pattern, place, False)
            if clock is not None:
                times = [a for a in atoms if split_atom(a)[0] == clock.atom]
                if len(times) != 1:
                    raise r.fail(place, f"a state needs exactly one clock atom {clock.atom}(t), found {len(times)}")
                t = int(split_atom(times[0])[1][0])
                if not clock.start <= t <= clock.end:
                    raise r.fail(place, f"time {t} is outside the clock {clock.start}..{clock.end}")
            states[name] = frozenset(str(parse_literal(a, place).pattern) for a in atoms)
            del pending[name]
            progressed = True
        if not progressed:
            raise r.fail(f"states.{sorted(pending)[0]}", "the base states form a cycle")
    seen: dict[Atoms, str] = {}
    for name, atoms in states.items():
        if atoms in seen:
            raise r.fail(f"states.{name}", f"the same atoms as state {seen[atoms]!r}")
        seen[atoms] = name
    for name in table:
        if name not in states:
            raise r.fail(f"desirability.table.{name}", f"unknown state {name!r}")

    runs = []
    raw_runs = top["runs"]
    if not isinstance(raw_runs, list) or not raw_runs:
        raise r.fail("runs", "expected at least one observed run ([[runs]])")
    for i, raw in enumerate(raw_runs):
        place = f"runs[{i}]"
        run = r.table(raw, place, {"label", "states", "mode"}, {"label", "states"})
        mode = None
        if "mode" in run:
            mode = r.string(run["mode"], f"{place}.mode")
            if mode not in RUN_MODES:
                raise r.fail(f"{place}.mode", f"expected one of {', '.join(RUN_MODES)}, got {mode!r}")
        names = r.strings(run["states"], f"{place}.states")
        for j, name in enumerate(names):
            if name not in states:
                raise r.fail(f"{place}.states[{j}]", f"unknown state {name!r}")
        if not names:
            raise r.fail(f"{place}.states", "an observed run needs at least one state")
        runs.append(ObservedRun(r.string(run["label"], f"{place}.label"), tuple(names), mode))

    des_change = DesChange()
    if "hirr" in top:
        h = r.table(top["hirr"], "hirr", {"des_change", "effect"})
        try:
            des_change = DesChange(
                r.string(h.get("des_change", "clamp"), "hirr.des_change"), r.degree(h.get("effect", "1/2"), "hirr.effect")
            )
        except ModelError as error:
            raise r.fail(error.place, error.problem) from None

    ignorable: list[str] = []
    if "loop" in top:
        loop = r.table(top["loop"], "loop", {"ignorable"})
        known = [s.name for s in schemes] + ["tell"]
        for i, name in enumerate(r.strings(loop.get("ignorable", []), "loop.ignorable")):
            if name not in known:
                raise r.fail(f"loop.ignorable[{i}]", f"unknown communication {name!r} (expected a scheme name or tell: "
                                                     f"{', '.join(known)})")
            ignorable.append(name)

    return Scenario(
        name=r.string(top.get("name", directory.name), "name"),
        file=str(file),
        directory=directory,
        pddl=pddl,
        horizon=horizon,
        human_actions=human,
        robot_actions=robot,
        clock=clock,
        free_run=tuple(rules),
        desirability=Desirability(combine, default, tuple(des_rules), table),
        schemes=tuple(schemes),
        goals=tuple(goals),
        states=states,
        runs=tuple(runs),
        des_change=des_change,
        ignorable=tuple(ignorable),
        initial=initial,
    )
