"""Lewis (conformal) sections: the two-parameter map of a unit circle onto a ship-like section.

    z = M·(ζ + a1/ζ + a3/ζ³),  |ζ| = 1  (ζ = i e^{iθ} … the half-section below the waterline)

with half-breadth B/2 = M(1 + a1 + a3), draught T = M(1 − a1 + a3) and sectional area coefficient
σ = A/(BT) = (π/4)(1 − a1² − 3a3²)/((1 + a3)² − a1²).  Given H = B/(2T) and σ, the closed-form
inversion is (e.g. Journée & Massie, *Offshore Hydromechanics*, §6.3)::

    c1 = (3 + 4σ/π) + (1 − 4σ/π)·((H − 1)/(H + 1))²
    a3 = (−c1 + 3 + sqrt(9 − 2c1)) / c1
    a1 = (1 + a3)(H − 1)/(H + 1)

A Lewis form is *conformal* (not re-entrant, no loops) when dz/dζ ≠ 0 outside the unit circle, i.e.
both roots w of w² − a1·w − 3a3 = 0 (w = ζ²) lie inside |w| < 1.  Sections whose (H, σ) give a
non-conformal map are *clamped*: σ is moved to the nearest value for which the map is conformal
(:func:`lewis_section` reports it), the documented choice of collsim.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LewisSection:
    a1: float
    a3: float
    M: float             # scale [m]
    sigma: float         # the area coefficient used (after clamping)
    clamped: bool        # True if the requested σ gave a non-conformal map

    @property
    def half_breadth(self) -> float:
        return self.M * (1 + self.a1 + self.a3)

    @property
    def draught(self) -> float:
        return self.M * (1 - self.a1 + self.a3)

    def contour(self, n: int = 200) -> np.ndarray:
        """Points (y, z) of the wetted half-contour from the keel (θ = 0) to the waterline (θ = π/2),
        y to starboard ≥ 0, z ≤ 0."""
        th = np.linspace(0.0, 0.5 * math.pi, n)
        y = self.M * ((1 + self.a1) * np.sin(th) - self.a3 * np.sin(3 * th))
        z = -self.M * ((1 - self.a1) * np.cos(th) + self.a3 * np.cos(3 * th))
        return np.column_stack([y, z])


def lewis_coefficients(h: float, sigma: float) -> tuple[float, float]:
    """(a1, a3) for H = B/(2T) and the area coefficient σ (closed form; no conformality check)."""
    r = (h - 1.0) / (h + 1.0)
    k = 4.0 * sigma / math.pi
    c1 = (3.0 + k) + (1.0 - k) * r * r
    a3 = (-c1 + 3.0 + math.sqrt(max(9.0 - 2.0 * c1, 0.0))) / c1
    a1 = (1.0 + a3) * r
    return a1, a3


def is_conformal(a1: float, a3: float, margin: float = 1e-9) -> bool:
    """dz/dζ = M(1 − a1/ζ² − 3a3/ζ⁴) has no zero on or outside the unit circle."""
    roots = np.roots([1.0, -a1, -3.0 * a3])
    return bool(np.all(np.abs(roots) < 1.0 - margin))


def lewis_section(breadth: float, draught: float, sigma: float) -> LewisSection:
    """The Lewis section of a given breadth, draught and area coefficient, clamping σ if needed."""
    h = breadth / (2.0 * draught)
    a1, a3 = lewis_coefficients(h, sigma)
    clamped = False
    if not is_conformal(a1, a3) or 9.0 - 2.0 * ((3 + 4 * sigma / math.pi)
                                                + (1 - 4 * sigma / math.pi) * ((h - 1) / (h + 1)) ** 2) < 0:
        clamped = True
        # bisection between σ and a safely conformal value (the ellipse, a3 = 0: σ = π/4)
        lo, hi = math.pi / 4, sigma
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if is_conformal(*lewis_coefficients(h, mid)):
                lo = mid
            else:
                hi = mid
        sigma = lo
        a1, a3 = lewis_coefficients(h, sigma)
    m = 0.5 * breadth / (1.0 + a1 + a3)
    return LewisSection(a1=a1, a3=a3, M=m, sigma=sigma, clamped=clamped)
