"""Hydromechanical forces evaluated in the kernel (docs/model.md §3): restoring, friction, drag.

All return body-frame wrenches (F_x, F_y, F_z, K, M, N) written into a caller-owned array.
"""
import math

import numpy as np

from ._jit import jit
from .layout import (G_X, G_Y, G_Z, G_K, G_M, G_N, S_PHI, S_THETA, S_Z, S_NU, SH_C33, SH_C35, SH_C44, SH_C55, SH_CD, SH_KG, SH_L, SH_T, SH_WETTED, SH_X_AFT,
                     SH_X_FWD)

#: Reynolds-number floor of the ITTC-1957 line: the formula is singular at Re = 100 and meaningless
#: in laminar flow; below 1e5 the coefficient is held at C_F(1e5) = 8.333e-3.  The friction force
#: still vanishes with u², so the floor only matters for the last millimetres per second.
RE_FLOOR = 1.0e5
#: Gauss–Legendre rule on [-1, 1] for the cross-flow integrals along the length (exact for
#: polynomials of degree 15; the integrand (v + x r)|v + x r| is piecewise quadratic)
_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)
GL_X = np.ascontiguousarray(_GL_X)
GL_W = np.ascontiguousarray(_GL_W)


@jit
def ittc_cf(re):
    """C_F = 0.075/(log10 Re − 2)², Re floored at RE_FLOOR."""
    re = max(re, RE_FLOOR)
    d = math.log10(re) - 2.0
    return 0.075 / (d * d)


@jit
def restoring_wrench(row, y, o, R, out):
    """Linear hydrostatic restoring about the even-keel equilibrium.

    Heave ζ is the COG's inertial z minus its equilibrium KG − T; the inertial heave force
    −(C33 ζ − C35 θ) is rotated into the body frame, the roll and pitch moments −C44 φ and
    −(−C35 ζ + C55 θ) are applied about the body axes (linear theory).
    """
    zeta = y[o + S_Z] - (row[SH_KG] - row[SH_T])
    phi, theta = y[o + S_PHI], y[o + S_THETA]
    fz = -(row[SH_C33] * zeta - row[SH_C35] * theta)
    out[G_X] = R[2, 0] * fz
    out[G_Y] = R[2, 1] * fz
    out[G_Z] = R[2, 2] * fz
    out[G_K] = -row[SH_C44] * phi
    out[G_M] = -(-row[SH_C35] * zeta + row[SH_C55] * theta)
    out[G_N] = 0.0


@jit
def drag_wrench(row, y, o, rho, nu, out):
    """ITTC-1957 surge friction and sway/yaw cross-flow drag (strip integral over the length).

    X = −½ρ S C_F(Re) u|u|, Re = |u| L/ν;  Y = −½ρT C_D ∫(v + x r)|v + x r| dx,
    N = −½ρT C_D ∫ x (v + x r)|v + x r| dx, x over the waterline from the COG.
    """
    u, v, r = y[o + S_NU], y[o + S_NU + 1], y[o + S_NU + 5]
    L = row[SH_L]
    re = abs(u) * L / nu
    out[G_X] = -0.5 * rho * row[SH_WETTED] * ittc_cf(re) * u * abs(u)
    xa, xf = row[SH_X_AFT], row[SH_X_FWD]
    half, mid = 0.5 * (xf - xa), 0.5 * (xf + xa)
    yint = 0.0
    nint = 0.0
    for k in range(GL_X.shape[0]):
        x = mid + half * GL_X[k]
        vl = v + x * r
        f = vl * abs(vl) * GL_W[k]
        yint += f
        nint += x * f
    c = -0.5 * rho * row[SH_T] * row[SH_CD] * half
    out[G_Y] = c * yint
    out[G_Z] = 0.0
    out[G_K] = 0.0
    out[G_M] = 0.0
    out[G_N] = c * nint
