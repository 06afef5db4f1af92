"""The property language: LTLf formulas as frozen dataclasses, parsed with lark.

Grammar, loosest binding first (``->`` is right-associative, ``U`` too)::

    formula  := disj ( "->" formula )?
    disj     := conj ( "|" conj )*
    conj     := until ( "&" until )*
    until    := unary ( "U" until )?
    unary    := ( "!" | "X" | "F" | "G" | "F<=" N | "G<=" N ) unary | primary
    primary  := "(" formula ")" | "true" | "false"
              | ( "des" | "eq" ) ( "<" | "<=" | ">" | ">=" | "=" | "!=" ) NUMBER
              | atom

An atom: a ground atom of the scenario (``current_weather(hail)``),
``did(ACTION)`` (the robot enacted ACTION here; ``did(gather)`` matches every
``gather(...)``), ``intends(GOAL)`` (Algorithm 1 recognized GOAL here; with
several humans, for some human) or ``intends(HUMAN, GOAL)``.  Numbers are exact
(``0.5``, ``1/3``); ``F<=n f`` is f within n steps.  Atoms are lower-case, the
operators upper-case.  The meaning: :mod:`proactive_logic.ltlf.semantics`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from .parser_tables import (Lark_StandAlone, Token, Transformer, UnexpectedCharacters, UnexpectedEOF, UnexpectedInput,
                            UnexpectedToken, VisitError)

from ..errors import InputError
from ..exact import format_degree, parse_degree
from ..model.atoms import names_action

COMPARISONS = ("<", "<=", ">", ">=", "=", "!=")
QUANTITIES = ("des", "eq")


class Formula:
    """Base of every formula node; ``str()`` gives text the parser reads back."""

    precedence = 9

    def children(self) -> tuple["Formula", ...]:
        return ()

    def subformulas(self) -> list["Formula"]:
        """Every node, children before parents, each once."""
        seen: dict[Formula, None] = {}

        def walk(f: Formula) -> None:
            for c in f.children():
                walk(c)
            seen.setdefault(f, None)

        walk(self)
        return list(seen)


@dataclass(frozen=True)
class Const(Formula):
    value: bool

    def __str__(self) -> str:
        return "true" if self.value else "false"


@dataclass(frozen=True)
class Atom(Formula):
    """A ground atom of the state."""

    name: str
    column: int = field(default=0, compare=False)
    line: int = field(default=1, compare=False)

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class Did(Formula):
    """The robot enacted ``action`` at this step (a family name matches every instance).

    ``also``: the other names the same robot action is recorded under (a scheme's PDDL
    action, a PDDL action's scheme), given by the system the formula is checked on
    (:func:`named_alike`); the text of the formula is ``did(action)`` all the same."""

    action: str
    column: int = field(default=0, compare=False)
    line: int = field(default=1, compare=False)
    also: frozenset[str] = frozenset()

    def matches(self, enacted: str | None) -> bool:
        return enacted is not None and (names_action(self.action, enacted)
                                        or any(names_action(a, enacted) for a in self.also))

    def __str__(self) -> str:
        return f"did({self.action})"


@dataclass(frozen=True)
class Intends(Formula):
    """``intends(g)``: some human's recognised intention is g; ``intends(h, g)``: human h's is."""

    goal: str
    column: int = field(default=0, compare=False)
    line: int = field(default=1, compare=False)
    human: str | None = None

    def __str__(self) -> str:
        return f"intends({self.goal})" if self.human is None else f"intends({self.human},{self.goal})"


@dataclass(frozen=True)
class Compare(Formula):
    quantity: str  # "des" | "eq"
    op: str
    value: Fraction

    def test(self, x: Fraction) -> bool:
        v = self.value
        return {"<": x < v, "<=": x <= v, ">": x > v, ">=": x >= v, "=": x == v, "!=": x != v}[self.op]

    def __str__(self) -> str:
        return f"{self.quantity} {self.op} {format_degree(self.value)}"


@dataclass(frozen=True)
class Unary(Formula):
    arg: Formula
    precedence = 8
    symbol = ""

    def children(self):
        return (self.arg,)

    def __str__(self) -> str:
        return self.symbol + _wrap(self.arg, self.precedence)


class Not(Unary):
    symbol = "!"


class Next(Unary):
    """Strong next."""

    symbol = "X "


class Eventually(Unary):
    symbol = "F "


class Always(Unary):
    symbol = "G "


@dataclass(frozen=True)
class Binary(Formula):
    left: Formula
    right: Formula
    symbol = ""
    right_associative = False

    def children(self):
        return (self.left, self.right)

    def __str__(self) -> str:
        p, r = self.precedence, self.right_associative
        return f"{_wrap(self.left, p + r)} {self.symbol} {_wrap(self.right, p + (not r))}"


class Until(Binary):
    symbol, precedence, right_associative = "U", 7, True


class And(Binary):
    symbol, precedence = "&", 6


class Or(Binary):
    symbol, precedence = "|", 5


class Implies(Binary):
    symbol, precedence, right_associative = "->", 4, True


def _wrap(f: Formula, at_least: int) -> str:
    return str(f) if f.precedence >= at_least else f"({f})"


# -- the parser -----------------------------------------------------------------------

_EXPECTED = {
    "IMPLIES": "'->'", "VBAR": "'|'", "AMPERSAND": "'&'", "U": "'U'", "BANG": "'!'", "X": "'X'", "F": "'F'",
    "G": "'G'", "LPAR": "'('", "RPAR": "')'", "COMMA": "','", "TRUE": "'true'", "FALSE": "'false'",
    "QUANTITY": "'des' or 'eq'", "CMP": "a comparison (< <= > >= = !=)", "NUMBER": "a number", "NAME": "an atom",
    "INT": "a number", "WITHIN": "'<=N'", "$END": "the end",
}

_parser = Lark_StandAlone()    # the grammar's LALR tables, built once and stored (.grammar, .standalone)


class _Build(Transformer):
    def implies(self, items):
        return Implies(items[0], items[2])

    def or_(self, items):
        return Or(*items)

    def and_(self, items):
        return And(*items)

    def until(self, items):
        return Until(*items)

    def not_(self, items):
        return Not(items[0])

    def next(self, items):
        return Next(items[0])

    def eventually(self, items):
        return Eventually(items[0])

    def always(self, items):
        return Always(items[0])

    def eventually_within(self, items):    # F<=n f: f | X (f | X ...), n times
        return _within(items, lambda f, rest: Or(f, Next(rest)))

    def always_within(self, items):        # G<=n f: f & !X !(...), n times (a weak next)
        return _within(items, lambda f, rest: And(f, Not(Next(Not(rest)))))

    def true(self, _):
        return Const(True)

    def false(self, _):
        return Const(False)

    def compare(self, items):
        quantity, op, number = items
        try:
            value = parse_degree(str(number))
        except ValueError as error:
            raise _Problem(number.column, str(error), number.line) from None
        return Compare(str(quantity), str(op), value)

    def arguments(self, items):
        return "(" + ",".join(items) + ")"

    def term(self, items):
        return "".join(str(i) for i in items)

    def atom(self, items):
        name: Token = items[0]
        text = "".join(str(i) for i in items)
        inner = items[1][1:-1] if len(items) > 1 else None
        if name == "intends" and inner is not None and _top_level(inner).count(",") == 1:
            human, goal = (part.strip() for part in _split_top_level(inner))
            if "(" in human or "(" in goal:
                raise _Problem(name.column, f"intends(HUMAN, GOAL) takes two names, got {text}", name.line)
            return Intends(goal, name.column, name.line, human)
        if name in ("did", "intends"):
            if inner is None or "," in _top_level(inner):
                takes = "one argument" if name == "did" else "a goal, or a human and a goal"
                raise _Problem(name.column, f"{name}(...) takes {takes}, got {text}", name.line)
            return Did(inner, name.column, name.line) if name == "did" else Intends(inner, name.column, name.line)
        return Atom(text, name.column, name.line)


MAX_WITHIN = 64   # F<=n, G<=n: the most steps (each is written out as one more X)


def _within(items, step) -> Formula:
    token, f = items
    n = int(str(token)[2:].strip())
    if n > MAX_WITHIN:
        raise _Problem(token.column, f"a bound of at most {MAX_WITHIN} steps, got {n}", token.line)
    out = f
    for _ in range(n):
        out = step(f, out)
    return out


def _top_level(text: str) -> str:
    """``text`` with every parenthesised part removed."""
    out, depth = [], 0
    for ch in text:
        depth += ch == "("
        if depth == 0:
            out.append(ch)
        depth -= ch == ")"
    return "".join(out)


def _split_top_level(text: str) -> list[str]:
    """``text`` split at its commas outside parentheses."""
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        depth += (ch == "(") - (ch == ")")
        if ch == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    return parts + [text[start:]]


class _Problem(Exception):
    def __init__(self, column: int, problem: str, line: int = 1) -> None:
        super().__init__(problem)
        self.column, self.problem, self.line = column, problem, line


MAX_DEPTH = 200


def position(text: str, line: int, column: int) -> str:
    """``column C`` for a one-line formula, ``line L, column C`` for one of several lines."""
    return f"line {line}, column {column}" if "\n" in text.strip("\n") else f"column {column}"


def depth(f: Formula) -> int:
    """The nesting depth of ``f``, without recursion."""
    deepest, stack = 0, [(f, 1)]
    while stack:
        g, d = stack.pop()
        deepest = max(deepest, d)
        stack.extend((c, d + 1) for c in g.children())
    return deepest


def parse(text: str, where: tuple[str | None, str] = (None, "--property")) -> Formula:
    """Parse a formula; a syntax error is an :class:`InputError` naming the column."""
    file, place = where
    if not text.strip():
        raise InputError(file, place, "empty formula")
    too_deep = InputError(file, place, f"the formula is nested too deeply (at most {MAX_DEPTH} levels)")
    try:
        formula = _Build().transform(_parser.parse(text))
    except VisitError as error:
        inner = error.orig_exc
        if isinstance(inner, _Problem):
            raise InputError(file, place, f"{position(text, inner.line, inner.column)}: {inner.problem}") from None
        if isinstance(inner, RecursionError):
            raise too_deep from None
        raise
    except UnexpectedInput as error:
        raise InputError(file, place, _syntax_problem(text, error)) from None
    except RecursionError:
        raise too_deep from None
    if depth(formula) > MAX_DEPTH:
        raise too_deep
    return formula


def _syntax_problem(text: str, error: UnexpectedInput) -> str:
    column, line = getattr(error, "column", None), getattr(error, "line", 1)
    if isinstance(error, UnexpectedEOF) or (isinstance(error, UnexpectedToken) and error.token.type == "$END"):
        lines = text.rstrip().split("\n")
        line, column = len(lines), len(lines[-1]) + 1
        found = "end of formula"
    elif isinstance(error, UnexpectedCharacters):
        found = repr(text[error.pos_in_stream or 0])
    else:
        found = repr(str(error.token))  # type: ignore[attr-defined]
    expected = sorted({_EXPECTED.get(t, t) for t in getattr(error, "expected", None) or getattr(error, "allowed", ())
                       if not t.startswith("__")})
    wanted = f"; expected {', '.join(expected)}" if expected else ""
    return f"{position(text, line or 1, column or 1)}: unexpected {found}{wanted}"
