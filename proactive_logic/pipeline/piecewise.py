"""Exact piecewise-linear functions of one parameter on [0, 1] (``explain
--sensitivity``): every EqM degree and HIRR's degree is built from Des values,
``1 - x``, constants, min and max (and the Des change), so as a function of one
Des rule's value, or of the effect e, it is piecewise linear with rational
breakpoints.  Built from the same formulas, never sampled."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

ZERO, ONE = Fraction(0), Fraction(1)


@dataclass(frozen=True)
class Piece:
    low: Fraction
    high: Fraction
    slope: Fraction
    offset: Fraction

    def at(self, x: Fraction) -> Fraction:
        return self.slope * x + self.offset


@dataclass(frozen=True)
class PL:
    """A continuous piecewise-linear function on [0, 1], as pieces in order."""

    pieces: tuple[Piece, ...]

    @staticmethod
    def const(c: Fraction) -> "PL":
        return PL((Piece(ZERO, ONE, ZERO, Fraction(c)),))

    @staticmethod
    def identity() -> "PL":
        return PL((Piece(ZERO, ONE, ONE, ZERO),))

    def at(self, x: Fraction) -> Fraction:
        for p in self.pieces:
            if p.low <= x <= p.high:
                return p.at(x)
        raise ValueError(f"{x} is outside [0, 1]")

    def breakpoints(self) -> set[Fraction]:
        return {p.low for p in self.pieces} | {self.pieces[-1].high}

    def affine(self, slope: Fraction, offset: Fraction) -> "PL":
        """``slope * f + offset``."""
        return PL(tuple(Piece(p.low, p.high, slope * p.slope, slope * p.offset + offset) for p in self.pieces))

    def complement(self) -> "PL":
        return self.affine(-ONE, ONE)


def _combine(f: PL, g: PL, pick_max: bool) -> PL:
    cuts = sorted(f.breakpoints() | g.breakpoints())
    pieces: list[Piece] = []
    for low, high in zip(cuts, cuts[1:]):
        a, b = _piece_on(f, low, high), _piece_on(g, low, high)
        points = [low, high]
        if a.slope != b.slope:
            x = (b.offset - a.offset) / (a.slope - b.slope)
            if low < x < high:
                points = [low, x, high]
        for l, h in zip(points, points[1:]):
            mid = (l + h) / 2
            better = a if (a.at(mid) >= b.at(mid)) == pick_max else b
            pieces.append(Piece(l, h, better.slope, better.offset))
    return PL(_merged(pieces))


def _piece_on(f: PL, low: Fraction, high: Fraction) -> Piece:
    mid = (low + high) / 2
    return next(p for p in f.pieces if p.low <= mid <= p.high)


def _merged(pieces: list[Piece]) -> tuple[Piece, ...]:
    out: list[Piece] = []
    for p in pieces:
        if out and (out[-1].slope, out[-1].offset) == (p.slope, p.offset):
            out[-1] = Piece(out[-1].low, p.high, p.slope, p.offset)
        else:
            out.append(p)
    return tuple(out)


def pl_min(*fs: PL) -> PL:
    result = fs[0]
    for f in fs[1:]:
        result = _combine(result, f, False)
    return result


def pl_max(*fs: PL) -> PL:
    result = fs[0]
    for f in fs[1:]:
        result = _combine(result, f, True)
    return result


def pl_product(f: PL, g: PL) -> PL:
    """``f * g`` when one of them is constant (a product of Des values of which one varies)."""
    if len(g.pieces) == 1 and g.pieces[0].slope == 0:
        return f.affine(g.pieces[0].offset, ZERO)
    if len(f.pieces) == 1 and f.pieces[0].slope == 0:
        return g.affine(f.pieces[0].offset, ZERO)
    raise ValueError("a product of two varying values is not piecewise linear")


def crossings(f: PL, g: PL) -> set[Fraction]:
    """Every point of [0, 1] where ``f`` and ``g`` meet or either has a kink."""
    cuts = sorted(f.breakpoints() | g.breakpoints())
    out = set(cuts)
    for low, high in zip(cuts, cuts[1:]):
        a, b = _piece_on(f, low, high), _piece_on(g, low, high)
        if a.slope != b.slope:
            x = (b.offset - a.offset) / (a.slope - b.slope)
            if low <= x <= high:
                out.add(x)
    return out


def pl_sum(fs: list[PL], weights: list[Fraction]) -> PL:
    """``sum_i weights_i * fs_i``."""
    cuts = sorted(set().union(*(f.breakpoints() for f in fs)))
    pieces = []
    for low, high in zip(cuts, cuts[1:]):
        parts = [_piece_on(f, low, high) for f in fs]
        pieces.append(Piece(low, high, sum((w * p.slope for w, p in zip(weights, parts)), ZERO),
                            sum((w * p.offset for w, p in zip(weights, parts)), ZERO)))
    return PL(_merged(pieces))


class PLAlgebra:
    """The operations :class:`~proactive_logic.pipeline.sensitivity.Functions` builds degrees
    with, on functions of the one parameter (``synthesize`` has the same on solver terms)."""

    def const(self, c) -> PL:
        return PL.const(Fraction(c))

    def var(self, key: str) -> PL:
        return PL.identity()

    def min(self, fs) -> PL:
        return pl_min(*fs)

    def max(self, fs) -> PL:
        return pl_max(*fs)

    def complement(self, f: PL) -> PL:
        return f.complement()

    def sum(self, fs, weights) -> PL:
        return pl_sum(list(fs), list(weights))

    def product(self, f: PL, g: PL) -> PL:
        return pl_product(f, g)


PL_ALGEBRA = PLAlgebra()
