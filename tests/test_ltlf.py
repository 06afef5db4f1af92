"""The property language: parser, definition, progression and explanations."""

from fractions import Fraction

import pytest
from hypothesis import given, strategies as st

from ltlf_strategies import formulas, observations
from proactive_logic.errors import InputError
from proactive_logic.ltlf.semantics import Observation, at_end, explain, holds, progress, proposition
from proactive_logic.ltlf.syntax import Atom, Compare, Did, Intends, parse

ATOMS = ["p", "q", "outside(user)"]
ACTIONS = ["warn", "gather(dog)"]


def obs(*atoms, did=None, des="1", eq="1"):
    return Observation(frozenset(atoms), did, None, Fraction(des), Fraction(eq))


@given(formulas(ATOMS, ACTIONS))
def test_printed_formulas_parse_back(f):
    assert parse(str(f)) == f


def test_precedence_and_associativity():
    assert parse("!a U b & c") == parse("((!a) U b) & c")
    assert parse("a -> b -> c") == parse("a -> (b -> c)")
    assert parse("a U b U c") == parse("a U (b U c)")
    assert parse("a | b & c") == parse("a | (b & c)")
    assert parse("G F a") == parse("G (F a)")
    assert parse("des >= 0.5") == Compare("des", ">=", Fraction(1, 2))
    assert parse("eq != 1/3") == Compare("eq", "!=", Fraction(1, 3))
    assert parse("did(gather(water_bottle))") == Did("gather(water_bottle)")
    assert parse("intends(hiking)") == Intends("hiking")
    assert parse("intends(ann, hiking)") == Intends("hiking", human="ann") and str(Intends("hiking", human="ann")) == "intends(ann,hiking)"
    assert parse("time(3)") == Atom("time(3)")
    assert parse("desk(x)") == Atom("desk(x)")  # a keyword prefix is still an atom


@pytest.mark.parametrize("text, column, expected", [
    ("a ->", 5, "end of formula"),
    ("a b", 3, "unexpected 'b'"),
    ("a & (b", 7, "expected ')'"),
    ("G (a | )", 8, "an atom"),
    ("a % b", 3, "unexpected '%'"),
    ("des < 2", 7, "outside [0, 1]"),
    ("des < x", 7, "a number"),
    ("did(a, b)", 1, "takes one argument"),
    ("intends", 1, "takes a goal, or a human and a goal"),
    ("intends(a, b, c)", 1, "takes a goal, or a human and a goal"),
    ("Outside(user)", 1, "unexpected"),
])
def test_syntax_errors_name_the_column(text, column, expected):
    with pytest.raises(InputError) as error:
        parse(text)
    message = str(error.value)
    assert f"column {column}:" in message and expected in message
    assert "\n" not in message


def test_empty_formula():
    with pytest.raises(InputError, match="empty formula"):
        parse("  ")


# -- the definition on hand-made traces ----------------------------------------------------
def test_finite_trace_semantics():
    trace = [obs("p"), obs("p"), obs("q")]
    assert holds(parse("p U q"), trace)
    assert not holds(parse("G p"), trace)
    assert holds(parse("F q"), trace)
    assert holds(parse("X X q"), trace)
    assert not holds(parse("X X X true"), trace)          # strong next: nothing after the last position
    assert holds(parse("F !X true"), trace)               # there is a last position
    assert holds(parse("G q"), trace, 2)                  # G at the last position is its argument there
    assert not holds(parse("p U r"), trace)
    assert holds(parse("!(!q U p)"), [obs("q"), obs("p")]) is True
    assert holds(parse("des < 0.5 & eq = 1"), [obs(des="0.4")])
    assert holds(parse("did(gather)"), [obs(did="gather(dog)")])   # a family name matches every instance
    assert not holds(parse("did(gather(cat))"), [obs(did="gather(dog)")])


@given(formulas(ATOMS, ACTIONS), st.lists(observations(ATOMS, ACTIONS), min_size=1, max_size=5))
def test_progression_is_the_definition(f, trace):
    g = f
    for o in trace[:-1]:
        g = progress(g, o)
    assert at_end(g, trace[-1]) == holds(f, trace)


@given(formulas(ATOMS, ACTIONS), st.lists(observations(ATOMS, ACTIONS), min_size=1, max_size=5))
def test_explanations_are_true_statements(f, trace):
    reasons = explain(f, trace)
    assert reasons
    for r in reasons:
        if r.note == "no next step":
            assert r.position == len(trace) - 1
        else:
            assert proposition(r.formula, trace[r.position]) == r.value


def test_explanation_of_a_precedence_violation():
    f = parse("!(!did(warn) U (outside(user) & current_weather(hail)))")
    trace = [obs(), obs(), obs("outside(user)", "current_weather(hail)")]
    assert not holds(f, trace)
    text = [(r.position, r.text()) for r in explain(f, trace)]
    assert text == [(0, "did(warn) is false"), (1, "did(warn) is false"),
                    (2, "outside(user) is true"), (2, "current_weather(hail) is true")]
