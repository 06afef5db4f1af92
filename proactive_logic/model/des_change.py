"""How HIRR temporarily changes Des (Algorithm 3 of the paper), as data."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from ..errors import ModelError
from ..exact import ONE, ZERO

DES_CHANGE_MODES = ("clamp", "set", "additive", "multiplicative")


@dataclass(frozen=True)
class DesChange:
    """The decrease/increase of Algorithm 3, with effect size ``effect`` in [0, 1].

    ``clamp`` (default): decrease(d) = min(d, 1 - e), increase(d) = max(d, e).
    ``set``: decrease(d) = 1 - e, increase(d) = e (the paper's code sets a fixed value).
    ``additive``: decrease(d) = max(0, d - e), increase(d) = min(1, d + e).
    ``multiplicative``: decrease(d) = d (1 - e), increase(d) = 1 - (1 - d)(1 - e).
    """

    mode: str = "clamp"
    effect: Fraction = Fraction(1, 2)

    def __post_init__(self) -> None:
        if self.mode not in DES_CHANGE_MODES:
            raise ModelError("hirr.des_change", f"expected one of {', '.join(DES_CHANGE_MODES)}, got {self.mode!r}")
        if not ZERO <= self.effect <= ONE:
            raise ModelError("hirr.effect", "must lie in [0, 1]")

    def decrease(self, d: Fraction) -> Fraction:
        e = self.effect
        if self.mode == "clamp":
            return min(d, ONE - e)
        if self.mode == "set":
            return ONE - e
        if self.mode == "additive":
            return max(ZERO, d - e)
        return d * (ONE - e)

    def increase(self, d: Fraction) -> Fraction:
        e = self.effect
        if self.mode == "clamp":
            return max(d, e)
        if self.mode == "set":
            return e
        if self.mode == "additive":
            return min(ONE, d + e)
        return ONE - (ONE - d) * (ONE - e)
