"""PDDL read by Fast Downward's translator, where unified-planning's reader refuses.

One job: Fast Downward's own parser (``fast_downward.translate.pddl_parser``,
a dependency through up-fast-downward) turns the two files into
:class:`~.pddl_data.PddlData`, for the inputs the field's planners read and
unified-planning does not:

* action costs given by static numeric functions, the IPC form
  ``(increase (total-cost) (road-length ?from ?to))`` with the values in
  ``:init``: they are evaluated when the task is grounded (a plan's cost is
  the sum of its ground actions' costs; ``PddlData.action_costs`` is then
  ``None`` and the grounded task carries the costs);
* an action name defined more than once: Fast Downward warns and keeps every
  definition, and so does this reader (one warning line); the planner may use
  any of them, an observed action of that name is any of them, and applying
  it (``--method shortest-plan``'s observations, a scenario) applies the first
  definition whose precondition holds;
* tokens such as ``(aircraft?a)``, which Fast Downward's tokenizer splits.

Anything else Fast Downward reads and the toolkit does not take (quantified
conditions or effects, ``either`` types, numeric fluents other than static
cost functions) is an error naming the file and the action, as with the
other reader.
"""

from __future__ import annotations

import contextlib
import io
import threading
from dataclasses import replace
from pathlib import Path

from ..errors import InputError, UnsupportedInput, excerpt
from .pddl_data import ActionData, EffectData, Expr, Parameter, PddlData

READER = "fast-downward-translator"
"""The name the answers give this reader (the other: ``unified-planning``)."""
_LOCK = threading.Lock()  # the translator keeps module-level state (its options)


class ParserRefuses(InputError):
    """Fast Downward's parser does not read the files (the other reader's error is the one to report)."""


def read_with_fast_downward(domain: Path, problem: Path) -> PddlData:
    """The data of the two files as Fast Downward's parser reads them;
    :class:`ParserRefuses` when it refuses them, ``UnsupportedInput`` when
    they use what the toolkit does not take."""
    from fast_downward.translate import options, pddl_parser

    with _LOCK, contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        saved = options.options
        try:
            options.set_options([str(domain), str(problem)])
            task = pddl_parser.open(domain_filename=str(domain), problem_filename=str(problem))
        except SystemExit as error:  # the parser exits on an error, after printing it
            raise ParserRefuses(str(domain), None, f"Fast Downward's parser refuses the files (exit {error.code})") from None
        except Exception as error:  # noqa: BLE001 -- any parser error is an input error
            raise ParserRefuses(str(domain), None, f"Fast Downward's parser refuses the files: "
                                                f"{' '.join(str(error).split()) or type(error).__name__}") from None
        finally:
            options.options = saved
    return _data(task, str(domain))


def instead_of(domain: Path, problem: Path, refused: InputError) -> PddlData:
    """Fast Downward's reading of files unified-planning refused (``refused``, its
    error), with a note saying so; ``refused`` is raised when the translator's parser
    refuses them too (what it reads and the toolkit does not take is refused in its
    own words)."""
    try:
        data = read_with_fast_downward(domain, problem)
    except ParserRefuses:
        raise refused from None
    why = " ".join(p for p in (refused.place, refused.problem) if p)
    return replace(data, notes=(f"read by Fast Downward's translator: unified-planning's reader refuses the "
                                f"files ({excerpt(why, 120)})", *data.notes))


def _declared(task, domain_file: str) -> None:
    """What the translator's parser lets through and unified-planning rightly
    refuses -- an undeclared type, predicate or object, a wrong arity -- is
    :class:`ParserRefuses` (the other reader's error is then reported)."""
    types = {t.name for t in task.types} | {"object"}
    arity = {p.name: len(p.arguments) for p in task.predicates}
    objects = {o.name for o in task.objects}

    def refuse(what: str) -> None:
        raise ParserRefuses(domain_file, None, what)

    for o in task.objects:
        if o.type_name not in types:
            refuse(f"object {o.name} of undeclared type {o.type_name}")
    for p in task.predicates:
        for a in p.arguments:
            if isinstance(a.type_name, str) and a.type_name not in types:
                refuse(f"predicate {p.name} over undeclared type {a.type_name}")

    def literal(lit, names: set[str], where: str) -> None:
        if lit.predicate != "=" and arity.get(lit.predicate) != len(lit.args):
            refuse(f"{where}: {lit.predicate} is not a predicate of {len(lit.args)} arguments")
        for arg in lit.args:
            if arg not in names and arg not in objects:
                refuse(f"{where}: unknown name {arg}")

    def condition(node, names: set[str], where: str) -> None:
        if hasattr(node, "predicate"):
            literal(node, names, where)
        for part in getattr(node, "parts", ()):
            condition(part, names | {p.name for p in getattr(node, "parameters", ())}, where)

    for a in task.init:
        if hasattr(a, "predicate"):
            literal(a, set(), "init")
    for action in task.actions:
        where = f"action {action.name}"
        for p in action.parameters:
            if isinstance(p.type_name, str) and p.type_name not in types:
                refuse(f"{where}: parameter {p.name} of undeclared type {p.type_name}")
        names = {p.name for p in action.parameters}
        condition(action.precondition, names, where)
        for e in action.effects:
            inner = names | {p.name for p in e.parameters}
            condition(e.condition, inner, where)
            literal(e.literal, inner, where)


def _data(task, domain_file: str) -> PddlData:
    _declared(task, domain_file)
    if task.axioms:
        raise UnsupportedInput(domain_file, "derived predicates", "derived predicates (:derived) are not supported")
    static = _static_functions(task)
    objects = {o.name: o.type_name for o in task.objects}
    by_type = _objects_by_type(task)
    predicates = {}
    for p in task.predicates:
        if p.name == "=":
            continue
        types = tuple(a.type_name for a in p.arguments)
        if any(not isinstance(t, str) for t in types):
            raise UnsupportedInput(domain_file, f"predicate {p.name}", "'either' types are not supported")
        predicates[p.name] = types
    initial = frozenset(_ground(a.predicate, a.args) for a in task.init
                        if hasattr(a, "predicate") and a.predicate != "=" and not a.negated)
    definitions: dict[str, list[ActionData]] = {}
    costs: dict[str, int] = {}
    constant = True
    for action in task.actions:
        data = _action(action, domain_file)
        definitions.setdefault(action.name, []).append(data)
        cost = _constant_cost(action, static, domain_file)
        if cost is None:
            constant = False
        elif costs.setdefault(action.name, cost) != cost:
            constant = False  # two definitions of one name at different costs: the grounded task knows
    actions = {name: _merged(defs, domain_file) for name, defs in definitions.items()}
    twice = [f"{name} {len(defs)} times" for name, defs in definitions.items() if len(defs) > 1]
    notes = [f"actions defined more than once ({', '.join(twice)}): every definition is kept, as Fast Downward's "
             "translator does"] if twice else []
    if static:
        notes.append(f"action costs from static numeric functions ({', '.join(sorted(static))}), "
                     "evaluated at grounding")
    action_costs = (costs if constant else None) if task.use_min_cost_metric else None
    return PddlData(predicates, objects, by_type, initial, actions, action_costs, READER, tuple(notes))


def _static_functions(task) -> frozenset[str]:
    """The numeric functions other than ``total-cost`` (Fast Downward's parser
    takes them only as the value of a cost increase, with values in ``:init``)."""
    return frozenset(f.name for f in task.functions if f.name != "total-cost")


def _constant_cost(action, static: frozenset[str], domain_file: str) -> int | None:
    """The action's cost when it is a constant (``None``: a static function's value, known when grounded)."""
    from fast_downward.translate import pddl

    if action.cost is None:
        return 0  # under (:metric minimize (total-cost)) an action that does not increase it costs 0
    expression = action.cost.expression
    if isinstance(expression, pddl.NumericConstant):
        value = expression.value
        if value < 0 or value != int(value):
            raise UnsupportedInput(domain_file, f"action {action.name}",
                                   f"action costs must be whole numbers >= 0, got {value}")
        return int(value)
    return None


def _objects_by_type(task) -> dict[str, tuple[str, ...]]:
    supertypes = {t.name: _supertypes(t.name, {u.name: u.basetype_name for u in task.types}) for t in task.types}
    found: dict[str, list[str]] = {t.name: [] for t in task.types}
    found.setdefault("object", [])
    for o in task.objects:
        for t in (o.type_name, *supertypes.get(o.type_name, ())):
            names = found.setdefault(t, [])
            if o.name not in names:
                names.append(o.name)
    names = found["object"]
    for o in task.objects:
        if o.name not in names:
            names.append(o.name)
    return {t: tuple(v) for t, v in found.items()}


def _supertypes(name: str, parent: dict[str, str | None]) -> tuple[str, ...]:
    out, seen = [], {name}
    up = parent.get(name)
    while up is not None and up not in seen:
        out.append(up)
        seen.add(up)
        up = parent.get(up)
    return tuple(out)


def _ground(predicate: str, args) -> str:
    return f"{predicate}({','.join(args)})" if args else predicate


def _arg(name: str, renaming: dict[str, str]) -> tuple:
    if name.startswith("?"):
        return ("param", renaming.get(name[1:], name[1:]))
    return ("obj", name)


def _condition(node, renaming: dict[str, str], where: str, domain_file: str) -> Expr:
    from fast_downward.translate import pddl

    if isinstance(node, pddl.Truth):
        return ("const", True)
    if isinstance(node, pddl.Falsity):
        return ("const", False)
    if isinstance(node, pddl.Literal):
        if node.predicate == "=":
            atom: Expr = ("eq", *(_arg(a, renaming) for a in node.args))
        else:
            atom = ("atom", node.predicate, tuple(_arg(a, renaming) for a in node.args))
        return ("not", atom) if node.negated else atom
    if isinstance(node, pddl.Conjunction):
        return ("and", tuple(_condition(p, renaming, where, domain_file) for p in node.parts))
    if isinstance(node, pddl.Disjunction):
        return ("or", tuple(_condition(p, renaming, where, domain_file) for p in node.parts))
    raise UnsupportedInput(domain_file, where, f"unsupported PDDL: {type(node).__name__} (quantifiers are not supported)")


def _action(action, domain_file: str, renaming: dict[str, str] | None = None) -> ActionData:
    where = f"action {action.name}"
    renaming = renaming or {}
    parameters = []
    for p in action.parameters:
        if not isinstance(p.type_name, str):
            raise UnsupportedInput(domain_file, where, "'either' types are not supported")
        parameters.append(Parameter(renaming.get(p.name[1:], p.name[1:]), p.type_name))
    pre = _condition(action.precondition, renaming, where, domain_file)
    preconditions = pre[1] if pre[0] == "and" else (pre,)
    effects = []
    for e in action.effects:
        if e.parameters:
            raise UnsupportedInput(domain_file, where, "unsupported PDDL: universal (forall) effects")
        literal = e.literal
        fluent = ("atom", literal.predicate, tuple(_arg(a, renaming) for a in literal.args))
        condition = _condition(e.condition, renaming, where, domain_file)
        effects.append(EffectData(fluent, not literal.negated, None if condition == ("const", True) else condition,
                                  f"{'not ' if literal.negated else ''}{literal.predicate}"
                                  f"({', '.join(literal.args)})"))
    return ActionData(action.name, tuple(parameters), tuple(preconditions), tuple(effects))


def _merged(definitions: list[ActionData], domain_file: str) -> ActionData:
    """One action standing for every definition of a name: its precondition is
    that some definition's holds, and each definition's effects happen when it
    is the first whose precondition holds.  The definitions must take the
    same parameters (by position and type)."""
    first = definitions[0]
    if len(definitions) == 1:
        return first
    types = [p.type_name for p in first.parameters]
    clauses: list[Expr] = []
    effects: list[EffectData] = []
    for number, data in enumerate(definitions, 1):
        if [p.type_name for p in data.parameters] != types:
            raise UnsupportedInput(domain_file, f"action {first.name}",
                                   f"definition {number} of {first.name} takes other parameters than the first "
                                   "(several definitions of one name must take the same ones)")
        renaming = {p.name: q.name for p, q in zip(data.parameters, first.parameters)}
        pre = _renamed(("and", data.preconditions), renaming)
        chosen = ("and", (pre, *(("not", c) for c in clauses)))
        clauses.append(pre)
        for e in data.effects:
            condition = chosen if e.condition is None else ("and", (chosen, _renamed(e.condition, renaming)))
            effects.append(EffectData(_renamed(e.fluent, renaming), e.value, condition, e.text))
    return ActionData(first.name, first.parameters, (("or", tuple(clauses)),), tuple(effects))


def _renamed(node: Expr, renaming: dict[str, str]) -> Expr:
    tag = node[0]
    if tag == "atom":
        return ("atom", node[1], tuple(_renamed_arg(a, renaming) for a in node[2]))
    if tag == "eq":
        return ("eq", *(_renamed_arg(a, renaming) for a in node[1:]))
    if tag == "not":
        return ("not", _renamed(node[1], renaming))
    if tag in ("and", "or"):
        return (tag, tuple(_renamed(a, renaming) for a in node[1]))
    if tag == "implies":
        return ("implies", _renamed(node[1], renaming), _renamed(node[2], renaming))
    return node


def _renamed_arg(arg: tuple, renaming: dict[str, str]) -> tuple:
    return ("param", renaming.get(arg[1], arg[1])) if arg[0] == "param" else arg
