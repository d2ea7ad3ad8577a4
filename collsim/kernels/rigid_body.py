"""Rigid-body kinematics and Kirchhoff equations of one ship (docs/model.md §1, §2).

Body frame at the COG, x forward, y to port, z up; Euler angles φ, θ, ψ in z-y-x order,
R = Rz(ψ)·Ry(θ)·Rx(φ) maps body to inertial coordinates.  With the constant generalised mass
M = M_RB + A (6×6) and (P, H) = M·ν:

    dP/dt + Ω × P = F,        dH/dt + Ω × H + V × P = G

which conserves ½νᵀMν exactly in the absence of external forces.
"""
import math

from ._jit import jit
from .layout import N_DOF, G_X, G_Y, G_Z, G_K, G_M, G_N, S_NU, S_P, S_PHI, S_PSI, S_Q, S_R, S_THETA, S_U, S_V, S_W, SH_M, SH_MINV


@jit
def rotation(phi, theta, psi, R):
    """R = Rz(ψ)·Ry(θ)·Rx(φ) written into the 3×3 array R."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    R[0, 0] = cp * ct
    R[0, 1] = -sp * cf + cp * st * sf
    R[0, 2] = sp * sf + cp * cf * st
    R[1, 0] = sp * ct
    R[1, 1] = cp * cf + sf * st * sp
    R[1, 2] = -cp * sf + st * sp * cf
    R[2, 0] = -st
    R[2, 1] = ct * sf
    R[2, 2] = ct * cf


@jit
def ship_rotation(y, o, R):
    """Rotation matrix of the ship whose states start at offset ``o`` of ``y``."""
    rotation(y[o + S_PHI], y[o + S_PHI + 1], y[o + S_PHI + 2], R)


@jit
def kinetic_energy(row, y, o):
    """½ νᵀ M ν with the generalised mass (added mass included) [J]."""
    e = 0.0
    for i in range(6):
        acc = 0.0
        for j in range(6):
            acc += row[SH_M + 6 * i + j] * y[o + S_NU + j]
        e += y[o + S_NU + i] * acc
    return 0.5 * e


@jit
def wrench_power(w, y, o):
    """Power F·V + G·Ω of a body-frame wrench w (6) on the ship at offset o [W]."""
    acc = 0.0
    for i in range(6):
        acc += w[i] * y[o + S_NU + i]
    return acc


@jit
def ship_rhs(row, y, o, wrench, mom_extra, R, dydt):
    """Time derivatives of one ship's 12 states under the external body-frame wrench (6).

    ``mom_extra`` (6) is momentum that the gyroscopic terms must include beyond M·ν (the sloshing
    masses moving with their tanks, :func:`collsim.kernels.complementary.slosh_wrench`; zeros
    otherwise).  ``R`` must hold the ship's current rotation matrix (see :func:`ship_rotation`).
    """
    u, v, w = y[o + S_U], y[o + S_V], y[o + S_W]
    p, q, r = y[o + S_P], y[o + S_Q], y[o + S_R]
    phi, theta = y[o + S_PHI], y[o + S_THETA]
    # kinematics: position rates in the inertial frame, Euler-angle rates
    for i in range(3):
        dydt[o + i] = R[i, 0] * u + R[i, 1] * v + R[i, 2] * w
    cf, sf = math.cos(phi), math.sin(phi)
    ct, tt = math.cos(theta), math.tan(theta)
    dydt[o + S_PHI] = p + (q * sf + r * cf) * tt
    dydt[o + S_THETA] = q * cf - r * sf
    dydt[o + S_PSI] = (q * sf + r * cf) / ct
    # generalised momentum (P, H) = M ν
    mom0 = mom_extra[G_X]
    mom1 = mom_extra[G_Y]
    mom2 = mom_extra[G_Z]
    mom3 = mom_extra[G_K]
    mom4 = mom_extra[G_M]
    mom5 = mom_extra[G_N]
    for j in range(6):
        nj = y[o + S_NU + j]
        mom0 += row[SH_M + j] * nj
        mom1 += row[SH_M + 6 + j] * nj
        mom2 += row[SH_M + 12 + j] * nj
        mom3 += row[SH_M + 18 + j] * nj
        mom4 += row[SH_M + 24 + j] * nj
        mom5 += row[SH_M + 30 + j] * nj
    # right-hand side: external wrench minus the Kirchhoff terms Ω×P and Ω×H + V×P
    b0 = wrench[G_X] - (q * mom2 - r * mom1)
    b1 = wrench[G_Y] - (r * mom0 - p * mom2)
    b2 = wrench[G_Z] - (p * mom1 - q * mom0)
    b3 = wrench[G_K] - (q * mom5 - r * mom4) - (v * mom2 - w * mom1)
    b4 = wrench[G_M] - (r * mom3 - p * mom5) - (w * mom0 - u * mom2)
    b5 = wrench[G_N] - (p * mom4 - q * mom3) - (u * mom1 - v * mom0)
    for i in range(6):
        k = SH_MINV + N_DOF * i
        dydt[o + S_NU + i] = (row[k] * b0 + row[k + 1] * b1 + row[k + 2] * b2 + row[k + 3] * b3
                           + row[k + 4] * b4 + row[k + 5] * b5)
