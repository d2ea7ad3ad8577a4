"""One collision case, end to end, from packed rows (the scalar kernel of the batch).

``simulate_case(sa, sb, cp, out, path, ts)`` sets up the initial state (PHYSICS.md §1), builds the
crush-history grid, and integrates both ships with DP5 at a fixed step (§7):

- at the start of each step: contact (with crush-history update), drag and surge friction are
  evaluated once and *held* over the step (the thesis's choice); with ``contact_update = "stage"``
  the contact is re-evaluated at every stage against the history of the step's start;
- inertia (Kirchhoff terms) and hydrostatic restoring are evaluated at every stage;
- the work of every force group is integrated as extra states (power = wrench·ν), so the energy
  balance of §8 holds to the integrator's accuracy and the residual is a real diagnostic;
- the run ends when the contact has ended and the ships separate (status ``ok``), or with a status
  code: ``bow_overrun``, ``contact_grid_exceeded``, ``roll_limit``, ``non_finite``,
  ``max_duration``, ``no_contact``.  Nothing raises.

All scratch is allocated once per case, before the step loop.
"""
import math

import numpy as np

from ._jit import jit
from .complementary import (mode_shape, beam_energy, beam_rhs, max_wave_ratio, slosh_energies, slosh_rhs,
                            slosh_wrench)
from .contact import VIRGIN, contact_eval, crushed_volume
from .radiation import memory_force, ss_memory_force, ss_memory_rhs
from .hydro import drag_wrench, restoring_wrench
from .integrator import N_STAGES, dp5_error_norm, dp5_solution, dp5_stage_state
from .layout import (SH_SS_COUNT, SH_SS_STATES, HF_RAD_A, HF_RAD_B, CD_ACTIVE, CD_VISITED, OUT_ACTIVE, OUT_COLUMNS, BEAM_P, BEAM_PD, GG_PHI_C, OUT_MAX_BEND, OUT_MAX_WAVE, SH_BEAM_L, SH_BEAM_ON,
                     SH_BEAM_X0, SH_LCG, SH_OSC_COUNT, STATUS_SLOSH_ROOF, STATUS_BALANCE, STATUS_GLANCING, BALANCE_LIMIT, TS_BEAM_P, TS_BEAM_PD, TS_BEND_DEFL,
                     TS_V_MID, TS_WAVE, CD_DX_MAX, CD_DX_MIN, CD_DZ_MAX, CD_DZ_MIN, CD_FN, CD_FT, CD_FX, CD_MX, CD_NSUM,
                     CD_GRID_OUT, CD_OVERRUN, CD_PEN, CD_QX, CD_TIP_X, CD_TIP_Y, CD_TIP_Z, CD_VN, CP_ANGLE, CP_DRAG,
                     CP_DT, CP_MU, CP_N_ELEMENTS, CP_N_STEPS, CP_NU, CP_OUTPUT_INTERVAL, CP_RESTORING, CP_RHO,
                     CP_ROLL_LIMIT, CP_SLIDE, CP_SPEED, CP_STAGE_CONTACT, CP_MIDPOINT_CONTACT, CP_STRUCK_SPEED, CP_X_CONTACT,
                     GG_D0, GG_DU, GG_DW, GG_E1, GG_E2, GG_N, GG_NU, GG_NW, GG_O, GG_PLANE, GG_U0, GG_W0,
                     GG_Z_DECK, GG_Z_KEEL, HF_CONTACT_A, HF_CONTACT_B, HF_DRAG_A, HF_DRAG_B, HF_FRICTION_A,
                     HF_FRICTION_B, HF_VREG, N_DIAG, N_ERR_STATE, N_GRID, N_HELD, N_STATE, OUT_AVAILABLE,
                     OUT_BALANCE, OUT_BENDING, OUT_CONTACT_DUR, OUT_DEFORMATION, OUT_DLEN, OUT_DRAG_A,
                     OUT_DRAG_B, OUT_DX_MAX, OUT_DX_MIN, OUT_DZ_MAX, OUT_DZ_MIN, OUT_ELASTIC, OUT_END_TIME,
                     OUT_FRICTION, OUT_KE_A, OUT_KE_B, OUT_MAX_BALANCE, OUT_MAX_ERR, OUT_MAX_FN, OUT_MAX_FT,
                     OUT_MAX_PEN, OUT_N_STEPS, OUT_PLASTIC, OUT_RAD_A, OUT_RAD_B, OUT_RESTORING, OUT_SLIDE,
                     OUT_SLOSHING, OUT_TIP_X_END, OUT_TIP_Y_END, OUT_TS_ROWS, PATH_N, S_NU, SH_B, SH_BOW_A,
                     SH_BOW_B, SH_BOW_C, SH_BOW_LEN, SH_D, SH_KG, SH_MINV, SH_T, SH_TIP_X, SH_TIP_Z, ST_A,
                     ST_B, STATUS_BOW_OVERRUN, STATUS_GRID_EXCEEDED, STATUS_MAX_DURATION, STATUS_NO_CONTACT,
                     STATUS_NON_FINITE, STATUS_OK, STATUS_ROLL_LIMIT, TS_A, TS_B, TS_BALANCE, TS_E_BEND,
                     TS_E_DEF, TS_E_DRAG_A, TS_E_DRAG_B, TS_E_FRIC, TS_E_KIN_A, TS_E_KIN_B, TS_E_RAD_A,
                     TS_E_RAD_B, TS_E_REST, TS_E_SLOSH, TS_FN, TS_FT, TS_FX, TS_MX, TS_PEN, TS_T, TS_TIP_X,
                     TS_TIP_Y, W_BEND, W_CONTACT, W_DRAG_A, W_DRAG_B, W_FRICTION, W_RAD_A, W_RAD_B, W_REST_A,
                     W_REST_B, W_SLOSH, W_CRUSH, HF_CRUSH_A, HF_CRUSH_B, OUT_CRUSH_WORK, OUT_CRUSHED_VOLUME)
from .rigid_body import kinetic_energy, ship_rhs, ship_rotation, wrench_power


@jit
def first_contact_point(sa, beta):
    """Point of the bulb (A frame x, y at the tip's height) that touches a side plane at angle β first.

    At β = 90° it is the tip.  At other angles the paraboloid's flank reaches the plane before the tip
    does: the deepest point along the side's inward normal n = (sin β, −cos β, 0) (A frame) lies at
    the normalised radius r_m = a|cos β|/(2c sin β) (clamped to the usable rim).
    """
    a, c = sa[SH_BOW_A], sa[SH_BOW_C]
    rrim = math.sqrt(sa[SH_BOW_LEN] / c)
    cb, sbt = math.cos(beta), math.sin(beta)
    rm = min(a * abs(cb) / (2.0 * c * sbt), rrim)
    qx = sa[SH_TIP_X] - c * rm * rm
    qy = -a * rm if cb > 0.0 else a * rm
    return qx, qy


@jit
def glancing(sa, beta):
    """True when the first contact at angle β would lie on the rim of the usable bulb: the flank point
    touching first, at r_m = a|cos β|/(2c sin β), is beyond sqrt(length/c) — the bow above or behind
    the bulb would strike, which the paraboloid does not describe (|cot β| >= 2·sqrt(length·c)/a)."""
    a, c = sa[SH_BOW_A], sa[SH_BOW_C]
    return a * abs(math.cos(beta)) >= 2.0 * c * math.sin(beta) * math.sqrt(sa[SH_BOW_LEN] / c)


@jit
def initial_state(sa, sb, cp, y):
    """B at the origin heading along x0; A heading ψ_A = −β, placed so that its bulb touches B's port
    side (zero overlap) at x_B = x_contact and at the tip's height; both at even keel in their
    equilibrium (PHYSICS.md §1).  At β = 90° the touching point is the bulb tip; at oblique angles it
    is the flank point that reaches the side first (:func:`first_contact_point`), so that the contact
    starts from zero force at every angle."""
    for i in range(y.shape[0]):
        y[i] = 0.0
    beta = cp[CP_ANGLE]
    z_eq_b = sb[SH_KG] - sb[SH_T]
    # contact point in B's body frame
    xc = cp[CP_X_CONTACT]
    yc = 0.5 * sb[SH_B]
    tip_z_inertial = sa[SH_TIP_Z] + sa[SH_KG] - sa[SH_T]
    zc = tip_z_inertial - z_eq_b
    psi = -beta
    cps, sps = math.cos(psi), math.sin(psi)
    qx, qy = first_contact_point(sa, beta)
    y[ST_B + 2] = z_eq_b
    y[ST_B + S_NU] = cp[CP_STRUCK_SPEED]
    y[ST_A] = xc - (cps * qx - sps * qy)
    y[ST_A + 1] = yc - (sps * qx + cps * qy)
    y[ST_A + 2] = zc + z_eq_b - sa[SH_TIP_Z]
    y[ST_A + 5] = psi
    y[ST_A + S_NU] = cp[CP_SPEED]


@jit
def grid_geometry(sa, sb, cp, gg):
    """Crush-history grid: columns along A's bulb axis at t = 0, in B's frame; returns (nu, nw).

    Cell sizes: the bulb's width 2a·sqrt(L/c) and height 2b·sqrt(L/c) divided by
    ``contact_elements``; extent: the bulb's section with a 20 % margin plus the sliding allowance
    along e1 (the side's x direction projected on the grid plane) on both sides.
    """
    beta = cp[CP_ANGLE]
    a, b, c, blen = sa[SH_BOW_A], sa[SH_BOW_B], sa[SH_BOW_C], sa[SH_BOW_LEN]
    rr = math.sqrt(blen / c)
    n_el = cp[CP_N_ELEMENTS]
    du = 2.0 * a * rr / n_el
    dw = 2.0 * b * rr / n_el
    z_eq_b = sb[SH_KG] - sb[SH_T]
    gg[GG_O] = cp[CP_X_CONTACT]
    gg[GG_O + 1] = 0.5 * sb[SH_B]
    gg[GG_O + 2] = sa[SH_TIP_Z] + sa[SH_KG] - sa[SH_T] - z_eq_b
    cb, sbt = math.cos(beta), math.sin(beta)
    gg[GG_D0] = cb
    gg[GG_D0 + 1] = -sbt
    gg[GG_D0 + 2] = 0.0
    gg[GG_E1] = sbt
    gg[GG_E1 + 1] = cb
    gg[GG_E1 + 2] = 0.0
    gg[GG_E2] = 0.0
    gg[GG_E2 + 1] = 0.0
    gg[GG_E2 + 2] = 1.0
    gg[GG_N] = 0.0
    gg[GG_N + 1] = -1.0
    gg[GG_N + 2] = 0.0
    gg[GG_PLANE] = 0.5 * sb[SH_B]
    half_u = 1.2 * a * rr + cp[CP_SLIDE] * max(abs(sbt), 0.3) + 0.2 * blen * abs(cb)
    half_w = 1.3 * b * rr
    nu = int(math.ceil(2.0 * half_u / du)) + 4
    nw = int(math.ceil(2.0 * half_w / dw)) + 4
    gg[GG_U0] = -0.5 * nu * du
    gg[GG_W0] = -0.5 * nw * dw
    gg[GG_DU] = du
    gg[GG_DW] = dw
    gg[GG_NU] = nu
    gg[GG_NW] = nw
    gg[GG_Z_KEEL] = -sb[SH_KG]
    gg[GG_Z_DECK] = sb[SH_D] - sb[SH_KG]
    if sb[SH_BEAM_ON] > 0.5:
        gg[GG_PHI_C] = mode_shape(cp[CP_X_CONTACT] + sb[SH_BEAM_X0], sb[SH_BEAM_L])
    else:
        gg[GG_PHI_C] = 0.0
    return nu, nw


@jit
def collision_rhs(y, dydt, sa, sb, cp, osc, ss, gg, grid, held, diag, Rs, vec, wk):
    """dy/dt of the coupled system (both ships, bending mode, sloshing masses, work accumulators).
    The contact (in "step" mode) and drag forces are the held ones; the radiation memory force is
    the held convolution, or with state-space blocks the blocks' output at this stage (its states
    are integrated with the ships, so it needs no holding)."""
    if cp[CP_STAGE_CONTACT] > 0.5:
        contact_eval(y, sa, sb, cp, gg, grid, False, held[HF_VREG], Rs, vec, held, diag)
    RA = Rs[0]
    RB = Rs[1]
    ship_rotation(y, ST_A, RA)
    ship_rotation(y, ST_B, RB)
    restA = wk[0:6]
    restB = wk[6:12]
    totA = wk[12:18]
    totB = wk[18:24]
    sloA = wk[24:30]
    sloB = wk[30:36]
    if cp[CP_RESTORING] > 0.5:
        restoring_wrench(sa, y, ST_A, RA, restA)
        restoring_wrench(sb, y, ST_B, RB, restB)
    else:
        for i in range(6):
            restA[i] = 0.0
            restB[i] = 0.0
    radA = wk[36:42]
    radB = wk[42:48]
    o_osc_a = N_STATE
    o_osc_b = N_STATE + 2 * int(sa[SH_OSC_COUNT])
    o_ss_a = o_osc_b + 2 * int(sb[SH_OSC_COUNT])
    o_ss_b = o_ss_a + int(sa[SH_SS_STATES])
    momA = wk[48:54]
    momB = wk[54:60]
    slosh_wrench(osc, sa, y, ST_A, o_osc_a, sloA, momA)
    slosh_wrench(osc, sb, y, ST_B, o_osc_b, sloB, momB)
    stage_memory(ss, sa, y, o_ss_a, held[HF_RAD_A:HF_RAD_A + 6], radA)
    stage_memory(ss, sb, y, o_ss_b, held[HF_RAD_B:HF_RAD_B + 6], radB)
    for i in range(6):
        totA[i] = held[HF_CONTACT_A + i] + held[HF_DRAG_A + i] + restA[i] + sloA[i] + radA[i]
        totB[i] = held[HF_CONTACT_B + i] + held[HF_DRAG_B + i] + restB[i] + sloB[i] + radB[i]
    ship_rhs(sa, y, ST_A, totA, momA, RA, dydt)
    ship_rhs(sb, y, ST_B, totB, momB, RB, dydt)
    damp = slosh_rhs(osc, sa, y, ST_A, o_osc_a, dydt) + slosh_rhs(osc, sb, y, ST_B, o_osc_b, dydt)
    ss_memory_rhs(ss, sa, y, ST_A, o_ss_a, dydt)
    ss_memory_rhs(ss, sb, y, ST_B, o_ss_b, dydt)
    q_force = gg[GG_PHI_C] * held[HF_CONTACT_B + 1]         # generalised force on the bending mode
    beam_damp = beam_rhs(sb, y, q_force, dydt)
    dydt[W_CONTACT] = -(wrench_power(held[HF_CONTACT_A:HF_CONTACT_A + 6], y, ST_A)
                        + wrench_power(held[HF_CONTACT_B:HF_CONTACT_B + 6], y, ST_B) + q_force * y[BEAM_PD])
    dydt[W_FRICTION] = -(wrench_power(held[HF_FRICTION_A:HF_FRICTION_A + 6], y, ST_A)
                         + wrench_power(held[HF_FRICTION_B:HF_FRICTION_B + 6], y, ST_B)
                         + gg[GG_PHI_C] * held[HF_FRICTION_B + 1] * y[BEAM_PD])
    dydt[W_CRUSH] = -(wrench_power(held[HF_CRUSH_A:HF_CRUSH_A + 6], y, ST_A)
                      + wrench_power(held[HF_CRUSH_B:HF_CRUSH_B + 6], y, ST_B)
                      + gg[GG_PHI_C] * held[HF_CRUSH_B + 1] * y[BEAM_PD])
    dydt[W_DRAG_A] = -wrench_power(held[HF_DRAG_A:HF_DRAG_A + 6], y, ST_A)
    dydt[W_DRAG_B] = -wrench_power(held[HF_DRAG_B:HF_DRAG_B + 6], y, ST_B)
    dydt[W_REST_A] = -wrench_power(restA, y, ST_A)
    dydt[W_REST_B] = -wrench_power(restB, y, ST_B)
    dydt[W_RAD_A] = -wrench_power(radA, y, ST_A)
    dydt[W_RAD_B] = -wrench_power(radB, y, ST_B)
    dydt[W_SLOSH] = damp
    dydt[W_BEND] = beam_damp


@jit
def stage_memory(ss, row, y, o_x, held, out):
    """The memory force acting at this stage: the state-space output from the stage's states, or
    (direct convolution, no blocks) the force held over the step."""
    if row[SH_SS_COUNT] > 0.5:
        ss_memory_force(ss, row, y, o_x, out)
    else:
        for i in range(6):
            out[i] = held[i]


@jit
def collision_step(y, h, K, ytmp, ynew, sa, sb, cp, osc, ss, gg, grid, held, diag, Rs, vec, wk):
    """One DP5 step of size h from y into ynew; returns the scaled embedded error norm."""
    collision_rhs(y, K[0], sa, sb, cp, osc, ss, gg, grid, held, diag, Rs, vec, wk)
    for s in range(1, 6):
        dp5_stage_state(y, K, s, h, ytmp)
        collision_rhs(ytmp, K[s], sa, sb, cp, osc, ss, gg, grid, held, diag, Rs, vec, wk)
    dp5_solution(y, K, h, ynew)
    collision_rhs(ynew, K[N_STAGES - 1], sa, sb, cp, osc, ss, gg, grid, held, diag, Rs, vec, wk)
    return dp5_error_norm(K, h, y, ynew, N_ERR_STATE)


@jit
def _point_mobility(row, rx, ry, rz, dx, dy, dz, dn):
    """dᵀ W d: velocity change along d at point r per unit impulse along d at r (body frame);
    ``dn`` is a 6-float scratch."""
    w0, w1, w2 = dx, dy, dz
    w3 = ry * dz - rz * dy
    w4 = rz * dx - rx * dz
    w5 = rx * dy - ry * dx
    for i in range(6):
        k = SH_MINV + 6 * i
        dn[i] = row[k] * w0 + row[k + 1] * w1 + row[k + 2] * w2 + row[k + 3] * w3 + row[k + 4] * w4 + row[k + 5] * w5
    vx = dn[0] + dn[4] * rz - dn[5] * ry
    vy = dn[1] + dn[5] * rx - dn[3] * rz
    vz = dn[2] + dn[3] * ry - dn[4] * rx
    return dx * vx + dy * vy + dz * vz


@jit
def friction_vreg(y, sa, sb, cp, diag, Rs, vec, dn):
    """v_reg = μ·N·Δt·w_t: the sliding speed that the friction of the last evaluation's normal-force
    sum N would remove in one step, w_t the tangential mobility of the relative motion at the deepest
    bulb point (both ships, added mass included); floored at 1e-9 × the initial speed."""
    floor = 1e-9 * max(abs(cp[CP_SPEED]), 1e-3)
    nsum = diag[CD_NSUM]
    mu = cp[CP_MU]
    if nsum <= 0.0 or mu <= 0.0:
        return floor
    RBA = Rs[2]
    t = vec[0:3]
    nA = vec[15:18]
    qx, qy, qz = diag[CD_QX], diag[CD_QX + 1], diag[CD_QX + 2]
    # two tangent directions of the side plane, A frame
    nx, ny, nz = nA[0], nA[1], nA[2]
    if abs(nz) < 0.9:
        t1x, t1y, t1z = -ny, nx, 0.0
    else:
        t1x, t1y, t1z = 0.0, -nz, ny
    tn = math.sqrt(t1x * t1x + t1y * t1y + t1z * t1z)
    t1x, t1y, t1z = t1x / tn, t1y / tn, t1z / tn
    t2x = ny * t1z - nz * t1y
    t2y = nz * t1x - nx * t1z
    t2z = nx * t1y - ny * t1x
    # the contact point in B's frame
    rbx = RBA[0, 0] * qx + RBA[0, 1] * qy + RBA[0, 2] * qz + t[0]
    rby = RBA[1, 0] * qx + RBA[1, 1] * qy + RBA[1, 2] * qz + t[1]
    rbz = RBA[2, 0] * qx + RBA[2, 1] * qy + RBA[2, 2] * qz + t[2]
    wt = 0.0
    for k in range(2):
        if k == 0:
            dx, dy, dz = t1x, t1y, t1z
        else:
            dx, dy, dz = t2x, t2y, t2z
        bx = RBA[0, 0] * dx + RBA[0, 1] * dy + RBA[0, 2] * dz
        by = RBA[1, 0] * dx + RBA[1, 1] * dy + RBA[1, 2] * dz
        bz = RBA[2, 0] * dx + RBA[2, 1] * dy + RBA[2, 2] * dz
        wt += _point_mobility(sa, qx, qy, qz, dx, dy, dz, dn) + _point_mobility(sb, rbx, rby, rbz, bx, by, bz, dn)
    wt *= 0.5
    return max(mu * nsum * cp[CP_DT] * wt, floor)


@jit
def energies(y, sa, sb, osc):
    """(KE of A, KE of B — liquid moving with the tanks included —, sloshing energy, bending energy)."""
    o_osc_b = N_STATE + 2 * int(sa[SH_OSC_COUNT])
    rig_a, slo_a = slosh_energies(osc, sa, y, ST_A, N_STATE)
    rig_b, slo_b = slosh_energies(osc, sb, y, ST_B, o_osc_b)
    ke_a = kinetic_energy(sa, y, ST_A) + rig_a
    ke_b = kinetic_energy(sb, y, ST_B) + rig_b
    return ke_a, ke_b, slo_a + slo_b + y[W_SLOSH], beam_energy(sb, y)


@jit
def _energy_balance(y, sa, sb, osc, e0):
    ke_a, ke_b, slosh, bend = energies(y, sa, sb, osc)
    absorbed = (y[W_CONTACT] + y[W_DRAG_A] + y[W_DRAG_B] + y[W_REST_A] + y[W_REST_B] + y[W_RAD_A] + y[W_RAD_B]
                + slosh + bend)
    return (e0 - ke_a - ke_b - absorbed) / e0


@jit
def _record_ts(ts, row, t, y, sa, sb, osc, gg, diag, bal, wave):
    ts[row, TS_T] = t
    for i in range(12):
        ts[row, TS_A + i] = y[ST_A + i]
        ts[row, TS_B + i] = y[ST_B + i]
    ts[row, TS_FN] = diag[CD_FN]
    ts[row, TS_FT] = diag[CD_FT]
    for k in range(3):
        ts[row, TS_FX + k] = diag[CD_FX + k]
        ts[row, TS_MX + k] = diag[CD_MX + k]
    ts[row, TS_PEN] = diag[CD_PEN]
    ts[row, TS_TIP_X] = diag[CD_TIP_X]
    ts[row, TS_TIP_Y] = diag[CD_TIP_Y]
    ts[row, TS_E_DEF] = y[W_CONTACT]
    ts[row, TS_E_FRIC] = y[W_FRICTION]
    ke_a, ke_b, slosh, bend = energies(y, sa, sb, osc)
    ts[row, TS_E_KIN_A] = ke_a
    ts[row, TS_E_KIN_B] = ke_b
    ts[row, TS_E_RAD_A] = y[W_RAD_A]
    ts[row, TS_E_RAD_B] = y[W_RAD_B]
    ts[row, TS_E_DRAG_A] = y[W_DRAG_A]
    ts[row, TS_E_DRAG_B] = y[W_DRAG_B]
    ts[row, TS_E_REST] = y[W_REST_A] + y[W_REST_B]
    ts[row, TS_E_SLOSH] = slosh
    ts[row, TS_E_BEND] = bend
    ts[row, TS_BALANCE] = bal
    ts[row, TS_BEAM_P] = y[BEAM_P]
    ts[row, TS_BEAM_PD] = y[BEAM_PD]
    ts[row, TS_BEND_DEFL] = gg[GG_PHI_C] * y[BEAM_P]
    # sway velocity at midship (body x = −lcg), with the bending mode's velocity there
    v_mid = y[ST_B + 7] - sb[SH_LCG] * y[ST_B + 11]
    if sb[SH_BEAM_ON] > 0.5:
        v_mid += mode_shape(0.5 * sb[SH_BEAM_L], sb[SH_BEAM_L]) * y[BEAM_PD]
    ts[row, TS_V_MID] = v_mid
    ts[row, TS_WAVE] = wave


@jit
def simulate_case(sa, sb, cp, osc, mem, ss, out, path, ts):
    """Simulate one case; fill ``out`` (N_OUT), ``path`` (PATH_N × 2) and up to ``ts.shape[0]``
    rows of ``ts`` (N_TS columns; pass a 0-row array for none).  ``osc`` is the oscillator table
    the ships' SH_OSC_* slots point into, ``mem`` the retardation tables of their SH_MEM_* slots
    (radiation = "memory", convolution) and ``ss`` the state-space memory blocks of their SH_SS_*
    slots (radiation = "memory", state space).  Returns the status code."""
    n_max = int(cp[CP_N_STEPS])
    dt = cp[CP_DT]
    n_state = (N_STATE + 2 * (int(sa[SH_OSC_COUNT]) + int(sb[SH_OSC_COUNT])) + int(sa[SH_SS_STATES])
               + int(sb[SH_SS_STATES]))
    y = np.zeros(n_state)
    ynew = np.zeros(n_state)
    ytmp = np.zeros(n_state)
    yev = np.zeros(n_state)
    K = np.zeros((N_STAGES, n_state))
    held = np.zeros(N_HELD)
    diag = np.zeros(N_DIAG)
    gg = np.zeros(N_GRID)
    Rs = np.zeros((3, 3, 3))
    vec = np.zeros(32)
    wk = np.zeros(60)
    hist = np.empty((n_max + 1, 4))
    vh = np.zeros((2, 6, n_max + 1))          # velocity history for the radiation memory
    initial_state(sa, sb, cp, y)
    nu, nw = grid_geometry(sa, sb, cp, gg)
    grid = np.full((nu, nw), VIRGIN)
    ke_a0, ke_b0, _, _ = energies(y, sa, sb, osc)
    e0 = ke_a0 + ke_b0
    o_osc_b = N_STATE + 2 * int(sa[SH_OSC_COUNT])
    max_wave = 0.0
    max_bend = 0.0
    n_columns = 0.0
    n_active = 0.0
    rho = cp[CP_RHO]
    nuv = cp[CP_NU]
    drag_on = cp[CP_DRAG] > 0.5
    roll_lim = cp[CP_ROLL_LIMIT]
    interval = max(int(cp[CP_OUTPUT_INTERVAL]), 1)
    n_ts = ts.shape[0]
    status = STATUS_MAX_DURATION
    started = False
    t_first = 0.0
    t_last = 0.0
    n_hist = 0
    wmax = 0.0
    max_fn = 0.0
    max_ft = 0.0
    max_pen = -math.inf
    xmin = math.inf
    xmax = -math.inf
    zmin = math.inf
    zmax = -math.inf
    slide = 0.0
    max_err = 0.0
    max_bal = 0.0
    ts_rows = 0
    n_done = 0
    t = 0.0
    if glancing(sa, cp[CP_ANGLE]):
        n_max = -1                      # nothing to integrate: the case is outside the bulb's range
        status = STATUS_GLANCING
    midpoint = cp[CP_MIDPOINT_CONTACT] > 0.5
    if midpoint:                        # f(y0) without contact forces: the first step's predictor
        collision_rhs(y, K[N_STAGES - 1], sa, sb, cp, osc, ss, gg, grid, held, diag, Rs, vec, wk)
    for n in range(n_max + 1):
        t = n * dt
        n_done = n
        # the state at which contact and drag are evaluated and then held over the step: the step's
        # start ("step", the thesis), or its midpoint predicted from the last step's final derivative
        # (FSAL), y + ½Δt·f(y): the held force is then the midpoint value, second order in Δt
        if midpoint:
            for i in range(n_state):
                yev[i] = y[i] + 0.5 * dt * K[N_STAGES - 1, i]
        else:
            for i in range(n_state):
                yev[i] = y[i]
        held[HF_VREG] = friction_vreg(yev, sa, sb, cp, diag, Rs, vec, wk[0:6])
        for i in range(6):
            vh[0, i, n] = y[ST_A + S_NU + i]
            vh[1, i, n] = y[ST_B + S_NU + i]
        if sa[SH_SS_COUNT] < 0.5:                # direct convolution: held over the step
            memory_force(mem, sa, vh, 0, n, dt, held[HF_RAD_A:HF_RAD_A + 6])
        if sb[SH_SS_COUNT] < 0.5:
            memory_force(mem, sb, vh, 1, n, dt, held[HF_RAD_B:HF_RAD_B + 6])
        contact_eval(yev, sa, sb, cp, gg, grid, True, held[HF_VREG], Rs, vec, held, diag)
        if drag_on:
            drag_wrench(sa, yev, ST_A, rho, nuv, held[HF_DRAG_A:HF_DRAG_A + 6])
            drag_wrench(sb, yev, ST_B, rho, nuv, held[HF_DRAG_B:HF_DRAG_B + 6])
        in_contact = diag[CD_NSUM] > 0.0
        n_columns += diag[CD_VISITED]
        n_active += diag[CD_ACTIVE]
        if in_contact:
            if not started:
                started = True
                t_first = t
            t_last = t
            max_fn = max(max_fn, abs(diag[CD_FN]))
            max_ft = max(max_ft, diag[CD_FT])
            xmin = min(xmin, diag[CD_DX_MIN])
            xmax = max(xmax, diag[CD_DX_MAX])
            zmin = min(zmin, diag[CD_DZ_MIN])
            zmax = max(zmax, diag[CD_DZ_MAX])
            hist[n_hist, 0] = t
            hist[n_hist, 1] = diag[CD_TIP_X]
            hist[n_hist, 2] = diag[CD_TIP_Y]
            hist[n_hist, 3] = diag[CD_TIP_Z]
            if n_hist > 0:
                slide += math.sqrt((hist[n_hist, 1] - hist[n_hist - 1, 1]) ** 2
                                   + (hist[n_hist, 3] - hist[n_hist - 1, 3]) ** 2)
            n_hist += 1
        max_pen = max(max_pen, diag[CD_PEN])
        wmax = max(wmax, y[W_CONTACT])
        bal = _energy_balance(y, sa, sb, osc, e0)
        max_bal = max(max_bal, abs(bal))
        wave = max(max_wave_ratio(osc, sa, y, N_STATE), max_wave_ratio(osc, sb, y, o_osc_b))
        max_wave = max(max_wave, wave)
        max_bend = max(max_bend, abs(gg[GG_PHI_C] * y[BEAM_P]))
        if n_ts > 0 and n % interval == 0 and ts_rows < n_ts:
            _record_ts(ts, ts_rows, t, y, sa, sb, osc, gg, diag, bal, wave)
            ts_rows += 1
        if diag[CD_OVERRUN] > 0.5:
            status = STATUS_BOW_OVERRUN
            break
        if diag[CD_GRID_OUT] > 0.5:
            status = STATUS_GRID_EXCEEDED
            break
        if abs(y[ST_A + 3]) > roll_lim or abs(y[ST_B + 3]) > roll_lim:
            status = STATUS_ROLL_LIMIT
            break
        if started and not in_contact and diag[CD_VN] < 0.0:
            status = STATUS_OK
            break
        if n == n_max:
            status = STATUS_MAX_DURATION if started else STATUS_NO_CONTACT
            break
        err = collision_step(y, dt, K, ytmp, ynew, sa, sb, cp, osc, ss, gg, grid, held, diag, Rs, vec, wk)
        finite = True
        for i in range(n_state):
            if not math.isfinite(ynew[i]):
                finite = False
                break
        if not finite or not math.isfinite(err):
            status = STATUS_NON_FINITE
            break
        max_err = max(max_err, err)
        for i in range(n_state):
            y[i] = ynew[i]
    # ---- results
    nanv = math.nan
    out[OUT_AVAILABLE] = e0
    out[OUT_DEFORMATION] = wmax
    out[OUT_PLASTIC] = y[W_CONTACT]
    out[OUT_ELASTIC] = wmax - y[W_CONTACT]
    out[OUT_FRICTION] = y[W_FRICTION]
    ke_a, ke_b, slosh_e, bend_e = energies(y, sa, sb, osc)
    out[OUT_KE_A] = ke_a
    out[OUT_KE_B] = ke_b
    out[OUT_RAD_A] = y[W_RAD_A]
    out[OUT_RAD_B] = y[W_RAD_B]
    out[OUT_DRAG_A] = y[W_DRAG_A]
    out[OUT_DRAG_B] = y[W_DRAG_B]
    out[OUT_RESTORING] = y[W_REST_A] + y[W_REST_B]
    out[OUT_SLOSHING] = slosh_e
    out[OUT_BENDING] = bend_e
    out[OUT_MAX_WAVE] = max_wave
    out[OUT_COLUMNS] = n_columns
    out[OUT_ACTIVE] = n_active
    out[OUT_MAX_BEND] = max_bend
    out[OUT_CRUSH_WORK] = y[W_CRUSH]
    out[OUT_CRUSHED_VOLUME] = crushed_volume(gg, grid)
    out[OUT_BALANCE] = _energy_balance(y, sa, sb, osc, e0)
    out[OUT_MAX_BALANCE] = max(max_bal, abs(out[OUT_BALANCE]))
    if status == STATUS_OK and out[OUT_MAX_BALANCE] > BALANCE_LIMIT:     # numerics first, then the model's range
        status = STATUS_BALANCE
    if status == STATUS_OK and max_wave > 1.0:
        status = STATUS_SLOSH_ROOF
    out[OUT_MAX_ERR] = max_err
    out[OUT_MAX_PEN] = max(max_pen, 0.0)
    has_damage = xmin <= xmax
    out[OUT_DX_MIN] = xmin if has_damage else nanv
    out[OUT_DX_MAX] = xmax if has_damage else nanv
    out[OUT_DLEN] = xmax - xmin if has_damage else 0.0
    out[OUT_DZ_MIN] = zmin if has_damage else nanv
    out[OUT_DZ_MAX] = zmax if has_damage else nanv
    out[OUT_MAX_FN] = max_fn
    out[OUT_MAX_FT] = max_ft
    out[OUT_CONTACT_DUR] = (t_last + dt - t_first) if started else 0.0
    out[OUT_SLIDE] = slide
    out[OUT_END_TIME] = t
    out[OUT_N_STEPS] = n_done
    out[OUT_TS_ROWS] = ts_rows
    if n_hist > 0:
        out[OUT_TIP_X_END] = hist[n_hist - 1, 1]
        out[OUT_TIP_Y_END] = hist[n_hist - 1, 2]
        for k in range(PATH_N):
            # uniform in time over the contact: fractional index into the history
            f = k * (n_hist - 1) / (PATH_N - 1)
            i0 = min(int(math.floor(f)), n_hist - 1)
            i1 = min(i0 + 1, n_hist - 1)
            w = f - i0
            path[k, 0] = (1.0 - w) * hist[i0, 1] + w * hist[i1, 1]
            path[k, 1] = (1.0 - w) * hist[i0, 2] + w * hist[i1, 2]
    else:
        out[OUT_TIP_X_END] = nanv
        out[OUT_TIP_Y_END] = nanv
        for k in range(PATH_N):
            path[k, 0] = nanv
            path[k, 1] = nanv
    return status
