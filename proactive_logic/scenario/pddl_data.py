"""What a scenario takes from a PDDL domain and problem, as plain data, and
its cache on disk.

unified-planning's reader (and the import of unified-planning itself) is
most of a command's start-up: about two seconds on hiking's 48-line domain.
:func:`from_problem` turns the parsed problem into :class:`PddlData` --
predicates, typed objects, the initial atoms, action costs, and each
action's parameters, preconditions and effects as small expression tuples
(:data:`Expr`) -- and :func:`cached` keeps it in the user's cache directory
as JSON, keyed by the SHA-256 of both files' bytes and of this format's
version.  A later command on the same files reads the JSON and never
imports unified-planning.  An entry that cannot be read or does not have
the expected shape is ignored and written again; entries are written to a
private temporary file and renamed, so concurrent commands never see half
an entry.  ``PROACTIVE_CACHE_DIR`` chooses the directory; ``off`` turns the
cache off.

Expressions::

    ("atom", predicate, (arg, ...))   arg: ("param", name) | ("obj", name) | ("unsupported", text)
    ("const", bool)   ("not", e)   ("and", (e, ...))   ("or", (e, ...))
    ("implies", a, b)   ("eq", arg, arg)   ("unsupported", text)

``text`` is unified-planning's own rendering, used in error messages.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from ..errors import UnsupportedInput
from ..io.files import cache_directory

Expr = tuple
FORMAT_VERSION = "proactive-logic/pddl-data@1"
"""The entry format (its key holds this module's source too; ``reader`` and ``notes`` may be absent)."""
UNIFIED_PLANNING = "unified-planning"
"""The reader's name in :attr:`PddlData.reader` (the other: :data:`~.pddl_fd.READER`)."""


@dataclass(frozen=True)
class Parameter:
    name: str
    type_name: str


@dataclass(frozen=True)
class EffectData:
    fluent: Expr                  # an "atom" expression
    value: bool | None            # None: not a Boolean constant (unsupported)
    condition: Expr | None        # None: unconditional
    text: str


@dataclass(frozen=True)
class ActionData:
    name: str
    parameters: tuple[Parameter, ...]
    preconditions: tuple[Expr, ...]
    effects: tuple[EffectData, ...]


@dataclass(frozen=True)
class PddlData:
    predicates: dict[str, tuple[str, ...]]
    objects: dict[str, str]
    objects_by_type: dict[str, tuple[str, ...]]
    initial_atoms: frozenset[str]
    actions: dict[str, ActionData]
    action_costs: dict[str, int] | None   # None: unit costs, or costs known only when grounded (static functions)
    reader: str = UNIFIED_PLANNING        # or pddl_fd.READER: which parser read the files
    notes: tuple[str, ...] = ()           # what the reader did that a user should know (one line each)


def light_environment():
    """A unified-planning ``Environment`` without its engine factory.

    Building the factory imports every planner's configuration space
    (ConfigSpace, scipy.stats): 1.7 s of the 2.1 s a cold PDDL read takes.
    Reading PDDL never uses it, so this environment has the same type
    manager, expression manager and walkers as ``Environment()`` and no
    factory.  A problem read in it is only turned into :class:`PddlData`;
    :attr:`~.pddl.PddlModel.problem`, which a planner may solve, is read in
    unified-planning's global environment."""
    import unified_planning.model as model
    import unified_planning.model.type_manager as type_manager
    import unified_planning.model.walkers as walkers
    from unified_planning.environment import Environment

    env = Environment.__new__(Environment)
    env._type_manager = type_manager.TypeManager()
    env._factory = None
    env._tc = walkers.TypeChecker(env)
    env._expression_manager = model.ExpressionManager(env)
    env._free_vars_oracle = model.FreeVarsOracle()
    env._simplifier = walkers.Simplifier(env)
    env._substituter = walkers.Substituter(env)
    env._free_vars_extractor = walkers.FreeVarsExtractor()
    env._names_extractor = walkers.NamesExtractor()
    env._credits_stream = None
    env._error_used_name = True
    return env


# -- from unified-planning --------------------------------------------------------------------------
def from_problem(problem, type_name: Callable, costs: dict[str, int] | None) -> PddlData:
    """The data of a parsed unified-planning problem (checked by the caller)."""
    predicates = {f.name: tuple(type_name(p.type) for p in f.signature) for f in problem.fluents}
    objects = {o.name: type_name(o.type) for o in problem.all_objects}
    by_type = {type_name(t): tuple(o.name for o in problem.objects(t)) for t in problem.user_types}
    initial = frozenset(_ground(_expr(f)) for f, v in problem.explicit_initial_values.items() if v.is_true())
    actions = {}
    for a in problem.actions:
        effects = tuple(EffectData(_expr(e.fluent), e.value.is_true() if e.value.is_bool_constant() else None,
                                   _expr(e.condition) if e.is_conditional() else None, str(e)) for e in a.effects)
        actions[a.name] = ActionData(a.name, tuple(Parameter(p.name, type_name(p.type)) for p in a.parameters),
                                     tuple(_expr(p) for p in a.preconditions), effects)
    return PddlData(predicates, objects, by_type, initial, actions, costs)


def action_costs(problem, domain_file: str) -> dict[str, int] | None:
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
            raise UnsupportedInput(domain_file, f"action {action.name}",
                                   f"action costs that depend on the arguments are not supported (cost {value})")
        number = value.constant_value()
        if number < 0 or number != int(number):
            raise UnsupportedInput(domain_file, f"action {action.name}",
                                   f"action costs must be whole numbers >= 0, got {number}")
        costs[action.name] = int(number)
    return costs


def _ground(atom: Expr) -> str:
    _, predicate, args = atom
    return f"{predicate}({','.join(a[1] for a in args)})" if args else predicate


def _arg(node) -> tuple:
    if node.is_parameter_exp():
        return ("param", node.parameter().name)
    if node.is_object_exp():
        return ("obj", node.object().name)
    return ("unsupported", str(node))


def _expr(node) -> Expr:
    if node.is_fluent_exp():
        return ("atom", node.fluent().name, tuple(_arg(a) for a in node.args))
    if node.is_bool_constant():
        return ("const", node.is_true())
    if node.is_not():
        return ("not", _expr(node.arg(0)))
    if node.is_and() or node.is_or():
        return ("and" if node.is_and() else "or", tuple(_expr(a) for a in node.args))
    if node.is_implies():
        return ("implies", _expr(node.arg(0)), _expr(node.arg(1)))
    if node.is_equals():
        return ("eq", _arg(node.arg(0)), _arg(node.arg(1)))
    return ("unsupported", str(node))


def expression_text(node: Expr) -> str:
    """An expression as PDDL-like text, for messages."""
    tag = node[0]
    if tag == "unsupported":
        return node[1]
    if tag == "atom":
        return f"({' '.join([node[1], *(a[1] if a[0] != 'param' else '?' + a[1] for a in node[2])])})"
    if tag == "const":
        return "true" if node[1] else "false"
    if tag in ("and", "or"):
        return f"({tag} {' '.join(expression_text(a) for a in node[1])})"
    if tag == "not":
        return f"(not {expression_text(node[1])})"
    if tag == "implies":
        return f"(imply {expression_text(node[1])} {expression_text(node[2])})"
    return f"(= {' '.join(a[1] for a in node[1:])})"


# -- JSON ---------------------------------------------------------------------------------------------
def to_json(data: PddlData) -> dict:
    return {
        "format": FORMAT_VERSION,
        "predicates": data.predicates,
        "objects": data.objects,
        "objects_by_type": data.objects_by_type,
        "initial_atoms": sorted(data.initial_atoms),
        "actions": [{"name": a.name, "parameters": [[p.name, p.type_name] for p in a.parameters],
                     "preconditions": list(a.preconditions),
                     "effects": [[e.fluent, e.value, e.condition, e.text] for e in a.effects]}
                    for a in data.actions.values()],
        "action_costs": data.action_costs,
        "reader": data.reader,
        "notes": list(data.notes),
    }


def _tuples(value: Any) -> Any:
    return tuple(_tuples(v) for v in value) if isinstance(value, list) else value


def _checked_arg(arg: Any) -> tuple:
    if not (isinstance(arg, tuple) and len(arg) == 2 and arg[0] in ("param", "obj", "unsupported")
            and isinstance(arg[1], str)):
        raise ValueError(f"not an argument: {arg!r}")
    return arg


def _checked(expr: Any) -> Expr:
    """``expr`` if it has the shape of an :data:`Expr` throughout, else ``ValueError``."""
    if not isinstance(expr, tuple) or not expr:
        raise ValueError(f"not an expression: {expr!r}")
    tag, rest = expr[0], expr[1:]
    if tag == "atom" and len(rest) == 2 and isinstance(rest[0], str) and isinstance(rest[1], tuple):
        for arg in rest[1]:
            _checked_arg(arg)
    elif tag == "const" and len(rest) == 1 and isinstance(rest[0], bool):
        pass
    elif tag == "not" and len(rest) == 1:
        _checked(rest[0])
    elif tag in ("and", "or") and len(rest) == 1 and isinstance(rest[0], tuple):
        for e in rest[0]:
            _checked(e)
    elif tag == "implies" and len(rest) == 2:
        _checked(rest[0])
        _checked(rest[1])
    elif tag == "eq" and len(rest) == 2:
        _checked_arg(rest[0])
        _checked_arg(rest[1])
    elif not (tag == "unsupported" and len(rest) == 1 and isinstance(rest[0], str)):
        raise ValueError(f"not an expression: {expr!r}")
    return expr


def _strings(values: Any) -> tuple[str, ...]:
    if not isinstance(values, list) or not all(isinstance(v, str) for v in values):
        raise ValueError(f"not a list of names: {values!r}")
    return tuple(values)


def from_json(raw: dict) -> PddlData:
    """The data of :func:`to_json`; ``ValueError`` (or ``KeyError``/``TypeError``) on any other shape."""
    if raw.get("format") != FORMAT_VERSION:
        raise ValueError("another cache format")
    actions = {}
    for a in raw["actions"]:
        pairs = [_strings(pair) for pair in a["parameters"]]
        if any(len(pair) != 2 for pair in pairs):
            raise ValueError("not a parameter")
        parameters = tuple(Parameter(n, t) for n, t in pairs)
        effects = []
        for fluent, value, condition, text in a["effects"]:
            fluent = _checked(_tuples(fluent))
            if fluent[0] != "atom" or value not in (True, False, None) or not isinstance(text, str):
                raise ValueError("not an effect")
            effects.append(EffectData(fluent, value, _checked(_tuples(condition)) if condition is not None else None, text))
        if not isinstance(a["name"], str):
            raise ValueError("not an action name")
        actions[a["name"]] = ActionData(a["name"], parameters, tuple(_checked(_tuples(p)) for p in a["preconditions"]),
                                        tuple(effects))
    costs = raw["action_costs"]
    if costs is not None and not all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in costs.values()):
        raise ValueError("not action costs")
    objects = raw["objects"]
    if not all(isinstance(v, str) for v in objects.values()):
        raise ValueError("not typed objects")
    reader, notes = raw.get("reader", UNIFIED_PLANNING), raw.get("notes", [])
    if not isinstance(reader, str):
        raise ValueError("not a reader")
    return PddlData({k: _strings(v) for k, v in raw["predicates"].items()}, dict(objects),
                    {k: _strings(v) for k, v in raw["objects_by_type"].items()},
                    frozenset(_strings(raw["initial_atoms"])), actions, dict(costs) if costs is not None else None,
                    reader, _strings(notes))


# -- the cache ----------------------------------------------------------------------------------------
def cache_key(domain: bytes, problem: bytes) -> str:
    """SHA-256 of both files, the entry format, the sources of this module,
    :mod:`.pddl_fd` and :mod:`.pddl` (which reader, and what turns a parsed problem into data) and
    unified-planning's version (what parses it)."""
    digest = hashlib.sha256()
    for part in (FORMAT_VERSION.encode(), _SOURCE, _reader_version().encode(), domain, problem):
        digest.update(len(part).to_bytes(8, "little"))
        digest.update(part)
    return digest.hexdigest()


_SOURCE = b"".join(Path(__file__).with_name(name).read_bytes() for name in ("pddl_data.py", "pddl_fd.py", "pddl.py"))


def _reader_version() -> str:
    import importlib.metadata      # 20 ms, for the cache key alone
    try:
        return importlib.metadata.version("unified-planning")
    except importlib.metadata.PackageNotFoundError:
        return "unknown"


def cached(domain: bytes, problem: bytes, build: Callable[[], PddlData],
           current: Callable[[], tuple[bytes, bytes]] | None = None) -> PddlData:
    """The data of these two files: from the cache when a readable entry is
    there, else ``build()`` (whose errors propagate; nothing is cached then),
    written to the cache when it can be and the files still have the bytes
    the entry is keyed by (``current()`` reads them again)."""
    directory = cache_directory()
    if directory is None:
        return build()
    entry = directory / f"pddl-{cache_key(domain, problem)}.json"
    try:
        return from_json(json.loads(entry.read_text(encoding="utf-8")))
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        pass                      # missing, unreadable or corrupt: build it again
    data = build()
    if current is not None and current() != (domain, problem):
        return data               # a file changed while it was read: nothing to key the entry by
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".pddl-", suffix=".tmp", dir=directory)
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as out:
                json.dump(to_json(data), out)
            os.replace(tmp, entry)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
    except OSError:
        pass                      # a read-only or full cache directory only costs time
    return data
