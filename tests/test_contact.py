"""Contact-integrator oracles 1–5 of docs/model.md §4 at the default resolution (to 1 %), convergence as
the element grid is refined, springback, and the crush history (groove, crater)."""
import math

import numpy as np
import pytest

from collsim.kernels import layout as L
from helpers import ContactHarness, scenario

SIGMA = 0.121e6


def harness(beta=90.0, mu=0.0, springback=0.0, n_el=None):
    over = {"collision.angle": beta, "struck.side.friction_coefficient": mu, "struck.side.springback": springback}
    if n_el is not None:
        over["solver.contact_elements"] = n_el
    return ContactHarness(scenario(**over))


def cut_area(bow, beta, s_axial):
    """Area of the side plane's cut through the paraboloid after an axial advance s from first contact.

    Depth of the bulb section of normalised radius r: D(r) = D0 − n_x c r² + ρ r (ρ = a|n_y|), so
    the cut projects on the bulb's cross-section plane as a disc of r² = (ρ² + 4 n_x c D0)/(4 n_x² c²);
    at first contact D0 = −ρ²/(4 n_x c), after an axial advance s D0 grows by n_x s, so r² = s/c,
    and the plane's own area is the projection divided by n_x = sin β."""
    nx = math.sin(math.radians(beta))
    return math.pi * bow.a * bow.b * s_axial / (bow.c * nx)


def indent(h, s_axial, n=1, speed=0.5):
    """Advance A along its axis to s_axial in n increments; returns the last force on B (B frame)."""
    for k in range(1, n + 1):
        f, d = h.eval(h.state(shift=h.axis * s_axial * k / n, vel=h.axis * speed))
    return f, d


@pytest.mark.parametrize("delta", [0.015, 0.02, 0.04])
def test_oracle1_normal_indentation_force_and_energy(delta):
    h = harness()
    bow = h_bow(h)
    f, d = indent(h, delta)
    k = math.pi * SIGMA * bow.a * bow.b / bow.c
    assert -f[1] == pytest.approx(k * delta, rel=0.01)            # along the inward normal −y_B
    assert abs(f[0]) < 1e-9 * k * delta and abs(f[2]) < 1e-9 * k * delta
    assert d[L.CD_PEN] == pytest.approx(delta, rel=1e-12)
    # energy: work of the force along the indentation path = σ π a b δ² / (2c)
    h2 = harness()
    n = 200
    work, f_prev = 0.0, 0.0
    for i in range(1, n + 1):
        f_i, _ = h2.eval(h2.state(shift=h2.axis * delta * i / n, vel=h2.axis * 0.5))
        work += 0.5 * (f_prev - f_i[1]) * delta / n
        f_prev = -f_i[1]
    assert work == pytest.approx(SIGMA * math.pi * bow.a * bow.b * delta ** 2 / (2 * bow.c), rel=0.01)


def h_bow(h):
    from collsim.model import Bow

    return Bow(a=h.sa[L.SH_BOW_A], b=h.sa[L.SH_BOW_B], c=h.sa[L.SH_BOW_C], length=h.sa[L.SH_BOW_LEN],
               tip=(0.0, 0.0))


@pytest.mark.parametrize("beta", [30.0, 45.0, 60.0, 120.0, 150.0])
@pytest.mark.parametrize("s_axial", [0.02, 0.04])
def test_oracle2_axial_indentation_into_tilted_plane(beta, s_axial):
    h = harness(beta)
    bow = h_bow(h)
    f, d = indent(h, s_axial)
    assert d[L.CD_OVERRUN] == 0.0 and d[L.CD_GRID_OUT] == 0.0
    expected = SIGMA * cut_area(bow, beta, s_axial)
    assert -f[1] == pytest.approx(expected, rel=0.01)
    tangential = math.hypot(f[0], f[2])
    assert tangential < 0.005 * expected                           # resultant along the side normal


@pytest.mark.parametrize("delta", [0.02, 0.04])
def test_oracle3_steady_sliding_leading_half_and_plowing(delta):
    h = harness()
    bow = h_bow(h)
    indent(h, delta, n=20)
    du = h.gg[L.GG_DU]
    radius = bow.a * math.sqrt(delta / bow.c)
    fn_exp = SIGMA * math.pi * bow.a * bow.b * delta / (2 * bow.c)          # σ A_cut / 2
    a_mid = 4.0 / 3.0 * bow.b * delta ** 1.5 / math.sqrt(bow.c)            # cap section through the axis
    n_steps = int(3 * radius / (du / 4)) + 1
    normals, plows = [], []
    for k in range(1, n_steps + 8):
        x = k * du / 4
        f, _ = h.eval(h.state(shift=h.axis * delta + np.array([x, 0.0, 0.0]), vel=(0.5, 0.0, 0.0)))
        if k > n_steps:                                  # steady: sample several sub-cell positions
            normals.append(-f[1])
            plows.append(f[0])
    np.testing.assert_allclose(normals, fn_exp, rtol=0.01)
    np.testing.assert_allclose(plows, SIGMA * a_mid, rtol=0.01)


def test_oracle4_reindenting_a_crater_costs_nothing_until_the_old_depth():
    h = harness()
    bow = h_bow(h)
    k = math.pi * SIGMA * bow.a * bow.b / bow.c
    f, _ = indent(h, 0.03, n=30)
    assert -f[1] == pytest.approx(k * 0.03, rel=0.01)
    f, _ = h.eval(h.state(shift=h.axis * 0.015, vel=-h.axis * 0.5))        # withdraw
    assert np.all(f == 0.0)
    for s in (0.02, 0.025, 0.0295):                                        # re-indent inside the crater
        f, _ = h.eval(h.state(shift=h.axis * s, vel=h.axis * 0.5))
        assert np.abs(f).max() < 0.002 * k * 0.03
    f, _ = h.eval(h.state(shift=h.axis * 0.036, vel=h.axis * 0.5))         # beyond: virgin foam again
    assert -f[1] == pytest.approx(k * 0.036, rel=0.01)


def test_oracle5_plastic_work_equals_sigma_times_crushed_volume():
    """Indent, slide (leaving a groove), indent deeper: the work of the contact force along the path
    equals σ_c × the crushed volume, by the crush history and by the closed form."""
    h = harness()
    bow = h_bow(h)
    delta, slide = 0.02, 0.05
    path = [h.axis * delta * i / 100 for i in range(1, 101)]
    path += [h.axis * delta + np.array([slide * i / 200, 0, 0]) for i in range(1, 201)]
    work = 0.0
    prev = np.zeros(3)
    f_prev = np.zeros(3)
    for p in path:
        vel = (p - prev) / np.linalg.norm(p - prev) * 0.5
        f, _ = h.eval(h.state(shift=p, vel=vel))
        work += 0.5 * np.dot(f + f_prev, p - prev)       # A works against the foam's force −f
        f_prev, prev = f, p
    v_grid = h.crushed_volume()
    v_exact = (math.pi * bow.a * bow.b * delta ** 2 / (2 * bow.c)
               + 4.0 / 3.0 * bow.b * delta ** 1.5 / math.sqrt(bow.c) * slide)
    assert v_grid == pytest.approx(v_exact, rel=0.01)
    assert work == pytest.approx(SIGMA * v_grid, rel=0.01)


def test_convergence_as_the_element_grid_is_refined():
    errors = []
    for n_el in (16, 32, 64, 128):
        h = harness(60.0, n_el=n_el)
        bow = h_bow(h)
        f, _ = indent(h, 0.01)
        errors.append(abs(-f[1] / (SIGMA * cut_area(bow, 60.0, 0.01)) - 1))
    print("oracle-2 error vs elements 16/32/64/128:", errors)
    # with the curved coverage (docs/model.md §4) 2e-5 … 1e-7; the linear ramps gave 5.3, 1.05, 0.26, 0.01 %
    assert max(errors) < 5e-4
    assert errors[-1] < 1e-5


def test_springback_unloading_is_linear_over_the_springback_distance():
    sb = 0.001
    h = harness(springback=sb)
    bow = h_bow(h)
    indent(h, 0.03, n=30)
    for back in (0.00025, 0.0005, 0.00075):
        d = 0.03 - back
        f, _ = h.eval(h.state(shift=h.axis * d, vel=-h.axis * 0.5), update=False)
        # every element of the (smaller) current cap carries σ(1 − gap/springback)
        expected = (1 - back / sb) * SIGMA * math.pi * bow.a * bow.b * d / bow.c
        assert -f[1] == pytest.approx(expected, rel=0.01)
    f, _ = h.eval(h.state(shift=h.axis * (0.03 - 1.5 * sb), vel=-h.axis * 0.5))
    assert np.all(f == 0.0)


def _back_in_the_crater(n_el, gap, sb=0.001):
    """Indent 30 mm normally, retreat by 0.9 springback (an update), come back to ``gap`` behind the
    deepest depth: (the force on B along the side's normal / the springback's law σ·(1 − gap/sb) over
    the cut at that depth, the crushing part of the force / the whole)."""
    h = harness(springback=sb, n_el=n_el)
    bow = h_bow(h)
    indent(h, 0.03, n=30)
    h.eval(h.state(shift=h.axis * (0.03 - 0.9 * sb), vel=-h.axis * 0.5))
    d = 0.03 - gap
    f, _ = h.eval(h.state(shift=h.axis * d, vel=h.axis * 0.5), update=False)
    law = (1 - gap / sb) * SIGMA * math.pi * bow.a * bow.b * d / bow.c
    return -f[1] / law, np.linalg.norm(h.cs[L.CS_CF:L.CS_CF + 3]) / np.linalg.norm(f)


@pytest.mark.parametrize("n_el", [8, 24])
@pytest.mark.parametrize("gap", [0.5e-3, 0.2e-3])
def test_a_bow_back_in_its_crater_meets_the_springback_and_crushes_nothing(n_el, gap):
    """A bow that retreats within the springback and comes back is met by the springback's law until
    it reaches the depth it crushed to: half and a fifth of the springback behind it, the force is
    σ·(1 − gap/springback) over the cut, none of it crushing — at the default resolution and on a
    grid of 8 elements, where a cell's crest allowance (how far behind its record an element whose
    face recedes, the crest of the face having passed it, still crushes) exceeds half the
    springback: the allowance is not the springback's (before, the coarse grid's force was the
    crushing force, 2× and 1.25× the law)."""
    ratio, crushing = _back_in_the_crater(n_el, gap)
    assert ratio == pytest.approx(1.0, abs=1e-3)
    assert crushing == 0.0


def test_groove_behind_a_sliding_bulb_offers_no_resistance():
    h = harness()
    indent(h, 0.02, n=20)
    for k in range(1, 201):
        h.eval(h.state(shift=h.axis * 0.02 + np.array([0.0005 * k, 0, 0]), vel=(0.5, 0, 0)))
    # slide back along the groove at a slightly smaller depth: nothing to crush
    f, _ = h.eval(h.state(shift=h.axis * 0.0195 + np.array([0.05, 0, 0]), vel=(-0.5, 0, 0)))
    assert np.all(f == 0.0)


def test_bow_overrun_and_grid_exceeded_are_flagged():
    h = harness()
    blen = h.sa[L.SH_BOW_LEN]
    _, d = h.eval(h.state(shift=h.axis * (blen * 1.01), vel=h.axis * 0.5))
    assert d[L.CD_OVERRUN] == 1.0
    h = harness()
    far = h.gg[L.GG_NU] * h.gg[L.GG_DU]
    _, d = h.eval(h.state(shift=h.axis * 0.02 + np.array([far, 0, 0]), vel=h.axis * 0.5))
    assert d[L.CD_GRID_OUT] == 1.0


def test_the_crush_grid_is_set_up_row_by_row_as_contact_reaches_it():
    """A case's grid is allocated empty and its rows set up when a footprint first reaches them
    (contact.ready_rows), keeping one interval of rows set up; the end-of-run scans read only that
    interval.  Here the rows outside it hold NaN: the crushed volume and the layers' volumes are
    those of the fully set-up grid with the same depths, and a row is never set up twice."""
    from collsim.kernels.contact import VIRGIN, crushed_volume, ready_rows
    from collsim.kernels.sides import layer_volumes

    nu, nw = 20, 6
    gg = np.zeros(L.N_GRID)
    gg[L.GG_DU] = gg[L.GG_DW] = 0.1
    gg[L.GG_N], gg[L.GG_D0] = 1.0, 1.0
    grid = np.full((nu, nw, L.N_GRID_FIELDS), np.nan)
    ready_rows(gg, grid, 5, 8)
    assert (gg[L.GG_ROW_LO], gg[L.GG_ROW_HI]) == (5, 8)
    np.testing.assert_array_equal(grid[5:8, :, L.GR_DEPTH], VIRGIN)
    np.testing.assert_array_equal(grid[5:8, :, L.GR_SECTION], 0.0)
    np.testing.assert_array_equal(grid[5:8, :, L.GR_SKIP], VIRGIN)
    np.testing.assert_array_equal(grid[5:8, :, L.GR_SKIP_R], VIRGIN)
    assert np.isnan(grid[:5]).all() and np.isnan(grid[8:]).all()
    grid[6, 2, L.GR_DEPTH], grid[6, 2, L.GR_SECTION] = 0.3, 1.0       # a crushed column
    ready_rows(gg, grid, 10, 12)                                      # the rows between are set up too
    ready_rows(gg, grid, 2, 4)
    ready_rows(gg, grid, 6, 7)                                        # already set up: left as it is
    assert (gg[L.GG_ROW_LO], gg[L.GG_ROW_HI]) == (2, 12)
    assert np.isnan(grid[:2]).all() and np.isnan(grid[12:]).all()
    assert not np.isnan(grid[2:12]).any()
    assert grid[6, 2, L.GR_DEPTH] == 0.3
    grid[11, 0, L.GR_DEPTH], grid[11, 0, L.GR_SECTION] = 0.5, 0.4
    full = np.where(np.isnan(grid), VIRGIN, grid)
    full[:, :, L.GR_SECTION] = np.where(np.isnan(grid[:, :, L.GR_SECTION]), 0.0, grid[:, :, L.GR_SECTION])
    whole = gg.copy()
    whole[L.GG_ROW_LO], whole[L.GG_ROW_HI] = 0, nu
    assert crushed_volume(gg, grid) == crushed_volume(whole, full) == pytest.approx((0.3 + 0.5 * 0.4) * 0.01)
    cp = np.zeros(L.N_CASE)
    cp[L.CP_LAYERS] = 2
    cp[L.CP_LAYER_END], cp[L.CP_LAYER_END + 1] = 0.2, 1.0
    a, b = np.zeros(2), np.zeros(2)
    layer_volumes(gg, grid, cp, a, 0)
    layer_volumes(whole, full, cp, b, 0)
    np.testing.assert_array_equal(a, b)
    assert a == pytest.approx([(0.2 + 0.4 * 0.2) * 0.01, (0.1 + 0.4 * 0.3) * 0.01])
