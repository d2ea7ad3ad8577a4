"""Graham & Rodriguez (1952) equivalent mechanical model of sloshing in a rectangular tank
(docs/model.md §6), per tank and horizontal direction (surge: the tank's length, sway: its breadth).

For water depth h in a tank of length l (along the direction), modes n = 1..N, k_n = (2n−1)π/l::

    ω_n² = g·k_n·tanh(k_n h)
    m_n  = m_F · 8·tanh(k_n h) / ((2n−1)³ π³ h/l)
    m_0  = m_F − Σ m_n          (moves rigidly with the ship)

spring k_n = m_n ω_n², damper c_n = 2ζ m_n ω_n.  The free-surface elevation at a wall of mode n is
A_n = 4·tanh(k_n h)/((2n−1)π) · ξ_n for a displacement ξ_n of its mass (from the mode's momentum,
potential flow): used to flag sloshing that would reach the tank roof.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

#: below this depth/length ratio the linear shallow-water sloshing model is not valid (warning)
SHALLOW_RATIO = 0.05


@dataclass(frozen=True)
class SloshMode:
    n: int
    mass: float        # kg
    omega: float       # rad/s
    wall_factor: float  # wall elevation per unit displacement of the mass


def sloshing_modes(length: float, depth: float, water_mass: float, modes: int, g: float = 9.81) -> list[SloshMode]:
    """The N oscillating modes of the liquid along a tank dimension ``length`` at water depth ``depth``."""
    out = []
    for n in range(1, modes + 1):
        j = 2 * n - 1
        k = j * math.pi / length
        th = math.tanh(k * depth)
        out.append(SloshMode(n=n, mass=water_mass * 8.0 * th / (j ** 3 * math.pi ** 3 * depth / length),
                             omega=math.sqrt(g * k * th), wall_factor=4.0 * th / (j * math.pi)))
    return out
