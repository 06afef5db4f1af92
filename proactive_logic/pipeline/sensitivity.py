"""How far can each number move before the robot does something else
(``proactive explain --sensitivity``, issue 18 item 2).

For a parameter p -- one Des rule's value, or HIRR's effect e -- every
degree and benefit of the pool is a piecewise-linear function of p with
rational breakpoints (:mod:`.piecewise`), built from the EqM formulas and
Algorithm 3 with Des (or the Des change) as a function of p.  Between two
consecutive *candidates* -- the kinks of the chosen opportunity's degree and
benefit and every point where another opportunity's degree or benefit
meets them -- the order of the chosen one against every other is fixed, so
the decision is the same on the whole open interval.  The interval of p in
which the decision stays is found by walking the candidates outwards from
the current value and asking the pipeline itself (the scenario rebuilt with
the value changed) at each candidate and between two: every end is exact,
says whether it is included, and the decision that takes over beyond it is
the pipeline's.  K (an integer) is walked value by value.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from fractions import Fraction

from ..engines.reference import ReferenceEngine
from ..model.des_change import DesChange
from ..model.opportunity import Opportunity
from ..scenario.system import ScenarioSystem
from ..vocabulary import Source
from .decision import Decision, Pipeline
from .early import help_action
from .piecewise import ONE, PL, ZERO, crossings, pl_max, pl_min, pl_product, pl_sum

K_SCAN = 12
"""Without a clock, K is walked at most this far above the current value."""


@dataclass(frozen=True)
class Interval:
    parameter: str
    value: Fraction
    low: Fraction | int
    low_included: bool
    high: Fraction | int | None
    high_included: bool
    below: Opportunity | None | str
    """The choice just beyond ``low`` (``"none"`` for no choice); ``None`` when ``low`` is the domain's end."""
    above: Opportunity | None | str
    note: str = ""


def signature(d: Decision):
    o = d.chosen
    return None if o is None else (o.kind, o.action, o.k, o.source, o.human)


# -- the decision as the pipeline makes it, with one value changed ----------------------------------------
class Variants:
    def __init__(self, pipeline: Pipeline, state, mode: str, lookahead: int) -> None:
        self.pipeline, self.state, self.mode, self.lookahead = pipeline, state, mode, lookahead
        self._cache: dict = {}

    def decide(self, parameter: str, value) -> Decision:
        key = (parameter, value)
        found = self._cache.get(key)
        if found is None:
            found = self._cache[key] = self._decide(parameter, value)
        return found

    def _decide(self, parameter: str, value) -> Decision:
        base = self.pipeline
        scenario, K = base.scenario, self.lookahead
        if parameter == "lookahead":
            K = value
        elif parameter == "hirr.effect":
            scenario = replace(scenario, des_change=DesChange(scenario.des_change.mode, value))
        else:
            rule = parameter.rsplit(".", 2)[1]
            d = scenario.desirability
            scenario = replace(scenario, desirability=replace(d, rules=tuple(
                replace(r, value=value) if r.name == rule else r for r in d.rules)))
        system = ScenarioSystem(scenario)
        pipeline = Pipeline(scenario, system, ReferenceEngine(system, base.engine.conventions), planners=base.planners)
        return pipeline.decide(self.state, self.mode, K)


def _walk(values: list, start, same, parameter: str, variants: Variants) -> tuple:
    """From ``start`` through ``values`` (sorted away from it): the last value with the same
    decision, whether it is included, and the choice beyond it."""
    previous = start
    for point in values:
        between = (previous + point) / 2 if isinstance(point, Fraction) else None
        if between is not None:
            d = variants.decide(parameter, between)
            if not same(d):
                return previous, True, _shown(d)
        d = variants.decide(parameter, point)
        if not same(d):
            return point, False, _shown(d)
        previous = point
    return previous, True, None


def _shown(d: Decision):
    return d.chosen if d.chosen is not None else "none"


# -- the pool as functions of one parameter -------------------------------------------------------------
class Functions:
    """The pool's degrees and benefits at ``state`` as piecewise-linear functions of a parameter."""

    def __init__(self, system, decision: Decision, scenario, parameter: str, conventions) -> None:
        self.decision, self.scenario, self.parameter = decision, scenario, parameter
        self.system = decision.model if decision.model is not None else system
        self.base = system
        self.engine = ReferenceEngine(self.system, conventions)
        self.conventions = conventions
        self._des: dict = {}

    # Des ----------------------------------------------------------------------------------------------
    def des(self, x) -> PL:
        found = self._des.get(x)
        if found is None:
            found = self._des[x] = self._des_of(x)
        return found

    def _des_of(self, x) -> PL:
        plain = self._plain_des(x)
        model = self.decision.model
        if model is None:
            return plain
        change = self._change()
        if x in model.helped:
            return change[1](plain)
        if x in model.predicted:
            return change[0](plain)
        return plain

    def _plain_des(self, x) -> PL:
        d = self.scenario.desirability
        if not self.parameter.startswith("desirability.rule."):
            return PL.const(self.base.des(x))
        name = self.base.name_of(x)
        if name is not None and name in d.table:
            return PL.const(d.table[name])
        varied = self.parameter.rsplit(".", 2)[1]
        if d.fuse is None:
            return self._combined(x, None, varied)
        values = [self._combined(x, h, varied) for h in d.humans]
        if d.fuse == "min":
            return pl_min(*values)
        if d.fuse == "mean":
            return pl_sum(values, [Fraction(1, len(values))] * len(values))
        return pl_sum(values, [d.weights[h] for h in d.humans])

    def _combined(self, x, human, varied: str) -> PL:
        d = self.scenario.desirability
        holding = [r for r in d.rules if (r.human is None or r.human == human) and r.condition.holds(x)]
        values = [PL.identity() if r.name == varied else PL.const(r.value) for r in holding]
        if not values:
            return PL.const(d.default)
        if d.combine == "first":
            return values[0]
        if d.combine == "min":
            return pl_min(*values)
        product = PL.const(ONE)
        for v in values:
            product = pl_product(product, v)
        return product

    def _change(self):
        """Decrease and increase of Algorithm 3 as functions on PL values."""
        change = self.scenario.des_change
        if self.parameter == "hirr.effect":
            e = PL.identity()
            mode = change.mode

            def decrease(f: PL) -> PL:
                d = f.pieces[0].offset          # Des does not vary with e
                return {"clamp": lambda: pl_min(PL.const(d), e.complement()), "set": lambda: e.complement(),
                        "additive": lambda: pl_max(PL.const(ZERO), e.affine(-ONE, d)),
                        "multiplicative": lambda: e.affine(-d, d)}[mode]()

            def increase(f: PL) -> PL:
                d = f.pieces[0].offset
                return {"clamp": lambda: pl_max(PL.const(d), e), "set": lambda: e,
                        "additive": lambda: pl_min(PL.const(ONE), e.affine(ONE, d)),
                        "multiplicative": lambda: e.affine(ONE - d, d)}[mode]()
            return decrease, increase
        e, mode = change.effect, change.mode

        def decrease(f: PL) -> PL:
            return {"clamp": lambda: pl_min(f, PL.const(ONE - e)), "set": lambda: PL.const(ONE - e),
                    "additive": lambda: pl_max(PL.const(ZERO), f.affine(ONE, -e)),
                    "multiplicative": lambda: f.affine(ONE - e, ZERO)}[mode]()

        def increase(f: PL) -> PL:
            return {"clamp": lambda: pl_max(f, PL.const(e)), "set": lambda: PL.const(e),
                    "additive": lambda: pl_min(PL.const(ONE), f.affine(ONE, e)),
                    "multiplicative": lambda: f.affine(ONE - e, e)}[mode]()
        return decrease, increase

    # the formulas --------------------------------------------------------------------------------------
    def _bnf(self, a: str, x, k: int) -> PL:
        results = self.system.results(a, x)
        if results is None:
            return PL.const(ZERO)
        future = {y for r in results for y in self.engine.future(r, k)}
        return pl_min(*(self.des(y) for y in future)) if future else PL.const(self.conventions.inf_empty)

    def _over(self, values: list[PL], maximum: bool) -> PL:
        if not values:
            return PL.const(self.conventions.sup_empty if maximum else self.conventions.inf_empty)
        return pl_max(*values) if maximum else pl_min(*values)

    def of(self, o: Opportunity) -> tuple[PL, PL]:
        """(degree, benefit) of ``o`` as functions of the parameter."""
        if o.source == Source.HIRR and self.decision.model is None:
            return self._hirr(o)
        a = o.action
        if o.source == Source.HIRR:
            intention = next(i for i in self.decision.model.intentions if i.party == o.human)
            a = help_action(intention)
        s, k, kind = o.state, o.k, o.kind
        future = list(self.engine.future(s, k))
        undesirable = self.des(s).complement()
        if kind == 0:
            b = self._bnf(a, s, 0)
            return pl_min(undesirable, b), b
        if kind in (1, 2):
            b = self._over([self._bnf(a, x, 0) for x in future], kind == 1)
            return pl_min(undesirable, b), b
        if kind in (3, 4):
            each = [pl_min(self.des(x).complement(), self._bnf(a, x, 0)) for x in future]
            return self._over(each, kind == 3), self._over([self._bnf(a, x, 0) for x in future], kind == 3)
        b = self._bnf(a, s, k)
        return pl_min(self._over([self.des(x).complement() for x in future], kind == 5), b), b

    def _hirr(self, o: Opportunity) -> tuple[PL, PL]:
        proposal = self.decision.proposal_for(o)
        decrease, increase = self._change()
        raised = increase(self._plain_des(proposal.result))
        return pl_min(decrease(self._plain_des(o.state)).complement(), raised), raised


def weighed(pipeline: Pipeline, decision: Decision, mode: str) -> list[Opportunity]:
    """Every opportunity the mode weighs at the state, inferred now or not (one of degree 0 may rise)."""
    pool: list[Opportunity] = []
    if decision.model is not None:      # early: EqM's pool in Sigma_I, HIRR's help under its own name there
        engine = ReferenceEngine(decision.model, pipeline.engine.conventions)
        return list(engine.pool(decision.state, decision.lookahead))
    if mode in ("eqm", "integrated"):
        engine = ReferenceEngine(pipeline.system, pipeline.engine.conventions)
        pool.extend(engine.pool(decision.state, decision.lookahead))
    if mode in ("hirr", "integrated"):
        pool.extend(opp for _, _, opp in pipeline.recognize_all(decision.state).values() if opp is not None)
    return pool


def candidates(functions: Functions, decision: Decision, pool: list[Opportunity]) -> list[Fraction]:
    """Where the decision may change: the chosen one's kinks and every meeting of another's
    degree or benefit with the chosen one's (with nothing chosen: where a degree leaves 0)."""
    points = {ZERO, ONE}
    if decision.chosen is None:
        for o in pool:
            degree, _ = functions.of(o)
            points |= crossings(degree, PL.const(ZERO))
        return sorted(points)
    chosen_degree, chosen_benefit = functions.of(decision.chosen)
    points |= chosen_degree.breakpoints() | chosen_benefit.breakpoints() | crossings(chosen_degree, PL.const(ZERO))
    for o in pool:
        degree, benefit = functions.of(o)
        points |= crossings(chosen_degree, degree) | crossings(chosen_benefit, benefit)
    return sorted(points)


def _consistent(functions: Functions, pool: list[Opportunity], value: Fraction, parameter: str) -> None:
    """At the current value every function gives the engine's degree and benefit (else a bug)."""
    for o in pool:
        degree, benefit = functions.of(o)
        if (degree.at(value), benefit.at(value)) != (o.degree, o.benefit):
            raise AssertionError(f"sensitivity to {parameter}: Opp_{o.kind}({o.action}, k={o.k}) is "
                                 f"{degree.at(value)}/{benefit.at(value)} as a function, {o.degree}/{o.benefit} by the engine")


def _varies(functions: Functions, pool: list[Opportunity]) -> bool:
    """Whether some degree or benefit of the pool varies with the parameter."""
    for o in pool:
        for f in functions.of(o):
            if len(f.pieces) > 1 or f.pieces[0].slope != 0:
                return True
    return False


def sensitivity(pipeline: Pipeline, decision: Decision, mode: str, lookahead: int) -> list[Interval]:
    """The interval of every parameter that can matter in which the decision at the state
    stays: each Des rule whose value some degree or benefit of the pool varies with, the
    effect e (modes with HIRR), and K."""
    scenario, system = pipeline.scenario, pipeline.system
    mode = str(mode)
    variants = Variants(pipeline, decision.state, mode, lookahead)
    current = signature(decision)

    def same(d: Decision) -> bool:
        return signature(d) == current

    pool = weighed(pipeline, decision, mode)
    out = []
    parameters = [(f"desirability.rule.{r.name}.des", r.value) for r in scenario.desirability.rules]
    if mode != "eqm":
        parameters.append(("hirr.effect", scenario.des_change.effect))
    for parameter, value in parameters:
        functions = Functions(system, decision, scenario, parameter, pipeline.engine.conventions)
        if not _varies(functions, pool + ([decision.chosen] if decision.chosen is not None else [])):
            continue
        _consistent(functions, pool, value, parameter)
        points = candidates(functions, decision, pool)
        up = [p for p in points if p > value]
        down = [p for p in reversed(points) if p < value]
        high, high_in, above = _walk(up, value, same, parameter, variants)
        low, low_in, below = _walk(down, value, same, parameter, variants)
        out.append(Interval(parameter, value, low, low_in, high, high_in, below, above))
    out.append(_lookahead(pipeline, variants, same, lookahead))
    return out


def _lookahead(pipeline: Pipeline, variants: Variants, same, K: int) -> Interval:
    clock = pipeline.scenario.clock
    if clock is not None:
        top = max(K, clock.end - clock.time_of(variants.state)) + 1     # beyond: every future is empty
        note = ""
    else:
        top = K + K_SCAN
        note = f"K walked up to {top}"
    high, high_in, above = _walk(list(range(K + 1, top + 1)), K, same, "lookahead", variants)
    low, low_in, below = _walk(list(range(K - 1, -1, -1)), K, same, "lookahead", variants)
    unbounded = clock is not None and above is None
    low, high = (low if low_in else low + 1), (high if high_in else high - 1)     # whole numbers: both ends included
    return Interval("lookahead", K, low, True, None if unbounded else high, True, below, above,
                    note if not unbounded else "every K from the low end on")
