"""Complementary models evaluated in the kernel: sloshing oscillators and hull-girder bending.

Sloshing (docs/model.md, *Sloshing*): each oscillating mass m_n moves along its body axis e_d
relative to its tank by ξ; the spring k_n = m_n ω_n² and damper c_n = 2ζ m_n ω_n tie it to the tank.
Ship and masses are one mechanical system.  With J = (e_d, r × e_d) (r the tank point, the moment arm
kept at r: the linear model), the mass moves with velocity Jᵀν + ξ̇ along e_d, and

    mass:  ξ̈ = −(Jᵀν̇ + c_d) − ω_n² ξ − 2ζ ω_n ξ̇,      c_d = e_d·(Ω × V + Ω × (Ω × r))
    ship:  (M − Σ m_n J Jᵀ) ν̇ = F − gyro(M ν) + Σ [J (k_n ξ + c_n ξ̇ + m_n c_d) − m_n ξ̇ J̃(Ω × e_d)]

where M is the generalised mass with the liquid frozen (what the ship's given mass and inertia
describe), gyro(P, H) = (Ω × P, Ω × H + V × P) the Kirchhoff terms, and J̃(f) = (f, r × f) the
wrench of a force f at r.  So a mass leaves the ship's mass matrix with its translational *and*
rotational share (``collsim.pack`` subtracts m_n J Jᵀ), its momentum m_n (Jᵀν) J stays in the
gyroscopic terms (:func:`slosh_wrench` returns it), and the energy

    E = ½ νᵀ (M − Σ m_n J Jᵀ) ν + Σ [½ m_n (Jᵀν + ξ̇)² + ½ k_n ξ²]

changes only by the external power and the damper loss −Σ c_n ξ̇² (the two frame terms cancel:
νᵀ J̃(Ω × e_d) = −c_d).  Stiff springs (ξ, ξ̇ → 0) give back M ν̇ = F − gyro(M ν), the frozen liquid.
Energies: the liquid moving with its tank (½ m_n (Jᵀν)²) is counted with the ship's kinetic energy;
the sloshing energy is the rest, m_n (Jᵀν) ξ̇ + ½ m_n ξ̇² + ½ k_n ξ², plus the damper work.

Not modelled (the linear model's limits, sized in docs/model.md): the gravity component along e_d
under roll or pitch (g·φ, g·θ) and the height of the liquid's force above or below the tank centre.

Hull girder (docs/model.md §5): m*·p̈ + 2ζω1·m*·ṗ + ω1²·m*·p = φ(x_c)·F_y,B; the deflection φ(x_c)·p
moves B's side at the contact (``contact.py``), and the bending energy is ½m*ṗ² + ½m*ω1²p² plus
the damping work.
"""
import math

from ._jit import jit
from .layout import (N_DOF, G_X, G_Y, G_Z, G_K, G_M, G_N, S_P, S_Q, S_R, S_U, S_V, S_W, BEAM_P, BEAM_PD, OS_DIR, OS_FREEBOARD, OS_GROUP, OS_MASS, OS_OMEGA, OS_WALL, OS_X, OS_Y,
                     OS_Z, OS_ZETA, SH_BEAM_MSTAR, SH_BEAM_OMEGA, SH_BEAM_ON, SH_BEAM_ZETA, SH_OSC_COUNT,
                     SH_OSC_START, W_BEND)


@jit
def _osc_jacobian(s):
    """J = (e_d, r × e_d): the mode's direction as a body-frame wrench/velocity map (6 entries as a tuple)."""
    rx, ry, rz = s[OS_X], s[OS_Y], s[OS_Z]
    if s[OS_DIR] < 0.5:
        return 1.0, 0.0, 0.0, 0.0, rz, -ry
    return 0.0, 1.0, 0.0, -rz, 0.0, rx


@jit
def _centripetal(s, y, o):
    """c_d = e_d·(Ω × V + Ω × (Ω × r)): the velocity-dependent part of the tank point's acceleration."""
    u, v, w = y[o + S_U], y[o + S_V], y[o + S_W]
    p, q, r = y[o + S_P], y[o + S_Q], y[o + S_R]
    rx, ry, rz = s[OS_X], s[OS_Y], s[OS_Z]
    cx = q * rz - r * ry
    cy = r * rx - p * rz
    cz = p * ry - q * rx
    if s[OS_DIR] < 0.5:
        return (q * w - r * v) + (q * cz - r * cy)
    return (r * u - p * w) + (r * cx - p * cz)


@jit
def slosh_wrench(osc, row, y, o, o_osc, out, mom):
    """What a ship's sloshing masses add to its equations of motion (body frame, about the COG).

    ``out``: the wrench Σ J·(k ξ + c ξ̇ + m c_d) − m ξ̇ (Ω × e_d) at r (spring, damper, and the mass's
    share of the frame's centripetal and Coriolis terms); ``mom``: the momentum Σ m (Jᵀν) J the masses
    have when they move with their tanks, which the ship's gyroscopic terms must include.
    """
    for i in range(N_DOF):
        out[i] = 0.0
        mom[i] = 0.0
    p, q, r = y[o + S_P], y[o + S_Q], y[o + S_R]
    start = int(row[SH_OSC_START])
    for j in range(int(row[SH_OSC_COUNT])):
        s = osc[start + j]
        m, w = s[OS_MASS], s[OS_OMEGA]
        xi, xid = y[o_osc + 2 * j], y[o_osc + 2 * j + 1]
        j0, j1, j2, j3, j4, j5 = _osc_jacobian(s)
        f = m * w * w * xi + 2.0 * s[OS_ZETA] * m * w * xid + m * _centripetal(s, y, o)
        vd = (j0 * y[o + S_U] + j1 * y[o + S_V] + j3 * p + j4 * q + j5 * r) * m
        out[G_X] += j0 * f
        out[G_Y] += j1 * f
        out[G_K] += j3 * f
        out[G_M] += j4 * f
        out[G_N] += j5 * f
        mom[G_X] += j0 * vd
        mom[G_Y] += j1 * vd
        mom[G_K] += j3 * vd
        mom[G_M] += j4 * vd
        mom[G_N] += j5 * vd
        # − m ξ̇ (Ω × e_d) acting at the tank point r
        if s[OS_DIR] < 0.5:
            gx, gy, gz = 0.0, -m * xid * r, m * xid * q
        else:
            gx, gy, gz = m * xid * r, 0.0, -m * xid * p
        rx, ry, rz = s[OS_X], s[OS_Y], s[OS_Z]
        out[G_X] += gx
        out[G_Y] += gy
        out[G_Z] += gz
        out[G_K] += ry * gz - rz * gy
        out[G_M] += rz * gx - rx * gz
        out[G_N] += rx * gy - ry * gx


@jit
def _tank_velocity(y, o, s):
    """v_d = Jᵀν = e_d·(V + Ω × r): the tank point's velocity along the mode's direction."""
    j0, j1, j2, j3, j4, j5 = _osc_jacobian(s)
    return j0 * y[o + S_U] + j1 * y[o + S_V] + j3 * y[o + S_P] + j4 * y[o + S_Q] + j5 * y[o + S_R]


@jit
def slosh_rhs(osc, row, y, o, o_osc, dydt):
    """ξ̇ and ξ̈ = −(Jᵀν̇ + c_d) − ω² ξ − 2ζω ξ̇ of a ship's oscillators; needs the ship's own
    accelerations already in ``dydt``.  Returns the damper power Σ c_n ξ̇² [W]."""
    start = int(row[SH_OSC_START])
    power = 0.0
    for j in range(int(row[SH_OSC_COUNT])):
        s = osc[start + j]
        a = _tank_velocity(dydt, o, s) + _centripetal(s, y, o)
        om, ze = s[OS_OMEGA], s[OS_ZETA]
        xi = y[o_osc + 2 * j]
        xid = y[o_osc + 2 * j + 1]
        dydt[o_osc + 2 * j] = xid
        dydt[o_osc + 2 * j + 1] = -a - om * om * xi - 2.0 * ze * om * xid
        power += 2.0 * ze * s[OS_MASS] * om * xid * xid
    return power


@jit
def slosh_energies(osc, row, y, o, o_osc):
    """(½ Σ m_n v_d² of the liquid moving with its tanks, sloshing energy without damper work) [J]."""
    start = int(row[SH_OSC_START])
    rigid = 0.0
    slosh = 0.0
    for j in range(int(row[SH_OSC_COUNT])):
        s = osc[start + j]
        m, om = s[OS_MASS], s[OS_OMEGA]
        vd = _tank_velocity(y, o, s)
        xi = y[o_osc + 2 * j]
        xid = y[o_osc + 2 * j + 1]
        rigid += 0.5 * m * vd * vd
        slosh += m * vd * xid + 0.5 * m * xid * xid + 0.5 * m * om * om * xi * xi
    return rigid, slosh


@jit
def max_wave_ratio(osc, row, y, o_osc):
    """Largest wall elevation Σ_n |A_n| of any tank and direction, divided by the tank's freeboard."""
    start = int(row[SH_OSC_START])
    n = int(row[SH_OSC_COUNT])
    best = 0.0
    acc = 0.0
    group = -1.0
    free = 1.0
    for j in range(n):
        s = osc[start + j]
        if s[OS_GROUP] != group:
            if group >= 0.0:
                best = max(best, acc / free)
            group = s[OS_GROUP]
            acc = 0.0
            free = s[OS_FREEBOARD]
        acc += abs(s[OS_WALL] * y[o_osc + 2 * j])
    if n > 0:
        best = max(best, acc / free)
    return best


@jit
def beam_rhs(row, y, q_force, dydt):
    """p̈ of the first bending mode under the generalised force Q; returns the damping power [W]."""
    if row[SH_BEAM_ON] < 0.5:
        dydt[BEAM_P] = 0.0
        dydt[BEAM_PD] = 0.0
        return 0.0
    om, ze, ms = row[SH_BEAM_OMEGA], row[SH_BEAM_ZETA], row[SH_BEAM_MSTAR]
    p, pd = y[BEAM_P], y[BEAM_PD]
    dydt[BEAM_P] = pd
    dydt[BEAM_PD] = q_force / ms - 2.0 * ze * om * pd - om * om * p
    return 2.0 * ze * om * ms * pd * pd


@jit
def beam_energy(row, y):
    """½ m* ṗ² + ½ m* ω1² p² + damping work [J]."""
    if row[SH_BEAM_ON] < 0.5:
        return 0.0
    om, ms = row[SH_BEAM_OMEGA], row[SH_BEAM_MSTAR]
    return 0.5 * ms * (y[BEAM_PD] ** 2 + om * om * y[BEAM_P] ** 2) + y[W_BEND]


#: the first free–free bending mode: βL and σ of φ(x) = cosh βx + cos βx − σ(sinh βx + sin βx)
BEAM_BETA_L = 4.730040745
BEAM_SIGMA = 0.9825022146


@jit
def mode_shape(x, length):
    """First free–free bending mode φ(x), x from the aft end (``collsim.hydro.beam`` uses the same
    constants for arrays)."""
    bx = BEAM_BETA_L / length * x
    return math.cosh(bx) + math.cos(bx) - BEAM_SIGMA * (math.sinh(bx) + math.sin(bx))
