from fractions import Fraction

import pytest
from hypothesis import given, strategies as st

from proactive_logic.exact import format_decimal, format_degree, parse_degree, parse_fraction


@pytest.mark.parametrize(
    "value, text",
    [(Fraction(2, 5), "0.4"), (Fraction(1), "1"), (Fraction(0), "0"), (Fraction(1, 100), "0.01"),
     (Fraction(1, 3), "1/3"), (Fraction(7, 8), "0.875"), (Fraction(3, 7), "3/7")],
)
def test_format_degree(value, text):
    assert format_degree(value) == text


@given(st.fractions(min_value=0, max_value=1))
def test_format_round_trips(value):
    assert Fraction(format_degree(value)) == value == parse_degree(format_degree(value))


@pytest.mark.parametrize("text, value", [("0.6", Fraction(3, 5)), ("2/5", Fraction(2, 5)), ("1e-2", Fraction(1, 100)), (" 1 ", Fraction(1))])
def test_parse(text, value):
    assert parse_degree(text) == value


@pytest.mark.parametrize("bad", ["1.5", "-0.1", "abc", "1/0", "nan", True, 0.5, None])
def test_parse_rejects(bad):
    with pytest.raises(ValueError):
        parse_degree(bad)


def test_parse_fraction_allows_out_of_range():
    assert parse_fraction("3/2") == Fraction(3, 2)


def test_format_decimal_marks_rounding():
    assert format_decimal(Fraction(1, 3)) == "~0.333"
    assert format_decimal(Fraction(2, 5)) == "0.4"


def test_scale_to_a_common_denominator():
    from proactive_logic.exact import scale

    assert scale(Fraction(3, 5), 100) == 60 and scale(Fraction(1), 7) == 7
    with pytest.raises(ValueError, match="not a multiple of 1/10"):
        scale(Fraction(1, 3), 10)
