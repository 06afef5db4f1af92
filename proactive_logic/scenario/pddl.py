"""PDDL domains and problems, read with unified-planning's ``PDDLReader``.

What a scenario takes from PDDL: the typed objects, the predicates (which
atoms exist), the initial state, and the actions with their parameters,
preconditions and effects, grounded here over the objects.  Supported:
STRIPS with typing, negative and disjunctive preconditions, equality,
``imply`` and conditional effects over Boolean predicates.  Anything else is
an error naming the file and the action.
"""

from __future__ import annotations

import hashlib
import itertools
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ..errors import InputError, UnsupportedInput
from ..model.atoms import ground_text, split_atom

StateTest = Callable[[frozenset[str]], bool]
_LOADED: dict[tuple[str, str, str, str], "PddlModel"] = {}


@dataclass(frozen=True)
class GroundAction:
    """One ground PDDL action: ``name(args)``, its precondition and effects."""

    action: str
    args: tuple[str, ...]
    precondition: StateTest
    add: tuple[tuple[StateTest, str], ...]
    delete: tuple[tuple[StateTest, str], ...]
    conditional: bool = False

    @property
    def name(self) -> str:
        return ground_text(self.action, self.args)

    def applicable(self, atoms: frozenset[str]) -> bool:
        return self.precondition(atoms)

    def apply(self, atoms: frozenset[str]) -> frozenset[str]:
        deletes = {a for test, a in self.delete if test(atoms)}
        adds = {a for test, a in self.add if test(atoms)}
        return (atoms - deletes) | adds


def _always(_: frozenset[str]) -> bool:
    return True


def _type_name(up_type) -> str:
    """A parameter's or object's type as the domain names it (unified-planning
    prints a subtype as ``"truck - vehicle"``)."""
    return up_type.name if up_type.is_user_type() else str(up_type)


def _location(message: str) -> str | None:
    match = re.search(r"line:? *(\d+),? *col:? *(\d+)", message)
    return f"line {match.group(1)} column {match.group(2)}" if match else None


class PddlModel:
    """A parsed domain and problem."""

    def __init__(self, domain: Path, problem: Path) -> None:
        self.domain_file = str(domain)
        self.problem_file = str(problem)
        for path in (domain, problem):
            if Path(path).is_dir():
                raise InputError(str(path), None, "is a directory, expected a PDDL file")
            if not Path(path).is_file():
                raise InputError(str(path), None, "no such file")
        from unified_planning.io import PDDLReader  # imported here: a second of start-up

        self.problem = self._parse(PDDLReader, domain, problem)
        self._check_domain_name(domain, problem)
        self.predicates: dict[str, tuple[str, ...]] = {}
        for fluent in self.problem.fluents:
            if not fluent.type.is_bool_type():
                raise UnsupportedInput(self.domain_file, f"function {fluent.name}",
                                       "numeric fluents are not supported (only Boolean predicates)")
            self.predicates[fluent.name] = tuple(_type_name(p.type) for p in fluent.signature)
        self.objects: dict[str, str] = {o.name: _type_name(o.type) for o in self.problem.all_objects}
        self._by_type: dict[str, tuple[str, ...]] = {}
        self.initial_atoms = frozenset(
            self._atom_of(fluent_exp, {})
            for fluent_exp, value in self.problem.explicit_initial_values.items()
            if value.is_true()
        )
        self.actions = {a.name: a for a in self.problem.actions}
        self.action_costs = self._action_costs(self.problem)
        self._grounded: dict[str, tuple[GroundAction, ...]] = {}

    def _action_costs(self, problem) -> dict[str, int] | None:
        """Each action's cost under ``(:metric minimize (total-cost))``; ``None``
        without action costs (every action costs 1).  A cost that depends on
        the action's arguments is not supported."""
        from unified_planning.model.metrics import MinimizeActionCosts

        metrics = [m for m in problem.quality_metrics if isinstance(m, MinimizeActionCosts)]
        if not metrics:
            return None
        costs = {}
        for action in problem.actions:
            value = metrics[0].get_action_cost(action)
            if value is None or not (value.is_int_constant() or value.is_real_constant()):
                raise UnsupportedInput(self.domain_file, f"action {action.name}",
                                       f"action costs that depend on the arguments are not supported (cost {value})")
            number = value.constant_value()
            if number < 0 or number != int(number):
                raise UnsupportedInput(self.domain_file, f"action {action.name}",
                                       f"action costs must be whole numbers >= 0, got {number}")
            costs[action.name] = int(number)
        return costs

    @classmethod
    def load(cls, domain: Path, problem: Path) -> "PddlModel":
        """A parsed domain and problem, read once per process for the same files
        with the same content (the cache is keyed by both files' bytes)."""
        if not (Path(domain).is_file() and Path(problem).is_file()):
            return cls(domain, problem)  # the constructor says what is wrong with the files
        try:
            key = (str(Path(domain).resolve()), str(Path(problem).resolve()),
                   hashlib.sha256(Path(domain).read_bytes()).hexdigest(),
                   hashlib.sha256(Path(problem).read_bytes()).hexdigest())
        except OSError:
            return cls(domain, problem)  # the constructor says what is wrong with the files
        found = _LOADED.get(key)
        if found is None:
            found = _LOADED[key] = cls(domain, problem)
            while len(_LOADED) > 16:
                _LOADED.pop(next(iter(_LOADED)))
        return found

    def _parse(self, reader_cls, domain: Path, problem: Path):
        try:
            return reader_cls().parse_problem(str(domain), str(problem))
        except Exception as error:  # the reader raises many kinds; report them as input errors
            combined = error
        try:  # which file is at fault: the domain alone?
            reader_cls().parse_problem(str(domain))
        except Exception as error:
            raise self._error(self.domain_file, error) from None
        raise self._error(self.problem_file, combined) from None

    @staticmethod
    def _error(file: str, error: Exception) -> InputError:
        message = " ".join(str(error).split()) or type(error).__name__
        if isinstance(error, KeyError):
            message = f"undefined name {message}"
        return InputError(file, _location(message), f"cannot read PDDL: {message}")

    def _check_domain_name(self, domain: Path, problem: Path) -> None:
        declared = re.search(r"\(\s*domain\s+([^\s()]+)", Path(domain).read_text(encoding="utf-8"), re.I)
        used = re.search(r"\(\s*:domain\s+([^\s()]+)", Path(problem).read_text(encoding="utf-8"), re.I)
        if declared and used and declared.group(1).lower() != used.group(1).lower():
            line = Path(problem).read_text(encoding="utf-8")[: used.start()].count("\n") + 1
            raise InputError(
                self.problem_file, f"line {line}", f"the problem is for domain {used.group(1)!r}, not {declared.group(1)!r}"
            )

    # -- names ------------------------------------------------------------------
    def objects_of(self, type_name: str) -> tuple[str, ...]:
        found = self._by_type.get(type_name)
        if found is None:
            up_type = self.problem.user_type(type_name)
            found = self._by_type[type_name] = tuple(o.name for o in self.problem.objects(up_type))
        return found

    def check_atom(self, atom: str, variables_ok: bool = False) -> str | None:
        """``None`` if ``atom`` is a well-typed atom of this domain, else the problem."""
        try:
            predicate, args = split_atom(atom)
        except ValueError as error:
            return str(error)
        if predicate not in self.predicates:
            return f"unknown predicate {predicate!r} (the domain has {', '.join(sorted(self.predicates))})"
        signature = self.predicates[predicate]
        if len(args) != len(signature):
            return f"{predicate} takes {len(signature)} argument(s), got {len(args)}"
        for arg, type_name in zip(args, signature):
            if arg.startswith("?") and variables_ok:
                continue
            if arg not in self.objects_of(type_name):
                known = ", ".join(self.objects_of(type_name)) or "none"
                what = "unknown object" if arg not in self.objects else f"{arg!r} is not of type {type_name}:"
                subject = f"{arg!r} in {atom}" if arg not in self.objects else f"in {atom}"
                return f"{what} {subject} (the {type_name} objects: {known})"
        return None

    def _atom_of(self, fluent_exp, binding: dict) -> str:
        args = tuple(self._object_of(a, binding) for a in fluent_exp.args)
        return ground_text(fluent_exp.fluent().name, args)

    @staticmethod
    def _object_of(node, binding: dict) -> str:
        if node.is_parameter_exp():
            return binding[node.parameter().name]
        if node.is_object_exp():
            return node.object().name
        raise ValueError(f"unsupported argument {node}")

    # -- grounding --------------------------------------------------------------
    def ground(self, action_name: str) -> tuple[GroundAction, ...]:
        """Every ground instance of a PDDL action, in object order (for the robot's
        action schemes of a scenario; the planner grounds with Fast Downward's translator)."""
        found = self._grounded.get(action_name)
        if found is not None:
            return found
        params = list(self.actions[action_name].parameters)
        domains = [self.objects_of(_type_name(p.type)) for p in params]
        found = self._grounded[action_name] = tuple(self._build(action_name, tuple(values))
                                                    for values in itertools.product(*domains))
        return found

    def instance(self, action_name: str, args: tuple[str, ...]) -> GroundAction:
        """One ground action, ``name(args)``, built alone (nothing else is grounded);
        ``ValueError`` names a wrong arity, an unknown object or a wrong type."""
        if action_name not in self.actions:
            raise ValueError(f"unknown action {action_name!r}")
        params = list(self.actions[action_name].parameters)
        if len(args) != len(params):
            raise ValueError(f"{action_name} takes {len(params)} argument(s), got {len(args)}")
        for arg, p in zip(args, params):
            type_name = _type_name(p.type)
            if arg not in self.objects:
                raise ValueError(f"unknown object {arg!r}")
            if arg not in self.objects_of(type_name):
                raise ValueError(f"{arg!r} is not of type {type_name} (parameter ?{p.name} of {action_name})")
        return self._build(action_name, tuple(args))

    def _build(self, action_name: str, values: tuple[str, ...]) -> GroundAction:
        action = self.actions[action_name]
        binding = {p.name: v for p, v in zip(action.parameters, values)}
        try:
            pre = self._compile_all(action.preconditions, binding)
            add, delete = [], []
            for effect in action.effects:
                if not effect.value.is_bool_constant():
                    raise ValueError(f"unsupported effect {effect}")
                test = self._compile(effect.condition, binding) if effect.is_conditional() else _always
                target = add if effect.value.is_true() else delete
                target.append((test, self._atom_of(effect.fluent, binding)))
        except (ValueError, KeyError) as error:
            raise UnsupportedInput(self.domain_file, f"action {action_name}", f"unsupported PDDL: {error}") from None
        conditional = any(e.is_conditional() for e in action.effects)
        return GroundAction(action_name, values, pre, tuple(add), tuple(delete), conditional)

    def precondition_dnf(self, action_name: str, args: tuple[str, ...]) -> list[tuple[frozenset[str], frozenset[str]]]:
        """The ground precondition as a disjunction of (positive, negative) atom sets."""
        action = self.actions[action_name]
        binding = {p.name: v for p, v in zip(action.parameters, args)}
        clauses = [(frozenset(), frozenset())]
        for node in action.preconditions:
            clauses = [(p1 | p2, n1 | n2) for p1, n1 in clauses for p2, n2 in self._dnf(node, binding, False)]
        return [(p, n) for p, n in clauses if not (p & n)]

    def _dnf(self, node, binding: dict, negated: bool) -> list[tuple[frozenset[str], frozenset[str]]]:
        if node.is_fluent_exp():
            atom = frozenset((self._atom_of(node, binding),))
            return [(frozenset(), atom)] if negated else [(atom, frozenset())]
        if node.is_bool_constant():
            return [] if node.is_true() == negated else [(frozenset(), frozenset())]
        if node.is_not():
            return self._dnf(node.arg(0), binding, not negated)
        if node.is_and() != negated and (node.is_and() or node.is_or()):  # a conjunction
            clauses = [(frozenset(), frozenset())]
            for arg in node.args:
                clauses = [(p1 | p2, n1 | n2) for p1, n1 in clauses for p2, n2 in self._dnf(arg, binding, negated)]
            return clauses
        if node.is_and() or node.is_or():  # a disjunction
            return [c for arg in node.args for c in self._dnf(arg, binding, negated)]
        if node.is_equals():
            left, right = (self._object_of(a, binding) for a in node.args)
            return [(frozenset(), frozenset())] if (left == right) != negated else []
        raise ValueError(f"unsupported expression {node}")

    def _compile_all(self, nodes, binding: dict) -> StateTest:
        tests = [self._compile(n, binding) for n in nodes]
        if not tests:
            return _always
        return lambda atoms: all(t(atoms) for t in tests)

    def _compile(self, node, binding: dict) -> StateTest:
        if node.is_fluent_exp():
            atom = self._atom_of(node, binding)
            return lambda atoms: atom in atoms
        if node.is_bool_constant():
            value = node.is_true()
            return lambda atoms: value
        if node.is_not():
            inner = self._compile(node.arg(0), binding)
            return lambda atoms: not inner(atoms)
        if node.is_and() or node.is_or():
            parts = [self._compile(a, binding) for a in node.args]
            combine = all if node.is_and() else any
            return lambda atoms: combine(p(atoms) for p in parts)
        if node.is_implies():
            left, right = (self._compile(a, binding) for a in node.args)
            return lambda atoms: (not left(atoms)) or right(atoms)
        if node.is_equals():
            left, right = (self._object_of(a, binding) for a in node.args)
            return lambda atoms: left == right
        raise ValueError(f"unsupported expression {node}")
