"""First horizontal bending mode of a free–free Euler–Bernoulli beam (docs/model.md §5).

βL = 4.730040745, σ = 0.9825022146, φ(x) = cosh βx + cos βx − σ(sinh βx + sin βx) with x from the
aft end; φ(0) = φ(L) = 2 and ∫φ² dx = L, nodes at 0.22415 L and 0.77585 L.  With μ the mass per
length (sway added mass included) the modal mass is m* = μL and ω1 = (βL)²·sqrt(EI/(μL⁴)).
"""
from __future__ import annotations

import math

import numpy as np

from ..kernels.complementary import BEAM_BETA_L as BETA_L, BEAM_SIGMA as SIGMA  # noqa: E402  (one source)


def mode_shape(x, length: float):
    """φ(x) of the first free–free mode, x from the aft end [m] (array or scalar)."""
    b = BETA_L / length
    bx = b * np.asarray(x, dtype=float)
    return np.cosh(bx) + np.cos(bx) - SIGMA * (np.sinh(bx) + np.sin(bx))


def natural_frequency(ei: float, mass_per_length: float, length: float) -> float:
    """ω1 = (βL)²·sqrt(EI/(μ L⁴)) [rad/s]."""
    return BETA_L ** 2 * math.sqrt(ei / (mass_per_length * length ** 4))
