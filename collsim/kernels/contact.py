"""Contact between A's rigid bulb and B's crushable side (docs/model.md §4).

Geometry
--------
Bulb: elliptical paraboloid in A's body frame, g(q) = (q_x − x_t) + c[(q_y/a)² + ((q_z − z_t)/b)²],
solid where g ≤ 0, usable to the axial depth ``length`` behind the tip (x_t, 0, z_t).
Side: the plane y_B = +B_B/2 of B's body frame, foam on its inner side, from keel to deck.

Integration elements and crush history (the design choice of collsim)
--------------------------------------------------------------------
The contact surface is integrated over a grid of *columns fixed in B's frame*, parallel to the
bulb's axis at t = 0 (``d0``) and laid out on the plane normal to it::

         e2 (up)
          ^        column (u, w): the line  p(s) = o + u·e1 + w·e2 + s·d0   (B frame)
          |  +--+--+--+--+
          |  |  |##|##|  |      ## = columns under the bulb's current footprint
          |  +--+--+--+--+           (a paraboloid visits the bounding box of its immersed cap,
          |  |##|##|##|##|            a table bow each row's range: ``fronts.table_footprint``)
          +-----------------> e1        grid[i, j, GR_DEPTH] = deepest depth (normal to the side) that the
                                        bulb's front face ever reached in column (i, j);
                                        grid[i, j, GR_SECTION] = the part of the column's section crushed
                                        (< 1 only where a table bow's deck or lowest line crossed
                                        it: ``lid_load``)

Each column meets the bulb's front face once (it is a graph over the plane normal to its axis, as
long as the relative rotation of the ships stays well below the paraboloid's rim slope); the face
point, its outward normal G = ∇g and the exact vector area S = G·Δu·Δw/(G·d) follow in closed
form from a quadratic.  ``grid`` is the crush history: foam in a column is crushed down to the
recorded depth, so a sliding bulb leaves a groove that offers no resistance, re-indenting a crater
costs nothing until its earlier depth is exceeded, and parts of the surface unload while others
load.  Because the columns follow the initial bulb axis, oblique (axial) indentation crushes the
flanks as well as the front (oracle 2), which a height field normal to the side could not.

Tractions on an element whose face point lies at depth δ with recorded depth D:

- δ ≥ D (loading into virgin foam): normal traction σ_c along −n;
- δ < D (unloading, elastic springback): σ_c·max(0, 1 − (D − δ)/springback), zero if
  springback = 0 (rigid–plastic);
- times the element's coverage of the side plane: the part of the element where the face's depth,
  taken as its quadratic over the element, is positive (:func:`coverage`; the force is continuous as
  elements enter and leave the foam);
- Coulomb friction μ·σ opposite the relative sliding velocity in the element plane: on the
  crushing part of an element, the bulb's velocity relative to B's rigid hull (the crushed foam
  stays put); on the springing-back part, the velocity relative to the recovering material point,
  which moves along the undeformed side's normal and follows the bulb's face (Tabri's unloading
  rule: a straight withdrawal along the normal rubs nothing).  Both
  regularised as v_t/max(|v_t|, v_reg) with v_reg = μ·N·Δt·w_t (N the normal-force sum, w_t the
  tangential mobility of the relative motion at the contact): below v_reg the friction force is
  exactly the one that stops the relative sliding within one step (stiction), above it full
  Coulomb sliding.  This is the documented regularisation docs/model.md allows in place of Tabri's
  acceleration-direction rule; it has no chatter with a force held over the step.

The wrench on A is Σ f_k and Σ q_k × f_k about A's COG; B gets the opposite force and its moment
about B's COG, each in its own body frame.

Structure (one evaluation)::

    contact_eval
      contact_frame      pose of the grid and the side in A's frame, the deepest bulb point, the
                         girder's deflection there, the relative velocity field   → scratch CS_*
      immersed_radius    section radius r* where the bulb leaves the side plane (none: no contact)
      footprint_box      the columns that can be in contact
      integrate_footprint  per column: face_point (where the bulb's front meets the column),
                         coverage, crater_state (at the front, springing back, or neither: done),
                         crushing_coverage, advancing_fraction, traction_parts, friction, accumulate
      write_contact      wrenches on both ships (held slots) and diagnostics (CD_*)

A new bow shape replaces face_point and the deepest-point/immersed-radius closed forms; a side model
gives traction_parts its crushing coverage (crushing_coverage: a layered side's mean pressure over the element,
``collsim.kernels.sides``) and its springback pressure.
"""

import math

import numba

from ._jit import borrow, jit
from .complementary import mode_shape
from .sides import (covered_length, family_lines, cumulative_pressure, has_members, layer_p, layer_pressure, layer_volumes, mean_pressure,
                    member_density, rupture_begin, rupture_end)
from .fronts import (FOOTPRINT_NODES, edge_fraction, face_point_table, grid_box, rows_offset, table_deepest, table_footprint,
                     table_heights)
from .layout import (BOW_TABLE, CD_SKIPPED, GG_ROW_HI, GG_ROW_LO, CP_COLUMN_SKIP, CS_SKIP_BEND, CS_SKIP_DM, CS_SKIP_DW, CS_SKIP_M, CS_SKIP_N,
                     CS_SKIP_R, CS_SKIP_TIP, CS_SKIP_W, CS_SKIPPED, CS_MEMBER_E,
                     GR_DEPTH, GR_SECTION, GR_SKIP, GR_SKIP_R, BT_XREF, CS_BEYOND, CS_DOFF, CS_TABLE, CS_PEN, SH_BOW_SHAPE, N_DOF, G_X, G_Y, G_Z, G_K, G_M, G_N, S_P, S_Q, S_R, S_U, S_V, S_W, S_Y, S_Z, BEAM_P, BEAM_PD, CD_ACTIVE, CD_DX_MAX, CD_DX_MIN, CD_DZ_MAX, CD_DZ_MIN, CD_FN, CD_FT, CD_FX,
                     CD_GRID_OUT, CD_MX, CD_NSUM, CD_OVERRUN, CD_PEN, CD_QX, CD_TIP_X, CD_TIP_Y, CD_TIP_Z, CD_VISITED,
                     CD_VN, CP_BREACH_OUTER, CP_DT, CP_STR_Q, CP_STR_S, CP_STR_Z, CP_WEB_Q, CP_WEB_S, CP_WEB_X, CP_LAYERS, CP_MEMBER_W, CP_MIDPOINT_CONTACT, CP_MU,
                     CS_LAYER_TMP, CS_LAYER_V0, MAX_LAYERS, CP_SIGMA, CP_SPEED, CP_SPRINGBACK, CS_ACTIVE, CS_ALPHA, CS_CF, CS_CM,
                     CS_COSA, CS_D0, CS_DA, CS_RUPTURED, CS_DEPTH_O, CS_DN, CS_E1, CS_E2, CS_F, CS_FF, CS_FM, CS_M, CS_NA,
                     CS_NCX, CS_H11, CS_H22, CS_IA2, CS_IB2, CS_NE1, CS_NE2, CS_NSUM, CS_OB, CS_Q0, CS_QM, CS_RABT, CS_RHO, CS_RM, CS_T, CS_U0,
                     CS_VB, CS_W, CS_XMAX, CS_XMIN, CS_ZMAX, CS_ZMIN, GG_D0, GG_DU, GG_DW, GG_NU, GG_E1, GG_E2, GG_N,
                     GG_O, GG_PHI_C, GG_PLANE, GG_U0, GG_W0, GG_Z_DECK, GG_Z_KEEL, HF_CONTACT_A,
                     HF_CONTACT_B, HF_CRUSH_A, HF_CRUSH_B, HF_FRICTION_A, HF_FRICTION_B, HF_VREG, R_A, R_B, R_BA,
                     SH_BEAM_L, SH_BEAM_ON, SH_BEAM_X0, SH_BOW_A, SH_BOW_B, SH_BOW_C, SH_BOW_LEN, SH_KG, SH_LCG,
                     SH_MINV, SH_TIP_X, SH_TIP_Z, ST_A, ST_B)
from .rigid_body import ship_rotation

#: crush-history value of a column the bulb never reached
VIRGIN = -1.0e300
#: floor of nA·n (side normal · element normal) in the springback friction direction: elements whose
#: face is within about 80° of parallel to the side normal take the recovering material's sliding
#: with at most this obliquity
NA_DOT_N_MIN = 0.2


@jit
def relative_pose(y, RA, RB, RBA, t):
    """RBA = R_Bᵀ·R_A (A body → B body) and t = A's COG in B's frame."""
    ship_rotation(y, ST_A, RA)
    ship_rotation(y, ST_B, RB)
    for i in range(3):
        for j in range(3):
            RBA[i, j] = RB[0, i] * RA[0, j] + RB[1, i] * RA[1, j] + RB[2, i] * RA[2, j]
    d0 = y[ST_A] - y[ST_B]
    d1 = y[ST_A + S_Y] - y[ST_B + S_Y]
    d2 = y[ST_A + S_Z] - y[ST_B + S_Z]
    for i in range(3):
        t[i] = RB[0, i] * d0 + RB[1, i] * d1 + RB[2, i] * d2


@jit
def deepest_point(sa, cs):
    """The bulb's deepest point along the side normal nA (A frame): on the section of normalised radius
    r the depth is D(r) = D0 − n_x c r² + ρ r, deepest at r_m = ρ/(2 n_x c) (clamped to the usable
    rim).  Writes CS_RHO, CS_NCX, CS_RM and CS_QM."""
    a, b, c, zt = sa[SH_BOW_A], sa[SH_BOW_B], sa[SH_BOW_C], sa[SH_TIP_Z]
    nx, ny, nz = cs[CS_NA], cs[CS_NA + 1], cs[CS_NA + 2]
    rho = math.sqrt((ny * a) ** 2 + (nz * b) ** 2)
    rrim = math.sqrt(sa[SH_BOW_LEN] / c)
    ncx = nx * c
    if ncx > 1e-12:
        rm = min(rho / (2.0 * ncx), rrim)
    else:
        rm = rrim
    if rho > 0.0:
        cs[CS_QM + 1] = a * rm * (ny * a) / rho
        cs[CS_QM + 2] = zt + b * rm * (nz * b) / rho
    else:
        cs[CS_QM + 1] = 0.0
        cs[CS_QM + 2] = zt
    cs[CS_QM] = sa[SH_TIP_X] - c * rm * rm
    cs[CS_RHO] = rho
    cs[CS_NCX] = ncx
    cs[CS_RM] = rm
    return 0.0          # the paraboloid's penetration follows in closed form (write_contact)


@jit
def contact_frame(y, sa, sb, gg, Rs, cs):
    """Everything of one evaluation that does not depend on the column: the grid vectors, column
    direction and side normal in A's frame (q = R_BAᵀ(p − t)), the deepest bulb point, the girder's
    deflection there (it moves the side and its foam by φ(x_c)·p along B's y: a sliding bulb moves
    along the girder, so φ is taken at the current contact point), the side plane's depths, and the
    relative velocity field of the bulb w.r.t. B's material, v(q) = U0 + W × q (A frame)."""
    RBA = Rs[R_BA]
    relative_pose(y, Rs[R_A], Rs[R_B], RBA, cs[CS_T:CS_T + 3])
    t0, t1, t2 = cs[CS_T], cs[CS_T + 1], cs[CS_T + 2]
    ox, oy, oz = gg[GG_O], gg[GG_O + 1], gg[GG_O + 2]
    for i in range(3):
        cs[CS_Q0 + i] = RBA[0, i] * (ox - t0) + RBA[1, i] * (oy - t1) + RBA[2, i] * (oz - t2)
        cs[CS_E1 + i] = RBA[0, i] * gg[GG_E1] + RBA[1, i] * gg[GG_E1 + 1] + RBA[2, i] * gg[GG_E1 + 2]
        cs[CS_E2 + i] = RBA[0, i] * gg[GG_E2] + RBA[1, i] * gg[GG_E2 + 1] + RBA[2, i] * gg[GG_E2 + 2]
        cs[CS_DA + i] = RBA[0, i] * gg[GG_D0] + RBA[1, i] * gg[GG_D0 + 1] + RBA[2, i] * gg[GG_D0 + 2]
        cs[CS_NA + i] = RBA[0, i] * gg[GG_N] + RBA[1, i] * gg[GG_N + 1] + RBA[2, i] * gg[GG_N + 2]
        cs[CS_RABT + i] = RBA[0, i] * t0 + RBA[1, i] * t1 + RBA[2, i] * t2
    Nx, Ny, Nz = gg[GG_N], gg[GG_N + 1], gg[GG_N + 2]
    table = sa[SH_BOW_SHAPE] == BOW_TABLE
    phi_max = table_deepest(cs, CS_TABLE, cs) if table else deepest_point(sa, cs)
    if sb[SH_BEAM_ON] > 0.5:
        xcb = RBA[0, 0] * cs[CS_QM] + RBA[0, 1] * cs[CS_QM + 1] + RBA[0, 2] * cs[CS_QM + 2] + t0
        gg[GG_PHI_C] = mode_shape(xcb + sb[SH_BEAM_X0], sb[SH_BEAM_L])
    bend_w = gg[GG_PHI_C] * y[BEAM_P]
    bend_v = gg[GG_PHI_C] * y[BEAM_PD]
    plane = gg[GG_PLANE] + bend_w
    d_off = Nx * t0 + Ny * t1 + Nz * t2 + plane          # depth(q) = nA·q + d_off
    cs[CS_DOFF] = d_off
    cs[CS_PEN] = phi_max + d_off
    cs[CS_NE1] = Nx * gg[GG_E1] + Ny * gg[GG_E1 + 1] + Nz * gg[GG_E1 + 2]
    cs[CS_NE2] = Nx * gg[GG_E2] + Ny * gg[GG_E2 + 1] + Nz * gg[GG_E2 + 2]
    cs[CS_COSA] = Nx * gg[GG_D0] + Ny * gg[GG_D0 + 1] + Nz * gg[GG_D0 + 2]
    cs[CS_DEPTH_O] = Nx * ox + Ny * oy + Nz * oz + plane
    cs[CS_D0] = cs[CS_NA] * sa[SH_TIP_X] + cs[CS_NA + 2] * sa[SH_TIP_Z] + d_off
    if not table:
        dA1, dA2 = cs[CS_DA + 1], cs[CS_DA + 2]
        a, b, c = sa[SH_BOW_A], sa[SH_BOW_B], sa[SH_BOW_C]
        ia2 = 1.0 / (a * a)
        ib2 = 1.0 / (b * b)
        cs[CS_IA2] = ia2
        cs[CS_IB2] = ib2
        cs[CS_H11] = 2.0 * c * ia2
        cs[CS_H22] = 2.0 * c * ib2
        cs[CS_ALPHA] = c * (dA1 * dA1 * ia2 + dA2 * dA2 * ib2)
    for i in range(3):
        cs[CS_VB + i] = RBA[0, i] * y[ST_B + S_U] + RBA[1, i] * y[ST_B + S_V] + RBA[2, i] * y[ST_B + S_W]
        cs[CS_OB + i] = RBA[0, i] * y[ST_B + S_P] + RBA[1, i] * y[ST_B + S_Q] + RBA[2, i] * y[ST_B + S_R]
    VB, OB, RABt = cs[CS_VB:CS_VB + 3], cs[CS_OB:CS_OB + 3], cs[CS_RABT:CS_RABT + 3]
    cs[CS_U0] = y[ST_A + S_U] - VB[0] - (OB[1] * RABt[2] - OB[2] * RABt[1]) - bend_v * RBA[1, 0]
    cs[CS_U0 + 1] = y[ST_A + S_V] - VB[1] - (OB[2] * RABt[0] - OB[0] * RABt[2]) - bend_v * RBA[1, 1]
    cs[CS_U0 + 2] = y[ST_A + S_W] - VB[2] - (OB[0] * RABt[1] - OB[1] * RABt[0]) - bend_v * RBA[1, 2]
    for i in range(3):
        cs[CS_W + i] = y[ST_A + S_P + i] - OB[i]


@jit(inline="always")
def load_frame(sa, sb, cp, gg, cs):
    """Everything the column loop reads, as one tuple of scalars: the loop's helpers then take no
    arrays (array arguments cost reference counting per call)."""
    return (cs[CS_Q0], cs[CS_Q0 + 1], cs[CS_Q0 + 2], cs[CS_E1], cs[CS_E1 + 1], cs[CS_E1 + 2],
            cs[CS_E2], cs[CS_E2 + 1], cs[CS_E2 + 2], cs[CS_DA], cs[CS_DA + 1], cs[CS_DA + 2],
            cs[CS_NA], cs[CS_NA + 1], cs[CS_NA + 2], cs[CS_U0], cs[CS_U0 + 1], cs[CS_U0 + 2],
            cs[CS_W], cs[CS_W + 1], cs[CS_W + 2], cs[CS_DEPTH_O], cs[CS_NE1], cs[CS_NE2], cs[CS_COSA],
            cs[CS_ALPHA], cs[CS_IA2], cs[CS_IB2], cs[CS_H11], cs[CS_H22],
            sa[SH_BOW_C], sa[SH_TIP_X], sa[SH_TIP_Z], sa[SH_BOW_LEN],
            gg[GG_DU], gg[GG_DW], gg[GG_U0], gg[GG_W0], gg[GG_O], gg[GG_O + 2], gg[GG_E1], gg[GG_E1 + 2],
            gg[GG_E2], gg[GG_E2 + 2], gg[GG_D0], gg[GG_D0 + 2], gg[GG_Z_KEEL], gg[GG_Z_DECK],
            cp[CP_SIGMA], cp[CP_MU], cp[CP_SPRINGBACK], sb[SH_LCG], sb[SH_KG], int(sa[SH_BOW_SHAPE]), CS_TABLE)


@jit
def immersed_radius(sa, cs):
    """Largest root r* of D(r) = 0, clamped to the usable rim; −1 if the bulb is clear of the plane."""
    rho, ncx, d0 = cs[CS_RHO], cs[CS_NCX], cs[CS_D0]
    disc0 = rho * rho + 4.0 * ncx * d0
    if ncx > 1e-12 and disc0 > 0.0:
        return min((rho + math.sqrt(disc0)) / (2.0 * ncx), math.sqrt(sa[SH_BOW_LEN] / sa[SH_BOW_C]))
    return -1.0


@jit
def footprint_box(sa, gg, RBA, cs, rstar):
    """Columns (i0:i1, j0:j1) that can be in contact, clipped to the grid (``grid_out`` if it had to be).

    The bulb's point of normalised section coordinates (η, ζ) lies at the depth
    D0 − n_x c (η² + ζ²) + a n_y η + b n_z ζ below the side plane: the immersed part of the bulb is the
    disc of centre (a n_y, b n_z)/(2 n_x c) and radius √(ρ² + 4 n_x c D0)/(2 n_x c) in those
    coordinates (its outer edge is r*).  The box bounds its projection along the columns: the disc's
    centre line over the x range the disc's points span, widened by its radius along e1 and e2.  Where
    r* reaches the usable rim, the box of the whole section of radius r* (the bulb's cylinder)."""
    a, b, c, xt, zt = sa[SH_BOW_A], sa[SH_BOW_B], sa[SH_BOW_C], sa[SH_TIP_X], sa[SH_TIP_Z]
    e1x, e1y, e1z = gg[GG_E1], gg[GG_E1 + 1], gg[GG_E1 + 2]
    e2x, e2y, e2z = gg[GG_E2], gg[GG_E2 + 1], gg[GG_E2 + 2]
    ox, oy, oz = gg[GG_O], gg[GG_O + 1], gg[GG_O + 2]
    t0, t1, t2 = cs[CS_T], cs[CS_T + 1], cs[CS_T + 2]
    ncx = cs[CS_NCX]
    rrim = math.sqrt(sa[SH_BOW_LEN] / c)
    yc = 0.0
    zc = zt
    rad = rstar
    r_in = 0.0
    if rstar < rrim:                                 # the immersed disc lies within the usable rim
        rad = math.sqrt(max(cs[CS_RHO] * cs[CS_RHO] + 4.0 * ncx * cs[CS_D0], 0.0)) / (2.0 * ncx)
        eta = a * cs[CS_NA + 1] / (2.0 * ncx)
        zeta = b * cs[CS_NA + 2] / (2.0 * ncx)
        yc = a * eta
        zc = zt + b * zeta
        r_in = max(math.sqrt(eta * eta + zeta * zeta) - rad, 0.0)
    ucs0 = 0.0
    ucs1 = 0.0
    wcs0 = 0.0
    wcs1 = 0.0
    for k in range(2):
        qx_ = xt - c * (rstar * rstar if k == 1 else r_in * r_in)
        px_ = RBA[0, 0] * qx_ + RBA[0, 1] * yc + RBA[0, 2] * zc + t0 - ox
        py_ = RBA[1, 0] * qx_ + RBA[1, 1] * yc + RBA[1, 2] * zc + t1 - oy
        pz_ = RBA[2, 0] * qx_ + RBA[2, 1] * yc + RBA[2, 2] * zc + t2 - oz
        uu = e1x * px_ + e1y * py_ + e1z * pz_
        ww = e2x * px_ + e2y * py_ + e2z * pz_
        if k == 0:
            ucs0 = uu
            wcs0 = ww
        else:
            ucs1 = uu
            wcs1 = ww
    a1u = e1x * RBA[0, 1] + e1y * RBA[1, 1] + e1z * RBA[2, 1]
    a2u = e1x * RBA[0, 2] + e1y * RBA[1, 2] + e1z * RBA[2, 2]
    a1w = e2x * RBA[0, 1] + e2y * RBA[1, 1] + e2z * RBA[2, 1]
    a2w = e2x * RBA[0, 2] + e2y * RBA[1, 2] + e2z * RBA[2, 2]
    hu = rad * math.sqrt((a * a1u) ** 2 + (b * a2u) ** 2)
    hw = rad * math.sqrt((a * a1w) ** 2 + (b * a2w) ** 2)
    return grid_box(gg, min(ucs0, ucs1) - hu, max(ucs0, ucs1) + hu, min(wcs0, wcs1) - hw, max(wcs0, wcs1) + hw)


@jit(inline="always")
def face_point(fr, uc, wc):
    """Where column (u, w) meets the bulb's front face g = 0 (the quadratic along the column in closed
    form).  Returns (found, s, sqrt(disc) = G·d, qx, qy, qz − z_t): s the distance along the column
    from the grid plane, q the face point in A's frame.  ``fr``: :func:`load_frame`."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    X = q0x + uc * e10 + wc * e20 - xt
    Y = q0y + uc * e11 + wc * e21
    Z = q0z + uc * e12 + wc * e22 - zt
    beta = da0 + 2.0 * c * (Y * da1 * ia2 + Z * da2 * ib2)
    gamma = X + c * (Y * Y * ia2 + Z * Z * ib2)
    disc = beta * beta - 4.0 * alpha * gamma
    if disc <= 0.0:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0
    sq = math.sqrt(disc)
    if beta > 0.0:
        s = -2.0 * gamma / (beta + sq)
    elif alpha > 0.0:
        s = (-beta + sq) / (2.0 * alpha)
    else:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0
    return True, s, sq, X + xt + s * da0, Y + s * da1, Z + s * da2


@jit(inline="always")
def coverage(fr, depth, sq, Gy, Gz, hyy, hyz, hzz, gss, table):
    """Fraction of the element below the side plane: the face's depth over the cell as its quadratic
    (:func:`curved_coverage` where the cell straddles the plane).  G = (1, G_y, G_z) is the front's gradient, H (h_yy, h_yz,
    h_zz) its Hessian and gss = dᵀHd.  Returns (cov, s_u, s_w, s_uu, s_ww, dm, ε, e_c): the face's slope
    and curvature along the column per unit u and w, then the cell-mean depth, the depth range ε and
    the depth's curvature term e_c (the cell lies wholly on one side of the plane where |depth| ≥ ε/2 + e_c)."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    isq = 1.0 / sq                                   # one division for the five below
    su = -(e10 + Gy * e11 + Gz * e12) * isq
    sw = -(e20 + Gy * e21 + Gz * e22) * isq
    pu = ne1 + cosa * su                             # the depth's slope over the cell per unit u, w
    pw = ne2 + cosa * sw
    eps = abs(pu) * du + abs(pw) * dw
    # curvature of the face along u and w: s_uu = −(g_uu + 2 g_us s_u + g_ss s_u²)/g_s
    guu = hyy * e11 * e11 + hzz * e12 * e12
    gww = hyy * e21 * e21 + hzz * e22 * e22
    gus = hyy * e11 * da1 + hzz * e12 * da2
    gws = hyy * e21 * da1 + hzz * e22 * da2
    if table:                                        # the paraboloid's Hessian is diagonal
        guu += 2.0 * hyz * e11 * e12
        gww += 2.0 * hyz * e21 * e22
        gus += hyz * (e11 * da2 + e12 * da1)
        gws += hyz * (e21 * da2 + e22 * da1)
    suu = -(guu + 2.0 * gus * su + gss * su * su) * isq
    sww = -(gww + 2.0 * gws * sw + gss * sw * sw) * isq
    dm = depth + cosa * (suu * du * du + sww * dw * dw) / 24.0
    # the depth's curvature over the cell: how far the face departs from its tangent plane at a corner
    guw = hyy * e11 * e21 + hzz * e12 * e22
    if table:
        guw += hyz * (e11 * e22 + e12 * e21)
    suw = -(guw + gus * sw + gws * su + gss * su * sw) * isq
    cuu = cosa * suu
    cuw = cosa * suw
    cww = cosa * sww
    ec = 0.125 * (abs(cuu) * du * du + 2.0 * abs(cuw) * du * dw + abs(cww) * dw * dw)
    if abs(depth) >= 0.5 * eps + ec:                 # the whole cell on one side of the plane
        cov = 1.0 if depth > 0.0 else 0.0
    else:
        cov = curved_coverage(depth, pu, pw, cuu, cuw, cww, du, dw)
    return cov, su, sw, suu, sww, dm, eps, ec


#: rows per cell in :func:`curved_coverage`
COVERAGE_ROWS = 6


@jit(inline="always")
def curved_coverage(depth, pu, pw, cuu, cuw, cww, du, dw):
    """Fraction of a cell below the side plane, the face's depth over the cell taken as its quadratic
    depth + p·x + ½ xᵀC x (x from the cell's centre): exact along the direction in which the depth
    varies more, on COVERAGE_ROWS rows across it (midpoint rule), and exact outright where the covered part is an ellipse inside the cell (the
    bulb's apex in a cell: its slope vanishes there, and rows would miss a patch smaller than a row)."""
    hu = 0.5 * du
    hw = 0.5 * dw
    det = cuu * cww - cuw * cuw
    if cuu < 0.0 and det > 0.0:                      # elliptic: the covered set is bounded
        xs = (cuw * pw - cww * pu) / det             # the apex x* = −C⁻¹p
        ys = (cuw * pu - cuu * pw) / det
        dmax = depth + 0.5 * (pu * xs + pw * ys)
        if dmax <= 0.0:
            return 0.0
        rx = math.sqrt(-2.0 * dmax * cww / det)      # the ellipse's half extents
        ry = math.sqrt(-2.0 * dmax * cuu / det)
        if abs(xs) + rx <= hu and abs(ys) + ry <= hw:
            return 2.0 * math.pi * dmax / math.sqrt(det) / (du * dw)
    if abs(pw) * dw + 0.25 * abs(cww) * dw * dw > abs(pu) * du + 0.25 * abs(cuu) * du * du:
        # exact along w: the same rows with u and w exchanged (C's cross term is symmetric)
        pu, pw, cuu, cww, du, dw, hu, hw = pw, pu, cww, cuu, dw, du, hw, hu
    hr = dw / COVERAGE_ROWS
    tot = 0.0
    for m in range(COVERAGE_ROWS):
        y = (m + 0.5) * hr - hw
        tot += covered_length(0.5 * cuu, pu + cuw * y, depth + pw * y + 0.5 * cww * y * y, hu)
    return tot / (COVERAGE_ROWS * du)


@jit(inline="always")
def advancing_fraction(fr, su, sw, inx, iny, inz, vn, vtx, vty, vtz, hyy, hyz, hzz, table):
    """Part of the cell that advances into the foam (v·n > 0), v·n taken linear over the cell:
    d(v·n)/du = (W × q_u)·n + v_t·(H q_u)/|G|, q_u = E1 + s_u d, H the front's Hessian."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    qux = e10 + su * da0
    quy = e11 + su * da1
    quz = e12 + su * da2
    qwx = e20 + sw * da0
    qwy = e21 + sw * da1
    qwz = e22 + sw * da2
    hu = vty * hyy * quy + vtz * hzz * quz           # v_t·(H q_u)
    hw = vty * hyy * qwy + vtz * hzz * qwz
    if table:                                        # the paraboloid's Hessian is diagonal
        hu += hyz * (vty * quz + vtz * quy)
        hw += hyz * (vty * qwz + vtz * qwy)
    dvu = ((wy * quz - wz * quy) * inx + (wz * qux - wx * quz) * iny + (wx * quy - wy * qux) * inz
           + hu * inx)                               # inx = 1/|G|
    dvw = ((wy * qwz - wz * qwy) * inx + (wz * qwx - wx * qwz) * iny + (wx * qwy - wy * qwx) * inz
           + hw * inx)
    epsv = abs(dvu) * du + abs(dvw) * dw
    if epsv > 0.0:
        return min(max(0.5 + vn / epsv, 0.0), 1.0)
    return 1.0 if vn >= 0.0 else 0.0


@jit(inline="always")
def crater_state(fr, gap, suu, sww):
    """(front, elastic) of an element ``gap`` behind its column's recorded depth.  "At the front":
    depth >= recorded depth, or behind it by no more than a cell whose centre has just passed the
    crest of the face (the depth deficit of a curved face half a cell past its crest, ⅛·|δ''|·Δ²) —
    a test :func:`element_load` narrows to an element whose face recedes (v·n ≤ 0), the crest
    having passed it; one that comes back into its crater is met by the springback alone until it
    passes its record; elastic = max(0, 1 − gap/springback), the part of the springback still
    pressing."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    if springback > 0.0:
        elastic = max(0.0, 1.0 - max(gap, 0.0) / springback)
    else:
        elastic = 0.0
    return gap <= crest_allowance(fr, suu, sww), elastic


@jit(inline="always")
def crest_allowance(fr, suu, sww):
    """⅛·|δ''|·Δ²: the depth deficit of a curved face half a cell past its crest, how far behind its
    column's recorded depth an element still counts as at the front (:func:`crater_state`)."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    return 0.125 * abs(cosa) * (abs(suu) * du * du + abs(sww) * dw * dw)


@jit(inline="always")
def traction_parts(cov, cov_load, el, adv, front, elastic):
    """The side's answer at one element, as fractions of σ_c (CP_SIGMA): the part that crushes (the
    advancing part at the crushing front, at the coverage ``cov_load`` — a layered side's mean pressure
    over the element / σ_c, a homogeneous side's ``cov``) and the part that springs back elastically,
    cov·el·elastic (``el``: the pressure of the layer the column was crushed to / σ_c, 1 for a
    homogeneous side; ``front`` and ``elastic``: :func:`crater_state`).  Returns (m_crush, m_el)."""
    if front:
        return cov_load * adv, cov * el * (1.0 - adv) * elastic
    return 0.0, cov * el * elastic


@jit(inline="always")
def friction(fr, vreg, m_crush, m_el, smag, vx, vy, vz, vn, inx, iny, inz):
    """Friction force on the element (A frame).  Where foam is crushed the bulb slides on the fixed
    crushed material (v_t); where the foam springs back, the material point recovers along the
    undeformed side's normal nA and follows the bulb's face, so the sliding is v − λ·nA with
    λ = (v·n)/(nA·n) (a straight withdrawal along nA rubs nothing; nA·n floored for grazing
    elements).  Both regularised by v_reg (stiction)."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    vtx = vx - vn * inx
    vty = vy - vn * iny
    vtz = vz - vn * inz
    fk = 0.0
    if m_crush > 0.0:
        vtm = math.sqrt(vtx * vtx + vty * vty + vtz * vtz)
        fk = -mu * sigma * m_crush * smag / max(vtm, vreg)
    ftx = fk * vtx
    fty = fk * vty
    ftz = fk * vtz
    if m_el > 0.0:
        lam = vn / max(nx * inx + ny * iny + nz * inz, NA_DOT_N_MIN)
        rx_ = vx - lam * nx
        ry_ = vy - lam * ny
        rz_ = vz - lam * nz
        rn = rx_ * inx + ry_ * iny + rz_ * inz
        rx_ -= rn * inx
        ry_ -= rn * iny
        rz_ -= rn * inz
        vrm = math.sqrt(rx_ * rx_ + ry_ * ry_ + rz_ * rz_)
        fe = -mu * sigma * m_el * smag / max(vrm, vreg)
        ftx += fe * rx_
        fty += fe * ry_
        ftz += fe * rz_
    return ftx, fty, ftz


#: what column_traction returns for a column without a loaded element
NO_ELEMENT = (False, False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, math.inf, -math.inf,
              math.inf, -math.inf, 0.0, 0.0, 0.0, 0.0)


@jit(inline="always")
def front_point(fr, bw, uc, wc, table):
    """Where column (u, w) meets the bow's front, for either shape: (found, s, G·d, qx, qy, qz − z_t,
    G_y, G_z, h_yy, h_yz, h_zz, dᵀHd, margin, edge, dz_lo, dz_hi), G = (1, G_y, G_z) the gradient of
    the front's g = x − x_ref + F(y, z) and H its (y, z) Hessian; margin < 0 beyond the described
    bow; edge the part of the element within a table's heights
    (:func:`collsim.kernels.fronts.edge_fraction`), dz_lo, dz_hi how far below and above the face
    point those heights end (±inf for the paraboloid)."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    if table:
        X0 = q0x + uc * e10 + wc * e20
        found, s, gd, qy, qz, Fy, Fz, Fyy, Fyz, Fzz, margin = face_point_table(
            bw, tab, X0 - bw[tab + BT_XREF], q0y + uc * e11 + wc * e21, q0z + uc * e12 + wc * e22, da0, da1, da2)
        gss = Fyy * da1 * da1 + 2.0 * Fyz * da1 * da2 + Fzz * da2 * da2
        edge = edge_fraction(bw, tab, qz, abs(e12) * du + abs(e22) * dw)
        z0, z1 = table_heights(bw, tab)
        return found, s, gd, X0 + s * da0, qy, qz - zt, Fy, Fz, Fyy, Fyz, Fzz, gss, margin, edge, z0 - qz, z1 - qz
    found, s, sq, qx, qy, qzr = face_point(fr, uc, wc)
    return (found, s, sq, qx, qy, qzr, 2.0 * c * qy * ia2, 2.0 * c * qzr * ib2, h11, 0.0, h22, 2.0 * alpha,
            blen - (xt - qx), 1.0, -math.inf, math.inf)


@jit(inline="always")
def column_element(i, j, fr, bw, cp, table, layered):
    """The element of column (i, j): where the bow's front meets the column and how much of the cell
    lies below the side plane.  Returns (found, depth, cov, s, sq, qx, qy, qz − z_t, pz, s_u, s_w,
    s_uu, s_ww, G_y, G_z, h_yy, h_yz, h_zz, dz_lo, dz_hi, dm, ε, edge, e_c) (dz_lo, dz_hi, edge:
    :func:`front_point`; dm, ε, e_c: the element's mean depth, depth range and the depth's curvature
    term over the cell, :func:`coverage`; cov is
    the covered fraction of the whole cell, a table's ``edge`` not applied); ``found`` is False
    without a face on the described bow between keel and deck, and then cov is −1 if the front
    beyond the described bow is in the side."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    uc = u0 + (i + 0.5) * du
    wc = w0 + (j + 0.5) * dw
    found, s, sq, qx, qy, qzr, Gy, Gz, hyy, hyz, hzz, gss, margin, edge, dz_lo, dz_hi = front_point(fr, bw, uc, wc, table)
    pz = goz + uc * ge1z + wc * ge2z + s * gd0z
    if not found or margin < 0.0 or edge <= 0.0 or pz < z_keel or pz > z_deck:
        # no face, beyond the described bow (a table's flags an overrun: cov −1), or above the deck /
        # below the keel (the paraboloid's overrun follows from its rim, write_contact)
        beyond = False
        if table:
            beyond = (found and margin < 0.0 and edge > 0.0 and z_keel <= pz <= z_deck
                      and depth_o + uc * ne1 + wc * ne2 + s * cosa > 0.0)
        return (False, 0.0, -1.0 if beyond else 0.0, s, sq, qx, qy, qzr, pz, 0.0, 0.0, 0.0, 0.0, Gy, Gz, hyy,
                hyz, hzz, dz_lo, dz_hi, 0.0, 0.0, 0.0, 0.0)
    depth = depth_o + uc * ne1 + wc * ne2 + s * cosa
    cov, su, sw, suu, sww, dm, eps, ec = coverage(fr, depth, sq, Gy, Gz, hyy, hyz, hzz, gss, table)
    return (True, depth, cov, s, sq, qx, qy, qzr, pz, su, sw, suu, sww, Gy, Gz, hyy, hyz, hzz, dz_lo, dz_hi, dm,
            eps, edge, ec)


@jit(inline="always")
def crushing_coverage(cp, bw, cov, dm, eps, sigma, layered, p_mem):
    """The element's crushing coverage as a fraction of σ_c (:func:`traction_parts`): a homogeneous
    side's covered fraction ``cov``; a layered side's mean pressure over the element's depth range
    [dm − ε/2, dm + ε/2] / σ_c, the first layer's share of an element straddling the side plane by
    the curved coverage as the homogeneous side's (mean_pressure spreads the depth linearly), a
    double hull's webs and stringers added (``p_mem``: their crushing pressure on the element,
    :func:`member_lines`, evaluated once by :func:`element_load`)."""
    if not layered:
        return cov
    p = mean_pressure(cp, bw, int(cp[CP_LAYERS]), dm, eps)
    if eps > 0.0:
        cov_lin = min(max(0.5 + dm / eps, 0.0), 1.0)
    else:
        cov_lin = 1.0 if dm > 0.0 else 0.0
    p += layer_p(cp, bw, 0) * (cov - cov_lin)
    p += p_mem                                        # 0 on a side without members
    return p / sigma


@jit(inline="always")
def column_x(fr, uc, wc, s):
    """x from B's midship [m] of the point s along the column at (u, w) of the grid (its face point
    at the face's s)."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    return gox + uc * ge1x + wc * ge2x + s * gd0x + lcg_b


@jit(inline="always")
def member_lines(fr, cp, wm, uc, wc, s, pz, depth, su, sw, suu, sww):
    """A double hull's webs and stringers on the element of column (u, w), its face point s along it
    at ``depth`` (``pz`` its B-frame height; s_u, s_w, s_uu, s_ww the face's slopes and curvatures
    along the column): (their crushing pressure — q × the part of their traces across the cell within
    the depths 0 … w, :func:`collsim.kernels.sides.family_lines` — and their springback pressure — q × their whole traces),
    both per the cell's section [Pa], and the webs' and the stringers' q × loaded measure [N] apart.
    The traces are those of the planes x = x_k, z = z_k of B on the face over the cell, whose points
    move by (e1 + s_u·d0)·Δu + (e2 + s_w·d0)·Δw: the part of the planes the face sweeps as it
    advances along the column."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    pu = ne1 + cosa * su
    pw = ne2 + cosa * sw
    cuu = cosa * suu
    cww = cosa * sww
    hu = 0.5 * du
    hw = 0.5 * dw
    x = column_x(fr, uc, wc, s)
    lw, tw = family_lines(cp[CP_WEB_Q], cp[CP_WEB_X], cp[CP_WEB_S], x, ge1x + su * gd0x, ge2x + sw * gd0x, hu, hw,
                          depth, pu, pw, cuu, cww, wm)
    ls, ts = family_lines(cp[CP_STR_Q], cp[CP_STR_Z], cp[CP_STR_S], pz + kg_b, ge1z + su * gd0z, ge2z + sw * gd0z, hu,
                          hw, depth, pu, pw, cuu, cww, wm)
    return (lw + ls) / (du * dw), (tw + ts) / (du * dw), lw, ls


@jit(inline="always")
def element_load(i, j, fr, vreg, dold, depth, cov, dm, eps, ec, edge, s, sq, qx, qy, qzr, pz, su, sw, suu, sww, Gy,
                 Gz, hyy, hyz, hzz, bw, cp, table, layered):
    """Tractions on a covered element whose column was crushed to ``dold`` before (an element deep in
    its crater, neither at the front nor within the springback, has none: returned before any of the
    work below).  Returns (loaded, crushing with damage, N·|S| share, the face point q (3), the
    element's force (3), its friction part (3), its crushing part (3), the extents x_lo, x_hi, z_lo,
    z_hi (B frame) of its crushed part (:func:`crushed_extent`), the crushing fraction, the face
    point's height above B's keel)."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    front, elastic = crater_state(fr, dold - depth, suu, sww)
    if not front and elastic == 0.0:
        return NO_ELEMENT
    uc = u0 + (i + 0.5) * du                          # the column's centre in the grid
    wc = w0 + (j + 0.5) * dw
    mem_load = 0.0                                    # the members' crushing and springback pressures
    mem = 0.0
    web = stringer = 0.0                              # their crushing work over the column's advance
    wm = cp[CP_MEMBER_W]
    reach = 0.5 * eps + ec                            # the cell's depth lies within depth ± reach
    if layered and has_members(cp) and (0.0 < dold <= wm or (depth - reach < wm and depth + reach > 0.0)):
        mem_load, mem, lw, ls = member_lines(fr, cp, wm, uc, wc, s, pz, depth, su, sw, suu, sww)
        if depth > dold:                              # the column advances: by depth − dold along its normal
            adv_n = (depth - dold if dold > 0.5 * VIRGIN else max(depth, 0.0)) / cosa
            web = lw * adv_n
            stringer = ls * adv_n
    cov_load = crushing_coverage(cp, bw, cov, dm, eps, sigma, layered, mem_load)
    if table and edge < 1.0:
        cov *= edge
        cov_load *= edge
    # unit normal and relative velocity of the bulb point
    gnorm = math.sqrt(1.0 + Gy * Gy + Gz * Gz)
    inx = 1.0 / gnorm
    iny = Gy * inx
    inz = Gz * inx
    qz = qzr + zt
    vx = u0x + wy * qz - wz * qy
    vy = u0y + wz * qx - wx * qz
    vz = u0z + wx * qy - wy * qx
    vn = vx * inx + vy * iny + vz * inz
    adv = advancing_fraction(fr, su, sw, inx, iny, inz, vn, vx - vn * inx, vy - vn * iny, vz - vn * inz,
                             hyy, hyz, hzz, table)
    if front and vn > 0.0 and depth < dold:          # back in its crater: springback until it passes its record
        front = False
    el = 1.0
    if layered:
        p_el = layer_pressure(cp, bw, int(cp[CP_LAYERS]), dold)
        if 0.0 < dold <= wm:                          # wm = 0 without members
            p_el += mem
        el = p_el / sigma
    m_crush, m_el = traction_parts(cov, cov_load, el, adv, front, elastic)
    m = m_crush + m_el
    if m <= 0.0:
        return NO_ELEMENT
    # vector area S = G·ΔuΔw/(G·d), G·d = sqrt(disc)
    area = du * dw / sq
    pres = sigma * m
    smag = gnorm * area
    pc = sigma * m_crush * area
    ftx, fty, ftz = friction(fr, vreg, m_crush, m_el, smag, vx, vy, vz, vn, inx, iny, inz)
    damaged = front and adv > 0.0 and m_crush > 0.0
    xlo = zlo = math.inf
    xhi = zhi = -math.inf
    if damaged:
        px = column_x(fr, uc, wc, s)
        xlo, xhi, zlo, zhi = crushed_extent(depth, ne1 + cosa * su, ne2 + cosa * sw, 0.5 * du, 0.5 * dw, px,
                                            pz + kg_b, ge1x + su * gd0x, ge2x + sw * gd0x, ge1z + su * gd0z,
                                            ge2z + sw * gd0z)
    return (True, damaged, pres * smag, qx, qy, qz, -pres * area + ftx, -pres * Gy * area + fty,
            -pres * Gz * area + ftz, ftx, fty, ftz, -pc, -pc * Gy, -pc * Gz, xlo, xhi, zlo, zhi, m_crush, pz + kg_b,
            web, stringer)


#: what lid_load returns when no lid crushes
NO_LID = (False, 0.0, 0.0, 0.0, 0.0, math.inf, -math.inf, math.inf, -math.inf, 0.0, 0.0)


@jit(inline="always")
def lid_load(i, j, fr, depth, sw, dz_lo, dz_hi, s, qx, qy, qzr, pz, bw, cp, layered):
    """A table bow's deck or lowest line as a face (docs/model.md §4 "Bow shapes", "The deck and the lowest line are faces"):
    the bow's horizontal lid crosses the cell of column (i, j), whose face point lies at ``depth``, and
    has moved into a part of the column's section not crushed before (the caller's test: the part of
    the cell within the bow's heights, ``edge``, exceeds the recorded one, ``grid[i, j, GR_SECTION]``).  While
    the lid moves outwards (up for the deck, down for the lowest line) it crushes the column's
    material between the side plane and the front at the lid's height, δ_l (the face point's depth
    carried to that height along the face, ``sw`` its slope along the column per unit w): the force
    on A is −n·P(δ_l)·Δu·Δw/(cos α·Δz),
    n = ±z_A the lid's outward normal, P = ∫_0^δ p the side's cumulative pressure (a double hull's
    webs and stringers at the face point included), Δz the cell's height in A's frame — so that its
    work over a rise Δz·Δe is P × the section Δe·Δu·Δw/cos α it crushes, the volume the crush
    history records.  Applied at the middle of the column's crushed length; no friction (a choice,
    docs/model.md).  Returns (crushing, the point (3), the force along z_A, the extents x_lo,
    x_hi, z_lo, z_hi (B frame) of the section it crushes, and the webs' and the stringers' work per
    unit of the section's part it gains [J]: their share of P × Δu·Δw/cos α)."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    dzc = abs(e12) * du + abs(e22) * dw
    if not (depth > 0.0 and dzc > 0.0):
        return NO_LID
    if dz_hi < 0.5 * dzc:               # the deck crosses the cell
        n = 1.0
        z_lid = dz_hi
    elif -dz_lo < 0.5 * dzc:            # the lowest line crosses it
        n = -1.0
        z_lid = dz_lo
    else:
        return NO_LID
    qz = qzr + zt
    if not n * (u0z + wx * qy - wy * qx) > 0.0:          # the lid's vertical velocity relative to B
        return NO_LID
    rate = e22 + sw * da2                                # the face point's height per unit w
    if abs(rate) > 1e-6:
        depth = max(depth + z_lid * (ne2 + cosa * sw) / rate, 0.0)
    uc = u0 + (i + 0.5) * du
    wc = w0 + (j + 0.5) * dw
    web = stringer = 0.0
    if layered:
        p_cum = cumulative_pressure(cp, bw, int(cp[CP_LAYERS]), depth)
        if has_members(cp):
            web, stringer = member_density(cp, column_x(fr, uc, wc, s), pz + kg_b, ge1x, ge2x, ge1z, ge2z, 0.5 * du,
                                           0.5 * dw)
            web *= min(depth, cp[CP_MEMBER_W])
            stringer *= min(depth, cp[CP_MEMBER_W])
            p_cum += web + stringer
    else:
        p_cum = sigma * depth
    half = 0.5 * depth / cosa
    N = p_cum * du * dw / (cosa * dzc)
    px = column_x(fr, uc, wc, s - half)
    hx = 0.5 * (abs(ge1x) * du + abs(ge2x) * dw) + abs(gd0x) * half
    zl = pz + kg_b + z_lid
    return (True, qx - half * da0, qy - half * da1, qz - half * da2, -n * N, px - hx, px + hx,
            min(zl, pz + kg_b), max(zl, pz + kg_b), web * du * dw / cosa, stringer * du * dw / cosa)


@jit(inline="always")
def _extend(lo_x, hi_x, lo_z, hi_z, px, pz, xu, xw, zu, zw, du_, dw_):
    x = px + xu * du_ + xw * dw_
    z = pz + zu * du_ + zw * dw_
    return min(lo_x, x), max(hi_x, x), min(lo_z, z), max(hi_z, z)


@jit(inline="always")
def _edge(lo_x, hi_x, lo_z, hi_z, d1, d2, u1, w1, u2, w2, px, pz, xu, xw, zu, zw):
    """A cell corner (u1, w1) inside the crater, and where the crater's rim crosses the edge to the
    next corner (u2, w2), added to the extents."""
    if d1 >= 0.0:
        lo_x, hi_x, lo_z, hi_z = _extend(lo_x, hi_x, lo_z, hi_z, px, pz, xu, xw, zu, zw, u1, w1)
    if (d1 > 0.0) != (d2 > 0.0):
        t = d1 / (d1 - d2)
        lo_x, hi_x, lo_z, hi_z = _extend(lo_x, hi_x, lo_z, hi_z, px, pz, xu, xw, zu, zw, u1 + t * (u2 - u1),
                                         w1 + t * (w2 - w1))
    return lo_x, hi_x, lo_z, hi_z


@jit(inline="always")
def crushed_extent(depth, au, aw, hu, hw, px, pz, xu, xw, zu, zw):
    """Extents (x_lo, x_hi, z_lo, z_hi) in B's frame of the part of a cell where the front is below
    the side plane: the depth taken linear over the cell (centre value ``depth``, slopes a_u, a_w per
    unit u, w; half sizes h_u, h_w), the crater's part of the cell is a polygon — the corners inside
    and the rim's crossings of the edges — and its x, z extremes lie at those vertices (the face
    point's x, z change by x_u, x_w, z_u, z_w per unit u, w).  Sub-cell damage extents: the damage
    box does not snap to the crush grid."""
    if depth - abs(au) * hu - abs(aw) * hw >= 0.0:       # the whole cell is below the plane
        ex = abs(xu) * hu + abs(xw) * hw
        ez = abs(zu) * hu + abs(zw) * hw
        return px - ex, px + ex, pz - ez, pz + ez
    lo_x = lo_z = math.inf
    hi_x = hi_z = -math.inf
    d0 = depth - au * hu - aw * hw
    d1 = depth + au * hu - aw * hw
    d2 = depth + au * hu + aw * hw
    d3 = depth - au * hu + aw * hw
    lo_x, hi_x, lo_z, hi_z = _edge(lo_x, hi_x, lo_z, hi_z, d0, d1, -hu, -hw, hu, -hw, px, pz, xu, xw, zu, zw)
    lo_x, hi_x, lo_z, hi_z = _edge(lo_x, hi_x, lo_z, hi_z, d1, d2, hu, -hw, hu, hw, px, pz, xu, xw, zu, zw)
    lo_x, hi_x, lo_z, hi_z = _edge(lo_x, hi_x, lo_z, hi_z, d2, d3, hu, hw, -hu, hw, px, pz, xu, xw, zu, zw)
    lo_x, hi_x, lo_z, hi_z = _edge(lo_x, hi_x, lo_z, hi_z, d3, d0, -hu, hw, -hu, -hw, px, pz, xu, xw, zu, zw)
    return lo_x, hi_x, lo_z, hi_z


#: the largest |G|/(G·d) (the face's secant along the column) of a column that may be passed over
SKIP_SECANT = 10.0


@jit(inline="always")
def skip_bound(fr, depth, dold, cov, eps, ec, suu, sww, sq, qx, qy, qzr, Gy, Gz, pen, dm_v, dm_w):
    """How long a paraboloid's column, just evaluated, is bounded to carry nothing (docs/model.md §4
    "Columns passed over"): (δ, R) — it does so while the distance any point of the bow near it has
    moved relative to B's side stays below δ, that distance bounded by M_v + R·M_w (the budgets of
    :func:`skip_budget`: the tip's travel and the bow's turn); δ = 0: not passed over.  Two kinds of column qualify:

    - *above the plane*: the whole cell above the side plane (cov = 0 by |depth| ≥ ε/2 + e_c);
    - *deep in its crater*: neither at the front nor within the springback (:func:`crater_state`).

    Such a column stays so while its face point stays below a depth ``cap``: −(ε + 2e_c) above the
    plane; in the crater, the recorded depth less the springback or twice the crest allowance
    ⅛|δ''|Δ² (twice the terms of this evaluation, for their change as the face point moves).  The
    bow is convex: its tangent plane at the face point q bounds it, so every point of the column
    deeper than q by Δs is at least Δs·(G·d)/|G| from the bow, and the face point advances along the
    column by at most |G|/(G·d) × the distance the bow's points have moved: δ = (cap − depth)/(cos α ·
    |G|/(G·d)).  Only points of the bow that come within δ of the column's part between the depth
    ``cap`` and the bow's deepest reach (``pen`` + δ) can reach it; their distance from the tip, R,
    is at most |q − tip| + (pen − depth)/cos α + δ·(1 + 1/cos α), the lever arm of the rotation.  A
    column whose face is steeper than SKIP_SECANT against it is not passed over, nor one whose δ the
    budgets' growth over the last step (``dm_v``, ``dm_w``) would use up: it is evaluated at the next update
    anyway (so that the bound's square roots are not taken for nothing).  Above the plane the
    recorded depth may then miss a rise that stays below the cap: only its positive part and the
    gap of a covered element read it, and an element covered later lies above the cap, so its gap is
    negative either way (at the front, the springback whole)."""
    (q0x, q0y, q0z, e10, e11, e12, e20, e21, e22, da0, da1, da2, nx, ny, nz, u0x, u0y, u0z, wx, wy, wz, depth_o,
     ne1, ne2, cosa, alpha, ia2, ib2, h11, h22, c, xt, zt, blen, du, dw, u0, w0, gox, goz, ge1x, ge1z, ge2x, ge2z,
     gd0x, gd0z, z_keel, z_deck, sigma, mu, springback, lcg_b, kg_b, shape, tab) = fr
    if not (cosa > 0.0 and sq > 0.0):
        return 0.0, 0.0
    if cov <= 0.0:
        if depth > -(0.5 * eps + ec):                 # covered by the curved test only: not passed over
            return 0.0, 0.0
        cap = -(eps + 2.0 * ec)
    else:
        front, elastic = crater_state(fr, dold - depth, suu, sww)
        if front or elastic > 0.0:                    # at the front or springing back
            return 0.0, 0.0
        cap = dold - max(springback, 2.0 * crest_allowance(fr, suu, sww))
    if not (cap - depth) * sq > cosa * dm_v:         # δ ≤ (cap − depth)·(G·d)/cos α: not a step's worth
        return 0.0, 0.0
    secant = math.sqrt(1.0 + Gy * Gy + Gz * Gz) / sq
    if secant > SKIP_SECANT:
        return 0.0, 0.0
    delta = (cap - depth) / (cosa * secant)
    reach = (math.sqrt((qx - xt) * (qx - xt) + qy * qy + qzr * qzr) + max(pen - depth, 0.0) / cosa
             + delta * (1.0 + 1.0 / cosa))
    if not delta > dm_v + reach * dm_w:
        return 0.0, 0.0
    return delta, reach


@jit(inline="always")
def record_column(grid, i, j, update, skip_on, sk, fr, depth, dold, fold, edge, cov, eps, ec, suu, sww, sq, qx, qy,
                  qzr, Gy, Gz):
    """An evaluated column's records: with ``update`` the crush history (the deepest depth, the crushed
    part of the section); with ``skip_on`` the bound up to which it may be passed over
    (:func:`skip_bound`; ``sk`` = the motion budgets M_v, M_w of this update, the penetration, and the
    budgets' growth over the last step), GR_SKIP = M_v + M_w·R + δ and GR_SKIP_R = −R: the column is
    passed over while M_v' − M_w'·GR_SKIP_R < GR_SKIP (stored negated, so that the grid's VIRGIN
    start never passes a column over)."""
    if update:
        if depth > dold:
            grid[i, j, GR_DEPTH] = depth
        if depth > 0.0 and edge > fold:
            grid[i, j, GR_SECTION] = edge
    if skip_on:
        m_v, m_w, pen, dm_v, dm_w = sk
        delta, reach = skip_bound(fr, depth, dold, cov, eps, ec, suu, sww, sq, qx, qy, qzr, Gy, Gz, pen, dm_v, dm_w)
        if delta > 0.0:
            grid[i, j, GR_SKIP] = m_v + m_w * reach + delta
            grid[i, j, GR_SKIP_R] = -reach


@jit(inline="always")
def _widen(xmin, xmax, zmin, zmax, xlo, xhi, zlo, zhi):
    """The damage extents widened by an element's or a lid's."""
    return min(xmin, xlo), max(xmax, xhi), min(zmin, zlo), max(zmax, zhi)


@jit(inline="always")
def _accumulate(Fx, Fy, Fz, Mx, My, Mz, qx, qy, qz, fx, fy, fz):
    """(F + f, M + q × f): a force f at q added to a force and its moment about A's COG."""
    return (Fx + fx, Fy + fy, Fz + fz, Mx + (qy * fz - qz * fy), My + (qz * fx - qx * fz),
            Mz + (qx * fy - qy * fx))


@jit(inline="always")
def _add_member_work(cs, cp, add, web, stringer):
    """With ``add`` on a side with webs or stringers, their work of an element or a lid added to
    CS_MEMBER_E."""
    if add and has_members(cp):
        cs[CS_MEMBER_E] += web
        cs[CS_MEMBER_E + 1] += stringer


@jit
def integrate_footprint(i0, i1, j0, j1, grid, update, vreg, fr, bw, cs, cp, table, layered):
    """Σ over the columns of the footprint: forces and their moments about A's COG (total, friction,
    crushing), the normal-force sum, loaded elements and the damage extents, into the CS_* slots.
    ``table`` (a table bow) and ``layered`` (a layered side) are compile-time literals: one loop per
    combination, the homogeneous paraboloid's free of the others' work."""
    numba.literally(table)
    numba.literally(layered)
    grid, bw, cs, cp = borrow(grid), borrow(bw), borrow(cs), borrow(cp)     # no reference counts per column
    Fx = Fy = Fz = Mx = My = Mz = 0.0
    fFx = fFy = fFz = fMx = fMy = fMz = 0.0
    cFx = cFy = cFz = cMx = cMy = cMz = 0.0
    nsum = 0.0
    active = 0
    beyond = 0
    xmin, xmax, zmin, zmax = math.inf, -math.inf, math.inf, -math.inf
    o_r = rows_offset(bw) if table else 0
    skip_on = update and not table and cp[CP_COLUMN_SKIP] > 0.5     # columns may be passed over (skip_bound)
    sk = (cs[CS_SKIP_M], cs[CS_SKIP_W], cs[CS_PEN], cs[CS_SKIP_DM], cs[CS_SKIP_DW])
    skipped = 0
    for i in range(i0, i1):
        ja, jb = j0, j1
        if table:                                 # the row's columns that can be in contact (table_footprint)
            ja, jb = max(j0, int(cs[o_r + 2 * i])), min(j1, int(cs[o_r + 2 * i + 1]))
        for j in range(ja, jb):
            if skip_on and sk[0] - sk[1] * grid[i, j, GR_SKIP_R] < grid[i, j, GR_SKIP]:   # bounded to carry nothing
                skipped += 1
                continue
            (found, depth, cov, s, sq, qx, qy, qzr, pz, su, sw, suu, sww, Gy, Gz, hyy, hyz,
             hzz, dz_lo, dz_hi, dm, eps, edge, ec) = column_element(i, j, fr, bw, cp, table, layered)
            if not found:
                if table and cov < 0.0:
                    beyond += 1
                continue
            dold = grid[i, j, GR_DEPTH]
            fold = grid[i, j, GR_SECTION]
            record_column(grid, i, j, update, skip_on, sk, fr, depth, dold, fold, edge, cov, eps, ec, suu, sww, sq,
                          qx, qy, qzr, Gy, Gz)
            if cov <= 0.0:
                continue
            if table and edge < 1.0 and edge > fold:      # a lid (deck, lowest line) into the section
                lid, qx_, qy_, qz_, fz, xlo, xhi, zlo, zhi, web, stringer = lid_load(
                    i, j, fr, depth, sw, dz_lo, dz_hi, s, qx, qy, qzr, pz, bw, cp, layered)
                if lid:                           # not in nsum: the friction's and the end's normal force
                    _add_member_work(cs, cp, update and layered, web * (edge - fold), stringer * (edge - fold))
                    cFx, cFy, cFz, cMx, cMy, cMz = _accumulate(cFx, cFy, cFz, cMx, cMy, cMz, qx_, qy_, qz_, 0.0,
                                                               0.0, fz)
                    Fx, Fy, Fz, Mx, My, Mz = _accumulate(Fx, Fy, Fz, Mx, My, Mz, qx_, qy_, qz_, 0.0, 0.0, fz)
                    xmin, xmax, zmin, zmax = _widen(xmin, xmax, zmin, zmax, xlo, xhi, zlo, zhi)
            (loaded, damaged, dn, qx, qy, qz, fx, fy, fz, ftx, fty, ftz, cfx, cfy, cfz, xlo, xhi, zlo, zhi,
             m_crush, pzk, web, stringer) = element_load(i, j, fr, vreg, dold, depth, cov, dm, eps, ec, edge, s, sq, qx,
                                                         qy, qzr, pz, su, sw, suu, sww, Gy, Gz, hyy, hyz, hzz, bw, cp,
                                                         table, layered)
            if not loaded:
                continue
            _add_member_work(cs, cp, update and layered, web, stringer)
            nsum += dn
            if m_crush > 0.0:
                cFx, cFy, cFz, cMx, cMy, cMz = _accumulate(cFx, cFy, cFz, cMx, cMy, cMz, qx, qy, qz, cfx, cfy, cfz)
            Fx, Fy, Fz, Mx, My, Mz = _accumulate(Fx, Fy, Fz, Mx, My, Mz, qx, qy, qz, fx, fy, fz)
            fFx, fFy, fFz, fMx, fMy, fMz = _accumulate(fFx, fFy, fFz, fMx, fMy, fMz, qx, qy, qz, ftx, fty, ftz)
            active += 1
            if damaged:
                if table:               # the crushed part of a cell across the bow's deck or lowest line ends there
                    zlo = max(zlo, pzk + dz_lo)
                    zhi = min(zhi, pzk + dz_hi)
                xmin, xmax, zmin, zmax = _widen(xmin, xmax, zmin, zmax, xlo, xhi, zlo, zhi)
    _put3(cs, CS_F, Fx, Fy, Fz)
    _put3(cs, CS_M, Mx, My, Mz)
    _put3(cs, CS_FF, fFx, fFy, fFz)
    _put3(cs, CS_FM, fMx, fMy, fMz)
    _put3(cs, CS_CF, cFx, cFy, cFz)
    _put3(cs, CS_CM, cMx, cMy, cMz)
    cs[CS_NSUM] = nsum
    cs[CS_ACTIVE] = active
    cs[CS_BEYOND] = beyond
    cs[CS_SKIPPED] = skipped
    cs[CS_XMIN] = xmin
    cs[CS_XMAX] = xmax
    cs[CS_ZMIN] = zmin
    cs[CS_ZMAX] = zmax


@jit
def integrate_columns(i0, i1, j0, j1, grid, update, vreg, fr, cs, cp, table, layered):
    """:func:`integrate_footprint` compiled for the bow shape and the side model (literal arguments)."""
    if table:
        if layered:
            integrate_footprint(i0, i1, j0, j1, grid, update, vreg, fr, cs, cs, cp, True, True)
        else:
            integrate_footprint(i0, i1, j0, j1, grid, update, vreg, fr, cs, cs, cp, True, False)
    elif layered:
        integrate_footprint(i0, i1, j0, j1, grid, update, vreg, fr, cs, cs, cp, False, True)
    else:
        integrate_footprint(i0, i1, j0, j1, grid, update, vreg, fr, cs, cs, cp, False, False)


@jit(inline="always")
def _put3(cs, o, x, y, z):
    cs[o] = x
    cs[o + 1] = y
    cs[o + 2] = z


@jit
def contact_eval(y, case, ws, update):
    """Contact wrenches on both ships at state ``y`` (see the module docstring).

    ``case`` = (sa, sb, cp, osc, ss) are the case's packed inputs, ``ws`` = (gg, grid, held, diag, Rs, cs,
    wk) its work arrays (``collsim.kernels.case``); a table bow's front table is the tail of ``cs`` from
    CS_TABLE (copied there once per case: no further array travels through the kernel's calls).  Reads the friction regularisation speed from
    held[HF_VREG]; writes the held contact, friction and crushing wrenches into ``held`` and the
    diagnostics into ``diag``; with ``update`` the crush history ``grid`` is advanced to this state.
    """
    sa, sb, cp, _, _ = case
    gg, grid, held, diag, Rs, cs, _ = ws
    vreg = held[HF_VREG]
    contact_frame(y, sa, sb, gg, Rs, cs)
    for k in range(CS_F, CS_ACTIVE + 1):
        cs[k] = 0.0
    cs[CS_XMIN] = math.inf
    cs[CS_XMAX] = -math.inf
    cs[CS_ZMIN] = math.inf
    cs[CS_ZMAX] = -math.inf
    cs[CS_SKIPPED] = 0.0
    grid_out = False
    overrun = False
    visited = 0
    i0 = i1 = j0 = j1 = 0
    if sa[SH_BOW_SHAPE] == BOW_TABLE:               # each row's own column range, behind the table in cs
        o_r = rows_offset(cs)
        o_n = o_r + 2 * int(gg[GG_NU])                  # the footprint's node scratch behind the rows
        i0, i1, j0, j1, grid_out, overrun, visited = table_footprint(cs, CS_TABLE, gg, Rs[R_BA], cs, cs[o_r:o_n],
                                                                     cs[o_n:o_n + FOOTPRINT_NODES])
    else:
        rstar = immersed_radius(sa, cs)
        if rstar > 0.0:
            i0, i1, j0, j1, grid_out = footprint_box(sa, gg, Rs[R_BA], cs, rstar)
            visited = max(i1 - i0, 0) * max(j1 - j0, 0)
    rupturing = False
    r0, r1 = cs[CS_RUPTURED], cs[CS_RUPTURED + 1]
    if update and cp[CP_LAYERS] > 0.0 and (r0 < 1.0 or r1 < 1.0) and cp[CP_BREACH_OUTER] < math.inf:
        pen, vn = penetration_and_speed(sa, cs)
        rupturing, first = rupture_begin(cp, cs, pen, vn, cp[CP_MIDPOINT_CONTACT] > 0.5)
        if first:                                  # no record yet: the volumes before this update
            layer_volumes(gg, grid, cp, cs, CS_LAYER_V0)
    if update:                                     # read by the column loop where it may pass columns over
        skip_budget(sa, gg, cs, Rs[R_BA], y)
    if i1 > i0 and j1 > j0:
        ready_rows(gg, grid, i0, i1)
        fr = load_frame(sa, sb, cp, gg, cs)
        integrate_columns(i0, i1, j0, j1, grid, update, vreg, fr, cs, cp, sa[SH_BOW_SHAPE] == BOW_TABLE,
                          cp[CP_LAYERS] > 0.0)
        if sa[SH_BOW_SHAPE] == BOW_TABLE and cs[CS_BEYOND] > 0.0:
            overrun = True
    if rupturing:
        rupture_end(cp, gg, grid, cs, r0, r1, cp[CP_MIDPOINT_CONTACT] > 0.5, cs[CS_LAYER_TMP:CS_LAYER_TMP + MAX_LAYERS])
    write_contact(sa, sb, gg, Rs[R_BA], cs, held, diag, grid_out, visited, overrun)


@jit(inline="always")
def skip_budget(sa, gg, cs, RBA, y):
    """Advance the motion budgets to this update (after ``contact_frame``), from the pose of A in B's
    frame at this update and the last: CS_SKIP_M sums how far the bow's tip has moved (|Δ(R_BA·tip + t)|,
    with any shift of the side by the girder's deflection, φ taken at the moving contact point), and
    CS_SKIP_W how far the bow has turned (‖ΔR_BA‖, Frobenius, at least the spectral norm).  A point of
    the bow at R from its tip has then moved by at most M_v + R·M_w between any two updates (the
    triangle inequality over the updates between): the poses alone, whatever the motion between them
    (:func:`skip_bound`)."""
    xt, zt = sa[SH_TIP_X], sa[SH_TIP_Z]
    bend = gg[GG_PHI_C] * y[BEAM_P]
    dtip2 = 0.0
    drot2 = 0.0
    for i in range(3):
        tip = RBA[i, 0] * xt + RBA[i, 2] * zt + cs[CS_T + i]
        dtip2 += (tip - cs[CS_SKIP_TIP + i]) ** 2
        cs[CS_SKIP_TIP + i] = tip
        for j in range(3):
            drot2 += (RBA[i, j] - cs[CS_SKIP_R + 3 * i + j]) ** 2
            cs[CS_SKIP_R + 3 * i + j] = RBA[i, j]
    if cs[CS_SKIP_N] > 0.0:                   # the first update has no pose before it
        cs[CS_SKIP_DM] = math.sqrt(dtip2) + abs(bend - cs[CS_SKIP_BEND])
        cs[CS_SKIP_DW] = math.sqrt(drot2)
    cs[CS_SKIP_M] += cs[CS_SKIP_DM]
    cs[CS_SKIP_W] += cs[CS_SKIP_DW]
    cs[CS_SKIP_BEND] = bend
    cs[CS_SKIP_N] += 1.0


@jit
def _store_pair(cs, o_f, o_m, RBA, held, o_a, o_b):
    """Held wrench on A (A frame, about A's COG) from the accumulators, and its reaction on B."""
    for k in range(3):
        held[o_a + k] = cs[o_f + k]
        held[o_a + 3 + k] = cs[o_m + k]
    _wrench_on_b(RBA, cs[CS_RABT:CS_RABT + 3], cs[o_f], cs[o_f + 1], cs[o_f + 2], cs[o_m], cs[o_m + 1],
                 cs[o_m + 2], held, o_b)


@jit
def write_contact(sa, sb, gg, RBA, cs, held, diag, grid_out, visited, overrun):
    """Wrenches on both ships (held slots) and the evaluation's diagnostics (CD_* slots); ``overrun``
    from a table bow's footprint (the paraboloid's follows from its rim here)."""
    _store_pair(cs, CS_F, CS_M, RBA, held, HF_CONTACT_A, HF_CONTACT_B)
    _store_pair(cs, CS_FF, CS_FM, RBA, held, HF_FRICTION_A, HF_FRICTION_B)
    _store_pair(cs, CS_CF, CS_CM, RBA, held, HF_CRUSH_A, HF_CRUSH_B)
    Nx, Ny, Nz = gg[GG_N], gg[GG_N + 1], gg[GG_N + 2]
    fbx = held[HF_CONTACT_B]
    fby = held[HF_CONTACT_B + 1]
    fbz = held[HF_CONTACT_B + 2]
    fn = fbx * Nx + fby * Ny + fbz * Nz
    diag[CD_NSUM] = cs[CS_NSUM]
    diag[CD_FN] = fn
    diag[CD_FT] = math.sqrt(max((fbx - fn * Nx) ** 2 + (fby - fn * Ny) ** 2 + (fbz - fn * Nz) ** 2, 0.0))
    for k in range(3):
        diag[CD_FX + k] = held[HF_CONTACT_B + k]
        diag[CD_MX + k] = held[HF_CONTACT_B + 3 + k]
    xt, zt = sa[SH_TIP_X], sa[SH_TIP_Z]
    d0 = cs[CS_D0]
    diag[CD_PEN], diag[CD_VN] = penetration_and_speed(sa, cs)
    if sa[SH_BOW_SHAPE] != BOW_TABLE:
        rho, ncx = cs[CS_RHO], cs[CS_NCX]
        rrim = math.sqrt(sa[SH_BOW_LEN] / sa[SH_BOW_C])
        overrun = (d0 - ncx * rrim * rrim + rho * rrim) > 0.0
    diag[CD_TIP_X] = RBA[0, 0] * xt + RBA[0, 2] * zt + cs[CS_T] + sb[SH_LCG]
    diag[CD_TIP_Y] = d0                        # relative to the (deflected) side
    diag[CD_TIP_Z] = RBA[2, 0] * xt + RBA[2, 2] * zt + cs[CS_T + 2] + sb[SH_KG]
    diag[CD_OVERRUN] = 1.0 if overrun else 0.0
    diag[CD_GRID_OUT] = 1.0 if grid_out else 0.0
    diag[CD_ACTIVE] = cs[CS_ACTIVE]
    diag[CD_VISITED] = visited
    diag[CD_SKIPPED] = cs[CS_SKIPPED]
    diag[CD_DX_MIN] = cs[CS_XMIN]
    diag[CD_DX_MAX] = cs[CS_XMAX]
    diag[CD_DZ_MIN] = cs[CS_ZMIN]
    diag[CD_DZ_MAX] = cs[CS_ZMAX]
    diag[CD_QX] = cs[CS_QM]
    diag[CD_QX + 1] = cs[CS_QM + 1]
    diag[CD_QX + 2] = cs[CS_QM + 2]


@jit
def penetration_and_speed(sa, cs):
    """The deepest bow point's depth below the side plane [m] and its normal approach speed [m/s]
    (+ = inwards), from the evaluation's frame (:func:`contact_frame`)."""
    if sa[SH_BOW_SHAPE] == BOW_TABLE:
        pen = cs[CS_PEN]
    else:
        rm = cs[CS_RM]
        pen = cs[CS_D0] - cs[CS_NCX] * rm * rm + cs[CS_RHO] * rm
    qmx, qmy, qmz = cs[CS_QM], cs[CS_QM + 1], cs[CS_QM + 2]
    Wx, Wy, Wz = cs[CS_W], cs[CS_W + 1], cs[CS_W + 2]
    vmx = cs[CS_U0] + Wy * qmz - Wz * qmy
    vmy = cs[CS_U0 + 1] + Wz * qmx - Wx * qmz
    vmz = cs[CS_U0 + 2] + Wx * qmy - Wy * qmx
    return pen, vmx * cs[CS_NA] + vmy * cs[CS_NA + 1] + vmz * cs[CS_NA + 2]


@jit
def _wrench_on_b(RBA, RABt, Fx, Fy, Fz, Mx, My, Mz, held, o):
    """Reaction on B (B frame, about B's COG) of the wrench (F, M) on A about A's COG."""
    # moment about B's COG in A's frame: M − c_AB × F with c_AB = −RABt
    mx = Mx + (RABt[1] * Fz - RABt[2] * Fy)
    my = My + (RABt[2] * Fx - RABt[0] * Fz)
    mz = Mz + (RABt[0] * Fy - RABt[1] * Fx)
    for i in range(3):
        held[o + i] = -(RBA[i, 0] * Fx + RBA[i, 1] * Fy + RBA[i, 2] * Fz)
        held[o + 3 + i] = -(RBA[i, 0] * mx + RBA[i, 1] * my + RBA[i, 2] * mz)


@jit
def ready_rows(gg, grid, i0, i1):
    """Set up the crush grid's rows i0:i1 that are not yet (every column VIRGIN, nothing of its section
    crushed, never passed over), keeping the rows set up one interval [GG_ROW_LO, GG_ROW_HI) — the
    rows between two footprints too.  A case's grid spans the bow's whole section and the sliding
    allowance at the patch's resolution (tens of thousands of columns, about 1.6 MB on the model-scale
    cases), of which a contact reaches a few hundred: the rows it never reaches are never written or
    read (the grid is allocated empty; every reader loops over that interval)."""
    lo, hi = int(gg[GG_ROW_LO]), int(gg[GG_ROW_HI])
    if hi <= lo:
        lo = hi = i0
    new_lo, new_hi = min(lo, i0), max(hi, i1)
    for i in range(new_lo, lo):
        _virgin_row(grid, i)
    for i in range(hi, new_hi):
        _virgin_row(grid, i)
    gg[GG_ROW_LO] = new_lo
    gg[GG_ROW_HI] = new_hi


@jit(inline="always")
def _virgin_row(grid, i):
    for j in range(grid.shape[1]):
        grid[i, j, GR_DEPTH] = VIRGIN
        grid[i, j, GR_SECTION] = 0.0
        grid[i, j, GR_SKIP] = VIRGIN
        grid[i, j, GR_SKIP_R] = VIRGIN


@jit
def crushed_volume(gg, grid):
    """Volume of side material the bulb passed through [m³]: Σ over the columns of the recorded depth
    (positive part) × the crushed part of the section (``grid[i, j, GR_SECTION]``: 1 but where a table bow's
    deck or lowest line crossed the cell) / cos(column, side normal) × the column's section Δu·Δw."""
    cosa = abs(gg[GG_N] * gg[GG_D0] + gg[GG_N + 1] * gg[GG_D0 + 1] + gg[GG_N + 2] * gg[GG_D0 + 2])
    acc = 0.0
    for i in range(int(gg[GG_ROW_LO]), int(gg[GG_ROW_HI])):         # the rows set up (ready_rows)
        for j in range(grid.shape[1]):
            if grid[i, j, GR_DEPTH] > 0.0:
                acc += grid[i, j, GR_DEPTH] * grid[i, j, GR_SECTION]
    return acc * gg[GG_DU] * gg[GG_DW] / cosa


@jit
def point_mobility(row, rx, ry, rz, dx, dy, dz, dn):
    """dᵀ W d: velocity change along d at point r per unit impulse along d at r (body frame);
    ``dn`` is a 6-float scratch."""
    w0, w1, w2 = dx, dy, dz
    w3 = ry * dz - rz * dy
    w4 = rz * dx - rx * dz
    w5 = rx * dy - ry * dx
    for i in range(N_DOF):
        k = SH_MINV + N_DOF * i
        dn[i] = row[k] * w0 + row[k + 1] * w1 + row[k + 2] * w2 + row[k + 3] * w3 + row[k + 4] * w4 + row[k + 5] * w5
    vx = dn[G_X] + dn[G_M] * rz - dn[G_N] * ry
    vy = dn[G_Y] + dn[G_N] * rx - dn[G_K] * rz
    vz = dn[G_Z] + dn[G_K] * ry - dn[G_M] * rx
    return dx * vx + dy * vy + dz * vz


@jit
def friction_vreg(sa, sb, cp, diag, Rs, cs):
    """v_reg = μ·N·Δt·w_t: the sliding speed that the friction of the last evaluation's normal-force
    sum N would remove in one step, w_t the tangential mobility of the relative motion at the deepest
    bulb point (both ships, added mass included), from the last evaluation's pose (CS_T, CS_NA, R_BA);
    floored at 1e-9 × the initial speed."""
    floor = 1e-9 * max(abs(cp[CP_SPEED]), 1e-3)
    nsum = diag[CD_NSUM]
    mu = cp[CP_MU]
    if nsum <= 0.0 or mu <= 0.0:
        return floor
    RBA = Rs[R_BA]
    dn = cs[CS_DN:CS_DN + 6]
    qx, qy, qz = diag[CD_QX], diag[CD_QX + 1], diag[CD_QX + 2]
    # two tangent directions of the side plane, A frame
    nx, ny, nz = cs[CS_NA], cs[CS_NA + 1], cs[CS_NA + 2]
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
    rbx = RBA[0, 0] * qx + RBA[0, 1] * qy + RBA[0, 2] * qz + cs[CS_T]
    rby = RBA[1, 0] * qx + RBA[1, 1] * qy + RBA[1, 2] * qz + cs[CS_T + 1]
    rbz = RBA[2, 0] * qx + RBA[2, 1] * qy + RBA[2, 2] * qz + cs[CS_T + 2]
    wt = 0.0
    for k in range(2):
        if k == 0:
            dx, dy, dz = t1x, t1y, t1z
        else:
            dx, dy, dz = t2x, t2y, t2z
        bx = RBA[0, 0] * dx + RBA[0, 1] * dy + RBA[0, 2] * dz
        by = RBA[1, 0] * dx + RBA[1, 1] * dy + RBA[1, 2] * dz
        bz = RBA[2, 0] * dx + RBA[2, 1] * dy + RBA[2, 2] * dz
        wt += point_mobility(sa, qx, qy, qz, dx, dy, dz, dn) + point_mobility(sb, rbx, rby, rbz, bx, by, bz, dn)
    wt *= 0.5
    return max(mu * nsum * cp[CP_DT] * wt, floor)
