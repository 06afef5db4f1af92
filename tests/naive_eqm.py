"""A deliberately naive transcription of the EqM formulas, for cross-checks.

No memoisation, no shared code with the engine: F^k is recomputed from the
definition every time it is needed.  Only the conventions' parameters are
read from a :class:`proactive_logic.conventions.Conventions` value.
"""

from __future__ import annotations

from fractions import Fraction

from proactive_logic.model.conventions import DEFAULT, Conventions, DeadEnd


class NaiveEqM:
    def __init__(self, system, conventions: Conventions = DEFAULT):
        self.sys = system
        self.c = conventions

    def f(self, s):
        succ = set(self.sys.successors(s))
        if not succ and self.c.dead_end is DeadEnd.STUTTER:
            succ = {s}
        return succ

    def F(self, s, k):
        if k == 0:
            return {s}
        out = set()
        for s2 in self.f(s):
            for s1 in self.F(s2, k - 1):
                out.add(s1)
        return out

    def sup(self, xs):
        xs = list(xs)
        return max(xs) if xs else self.c.sup_empty

    def inf(self, xs):
        xs = list(xs)
        return min(xs) if xs else self.c.inf_empty

    def Bnf(self, a, s, k=0):
        res = self.sys.results(a, s)
        if res is None:
            return Fraction(0)
        fut = set()
        for x in res:
            fut |= self.F(x, k)
        return self.inf(self.sys.des(x) for x in fut)

    def Des(self, s):
        return self.sys.des(s)

    def opp(self, i, a, s, k):
        F, Bnf, Des = self.F, self.Bnf, self.Des
        if i == 0:
            return min(1 - Des(s), Bnf(a, s))
        if i == 1:
            return min(1 - Des(s), self.sup(Bnf(a, x) for x in F(s, k)))
        if i == 2:
            return min(1 - Des(s), self.inf(Bnf(a, x) for x in F(s, k)))
        if i == 3:
            return self.sup(min(1 - Des(x), Bnf(a, x)) for x in F(s, k))
        if i == 4:
            return self.inf(min(1 - Des(x), Bnf(a, x)) for x in F(s, k))
        if i == 5:
            return min(self.sup(1 - Des(x) for x in F(s, k)), Bnf(a, s, k))
        if i == 6:
            return min(self.inf(1 - Des(x) for x in F(s, k)), Bnf(a, s, k))
        raise ValueError(i)

    def all_opps(self, s, K):
        out = {}
        for a in self.sys.actions:
            out[(0, a, 0)] = self.opp(0, a, s, 0)
            for k in range(1, K + 1):
                for i in range(1, 7):
                    out[(i, a, k)] = self.opp(i, a, s, k)
        return out

    def eq(self, s, K):
        return 1 - max(self.all_opps(s, K).values(), default=Fraction(0))
