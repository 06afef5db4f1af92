"""The ASP engine: EqM computed by clingo from ``encodings/asp/*.lp``.

Two routes to the same program ``eqm.lp``:

explicit
    the states, Des, free-run edges and action results as facts
    (:func:`explicit_facts`); for a scenario, of its slice around the
    evaluated state (:func:`proactive_logic.scenario.system.explicit_slice`).
factored
    the scenario's atoms, ground free-run rules, action schemes and Des rules
    as facts (:func:`factored_facts`); ``factored.lp`` generates the states
    reachable from the current state within K itself.

Degrees are integers over the model's common Des denominator and are mapped
back to ``Fraction``; results are read from clingo's symbols.  A clingo error,
an interrupted solve or a timeout raises; it is never read as "no opportunity".
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from typing import Iterable, Iterator

from ..model.conventions import DEFAULT, INAPPLICABLE_BENEFIT, Conventions, DeadEnd
from ..model.opportunity import Evaluation, Opportunity, evaluation_from_pool
from ..exact import scale
from . import clingo_run
from ..deadline import Deadline
from ..errors import SolverError, SolverUnsupported
from ..vocabulary import AspEncoding, EngineName, engine_name
from ..model.system import DynamicSystem, ExplicitSystem, StateKey
from ..io.resources import encoding
from ..model.atoms import Condition
from ..scenario.system import ScenarioSystem
from ..model.slice import explicit_slice

CLINGO_MAX_INT = 2**31 - 1


def _s(text: str) -> str:
    """A string term, quoted and escaped as clingo reads it."""
    import clingo

    return str(clingo.String(text))


def explicit_facts(system: ExplicitSystem, current: Iterable[str], denominator: int | None = None) -> str:
    """Facts for ``eqm.lp``; Des is scaled by ``denominator`` (default: the system's own),
    which must be a multiple of every Des value's denominator."""
    d = denominator or system.des_denominator()
    if d % system.des_denominator():
        raise ValueError(f"{d} is not a common denominator of the system's Des values")
    lines = []
    for name, state in system.states.items():
        lines.append(f"state({_s(name)}). des({_s(name)},{scale(state.des, d)}).")
    for source, targets in system.free_run.items():
        lines.extend(f"free({_s(source)},{_s(t)})." for t in sorted(targets))
    for action in system.actions:
        lines.append(f"action({_s(action)}).")
        for source, targets in system.action_map[action].items():
            lines.extend(f"result({_s(action)},{_s(source)},{_s(t)})." for t in sorted(targets))
    lines.extend(f"current({_s(c)})." for c in current)
    return "\n".join(lines) + "\n"


def _bindings(condition: Condition, pddl) -> Iterator[dict[str, str]]:
    """Every assignment of objects to the condition's variables, by the types of their positions."""
    domains: dict[str, set[str]] = {}
    for lit in condition.literals:
        signature = pddl.predicates.get(lit.pattern.predicate, ())
        for term, type_name in zip(lit.pattern.args, signature):
            if term.startswith("?"):
                objects = set(pddl.objects_of(type_name))
                domains[term] = domains[term] & objects if term in domains else objects
    names = sorted(domains)
    for values in itertools.product(*(sorted(domains[n]) for n in names)):
        yield dict(zip(names, values))


def _distinct(items) -> list:
    """The items without repeats, in their order."""
    return list(dict.fromkeys(items))


def factored_facts(system: ScenarioSystem, state) -> str:
    """The scenario as facts for ``factored.lp``, with ``state`` as the current state.

    When the scenario has a view (:attr:`ScenarioSystem.eqm_view`) the facts
    are those of the quotient: the current state is its view, and effects
    keep only the atoms the view keeps (nothing reads the others), so the
    states clingo generates are views -- the same F^k, Bnf and Opp_i, far
    fewer states when most atoms are read by nothing (which objects the
    human gathered, on the generated scenarios).  Branches (outcomes) that
    are equal once so kept are given once: a state's successors (results)
    are a set, and the encoding names a successor by its choice of branches."""
    sc = system.scenario
    d = system.des_denominator()
    view = system.eqm_view

    def scaled(v):
        return scale(v, d)

    def kept(atoms):
        return sorted(atoms if view is None else (a for a in atoms if view.keeps(a)))

    lines = [f"init({_s(a)})." for a in kept(state)]
    n = 0
    for rule in sc.free_run:
        for binding in _bindings(rule.condition, sc.pddl):
            n += 1
            f = f"f{n}"
            lines.append(f"frule({f}). findex({f},{n}).")
            if rule.at is not None:
                lines.extend(f"fat({f},{t})." for t in sorted(rule.at))
            for lit in rule.condition.literals:
                lines.append(f"{'fpos' if lit.positive else 'fneg'}({f},{_s(lit.pattern.ground(binding))}).")
            # equal branches are one choice: the successors are a set of states
            branches = _distinct((tuple(kept(a)), tuple(kept(d))) for a, d in
                                 (effect.ground(binding) for effect in rule.branches))
            for j, (add, delete) in enumerate(branches):
                lines.append(f"fbranch({f},{j}).")
                lines.extend(f"fadd({f},{j},{_s(a)})." for a in add)
                lines.extend(f"fdel({f},{j},{_s(a)})." for a in delete)
    lines.append(f"ninstances({n}).")
    if sc.clock is not None:
        c = sc.clock
        lines.append("clocked.")
        lines.append("clock_wraps." if c.wrap else f"clock_end({c.end}).")
        for t in range(c.start, c.end + 1):
            lines.append(f"clock_at({t},{_s(c.atom_at(t))}).")
            after = c.after(t)
            if after is not None:
                lines.append(f"tick({t},{_s(c.atom_at(after))}).")
    for action in system.actions:
        ground = system.scheme_of(action)
        lines.append(f"action({_s(action)}).")
        try:
            clauses = sc.pddl.precondition_dnf(ground.pddl.action, ground.pddl.args)
        except ValueError as error:
            raise SolverUnsupported("asp (factored)", f"action {action}: {error}") from None
        for i, (pos, neg) in enumerate(clauses):
            lines.append(f"pclause({_s(action)},{i}).")
            lines.extend(f"ppos({_s(action)},{i},{_s(a)})." for a in sorted(pos))
            lines.extend(f"pneg({_s(action)},{i},{_s(a)})." for a in sorted(neg))
        outcomes = ground.outcomes
        if outcomes is None:
            if ground.pddl.conditional:
                raise SolverUnsupported("asp (factored)", f"action {action} has conditional effects")
            outcomes = ((frozenset(a for _, a in ground.pddl.add), frozenset(a for _, a in ground.pddl.delete)),)
        for o, (add, delete) in enumerate(_distinct((tuple(kept(a)), tuple(kept(d - a))) for a, d in outcomes)):
            lines.append(f"outcome({_s(action)},{o}).")
            lines.extend(f"oadd({_s(action)},{o},{_s(a)})." for a in add)
            lines.extend(f"odel({_s(action)},{o},{_s(a)})." for a in delete)
    des = sc.desirability
    lines.append(f"dcombine({des.combine}). ddefault({scaled(des.default)}).")
    for i, des_rule in enumerate(des.rules, 1):
        lines.append(f"drule({i}). dval({i},{scaled(des_rule.value)}).")
        for b, binding in enumerate(_bindings(des_rule.condition, sc.pddl)):
            lines.append(f"dinst({i},{b}).")
            for lit in des_rule.condition.literals:
                lines.append(f"{'dpos' if lit.positive else 'dneg'}({i},{b},{_s(lit.pattern.ground(binding))}).")
    for name, value in des.table.items():
        lines.append(f"tstate({_s(name)}). tval({_s(name)},{scaled(value)}).")
        lines.extend(f"tatom({_s(name)},{_s(a)})." for a in sorted(sc.states[name]))
    return "\n".join(lines) + "\n"


class AspEngine:
    """EqM by clingo.  ``encoding`` is ``explicit`` or ``factored`` (scenarios only)."""

    def __init__(self, system: DynamicSystem, conventions: Conventions = DEFAULT,
                 encoding_name: str = AspEncoding.EXPLICIT, timeout: float | None = None) -> None:
        encoding_name = AspEncoding(encoding_name)
        if encoding_name is AspEncoding.FACTORED:
            if not isinstance(system, ScenarioSystem):
                raise SolverUnsupported("asp (factored)", "the factored encoding needs a scenario, not an explicit system")
            if system.fuses_des:
                raise SolverUnsupported("asp (factored)", "the factored encoding does not encode a Des fused from several humans'")
        self.system = system
        self.conventions = conventions
        self.encoding = encoding_name
        self.timeout = timeout
        self.name: str = engine_name(EngineName.ASP, encoding_name)
        self.denominator = system.des_denominator()
        self._cache: dict = {}

    # -- solving ----------------------------------------------------------------
    def _constants(self, lookahead: int) -> list[str]:
        d = self.denominator
        c = self.conventions
        limit = d * d if self.system.des_combine == "product" else 2 * d
        if limit > CLINGO_MAX_INT:
            raise SolverUnsupported(self.name, f"the Des denominator {d} is too large for clingo's 32-bit integers")

        def scaled(v):
            return scale(v, d)

        return ["-c", f"horizon={lookahead}", "-c", f"den={d}", "-c", f"sup_empty={scaled(c.sup_empty)}",
                "-c", f"inf_empty={scaled(c.inf_empty)}", "-c", f"inapplicable={scaled(INAPPLICABLE_BENEFIT)}",
                "-c", f"stutter={1 if c.dead_end is DeadEnd.STUTTER else 0}"]

    def _solve(self, programs: list[str], facts: str, lookahead: int):
        engine = f"{self.name} (clingo)"
        deadline = Deadline(self.timeout, engine)
        ctl, messages = clingo_run.control(self._constants(lookahead), engine)
        try:
            for program in programs:
                ctl.load(str(encoding(program)))
            ctl.add("base", [], facts)
            clingo_run.ground(ctl, [("base", [])])
        except RuntimeError as error:
            raise clingo_run.grounding_failed(engine, messages, error) from None
        models: list = []
        satisfiable = clingo_run.solve(ctl, deadline, lambda m: models.append(m.symbols(shown=True)))
        if not satisfiable or len(models) != 1:
            raise SolverError(engine, f"expected exactly one answer set, got {len(models)}")
        return models[0]

    def _results(self, states: tuple, lookahead: int) -> dict:
        key = (states, lookahead)
        found = self._cache.get(key)
        if found is not None:
            return found
        if self.encoding == "factored":
            assert len(states) == 1
            facts = factored_facts(self.system, states[0])  # type: ignore[arg-type]
            symbols = self._solve(["asp/factored.lp", "asp/eqm.lp"], facts, lookahead)
            names = {"r": states[0]}
        else:
            system = self.system
            if isinstance(system, ExplicitSystem) and len(states) == len(system.states):
                facts = explicit_facts(system, states, self.denominator)
                names = {s: s for s in states}
            else:  # the slice EqM needs at these states (the whole system when all are evaluated)
                labels = {s: f"x{i}" for i, s in enumerate(states)}
                sliced = explicit_slice(system, states, lookahead, labels)
                facts = explicit_facts(sliced, [labels[s] for s in states], self.denominator)
                names = {v: k for k, v in labels.items()}
            symbols = self._solve(["asp/eqm.lp"], facts, lookahead)
        found = self._cache[key] = self._read(symbols, names)
        return found

    def _read(self, symbols, names: dict) -> dict:
        d = self.denominator
        out: dict = {}

        def state_of(sym):
            key = sym.string if sym.type.name == "String" else str(sym)
            return names[key]

        for sym in symbols:
            if sym.name == "opp":
                kind, action, state, k, deg, ben = sym.arguments
                s = state_of(state)
                out.setdefault(s, {"pool": [], "eq": None, "argmax": set()})["pool"].append(
                    Opportunity(kind.number, action.string, s, k.number, Fraction(deg.number, d), Fraction(ben.number, d))
                )
            elif sym.name == "eq":
                s = state_of(sym.arguments[0])
                out.setdefault(s, {"pool": [], "eq": None, "argmax": set()})["eq"] = Fraction(sym.arguments[1].number, d)
            elif sym.name == "argmax":
                state, kind, action, k = sym.arguments
                s = state_of(state)
                out.setdefault(s, {"pool": [], "eq": None, "argmax": set()})["argmax"].add((kind.number, action.string, k.number))
        return out

    # -- the engine interface ---------------------------------------------------------
    def prepare(self, states: Iterable[StateKey], lookahead: int) -> None:
        """Solve once for many states (the explicit encoding evaluates them together)."""
        states = tuple(states)
        if self.encoding == "explicit" and states:
            results = self._results(states, lookahead)
            for s in states:
                self._cache[((s,), lookahead)] = {s: results[s]}

    def _state_result(self, state: StateKey, lookahead: int) -> dict:
        results = self._results((state,), lookahead)
        return results[state]

    def pool(self, state: StateKey, lookahead: int) -> list[Opportunity]:
        return sorted(self._state_result(state, lookahead)["pool"], key=lambda o: (o.k, o.kind, o.action))

    def eq(self, state: StateKey, lookahead: int) -> Fraction:
        return self._state_result(state, lookahead)["eq"]

    def argmax(self, state: StateKey, lookahead: int) -> set[tuple[int, str, int]]:
        return self._state_result(state, lookahead)["argmax"]

    def evaluate(self, state: StateKey, lookahead: int) -> Evaluation:
        ev = evaluation_from_pool(state, lookahead, self.pool(state, lookahead))
        if ev.eq != self.eq(state, lookahead) or {(o.kind, o.action, o.k) for o in ev.argmax} != self.argmax(state, lookahead):
            raise SolverError(self.name, "the answer set's Eq or argmax disagrees with its own opportunities")
        return ev

