"""Tabulated front surfaces of the striking bow (docs/model.md §4; built by ``collsim.bows``).

The bow's front is x = x_ref − F(y, z) in A's body frame, F held as bicubic Hermite patches on a
regular node grid over y >= 0 (mirror symmetric: F(−y, z) = F(y, z)) and z, with a described
margin M (bilinear; M < 0 beyond the described bow).  Layout of a bow's block: ``layout.BT_*``.

Each function answers one question of the contact integrator (``collsim.kernels.contact``):

- :func:`table_eval`: F and its first and second derivatives at (y, z);
- :func:`face_point_table`: where a column of the crush grid meets the front (Newton along the
  column: the column runs along A's x axis at t = 0, so g(s) = x(s) − x_ref + F(y(s), z(s)) has
  g' = G·d ≈ 1 and converges in two or three steps);
- :func:`table_deepest`: the front point deepest along the side's normal (node scan, then Newton on
  the patches);
- :func:`table_footprint`: the crush-grid columns that can be in contact, and whether an
  undescribed part of the bow has entered the side (``bow_overrun``).
"""
import math

from ._jit import jit
from .layout import (BT_CELL, BT_HEAD, BT_HY, BT_HZ, BT_NY, BT_NZ, BT_SLOPE, BT_XREF, BT_Z0, CS_DOFF, CS_E1,
                     CS_E2, CS_NA, CS_Q0, CS_QM, CS_T, GG_DU, GG_DW, GG_NU, GG_NW, GG_U0, GG_W0, GG_Z_DECK,
                     GG_Z_KEEL)


@jit(inline="always")
def table_eval(bw, o, Y, Z):
    """(F, F_y, F_z, F_yy, F_yz, F_zz) of the block at ``o`` at body (Y, Z); the edge patches are
    extrapolated beyond the node grid."""
    ny = int(bw[o + BT_NY])
    nz = int(bw[o + BT_NZ])
    hy, z0, hz = bw[o + BT_HY], bw[o + BT_Z0], bw[o + BT_HZ]
    sg = 1.0
    ay = Y
    if Y < 0.0:
        sg = -1.0
        ay = -Y
    ty = ay / hy
    j = min(int(ty), ny - 2)
    uz = (Z - z0) / hz
    i = min(max(int(math.floor(uz)), 0), nz - 2)
    t = ty - j
    u = uz - i
    base = o + BT_HEAD + BT_CELL * (i * (ny - 1) + j)
    F = Ft = Fu = Ftt = Ftu = Fuu = 0.0
    for p in range(4):
        k = base + 4 * p
        a0, a1, a2, a3 = bw[k], bw[k + 1], bw[k + 2], bw[k + 3]
        c = a0 + u * (a1 + u * (a2 + u * a3))
        cu = a1 + u * (2.0 * a2 + 3.0 * u * a3)
        cuu = 2.0 * a2 + 6.0 * u * a3
        if p == 0:
            w, dw, d2w = 1.0, 0.0, 0.0
        elif p == 1:
            w, dw, d2w = t, 1.0, 0.0
        elif p == 2:
            w, dw, d2w = t * t, 2.0 * t, 2.0
        else:
            w, dw, d2w = t * t * t, 3.0 * t * t, 6.0 * t
        F += w * c
        Fu += w * cu
        Fuu += w * cuu
        Ft += dw * c
        Ftu += dw * cu
        Ftt += d2w * c
    return F, sg * Ft / hy, Fu / hz, Ftt / (hy * hy), sg * Ftu / (hy * hz), Fuu / (hz * hz)


@jit
def table_size(bw, o):
    """Length of the bow's block at ``o``: header, cell coefficients, node F and M, cell bounds."""
    ny = int(bw[o + BT_NY])
    nz = int(bw[o + BT_NZ])
    return BT_HEAD + (BT_CELL + 1) * (nz - 1) * (ny - 1) + 2 * ny * nz


@jit(inline="always")
def _node_offsets(bw, o):
    """(n_y, n_z, offset of the node F values, of the node margins, of the cells' lower bounds)."""
    ny = int(bw[o + BT_NY])
    nz = int(bw[o + BT_NZ])
    o_f = o + BT_HEAD + BT_CELL * (nz - 1) * (ny - 1)
    return ny, nz, o_f, o_f + ny * nz, o_f + 2 * ny * nz


@jit(inline="always")
def table_margin(bw, o, Y, Z):
    """Described margin at (Y, Z), bilinear in the node values (< 0: beyond the described bow)."""
    ny, nz, _, o_m, _ = _node_offsets(bw, o)
    ty = abs(Y) / bw[o + BT_HY]
    j = min(int(ty), ny - 2)
    uz = (Z - bw[o + BT_Z0]) / bw[o + BT_HZ]
    i = min(max(int(math.floor(uz)), 0), nz - 2)
    t = ty - j
    u = uz - i
    k = o_m + i * ny + j
    return ((1.0 - t) * (1.0 - u) * bw[k] + t * (1.0 - u) * bw[k + 1] + (1.0 - t) * u * bw[k + ny]
            + t * u * bw[k + ny + 1])


@jit(inline="always")
def table_inside(bw, o, Y, Z):
    """Within the block's (y, z) domain: outside it there is no bow (above its deck, beyond its
    widest waterline)."""
    z0 = bw[o + BT_Z0]
    return (abs(Y) <= (bw[o + BT_NY] - 1.0) * bw[o + BT_HY] and z0 <= Z
            and Z <= z0 + (bw[o + BT_NZ] - 1.0) * bw[o + BT_HZ])


@jit(inline="always")
def face_point_table(bw, o, X0, Y0, Z0, da0, da1, da2):
    """Where the column q(s) = (x_ref + X0, Y0, Z0) + s·d meets the front (A frame, d = (da0, da1,
    da2)): Newton on g(s) = X0 + s·d_x + F(Y0 + s·d_y, Z0 + s·d_z).  Returns (found, s, G·d, q_y,
    q_z, F_y, F_z, F_yy, F_yz, F_zz, margin); not found without a root (the caller weighs the
    cells at the domain's edges, :func:`edge_fraction`) or with one beyond the table's width that
    lies ahead of x_ref (no hull is ahead of the bow's foremost point: a root of the extrapolated
    patches, met by columns far from the bow once the ships have turned)."""
    hy = bw[o + BT_HY]
    tol = 1e-10 * (hy + bw[o + BT_HZ])
    F, Fy, Fz, Fyy, Fyz, Fzz = table_eval(bw, o, Y0, Z0)
    s = -(X0 + F) / da0
    gd = da0
    for _ in range(8):
        Y = Y0 + s * da1
        Z = Z0 + s * da2
        F, Fy, Fz, Fyy, Fyz, Fzz = table_eval(bw, o, Y, Z)
        gd = da0 + Fy * da1 + Fz * da2
        if gd <= 0.0:
            return False, s, gd, Y, Z, Fy, Fz, Fyy, Fyz, Fzz, -1.0
        ds = -(X0 + s * da0 + F) / gd
        s += ds
        if abs(ds) < tol:
            break
    Y = Y0 + s * da1
    Z = Z0 + s * da2
    if abs(Y) > (bw[o + BT_NY] - 1.0) * bw[o + BT_HY]:       # wider than the table: the hull goes on,
        if X0 + s * da0 > 0.0:       # not described -- unless the root lies ahead of the bow's foremost
            return False, s, gd, Y, Z, Fy, Fz, Fyy, Fyz, Fzz, -1.0   # point: the extrapolated patches'
        return True, s, gd, Y, Z, Fy, Fz, Fyy, Fyz, Fzz, -1.0        # own, no hull there
    return True, s, gd, Y, Z, Fy, Fz, Fyy, Fyz, Fzz, table_margin(bw, o, Y, Z)


@jit(inline="always")
def table_heights(bw, o):
    """The table's lowest and highest body z (the bow's lowest line and its deck)."""
    z0 = bw[o + BT_Z0]
    return z0, z0 + (bw[o + BT_NZ] - 1.0) * bw[o + BT_HZ]


@jit(inline="always")
def edge_fraction(bw, o, Z, dZ):
    """Part of an element (its face point at height Z, spanning dZ over the cell) within the table's
    heights: the bow ends at its deck and at its lowest line, and an element across that edge
    carries its inside part only (linear over the cell, like the coverage of the side plane).
    Beyond the table's width the hull goes on undescribed (:func:`face_point_table`)."""
    z0, z1 = table_heights(bw, o)
    if dZ > 0.0:
        return min(max(0.5 + (z1 - Z) / dZ, 0.0), 1.0) * min(max(0.5 + (Z - z0) / dZ, 0.0), 1.0)
    return 1.0 if z0 <= Z <= z1 else 0.0


@jit
def table_deepest(bw, o, cs):
    """The front point deepest along the side's inward normal n_A (A frame): the best node, then
    Newton steps on φ(y, z) = n_x·(x_ref − F) + n_y·y + n_z·z (each at most a node spacing, kept
    inside the domain).  Writes CS_QM; returns φ at that point."""
    ny, nz, o_f, _, _ = _node_offsets(bw, o)
    hy, z0, hz, xref = bw[o + BT_HY], bw[o + BT_Z0], bw[o + BT_HZ], bw[o + BT_XREF]
    nx, nyv, nzv = cs[CS_NA], cs[CS_NA + 1], cs[CS_NA + 2]
    best = -math.inf
    by = 0.0
    bz = z0
    for i in range(nz):
        z = z0 + i * hz
        for j in range(ny):
            y = j * hy
            base = nx * (xref - bw[o_f + i * ny + j]) + nzv * z
            for sgn in (1.0, -1.0):
                ph = base + nyv * sgn * y
                if ph > best:
                    best = ph
                    by = sgn * y
                    bz = z
    y, z = by, bz
    step_max = max(hy, hz)
    for _ in range(4):
        F, Fy, Fz, Fyy, Fyz, Fzz = table_eval(bw, o, y, z)
        gy = nyv - nx * Fy
        gz = nzv - nx * Fz
        # −∇²φ = n_x·H; Newton: Δ = (n_x H)⁻¹ ∇φ
        h11, h12, h22 = nx * Fyy, nx * Fyz, nx * Fzz
        det = h11 * h22 - h12 * h12
        if not (det > 0.0 and h11 > 0.0):
            break
        dy = (h22 * gy - h12 * gz) / det
        dz = (h11 * gz - h12 * gy) / det
        if abs(dy) > step_max or abs(dz) > step_max or not table_inside(bw, o, y + dy, z + dz):
            break
        y += dy
        z += dz
        if abs(dy) + abs(dz) < 1e-12 * step_max:
            break
    F = table_eval(bw, o, y, z)[0]
    ph = nx * (xref - F) + nyv * y + nzv * z
    if ph < best:                       # the refinement must not lose the node's depth (a crease)
        y, z = by, bz
        F = bw[o_f + int(round((bz - z0) / hz)) * ny + int(round(abs(by) / hy))]
        ph = best
    cs[CS_QM] = xref - F
    cs[CS_QM + 1] = y
    cs[CS_QM + 2] = z
    return ph


@jit
def table_footprint(bw, o, gg, RBA, cs):
    """Columns (i0:i1, j0:j1) that can be in contact: the bounding box in the grid's (u, w) of the
    table cells that can reach into the side — the depth n_x·(x_ref − F) + n_y·y + n_z·z + d_off
    bounded above by the cell's lower bound of F and its corners' linear part — widened by what the
    front between the corners can add and a crush-grid cell, clipped to the grid.  Returns (i0, i1, j0, j1, grid_out,
    overrun): overrun when a node beyond the described bow lies in the side between B's keel and
    deck."""
    ny, nz, o_f, o_m, o_c = _node_offsets(bw, o)
    hy, z0, hz, xref = bw[o + BT_HY], bw[o + BT_Z0], bw[o + BT_HZ], bw[o + BT_XREF]
    nx, nyv, nzv = cs[CS_NA], cs[CS_NA + 1], cs[CS_NA + 2]
    d_off = cs[CS_DOFF]
    q0x, q0y, q0z = cs[CS_Q0], cs[CS_Q0 + 1], cs[CS_Q0 + 2]
    e1x, e1y, e1z = cs[CS_E1], cs[CS_E1 + 1], cs[CS_E1 + 2]
    e2x, e2y, e2z = cs[CS_E2], cs[CS_E2 + 1], cs[CS_E2 + 2]
    t2 = cs[CS_T + 2]
    zk, zd = gg[GG_Z_KEEL], gg[GG_Z_DECK]
    umin = wmin = math.inf
    umax = wmax = -math.inf
    overrun = False
    lin_z = max(nzv * hz, 0.0)              # the larger of n_z·z at a cell's two heights, above the lower
    for i in range(nz - 1):
        z = z0 + i * hz
        for j in range(ny - 1):
            y = j * hy
            fmin = bw[o_c + i * (ny - 1) + j]
            top = nx * (xref - fmin) + nzv * z + lin_z + d_off
            for sgn in (1.0, -1.0):
                # n_y·y is largest at the cell's outer (sgn·n_y > 0) or inner edge
                if top + max(nyv * sgn * y, nyv * sgn * (y + hy)) <= 0.0:
                    continue
                for ci in range(2):
                    for cj in range(2):
                        k = (i + ci) * ny + j + cj
                        x = xref - bw[o_f + k]
                        yy = sgn * (y + cj * hy)
                        zz = z + ci * hz
                        rx, ry, rz = x - q0x, yy - q0y, zz - q0z
                        u = rx * e1x + ry * e1y + rz * e1z
                        w = rx * e2x + ry * e2y + rz * e2z
                        umin = min(umin, u)
                        umax = max(umax, u)
                        wmin = min(wmin, w)
                        wmax = max(wmax, w)
                        if bw[o_m + k] < 0.0 and nx * x + nyv * yy + nzv * zz + d_off > 0.0:
                            pz = RBA[2, 0] * x + RBA[2, 1] * yy + RBA[2, 2] * zz + t2
                            if zk <= pz <= zd:
                                overrun = True
    if umin > umax:
        return 0, 0, 0, 0, False, False
    # inside a cell the front lies up to slope·spacing behind its corners, which moves its (u, w) by
    # that times the grid vectors' x components (small: the relative rotation of the ships)
    step = (abs(e1x) + abs(e2x)) * bw[o + BT_SLOPE] * max(hy, hz)
    i0, i1, j0, j1, grid_out = grid_box(gg, umin - step, umax + step, wmin - step, wmax + step)
    return i0, i1, j0, j1, grid_out, overrun


@jit(inline="always")
def grid_box(gg, ulo, uhi, wlo, whi):
    """Crush-grid columns (i0:i1, j0:j1) covering u in [ulo, uhi], w in [wlo, whi] and a cell more on
    every side, clipped to the grid; grid_out when it had to be clipped."""
    du, dw, u0, w0 = gg[GG_DU], gg[GG_DW], gg[GG_U0], gg[GG_W0]
    nu, nw = int(gg[GG_NU]), int(gg[GG_NW])
    i0 = int(math.floor((ulo - u0) / du)) - 1
    i1 = int(math.ceil((uhi - u0) / du)) + 1
    j0 = int(math.floor((wlo - w0) / dw)) - 1
    j1 = int(math.ceil((whi - w0) / dw)) + 1
    grid_out = False
    if i0 < 0 or j0 < 0 or i1 > nu or j1 > nw:
        grid_out = True
        i0 = max(i0, 0)
        j0 = max(j0, 0)
        i1 = min(i1, nu)
        j1 = min(j1, nw)
    return i0, i1, j0, j1, grid_out
