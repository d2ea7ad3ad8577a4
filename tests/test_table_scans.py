"""The front table's two scans (``collsim.kernels.fronts``): the deepest node and the footprint skip
whole blocks of nodes and cells by their bounds; they must give what the scan of every node and cell
gives, to the last bit, whatever the side's orientation — checked against naive NumPy scans — and the
footprint must hold every point of the front that is in the side (dense sampling of the patches)."""
import copy
import math

import numpy as np
import pytest

import collsim
from collsim.bows import _bernstein, front_table, table_rows
from collsim.kernels import layout as L
from collsim.kernels.fronts import FOOTPRINT_NODES, deepest_node, table_footprint
from collsim.model import scenario_from_dict
from collsim.model.scenario import read_toml
from helpers import SCENARIOS, paraboloid_waterlines

STEM = SCENARIOS / "full_scale_cargo_ship_into_product_tanker.toml"


def lines_plan_ship():
    d = copy.deepcopy(read_toml(SCENARIOS / "model_scale_oblique_60.toml"))
    d["striking"]["bow"] = paraboloid_waterlines(d["striking"]["bow"])
    return scenario_from_dict(d).striking


SHIPS = {"bulb_and_stem": lambda: collsim.load_scenario(STEM).striking, "lines_plan": lines_plan_ship}


@pytest.fixture(scope="module", params=sorted(SHIPS))
def table(request):
    tab = front_table(SHIPS[request.param]())
    return tab, table_rows(tab)


def normals(rng, n, sign=1.0):
    """Side normals in A's frame: mostly along x (the bow hits the side), tilted up to 60°."""
    out = []
    for _ in range(n):
        v = np.array([sign * rng.uniform(0.5, 1.0), rng.uniform(-0.8, 0.8), rng.uniform(-0.5, 0.5)])
        out.append(v / np.linalg.norm(v))
    return out


def naive_deepest(tab, n):
    """Every node, both sides of the centre plane, in the kernel's order; ties to the first."""
    y = np.arange(tab.ny) * tab.hy
    z = tab.z0 + np.arange(tab.nz) * tab.hz
    best, arg = -math.inf, None
    base = n[0] * (tab.x_ref - tab.F) + n[2] * z[:, None]
    for sgn in (1.0, -1.0):
        ph = base + n[1] * sgn * y[None, :]
        k = np.unravel_index(np.argmax(ph), ph.shape)
        # the kernel meets (i, j, +) before (i, j, −): keep + on equal values at the same node or earlier
        if ph[k] > best or (ph[k] == best and (k[0] * tab.ny + k[1]) < (arg[0] * tab.ny + arg[1])):
            best, arg = ph[k], (k[0], k[1], sgn)
    return best, arg[2] * y[arg[1]], z[arg[0]]


def test_the_deepest_node_is_the_full_scans_to_the_last_bit(table):
    tab, rows = table
    rng = np.random.default_rng(7)
    for sign in (1.0, -1.0):                     # a side facing the bow, and one behind it (no pruning bound)
        for n in normals(rng, 40, sign):
            got = deepest_node(rows, 0, n[0], n[1], n[2])
            assert got == naive_deepest(tab, n)
    # the symmetric normal: the two sides of the centre plane tie at every node (the + side is kept)
    got = deepest_node(rows, 0, 1.0, 0.0, 0.0)
    assert got == naive_deepest(tab, np.array([1.0, 0.0, 0.0]))
    assert math.copysign(1.0, got[1]) == 1.0


def frame(rng, tab, n):
    """A contact scratch and grid for a side with normal n whose plane cuts the bow 2–95 % of the
    table's depth behind its deepest node, the grid's vectors across n, no clipping."""
    ph, _, _ = deepest_node(table_rows(tab), 0, *n)
    span = float(tab.F.max() - tab.F.min())
    cs = np.zeros(L.N_CS)
    cs[L.CS_NA:L.CS_NA + 3] = n
    cs[L.CS_DOFF] = -ph + rng.uniform(0.02, 0.95) * span
    e1 = np.cross(n, [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    cs[L.CS_E1:L.CS_E1 + 3], cs[L.CS_E2:L.CS_E2 + 3] = e1, e2
    cs[L.CS_Q0:L.CS_Q0 + 3] = [tab.x_ref, 0.0, tab.z0]
    cs[L.CS_T + 2] = rng.uniform(-2.0, 2.0)
    gg = np.zeros(L.N_GRID)
    gg[L.GG_DU] = gg[L.GG_DW] = 0.1
    gg[L.GG_U0] = gg[L.GG_W0] = -100.0
    gg[L.GG_NU] = gg[L.GG_NW] = 2000
    gg[L.GG_Z_KEEL], gg[L.GG_Z_DECK] = tab.z0 + 0.3 * (tab.nz - 1) * tab.hz, tab.z0 + (tab.nz - 1) * tab.hz
    return cs, gg


def naive_footprint(tab, cs, gg, RBA):
    """Every cell's bound (the kernel's formula); each passing cell's own four corners' (u, w), widened
    and put on the grid as table_footprint does for each reaching cell (after _cell_box); the
    rows' column ranges their union, the box their bounding box."""
    n, d_off = cs[L.CS_NA:L.CS_NA + 3], cs[L.CS_DOFF]
    q0, e1, e2 = cs[L.CS_Q0:L.CS_Q0 + 3], cs[L.CS_E1:L.CS_E1 + 3], cs[L.CS_E2:L.CS_E2 + 3]
    y = np.arange(tab.ny) * tab.hy
    z = tab.z0 + np.arange(tab.nz) * tab.hz
    step = (abs(e1[0]) + abs(e2[0])) * tab.bilinear_deviation
    du, u0 = gg[L.GG_DU], gg[L.GG_U0]
    nu, nw = int(gg[L.GG_NU]), int(gg[L.GG_NW])
    rows = {}
    overrun = False
    for i in range(tab.nz - 1):
        for j in range(tab.ny - 1):
            for sgn in (1.0, -1.0):
                top = n[0] * (tab.x_ref - tab.cell_min[i, j]) + max(n[2] * z[i], n[2] * z[i + 1]) + d_off
                if top + max(n[1] * sgn * y[j], n[1] * sgn * y[j + 1]) <= 0.0:
                    continue
                u, w = [], []
                for ci in range(2):
                    for cj in range(2):
                        p = np.array([tab.x_ref - tab.F[i + ci, j + cj], sgn * y[j + cj], z[i + ci]])
                        u.append((p - q0) @ e1)
                        w.append((p - q0) @ e2)
                        if tab.M[i + ci, j + cj] < 0.0 and n @ p + d_off > 0.0:
                            pz = RBA[2] @ p + cs[L.CS_T + 2]
                            overrun |= bool(gg[L.GG_Z_KEEL] <= pz <= gg[L.GG_Z_DECK])
                ia = math.floor((min(u) - step - u0) * (1.0 / du))      # the crush cells it can overlap
                ib = math.ceil((max(u) + step - u0) * (1.0 / du))
                ja = math.floor((min(w) - step - u0) * (1.0 / du))
                jb = math.ceil((max(w) + step - u0) * (1.0 / du))
                assert 0 <= ia and ib <= nu and 0 <= ja and jb <= nw       # the test's grid clips nothing
                for r in range(ia, ib):
                    lo, hi = rows.get(r, (nw, 0))
                    rows[r] = (min(lo, ja), max(hi, jb))
    if not rows:
        return (0, 0, 0, 0, False, False), rows
    box = (min(rows), max(rows) + 1, min(lo for lo, _ in rows.values()), max(hi for _, hi in rows.values()))
    return box + (False, overrun), rows


#: B's rotation relative to A in the footprint tests (0.2 rad about y)
RBA = np.array([[math.cos(0.2), 0.0, math.sin(0.2)], [0.0, 1.0, 0.0], [-math.sin(0.2), 0.0, math.cos(0.2)]])


def front_points(tab, per_cell):
    """Points of the front (A frame, x_ref − F by NumPy's evaluation of the patches) on per_cell ×
    per_cell points of every cell, both halves of the bow."""
    t = np.linspace(0.0, 1.0, per_cell)
    yy = (np.arange(tab.ny - 1)[:, None] + t[None, :]).ravel() * tab.hy
    zz = tab.z0 + (np.arange(tab.nz - 1)[:, None] + t[None, :]).ravel() * tab.hz
    Y, Z = np.meshgrid(np.concatenate([yy, -yy]), zz)
    return np.stack([tab.x_ref - tab.evaluate(Y, Z)[0], Y, Z], axis=-1)


def test_the_footprint_is_the_full_scans_and_holds_every_point_in_the_side(table):
    """The box and the rows' column ranges are the naive scan's; every sampled front point in the side
    lies in its row's range (and so in the box); the ranges leave out part of the box (the contact is
    not a rectangle in the grid), which is what they are for."""
    tab, rows = table
    rng = np.random.default_rng(11)
    pts = front_points(tab, 5)
    overruns = 0
    left_out = 0
    for n in normals(rng, 24):
        cs, gg = frame(rng, tab, n)
        ranges = np.full(2 * int(gg[L.GG_NU]), -7.0)
        *box, count = table_footprint(rows, 0, gg, RBA, cs, ranges, np.full(FOOTPRINT_NODES, np.nan))
        box = tuple(box)
        want, want_rows = naive_footprint(tab, cs, gg, RBA)
        assert box == want
        assert count == sum(hi - lo for lo, hi in want_rows.values())      # the columns the rows hold
        got_rows = {r: (int(ranges[2 * r]), int(ranges[2 * r + 1])) for r in range(int(gg[L.GG_NU]))
                    if ranges[2 * r + 1] > ranges[2 * r]}
        assert got_rows == want_rows
        assert all(ranges[2 * r] == gg[L.GG_NW] and ranges[2 * r + 1] == 0.0
                   for r in range(int(gg[L.GG_NU])) if r not in want_rows)
        overruns += box[5]
        inside = pts @ n + cs[L.CS_DOFF] > 0.0
        assert inside.any()
        q = pts[inside] - cs[L.CS_Q0:L.CS_Q0 + 3]
        iu = np.floor((q @ cs[L.CS_E1:L.CS_E1 + 3] - gg[L.GG_U0]) / gg[L.GG_DU]).astype(int)
        iw = np.floor((q @ cs[L.CS_E2:L.CS_E2 + 3] - gg[L.GG_W0]) / gg[L.GG_DW]).astype(int)
        assert box[0] <= iu.min() and iu.max() < box[1] and box[2] <= iw.min() and iw.max() < box[3]
        assert np.all(ranges[2 * iu] <= iw) and np.all(iw < ranges[2 * iu + 1])
        left_out += (box[1] - box[0]) * (box[3] - box[2]) - sum(hi - lo for lo, hi in want_rows.values())
    assert left_out > 0
    if tab.M.min() < 0.0:                       # the bulb-and-stem table has undescribed nodes: overruns seen
        assert 0 < overruns < 24


def test_the_front_departs_from_its_cells_bilinear_interpolation_by_at_most_the_tables_bound(table):
    """The footprint widens each cell's corner box by |E_x| × FrontTable.bilinear_deviation, the
    largest Bernstein coefficient of F − F̄ (F̄ the bilinear interpolant of the cell's node values).
    Oracle: NumPy's evaluation of the patches on 11 × 11 points of every cell against the node values'
    bilinear interpolation: no point departs by more than the bound, and the bound is no looser than
    4× the largest departure (measured 2.3× on the bulb-and-stem; the allowance it replaced, the
    nodes' largest slope × the larger spacing, was 27× the largest departure there)."""
    tab, _ = table
    t = np.linspace(0.0, 1.0, 11)
    yy = ((np.arange(tab.ny - 1)[:, None] + t[None, :]) * tab.hy).ravel()
    zz = (tab.z0 + (np.arange(tab.nz - 1)[:, None] + t[None, :]) * tab.hz).ravel()
    Y, Z = np.meshgrid(yy, zz)
    F = tab.evaluate(Y, Z)[0]
    j = np.repeat(np.arange(tab.ny - 1), t.size)[None, :]
    i = np.repeat(np.arange(tab.nz - 1), t.size)[:, None]
    ty = np.tile(t, tab.ny - 1)[None, :]
    uz = np.tile(t, tab.nz - 1)[:, None]
    N = tab.F
    bilinear = ((1 - ty) * (1 - uz) * N[i, j] + ty * (1 - uz) * N[i, j + 1] + (1 - ty) * uz * N[i + 1, j]
                + ty * uz * N[i + 1, j + 1])
    worst = np.abs(F - bilinear).max()
    assert 0.0 < worst <= tab.bilinear_deviation < 4.0 * worst


def test_no_point_of_a_cell_lies_forward_of_its_cell_min(table):
    """The reach test passes over a cell whose cell_min (its least Bernstein coefficient) is beyond the
    side.  Oracle: NumPy's evaluation of each patch on 41 × 41 points: none below cell_min, which is
    within 2 mm of the sampled least value (the sampled bound it replaced, 7 × 7 points less 5 % of
    the range, was up to 4.3 cm below it on the bulb-and-stem and no proof between samples)."""
    tab, _ = table
    t = np.linspace(0.0, 1.0, 41)
    T = t[:, None] ** np.arange(4)
    least = np.einsum("sp,ijpq,rq->ijsr", T, tab.coefficients, T).min(axis=(2, 3))
    assert np.all(tab.cell_min <= least + 1e-12)
    assert np.max(least - tab.cell_min) < 2e-3


def test_the_bernstein_bound_holds_for_any_patch_and_is_exact_at_a_least_corner():
    rng = np.random.default_rng(7)
    a = rng.normal(size=(400, 4, 4))
    t = np.linspace(0.0, 1.0, 61)
    T = t[:, None] ** np.arange(4)
    vals = np.einsum("sp,kpq,rq->ksr", T, a, T)
    b = _bernstein(a)
    assert np.all(b.min(axis=(1, 2)) <= vals.min(axis=(1, 2)) + 1e-12)
    assert np.all(b.max(axis=(1, 2)) >= vals.max(axis=(1, 2)) - 1e-12)
    mono = np.abs(a)                                  # increasing in t and u: the least value at (0, 0)
    np.testing.assert_allclose(_bernstein(mono).min(axis=(1, 2)), mono[:, 0, 0], rtol=0, atol=1e-15)


def _points_left_out(tab, rows, cell, rng, n_frames=24, per_cell=9):
    """Front points in the side (per_cell × per_cell on every cell, both halves) that lie outside
    their row's columns, summed over ``n_frames`` random frames of a crush grid of ``cell`` metres."""
    pts = front_points(tab, per_cell)
    missed = 0
    for n in normals(rng, n_frames):
        cs, gg = frame(rng, tab, n)
        gg[L.GG_DU] = gg[L.GG_DW] = cell
        gg[L.GG_NU] = gg[L.GG_NW] = int(round(200.0 / cell))         # still ±100 m: nothing clipped
        ranges = np.full(2 * int(gg[L.GG_NU]), -7.0)
        table_footprint(rows, 0, gg, RBA, cs, ranges, np.full(FOOTPRINT_NODES, np.nan))
        q = pts[pts @ n + cs[L.CS_DOFF] > 0.0] - cs[L.CS_Q0:L.CS_Q0 + 3]
        iu = np.floor((q @ cs[L.CS_E1:L.CS_E1 + 3] - gg[L.GG_U0]) / cell).astype(int)
        iw = np.floor((q @ cs[L.CS_E2:L.CS_E2 + 3] - gg[L.GG_W0]) / cell).astype(int)
        missed += int(np.sum((iw < ranges[2 * iu]) | (iw >= ranges[2 * iu + 1])))
    return missed


def test_the_in_cell_allowance_keeps_every_point_of_the_front_in_its_rows_on_a_fine_grid(table):
    """On crush cells of 3 mm (finer than any the packing sizes, so that a point's departure from its
    table cell's corners moves it across grid lines), 81 points of every table cell: none of those in
    the side lies outside its row's columns with the table's bound (BT_DEV); without the allowance
    (BT_DEV = 0) some are lost (measured: 1 332 on the bulb-and-stem, 32 on the nearly bilinear lines plan)."""
    tab, rows = table
    assert _points_left_out(tab, rows, 0.003, np.random.default_rng(11)) == 0
    bare = rows.copy()
    bare[L.BT_DEV] = 0.0
    assert _points_left_out(tab, bare, 0.003, np.random.default_rng(11)) > 0
