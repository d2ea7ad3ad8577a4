"""Tabulated front surfaces of the striking bow (docs/model.md §4; built by ``collsim.bows``).

The bow's front is x = x_ref − F(y, z) in A's body frame, F held as bicubic Hermite patches on a
regular node grid over y >= 0 (mirror symmetric: F(−y, z) = F(y, z)) and z, with a described
margin M (bilinear; M < 0 beyond the described bow).  Layout of a bow's block: ``layout.BT_*``.

Each function answers one question of the contact integrator (``collsim.kernels.contact``):

- :func:`table_eval`: F and its first and second derivatives at (y, z);
- :func:`face_point_table`: where a column of the crush grid meets the front (Newton along the
  column, from the root of g's quadratic model at the column's start: the column runs along A's x
  axis at t = 0, so g(s) = x(s) − x_ref + F(y(s), z(s)) has g' = G·d ≈ 1; most columns take two
  evaluations of the patches);
- :func:`table_deepest`: the front point deepest along the side's normal (node scan, then Newton on
  the patches);
- :func:`table_footprint`: the crush-grid columns that can be in contact, and whether an
  undescribed part of the bow has entered the side (``bow_overrun``).
"""
import math

from ._jit import jit
from .layout import (BT_BLOCK, BT_CELL, BT_DEV, BT_HEAD, BT_HY, BT_HZ, BT_NY, BT_NZ, BT_XREF, BT_Z0, CS_DOFF, CS_E1,
                     CS_E2, CS_NA, CS_Q0, CS_QM, CS_T, CS_TABLE, GG_DU, GG_DW, GG_NU, GG_NW, GG_U0, GG_W0, GG_Z_DECK,
                     GG_Z_KEEL)

#: the table's Newton (:func:`face_point_table`) ends at a step that leaves an error below
#: NEWTON_TOL × the node spacings by the patch's own curvature, if the step is below NEWTON_STEP ×
#: the node spacings (the gradient is then carried over it at first order)
NEWTON_TOL = 1e-12
NEWTON_STEP = 1e-4


@jit(inline="always")
def _cubic(bw, k, u):
    """The cubic a0 + a1·u + a2·u² + a3·u³ of the coefficients at ``k`` and its first two derivatives
    in u (Horner)."""
    a0, a1, a2, a3 = bw[k], bw[k + 1], bw[k + 2], bw[k + 3]
    return a0 + u * (a1 + u * (a2 + u * a3)), a1 + u * (2.0 * a2 + 3.0 * u * a3), 2.0 * a2 + 6.0 * u * a3


@jit(inline="always")
def table_eval(bw, o, Y, Z):
    """(F, F_y, F_z, F_yy, F_yz, F_zz) of the block at ``o`` at body (Y, Z); the edge patches are
    extrapolated beyond the node grid.  A cell's F is Σ_p t^p c_p(u), c_p a cubic in u: the four
    cubics and their u-derivatives, then the sums over p by Horner in t, written out (a loop over p
    with its weights t^p cost half as much again, timed alone), and the scaling by the reciprocal
    spacings."""
    ny = int(bw[o + BT_NY])
    nz = int(bw[o + BT_NZ])
    hy, z0, hz = bw[o + BT_HY], bw[o + BT_Z0], bw[o + BT_HZ]
    ihy = 1.0 / hy
    ihz = 1.0 / hz
    sg = 1.0
    ay = Y
    if Y < 0.0:
        sg = -1.0
        ay = -Y
    ty = ay * ihy
    j = min(int(ty), ny - 2)
    uz = (Z - z0) * ihz
    i = min(max(int(math.floor(uz)), 0), nz - 2)
    t = ty - j
    u = uz - i
    base = o + BT_HEAD + BT_CELL * (i * (ny - 1) + j)
    c0, c0u, c0uu = _cubic(bw, base, u)
    c1, c1u, c1uu = _cubic(bw, base + 4, u)
    c2, c2u, c2uu = _cubic(bw, base + 8, u)
    c3, c3u, c3uu = _cubic(bw, base + 12, u)
    F = c0 + t * (c1 + t * (c2 + t * c3))
    Fu = c0u + t * (c1u + t * (c2u + t * c3u))
    Fuu = c0uu + t * (c1uu + t * (c2uu + t * c3uu))
    Ft = c1 + t * (2.0 * c2 + 3.0 * t * c3)
    Ftu = c1u + t * (2.0 * c2u + 3.0 * t * c3u)
    Ftt = 2.0 * c2 + 6.0 * t * c3
    return F, sg * Ft * ihy, Fu * ihz, Ftt * (ihy * ihy), sg * Ftu * (ihy * ihz), Fuu * (ihz * ihz)


@jit
def table_size(bw, o):
    """Length of the bow's block at ``o``: header, cell coefficients, node F and M, cell bounds."""
    _, _, _, _, cby, cbz, o_cb = _blocks(bw, o)
    return o_cb + cby * cbz - o


@jit(inline="always")
def rows_offset(cs):
    """Where a table bow's rows' column ranges (:func:`table_footprint`) start in the contact scratch
    ``cs``: behind the bow's block, copied there from CS_TABLE (``collsim.kernels.case.contact_scratch``)."""
    return CS_TABLE + table_size(cs, CS_TABLE)


@jit(inline="always")
def _node_offsets(bw, o):
    """(n_y, n_z, offset of the node F values, of the node margins, of the cells' lower bounds)."""
    ny = int(bw[o + BT_NY])
    nz = int(bw[o + BT_NZ])
    o_f = o + BT_HEAD + BT_CELL * (nz - 1) * (ny - 1)
    return ny, nz, o_f, o_f + ny * nz, o_f + 2 * ny * nz


@jit(inline="always")
def _blocks(bw, o):
    """(node blocks along y, along z, offset of their least node F, of their largest, cell blocks
    along y, along z, offset of their least cell bound): blocks of BT_BLOCK × BT_BLOCK, row-major."""
    ny, nz, _, _, o_c = _node_offsets(bw, o)
    nby = (ny + BT_BLOCK - 1) // BT_BLOCK
    nbz = (nz + BT_BLOCK - 1) // BT_BLOCK
    o_lo = o_c + (nz - 1) * (ny - 1)
    return (nby, nbz, o_lo, o_lo + nby * nbz, (ny + BT_BLOCK - 2) // BT_BLOCK,
            (nz + BT_BLOCK - 2) // BT_BLOCK, o_lo + 2 * nby * nbz)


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
    da2)): Newton on g(s) = X0 + s·d_x + F(Y0 + s·d_y, Z0 + s·d_z), g' = G·d, g'' = dᵀHd (H the
    (y, z) Hessian of F).  The first step goes from s = 0 to the nearer root of g's quadratic model
    there (its linear one's if the quadratic has none); a step ds taken at a later evaluation ends the
    iteration when the root is then known to its square (|ds| < 1e-8 L, L = the table's node spacings
    h_y + h_z), or when the error it leaves, ½·g''·ds²/g' by that evaluation's own curvature, is below
    NEWTON_TOL·L and the step below NEWTON_STEP·L; the gradient is carried over that last step at
    first order (G + ds·H·d).  Most columns end at the second evaluation (docs/model.md §4).  Returns (found,
    s, G·d, q_y, q_z, F_y, F_z, F_yy, F_yz, F_zz, margin); not found without a root (the caller weighs the
    cells at the domain's edges, :func:`edge_fraction`) or with one beyond the table's width that
    lies ahead of x_ref (no hull is ahead of the bow's foremost point: a root of the extrapolated
    patches, met by columns far from the bow once the ships have turned)."""
    hy = bw[o + BT_HY]
    ln = hy + bw[o + BT_HZ]
    tol = 1e-8 * ln
    F, Fy, Fz, Fyy, Fyz, Fzz = table_eval(bw, o, Y0, Z0)
    gd = da0 + Fy * da1 + Fz * da2
    g0 = X0 + F
    disc = gd * gd - 2.0 * (Fyy * da1 * da1 + 2.0 * Fyz * da1 * da2 + Fzz * da2 * da2) * g0
    if gd > 0.0 and disc > 0.0:
        s = -2.0 * g0 / (gd + math.sqrt(disc))   # the quadratic's nearer root, without cancellation
    else:
        s = -g0 / (gd if gd > 0.0 else da0)
    for _ in range(8):
        Y = Y0 + s * da1
        Z = Z0 + s * da2
        F, Fy, Fz, Fyy, Fyz, Fzz = table_eval(bw, o, Y, Z)
        gd = da0 + Fy * da1 + Fz * da2
        if gd <= 0.0:
            return False, s, gd, Y, Z, Fy, Fz, Fyy, Fyz, Fzz, -1.0
        ds = -(X0 + s * da0 + F) / gd
        s += ds
        hdy = Fyy * da1 + Fyz * da2
        hdz = Fyz * da1 + Fzz * da2
        if abs(ds) < tol or (abs(ds) < NEWTON_STEP * ln            # or the error the step leaves:
                             and 0.5 * abs(hdy * da1 + hdz * da2) * ds * ds < NEWTON_TOL * ln * gd):
            Fy += ds * hdy
            Fz += ds * hdz
            gd = da0 + Fy * da1 + Fz * da2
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


@jit(inline="always")
def _block_range(b, per_row, rows, cols):
    """Rows and columns (i_lo:i_hi, j_lo:j_hi) of block ``b`` of a row-major tiling of rows × cols
    (nodes or cells) by BT_BLOCK × BT_BLOCK, ``per_row`` blocks to a row."""
    bi = b // per_row
    bj = b - bi * per_row
    i_lo, j_lo = bi * BT_BLOCK, bj * BT_BLOCK
    return i_lo, min(i_lo + BT_BLOCK, rows), j_lo, min(j_lo + BT_BLOCK, cols)


@jit(inline="always")
def _node_block(bw, o, b):
    """Node rows and columns (i_lo:i_hi, j_lo:j_hi) of node block ``b``."""
    ny, nz, _, _, _ = _node_offsets(bw, o)
    return _block_range(b, _blocks(bw, o)[0], nz, ny)


@jit(inline="always")
def _node_block_bound(bw, o, b, nx, nyv, nzv):
    """An upper bound of φ = n_x·(x_ref − F) + n_y·(±y) + n_z·z over the nodes of node block ``b``,
    summed in the order the node scan sums φ (floating-point addition and products are monotone,
    so no node of the block exceeds it, to the last bit)."""
    _, _, o_lo, o_hi, _, _, _ = _blocks(bw, o)
    i_lo, i_hi, _, j_hi = _node_block(bw, o, b)
    hy, z0, hz, xref = bw[o + BT_HY], bw[o + BT_Z0], bw[o + BT_HZ], bw[o + BT_XREF]
    f = bw[o_lo + b] if nx >= 0.0 else bw[o_hi + b]
    zt = max(nzv * (z0 + i_lo * hz), nzv * (z0 + (i_hi - 1) * hz))
    return nx * (xref - f) + zt + abs(nyv) * ((j_hi - 1) * hy)


@jit(inline="always")
def _scan_node_block(bw, o, b, nx, nyv, nzv, best, key, by, bz):
    """The node scan over block ``b``: the largest φ, ties to the node the full scan meets first
    (row i, then j, then +y before −y: the smallest ``key``)."""
    ny, _, o_f, _, _ = _node_offsets(bw, o)
    hy, z0, hz, xref = bw[o + BT_HY], bw[o + BT_Z0], bw[o + BT_HZ], bw[o + BT_XREF]
    i_lo, i_hi, j_lo, j_hi = _node_block(bw, o, b)
    for i in range(i_lo, i_hi):
        z = z0 + i * hz
        for j in range(j_lo, j_hi):
            y = j * hy
            base = nx * (xref - bw[o_f + i * ny + j]) + nzv * z
            for m in range(2):
                sgn = 1.0 - 2.0 * m
                ph = base + nyv * sgn * y
                k = 2 * (i * ny + j) + m
                if ph > best or (ph == best and k < key):
                    best, key, by, bz = ph, k, sgn * y, z
    return best, key, by, bz


@jit(inline="always")
def deepest_node(bw, o, nx, nyv, nzv):
    """(φ, y, z) of the node deepest along (n_x, n_y, n_z), exactly the full scan's node: the block
    of the largest bound is scanned first and sets the bar, then only the blocks whose bound reaches
    it (a handful near the deepest point instead of every node)."""
    nby, nbz, _, _, _, _, _ = _blocks(bw, o)
    first = 0
    top = -math.inf
    for b in range(nby * nbz):
        bound = _node_block_bound(bw, o, b, nx, nyv, nzv)
        if bound > top:
            top, first = bound, b
    best, key, by, bz = _scan_node_block(bw, o, first, nx, nyv, nzv, -math.inf, -1, 0.0, bw[o + BT_Z0])
    for b in range(nby * nbz):
        if b != first and _node_block_bound(bw, o, b, nx, nyv, nzv) >= best:
            best, key, by, bz = _scan_node_block(bw, o, b, nx, nyv, nzv, best, key, by, bz)
    return best, by, bz


@jit
def table_deepest(bw, o, cs):
    """The front point deepest along the side's inward normal n_A (A frame): the best node
    (:func:`deepest_node`), then Newton steps on φ(y, z) = n_x·(x_ref − F) + n_y·y + n_z·z (each at
    most a node spacing, kept inside the domain).  Writes CS_QM; returns φ at that point."""
    ny, nz, o_f, _, _ = _node_offsets(bw, o)
    hy, z0, hz, xref = bw[o + BT_HY], bw[o + BT_Z0], bw[o + BT_HZ], bw[o + BT_XREF]
    nx, nyv, nzv = cs[CS_NA], cs[CS_NA + 1], cs[CS_NA + 2]
    best, by, bz = deepest_node(bw, o, nx, nyv, nzv)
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


@jit(inline="always")
def _cell_block(bw, o, b):
    """Cell rows and columns (i_lo:i_hi, j_lo:j_hi) of cell block ``b``."""
    ny, nz, _, _, _ = _node_offsets(bw, o)
    return _block_range(b, _blocks(bw, o)[4], nz - 1, ny - 1)


@jit(inline="always")
def _cell_reach(fmin, za, zb, ya, yb, xref, nx, nyv, nzv, d_off, sgn):
    """An upper bound of the depth into the side over the cells between heights za … zb and
    y-distances ya … yb (one cell or a block of them) whose front is nowhere ahead of x_ref − fmin
    (needs n_x >= 0): the larger of n_z·z at its two heights, of n_y·(±y) at its inner and outer
    edges.  A block's bound, summed in the same order from terms no smaller than its cells' (the
    node coordinates are monotone in their index, and so are the products), is no smaller than any
    of theirs, to the last bit."""
    top = nx * (xref - fmin) + max(nzv * za, nzv * zb) + d_off
    return top + max(nyv * sgn * ya, nyv * sgn * yb)


#: length of the node scratch of :func:`table_footprint`: (u, w, overrun) of a block's nodes
FOOTPRINT_NODES = 3 * (BT_BLOCK + 1) * (BT_BLOCK + 1)


@jit
def table_footprint(bw, o, gg, RBA, cs, rows, nodes):
    """Columns that can be in contact: each table cell that can reach into the side — the depth
    n_x·(x_ref − F) + n_y·y + n_z·z + d_off bounded above by the cell's lower bound of F and its
    corners' linear part (:func:`_cell_reach`; whole blocks of cells skipped by their own bound) —
    adds the grid box of its corners' (u, w), widened by what the front between the corners can
    add (a point of the cell lies at its corners' bilinear interpolation in (u, w) but for its x,
    which departs from theirs by at most the table's BT_DEV, ``collsim.bows.FrontTable.bilinear_deviation``),
    clipped to the grid: the crush cells its projection along the columns can overlap.  ``rows``
    (2·n_u) receives per grid row i the columns [rows[2i], rows[2i + 1]) that hold the boxes crossing
    it (empty: n_w, 0); a column outside them is outside every reaching cell's box (the contact is
    not rectangular in the grid: a bulb below a stem), so no part of the front in the side lies in
    its cell.  No margin cell is added: the columns it added (29 % of those visited on the
    bulb-and-stem member) had their whole cell outside the side (docs/model.md §4).  The corners'
    (u, w) are computed once for each node of a block with a reaching cell, into ``nodes``
    (FOOTPRINT_NODES), where each cell computed its own four (neighbouring cells share them).
    Returns (i0, i1, j0, j1, grid_out, overrun, count): the rows' bounding box, grid_out when a cell's
    box had to be clipped, overrun when a node beyond the described bow lies in the side between B's
    keel and deck, and the number of columns the rows hold (the columns the contact visits)."""
    ny, _, _, _, o_c = _node_offsets(bw, o)
    _, _, _, _, cby, cbz, o_cb = _blocks(bw, o)
    hy, z0, hz, xref = bw[o + BT_HY], bw[o + BT_Z0], bw[o + BT_HZ], bw[o + BT_XREF]
    nx, nyv, nzv = cs[CS_NA], cs[CS_NA + 1], cs[CS_NA + 2]
    d_off = cs[CS_DOFF]
    nu, nw = int(gg[GG_NU]), int(gg[GG_NW])
    u0, w0, idu, idw = gg[GG_U0], gg[GG_W0], 1.0 / gg[GG_DU], 1.0 / gg[GG_DW]
    big = 1e18
    for k in range(nu):
        rows[2 * k] = big
        rows[2 * k + 1] = -big
    # inside a cell the front departs from its corners' bilinear interpolation by at most BT_DEV
    # along x, which moves its (u, w) from the corners' interpolation by that times the grid vectors'
    # x components (small: the relative rotation of the ships)
    step = (abs(cs[CS_E1]) + abs(cs[CS_E2])) * bw[o + BT_DEV]
    grid_out = False
    overrun = False
    for b in range(cby * cbz):
        i_lo, i_hi, j_lo, j_hi = _cell_block(bw, o, b)
        for sgn in (1.0, -1.0):
            if nx >= 0.0 and _cell_reach(bw[o_cb + b], z0 + i_lo * hz, z0 + i_hi * hz, j_lo * hy,
                                         j_hi * hy, xref, nx, nyv, nzv, d_off, sgn) <= 0.0:
                continue
            filled = False
            for i in range(i_lo, i_hi):
                za, zb = z0 + i * hz, z0 + (i + 1) * hz
                for j in range(j_lo, j_hi):
                    if _cell_reach(bw[o_c + i * (ny - 1) + j], za, zb, j * hy, (j + 1) * hy, xref, nx, nyv,
                                   nzv, d_off, sgn) <= 0.0:
                        continue
                    if not filled:                  # the block's nodes, once the block has a reaching cell
                        _block_nodes(bw, o, gg, RBA, cs, i_lo, i_hi, j_lo, j_hi, sgn, nodes)
                        filled = True
                    umin, umax, wmin, wmax, corner_overrun = _cell_box(nodes, i - i_lo, j - j_lo)
                    overrun = overrun or corner_overrun
                    ia = int(math.floor((umin - step - u0) * idu))
                    ib = int(math.ceil((umax + step - u0) * idu))
                    ja = int(math.floor((wmin - step - w0) * idw))
                    jb = int(math.ceil((wmax + step - w0) * idw))
                    if ia < 1 or ja < 1 or ib > nu - 1 or jb > nw - 1:
                        grid_out = True             # within a cell of the grid's edge (as grid_box)
                    ia = max(ia, 0)
                    ib = min(ib, nu)
                    if ib <= ia:
                        continue
                    for r in range(ia, ib):
                        if ja < rows[2 * r]:
                            rows[2 * r] = ja
                        if jb > rows[2 * r + 1]:
                            rows[2 * r + 1] = jb
    i0, i1, j0, j1, count = _close_rows(rows, nu, nw, big)
    return i0, i1, j0, j1, grid_out, overrun, count


@jit(inline="always")
def _close_rows(rows, nu, nw, big):
    """The rows' column ranges of :func:`table_footprint` (``big`` where none) clipped to the grid
    (n_w columns), empty rows as (n_w, 0) (all of them when no cell reached: every range stays
    (big, −big)).  Returns the rows' bounding box (i0, i1, j0, j1), (0, 0, 0, 0) when empty, and the
    number of columns the rows hold."""
    i0, i1, j0, j1 = nu, 0, nw, 0
    count = 0
    for r in range(nu):
        lo = max(rows[2 * r], 0.0)
        hi = min(rows[2 * r + 1], float(nw))
        if hi <= lo:
            rows[2 * r] = nw
            rows[2 * r + 1] = 0
            continue
        rows[2 * r] = lo
        rows[2 * r + 1] = hi
        count += int(hi) - int(lo)
        i0, i1, j0, j1 = min(i0, r), max(i1, r + 1), min(j0, int(lo)), max(j1, int(hi))
    if i1 <= i0:
        return 0, 0, 0, 0, 0
    return i0, i1, j0, j1, count


@jit(inline="always")
def _block_nodes(bw, o, gg, RBA, cs, i_lo, i_hi, j_lo, j_hi, sgn, nodes):
    """(u, w, overrun) of the nodes i_lo … i_hi, j_lo … j_hi (a cell block's, its far edges included)
    on the sgn side into ``nodes``, row-major (BT_BLOCK + 1 to a row): their (u, w) in the crush grid,
    overrun 1 for a node beyond the described bow that lies in the side between B's keel and deck."""
    ny, _, o_f, o_m, _ = _node_offsets(bw, o)
    hy, z0, hz, xref = bw[o + BT_HY], bw[o + BT_Z0], bw[o + BT_HZ], bw[o + BT_XREF]
    nx, nyv, nzv = cs[CS_NA], cs[CS_NA + 1], cs[CS_NA + 2]
    for i in range(i_lo, i_hi + 1):
        zz = z0 + i * hz
        for j in range(j_lo, j_hi + 1):
            k = i * ny + j
            x = xref - bw[o_f + k]
            yy = sgn * (j * hy)
            rx, ry, rz = x - cs[CS_Q0], yy - cs[CS_Q0 + 1], zz - cs[CS_Q0 + 2]
            q = 3 * ((i - i_lo) * (BT_BLOCK + 1) + j - j_lo)
            nodes[q] = rx * cs[CS_E1] + ry * cs[CS_E1 + 1] + rz * cs[CS_E1 + 2]
            nodes[q + 1] = rx * cs[CS_E2] + ry * cs[CS_E2 + 1] + rz * cs[CS_E2 + 2]
            nodes[q + 2] = 0.0
            if bw[o_m + k] < 0.0 and nx * x + nyv * yy + nzv * zz + cs[CS_DOFF] > 0.0:
                pz = RBA[2, 0] * x + RBA[2, 1] * yy + RBA[2, 2] * zz + cs[CS_T + 2]
                if gg[GG_Z_KEEL] <= pz <= gg[GG_Z_DECK]:
                    nodes[q + 2] = 1.0


@jit(inline="always")
def _cell_box(nodes, ci, cj):
    """(u_min, u_max, w_min, w_max, overrun) of the four corners of the block's cell (ci, cj) from
    :func:`_block_nodes`."""
    q = 3 * (ci * (BT_BLOCK + 1) + cj)
    r = q + 3 * (BT_BLOCK + 1)
    ua, ub, uc, ud = nodes[q], nodes[q + 3], nodes[r], nodes[r + 3]
    wa, wb, wc, wd = nodes[q + 1], nodes[q + 4], nodes[r + 1], nodes[r + 4]
    over = nodes[q + 2] + nodes[q + 5] + nodes[r + 2] + nodes[r + 5] > 0.0
    return (min(min(ua, ub), min(uc, ud)), max(max(ua, ub), max(uc, ud)), min(min(wa, wb), min(wc, wd)),
            max(max(wa, wb), max(wc, wd)), over)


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
