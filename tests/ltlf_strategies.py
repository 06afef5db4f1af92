"""Hypothesis strategies: LTLf formulas over a system's atoms and actions, and traces."""

from __future__ import annotations

from hypothesis import strategies as st

from proactive_logic.ltlf.semantics import Observation
from proactive_logic.ltlf.syntax import (
    Always, And, Atom, Compare, Const, Did, Eventually, Implies, Intends, Next, Not, Or, Until, COMPARISONS,
    QUANTITIES
)
from strategies import degrees


def formulas(atoms: list[str], actions: list[str], max_leaves: int = 8, goals: list[str] = ()):
    leaves = [st.builds(Const, st.booleans()),
              st.builds(Compare, st.sampled_from(QUANTITIES), st.sampled_from(COMPARISONS), degrees())]
    if atoms:
        leaves.append(st.builds(Atom, st.sampled_from(atoms)))
    if actions:
        leaves.append(st.builds(Did, st.sampled_from(actions)))
    if goals:
        leaves.append(st.builds(Intends, st.sampled_from(list(goals))))
    unary = [Not, Next, Eventually, Always]
    binary = [And, Or, Implies, Until]
    return st.recursive(
        st.one_of(leaves),
        lambda inner: st.one_of(
            st.builds(lambda op, f: op(f), st.sampled_from(unary), inner),
            st.builds(lambda op, f, g: op(f, g), st.sampled_from(binary), inner, inner),
        ),
        max_leaves=max_leaves,
    )


def observations(atoms: list[str], actions: list[str]):
    return st.builds(
        Observation,
        st.frozensets(st.sampled_from(atoms)) if atoms else st.just(frozenset()),
        st.one_of(st.none(), st.sampled_from(actions)) if actions else st.none(),
        st.none(),
        degrees(),
        degrees(),
    )
