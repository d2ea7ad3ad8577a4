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
from helpers import SCENARIOS, read_toml, scenario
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
            assert b[col] == pytest.approx(a[col], rel=1e-12, abs=1e-15), col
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
