"""The region ``synthesize`` finds, written as a union of boxes when it is one.

A box is split where z3's optimisation finds the region's exact extent along
an axis ends (a rational, and whether the end itself is in), until each box
lies inside the region or outside it; adjacent boxes are joined.  A region
with a slanted boundary (two varied values compared with each other) is no
finite union of boxes: :meth:`Region.boxes` then says so, and the region is
given by its cells, each with its :func:`essential` atoms."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import z3

from ..errors import SolverError, SolverTimeout
from .linear import Atom, real

MAX_BOXES = 256
"""The most boxes the region is written as before it is given as cells."""


@dataclass(frozen=True)
class Bound:
    low: Fraction
    low_included: bool
    high: Fraction
    high_included: bool


@dataclass(frozen=True)
class Box:
    """One box of values: a :class:`Bound` per varied parameter, in the order of ``--vary``."""

    bounds: tuple[Bound, ...]


class Region:
    """The box of the ranges over z3's variables (one per varied parameter, in order)."""

    def __init__(self, variables: list, ranges, timeout: float | None = None) -> None:
        self.variables, self.ranges, self.timeout = list(variables), tuple(ranges), timeout

    def in_ranges(self) -> list:
        out = []
        for v, (lo, hi) in zip(self.variables, self.ranges):
            out += [v >= real(lo), v <= real(hi)]
        return out

    def boxes(self, region) -> tuple[tuple[Box, ...] | None, str]:
        """``region`` (a z3 formula) as boxes, or ``None`` and why not."""
        whole = Box(tuple(Bound(lo, True, hi, True) for lo, hi in self.ranges))
        found: list[Box] = []
        pending = [whole]
        while pending:
            if len(found) + len(pending) > MAX_BOXES:
                return None, (f"the holding region is not a union of at most {MAX_BOXES} boxes (a boundary compares "
                              f"two varied values): it is given as the union of its cells")
            box = pending.pop()
            inside = self._box(box)
            if not self._sat(inside + [region]):
                continue
            if not self._sat(inside + [z3.Not(region)]):
                found.append(box)
                continue
            split = self._split(box, region)
            if split is None:
                return None, ("the holding region has a slanted boundary (it compares two varied values), so no "
                              "finite union of boxes is it: it is given as the union of its cells")
            pending.extend(split)
        return tuple(_merged(found)), ""

    def _box(self, box: Box) -> list:
        out = []
        for v, b in zip(self.variables, box.bounds):
            out.append(v >= real(b.low) if b.low_included else v > real(b.low))
            out.append(v <= real(b.high) if b.high_included else v < real(b.high))
        return out

    def solver(self, constraints: list) -> z3.Solver:
        """A z3 solver of ``constraints``, with the timeout."""
        s = z3.Solver()
        if self.timeout is not None:
            s.set("timeout", max(1, int(self.timeout * 1000)))
        s.add(*constraints)
        return s

    def _sat(self, constraints: list) -> bool:
        s = self.solver(constraints)
        answer = s.check()
        if answer == z3.unknown:
            raise unknown(s.reason_unknown())
        return answer == z3.sat

    def _extent(self, constraints: list, v, maximize: bool) -> tuple[Fraction, bool] | None:
        """The sup (inf) of ``v`` over the constraints and whether it is attained; ``None`` if z3
        cannot optimise them (a product of varied values)."""
        o = z3.Optimize()
        if self.timeout is not None:
            o.set("timeout", max(1, int(self.timeout * 1000)))
        o.add(*constraints)
        h = o.maximize(v) if maximize else o.minimize(v)
        answer = o.check()
        if answer == z3.unknown:
            raise unknown(o.reason_unknown())
        if answer != z3.sat:
            return None
        inf, value, eps = (number(x) for x in (o.upper_values(h) if maximize else o.lower_values(h)))
        if inf != 0 or value is None or eps is None:
            return None
        return value, eps == 0

    def _split(self, box: Box, region) -> list[Box] | None:
        """Two boxes, cut where the region (or what is not the region) ends inside ``box`` along an axis."""
        inside = self._box(box)
        for part in (region, z3.Not(region)):
            for i, v in enumerate(self.variables):
                b = box.bounds[i]
                for maximize in (True, False):
                    extent = self._extent(inside + [part], v, maximize)
                    if extent is None:
                        return None
                    x, attained = extent
                    end, end_in = (b.high, b.high_included) if maximize else (b.low, b.low_included)
                    if x == end and (attained or not end_in):
                        continue
                    # cut at x: the part on x's side keeps x when x is attained
                    if maximize:
                        left = Bound(b.low, b.low_included, x, attained)
                        right = Bound(x, not attained, b.high, b.high_included)
                    else:
                        left = Bound(b.low, b.low_included, x, not attained)
                        right = Bound(x, attained, b.high, b.high_included)
                    if _empty(left) or _empty(right):
                        continue
                    return [_with(box, i, left), _with(box, i, right)]
        return None


def unknown(reason: str) -> SolverError:
    """z3's ``unknown``: a timeout (exit 4) or a failure (exit 3), never an answer."""
    if "timeout" in reason or "canceled" in reason:
        return SolverTimeout("z3", f"synthesize: z3 ran out of time ({reason}; raise --solver-timeout)")
    return SolverError("z3", f"synthesize: z3 answered unknown ({reason})")


def number(v) -> Fraction | None:
    """A z3 numeral as an exact :class:`Fraction` (``None`` for anything else)."""
    if z3.is_int_value(v):
        return Fraction(v.as_long())
    if z3.is_rational_value(v):
        return Fraction(v.numerator_as_long(), v.denominator_as_long())
    return None


def _empty(b: Bound) -> bool:
    return b.low > b.high or (b.low == b.high and not (b.low_included and b.high_included))


def _with(box: Box, i: int, bound: Bound) -> Box:
    return Box(box.bounds[:i] + (bound,) + box.bounds[i + 1:])


def _merged(boxes: list[Box]) -> list[Box]:
    """Boxes that meet along one axis and agree on the others, joined; in order."""
    boxes = list(boxes)
    joined = True
    while joined:
        joined = False
        for i, a in enumerate(boxes):
            for j in range(i + 1, len(boxes)):
                c = _join(a, boxes[j])
                if c is not None:
                    boxes[i] = c
                    del boxes[j]
                    joined = True
                    break
            if joined:
                break
    return sorted(boxes, key=lambda b: [(x.low, not x.low_included) for x in b.bounds])


def _join(a: Box, b: Box) -> Box | None:
    differ = [i for i, (x, y) in enumerate(zip(a.bounds, b.bounds)) if x != y]
    if len(differ) != 1:
        return None
    i = differ[0]
    x, y = sorted((a.bounds[i], b.bounds[i]), key=lambda t: (t.low, not t.low_included))
    if x.high > y.low or (x.high == y.low and (x.high_included or y.low_included)):
        high = max((x.high, x.high_included), (y.high, y.high_included))
        return _with(a, i, Bound(x.low, x.low_included, high[0], high[1]))
    return None


def essential(region: Region, variables: dict, atoms) -> tuple[Atom, ...]:
    """The cell's atoms without those the others (and the ranges) imply: its faces."""
    kept = list(atoms)
    ranges = region.in_ranges()
    i = 0
    while i < len(kept):
        others = [a.z3(variables) for j, a in enumerate(kept) if j != i]
        if not region._sat(ranges + others + [z3.Not(kept[i].z3(variables))]):
            del kept[i]
        else:
            i += 1
    return tuple(kept)
