"""Linear hydrostatics of a ship about its even-keel equilibrium (docs/model.md §3).

Inputs are the ship's main dimensions, mass, KG and optional form coefficients; missing values are
estimated by standard formulas (each named below, and exact for a box):

- displaced volume ∇ = m/ρ; block coefficient C_B = ∇/(LBT) unless given;
- waterplane coefficient C_WP = (1 + 2 C_B)/3 (Schneekluth & Bertram 1998) unless given;
- KB = T·(5/6 − C_B/(3 C_WP)) (Normand / Morrish);
- waterplane inertias I_T = C_WP²·L B³/12, I_L = C_WP²·B L³/12 about the centre of flotation,
  exact for rectangular and rhombic waterplanes, ≈5 % high for an elliptic one;
- centre of flotation at midship (x_f = −lcg from the COG);
- wetted surface S = 1.7 L T + ∇/T (Denny–Mumford) unless given;
- GM_T = KB + I_T/∇ − KG and GM_L = KB + I_L/∇ − KG unless given.

Restoring about the COG (z up, θ positive bow down): F_z = −(C33 ζ − C35 θ), K = −C44 φ,
M = −(−C35 ζ + C55 θ) with C33 = ρgA_w, C35 = ρg·A_w·x_f, C44 = ρg∇GM_T and
C55 = ρg∇GM_L + ρg·A_w·x_f² — GM_L belongs to a rotation about the centre of flotation, and the
parallel-axis term moves it to the COG: a pitch about the centre of flotation (ζ = x_f θ) then
gives no heave force and the moment −ρg∇GM_L·θ.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Hydrostatics:
    volume: float              # m3
    block_coefficient: float
    waterplane_coefficient: float
    waterplane_area: float     # m2
    x_flotation: float         # m, centre of flotation forward of the COG
    kb: float                  # m
    gm_t: float                # m
    gm_l: float                # m
    wetted_surface: float      # m2
    c33: float                 # N/m
    c35: float                 # N
    c44: float                 # N m/rad
    c55: float                 # N m/rad

    @property
    def restoring_matrix(self) -> np.ndarray:
        """6×6 matrix C such that the restoring generalised force is −C·(x, y, ζ, φ, θ, ψ)."""
        c = np.zeros((6, 6))
        c[2, 2], c[3, 3], c[4, 4] = self.c33, self.c44, self.c55
        c[2, 4] = c[4, 2] = -self.c35
        return c


def hydrostatics(ship, env) -> Hydrostatics:
    """Hydrostatics of ``ship`` (a :class:`collsim.model.Ship`) in ``env`` (an Environment)."""
    rho, g = env.water_density, env.gravity
    L, B, T = ship.length, ship.breadth, ship.draught
    vol = ship.mass / rho
    cb = ship.block_coefficient if ship.block_coefficient is not None else vol / (L * B * T)
    cwp = ship.waterplane_coefficient if ship.waterplane_coefficient is not None else (1.0 + 2.0 * cb) / 3.0
    aw = cwp * L * B
    kb = T * (5.0 / 6.0 - cb / (3.0 * cwp))
    i_t = cwp ** 2 * L * B ** 3 / 12.0
    i_l = cwp ** 2 * B * L ** 3 / 12.0
    gm_t = ship.gm_t if ship.gm_t is not None else kb + i_t / vol - ship.kg
    gm_l = ship.gm_l if ship.gm_l is not None else kb + i_l / vol - ship.kg
    s = ship.wetted_surface if ship.wetted_surface is not None else 1.7 * L * T + vol / T
    x_f = -ship.lcg
    return Hydrostatics(volume=vol, block_coefficient=cb, waterplane_coefficient=cwp, waterplane_area=aw,
                        x_flotation=x_f, kb=kb, gm_t=gm_t, gm_l=gm_l, wetted_surface=s,
                        c33=rho * g * aw, c35=rho * g * aw * x_f, c44=rho * g * vol * gm_t,
                        c55=rho * g * (vol * gm_l + aw * x_f * x_f))
