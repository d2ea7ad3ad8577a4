"""Side models (docs/model.md §5): a layered side against the homogeneous one, the closed-form work of
the paraboloid's piecewise force law, the crushing work against Σ pressure × crushed volume, breach."""
import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

import collsim
from collsim import sides
from collsim.decoupled import decoupled_damage, minorsky
from collsim.errors import ScenarioError
from collsim.kernels import layout as L
from helpers import SCENARIOS, ContactHarness, read_toml, scenario
from test_collision import symmetric_closed_form_scenario

SIGMA = 0.121e6


def layered(scn, layers):
    """The scenario with its side replaced by ``layers`` (dicts with depth, pressure, ...)."""
    return scn.replace(**{"struck.side.crushing_strength": None, "struck.side.model": "layers",
                          "struck.side.layers": layers})


@pytest.mark.parametrize("name", ["model_scale_oblique_60", "model_scale_symmetric", "model_scale_oblique_120"])
def test_a_layered_side_at_one_pressure_is_the_homogeneous_side_to_round_off(name):
    """Three layers, all at σ_c, one of them a plating whose residual pressure is σ_c too (its breach
    changes no force): every energy and
    damage column equals the homogeneous run's to round-off (friction and springback on) — the layer
    mean over an element's depth range must reduce to the homogeneous coverage exactly where the
    element lies in one layer, or the runs part by 1e-8 (they did before that was so)."""
    scn = collsim.load_scenario(SCENARIOS / f"{name}.toml")
    hom = collsim.simulate(scn, timeseries=False)
    lay = collsim.simulate(layered(scn, [{"depth": [0.0, 0.004], "pressure": SIGMA},
                                         {"depth": [0.004, 0.009], "pressure": SIGMA, "ruptures": True,
                                          "residual_pressure": SIGMA},
                                         {"depth": [0.009, 1.0], "pressure": SIGMA}]), timeseries=False)
    assert lay.status == hom.status == "ok"
    for table in ("energy", "penetration"):
        a, b = getattr(hom, table).iloc[0], getattr(lay, table).iloc[0]
        for col in a.index:
            if col in ("case_id", "status", "path_x", "path_y") or col.startswith(("outer_", "inner_")):
                continue
            if col in ("max_error_estimate", "energy_balance_error", "max_energy_balance_error"):
                # residuals and error estimates are themselves round-off: equal in absolute terms
                assert b[col] == pytest.approx(a[col], abs=1e-11), col
                continue
            assert b[col] == pytest.approx(a[col], rel=1e-12, abs=1e-15, nan_ok=True), col
    p = lay.penetration.iloc[0]
    assert p.outer_breach == (p.max_penetration >= 0.004)
    assert hom.penetration.iloc[0].outer_breach is None and p.inner_breach is None


# the piecewise side of the symmetric test: outer shell, a soft double side, an inner hull
LAYERS = [{"depth": [0.0, 0.006], "pressure": 2.0 * SIGMA, "ruptures": True, "member": "outer_shell"},
          {"depth": [0.006, 0.012], "pressure": 0.5 * SIGMA, "member": "web_frames"},
          {"depth": [0.012, 0.03], "pressure": 3.0 * SIGMA, "ruptures": True, "member": "inner_hull"},
          {"depth": [0.03, 1.0], "pressure": 0.25 * SIGMA}]


def _closed_form(scn):
    """The 1-DOF symmetric impact with the layered side: m*·δ'' = −K·P(δ), K = πab/c, P = ∫_0^δ p with
    a plating's layer at its residual pressure once δ has passed its depth; E(δ) = K·∫P.  Returns
    (m*, K, P, E, δ for an energy), written from the layer list, not from collsim.sides."""
    a, b = scn.striking, scn.struck
    ma, mb = a.mass * (1 + a.added_mass[0]), b.mass * (1 + b.added_mass[1])
    mstar = ma * mb / (ma + mb)
    bow = a.bow
    K = math.pi * bow.a * bow.b / bow.c
    d0 = np.array([lay["depth"][0] for lay in LAYERS])
    d1 = np.array([lay["depth"][1] for lay in LAYERS])
    breach = [lay["depth"][1] for lay in LAYERS if lay.get("ruptures")]

    def P(x):
        torn = [lay.get("ruptures", False) and lay["depth"][1] < x for lay in LAYERS]
        p = np.array([lay.get("residual_pressure", 0.0) if t else lay["pressure"] for lay, t in zip(LAYERS, torn)])
        return float((p * np.clip(np.minimum(x, d1) - d0, 0.0, None)).sum())

    def E(x):
        pts = sorted({*d0, *d1, *breach})
        return K * quad(P, 0.0, x, points=[q for q in pts if 0.0 < q < x] or None, limit=200, epsabs=0.0,
                        epsrel=1e-12)[0]

    def depth(energy):
        lo, hi = 0.0, 1.0
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if E(mid) < energy else (lo, mid)
        return 0.5 * (lo + hi)
    return mstar, K, P, E, depth


def test_a_symmetric_impact_on_a_layered_side_follows_the_piecewise_force_law():
    """Perpendicular, frictionless, rigid–plastic impact through both COGs: δ_max from E(δ) = ½m*v²
    (1 %), the peak force K·P(d_outer) of the intact shell (2 %; the torn shell carries nothing), the outer shell
    breached at its depth with the work E(d_outer) done by then (1 %) at the time the 1-DOF equation
    reaches that depth (1 %), the inner hull not reached; the decoupled penetration (collsim.sides) is
    the same inversion."""
    scn = layered(symmetric_closed_form_scenario(), LAYERS)
    mstar, K, P, E, depth = _closed_form(scn)
    v = math.sqrt(2.0 * E(0.0095) / mstar)           # a speed that ends in the double side
    # 96 elements: at the default 48 the contact's spatial remainder (docs/model.md §7) puts the
    # energy at a given depth 1.3 % high (0.26 % at 96)
    scn = scn.replace(**{"collision.speed": v, "solver.contact_elements": 96})
    res = collsim.simulate(scn, timeseries=False)
    assert res.status == "ok"
    e, p = res.energy.iloc[0], res.penetration.iloc[0]
    d_max = depth(0.5 * mstar * v * v)
    assert e.deformation_energy == pytest.approx(0.5 * mstar * v * v, rel=0.01)
    assert p.max_penetration == pytest.approx(d_max, rel=0.01)
    # the peak force is the intact shell's at its breach depth (the torn side's K·P(δ_max) is 7× less);
    # sampled at the last evaluation before the breach, up to one step's penetration (1.2 %) short of it
    assert K * P(d_max) < 0.2 * K * P(0.006)
    assert p.max_normal_force == pytest.approx(K * P(0.006), rel=0.02)
    assert p.outer_breach and not p.inner_breach and math.isnan(p.inner_breach_time)
    assert p.outer_breach_penetration == 0.006
    assert p.outer_breach_energy == pytest.approx(E(0.006), rel=0.01)
    sol = solve_ivp(lambda t, y: [y[1], -K * P(y[0]) / mstar], (0.0, 1.0), [0.0, v], rtol=1e-10, atol=1e-14,
                    events=lambda t, y: y[0] - 0.006)
    t_contact0 = p.end_time - p.contact_duration     # the kernel's contact starts at its first contact
    assert p.outer_breach_time - t_contact0 == pytest.approx(sol.t_events[0][0], rel=0.01)
    assert decoupled_damage(scn, minorsky(scn))[0] == pytest.approx(d_max, rel=1e-6)
    # energy per member: the outer shell absorbed all the work up to its rupture and nothing after it
    # (residual pressure 0), the double side the rest
    assert e.member_energy_outer_shell == pytest.approx(E(0.006), rel=0.01)
    web = 0.5 * SIGMA * K * (p.max_penetration - 0.006) ** 2 / 2     # 0.5σ × the bulb's volume below 6 mm
    print(f"\nweb frames {e.member_energy_web_frames:.6g} J, closed form at the reached depth {web:.6g} J")
    assert e.member_energy_web_frames == pytest.approx(web, rel=0.01)
    assert e.member_energy_outer_shell + e.member_energy_web_frames == pytest.approx(e.deformation_energy, rel=0.01)
    assert e.member_energy_inner_hull == 0.0 and e.member_energy_other == 0.0
    # the force dropped at the rupture: the torn shell's share is gone
    assert P(0.0061) < P(0.0059)


def test_the_critical_speed_of_a_breach_is_the_closed_form():
    """The outer shell breaks at v_c = sqrt(2·E(d_outer)/m*): 3 % above it breached, 3 % below not."""
    scn = layered(symmetric_closed_form_scenario(), LAYERS)
    mstar, K, P, E, depth = _closed_form(scn)
    v_crit = math.sqrt(2.0 * E(0.006) / mstar)
    for factor, breached in ((1.03, True), (0.97, False)):
        res = collsim.simulate(scn.replace(**{"collision.speed": factor * v_crit}), timeseries=False)
        assert res.status == "ok"
        assert bool(res.penetration.iloc[0].outer_breach) is breached


@pytest.mark.parametrize("torn", [False, True], ids=["intact", "torn"])
@pytest.mark.parametrize("name, pen", [("model_scale_oblique_60", 0.014), ("model_scale_oblique_30", 0.0039)])
def test_crushing_work_equals_each_layers_pressure_times_its_crushed_volume(name, pen, torn):
    """Oblique impacts (friction, springback, sliding) on a four-layer side at 96 elements, the layers
    placed at fractions of the homogeneous side's penetration ``pen``: the work of the crushing
    tractions equals Σ p_k·V_k from the crush history within 0.5 % (the same check as the
    homogeneous side's σ_c·V) — with two platings that rupture (the outer to a residual pressure, the
    inner to nothing) the volume each crushed before its rupture at its pressure and the rest at the
    residual one; without, the layers' volumes add up to the crushed volume.  The rupture's step must
    be accounted for to second order: with the layer's volume at the step's start taken linear in the
    last two evaluations the 30° case (its outer shell torn at a fifth of the penetration) was 0.26 % further
    off than the intact side; with the quadratic through three, 0.004 %."""
    f = [0.0, 0.2 * pen, 0.5 * pen, 0.65 * pen, 70 * pen]
    lay = [{"depth": f[0:2], "pressure": 1.5 * SIGMA, "member": "outer_shell"},
           {"depth": f[1:3], "pressure": 0.6 * SIGMA, "member": "web_frames"},
           {"depth": f[2:4], "pressure": 1.2 * SIGMA, "member": "inner_hull"},
           {"depth": f[3:5], "pressure": 0.8 * SIGMA, "member": "other"}]
    if torn:
        lay[0].update(ruptures=True, residual_pressure=0.3 * SIGMA)
        lay[2].update(ruptures=True)
    scn = layered(collsim.load_scenario(SCENARIOS / f"{name}.toml"), lay).replace(**{"solver.contact_elements": 96})
    res = collsim.simulate(scn, timeseries=False)
    assert res.status == "ok"
    e, p = res.energy.iloc[0], res.penetration.iloc[0]
    members = [e[f"member_energy_{x['member']}"] for x in lay]
    assert all(m > 0 for m in members)               # the case reaches all four layers
    assert sum(members) == pytest.approx(e.crushing_work, rel=0.005)
    if not torn:
        assert sum(m / x["pressure"] for m, x in zip(members, lay)) == pytest.approx(p.crushed_volume, rel=1e-9)
        assert p.outer_breach is None and p.inner_breach is None
    else:
        assert p.outer_breach and p.inner_breach
        assert p.outer_breach_time < p.inner_breach_time and p.outer_breach_energy < p.inner_breach_energy


def test_the_decoupled_work_of_a_layered_side_is_the_sum_over_its_layers():
    """collsim.sides.side_work against the direct integral of F(δ) = Σ p_k [A(δ − d0_k) − A(δ − d1_k)]
    for the paraboloid (A = K·s), with the torn outer shell's layer at its residual pressure (0) from
    its breach depth on: quadrature of side_force across the breach and layer depths."""
    scn = layered(scenario(), LAYERS)
    side = scn.struck.side
    slope = sides.paraboloid_area_slope(scn.striking.bow, 90.0)
    work = quad(lambda x: sides.side_force(side, lambda s: slope * s, x), 0.0, 0.05,
                points=[0.006, 0.012, 0.018, 0.03, 0.036, 0.042], limit=400, epsrel=1e-11)[0]
    assert sides.side_work(side, lambda s: 0.5 * slope * s * s, 0.05) == pytest.approx(work, rel=1e-8)
    assert sides.cumulative_pressure(side, 0.02) == pytest.approx(2 * SIGMA * 0.006 + 0.5 * SIGMA * 0.006
                                                                  + 3 * SIGMA * 0.008)
    # once the outer shell has torn, its layer carries nothing: the force drops across the breach depth
    f = [sides.side_force(side, lambda s: slope * s, x) for x in (0.006 - 1e-9, 0.006 + 1e-9)]
    assert f[1] < 0.5 * f[0]


@pytest.mark.parametrize("over, key, words", [
    ({"struck.side.model": "layers"}, "struck.side.crushing_strength", "not a key of model = 'layers'"),
    ({"struck.side.model": "layers", "struck.side.crushing_strength": None}, "struck.side.layers",
     "missing required key"),
    ({"struck.side.layers": [{"depth": [0, 1], "pressure": 1e5}]}, "struck.side.layers",
     "not a key of model = 'homogeneous'"),
    ({"struck.side.crushing_strength": None}, "struck.side.crushing_strength", "missing required key"),
])
def test_side_model_keys_are_checked(over, key, words):
    with pytest.raises(ScenarioError) as err:
        scenario(**over)
    assert err.value.key == key and words in str(err.value)


@pytest.mark.parametrize("layers, key, words", [
    ([{"depth": [0.001, 0.01], "pressure": 1e5}], "struck.side.layers.0.depth", "must start at the outer shell"),
    ([{"depth": [0, 0.01], "pressure": 1e5}, {"depth": [0.02, 0.03], "pressure": 1e5}], "struck.side.layers.1.depth",
     "where layer 0 ends"),
    ([{"depth": [0, 0.01], "pressure": 0.0}], "struck.side.layers", "every pressure is 0"),
    ([{"depth": [0, 0.01], "pressure": 1e5}, {"depth": [0.01, 0.005], "pressure": 1e5}], "struck.side.layers.1.depth",
     "end deeper than it starts"),
    ([{"depth": [0, 0.01], "pressure": 1e5, "member": "keel"}], "struck.side.layers.0.member", "must be one of"),
    ([{"depth": [0, 0.01], "pressure": -1.0}], "struck.side.layers.0.pressure", ">= 0"),
    ([{"depth": [0, 0.01], "pressure": 1e5, "thickness": 1}], "struck.side.layers.0.thickness", "unknown key"),
    ([{"depth": [k * 0.01, (k + 1) * 0.01], "pressure": 1e5, "ruptures": True} for k in range(3)],
     "struck.side.layers.2.ruptures", "at most two"),
    ([{"depth": [k * 0.01, (k + 1) * 0.01], "pressure": 1e5} for k in range(L.MAX_LAYERS + 1)],
     "struck.side.layers", "too many layers"),
    ("soft", "struck.side.layers", "array of tables"),
])
def test_bad_layers_are_refused_with_the_key_and_the_rule(layers, key, words):
    with pytest.raises(ScenarioError) as err:
        layered(scenario(), layers)
    assert err.value.key == key and words in str(err.value), str(err.value)


def test_a_homogeneous_side_keeps_its_hash():
    """The side models' keys are left out of a homogeneous side's canonical form: the hashes of
    existing scenarios (and the datasets that carry them) are unchanged."""
    d = read_toml(SCENARIOS / "model_scale_oblique_60.toml")
    plain = collsim.scenario_from_dict(d)
    d["struck"]["side"]["model"] = "homogeneous"
    assert collsim.scenario_from_dict(d).hash == plain.hash
    assert "model" not in collsim.model._fields.to_mapping(plain)["struck"]["side"]


def test_breach_through_a_sweep_read_results_and_summarize(tmp_path):
    """A sweep over the speed and the outer shell's pressure on a layered side: the breach columns are
    nullable booleans that say exactly whether the penetration reached the plating's depth, null for
    the inner hull the side does not have; read_results joins them, breach_probability is k/n with
    the Clopper–Pearson interval, and summarize prints it."""
    from scipy.stats import binomtest

    from helpers import to_toml

    d = read_toml(SCENARIOS / "model_scale_oblique_60.toml")
    side = d["struck"]["side"]
    side.pop("crushing_strength")
    side["model"] = "layers"
    side["layers"] = [{"depth": [0.0, 0.01], "pressure": SIGMA, "ruptures": True, "member": "outer_shell"},
                      {"depth": [0.01, 1.0], "pressure": 0.5 * SIGMA}]
    (tmp_path / "base.toml").write_text(to_toml(d))
    (tmp_path / "sweep.toml").write_text('''format = 1
base = "base.toml"
[sweep]
method = "grid"
chunk_size = 4
[sweep.parameters]
"collision.speed" = { values = [0.3, 0.45, 0.6, 0.75] }
"struck.side.layers.0.pressure" = { values = [0.6e5, 1.2e5, 2.4e5] }
''')
    collsim.sweep(tmp_path / "sweep.toml", tmp_path / "out", progress=False)
    df = collsim.read_results(tmp_path / "out")
    ok = df[df.status == "ok"]
    assert len(ok) == 12
    assert df.outer_breach.dtype == bool or str(df.outer_breach.dtype) in ("boolean", "object")
    assert df.inner_breach.isna().all()
    reached = ok.max_penetration >= 0.01
    assert (ok.outer_breach.astype(bool) == reached).all()
    assert 0 < reached.sum() < len(ok)            # the design straddles the breach
    assert (ok.outer_breach_penetration[reached] == 0.01).all()
    assert ok.outer_breach_time[~reached].isna().all()
    assert (ok.outer_breach_energy[reached] < ok.deformation_energy[reached]).all()
    bp = collsim.breach_probability(df, "outer")
    k = int(reached.sum())
    ci = binomtest(k, 12).proportion_ci(method="exact")
    assert (bp.breached, bp.cases, bp.probability) == (k, 12, k / 12)
    assert (bp.low, bp.high) == (pytest.approx(ci.low), pytest.approx(ci.high))
    assert bp.low < bp.probability < bp.high
    assert collsim.breach_probability(df, "inner").cases == 0
    text = collsim.summarize(tmp_path / "out")
    assert f"outer shell breached in {k} of 12 ok cases" in text and "inner hull" not in text


# ---------------------------------------------------------------- double hull
DOUBLE_HULL = {"outer_shell_thickness": 0.010, "inner_hull_thickness": 0.008, "width": 0.8, "web_spacing": 2.0,
               "web_thickness": 0.008, "stringer_spacing": 1.4, "stringer_thickness": 0.008,
               "yield_strength": 235e6, "ultimate_strength": 400e6}


def double_hull_scenario(**over):
    """The full-scale inland-tanker collision (paraboloid bulb, λ = 35 of the model tests) with a
    double side of the given particulars (no girder: the side plane stays put)."""
    d = read_toml(SCENARIOS / "full_scale_inland_tanker.toml")
    side = d["struck"]["side"]
    side.pop("crushing_strength")
    side["model"] = "double_hull"
    side["double_hull"] = dict(DOUBLE_HULL)
    d["struck"].pop("hull_girder", None)
    return collsim.scenario_from_dict(d).replace(**over)


def test_a_double_hull_is_its_shells_webs_and_stringers():
    """The generated structure against the formulas: the shell's rupture depth (ℓ/2)·sqrt((1 + ε)² − 1)
    for the panel's short span, its membrane pressure 8σ0·t·d/ℓ² rising to it, the torn shell at
    0.77·ε·σ0·t/δ_r, the members' line forces 3.5·(t/b)^0.67·σ0·t (b the other members' spacing), and
    Cowper–Symonds on σ0 with the option."""
    scn = double_hull_scenario()
    dh = DOUBLE_HULL
    s0 = 0.5 * (dh["yield_strength"] + dh["ultimate_strength"])
    span = 1.4
    d_r = 0.7 * math.sqrt(1.1 ** 2 - 1.0)
    st = scn.struck.side.structure()
    assert st.breach_depths == pytest.approx((d_r, 0.8 + d_r))
    outer = [r for r in st.layers if r[5] == 0]
    assert outer[-1][1] == pytest.approx(d_r)
    mid = 0.5 * (outer[-1][0] + outer[-1][1])
    assert outer[-1][2] == pytest.approx(8 * s0 * 0.010 * mid / span ** 2)
    assert outer[0][3] == pytest.approx(0.77 * 0.1 * s0 * 0.010 / d_r)
    q_w, _, _, q_s, _, _, w = st.members
    assert q_w == pytest.approx(3.5 * (0.008 / 1.4) ** 0.67 * s0 * 0.008)
    assert q_s == pytest.approx(3.5 * (0.008 / 2.0) ** 0.67 * s0 * 0.008)
    assert w == 0.8
    fast = scn.replace(**{"struck.side.double_hull.strain_rate": True})
    vn = fast.normal_speed
    rate = 1 + (vn / 2.0 / 40.4) ** 0.2
    assert fast.struck.side.structure(vn).members[0] == pytest.approx(rate * q_w)


def _push_work(scn, depth, n=240):
    """Quasi-static work of pushing A's bow straight along the side's normal to ``depth`` [J]."""
    h = ContactHarness(scn)
    work, prev = 0.0, None
    for s in np.linspace(0.0, depth, n + 1):
        f, _ = h.eval(h.state(shift=tuple(s * h.axis)))
        if prev is not None:
            work += 0.5 * (f + prev[0]) @ ((s - prev[1]) * h.axis)
        prev = (f, s)
    return work


def _cut_area(bow, offset, half, delta, n=20001):
    """Area [m²] of a member's plane crossed by the paraboloid pushed along its axis, normal to the side,
    to ``delta``: ∫_0^δ the chord 2·half·sqrt((δ − d)/c − offset²) of the bow's section at the depth d
    through the plane (``offset``: the plane's distance from the axis over the section's other half axis)."""
    dd = np.linspace(0.0, delta, n)
    return np.trapezoid(2 * half * np.sqrt(np.clip((delta - dd) / bow.c - offset ** 2, 0.0, None)), dd)


@pytest.mark.parametrize("family", ["web", "stringer"])
def test_a_member_resists_by_its_folding_force_times_the_area_of_its_cut(family):
    """Pushed 0.6 m into the side normally (the bulb's cut 1.62 m wide and 1.30 m high), at the default
    resolution, with one web frame (or one stringer) at offsets from the bulb's axis up to 0.9 of the
    cut's half width (or height), and the other members out of reach: the work beyond that of the same
    push with the member out of reach is q × the area of the member's plane the bulb crossed, the
    closed form :func:`_cut_area`.  Within 0.5 % (measured at most 0.02 %, but 0.12 % for the stringer at
    0.9): each element carries the trace of the member's plane across its own cell, where its
    quadratic depth is within the double side.  Spread over the two nearest columns by a tent one cell wide, as before, the webs were
    3 % short on the axis and 13–35 % over at 0.8–0.9 of the half width (measured)."""
    web = family == "web"
    far = {"struck.side.double_hull.web_x": 1.0} if web else {
        "struck.side.double_hull.stringer_spacing": 3.9, "struck.side.double_hull.stringer_z": 3.9}
    base = double_hull_scenario(**far)
    bow = base.striking.bow
    delta = 0.6
    zt = bow.tip[1] + base.struck.draught - base.striking.draught      # the bulb's axis above B's keel
    half_x, half_z = bow.a * math.sqrt(delta / bow.c), bow.b * math.sqrt(delta / bow.c)
    assert half_x < 1.0 and zt + half_z < 3.9 and zt - half_z > 0      # the other members out of reach
    q = base.struck.side.structure().members[0 if web else 3]
    w0 = _push_work(base, delta)
    for f in (0.0, 0.37, 0.8, 0.9):
        if web:
            on = base.replace(**{"struck.side.double_hull.web_x": -f * half_x})
            expect = q * _cut_area(bow, f * half_x / bow.a, bow.b, delta)
        else:
            on = base.replace(**{"struck.side.double_hull.stringer_z": zt - f * half_z})
            expect = q * _cut_area(bow, f * half_z / bow.b, bow.a, delta)
        diff = _push_work(on, delta) - w0
        print(f"\n{family} at {f:.2f} of the half cut: work difference {diff:.6g} J, closed form {expect:.6g} J")
        assert diff == pytest.approx(expect, rel=5e-3)


@pytest.mark.parametrize("family, delta", [("web", 0.6), ("web", 1.5), ("stringer", 0.6), ("stringer", 1.5)])
def test_the_decoupled_work_smears_the_members_as_the_mean_over_where_they_sit(family, delta):
    """The decoupled models (and the crush grid's sizing) see a double hull's webs and stringers smeared
    over the side (``collsim.sides.layer_table``). Thickening one family's plates changes its line force
    q alone (the shells' layers stay), so the decoupled work of a normal push to δ changes by Δq × the
    area of the family's planes the bulb crossed within the double side (depths 0 … w), averaged over
    where the planes sit relative to the bulb's axis — the kernel's lines of the test above, sampled at
    64 positions across a spacing. Inside the double side (0.6 m) and past the inner hull (1.5 m, the
    shells torn, the members loaded only between the shells). Before, the decoupled work left the
    members out and put the double hull's decoupled penetration 2.2–3.0× deeper than the coupled one
    (the family benchmark's cases), and the crush grid's cells that much coarser."""
    base = double_hull_scenario()
    thick = base.replace(**{f"struck.side.double_hull.{family}_thickness": 0.012})
    bow = base.striking.bow
    slope = sides.paraboloid_area_slope(bow, 90.0)
    i = 0 if family == "web" else 3
    members = base.struck.side.structure().members
    dq = thick.struck.side.structure().members[i] - members[i]
    spacing, w = members[i + 2], members[6]
    half, other = (bow.a, bow.b) if family == "web" else (bow.b, bow.a)
    dd = np.linspace(0.0, min(delta, w), 20001)

    def crossed(y):            # the plane at y from the axis: ∫ over its depths 0 … min(δ, w) of the chord
        return np.trapezoid(2 * other * np.sqrt(np.clip((delta - dd) / bow.c - (y / half) ** 2, 0.0, None)), dd)

    reach = half * math.sqrt(delta / bow.c)
    n = int(reach / spacing) + 2
    mean = np.mean([sum(crossed(phi + j * spacing) for j in range(-n, n + 1))
                    for phi in (np.arange(64) + 0.5) / 64 * spacing])
    diff = (sides.side_work(thick.struck.side, lambda s: 0.5 * slope * s * s, delta)
            - sides.side_work(base.struck.side, lambda s: 0.5 * slope * s * s, delta))
    assert diff == pytest.approx(dq * mean, rel=1e-3)


def test_the_decoupled_penetration_of_a_double_hull_takes_its_strain_rate():
    """With ``strain_rate`` the kernel's side is that of the case's normal speed; so is the decoupled one's:
    a stiffer side, a shallower decoupled penetration for the same normal energy."""
    slow = double_hull_scenario()
    fast = slow.replace(**{"struck.side.double_hull.strain_rate": True})
    e = minorsky(slow)
    assert decoupled_damage(fast, e)[0] < 0.9 * decoupled_damage(slow, e)[0]


def test_member_traces_across_the_cells_add_up_to_the_line_and_load_where_the_depth_says():
    """``sides.cell_chord``: over a grid of cells, the measures of a member's traces across the cells
    (its plane's line x_u·Δu + x_w·Δw = r, ∫∫ δ(x_u·Δu + x_w·Δw − r) over each) add up to the line's
    length across the grid / |g|, for lines at random orientations and offsets, one parallel to the
    cells' sides, one across them and one on the boundary of two cells (half in each); and
    ``sides.family_lines`` loads the part of a trace where the element's quadratic depth is within
    0 … w, against sampling the trace."""
    from collsim.kernels.sides import family_lines
    from collsim.kernels.sides import cell_chord, member_reach
    rng = np.random.default_rng(3)
    hu, hw, n = 0.04, 0.03, 12
    lines = [(*rng.normal(size=2), rng.uniform(-0.2, 0.2)) for _ in range(20)]
    lines += [(1.0, 0.0, 0.0123), (0.0, 0.8, -0.05), (1.0, 0.0, 2 * hu * 3 + hu)]
    for xu, xw, r in lines:
        along_w = abs(xu) >= abs(xw)            # the line runs along w across the cells
        nu, nw = (3 * n, n) if along_w else (n, 3 * n)
        total = 0.0
        for i in range(-nu, nu + 1):
            for j in range(-nw, nw + 1):
                rr = r - xu * 2 * hu * i - xw * 2 * hw * j
                if abs(rr) <= member_reach(xu, xw, hu, hw):
                    h, inv = cell_chord(rr, xu, xw, hu, hw)[4:]
                    total += 2 * h * inv
        exact = 2 * (2 * nw + 1) * hw / abs(xu) if along_w else 2 * (2 * nu + 1) * hu / abs(xw)
        assert total == pytest.approx(exact, rel=1e-6), (xu, xw, r)     # the ramp blurs a boundary by 1e-9
    for _ in range(200):
        xu, xw = rng.normal(size=2)
        r = rng.uniform(-1.0, 1.0) * (abs(xu) * hu + abs(xw) * hw)
        depth, pu, pw, wm = rng.uniform(-0.05, 0.1), *rng.normal(size=2), 0.06
        cuu, cww = rng.normal(size=2) * 20
        load, line = family_lines(1.0, r, 1e6, 0.0, xu, xw, hu, hw, depth, pu, pw, cuu, cww, wm)
        t = np.linspace(-1.0, 1.0, 400_001)
        if abs(xu) >= abs(xw):
            w = t * hw
            u = (r - xw * w) / xu
            dt = hw / abs(xu)
        else:
            u = t * hu
            w = (r - xu * u) / xw
            dt = hu / abs(xw)
        inside = (np.abs(u) <= hu) & (np.abs(w) <= hw)
        d = depth + pu * u + pw * w + 0.5 * (cuu * u * u + cww * w * w)
        assert line == pytest.approx(2 * dt * inside.mean(), abs=2e-5 * dt)
        assert load == pytest.approx(2 * dt * (inside & (d > 0) & (d <= wm)).mean(), abs=2e-5 * dt)


def test_a_double_hull_collision_absorbs_its_members_energies_and_breaches_both_shells():
    """The shipped inland collision at 3.55 m/s into the double side: both shells breached at their
    rupture depths, in order; the crushing work equals Σ over the members (shell layers' p·V, webs'
    and stringers' q × crushed cut area) within 0.5 % at the default resolution."""
    scn = double_hull_scenario()
    res = collsim.simulate(scn, timeseries=False)
    assert res.status == "ok"
    e, p = res.energy.iloc[0], res.penetration.iloc[0]
    d_o, d_i = scn.struck.side.breach_depths
    assert p.outer_breach and p.inner_breach
    assert (p.outer_breach_penetration, p.inner_breach_penetration) == (pytest.approx(d_o), pytest.approx(d_i))
    assert p.outer_breach_time < p.inner_breach_time
    members = {m: e[f"member_energy_{m}"] for m in L.MEMBER_TYPES}
    assert all(members[m] > 0 for m in ("outer_shell", "web_frames", "stringers", "inner_hull"))
    assert sum(members.values()) == pytest.approx(e.crushing_work, rel=0.005)


def _pz_energy_to_inner_breach(scn):
    """Pedersen & Zhang's per-member energy [J] when the paraboloid, pressed normally at midship on a
    web frame, reaches the inner hull's rupture depth δ_i: E1 = 0.77·ε·σ0·R1 for both shells (R1 = t
    × the bow's cut through the shell's plane), E2 = 3.5·(t/b)^0.67·σ0·R2 for every web and stringer
    (R2 = t × the area of its plane the bow crossed between the shells)."""
    dh = scn.struck.side.double_hull
    bow = scn.striking.bow
    s0 = 0.5 * (dh.yield_strength + dh.ultimate_strength)
    a, b, c, w = bow.a, bow.b, bow.c, dh.width
    d_o, d_i = scn.struck.side.breach_depths
    area = math.pi * a * b / c                         # dA/dδ of the paraboloid's cut
    e1 = 0.77 * dh.rupture_strain * s0 * area * (dh.outer_shell_thickness * d_i
                                                  + dh.inner_hull_thickness * (d_i - w))
    zt = bow.tip[1] + scn.struck.draught - scn.striking.draught     # the tip above B's keel
    dd = np.linspace(0.0, w, 4001)

    def crossed(offset, half):                         # ∫_0^w chord of the cut at that offset dd
        s = d_i - dd
        return np.trapezoid(2 * half * np.sqrt(np.clip(s / c - offset ** 2, 0.0, None)), dd)

    e2 = 0.0
    for k in range(-5, 6):
        x = k * dh.web_spacing
        e2 += 3.5 * (dh.web_thickness / dh.stringer_spacing) ** 0.67 * s0 * dh.web_thickness * crossed(x / a, b)
    for j in range(1, 6):
        z = j * dh.stringer_spacing
        if z < scn.struck.depth:
            e2 += 3.5 * (dh.stringer_thickness / dh.web_spacing) ** 0.67 * s0 * dh.stringer_thickness * crossed(
                (z - zt) / b, a)
    return e1 + e2


def _critical_speed(scn, lo, hi, steps=10):
    """Bisection on the speed [m/s] for the inner hull's breach of the coupled model (bracket checked);
    returns it and the penetration row of the breaching end of the final bracket."""
    def breached(v):
        return collsim.simulate(scn.replace(**{"collision.speed": v}), timeseries=False).penetration.iloc[0]

    assert not breached(lo).inner_breach and breached(hi).inner_breach
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if breached(mid).inner_breach else (mid, hi)
    return 0.5 * (lo + hi), breached(hi)


def test_the_critical_speed_of_an_inner_hull_breach_is_where_the_per_member_method_puts_it():
    """Where the decoupled method's assumptions hold — no liquid moving in the tanks, no friction at the
    contact — the coupled model's critical speed for the inner hull's breach (bisection over the speed:
    six degrees of freedom each, memory radiation, drag, restoring all still in) lies where Pedersen &
    Zhang's per-member energy to that depth, absorbed as Minorsky's ½m*v², puts it: within the method's
    stated accuracy, about 10 % (measured +5.8 %). The coupled deformation energy at the breach is the
    method's energy within the same 10 % (measured −6 %)."""
    scn = double_hull_scenario(**{"striking.tanks": [], "struck.tanks": [],
                                  "struck.side.friction_coefficient": 0.0})
    e_pz = _pz_energy_to_inner_breach(scn)
    unit = minorsky(scn.replace(**{"collision.speed": 1.0}))        # ½m*·(1 m/s)²
    v_pz = math.sqrt(e_pz / unit)
    v_c, at = _critical_speed(scn, 0.5 * v_pz, 2.0 * v_pz)
    print(f"\ncritical speed for the inner hull: coupled {v_c:.4g} m/s, per-member (Pedersen & Zhang) "
          f"{v_pz:.4g} m/s ({e_pz / 1e6:.4g} MJ); coupled energy at the breach {at.inner_breach_energy / 1e6:.4g} MJ")
    assert v_c == pytest.approx(v_pz, rel=0.10)
    assert at.inner_breach_energy == pytest.approx(e_pz, rel=0.10)


def test_sloshing_and_friction_raise_the_critical_speed_above_the_decoupled_one():
    """With the shipped tanks half full and the side's friction, the coupled model needs a higher speed
    to tear the inner hull than the decoupled estimate: friction on the bulb's flanks takes a share of
    the contact work on the way to the same depth, and the liquid keeps energy from the side. Each
    mechanism, added to the frictionless tankless case, raises the critical speed (docs/model.md §4
    reports the figures: 2.06, 2.43, 2.66 m/s against 1.94)."""
    bare = {"striking.tanks": [], "struck.tanks": [], "struck.side.friction_coefficient": 0.0}
    cases = {"bare": bare, "friction": {k: v for k, v in bare.items() if "friction" not in k}, "shipped": {}}
    speeds = {name: _critical_speed(double_hull_scenario(**over), 1.2, 4.0, steps=7)[0]
              for name, over in cases.items()}
    print(f"\ncritical speeds: {speeds}")
    assert speeds["bare"] < speeds["friction"] < speeds["shipped"]


@pytest.mark.parametrize("over, key, words", [
    ({"outer_shell_thickness": -0.01}, "struck.side.double_hull.outer_shell_thickness", "> 0"),
    ({"ultimate_strength": 200e6}, "struck.side.double_hull.ultimate_strength", "below the yield"),
    ({"rupture_strain": 0.0}, "struck.side.double_hull.rupture_strain", "(0, 1)"),
    ({"web_spacing": 30.0}, "struck.side.double_hull.web_spacing", "larger than the ship"),
    ({"stringer_spacing": 5.0}, "struck.side.double_hull.stringer_spacing", "larger than the ship"),
    ({"width": 0.2}, "struck.side.double_hull.width", "onto the inner hull"),
    ({"rupture_length": 0.05}, "struck.side.double_hull.rupture_length", "only the GL criterion"),
    ({"frames": 3}, "struck.side.double_hull.frames", "unknown key"),
])
def test_bad_structural_input_is_refused_with_the_key(over, key, words):
    with pytest.raises(ScenarioError) as err:
        double_hull_scenario(**{f"struck.side.double_hull.{k}": v for k, v in over.items()})
    assert err.value.key == key and words in str(err.value), str(err.value)


def test_the_energy_volume_methods_run_on_the_coupled_models_destroyed_steel():
    """Pedersen & Zhang's per-member energy on the coupled run's destroyed steel within 10 % (the
    method's stated accuracy) of its crushing work; the shells' destroyed plate is t × the bow's mean
    section through each shell's layer, K·(δ − δ_r/2) for the paraboloid with δ how far the bow went
    past the shell (2 %); Minorsky's 47.2·R_T + 32.7 MJ on the same steel; null without steel."""
    scn = double_hull_scenario()
    res = collsim.simulate(scn, timeseries=False)
    e, p = res.energy.iloc[0], res.penetration.iloc[0]
    dh = scn.struck.side.double_hull
    bow = scn.striking.bow
    k = math.pi * bow.a * bow.b / bow.c
    q_w, _, _, q_s, _, _, w = scn.struck.side.structure().members
    d_o = dh.rupture_depth(dh.outer_shell_thickness)
    d_i = dh.rupture_depth(dh.inner_hull_thickness)
    shells = (dh.outer_shell_thickness * k * (p.max_penetration - d_o / 2)
              + dh.inner_hull_thickness * k * (p.max_penetration - w - d_i / 2))
    members = dh.web_thickness * e.member_energy_web_frames / q_w + dh.stringer_thickness * e.member_energy_stringers / q_s
    print(f"\nsteel {e.destroyed_steel_volume:.4g} m³: Pedersen–Zhang {e.pedersen_zhang_energy:.5g} J, Minorsky "
          f"{e.minorsky_volume_energy:.5g} J, crushing work {e.crushing_work:.5g} J")
    assert e.destroyed_steel_volume - members == pytest.approx(shells, rel=0.02)
    assert e.pedersen_zhang_energy == pytest.approx(e.crushing_work, rel=0.10)
    assert e.minorsky_volume_energy == pytest.approx(47.2e6 * e.destroyed_steel_volume + 32.7e6)
    plain = collsim.simulate(collsim.load_scenario(SCENARIOS / "model_scale_oblique_60.toml"), timeseries=False)
    assert np.isnan(plain.energy.iloc[0].pedersen_zhang_energy)


def test_the_gl_rupture_criterion_and_the_strain_rate_change_the_rupture_and_the_resistance():
    """rupture_criterion = "gl": ε_f = 0.056 + 0.54·t/l_e (l_e default 5t: 0.164), so the shells tear
    deeper, (ℓ/2)·sqrt((1 + ε_f)² − 1); with the strain rate the same case resists more and stops
    shallower."""
    base = double_hull_scenario()
    gl = double_hull_scenario(**{"struck.side.double_hull.rupture_criterion": "gl"})
    e_f = 0.056 + 0.54 / 5.0
    assert gl.struck.side.breach_depths[0] == pytest.approx(0.7 * math.sqrt((1 + e_f) ** 2 - 1))
    gl_l = double_hull_scenario(**{"struck.side.double_hull.rupture_criterion": "gl",
                                   "struck.side.double_hull.rupture_length": 0.05})
    assert gl_l.struck.side.double_hull.rupture_strain_of(0.010) == pytest.approx(0.056 + 0.54 * 0.010 / 0.05)
    fast = base.replace(**{"struck.side.double_hull.strain_rate": True})
    pen = [collsim.simulate(s, timeseries=False).penetration.iloc[0].max_penetration for s in (base, fast)]
    assert pen[1] < pen[0]
