"""Contact between A's rigid bulb and B's crushable side (PHYSICS.md §4).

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
          |  +--+--+--+--+           (only the bounding box of the immersed cap is visited)
          |  |##|##|##|##|
          +-----------------> e1        grid[i, j] = deepest depth (normal to the side) that the
                                        bulb's front face ever reached in column (i, j)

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
- times the element's coverage of the side plane, clamp(½ + δ/ε, 0, 1), ε the element's depth
  range (anti-aliasing: the force is continuous as elements enter and leave the foam);
- Coulomb friction μ·σ opposite the relative sliding velocity in the element plane: on the
  crushing part of an element, the bulb's velocity relative to B's rigid hull (the crushed foam
  stays put); on the springing-back part, the velocity relative to the recovering material point,
  which moves along the undeformed side's normal and follows the bulb's face (Tabri's unloading
  rule: a straight withdrawal along the normal rubs nothing).  Both
  regularised as v_t/max(|v_t|, v_reg) with v_reg = μ·N·Δt·w_t (N the normal-force sum, w_t the
  tangential mobility of the relative motion at the contact): below v_reg the friction force is
  exactly the one that stops the relative sliding within one step (stiction), above it full
  Coulomb sliding.  This is the documented regularisation PHYSICS.md allows in place of Tabri's
  acceleration-direction rule; it has no chatter with a force held over the step.

The wrench on A is Σ f_k and Σ q_k × f_k about A's COG; B gets the opposite force and its moment
about B's COG, each in its own body frame.
"""
import math

from ._jit import jit
from .layout import (BEAM_P, BEAM_PD, GG_PHI_C, CD_VISITED, CD_ACTIVE, CD_DX_MAX, CD_DX_MIN, CD_DZ_MAX, CD_DZ_MIN, CD_FN, CD_FT, CD_FX, CD_GRID_OUT,
                     CD_MX, CD_NSUM, CD_OVERRUN, CD_PEN, CD_QX, CD_TIP_X, CD_TIP_Y, CD_TIP_Z, CD_VN, CP_MU,
                     CP_SIGMA, CP_SPRINGBACK, GG_D0, GG_DU, GG_DW, GG_E1, GG_E2, GG_N, GG_NU, GG_NW, GG_O,
                     GG_PLANE, GG_U0, GG_W0, GG_Z_DECK, GG_Z_KEEL, HF_CONTACT_A, HF_CONTACT_B, HF_FRICTION_A,
                     HF_FRICTION_B, HF_CRUSH_A, HF_CRUSH_B, SH_BEAM_L, SH_BEAM_ON, SH_BEAM_X0, SH_BOW_A, SH_BOW_B, SH_BOW_C, SH_BOW_LEN, SH_KG, SH_LCG, SH_TIP_X,
                     SH_TIP_Z, ST_A, ST_B)
from .complementary import mode_shape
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
    d1 = y[ST_A + 1] - y[ST_B + 1]
    d2 = y[ST_A + 2] - y[ST_B + 2]
    for i in range(3):
        t[i] = RB[0, i] * d0 + RB[1, i] * d1 + RB[2, i] * d2


@jit
def contact_eval(y, sa, sb, cp, gg, grid, update, vreg, Rs, vec, held, diag):
    """Contact wrenches on both ships at state ``y`` (see the module docstring).

    ``Rs`` is a (3, 3, 3) scratch array, ``vec`` a scratch of at least 32 floats.  Writes the held
    contact and friction wrenches into ``held`` and diagnostics into ``diag``; with ``update`` the
    crush history ``grid`` is advanced to this state.
    """
    a = sa[SH_BOW_A]
    b = sa[SH_BOW_B]
    c = sa[SH_BOW_C]
    blen = sa[SH_BOW_LEN]
    xt = sa[SH_TIP_X]
    zt = sa[SH_TIP_Z]
    ia2 = 1.0 / (a * a)
    ib2 = 1.0 / (b * b)
    sigma = cp[CP_SIGMA]
    mu = cp[CP_MU]
    sb_dist = cp[CP_SPRINGBACK]
    RA = Rs[0]
    RB = Rs[1]
    RBA = Rs[2]
    t = vec[0:3]
    relative_pose(y, RA, RB, RBA, t)
    # --- grid vectors, column direction and plane in A's frame (q = RBAᵀ (p − t))
    ox, oy, oz = gg[GG_O], gg[GG_O + 1], gg[GG_O + 2]
    Q0 = vec[3:6]
    E1 = vec[6:9]
    E2 = vec[9:12]
    dA = vec[12:15]
    nA = vec[15:18]
    RABt = vec[18:21]
    for i in range(3):
        Q0[i] = RBA[0, i] * (ox - t[0]) + RBA[1, i] * (oy - t[1]) + RBA[2, i] * (oz - t[2])
        E1[i] = RBA[0, i] * gg[GG_E1] + RBA[1, i] * gg[GG_E1 + 1] + RBA[2, i] * gg[GG_E1 + 2]
        E2[i] = RBA[0, i] * gg[GG_E2] + RBA[1, i] * gg[GG_E2 + 1] + RBA[2, i] * gg[GG_E2 + 2]
        dA[i] = RBA[0, i] * gg[GG_D0] + RBA[1, i] * gg[GG_D0 + 1] + RBA[2, i] * gg[GG_D0 + 2]
        nA[i] = RBA[0, i] * gg[GG_N] + RBA[1, i] * gg[GG_N + 1] + RBA[2, i] * gg[GG_N + 2]
        RABt[i] = RBA[0, i] * t[0] + RBA[1, i] * t[1] + RBA[2, i] * t[2]
    Nx, Ny, Nz = gg[GG_N], gg[GG_N + 1], gg[GG_N + 2]
    # --- the bulb's deepest point along the side normal: on the section of radius r the depth is
    # D(r) = D0 − n_x c r² + ρ r, deepest at r_m = ρ/(2 n_x c) (clamped to the usable rim)
    nx, ny, nz = nA[0], nA[1], nA[2]
    rho = math.sqrt((ny * a) ** 2 + (nz * b) ** 2)
    rrim = math.sqrt(blen / c)
    ncx = nx * c
    if ncx > 1e-12:
        rm = min(rho / (2.0 * ncx), rrim)
    else:
        rm = rrim
    if rho > 0.0:
        qmy = a * rm * (ny * a) / rho
        qmz = zt + b * rm * (nz * b) / rho
    else:
        qmy = 0.0
        qmz = zt
    qmx = xt - c * rm * rm
    # hull-girder bending moves the side (and its foam) by w = φ(x_c)·p along B's y, φ at the current
    # contact point (the deepest bulb point: a sliding bulb moves along the girder)
    if sb[SH_BEAM_ON] > 0.5:
        xcb = RBA[0, 0] * qmx + RBA[0, 1] * qmy + RBA[0, 2] * qmz + t[0]
        gg[GG_PHI_C] = mode_shape(xcb + sb[SH_BEAM_X0], sb[SH_BEAM_L])
    bend_w = gg[GG_PHI_C] * y[BEAM_P]
    bend_v = gg[GG_PHI_C] * y[BEAM_PD]
    plane = gg[GG_PLANE] + bend_w
    d_off = Nx * t[0] + Ny * t[1] + Nz * t[2] + plane          # depth(q) = nA·q + d_off
    ne1 = Nx * gg[GG_E1] + Ny * gg[GG_E1 + 1] + Nz * gg[GG_E1 + 2]
    ne2 = Nx * gg[GG_E2] + Ny * gg[GG_E2 + 1] + Nz * gg[GG_E2 + 2]
    cosa = Nx * gg[GG_D0] + Ny * gg[GG_D0 + 1] + Nz * gg[GG_D0 + 2]
    depth_o = Nx * ox + Ny * oy + Nz * oz + plane
    # --- relative velocity field of the bulb w.r.t. B's material, A frame: U0 + Wr × q
    ua, va, wa = y[ST_A + 6], y[ST_A + 7], y[ST_A + 8]
    pa, qa, ra = y[ST_A + 9], y[ST_A + 10], y[ST_A + 11]
    VB = vec[21:24]
    OB = vec[24:27]
    for i in range(3):
        VB[i] = RBA[0, i] * y[ST_B + 6] + RBA[1, i] * y[ST_B + 7] + RBA[2, i] * y[ST_B + 8]
        OB[i] = RBA[0, i] * y[ST_B + 9] + RBA[1, i] * y[ST_B + 10] + RBA[2, i] * y[ST_B + 11]
    U0x = ua - VB[0] - (OB[1] * RABt[2] - OB[2] * RABt[1]) - bend_v * RBA[1, 0]
    U0y = va - VB[1] - (OB[2] * RABt[0] - OB[0] * RABt[2]) - bend_v * RBA[1, 1]
    U0z = wa - VB[2] - (OB[0] * RABt[1] - OB[1] * RABt[0]) - bend_v * RBA[1, 2]
    Wx, Wy, Wz = pa - OB[0], qa - OB[1], ra - OB[2]
    # --- analytic depth of the bulb (tip depth D0) and the penetration D(r_m)
    D0 = nx * xt + nz * zt + d_off
    pen = D0 - ncx * rm * rm + rho * rm
    overrun = (D0 - ncx * rrim * rrim + rho * rrim) > 0.0
    # --- tip in B's frame
    ptx = RBA[0, 0] * xt + RBA[0, 2] * zt + t[0]
    ptz = RBA[2, 0] * xt + RBA[2, 2] * zt + t[2]
    tip_depth = D0
    # --- immersed radius r*: largest root of D(r) = 0 (none if the bulb is clear of the plane)
    Fx = 0.0
    Fy = 0.0
    Fz = 0.0
    Mx = 0.0
    My = 0.0
    Mz = 0.0
    fFx = 0.0
    fFy = 0.0
    fFz = 0.0
    fMx = 0.0
    fMy = 0.0
    fMz = 0.0
    cFx = 0.0
    cFy = 0.0
    cFz = 0.0
    cMx = 0.0
    cMy = 0.0
    cMz = 0.0
    nsum = 0.0
    active = 0
    xmin = math.inf
    xmax = -math.inf
    zmin = math.inf
    zmax = -math.inf
    grid_out = False
    visited = 0
    disc0 = rho * rho + 4.0 * ncx * D0
    if ncx > 1e-12 and disc0 > 0.0:
        rstar = min((rho + math.sqrt(disc0)) / (2.0 * ncx), rrim)
    else:
        rstar = -1.0
    if rstar > 0.0:
        du = gg[GG_DU]
        dw = gg[GG_DW]
        nu = int(gg[GG_NU])
        nw = int(gg[GG_NW])
        u0 = gg[GG_U0]
        w0 = gg[GG_W0]
        e1x, e1y, e1z = gg[GG_E1], gg[GG_E1 + 1], gg[GG_E1 + 2]
        e2x, e2y, e2z = gg[GG_E2], gg[GG_E2 + 1], gg[GG_E2 + 2]
        d0x, d0z = gg[GG_D0], gg[GG_D0 + 2]
        # bounding box of the immersed cap: the cylinder over the section of radius r*
        sst = c * rstar * rstar
        ucs0 = 0.0
        ucs1 = 0.0
        wcs0 = 0.0
        wcs1 = 0.0
        for k in range(2):
            qx_ = xt - sst * k
            px_ = RBA[0, 0] * qx_ + RBA[0, 2] * zt + t[0] - ox
            py_ = RBA[1, 0] * qx_ + RBA[1, 2] * zt + t[1] - oy
            pz_ = RBA[2, 0] * qx_ + RBA[2, 2] * zt + t[2] - oz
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
        hu = rstar * math.sqrt((a * a1u) ** 2 + (b * a2u) ** 2)
        hw = rstar * math.sqrt((a * a1w) ** 2 + (b * a2w) ** 2)
        i0 = int(math.floor((min(ucs0, ucs1) - hu - u0) / du)) - 1
        i1 = int(math.ceil((max(ucs0, ucs1) + hu - u0) / du)) + 1
        j0 = int(math.floor((min(wcs0, wcs1) - hw - w0) / dw)) - 1
        j1 = int(math.ceil((max(wcs0, wcs1) + hw - w0) / dw)) + 1
        if i0 < 0 or j0 < 0 or i1 > nu or j1 > nw:
            grid_out = True
            i0 = max(i0, 0)
            j0 = max(j0, 0)
            i1 = min(i1, nu)
            j1 = min(j1, nw)
        visited = max(i1 - i0, 0) * max(j1 - j0, 0)
        alpha = c * (dA[1] * dA[1] * ia2 + dA[2] * dA[2] * ib2)
        h11 = 2.0 * c * ia2                      # Hessian of g: diag(0, 2c/a², 2c/b²)
        h22 = 2.0 * c * ib2
        gss = 2.0 * alpha
        cell = du * dw
        z_keel = gg[GG_Z_KEEL]
        z_deck = gg[GG_Z_DECK]
        lcg_b = sb[SH_LCG]
        kg_b = sb[SH_KG]
        for i in range(i0, i1):
            uc = u0 + (i + 0.5) * du
            for j in range(j0, j1):
                wc = w0 + (j + 0.5) * dw
                X = Q0[0] + uc * E1[0] + wc * E2[0] - xt
                Y = Q0[1] + uc * E1[1] + wc * E2[1]
                Z = Q0[2] + uc * E1[2] + wc * E2[2] - zt
                beta = dA[0] + 2.0 * c * (Y * dA[1] * ia2 + Z * dA[2] * ib2)
                gamma = X + c * (Y * Y * ia2 + Z * Z * ib2)
                disc = beta * beta - 4.0 * alpha * gamma
                if disc <= 0.0:
                    continue
                sq = math.sqrt(disc)
                if beta > 0.0:
                    s = -2.0 * gamma / (beta + sq)
                elif alpha > 0.0:
                    s = (-beta + sq) / (2.0 * alpha)
                else:
                    continue
                qy = Y + s * dA[1]
                qzr = Z + s * dA[2]
                qx = X + xt + s * dA[0]
                if xt - qx > blen:
                    continue                     # beyond the usable bulb (flagged as overrun)
                pz = oz + uc * e1z + wc * e2z + s * d0z
                if pz < z_keel or pz > z_deck:
                    continue                     # above the deck or below the keel: no side there
                depth = depth_o + uc * ne1 + wc * ne2 + s * cosa
                Gy = 2.0 * c * qy * ia2
                Gz = 2.0 * c * qzr * ib2
                # coverage of the side plane by this element (depth range over the cell)
                su = -(E1[0] + Gy * E1[1] + Gz * E1[2]) / sq
                sw = -(E2[0] + Gy * E2[1] + Gz * E2[2]) / sq
                eps = abs(ne1 + cosa * su) * du + abs(ne2 + cosa * sw) * dw
                # curvature of the face along u and w: s_uu = −(g_uu + 2 g_us s_u + g_ss s_u²)/g_s
                guu = h11 * E1[1] * E1[1] + h22 * E1[2] * E1[2]
                gww = h11 * E2[1] * E2[1] + h22 * E2[2] * E2[2]
                gus = h11 * E1[1] * dA[1] + h22 * E1[2] * dA[2]
                gws = h11 * E2[1] * dA[1] + h22 * E2[2] * dA[2]
                suu = -(guu + 2.0 * gus * su + gss * su * su) / sq
                sww = -(gww + 2.0 * gws * sw + gss * sw * sw) / sq
                if eps > 0.0:
                    # cell-mean depth of the curved face (second order) for boundary elements
                    cov = 0.5 + (depth + cosa * (suu * du * du + sww * dw * dw) / 24.0) / eps
                    cov = min(max(cov, 0.0), 1.0)
                else:
                    cov = 1.0 if depth > 0.0 else 0.0
                dold = grid[i, j]
                if update and depth > dold:
                    grid[i, j] = depth
                if cov <= 0.0:
                    continue
                # unit normal and relative velocity of the bulb point
                gnorm = math.sqrt(1.0 + Gy * Gy + Gz * Gz)
                inx = 1.0 / gnorm
                iny = Gy / gnorm
                inz = Gz / gnorm
                qz = qzr + zt
                vx = U0x + Wy * qz - Wz * qy
                vy = U0y + Wz * qx - Wx * qz
                vz = U0z + Wx * qy - Wy * qx
                vn = vx * inx + vy * iny + vz * inz
                vtx = vx - vn * inx
                vty = vy - vn * iny
                vtz = vz - vn * inz
                # the part of the cell that advances into the foam (v·n > 0), v·n linear over the cell:
                # d(v·n)/du = (W × q_u)·n + v_t·(H q_u)/|G|,  q_u = E1 + s_u d
                qux = E1[0] + su * dA[0]
                quy = E1[1] + su * dA[1]
                quz = E1[2] + su * dA[2]
                qwx = E2[0] + sw * dA[0]
                qwy = E2[1] + sw * dA[1]
                qwz = E2[2] + sw * dA[2]
                dvu = ((Wy * quz - Wz * quy) * inx + (Wz * qux - Wx * quz) * iny + (Wx * quy - Wy * qux) * inz
                       + (vty * h11 * quy + vtz * h22 * quz) / gnorm)
                dvw = ((Wy * qwz - Wz * qwy) * inx + (Wz * qwx - Wx * qwz) * iny + (Wx * qwy - Wy * qwx) * inz
                       + (vty * h11 * qwy + vtz * h22 * qwz) / gnorm)
                epsv = abs(dvu) * du + abs(dvw) * dw
                if epsv > 0.0:
                    adv = min(max(0.5 + vn / epsv, 0.0), 1.0)
                else:
                    adv = 1.0 if vn >= 0.0 else 0.0
                # at the crushing front the advancing part crushes, elsewhere only elastic springback
                # acts.  "At the front": depth >= recorded depth, or behind it by no more than a cell
                # whose centre has just passed the crest of the face (the depth deficit of a curved
                # face half a cell past its crest, ⅛·|δ''|·Δ²)
                gap = dold - depth
                if sb_dist > 0.0:
                    elastic = max(0.0, 1.0 - max(gap, 0.0) / sb_dist)
                else:
                    elastic = 0.0
                dcell = 0.125 * abs(cosa) * (abs(suu) * du * du + abs(sww) * dw * dw)
                front = gap <= dcell
                if front:
                    m_crush = cov * adv
                    m_el = cov * (1.0 - adv) * elastic
                else:
                    m_crush = 0.0
                    m_el = cov * elastic
                m = m_crush + m_el
                if m <= 0.0:
                    continue
                # vector area S = G·ΔuΔw/(G·d), G·d = sqrt(disc)
                area = cell / sq
                pres = sigma * m
                fnx = -pres * area
                fny = -pres * Gy * area
                fnz = -pres * Gz * area
                smag = gnorm * area
                nsum += pres * smag
                # friction: where foam is crushed it slides on the fixed crushed material (v_t); where the
                # foam springs back, the material point recovers along the undeformed side's normal nA
                # and follows the bulb's face, so the sliding is v − λ·nA with λ = (v·n)/(nA·n)
                # (a straight withdrawal along nA rubs nothing); nA·n floored for grazing elements
                fk = 0.0
                if m_crush > 0.0:
                    pc = sigma * m_crush * area
                    cfx = -pc
                    cfy = -pc * Gy
                    cfz = -pc * Gz
                    cFx += cfx
                    cFy += cfy
                    cFz += cfz
                    cMx += qy * cfz - qz * cfy
                    cMy += qz * cfx - qx * cfz
                    cMz += qx * cfy - qy * cfx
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
                fx = fnx + ftx
                fy = fny + fty
                fz = fnz + ftz
                Fx += fx
                Fy += fy
                Fz += fz
                Mx += qy * fz - qz * fy
                My += qz * fx - qx * fz
                Mz += qx * fy - qy * fx
                fFx += ftx
                fFy += fty
                fFz += ftz
                fMx += qy * ftz - qz * fty
                fMy += qz * ftx - qx * ftz
                fMz += qx * fty - qy * ftx
                active += 1
                if front and adv > 0.0 and depth > 0.0:
                    px = ox + uc * e1x + wc * e2x + s * d0x + lcg_b
                    pzk = pz + kg_b
                    xmin = min(xmin, px)
                    xmax = max(xmax, px)
                    zmin = min(zmin, pzk)
                    zmax = max(zmax, pzk)
    # --- wrenches: A in A's frame; B: −R_BA F and −R_BA (M + RABt × F) about B's COG
    held[HF_CONTACT_A] = Fx
    held[HF_CONTACT_A + 1] = Fy
    held[HF_CONTACT_A + 2] = Fz
    held[HF_CONTACT_A + 3] = Mx
    held[HF_CONTACT_A + 4] = My
    held[HF_CONTACT_A + 5] = Mz
    held[HF_FRICTION_A] = fFx
    held[HF_FRICTION_A + 1] = fFy
    held[HF_FRICTION_A + 2] = fFz
    held[HF_FRICTION_A + 3] = fMx
    held[HF_FRICTION_A + 4] = fMy
    held[HF_FRICTION_A + 5] = fMz
    _wrench_on_b(RBA, RABt, Fx, Fy, Fz, Mx, My, Mz, held, HF_CONTACT_B)
    _wrench_on_b(RBA, RABt, fFx, fFy, fFz, fMx, fMy, fMz, held, HF_FRICTION_B)
    held[HF_CRUSH_A] = cFx
    held[HF_CRUSH_A + 1] = cFy
    held[HF_CRUSH_A + 2] = cFz
    held[HF_CRUSH_A + 3] = cMx
    held[HF_CRUSH_A + 4] = cMy
    held[HF_CRUSH_A + 5] = cMz
    _wrench_on_b(RBA, RABt, cFx, cFy, cFz, cMx, cMy, cMz, held, HF_CRUSH_B)
    fbx = held[HF_CONTACT_B]
    fby = held[HF_CONTACT_B + 1]
    fbz = held[HF_CONTACT_B + 2]
    fn = fbx * Nx + fby * Ny + fbz * Nz
    diag[CD_NSUM] = nsum
    diag[CD_FN] = fn
    diag[CD_FT] = math.sqrt(max((fbx - fn * Nx) ** 2 + (fby - fn * Ny) ** 2 + (fbz - fn * Nz) ** 2, 0.0))
    for k in range(3):
        diag[CD_FX + k] = held[HF_CONTACT_B + k]
        diag[CD_MX + k] = held[HF_CONTACT_B + 3 + k]
    diag[CD_PEN] = pen
    diag[CD_TIP_X] = ptx + sb[SH_LCG]
    diag[CD_TIP_Y] = tip_depth                 # relative to the (deflected) side
    diag[CD_TIP_Z] = ptz + sb[SH_KG]
    diag[CD_OVERRUN] = 1.0 if overrun else 0.0
    diag[CD_GRID_OUT] = 1.0 if grid_out else 0.0
    diag[CD_ACTIVE] = active
    diag[CD_VISITED] = visited
    diag[CD_DX_MIN] = xmin
    diag[CD_DX_MAX] = xmax
    diag[CD_DZ_MIN] = zmin
    diag[CD_DZ_MAX] = zmax
    vmx = U0x + Wy * qmz - Wz * qmy
    vmy = U0y + Wz * qmx - Wx * qmz
    vmz = U0z + Wx * qmy - Wy * qmx
    diag[CD_VN] = vmx * nx + vmy * ny + vmz * nz
    diag[CD_QX] = qmx
    diag[CD_QX + 1] = qmy
    diag[CD_QX + 2] = qmz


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
def crushed_volume(gg, grid):
    """Volume of side material the bulb passed through [m³]: Σ over the columns of the recorded depth
    (positive part) / cos(column, side normal) × the column's cross-section Δu·Δw."""
    cosa = abs(gg[GG_N] * gg[GG_D0] + gg[GG_N + 1] * gg[GG_D0 + 1] + gg[GG_N + 2] * gg[GG_D0 + 2])
    acc = 0.0
    for i in range(grid.shape[0]):
        for j in range(grid.shape[1]):
            if grid[i, j] > 0.0:
                acc += grid[i, j]
    return acc * gg[GG_DU] * gg[GG_DW] / cosa
