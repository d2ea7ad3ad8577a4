"""One collision case, end to end, from packed rows (the scalar kernel of the batch).

``simulate_case(sa, sb, cp, osc, mem, ss, out, path, ts)`` sets up the initial state (both ships at
first contact, zero overlap), builds the crush-history grid, and integrates both ships with DP5 at a
fixed step:

- once per step (``evaluate_held``): contact (with the crush-history update) and drag, evaluated at
  the step's predicted midpoint (``contact_update = "midpoint"``, second order) or at its start
  (``"step"``, the thesis's scheme), and *held* over the step; with ``"stage"`` the contact is
  re-evaluated at every stage against the history of the step's start;
- at every stage (``collision_rhs``): inertia (Kirchhoff terms), hydrostatic restoring, the sloshing
  masses and the state-space memory force;
- the work of every force group is integrated as extra states (power = wrench·ν, ``work_rates``), so
  the energy balance holds to the integrator's accuracy and the residual is a real diagnostic;
- ``track`` keeps maxima, damage box and the tip's path; ``step_status`` ends the run when the
  contact has ended and the ships separate (``ok``), or with a status code: ``bow_overrun``,
  ``contact_grid_exceeded``, ``roll_limit``, ``non_finite``, ``max_duration``, ``no_contact``;
  ``glancing_angle`` cases are not integrated; ``write_energies``/``write_damage`` fill the result
  row, where ``energy_balance`` and ``sloshing_roof`` are decided.  Nothing raises.

The kernel's functions take the case's packed inputs as one tuple ``case = (sa, sb, cp, osc, ss)`` and
its work arrays as ``ws = (gg, grid, held, diag, Rs, cs, wk)`` (layouts GG_*, the crush history,
HF_*, CD_*, R_*, CS_*, WK_*); all are allocated once per case, before the step loop.
"""
import math

import numpy as np

from ._jit import borrow, jit
from .complementary import (beam_energy, beam_rhs, max_wave_ratio, mode_shape, slosh_energies, slosh_rhs,
                            slosh_wrench)
from .contact import contact_eval, crushed_volume, friction_vreg
from .fronts import FOOTPRINT_NODES, table_size
from .hydro import drag_wrench, restoring_wrench
from .integrator import N_STAGES, dp5_error_norm, dp5_solution, dp5_stage_state
from .layout import (BOW_TABLE, N_GRID_FIELDS, SH_BOW_TAB, CP_FC_X, CP_FC_Y, CP_GLANCING, CP_GRID_DU, CP_GRID_DW, CP_GRID_HU, CP_GRID_HW,
                     CP_GRID_ZA, SH_BOW_SHAPE, N_DOF, S_PHI, S_PSI, S_R, S_V, S_Y, S_Z, BALANCE_LIMIT, BEAM_P, BEAM_PD, CD_ACTIVE, CD_DX_MAX, CD_DX_MIN, CD_DZ_MAX, CD_DZ_MIN, CD_FN,
                     CD_FT, CD_FX, CD_GRID_OUT, CD_MX, CD_NSUM, CD_OVERRUN, CD_PEN, CD_TIP_X, CD_TIP_Y, CD_TIP_Z,
                     CD_SKIPPED, CD_VISITED, CD_VN, CP_ANGLE, CP_DRAG, CP_DT, CP_END_DWELL, CP_MIDPOINT_CONTACT, CP_N_ELEMENTS, CP_N_STEPS,
                     CP_NU, CP_OUTPUT_INTERVAL, CP_RESTORING, CP_RHO, CP_ROLL_LIMIT, CP_SLIDE, CP_SPEED,
                     CP_STAGE_CONTACT, CP_STRUCK_SPEED, CP_X_CONTACT, GG_D0, GG_DU, GG_DW, GG_E1, GG_E2, GG_N,
                     GG_NU, GG_NW, GG_O, GG_PHI_C, GG_PLANE, GG_U0, GG_W0, GG_Z_DECK, GG_Z_KEEL, HF_CONTACT_A,
                     HF_CONTACT_B, HF_CRUSH_A, HF_CRUSH_B, HF_DRAG_A, HF_DRAG_B, HF_FRICTION_A, HF_FRICTION_B,
                     HF_RAD_A, HF_RAD_B, HF_VREG, N_CS, N_DIAG, N_ERR_STATE, N_GRID, N_HELD, N_ROT, N_STATE, N_TR,
                     N_WK, OUT_ACTIVE, OUT_SKIPPED, OUT_AVAILABLE, OUT_BALANCE, OUT_BENDING, OUT_COLUMNS, OUT_CONTACT_DUR,
                     OUT_CRUSH_WORK, OUT_CRUSHED_VOLUME, OUT_DEFORMATION, OUT_DLEN, OUT_DRAG_A, OUT_DRAG_B,
                     OUT_DX_MAX, OUT_DX_MIN, OUT_DZ_MAX, OUT_DZ_MIN, OUT_ELASTIC, OUT_END_TIME, OUT_FRICTION,
                     OUT_KE_A, OUT_KE_B, OUT_MAX_BALANCE, OUT_MAX_BEND, OUT_MAX_ERR, OUT_MAX_FN, OUT_MAX_FT,
                     OUT_MAX_PEN, OUT_MAX_WAVE, OUT_N_STEPS, OUT_PLASTIC, OUT_RAD_A, OUT_RAD_B, OUT_RESTORING,
                     OUT_SLIDE, OUT_SLOSHING, OUT_TIP_X_END, OUT_TIP_Y_END, OUT_TS_ROWS, PATH_N, R_A, R_B, S_NU,
                     SH_B, SH_BEAM_L, SH_BEAM_ON, SH_BEAM_X0, SH_BOW_A, SH_BOW_B, SH_BOW_C, SH_BOW_LEN, SH_D,
                     SH_KG, SH_LCG, SH_OSC_COUNT, SH_SS_COUNT, SH_SS_STATES, SH_T, SH_TIP_X, SH_TIP_Z, ST_A, ST_B,
                     STATUS_BALANCE, STATUS_BOW_OVERRUN, STATUS_GLANCING, STATUS_GRID_EXCEEDED,
                     STATUS_MAX_DURATION, STATUS_NO_CONTACT, STATUS_NON_FINITE, STATUS_OK, STATUS_ROLL_LIMIT,
                     STATUS_SLOSH_ROOF, TR_ACTIVE, TR_SKIPPED, TR_COLUMNS, TR_E0, TR_MAX_BAL, TR_MAX_BEND, TR_MAX_ERR,
                     TR_MAX_FN, TR_MAX_FT, TR_MAX_PEN, TR_MAX_WAVE, TR_N_HIST, TR_SLIDE, TR_STARTED, TR_T_FIRST,
                     TR_T_LAST, TR_TS_ROWS, TR_WMAX, TR_XMAX, TR_XMIN, TR_ZMAX, TR_ZMIN, TS_A, TS_B, TS_BALANCE,
                     TS_BEAM_P, TS_BEAM_PD, TS_BEND_DEFL, TS_E_BEND, TS_E_DEF, TS_E_DRAG_A, TS_E_DRAG_B,
                     TS_E_FRIC, TS_E_KIN_A, TS_E_KIN_B, TS_E_RAD_A, TS_E_RAD_B, TS_E_REST, TS_E_SLOSH, TS_FN,
                     TS_FT, TS_FX, TS_MX, TS_PEN, TS_T, TS_TIP_X, TS_TIP_Y, TS_V_MID, TS_WAVE, W_BEND, W_CONTACT,
                     W_CRUSH, W_DRAG_A, W_DRAG_B, W_FRICTION, W_RAD_A, W_RAD_B, W_REST_A, W_REST_B, W_SLOSH,
                     WK_MOM_A, WK_MOM_B, WK_RAD_A, WK_RAD_B, WK_REST_A, WK_REST_B, WK_SLO_A, WK_SLO_B, WK_TOT_A,
                     WK_TOT_B)
from .layout import (CP_BREACH_INNER, CP_BREACH_OUTER, OUT_BREACH, OUT_BREACH_E, OUT_BREACH_PEN, OUT_BREACH_T,
                     TR_BREACH_E, TR_BREACH_T, TR_PEN_PREV, TR_TE_PREV, TR_W_PREV)
from .radiation import memory_force, ss_memory_force, ss_memory_rhs
from .sides import member_energies
from .rigid_body import kinetic_energy, ship_rhs, ship_rotation, wrench_power


@jit
def first_contact_xy(a, c, length, tip_x, beta):
    """Point of the paraboloid bulb (A frame x, y at the tip's height) that touches a side plane at
    angle β first: the deepest point along the side's inward normal n = (sin β, −cos β, 0) (A frame)
    lies at the normalised radius r_m = a|cos β|/(2c sin β), clamped to the usable rim sqrt(length/c).
    At β = 90° it is the tip.  The one formula of the kernel, the decoupled models and the reference."""
    rrim = math.sqrt(length / c)
    cb, sbt = math.cos(beta), math.sin(beta)
    rm = min(a * abs(cb) / (2.0 * c * sbt), rrim)
    qx = tip_x - c * rm * rm
    qy = -a * rm if cb > 0.0 else a * rm
    return qx, qy


@jit
def first_contact_point(sa, cp, beta):
    """:func:`first_contact_xy` of ship A's packed bulb; a table bow's point comes packed with the case
    (CP_FC_X, CP_FC_Y: ``collsim.bows.first_contact``)."""
    if sa[SH_BOW_SHAPE] == BOW_TABLE:
        return cp[CP_FC_X], cp[CP_FC_Y]
    return first_contact_xy(sa[SH_BOW_A], sa[SH_BOW_C], sa[SH_BOW_LEN], sa[SH_TIP_X], beta)


@jit
def glancing(sa, cp, beta):
    """True when the first contact at angle β would lie on the rim of the usable bulb: the flank point
    touching first, at r_m = a|cos β|/(2c sin β), is beyond sqrt(length/c) — the bow above or behind
    the bulb would strike, which the paraboloid does not describe (|cot β| >= 2·sqrt(length·c)/a).
    A table bow: when its first-contact point is beyond the described bow (CP_GLANCING)."""
    if sa[SH_BOW_SHAPE] == BOW_TABLE:
        return cp[CP_GLANCING] > 0.5
    a, c = sa[SH_BOW_A], sa[SH_BOW_C]
    return a * abs(math.cos(beta)) >= 2.0 * c * math.sin(beta) * math.sqrt(sa[SH_BOW_LEN] / c)


@jit
def initial_state(sa, sb, cp, y):
    """B at the origin heading along x0; A heading ψ_A = −β, placed so that its bulb touches B's port
    side (zero overlap) at x_B = x_contact and at the tip's height; both at even keel in their
    equilibrium (docs/model.md §1).  At β = 90° the touching point is the bulb tip; at oblique angles it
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
    qx, qy = first_contact_point(sa, cp, beta)
    y[ST_B + S_Z] = z_eq_b
    y[ST_B + S_NU] = cp[CP_STRUCK_SPEED]
    y[ST_A] = xc - (cps * qx - sps * qy)
    y[ST_A + S_Y] = yc - (sps * qx + cps * qy)
    y[ST_A + S_Z] = zc + z_eq_b - sa[SH_TIP_Z]
    y[ST_A + S_PSI] = psi
    y[ST_A + S_NU] = cp[CP_SPEED]


@jit
def grid_geometry(sa, sb, cp, gg):
    """Crush-history grid: columns along A's bulb axis at t = 0, in B's frame; returns (nu, nw).

    Cell sizes: CP_GRID_DU/DW, sized by the packing from the contact patch the case is expected to
    develop (``collsim.pack.pack_paraboloid_grid``, ``pack_table_bow_case``); a row without them (0)
    gets the bulb's width 2a·sqrt(L/c) and height 2b·sqrt(L/c) divided by ``contact_elements``.
    Extent: the bulb's section with a 20 % margin plus the sliding allowance along e1 (the side's x
    direction projected on the grid plane) on both sides (``pack_paraboloid_grid`` repeats it to cap
    the cell count).
    """
    beta = cp[CP_ANGLE]
    table = sa[SH_BOW_SHAPE] == BOW_TABLE
    if table:
        du, dw, za = cp[CP_GRID_DU], cp[CP_GRID_DW], cp[CP_GRID_ZA]
    else:
        a, b, c, blen = sa[SH_BOW_A], sa[SH_BOW_B], sa[SH_BOW_C], sa[SH_BOW_LEN]
        rr = math.sqrt(blen / c)
        n_el = cp[CP_N_ELEMENTS]
        du = 2.0 * a * rr / n_el
        dw = 2.0 * b * rr / n_el
        if cp[CP_GRID_DU] > 0.0:           # solver.contact_cell
            du, dw = cp[CP_GRID_DU], cp[CP_GRID_DW]
        za = sa[SH_TIP_Z]
    z_eq_b = sb[SH_KG] - sb[SH_T]
    gg[GG_O] = cp[CP_X_CONTACT]
    gg[GG_O + 1] = 0.5 * sb[SH_B]
    gg[GG_O + 2] = za + sa[SH_KG] - sa[SH_T] - z_eq_b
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
    if table:
        half_u, half_w = cp[CP_GRID_HU], cp[CP_GRID_HW]
    else:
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


@jit(inline="always")
def state_offsets(sa, sb):
    """Offsets of the variable parts of the state vector: (A's oscillators, B's oscillators, A's
    state-space memory states, B's, total length)."""
    o_osc_a = N_STATE
    o_osc_b = o_osc_a + 2 * int(sa[SH_OSC_COUNT])
    o_ss_a = o_osc_b + 2 * int(sb[SH_OSC_COUNT])
    o_ss_b = o_ss_a + int(sa[SH_SS_STATES])
    return o_osc_a, o_osc_b, o_ss_a, o_ss_b, o_ss_b + int(sb[SH_SS_STATES])


@jit(inline="always")
def ship_wrenches(y, case, ws, o_osc_a, o_osc_b, o_ss_a, o_ss_b):
    """The stage-wise wrenches on both ships (restoring, sloshing masses and their momentum, the memory
    force) into their WK_* slots, and the totals with the held contact and drag in WK_TOT_*."""
    sa, sb, cp, osc, ss = case
    gg, grid, held, diag, Rs, cs, wk = ws
    restA = wk[WK_REST_A:WK_REST_A + 6]
    restB = wk[WK_REST_B:WK_REST_B + 6]
    if cp[CP_RESTORING] > 0.5:
        restoring_wrench(sa, y, ST_A, Rs[R_A], restA)
        restoring_wrench(sb, y, ST_B, Rs[R_B], restB)
    else:
        for i in range(N_DOF):
            restA[i] = 0.0
            restB[i] = 0.0
    slosh_wrench(osc, sa, y, ST_A, o_osc_a, wk[WK_SLO_A:WK_SLO_A + 6], wk[WK_MOM_A:WK_MOM_A + 6])
    slosh_wrench(osc, sb, y, ST_B, o_osc_b, wk[WK_SLO_B:WK_SLO_B + 6], wk[WK_MOM_B:WK_MOM_B + 6])
    stage_memory(ss, sa, y, o_ss_a, held[HF_RAD_A:HF_RAD_A + 6], wk[WK_RAD_A:WK_RAD_A + 6])
    stage_memory(ss, sb, y, o_ss_b, held[HF_RAD_B:HF_RAD_B + 6], wk[WK_RAD_B:WK_RAD_B + 6])
    for i in range(N_DOF):
        wk[WK_TOT_A + i] = (held[HF_CONTACT_A + i] + held[HF_DRAG_A + i] + wk[WK_REST_A + i] + wk[WK_SLO_A + i]
                            + wk[WK_RAD_A + i])
        wk[WK_TOT_B + i] = (held[HF_CONTACT_B + i] + held[HF_DRAG_B + i] + wk[WK_REST_B + i] + wk[WK_SLO_B + i]
                            + wk[WK_RAD_B + i])


@jit
def collision_rhs(y, dydt, case, ws):
    """dy/dt of the coupled system (both ships, bending mode, sloshing masses, work accumulators).
    The contact (in "step" and "midpoint" mode) and drag forces are the held ones; the radiation
    memory force is the held convolution, or with state-space blocks the blocks' output at this stage
    (its states are integrated with the ships, so it needs no holding).  ``case`` is the tuple of the
    case's packed inputs (sa, sb, cp, osc, ss), ``ws`` its work arrays (gg, grid, held, diag, Rs, cs, wk)."""
    sa, sb, cp, osc, ss = case
    gg, grid, held, diag, Rs, cs, wk = ws
    # borrowed (``_jit.borrow``): no reference counts for the many slices and calls below
    y, dydt, sa, sb, cp, osc, ss = borrow(y), borrow(dydt), borrow(sa), borrow(sb), borrow(cp), borrow(osc), borrow(ss)
    gg, grid, held, diag, Rs, cs, wk = (borrow(gg), borrow(grid), borrow(held), borrow(diag), borrow(Rs), borrow(cs),
                                        borrow(wk))
    case = (sa, sb, cp, osc, ss)
    ws = (gg, grid, held, diag, Rs, cs, wk)
    if cp[CP_STAGE_CONTACT] > 0.5:
        contact_eval(y, case, ws, False)
    ship_rotation(y, ST_A, Rs[R_A])
    ship_rotation(y, ST_B, Rs[R_B])
    o_osc_a, o_osc_b, o_ss_a, o_ss_b, _ = state_offsets(sa, sb)
    ship_wrenches(y, case, ws, o_osc_a, o_osc_b, o_ss_a, o_ss_b)
    ship_rhs(sa, y, ST_A, wk[WK_TOT_A:WK_TOT_A + 6], wk[WK_MOM_A:WK_MOM_A + 6], Rs[R_A], dydt)
    ship_rhs(sb, y, ST_B, wk[WK_TOT_B:WK_TOT_B + 6], wk[WK_MOM_B:WK_MOM_B + 6], Rs[R_B], dydt)
    damp = slosh_rhs(osc, sa, y, ST_A, o_osc_a, dydt) + slosh_rhs(osc, sb, y, ST_B, o_osc_b, dydt)
    ss_memory_rhs(ss, sa, y, ST_A, o_ss_a, dydt)
    ss_memory_rhs(ss, sb, y, ST_B, o_ss_b, dydt)
    q_force = gg[GG_PHI_C] * held[HF_CONTACT_B + 1]         # generalised force on the bending mode
    beam_damp = beam_rhs(sb, y, q_force, dydt)
    work_rates(y, dydt, held, wk, gg[GG_PHI_C])
    dydt[W_SLOSH] = damp
    dydt[W_BEND] = beam_damp


@jit(inline="always")
def _held_power(held, o_a, o_b, y, phi_c):
    """Power that the held wrench pair (on A at o_a, its reaction on B at o_b) takes out of the ships,
    the bending mode included [W]."""
    return -(wrench_power(held[o_a:o_a + 6], y, ST_A) + wrench_power(held[o_b:o_b + 6], y, ST_B)
             + phi_c * held[o_b + 1] * y[BEAM_PD])


@jit(inline="always")
def work_rates(y, dydt, held, wk, phi_c):
    """Rates of the work accumulators W_*: power = wrench · ν of each force group."""
    dydt[W_CONTACT] = _held_power(held, HF_CONTACT_A, HF_CONTACT_B, y, phi_c)
    dydt[W_FRICTION] = _held_power(held, HF_FRICTION_A, HF_FRICTION_B, y, phi_c)
    dydt[W_CRUSH] = _held_power(held, HF_CRUSH_A, HF_CRUSH_B, y, phi_c)
    dydt[W_DRAG_A] = -wrench_power(held[HF_DRAG_A:HF_DRAG_A + 6], y, ST_A)
    dydt[W_DRAG_B] = -wrench_power(held[HF_DRAG_B:HF_DRAG_B + 6], y, ST_B)
    dydt[W_REST_A] = -wrench_power(wk[WK_REST_A:WK_REST_A + 6], y, ST_A)
    dydt[W_REST_B] = -wrench_power(wk[WK_REST_B:WK_REST_B + 6], y, ST_B)
    dydt[W_RAD_A] = -wrench_power(wk[WK_RAD_A:WK_RAD_A + 6], y, ST_A)
    dydt[W_RAD_B] = -wrench_power(wk[WK_RAD_B:WK_RAD_B + 6], y, ST_B)


@jit(inline="always")
def stage_memory(ss, row, y, o_x, held, out):
    """The memory force acting at this stage: the state-space output from the stage's states, or
    (direct convolution, no blocks) the force held over the step."""
    if row[SH_SS_COUNT] > 0.5:
        ss_memory_force(ss, row, y, o_x, out)
    else:
        for i in range(N_DOF):
            out[i] = held[i]


@jit
def collision_step(y, h, stages, case, ws):
    """One DP5 step of size h from y into ynew; returns the scaled embedded error norm.
    ``stages`` = (K, ytmp, ynew): the stage derivatives and buffers."""
    K, ytmp, ynew = stages
    collision_rhs(y, K[0], case, ws)
    for s in range(1, 6):
        dp5_stage_state(y, K, s, h, ytmp)
        collision_rhs(ytmp, K[s], case, ws)
    dp5_solution(y, K, h, ynew)
    collision_rhs(ynew, K[N_STAGES - 1], case, ws)
    return dp5_error_norm(K, h, y, ynew, N_ERR_STATE)


@jit
def energies(y, sa, sb, osc):
    """(KE of A, KE of B — liquid moving with the tanks included —, sloshing energy, bending energy)."""
    o_osc_a, o_osc_b, _, _, _ = state_offsets(sa, sb)
    rig_a, slo_a = slosh_energies(osc, sa, y, ST_A, o_osc_a)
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
def _record_ts(ts, row, t, y, case, ws, bal, wave):
    sa, sb, cp, osc, ss = case
    gg, grid, held, diag, Rs, cs, wk = ws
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
    v_mid = y[ST_B + S_V] - sb[SH_LCG] * y[ST_B + S_R]
    if sb[SH_BEAM_ON] > 0.5:
        v_mid += mode_shape(0.5 * sb[SH_BEAM_L], sb[SH_BEAM_L]) * y[BEAM_PD]
    ts[row, TS_V_MID] = v_mid
    ts[row, TS_WAVE] = wave


@jit
def evaluate_held(n, y, yev, K6, midpoint, case, mem, vh, ws):
    """The forces held over step n: the memory convolution (direct mode), then contact and drag at the
    step's start ("step") or at its midpoint predicted from the last step's final derivative K6
    (FSAL), y + ½Δt·f(y) ("midpoint": second order in Δt); the crush history advances there."""
    sa, sb, cp, osc, ss = case
    gg, grid, held, diag, Rs, cs, wk = ws
    # borrowed (``_jit.borrow``), as in collision_rhs: the reference counts of the slices and calls
    # below were some 4 % of the double hull's time (gdb samples in NRT_incref from here)
    y, yev, K6, mem, vh = borrow(y), borrow(yev), borrow(K6), borrow(mem), borrow(vh)
    sa, sb, cp, osc, ss = borrow(sa), borrow(sb), borrow(cp), borrow(osc), borrow(ss)
    gg, grid, held, diag, Rs, cs, wk = (borrow(gg), borrow(grid), borrow(held), borrow(diag), borrow(Rs), borrow(cs),
                                        borrow(wk))
    case = (sa, sb, cp, osc, ss)
    ws = (gg, grid, held, diag, Rs, cs, wk)
    dt = cp[CP_DT]
    ye = y
    if midpoint:
        for i in range(y.shape[0]):
            yev[i] = y[i] + 0.5 * dt * K6[i]
        ye = yev
    held[HF_VREG] = friction_vreg(sa, sb, cp, diag, Rs, cs)
    for i in range(N_DOF):
        vh[0, i, n] = y[ST_A + S_NU + i]
        vh[1, i, n] = y[ST_B + S_NU + i]
    if sa[SH_SS_COUNT] < 0.5:                # direct convolution: held over the step
        memory_force(mem, sa, vh, 0, n, dt, held[HF_RAD_A:HF_RAD_A + 6])
    if sb[SH_SS_COUNT] < 0.5:
        memory_force(mem, sb, vh, 1, n, dt, held[HF_RAD_B:HF_RAD_B + 6])
    contact_eval(ye, case, ws, True)
    if cp[CP_DRAG] > 0.5:
        drag_wrench(sa, ye, ST_A, cp[CP_RHO], cp[CP_NU], held[HF_DRAG_A:HF_DRAG_A + 6])
        drag_wrench(sb, ye, ST_B, cp[CP_RHO], cp[CP_NU], held[HF_DRAG_B:HF_DRAG_B + 6])


@jit
def track(trk, hist, t, diag, y):
    """Keep the maxima, the damage box and the tip history of the evaluation just made."""
    trk[TR_COLUMNS] += diag[CD_VISITED]
    trk[TR_ACTIVE] += diag[CD_ACTIVE]
    trk[TR_SKIPPED] += diag[CD_SKIPPED]
    if diag[CD_NSUM] > 0.0:
        if trk[TR_STARTED] < 0.5:
            trk[TR_STARTED] = 1.0
            trk[TR_T_FIRST] = t
        trk[TR_T_LAST] = t
        trk[TR_MAX_FN] = max(trk[TR_MAX_FN], abs(diag[CD_FN]))
        trk[TR_MAX_FT] = max(trk[TR_MAX_FT], diag[CD_FT])
        trk[TR_XMIN] = min(trk[TR_XMIN], diag[CD_DX_MIN])
        trk[TR_XMAX] = max(trk[TR_XMAX], diag[CD_DX_MAX])
        trk[TR_ZMIN] = min(trk[TR_ZMIN], diag[CD_DZ_MIN])
        trk[TR_ZMAX] = max(trk[TR_ZMAX], diag[CD_DZ_MAX])
        k = int(trk[TR_N_HIST])
        hist[k, 0] = t
        hist[k, 1] = diag[CD_TIP_X]
        hist[k, 2] = diag[CD_TIP_Y]
        hist[k, 3] = diag[CD_TIP_Z]
        if k > 0:
            trk[TR_SLIDE] += math.sqrt((hist[k, 1] - hist[k - 1, 1]) ** 2 + (hist[k, 3] - hist[k - 1, 3]) ** 2)
        trk[TR_N_HIST] = k + 1
    trk[TR_MAX_PEN] = max(trk[TR_MAX_PEN], diag[CD_PEN])
    trk[TR_WMAX] = max(trk[TR_WMAX], y[W_CONTACT])


@jit
def track_breach(trk, cp, diag, te, we):
    """Outer-shell and inner-hull breach: the first evaluation at which the penetration reaches a
    plating's breach depth (CP_BREACH_*), its time and the cumulative contact work then interpolated
    linearly from the previous evaluation (``te``, ``we``: this evaluation's time and contact work).
    The rupture's effect on the layer's pressure is the contact's (``collsim.kernels.sides.rupture_begin``)."""
    pen = diag[CD_PEN]
    for k in range(2):
        depth = cp[CP_BREACH_OUTER] if k == 0 else cp[CP_BREACH_INNER]
        if pen >= depth and math.isnan(trk[TR_BREACH_T + k]):
            prev = trk[TR_PEN_PREV]
            frac = (depth - prev) / (pen - prev) if pen > prev and math.isfinite(prev) else 1.0
            trk[TR_BREACH_T + k] = trk[TR_TE_PREV] + frac * (te - trk[TR_TE_PREV])
            trk[TR_BREACH_E + k] = trk[TR_W_PREV] + frac * (we - trk[TR_W_PREV])
    trk[TR_PEN_PREV] = pen
    trk[TR_TE_PREV] = te
    trk[TR_W_PREV] = we


@jit
def step_status(trk, diag, y, cp, n, n_max):
    """The status that ends the run after this evaluation, or −1 to go on (physical limits, then the
    end of contact, then the duration).  The contact has ended when this evaluation has no normal
    force, the bow's deepest point moves out of the side and the last evaluation with a force is at
    least CP_END_DWELL behind (0: this is the first separation; a dwell lets a second impact after a
    momentary separation be simulated, docs/model.md §7)."""
    if diag[CD_OVERRUN] > 0.5:
        return STATUS_BOW_OVERRUN
    if diag[CD_GRID_OUT] > 0.5:
        return STATUS_GRID_EXCEEDED
    roll_lim = cp[CP_ROLL_LIMIT]
    if abs(y[ST_A + S_PHI]) > roll_lim or abs(y[ST_B + S_PHI]) > roll_lim:
        return STATUS_ROLL_LIMIT
    if (trk[TR_STARTED] > 0.5 and not diag[CD_NSUM] > 0.0 and diag[CD_VN] < 0.0
            and n * cp[CP_DT] - trk[TR_T_LAST] >= cp[CP_END_DWELL]):
        return STATUS_OK
    if n == n_max:
        return STATUS_MAX_DURATION if trk[TR_STARTED] > 0.5 else STATUS_NO_CONTACT
    return -1


@jit
def advance(y, stages, case, ws):
    """One step from y (in place); returns its error norm, or NaN if the new state is not finite."""
    K, ytmp, ynew = stages
    _, _, cp, _, _ = case
    err = collision_step(y, cp[CP_DT], stages, case, ws)
    for i in range(y.shape[0]):
        if not math.isfinite(ynew[i]):
            return math.nan
    if not math.isfinite(err):
        return math.nan
    for i in range(y.shape[0]):
        y[i] = ynew[i]
    return err


@jit
def integrate(y, yev, stages, case, mem, vh, ws, trk, hist, ts):
    """The step loop; returns (status, time at the end, steps done)."""
    sa, sb, cp, osc, ss = case
    gg, grid, held, diag, Rs, cs, wk = ws
    n_max = int(cp[CP_N_STEPS])
    dt = cp[CP_DT]
    if glancing(sa, cp, cp[CP_ANGLE]):
        return STATUS_GLANCING, 0.0, 0            # nothing to integrate: the case is outside the bulb's range
    midpoint = cp[CP_MIDPOINT_CONTACT] > 0.5
    K = stages[0]
    if midpoint:                        # f(y0) without contact forces: the first step's predictor
        collision_rhs(y, K[N_STAGES - 1], case, ws)
    o_osc_a, o_osc_b, _, _, _ = state_offsets(sa, sb)
    interval = max(int(cp[CP_OUTPUT_INTERVAL]), 1)
    t = 0.0
    for n in range(n_max + 1):
        t = n * dt
        evaluate_held(n, y, yev, K[N_STAGES - 1], midpoint, case, mem, vh, ws)
        track(trk, hist, t, diag, y)
        if midpoint:
            track_breach(trk, cp, diag, t + 0.5 * dt, yev[W_CONTACT])
        else:
            track_breach(trk, cp, diag, t, y[W_CONTACT])
        bal = _energy_balance(y, sa, sb, osc, trk[TR_E0])
        trk[TR_MAX_BAL] = max(trk[TR_MAX_BAL], abs(bal))
        wave = max(max_wave_ratio(osc, sa, y, o_osc_a), max_wave_ratio(osc, sb, y, o_osc_b))
        trk[TR_MAX_WAVE] = max(trk[TR_MAX_WAVE], wave)
        trk[TR_MAX_BEND] = max(trk[TR_MAX_BEND], abs(gg[GG_PHI_C] * y[BEAM_P]))
        rows = int(trk[TR_TS_ROWS])
        if ts.shape[0] > 0 and n % interval == 0 and rows < ts.shape[0]:
            _record_ts(ts, rows, t, y, case, ws, bal, wave)
            trk[TR_TS_ROWS] = rows + 1
        status = step_status(trk, diag, y, cp, n, n_max)
        if status >= 0:
            return status, t, n
        err = advance(y, stages, case, ws)
        if not math.isfinite(err):
            return STATUS_NON_FINITE, t, n
        trk[TR_MAX_ERR] = max(trk[TR_MAX_ERR], err)
    return STATUS_MAX_DURATION, t, n_max


@jit
def write_energies(out, y, case, trk, status):
    """Energy slots of the result row; returns the final status (numerics first, then the model's
    range: ``energy_balance`` before ``sloshing_roof``)."""
    sa, sb, cp, osc, ss = case
    e0, wmax = trk[TR_E0], trk[TR_WMAX]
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
    out[OUT_MAX_WAVE] = trk[TR_MAX_WAVE]
    out[OUT_COLUMNS] = trk[TR_COLUMNS]
    out[OUT_ACTIVE] = trk[TR_ACTIVE]
    out[OUT_SKIPPED] = trk[TR_SKIPPED]
    out[OUT_MAX_BEND] = trk[TR_MAX_BEND]
    out[OUT_CRUSH_WORK] = y[W_CRUSH]
    out[OUT_BALANCE] = _energy_balance(y, sa, sb, osc, e0)
    out[OUT_MAX_BALANCE] = max(trk[TR_MAX_BAL], abs(out[OUT_BALANCE]))
    out[OUT_MAX_ERR] = trk[TR_MAX_ERR]
    # numerical failure before any physical status: a case stopped at the roll limit or by an overrun
    # with a broken energy balance did not roll or overrun, it blew up
    if not math.isfinite(out[OUT_MAX_BALANCE]):
        status = STATUS_NON_FINITE
    elif status != STATUS_NON_FINITE and out[OUT_MAX_BALANCE] > BALANCE_LIMIT:
        status = STATUS_BALANCE
    if status == STATUS_OK and trk[TR_MAX_WAVE] > 1.0:
        status = STATUS_SLOSH_ROOF
    return status


@jit
def write_damage(out, path, trk, hist, dt):
    """Penetration, damage box, forces, contact duration and the resampled tip path."""
    nanv = math.nan
    xmin, xmax, zmin, zmax = trk[TR_XMIN], trk[TR_XMAX], trk[TR_ZMIN], trk[TR_ZMAX]
    out[OUT_MAX_PEN] = max(trk[TR_MAX_PEN], 0.0)
    has_damage = xmin <= xmax
    out[OUT_DX_MIN] = xmin if has_damage else nanv
    out[OUT_DX_MAX] = xmax if has_damage else nanv
    out[OUT_DLEN] = xmax - xmin if has_damage else 0.0
    out[OUT_DZ_MIN] = zmin if has_damage else nanv
    out[OUT_DZ_MAX] = zmax if has_damage else nanv
    out[OUT_MAX_FN] = trk[TR_MAX_FN]
    out[OUT_MAX_FT] = trk[TR_MAX_FT]
    out[OUT_CONTACT_DUR] = (trk[TR_T_LAST] + dt - trk[TR_T_FIRST]) if trk[TR_STARTED] > 0.5 else 0.0
    out[OUT_SLIDE] = trk[TR_SLIDE]
    n_hist = int(trk[TR_N_HIST])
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


@jit
def write_breach(out, trk, cp):
    """Per plating (outer shell, inner hull): breached 1/0 (NaN: the side has no such plating), and the
    time, penetration (its breach depth) and deformation energy at the breach (NaN: none)."""
    for k in range(2):
        depth = cp[CP_BREACH_OUTER] if k == 0 else cp[CP_BREACH_INNER]
        hit = not math.isnan(trk[TR_BREACH_T + k])
        out[OUT_BREACH + k] = math.nan if not math.isfinite(depth) else (1.0 if hit else 0.0)
        out[OUT_BREACH_T + k] = trk[TR_BREACH_T + k]
        out[OUT_BREACH_PEN + k] = depth if hit else math.nan
        out[OUT_BREACH_E + k] = trk[TR_BREACH_E + k]


@jit
def new_tracker():
    """A run tracker (TR_* slots) with its maxima and extents at their neutral values."""
    trk = np.zeros(N_TR)
    trk[TR_MAX_PEN] = -math.inf
    trk[TR_XMIN] = math.inf
    trk[TR_XMAX] = -math.inf
    trk[TR_ZMIN] = math.inf
    trk[TR_ZMAX] = -math.inf
    trk[TR_PEN_PREV] = -math.inf
    for k in range(2):
        trk[TR_BREACH_T + k] = math.nan
        trk[TR_BREACH_E + k] = math.nan
    return trk


@jit
def contact_scratch(sa, bw, nu):
    """The contact scratch of one case (CS_* slots), with a table bow's front table copied behind them
    from CS_TABLE (its block of the bow table, ``collsim.kernels.fronts``) and, behind the table, the
    column range of each of the crush grid's ``nu`` rows that can be in contact
    (``fronts.table_footprint``, from ``fronts.rows_offset``) and the footprint's node scratch
    (``fronts.FOOTPRINT_NODES``)."""
    if sa[SH_BOW_SHAPE] != BOW_TABLE:
        return np.zeros(N_CS)
    o = int(sa[SH_BOW_TAB])
    n = table_size(bw, o)
    cs = np.zeros(N_CS + n + 2 * nu + FOOTPRINT_NODES)
    cs[N_CS:N_CS + n] = bw[o:o + n]
    return cs


@jit
def simulate_case(sa, sb, cp, osc, mem, ss, bw, out, path, ts):
    """Simulate one case; fill ``out`` (N_OUT), ``path`` (PATH_N × 2) and up to ``ts.shape[0]``
    rows of ``ts`` (N_TS columns; pass a 0-row array for none).  ``osc`` is the oscillator table
    the ships' SH_OSC_* slots point into, ``mem`` the retardation tables of their SH_MEM_* slots
    (radiation = "memory", convolution) and ``ss`` the state-space memory blocks of their SH_SS_*
    slots (radiation = "memory", state space), ``bw`` the bow table a table bow's SH_BOW_TAB points
    into (``collsim.kernels.fronts``).  Returns the status code.  All scratch is allocated here, once
    per case."""
    n_max = int(cp[CP_N_STEPS])
    n_state = state_offsets(sa, sb)[4]
    y = np.zeros(n_state)
    stages = (np.zeros((N_STAGES, n_state)), np.zeros(n_state), np.zeros(n_state))
    gg = np.zeros(N_GRID)
    initial_state(sa, sb, cp, y)
    nu, nw = grid_geometry(sa, sb, cp, gg)
    grid = np.empty((nu, nw, N_GRID_FIELDS))     # the crush history: its rows set up as contact first reaches them
    cs = contact_scratch(sa, bw, nu)
    ws = (gg, grid, np.zeros(N_HELD), np.zeros(N_DIAG), np.zeros((N_ROT, 3, 3)), cs, np.zeros(N_WK))
    case = (sa, sb, cp, osc, ss)
    hist = np.empty((n_max + 1, 4))
    vh = np.zeros((2, N_DOF, n_max + 1))          # velocity history for the radiation memory
    trk = new_tracker()
    ke_a0, ke_b0, _, _ = energies(y, sa, sb, osc)
    trk[TR_E0] = ke_a0 + ke_b0
    status, t, n_done = integrate(y, np.zeros(n_state), stages, case, mem, vh, ws, trk, hist, ts)
    status = write_energies(out, y, case, trk, status)
    out[OUT_CRUSHED_VOLUME] = crushed_volume(gg, grid)
    member_energies(gg, grid, cp, cs, out)
    write_breach(out, trk, cp)
    write_damage(out, path, trk, hist, cp[CP_DT])
    out[OUT_END_TIME] = t
    out[OUT_N_STEPS] = n_done
    out[OUT_TS_ROWS] = trk[TR_TS_ROWS]
    return status
