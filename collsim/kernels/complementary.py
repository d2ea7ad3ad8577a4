"""Complementary models evaluated in the kernel: sloshing oscillators and hull-girder bending.

Sloshing (PHYSICS.md §6): each oscillating mass m_n moves along its body axis e_d relative to its
tank by ξ; the spring k_n = m_n ω_n² and damper c_n = 2ζ m_n ω_n act between mass and tank, so the
ship feels f = (k_n ξ + c_n ξ̇)·e_d at the tank position, and

    ξ̈ = −a_d − ω_n² ξ − 2ζ ω_n ξ̇,      a_d = e_d·(V̇ + Ω × V + Ω̇ × r + Ω × (Ω × r))

with a_d the acceleration of the tank point.  The ship's own mass matrix excludes the oscillating
masses in their direction (``collsim.pack``).  Energies: the liquid moving rigidly with its tank
(½ m_n v_d², v_d = e_d·(V + Ω × r)) is counted with the ship's kinetic energy; the sloshing energy
is the rest, m_n v_d ξ̇ + ½ m_n ξ̇² + ½ k_n ξ², plus the damper work.

Hull girder (PHYSICS.md §5): m*·p̈ + 2ζω1·m*·ṗ + ω1²·m*·p = φ(x_c)·F_y,B; the deflection φ(x_c)·p
moves B's side at the contact (``contact.py``), and the bending energy is ½m*ṗ² + ½m*ω1²p² plus
the damping work.
"""
from ._jit import jit
from .layout import (BEAM_P, BEAM_PD, OS_DIR, OS_FREEBOARD, OS_GROUP, OS_MASS, OS_OMEGA, OS_WALL, OS_X, OS_Y,
                     OS_Z, OS_ZETA, SH_BEAM_MSTAR, SH_BEAM_OMEGA, SH_BEAM_ON, SH_BEAM_ZETA, SH_OSC_COUNT,
                     SH_OSC_START, W_BEND)


@jit
def slosh_wrench(osc, row, y, o_osc, out):
    """Spring + damper forces of a ship's sloshing masses on the ship, body frame, about its COG."""
    for i in range(6):
        out[i] = 0.0
    start = int(row[SH_OSC_START])
    for j in range(int(row[SH_OSC_COUNT])):
        r = osc[start + j]
        m, w = r[OS_MASS], r[OS_OMEGA]
        f = m * w * w * y[o_osc + 2 * j] + 2.0 * r[OS_ZETA] * m * w * y[o_osc + 2 * j + 1]
        rx, ry, rz = r[OS_X], r[OS_Y], r[OS_Z]
        if r[OS_DIR] < 0.5:
            out[0] += f
            out[4] += rz * f
            out[5] -= ry * f
        else:
            out[1] += f
            out[3] -= rz * f
            out[5] += rx * f


@jit
def _tank_velocity(y, o, rx, ry, rz, is_x):
    u, v = y[o + 6], y[o + 7]
    p, q, r = y[o + 9], y[o + 10], y[o + 11]
    if is_x:
        return u + q * rz - r * ry
    return v + r * rx - p * rz


@jit
def slosh_rhs(osc, row, y, o, o_osc, dydt):
    """ξ̇ and ξ̈ of a ship's oscillators; needs the ship's own accelerations already in ``dydt``.
    Returns the damper power Σ c_n ξ̇² [W]."""
    u, v, w = y[o + 6], y[o + 7], y[o + 8]
    p, q, r = y[o + 9], y[o + 10], y[o + 11]
    ud, vd = dydt[o + 6], dydt[o + 7]
    pd, qd, rd = dydt[o + 9], dydt[o + 10], dydt[o + 11]
    start = int(row[SH_OSC_START])
    power = 0.0
    for j in range(int(row[SH_OSC_COUNT])):
        s = osc[start + j]
        rx, ry, rz = s[OS_X], s[OS_Y], s[OS_Z]
        # Ω × r and Ω × (Ω × r)
        cx = q * rz - r * ry
        cy = r * rx - p * rz
        cz = p * ry - q * rx
        if s[OS_DIR] < 0.5:
            a = ud + (q * w - r * v) + (qd * rz - rd * ry) + (q * cz - r * cy)
        else:
            a = vd + (r * u - p * w) + (rd * rx - pd * rz) + (r * cx - p * cz)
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
        vd = _tank_velocity(y, o, s[OS_X], s[OS_Y], s[OS_Z], s[OS_DIR] < 0.5)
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
