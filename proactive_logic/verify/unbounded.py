"""The unbounded proof layer: the EqM definitions for every finite system at once.

States and actions are uninterpreted sorts ``State`` and ``Action`` (of any
size), look-ahead steps are integers.  Des is a function into [0, 1]; the
free-run a relation ``fr``; an action scheme's applicability ``app`` and its
results ``res`` relations; ``F(k, s, x)`` (x in F^k(s)) is defined by
recursion on k: ``F(0, s, x) <=> x = s`` and ``F(k + 1, s, x) <=> exists u.
F(k, s, u) and step(u, x)``, where ``step`` is the free-run, or under the
stutter convention the free-run with a self-loop at dead ends.

A minimum or maximum over a set (the Bnf's futures, F^k(s), the pool) is a
function with four axioms (after skolemising the existentials): it is a
bound of every member; a witness function names a member whenever the set
has one; the bound equals the witness's value when the witness is a member;
and it is the convention's empty value when the witness is not.  That is the
definition of a minimum (maximum) over a *finite* set, the one assumption
beyond the definitions: a set of an infinite model need not have a least
member, and the axioms then say it has one.

Everything is universally quantified; the solver gets the axioms and the
negation of a theorem's statement at fresh constants, and the theorem holds
for every finite system when that is unsatisfiable
(:mod:`.unbounded_prover` writes the query once as SMT-LIB for z3 and cvc5).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Callable

import z3

from ..model.conventions import INAPPLICABLE_BENEFIT, Conventions, DeadEnd


def _q(value) -> z3.ArithRef:
    return z3.RealVal(str(value))


def _numeral(k) -> int:
    return k if isinstance(k, int) else k.as_long()


def _min(a, b):
    return z3.If(a <= b, a, b)


@dataclass(frozen=True)
class Aggregate:
    """One minimum or maximum over a set, as a function of the set's parameters."""

    name: str
    value: z3.FuncDeclRef   # the bound
    witness: z3.FuncDeclRef


class Definitions:
    """The symbols, the axioms and the EqM terms of one convention."""

    def __init__(self, conventions: Conventions, lookaheads: int | None = None) -> None:
        """``lookaheads``: ``None`` for a symbolic (integer) look-ahead, the proofs' case;
        a number L for the look-aheads 0..L only, each its own symbols, so that every
        quantifier ranges over states and actions alone (a refutation's search for a
        finite countermodel)."""
        self.c = conventions
        self.fixed = lookaheads
        S = self.State = z3.DeclareSort("State")
        A = self.Action = z3.DeclareSort("Action")
        I, R, B = z3.IntSort(), z3.RealSort(), z3.BoolSort()
        self.des = z3.Function("des", S, R)
        self.fr = z3.Function("fr", S, S, B)
        self.app = z3.Function("app", A, S, B)
        self.res = z3.Function("res", A, S, S, B)
        self._bf: dict = {}
        self.axioms: list[z3.BoolRef] = []
        self._aggregates: dict[str, Aggregate] = {}
        self._instantiated = False   # instances() taken: a later aggregate's axioms would be missing from them
        x, y, u, s, t = z3.Consts("x y u s t", S)
        a = z3.Const("a", A)
        k = z3.Int("k")
        self.axioms.append(z3.ForAll([x], z3.And(0 <= self.des(x), self.des(x) <= 1)))
        # an action scheme is applicable exactly where it has a result (as in explicit systems)
        some = z3.Function("res_some", A, S, S)
        self.axioms += [z3.ForAll([a, s, t], z3.Implies(self.res(a, s, t), self.app(a, s))),
                        z3.ForAll([a, s], z3.Implies(self.app(a, s), self.res(a, s, some(a, s))))]
        # step: the free-run, with a self-loop at a dead end under the stutter convention
        stutter = conventions.dead_end is DeadEnd.STUTTER
        if stutter:
            succ = self.succ = z3.Function("succ", S, S)   # a successor, when there is one
            dead = self.dead = z3.Function("dead", S, B)
            self.axioms += [z3.ForAll([x, y], z3.Implies(self.fr(x, y), self.fr(x, succ(x)))),
                            z3.ForAll([x], dead(x) == z3.Not(self.fr(x, succ(x))))]
            self.step = lambda p, q: z3.Or(self.fr(p, q), z3.And(p == q, dead(p)))
        else:
            self.step = self.fr
        # F^k by recursion on k (its predecessor function skolemises the existential)
        if lookaheads is None:
            F, pred = z3.Function("F", I, S, S, B), z3.Function("F_pred", I, S, S, S)
            self.F = F
            self.axioms += [
                z3.ForAll([s, x], F(0, s, x) == (x == s)),
                z3.ForAll([k, s, u, x], z3.Implies(z3.And(k >= 0, F(k, s, u), self.fr(u, x)), F(k + 1, s, x)),
                          patterns=[z3.MultiPattern(F(k, s, u), self.fr(u, x))]),
                z3.ForAll([k, s, x], z3.Implies(z3.And(k >= 0, F(k + 1, s, x)),
                                                z3.And(F(k, s, pred(k, s, x)), self.step(pred(k, s, x), x)))),
                z3.ForAll([k, s, x], z3.Implies(k < 0, z3.Not(F(k, s, x)))),
            ]
            if stutter:
                self.axioms.append(z3.ForAll([k, s, u], z3.Implies(z3.And(k >= 0, F(k, s, u), dead(u)), F(k + 1, s, u)),
                                             patterns=[z3.MultiPattern(F(k, s, u), dead(u))]))
        else:
            Fs = [z3.Function(f"F{j}", S, S, B) for j in range(lookaheads + 1)]
            self.F = lambda j, p, q: Fs[_numeral(j)](p, q)
            self.axioms.append(z3.ForAll([s, x], Fs[0](s, x) == (x == s)))
            for j in range(lookaheads):
                pred = z3.Function(f"F{j}_pred", S, S, S)
                self.axioms += [
                    z3.ForAll([s, u, x], z3.Implies(z3.And(Fs[j](s, u), self.step(u, x)), Fs[j + 1](s, x))),
                    z3.ForAll([s, x], z3.Implies(Fs[j + 1](s, x), z3.And(Fs[j](s, pred(s, x)), self.step(pred(s, x), x)))),
                ]
        # Bnf's set: F^k(a(s)) = {x | exists t. res(a, s, t) and F(k, t, x)}, one per fixed k
        for j in self._ks():
            BF = self._symbol("BF", [A, S], B, j)
            via = self._symbol("BF_via", [A, S], S, j)
            kk = k if j is None else j
            bf = (lambda p, q, r, z, BF=BF: BF(p, q, r, z)) if j is None else (lambda p, q, r, z, BF=BF: BF(p, q, z))
            vars_ = [a, s, k, t, x] if j is None else [a, s, t, x]
            vars2 = [a, s, k, x] if j is None else [a, s, x]
            v = via(a, s, k, x) if j is None else via(a, s, x)
            self.axioms += [
                z3.ForAll(vars_, z3.Implies(z3.And(self.res(a, s, t), self.F(kk, t, x)), bf(a, s, kk, x))),
                z3.ForAll(vars2, z3.Implies(bf(a, s, kk, x), z3.And(self.res(a, s, v), self.F(kk, v, x)))),
            ]
            self._bf[j] = bf

    def _ks(self) -> list:
        return [None] if self.fixed is None else list(range(self.fixed + 1))

    def _symbol(self, name: str, params: list, sort, j):
        """A function with an integer look-ahead argument (symbolic), or one per fixed look-ahead."""
        if j is None:
            return z3.Function(name, *params, z3.IntSort(), *([self.State] if name.startswith("BF") else []), sort)
        return z3.Function(f"{name}{j}", *params, *([self.State] if name.startswith("BF") else []), sort)

    def BF(self, a, s, k, x):
        j = None if self.fixed is None else _numeral(k)
        return self._bf[j](a, s, k, x)

    # -- aggregates ---------------------------------------------------------------------------
    def _new_aggregate(self, name: str) -> None:
        """An aggregate's axioms are made with its first term; refused once :meth:`instances`
        has instantiated the axioms, which would then silently lack them (and leave the
        aggregate uninterpreted on the concrete system)."""
        if self._instantiated:
            raise RuntimeError(f"the aggregate {name} is made after instances() were taken, which lack its "
                               "axioms: build every term first")

    def aggregate(self, name: str, params: list, member: Callable, value: Callable, empty, maximum: bool) -> Aggregate:
        """max/min of ``value(p, x)`` over the x with ``member(p, x)``; ``empty`` when there is none."""
        found = self._aggregates.get(name)
        if found is not None:
            return found
        self._new_aggregate(name)
        bound = z3.Function(name, *params, z3.RealSort())
        witness = z3.Function(f"{name}_w", *params, self.State)
        p = [z3.Const(f"p{i}", sort) for i, sort in enumerate(params)]
        x = z3.Const("x", self.State)
        w = witness(*p)
        beyond = (lambda b, v: b >= v) if maximum else (lambda b, v: b <= v)
        self.axioms += [
            z3.ForAll(p + [x], z3.Implies(member(p, x), beyond(bound(*p), value(p, x))),
                      patterns=[z3.MultiPattern(member(p, x), bound(*p))]),
            z3.ForAll(p + [x], z3.Implies(member(p, x), member(p, w)), patterns=[z3.MultiPattern(member(p, x), bound(*p))]),
            z3.ForAll(p, z3.Implies(member(p, w), bound(*p) == value(p, w)), patterns=[bound(*p)]),
            z3.ForAll(p, z3.Implies(z3.Not(member(p, w)), bound(*p) == _q(empty)), patterns=[bound(*p)]),
        ]
        found = self._aggregates[name] = Aggregate(name, bound, witness)
        return found

    def at(self, name: str, params: list, args: list, k, member: Callable, value: Callable, empty, top: bool):
        """The aggregate ``name`` at look-ahead ``k`` applied to ``args``: ``member(q, k, x)`` and
        ``value(q, k, x)`` with ``q`` the parameters; an integer argument k when the look-ahead
        is symbolic, a function per look-ahead when it is fixed."""
        if self.fixed is None:
            agg = self.aggregate(name, params + [z3.IntSort()], lambda q, x: member(q[:-1], q[-1], x),
                                 lambda q, x: value(q[:-1], q[-1], x), empty, top)
            return agg.value(*args, k)
        j = _numeral(k)
        agg = self.aggregate(f"{name}{j}", params, lambda q, x: member(q, j, x), lambda q, x: value(q, j, x), empty, top)
        return agg.value(*args)

    # -- the EqM terms --------------------------------------------------------------------------
    def undes(self, x):
        return 1 - self.des(x)

    def bnf(self, a, s, k):
        """Bnf(a, s, k): min Des over F^k(a(s)); INAPPLICABLE_BENEFIT where a is not applicable."""
        low = self.at("bnf", [self.Action, self.State], [a, s], k, lambda q, j, x: self.BF(q[0], q[1], j, x),
                      lambda q, j, x: self.des(x), self.c.inf_empty, False)
        return z3.If(self.app(a, s), low, _q(INAPPLICABLE_BENEFIT))

    def m(self, a, x):
        return _min(self.undes(x), self.bnf(a, x, 0))

    def over_future(self, what: str, a, s, k, top: bool):
        """max (``top``) or min over F^k(s) of 1 - Des, Bnf(a, x, 0) or min(1 - Des(x), Bnf(a, x, 0))."""
        name = f"{what}_{'max' if top else 'min'}"
        empty = self.c.sup_empty if top else self.c.inf_empty
        if what == "undes":
            return self.at(name, [self.State], [s], k, lambda q, j, x: self.F(j, q[0], x),
                           lambda q, j, x: self.undes(x), empty, top)
        value = (lambda q, j, x: self.bnf(q[0], x, 0)) if what == "bnf" else (lambda q, j, x: self.m(q[0], x))
        return self.at(name, [self.Action, self.State], [a, s], k, lambda q, j, x: self.F(j, q[1], x), value, empty, top)

    def opp(self, kind: int, a, s, k):
        """The degree of Opp_kind(a, s, k)."""
        if kind == 0:
            return _min(self.undes(s), self.bnf(a, s, 0))
        if kind in (1, 2):
            return _min(self.undes(s), self.over_future("bnf", a, s, k, kind == 1))
        if kind in (3, 4):
            return self.over_future("m", a, s, k, kind == 3)
        if kind in (5, 6):
            return _min(self.over_future("undes", None, s, k, kind == 5), self.bnf(a, s, k))
        raise ValueError(f"there is no opportunity type {kind}")

    def key(self, kind: int, a, s, k):
        """The aggregate in Opp_kind(a, s, k) that mentions a, s and k (a trigger for the pool's axioms)."""
        if kind == 0:
            return self.at("bnf", [self.Action, self.State], [a, s], 0, lambda q, j, x: self.BF(q[0], q[1], j, x),
                           lambda q, j, x: self.des(x), self.c.inf_empty, False)
        if kind in (5, 6):
            return self.at("bnf", [self.Action, self.State], [a, s], k, lambda q, j, x: self.BF(q[0], q[1], j, x),
                           lambda q, j, x: self.des(x), self.c.inf_empty, False)
        what = "bnf" if kind in (1, 2) else "m"
        return self.over_future(what, a, s, k, kind in (1, 3))

    def pool_max(self, s, K, extra=None):
        """max(0, every Opp_0(a, s, 0) and every Opp_i(a, s, k), 1 <= i <= 6, 1 <= k <= K), as
        in the bounded layer: the largest degree EqM(s, K) could choose, 0 when none is positive.
        ``extra``: one more degree in the pool (the integrated pool's HIRR opportunity)."""
        S, A, I, R = self.State, self.Action, z3.IntSort(), z3.RealSort()
        x, a, k = z3.Const("x", S), z3.Const("a", A), z3.Int("k")
        if self.fixed is None:
            name, K_ = "pool_max" if extra is None else "pool_max_hirr", z3.Int("K")
            bound, wa = z3.Function(name, S, I, R), z3.Function(f"{name}_wa", S, I, A)
            wk, wi = z3.Function(f"{name}_wk", S, I, I), z3.Function(f"{name}_wi", S, I, I)
            b, v, A_, k_, i_ = bound(x, K_), [x, K_], wa(x, K_), wk(x, K_), wi(x, K_)
            members = [(i, kk) for i in range(1, 7) for kk in [k]]
            in_range = lambda kk: z3.And(1 <= kk, kk <= K_)  # noqa: E731
            args = (s, K)
        else:
            Kj = _numeral(K)
            name = f"pool_max{Kj}" if extra is None else f"pool_max_hirr{Kj}"
            bound, wa = z3.Function(name, S, R), z3.Function(f"{name}_wa", S, A)
            wk, wi = z3.Function(f"{name}_wk", S, I), z3.Function(f"{name}_wi", S, I)
            b, v, A_, k_, i_ = bound(x), [x], wa(x), wk(x), wi(x)
            members = [(i, kk) for i in range(1, 7) for kk in range(1, Kj + 1)]
            in_range = lambda kk: True  # noqa: E731
            args = (s,)
        if name not in self._aggregates:
            self._new_aggregate(name)
            self.axioms += [z3.ForAll(v, b >= 0), z3.ForAll(v + [a], b >= self.opp(0, a, x, 0))]
            self.axioms[-1] = z3.ForAll(v + [a], b >= self.opp(0, a, x, 0), patterns=[z3.MultiPattern(b, self.key(0, a, x, 0))])
            for i, kk in members:
                body = z3.Implies(in_range(kk), b >= self.opp(i, a, x, kk))
                self.axioms.append(z3.ForAll(v + [a] + ([k] if self.fixed is None else []), body,
                                             patterns=[z3.MultiPattern(b, self.key(i, a, x, kk))]))
            attained = [b == 0, z3.And(i_ == 0, b == self.opp(0, A_, x, 0))]
            if extra is not None:
                self.axioms.append(z3.ForAll(v, b >= extra))
                attained.append(b == extra)
            if self.fixed is None:
                attained += [z3.And(i_ == i, in_range(k_), b == self.opp(i, A_, x, k_)) for i in range(1, 7)]
            else:
                attained += [z3.And(i_ == i, k_ == kk, b == self.opp(i, A_, x, kk)) for i, kk in members]
            self.axioms.append(z3.ForAll(v, z3.Or(attained), patterns=[b]))
            self._aggregates[name] = Aggregate(name, bound, wa)
        return bound(*args)

    def eq(self, s, K):
        return 1 - self.pool_max(s, K)

    # -- a concrete system ---------------------------------------------------------------------------
    def concrete(self, system) -> tuple[list, dict, dict]:
        """Facts that make the sorts an explicit system's states and actions (distinct
        constants that are all there is) and Des, the free-run and the actions its own;
        with the constants by state and by action name."""
        S, A = self.State, self.Action
        states = {n: z3.Const(f"st_{i}", S) for i, n in enumerate(system.states)}
        actions = {n: z3.Const(f"ac_{i}", A) for i, n in enumerate(system.actions)}
        x, a = z3.Const("x", S), z3.Const("a", A)
        facts = [z3.ForAll([x], z3.Or([x == c for c in states.values()]))]
        facts += [z3.Distinct(*states.values())] if len(states) > 1 else []
        if actions:
            facts += [z3.ForAll([a], z3.Or([a == c for c in actions.values()]))]
            facts += [z3.Distinct(*actions.values())] if len(actions) > 1 else []
        else:
            facts.append(z3.ForAll([a, x], z3.Not(self.app(a, x))))  # no action scheme: none is applicable
        for n, c in states.items():
            facts.append(self.des(c) == _q(system.des(n)))
            successors = set(system.successors(n))
            facts += [self.fr(c, d) == (m in successors) for m, d in states.items()]
            for name, ca in actions.items():
                results = system.action_map[name].get(n)
                facts.append(self.app(ca, c) == (results is not None))
                facts += [self.res(ca, c, d) == (results is not None and m in results) for m, d in states.items()]
        return facts, states, actions

    def instances(self, states: list, actions: list, lookahead: int) -> list:
        """Every axiom instantiated at the given state and action constants and at the
        look-aheads -1 .. lookahead + 1 (simplified, the trivial ones left out):
        quantifier-free consequences of the axioms (a solver decides them), enough to
        evaluate every term up to ``lookahead`` on a concrete system whose elements are
        exactly these constants; with that system's domain closure at every other State
        or Action term of the instances (a witness, a predecessor, a successor: it is one
        of the constants), which z3 would otherwise find only by model-based
        instantiation of :meth:`concrete`'s quantified closure, many times slower.

        The axioms are those made so far: an aggregate's axioms are made with its first
        term, so every term must be built before (a later aggregate is refused)."""
        self._instantiated = True
        domains = {"State": states, "Action": actions, "Int": [z3.IntVal(i) for i in range(-1, lookahead + 2)]}

        def instantiate(f) -> list:
            if not (z3.is_quantifier(f) and f.is_forall()):
                return [f]
            sorts = [str(f.var_sort(i)) for i in range(f.num_vars())]
            out = []
            for values in itertools.product(*(domains[s] for s in sorts)):
                out += instantiate(z3.substitute_vars(f.body(), *reversed(values)))  # Var(0) is the last bound
            return out

        ground = [g for g in (z3.simplify(f) for axiom in self.axioms for f in instantiate(axiom)) if not z3.is_true(g)]
        elements = {str(self.State): states, str(self.Action): actions}
        constants = {c.get_id() for c in states + actions}
        seen, todo, closure = set(), list(ground), []
        while todo:
            t = todo.pop()
            if t.get_id() in seen:
                continue
            seen.add(t.get_id())
            if not z3.is_app(t):
                continue
            todo += t.children()
            among = elements.get(str(t.sort()))
            if among and t.get_id() not in constants:
                closure.append(z3.Or([t == c for c in among]))
        return ground + closure
