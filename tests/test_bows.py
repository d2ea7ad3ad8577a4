"""Bow shapes (docs/model.md §4.1): the tabulated front against closed forms, the contact integrator
on a front table against the analytic paraboloid, the stem's cut-area oracle, the bulb-and-stem
bow's own energy integral, mirror symmetry, overrun, validation and the full-scale speed sweep."""
import copy
import math

import numpy as np
import pytest
from click.testing import CliRunner

import collsim
from collsim.bows import bulb_and_stem_closed_form, first_contact, force_law, front_table
from collsim.cli import main
from collsim.kernels import layout as L
from collsim.kernels.fronts import NEWTON_STEP, face_point_table, table_eval
from collsim.model import scenario_from_dict
from collsim.model.scenario import read_toml
from collsim.pack import pack_batch
from helpers import SCENARIO_FILES, SCENARIOS, ContactHarness, paraboloid_waterlines, to_toml

STEM = SCENARIOS / "full_scale_cargo_ship_into_product_tanker.toml"
MODEL_SCALE = [p for p in SCENARIO_FILES if p.name.startswith("model_scale")]


def stem_dict(**over) -> dict:
    d = copy.deepcopy(read_toml(STEM))
    for dotted, v in over.items():
        node = d
        *head, last = dotted.split(".")
        for k in head:
            node = node.setdefault(k, {})
        if v is None:
            node.pop(last, None)
        else:
            node[last] = v
    return d


def as_waterlines(d: dict) -> dict:
    d = copy.deepcopy(d)
    d["striking"]["bow"] = paraboloid_waterlines(d["striking"]["bow"])
    return d


# ----------------------------------------------------------------------------- the table itself
def test_a_paraboloid_lines_plan_is_reproduced_exactly_by_the_table():
    """Cubic splines (mirrored at the stem) and bicubic Hermite patches are exact for quadratics: the
    table of a paraboloid's lines plan gives F, its gradient and Hessian to round-off anywhere inside."""
    d = read_toml(SCENARIOS / "model_scale_oblique_60.toml")
    bow = d["striking"]["bow"]
    scn = scenario_from_dict(as_waterlines(d))
    ship, tab = scn.striking, front_table(scn.striking)
    a, b, c = bow["a"], bow["b"], bow["c"]
    zt = ship.z_body(bow["tip"][1])
    assert tab.x_ref == pytest.approx(bow["tip"][0], abs=1e-12)        # the middle waterline is at the tip
    rng = np.random.default_rng(1)
    y = rng.uniform(-0.9, 0.9, 400) * tab.y_max
    z = rng.uniform(tab.z0, tab.z_max, 400)
    F, Fy, Fz, Fyy, Fyz, Fzz = tab.evaluate(y, z)
    off = tab.x_ref - bow["tip"][0]
    np.testing.assert_allclose(F, off + c * ((y / a) ** 2 + ((z - zt) / b) ** 2), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(Fy, 2 * c * y / a ** 2, rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(Fz, 2 * c * (z - zt) / b ** 2, rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(Fyy, 2 * c / a ** 2, rtol=1e-7)
    np.testing.assert_allclose(Fzz, 2 * c / b ** 2, rtol=1e-7)
    np.testing.assert_allclose(Fyz, 0.0, atol=1e-6 * 2 * c / a ** 2)


def test_the_kernel_and_numpy_evaluations_of_a_table_agree():
    """Two implementations of the patches (the kernel's Horner in u and t, written out; NumPy's einsum over the
    same coefficients) at random points of the bulb-and-stem table, both halves and beyond the edges."""
    scn = collsim.load_scenario(STEM)
    tab = front_table(scn.striking)
    p = pack_batch([scn])
    o = int(p.ship_table[p.ship_a[0], L.SH_BOW_TAB])
    rng = np.random.default_rng(2)
    for y, z in zip(rng.uniform(-1.1, 1.1, 200) * tab.y_max, rng.uniform(tab.z0 - 0.5, tab.z_max + 0.5, 200)):
        got = table_eval(p.bow_table, o, y, z)
        want = [float(v) for v in tab.evaluate(y, z)]
        np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("tilt", [0.02, 0.3, 0.8], ids=["along_x", "oblique", "steep"])
def test_the_tables_newton_returns_the_root_and_the_fronts_derivatives_there(tilt):
    """The kernel's Newton along a column (``face_point_table``, which stops at the second patch
    evaluation when the step leaves an error below 1e-12 of the node spacing by the patch's own
    curvature, and then carries the gradient over that step) against the NumPy evaluation of the same
    patches at the point it returns: the column's residual g(s) = X0 + s·d_x + F is zero to 1e-11 of
    the node spacing, the slope and G·d are the front's there to 1e-10, the curvatures to 1e-4 of
    their scale (the last evaluation's) — on columns through random front points of the bulb-and-stem table, started up to
    0.6 m before or behind the root, tilted from A's x by up to ``tilt`` (y and z parts)."""
    scn = collsim.load_scenario(STEM)
    tab = front_table(scn.striking)
    p = pack_batch([scn])
    o = int(p.ship_table[p.ship_a[0], L.SH_BOW_TAB])
    ln = tab.hy + tab.hz
    rng = np.random.default_rng(11)
    n_ok = 0
    for _ in range(400):
        ys, zs = rng.uniform(-0.9, 0.9) * tab.y_max, rng.uniform(tab.z0 + 0.05, tab.z_max - 0.05)
        d = np.array([1.0, rng.uniform(-tilt, tilt), rng.uniform(-tilt, tilt)])
        d /= np.linalg.norm(d)
        Fs = float(tab.evaluate(ys, zs)[0])
        s_star = rng.uniform(-0.6, 0.6)
        X0, Y0, Z0 = -Fs - s_star * d[0], ys - s_star * d[1], zs - s_star * d[2]
        found, s, gd, qy, qz, Fy, Fz, Fyy, Fyz, Fzz, _ = face_point_table(p.bow_table, o, X0, Y0, Z0, *d)
        want = [float(v) for v in tab.evaluate(Y0 + s * d[1], Z0 + s * d[2])]
        if not found:
            # only a column whose front turns away (G·d <= 0 somewhere along it) has no root
            assert gd <= 0.0 or want[1] * d[1] + want[2] * d[2] + d[0] <= 0.0
            continue
        n_ok += 1
        assert (qy, qz) == (Y0 + s * d[1], Z0 + s * d[2])
        assert abs(X0 + s * d[0] + want[0]) < 1e-11 * ln
        slope = 1.0 + abs(want[1]) + abs(want[2])
        assert abs(Fy - want[1]) < 1e-10 * slope and abs(Fz - want[2]) < 1e-10 * slope
        assert gd == pytest.approx(d[0] + want[1] * d[1] + want[2] * d[2], abs=1e-10 * slope)
        # the curvatures are the last evaluation's, at most NEWTON_STEP·L before the root: the patch
        # there, or (a step across a patch edge, where the Hermite patches' second derivatives jump)
        # the neighbouring one
        e = NEWTON_STEP * ln
        near = [want] + [[float(v) for v in tab.evaluate(qy - k * e * d[1], qz - k * e * d[2])] for k in (-1, 1)]
        scale = abs(want[3]) + abs(want[4]) + abs(want[5]) + 1.0 / ln
        assert min(max(abs(g - w) for g, w in zip((Fyy, Fyz, Fzz), c[3:])) for c in near) < 1e-4 * scale
    assert n_ok > 250          # the steep columns miss the front where it turns away (about a quarter)


def test_the_bulb_and_stem_table_follows_its_closed_form():
    """Away from the crease where bulb and hull meet, the table equals the closed form (the stem's
    hyperbolic waterlines and the rake) to a small fraction of the node spacing."""
    scn = collsim.load_scenario(STEM)
    F_M, x_ref, _ = bulb_and_stem_closed_form(scn.striking)
    tab = front_table(scn.striking)
    rng = np.random.default_rng(3)
    y = rng.uniform(-0.95, 0.95, 3000) * tab.y_max
    z = rng.uniform(tab.z0, tab.z_max, 3000)
    exact, _ = F_M(np.abs(y), z)
    got = tab.evaluate(y, z)[0]
    # the crease: bulb and hull within a node spacing of each other
    bow = scn.striking.bow
    fb = x_ref - bow.tip[0] + bow.c * ((y / bow.a) ** 2 + ((z - scn.striking.z_body(bow.tip[1])) / bow.b) ** 2)
    smooth = np.abs(fb - exact) > 2.5 * max(tab.hy, tab.hz) * tab.slope_max
    assert smooth.sum() > 1500
    assert np.max(np.abs(got - exact)[smooth]) < 0.02 * max(tab.hy, tab.hz)


# ----------------------------------------------------------------------------- contact on a table
@pytest.mark.parametrize("path", MODEL_SCALE, ids=[p.stem for p in MODEL_SCALE])
def test_the_paraboloid_as_a_lines_plan_reproduces_the_analytic_bow(path):
    """Every model-scale scenario run with its paraboloid and with the paraboloid's lines plan (15
    waterlines, 12 offsets each) on the same crush-grid cells: the table path (Newton on the patches,
    the numerical deepest point, the footprint from the table's cells) gives the same energies,
    penetration and damage box within 0.5 %."""
    d = read_toml(path)
    bow = d["striking"]["bow"]
    rr = math.sqrt(bow["length"] / bow["c"])
    d.setdefault("solver", {})["contact_cell"] = [2 * bow["a"] * rr / 48, 2 * bow["b"] * rr / 48]
    ra = collsim.simulate(scenario_from_dict(d), timeseries=False)
    rt = collsim.simulate(scenario_from_dict(as_waterlines(d)), timeseries=False)
    assert ra.status == rt.status == "ok"
    ea, et = ra.energy.iloc[0], rt.energy.iloc[0]
    pa, pt = ra.penetration.iloc[0], rt.penetration.iloc[0]
    for col in ("deformation_energy", "plastic_energy", "crushing_work"):
        assert et[col] == pytest.approx(ea[col], rel=0.005), col
    for col in ("max_penetration", "damage_length", "crushed_volume"):
        assert pt[col] == pytest.approx(pa[col], rel=0.005), col
    assert pt.damage_z_max - pt.damage_z_min == pytest.approx(pa.damage_z_max - pa.damage_z_min, rel=0.005)
    assert pt.damage_x_min == pytest.approx(pa.damage_x_min, abs=0.005 * pa.damage_length)


def stem_only_scenario(**over):
    """The full-scale bow with a bulb far too small to matter and a stem raked 30° forward: at β = 90°
    the stem's top touches first and only the stem and the hull behind it meet the side."""
    d = stem_dict(**{"striking.bow.a": 0.05, "striking.bow.b": 0.05, "striking.bow.c": 1.0,
                     "striking.bow.length": 0.5, "striking.bow.tip": [62.0, 3.0], "striking.bow.stem_rake": 30.0,
                     "struck.side.friction_coefficient": 0.0, "struck.side.springback": 0.0,
                     "collision.angle": 90.0, "solver.radiation": "constant", **over})
    return scenario_from_dict(d)


def cut_area_closed_form(scn, delta, n=4001):
    """Area of the side plane's cut through the bow at depth δ behind its foremost point, from the
    closed form: the hull's half-breadth at height z is y(h) = sqrt((h·tan α + ρ)² − ρ²) at the axial
    distance h = δ − (x_ref − x_stem(z)) behind the stem (x_stem raked, its knuckle rounded over
    ℓ = 5 % of the stem's height), integrated over z by the trapezoid rule
    (the bulb, 5 cm, is ignored: it lies 2 m below the stem's top and behind it)."""
    a, bow = scn.striking, scn.striking.bow
    rho = 0.02 * a.breadth
    ta = math.tan(math.radians(bow.entrance_angle))
    zs = a.z_body(bow.stem_foot[1])
    z = np.linspace(a.z_body(0.0), a.z_body(a.depth), n)
    ell = 0.05 * (a.depth - bow.stem_foot[1])                 # the rounded knuckle at the stem foot
    x_stem = bow.stem_foot[0] + math.tan(math.radians(bow.stem_rake)) * ell * np.logaddexp(0.0, (z - zs) / ell)
    x_ref = x_stem.max()
    h = delta - (x_ref - x_stem)
    y = np.where(h > 0, np.sqrt(np.maximum(h * ta + rho, rho) ** 2 - rho ** 2), 0.0)
    return float(np.trapezoid(2.0 * np.minimum(y, 0.5 * a.breadth), z))


def deck_area_closed_form(scn, delta, n=20001):
    """Area of the bow's deck inside the side at depth δ (the deck's waterline is the foremost, its
    half-breadth y(h) as above): 2∫(δ − h(y))₊ dy, h(y) = (sqrt(y² + ρ²) − ρ)/tan α."""
    a, bow = scn.striking, scn.striking.bow
    rho, ta = 0.02 * a.breadth, math.tan(math.radians(bow.entrance_angle))
    y = np.linspace(0.0, 0.5 * a.breadth, n)
    h = (np.sqrt(y * y + rho * rho) - rho) / ta
    return float(2.0 * np.trapezoid(np.maximum(delta - h, 0.0), y))


def pressed(scn, delta):
    h = ContactHarness(scn)
    assert h.sa[L.SH_BOW_SHAPE] == L.BOW_TABLE
    for k in range(1, 9):                       # advance in steps so the crush history is the path's
        f, d = h.eval(h.state(shift=h.axis * delta * k / 8, vel=h.axis * 1.0))
    return f, d


@pytest.mark.parametrize("delta", [0.3, 0.8, 1.6])
def test_a_stem_pressed_normally_into_a_virgin_side_gives_sigma_times_its_cut_area(delta):
    """Uniform crushing pressure on the whole immersed front: the normal force is σ_c·A_cut, A_cut the
    cut of the side plane through the stem's closed form (to 1 %, on 2.5 × 7.5 cm cells).  The raked
    front pushes the foam down too, and nothing above the bow's deck pushes back: the resultant of a
    uniform pressure on an open cap is σ_c × (cut area along the normal − the deck's area inside the
    side, upwards), so the vertical force on B is −σ_c·A_deck (the divergence theorem; to 1 %), and
    none along the side.  At the case's own crush grid (sized for its 4 m/s collision, 48 cells across
    its patch: at δ = 0.3 m the cut spans a few of the default 24) the normal force converges towards the
    same value as the cells shrink."""
    cell = {"solver.contact_cell": [0.025, 0.075]}
    scn = stem_only_scenario(**cell)
    f, d = pressed(scn, delta)
    sigma = scn.struck.side.crushing_strength
    expected = sigma * cut_area_closed_form(scn, delta)
    assert -f[1] == pytest.approx(expected, rel=0.01)
    assert f[2] == pytest.approx(-sigma * deck_area_closed_form(scn, delta), rel=0.01)
    assert abs(f[0]) < 1e-4 * expected            # the grid is symmetric about the stem to a cell
    assert d[L.CD_PEN] == pytest.approx(delta, rel=1e-3)
    assert d[L.CD_OVERRUN] == 0.0 and d[L.CD_GRID_OUT] == 0.0
    errs = [abs(-pressed(stem_only_scenario(**{"solver.contact_cell": c}), delta)[0][1] / expected - 1)
            for c in ([0.1, 0.3], [0.05, 0.15])]
    assert errs[1] < errs[0] or errs[1] < 0.003
    f0, _ = pressed(stem_only_scenario(**{"solver.contact_elements": 48}), delta)
    assert -f0[1] == pytest.approx(expected, rel=0.02)


@pytest.mark.parametrize("delta", [0.3, 0.8, 1.6])
def test_a_deck_rising_into_the_side_crushes_it_with_sigma_times_its_area(delta):
    """The bow's deck is a face too (docs/model.md §4.1).  The stem driven to δ while rising by half a
    cell: the immersed surface, front and deck, is closed but for its cut by the side plane, so the
    uniform pressure on it has no vertical resultant (the divergence theorem; to 1 % of σ_c·A_deck,
    where pressed level the force on B is −σ_c·A_deck, the test above) and the normal force is still
    σ_c·A_cut.  At a pose lifted from the pressed one, the deck alone acts: rising, it pushes the
    side up with σ_c × its area inside the side (against the same pose sinking; 1 %) — with
    P(δ_l) = σ_c·δ_l per unit length of its cut, δ_l the front's depth at the deck's height."""
    scn = stem_only_scenario(**{"solver.contact_cell": [0.025, 0.075]})
    sigma = scn.struck.side.crushing_strength
    lid = sigma * deck_area_closed_form(scn, delta)
    up = np.array([0.0, 0.0, 1.0])
    h = ContactHarness(scn)
    for k in range(1, 9):
        f, _ = h.eval(h.state(shift=h.axis * delta * k / 8 + up * 0.0375 * k / 8,
                              vel=h.axis * 1.0 + up * 0.0375 / delta))
    assert abs(f[2]) < 0.01 * lid
    assert -f[1] == pytest.approx(sigma * cut_area_closed_form(scn, delta), rel=0.01)
    lifted = {}
    for dz in (0.01, 0.03, 0.06):
        h = ContactHarness(scn)
        for k in range(1, 9):
            h.eval(h.state(shift=h.axis * delta * k / 8, vel=h.axis * 1.0))
        for sgn in (1.0, -1.0):
            lifted[dz, sgn] = h.eval(h.state(shift=h.axis * delta + up * dz, vel=h.axis * 1.0 + up * 0.1 * sgn),
                                     update=False)[0][2]
        assert lifted[dz, 1.0] - lifted[dz, -1.0] == pytest.approx(lid, rel=0.01)
    print(f"\nδ {delta}: σ·A_deck {lid:.6g} N; rising: vertical force {f[2]:.4g} N; lifted, the deck alone: "
          + ", ".join(f"{lifted[dz, 1.0] - lifted[dz, -1.0]:.6g} N" for dz in (0.01, 0.03, 0.06)))


def test_the_force_law_of_the_decoupled_estimate_is_the_same_cut_area():
    """collsim.bows.ForceLaw (the decoupled models' and the step's force law) against the closed form."""
    scn = stem_only_scenario()
    law = force_law(scn.striking, 90.0)
    for delta in (0.3, 0.8, 1.6):
        assert law.area(delta) == pytest.approx(cut_area_closed_form(scn, delta), rel=0.01)


def test_a_symmetric_bulb_and_stem_collision_absorbs_the_work_of_its_own_force_law():
    """The shipped bulb-and-stem bow with a vertical stem (no vertical force: the deck's and the
    keel's faces inside the side cancel) in a perpendicular, frictionless, rigid–plastic impact at
    midship with constant added masses and no drag or restoring: the deformation energy equals
    Minorsky's ½m*v² (all the relative kinetic energy; the ships' rotations take < 1 %) and equals
    σ_c·∫A_cut dδ of the bow's own cut areas up to the reached penetration, A_cut of the union of the
    bulb and the hull counted on a fine (y, z) grid from the closed form."""
    scn = scenario_from_dict(stem_dict(**{
        "striking.bow.stem_rake": 0.0, "struck.side.friction_coefficient": 0.0, "struck.side.springback": 0.0,
        "collision.angle": 90.0, "collision.eccentricity": 0.0, "collision.speed": 3.0, "solver.drag": False,
        "solver.restoring": False, "solver.radiation": "constant"}))
    res = collsim.simulate(scn, timeseries=False)
    assert res.status == "ok"
    e = res.energy.iloc[0]
    pen = res.penetration.iloc[0].max_penetration
    sigma = scn.struck.side.crushing_strength
    F_M, _, _ = bulb_and_stem_closed_form(scn.striking)
    a = scn.striking
    y = np.linspace(-0.5 * a.breadth, 0.5 * a.breadth, 2001)
    z = np.linspace(a.z_body(0.0), a.z_body(a.depth), 1001)
    F, _ = F_M(np.abs(y)[None, :], z[:, None])
    cell = (y[1] - y[0]) * (z[1] - z[0])
    deltas = np.linspace(0.0, pen, 161)
    areas = [cell * np.count_nonzero(F - F.min() < dd) for dd in deltas]
    work = sigma * np.trapezoid(areas, deltas)
    assert e.deformation_energy == pytest.approx(work, rel=0.01)
    assert e.deformation_energy == pytest.approx(collsim.decoupled.minorsky(scn), rel=0.01)


@pytest.mark.parametrize("shape", ["bulb_and_stem", "waterlines"])
def test_mirror_collisions_are_mirror_images_for_every_shape(shape):
    """β ↔ 180° − β with the eccentricity mirrored: equal energies, penetration and damage length, the
    damage box mirrored about midship (fore-aft symmetric ships, no drag)."""
    if shape == "bulb_and_stem":
        d = stem_dict(**{"striking.lcg": 0.0, "solver.drag": False, "solver.radiation": "constant"})
    else:
        d = as_waterlines(read_toml(SCENARIOS / "model_scale_oblique_60.toml"))
        d["solver"] = {**d.get("solver", {}), "drag": False, "radiation": "constant"}
    runs = []
    for ang, ecc in ((60.0, 0.1), (120.0, -0.1)):
        dd = copy.deepcopy(d)
        dd["collision"].update(angle=ang, eccentricity=ecc)
        runs.append(collsim.simulate(scenario_from_dict(dd), timeseries=False))
    (e1, p1), (e2, p2) = [(r.energy.iloc[0], r.penetration.iloc[0]) for r in runs]
    assert e1.status == e2.status == "ok"
    assert e2.deformation_energy == pytest.approx(e1.deformation_energy, rel=1e-6)
    assert p2.max_penetration == pytest.approx(p1.max_penetration, rel=1e-6)
    assert p2.damage_length == pytest.approx(p1.damage_length, rel=1e-6)
    assert p2.damage_x_min == pytest.approx(-p1.damage_x_max, abs=1e-6 * p1.damage_length)


def test_first_contact_and_glancing_of_a_table_follow_the_front():
    """At 90° the foremost point touches first; tilted, a flank point further aft; at a grazing angle
    the first contact is beyond the described bow (the case ends as glancing_angle)."""
    scn = collsim.load_scenario(STEM)
    tab = front_table(scn.striking)
    x, y, z, glancing = first_contact(scn.striking, 90.0)
    assert x == pytest.approx(tab.x_ref, abs=1e-9) and not glancing
    x45, y45, _, g45 = first_contact(scn.striking, 45.0)
    assert x45 < x and y45 < 0 and not g45                 # the port flank (towards B's bow) leads
    assert first_contact(scn.striking, 3.0)[3]
    res = collsim.simulate(scenario_from_dict(stem_dict(**{"collision.angle": 3.0})), timeseries=False)
    assert res.status == "glancing_angle"


def test_the_bow_overruns_only_beyond_the_described_front():
    """A lines plan described only 30 mm deep (the paraboloid's, cut short) ends as bow_overrun at a
    speed that pushes it 35 mm into the side, and ok at a speed that stops it at 11 mm."""
    d = read_toml(SCENARIOS / "model_scale_symmetric.toml")
    d["striking"]["bow"] = paraboloid_waterlines(d["striking"]["bow"], depth=0.03 / d["striking"]["bow"]["length"])
    runs = {}
    for v in (0.3, 1.0):
        dd = copy.deepcopy(d)
        dd["collision"]["speed"] = v
        runs[v] = collsim.simulate(scenario_from_dict(dd), timeseries=False)
    assert runs[0.3].status == "ok" and runs[0.3].penetration.iloc[0].max_penetration < 0.03
    assert runs[1.0].status == "bow_overrun"
    assert runs[1.0].penetration.iloc[0].max_penetration > 0.029         # flagged within a cell of it


@pytest.mark.slow
def test_the_full_scale_speed_sweep_ends_ok_for_every_case(tmp_path):
    """The shipped sweep over 1–8 m/s (and angles) with the bulb-and-stem bow: every case ok (a bulb
    alone would overrun), the penetration growing with the speed, the stem's contact reaching the
    bow's deck at high speed."""
    res = CliRunner().invoke(main, ["sweep", str(SCENARIOS / "sweep_full_scale_speed.toml"), "--out",
                                    str(tmp_path / "s"), "--quiet"])
    assert res.exit_code == 0, res.output
    df = collsim.read_results(tmp_path / "s")
    assert set(df.status) == {"ok"}
    perp = df[df["collision.angle"] == 90.0].sort_values("collision.speed")
    assert np.all(np.diff(perp.max_penetration) > 0)
    scn = collsim.load_scenario(STEM)
    deck_above_b_keel = scn.striking.depth - scn.striking.draught + scn.struck.draught
    # the bulb alone, usable to the 3.5 m it protrudes ahead of the stem, has no answer at 6 m/s
    d = stem_dict(**{"striking.bow.shape": "paraboloid", "striking.bow.length": 3.5, "striking.bow.stem_foot": None,
                     "striking.bow.stem_rake": None, "striking.bow.entrance_angle": None})
    for v, status in ((4.0, "ok"), (6.0, "bow_overrun")):
        d["collision"]["speed"] = v
        assert collsim.simulate(scenario_from_dict(d), timeseries=False).status == status
    # reaching the bow's deck (the raked stem pushes B's side down and the bow up by some centimetres)
    assert perp.damage_z_max.iloc[-1] == pytest.approx(deck_above_b_keel, abs=0.15)
    assert perp.damage_z_max.iloc[0] < deck_above_b_keel - 3.0           # at 1 m/s only the bulb and the stem's foot


# ----------------------------------------------------------------------------- validation
BAD = [
    ("striking.bow.stem_foot", None, "striking.bow.stem_foot: missing required key for shape = 'bulb_and_stem'"),
    ("striking.bow.stem_half_breadth", [5.0, 3.0], "give one of entrance_angle or stem_half_breadth"),
    ("striking.bow.stem_rake", 75.0, "striking.bow.stem_rake: must be in [0, 60)"),
    ("striking.bow.stem_foot", [66.0, 6.5], "the stem foot must lie behind the bulb tip"),
    ("striking.bow.stem_foot", [61.5, 12.0], "the stem must start between keel and deck"),
    ("striking.bow.waterlines", [{"z": 1.0, "offsets": [[60.0, 0.0], [59.0, 1.0], [58.0, 2.0]]}],
     "striking.bow.waterlines: not a key of shape = 'bulb_and_stem'"),
]
WL = {"shape": "waterlines", "waterlines": [{"z": 4.0, "offsets": [[62.0, 0.0], [60.0, 2.0], [55.0, 5.0]]},
                                             {"z": 8.0, "offsets": [[63.0, 0.0], [61.0, 2.0], [56.0, 6.0]]}]}
BAD_WL = [
    (0, [[62.0, 0.5], [60.0, 2.0], [55.0, 5.0]], "striking.bow.waterlines.0.offsets[0]: the waterline must start "
                                                 "at the stem with half-breadth 0 (the bow does not close)"),
    (0, [[62.0, 0.0], [63.0, 2.0], [55.0, 5.0]], "striking.bow.waterlines.0.offsets[1]: offsets must run from the "
                                                 "stem aft, x decreasing (the waterline turns back on itself)"),
    (1, [[63.0, 0.0], [61.0, 2.0], [56.0, 16.0]], "striking.bow.waterlines.1.offsets[2]: half-breadth wider than "
                                                  "the ship"),
    (-1, [[3.0, 0.0], [1.0, 2.0], [-4.0, 6.0]], "striking.bow.waterlines: the bow lies behind the ship's forward end"),
    (0, [[62.0, 0.0], [60.0, 2.0]], "striking.bow.waterlines.0.offsets: a waterline needs at least 3 offsets"),
]


def _refused(tmp_path, d, message):
    p = tmp_path / "bad.toml"
    p.write_text(to_toml(d))
    res = CliRunner().invoke(main, ["validate", str(p)])
    assert res.exit_code == 2, res.output
    assert message in res.output and "Traceback" not in res.output
    assert len(res.output.strip().splitlines()) == 1


@pytest.mark.parametrize("key,value,message", BAD, ids=[m[:40] for _, _, m in BAD])
def test_bad_bulb_and_stem_bows_are_refused_in_one_line(tmp_path, key, value, message):
    _refused(tmp_path, stem_dict(**{key: value}), message)


@pytest.mark.parametrize("i,offsets,message", BAD_WL, ids=[m[:50] for _, _, m in BAD_WL])
def test_bad_lines_plans_are_refused_in_one_line(tmp_path, i, offsets, message):
    d = stem_dict()
    d["striking"]["bow"] = copy.deepcopy(WL)
    for k in ((0, 1) if i < 0 else (i,)):
        d["striking"]["bow"]["waterlines"][k]["offsets"] = offsets
    _refused(tmp_path, d, message)


def test_waterline_heights_must_increase(tmp_path):
    d = stem_dict()
    d["striking"]["bow"] = copy.deepcopy(WL)
    d["striking"]["bow"]["waterlines"][1]["z"] = 3.0
    _refused(tmp_path, d, "striking.bow.waterlines.1.z: waterline heights must increase")


@pytest.mark.parametrize("angle", [90.0, 60.0, 120.0])
def test_decoupled_damage_of_a_lines_plan_equals_the_paraboloids_closed_form(angle):
    """The decoupled penetration and damage length of the paraboloid's lines plan (its force law from
    the sampled cut areas, inverted numerically) against the paraboloid's closed forms
    δ = sqrt(2E_n/k_β), 2a·sqrt(δ/(c sin β))/sin β, for the same normal energy."""
    from collsim.decoupled import decoupled_damage, minorsky

    d = read_toml(SCENARIOS / "model_scale_oblique_60.toml")
    d["collision"]["angle"] = angle
    para, table = scenario_from_dict(d), scenario_from_dict(as_waterlines(d))
    e_n = minorsky(para)
    depth_a, length_a = decoupled_damage(para, e_n)
    depth_t, length_t = decoupled_damage(table, e_n)
    assert depth_t == pytest.approx(depth_a, rel=0.01)
    assert length_t == pytest.approx(length_a, rel=0.01)
