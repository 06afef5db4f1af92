"""PDDL domains and problems, read with unified-planning's ``PDDLReader``
(or Fast Downward's translator where that refuses them: :mod:`.pddl_fd`).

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
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterator

from ..errors import InputError, UnsupportedInput
from ..io.files import is_dir, is_file, note_input
from ..model.atoms import ground_text, split_atom
from ..vocabulary import count
from .pddl_features import check_features, check_requirements, pddl_text
from .pddl_fd import instead_of
from .pddl_data import UNIFIED_PLANNING, Expr, PddlData, action_costs, cached, expression_text as _text, from_problem, light_environment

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
    mentions: frozenset[str] | None = None
    """Every atom the precondition and the effect conditions read (``None``: not known)."""
    _fixed: tuple[frozenset[str], frozenset[str]] | None = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # without conditional effects the change is the same in every state
        fixed = None
        if all(test is _always for test, _ in (*self.add, *self.delete)):
            fixed = (frozenset(a for _, a in self.add), frozenset(a for _, a in self.delete))
        object.__setattr__(self, "_fixed", fixed)

    @property
    def name(self) -> str:
        return ground_text(self.action, self.args)

    def applicable(self, atoms: frozenset[str]) -> bool:
        return self.precondition(atoms)

    def apply(self, atoms: frozenset[str]) -> frozenset[str]:
        adds, deletes = self.change(atoms)
        return (atoms - deletes) | adds

    def change(self, atoms: frozenset[str]) -> tuple[frozenset[str], frozenset[str]]:
        """(adds, deletes) at ``atoms``, a function of the atoms :attr:`mentions` names."""
        return self._fixed if self._fixed is not None else (frozenset(a for test, a in self.add if test(atoms)),
                                                             frozenset(a for test, a in self.delete if test(atoms)))


def _always(_: frozenset[str]) -> bool:
    return True


DNF_TEST_CLAUSES = 16
"""A precondition whose disjunctive normal form has at most this many clauses
is tested as set inclusions (the same truth, far fewer calls)."""


def _dnf_test(clauses: list[tuple[frozenset[str], frozenset[str]]]) -> StateTest:
    if len(clauses) == 1:
        (positive, negative), = clauses
        return lambda atoms: positive <= atoms and negative.isdisjoint(atoms)
    return lambda atoms: any(p <= atoms and n.isdisjoint(atoms) for p, n in clauses)


def _type_name(up_type) -> str:
    """A parameter's or object's type as the domain names it (unified-planning
    prints a subtype as ``"truck - vehicle"``)."""
    return up_type.name if up_type.is_user_type() else str(up_type)


def _location(message: str) -> str | None:
    match = re.search(r"line:? *(\d+),? *col:? *(\d+)", message)
    return f"line {match.group(1)} column {match.group(2)}" if match else None


class PddlModel:
    """A parsed domain and problem (:class:`~.pddl_data.PddlData`: what a
    scenario takes from them), read by unified-planning or from the cache."""

    def __init__(self, domain: Path, problem: Path, data: PddlData | None = None) -> None:
        self.domain_file = str(domain)
        self.problem_file = str(problem)
        for path in (domain, problem):
            if is_dir(path):
                raise InputError(str(path), None, "is a directory, expected a PDDL file")
            if not is_file(path):
                raise InputError(str(path), None, "no such file")
        self._problem = None
        data = data if data is not None else self._read(domain, problem)
        self.data = data
        self.predicates = data.predicates
        self.objects = data.objects
        self.initial_atoms = data.initial_atoms
        self.actions = data.actions
        self.action_costs = data.action_costs
        self._grounded: dict[str, tuple[GroundAction, ...]] = {}

    def _read(self, domain: Path, problem: Path) -> PddlData:
        """Parse with unified-planning's reader and check.  The reader runs in a
        light environment (:func:`~.pddl_data.light_environment`: 0.4 s instead of 2 s);
        if that fails in any way the reader runs again in unified-planning's
        own environment, whose outcome (a problem, or the error we report) is
        the one that counts.  Where unified-planning refuses the files (a
        parse error, numeric functions) and Fast Downward's translator reads
        them, the translator's reading is used (:mod:`.pddl_fd`)."""
        from unified_planning.io import PDDLReader

        domain_text, problem_text = pddl_text(domain), pddl_text(problem)
        check_requirements(self.domain_file, domain_text)
        check_requirements(self.problem_file, problem_text)
        parsed = None
        try:
            parsed = PDDLReader(environment=light_environment()).parse_problem(str(domain), str(problem))
        except Exception:  # noqa: BLE001 -- any failure: the full reader decides, and words the error
            pass
        if parsed is None:
            try:
                parsed = self._problem = self._parse(PDDLReader, domain, problem)
            except InputError as refused:
                return instead_of(domain, problem, refused)
        self._check_domain_name(domain_text, problem_text)
        check_features(parsed, self.domain_file, self.problem_file)
        for fluent in parsed.fluents:
            if not fluent.type.is_bool_type():
                return instead_of(domain, problem, UnsupportedInput(
                    self.domain_file, f"function {fluent.name}",
                    "numeric fluents are not supported (only Boolean predicates, and static functions in action costs)"))
        return from_problem(parsed, _type_name, action_costs(parsed, self.domain_file))

    @property
    def problem(self):
        """unified-planning's problem (parsed when first asked for: the
        ``fast-downward-opt`` planner needs it; nothing else does)."""
        if self._problem is None:
            from unified_planning.io import PDDLReader

            if self.data.reader != UNIFIED_PLANNING:
                raise UnsupportedInput(self.domain_file, None, "this planner needs unified-planning's reading, which "
                                       "refuses these files (read by Fast Downward's translator): use --planner in-process")

            self._problem = self._parse(PDDLReader, Path(self.domain_file), Path(self.problem_file))
        return self._problem

    @classmethod
    def load(cls, domain: Path, problem: Path) -> "PddlModel":
        """A parsed domain and problem, read once per process for the same files
        with the same content (the cache is keyed by both files' bytes)."""
        note_input(domain)           # no output of this command may replace them
        note_input(problem)
        if not (is_file(domain) and is_file(problem)):
            return cls(domain, problem)  # the constructor says what is wrong with the files

        def texts() -> tuple[bytes, bytes]:
            return Path(domain).read_bytes(), Path(problem).read_bytes()

        try:
            first = texts()     # read once: the key here and the cache's key are of these bytes
            key = (str(Path(domain).resolve()), str(Path(problem).resolve()),
                   hashlib.sha256(first[0]).hexdigest(), hashlib.sha256(first[1]).hexdigest())
        except OSError:
            return cls(domain, problem)  # the constructor says what is wrong with the files
        found = _LOADED.get(key)
        if found is None:
            def build() -> PddlData:
                return cls(domain, problem).data

            found = _LOADED[key] = cls(domain, problem, cached(*first, build, texts))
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

    def _check_domain_name(self, domain_text: str, problem_text: str) -> None:
        declared = re.search(r"\(\s*domain\s+([^\s()]+)", domain_text, re.I)
        used = re.search(r"\(\s*:domain\s+([^\s()]+)", problem_text, re.I)
        if declared and used and declared.group(1).lower() != used.group(1).lower():
            line = problem_text[: used.start()].count("\n") + 1
            raise InputError(
                self.problem_file, f"line {line}", f"the problem is for domain {used.group(1)!r}, not {declared.group(1)!r}"
            )

    # -- names ------------------------------------------------------------------
    def objects_of(self, type_name: str) -> tuple[str, ...]:
        return self.data.objects_by_type.get(type_name, ())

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
            return f"{predicate} takes {count(len(signature), 'argument')}, got {len(args)}"
        for arg, type_name in zip(args, signature):
            if arg.startswith("?") and variables_ok:
                continue
            if arg not in self.objects_of(type_name):
                known = ", ".join(self.objects_of(type_name)) or "none"
                what = "unknown object" if arg not in self.objects else f"{arg!r} is not of type {type_name}:"
                subject = f"{arg!r} in {atom}" if arg not in self.objects else f"in {atom}"
                return f"{what} {subject} (the {type_name} objects: {known})"
        return None

    def _atom_of(self, atom: Expr, binding: dict) -> str:
        _, predicate, args = atom
        return ground_text(predicate, tuple(self._object_of(a, binding) for a in args))

    @staticmethod
    def _object_of(arg: tuple, binding: dict) -> str:
        kind, name = arg
        if kind == "param":
            return binding[name]
        if kind == "obj":
            return name
        raise ValueError(f"unsupported argument {name}")

    # -- grounding --------------------------------------------------------------
    def ground(self, action_name: str) -> tuple[GroundAction, ...]:
        """Every ground instance of a PDDL action, in object order (for the robot's
        action schemes of a scenario; the planner grounds with Fast Downward's translator)."""
        found = self._grounded.get(action_name)
        if found is not None:
            return found
        params = list(self.actions[action_name].parameters)
        domains = [self.objects_of(p.type_name) for p in params]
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
            raise ValueError(f"{action_name} takes {count(len(params), 'argument')}, got {len(args)}")
        for arg, p in zip(args, params):
            type_name = p.type_name
            if arg not in self.objects:
                raise ValueError(f"unknown object {arg!r}")
            if arg not in self.objects_of(type_name):
                raise ValueError(f"{arg!r} is not of type {type_name} (parameter ?{p.name} of {action_name})")
        return self._build(action_name, tuple(args))

    def _build(self, action_name: str, values: tuple[str, ...]) -> GroundAction:
        action = self.actions[action_name]
        binding = {p.name: v for p, v in zip(action.parameters, values)}
        try:
            clauses = self.precondition_dnf(action_name, values, DNF_TEST_CLAUSES)
        except (ValueError, KeyError):
            clauses = None
        try:
            if clauses is not None:
                pre = _dnf_test(clauses)
            else:
                pre = self._compile_all(action.preconditions, binding)
            add, delete = [], []
            for effect in action.effects:
                if effect.value is None:
                    raise ValueError(f"unsupported effect {effect.text}")
                test = self._compile(effect.condition, binding) if effect.condition is not None else _always
                target = add if effect.value else delete
                target.append((test, self._atom_of(effect.fluent, binding)))
        except (ValueError, KeyError) as error:
            raise UnsupportedInput(self.domain_file, f"action {action_name}", f"unsupported PDDL: {error}") from None
        conditional = any(e.condition is not None for e in action.effects)
        read = [*action.preconditions, *(e.condition for e in action.effects if e.condition is not None)]
        try:
            mentions = frozenset(a for node in read for a in self._mentioned(node, binding))
        except (ValueError, KeyError):
            mentions = None
        return GroundAction(action_name, values, pre, tuple(add), tuple(delete), conditional, mentions)

    def _mentioned(self, node: Expr, binding: dict) -> Iterator[str]:
        """The ground atoms an expression reads."""
        tag = node[0]
        if tag == "atom":
            yield self._atom_of(node, binding)
        elif tag == "unsupported":
            raise ValueError(f"unsupported expression {node[1]}")
        elif tag in ("and", "or"):
            for arg in node[1]:
                yield from self._mentioned(arg, binding)
        elif tag in ("not", "implies"):
            for arg in node[1:]:
                yield from self._mentioned(arg, binding)

    def precondition_dnf(self, action_name: str, args: tuple[str, ...], limit: int | None = None
                         ) -> list[tuple[frozenset[str], frozenset[str]]]:
        """The ground precondition as a disjunction of (positive, negative) atom sets;
        ``ValueError`` when some step has more than ``limit`` clauses."""
        action = self.actions[action_name]
        binding = {p.name: v for p, v in zip(action.parameters, args)}
        clauses = [(frozenset(), frozenset())]
        for node in action.preconditions:
            clauses = self._conjoin(clauses, self._dnf(node, binding, False, limit), limit)
        return [(p, n) for p, n in clauses if not (p & n)]

    @staticmethod
    def _conjoin(left: list, right: list, limit: int | None) -> list:
        if limit is not None and len(left) * len(right) > limit:
            raise ValueError(f"the precondition has more than {limit} clauses in disjunctive normal form")
        return [(p1 | p2, n1 | n2) for p1, n1 in left for p2, n2 in right]

    def _dnf(self, node: Expr, binding: dict, negated: bool, limit: int | None = None
             ) -> list[tuple[frozenset[str], frozenset[str]]]:
        tag = node[0]
        if tag == "atom":
            atom = frozenset((self._atom_of(node, binding),))
            return [(frozenset(), atom)] if negated else [(atom, frozenset())]
        if tag == "const":
            return [] if node[1] == negated else [(frozenset(), frozenset())]
        if tag == "not":
            return self._dnf(node[1], binding, not negated, limit)
        if tag in ("and", "or") and (tag == "and") != negated:  # a conjunction
            clauses = [(frozenset(), frozenset())]
            for arg in node[1]:
                clauses = self._conjoin(clauses, self._dnf(arg, binding, negated, limit), limit)
            return clauses
        if tag in ("and", "or"):  # a disjunction
            found = [c for arg in node[1] for c in self._dnf(arg, binding, negated, limit)]
            if limit is not None and len(found) > limit:
                raise ValueError(f"the precondition has more than {limit} clauses in disjunctive normal form")
            return found
        if tag == "eq":
            left, right = (self._object_of(a, binding) for a in node[1:])
            return [(frozenset(), frozenset())] if (left == right) != negated else []
        raise ValueError(f"unsupported expression {_text(node)}")

    def _compile_all(self, nodes, binding: dict) -> StateTest:
        tests = [self._compile(n, binding) for n in nodes]
        if not tests:
            return _always
        return lambda atoms: all(t(atoms) for t in tests)

    def _compile(self, node: Expr, binding: dict) -> StateTest:
        tag = node[0]
        if tag == "atom":
            atom = self._atom_of(node, binding)
            return lambda atoms: atom in atoms
        if tag == "const":
            value = node[1]
            return lambda atoms: value
        if tag == "not":
            inner = self._compile(node[1], binding)
            return lambda atoms: not inner(atoms)
        if tag in ("and", "or"):
            parts = [self._compile(a, binding) for a in node[1]]
            combine = all if tag == "and" else any
            return lambda atoms: combine(p(atoms) for p in parts)
        if tag == "implies":
            left, right = (self._compile(a, binding) for a in node[1:])
            return lambda atoms: (not left(atoms)) or right(atoms)
        if tag == "eq":
            left, right = (self._object_of(a, binding) for a in node[1:])
            return lambda atoms: left == right
        raise ValueError(f"unsupported expression {_text(node)}")
