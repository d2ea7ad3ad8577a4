"""Whole-collision oracles: the symmetric closed form, energy balance and time-step convergence of
every shipped scenario, friction stick/slip, status codes."""
import math

import numpy as np
import pytest

import collsim
from collsim.kernels import layout as L
from helpers import SCENARIO_FILES, SCENARIOS, scenario

SHIPPED = SCENARIO_FILES


def symmetric_closed_form_scenario(**extra):
    """Perpendicular impact at midship with the force through both COGs (tip at KG, equal draughts and
    KG, lcg = 0), constant added mass, no drag or restoring, rigid–plastic frictionless side."""
    over = {"collision.angle": 90.0, "collision.eccentricity": 0.0, "striking.bow.tip": [1.20, 0.07],
            "struck.side.friction_coefficient": 0.0, "struck.side.springback": 0.0,
            "solver.drag": False, "solver.restoring": False, "solver.radiation": "constant"}
    over.update(extra)
    return scenario(**over)


def test_symmetric_impact_matches_the_closed_form():
    scn = symmetric_closed_form_scenario()
    res = collsim.simulate(scn)
    assert res.status == "ok"
    a, b = scn.striking, scn.struck
    ma = a.mass * (1 + a.added_mass[0])                  # A moves in surge
    mb = b.mass * (1 + b.added_mass[1])                  # B is pushed in sway
    mstar = ma * mb / (ma + mb)
    v = scn.collision.speed
    e_closed = 0.5 * mstar * v * v
    k = scn.contact_stiffness
    pen_closed = v * math.sqrt(mstar / k)
    e = res.energy.iloc[0]
    p = res.penetration.iloc[0]
    print(f"closed form: E = {e_closed:.5f} J (coupled {e.deformation_energy:.5f}), "
          f"δ = {pen_closed * 1e3:.3f} mm (coupled {p.max_penetration * 1e3:.3f})")
    assert e.deformation_energy == pytest.approx(e_closed, rel=0.01)
    assert p.max_penetration == pytest.approx(pen_closed, rel=0.02)
    # the damage box to sub-cell accuracy: the bulb's section at the reached depth (it was 14 % short
    # at the crush cells' centres, and the same for 16, 24 and 48 elements)
    bow, d = scn.striking.bow, p.max_penetration
    assert p.damage_length == pytest.approx(2 * bow.a * math.sqrt(d / bow.c), rel=0.01)
    assert p.damage_z_max - p.damage_z_min == pytest.approx(2 * bow.b * math.sqrt(d / bow.c), rel=0.01)
    # the force went through both COGs: no roll, pitch or yaw, no vertical or tangential force
    ts = res.timeseries
    for col in ("striking_roll", "striking_pitch", "striking_yaw", "struck_roll", "struck_pitch", "struck_yaw"):
        assert np.abs(ts[col] - ts[col].iloc[0]).max() < 1e-9
    assert res.penetration.iloc[0].max_tangential_force < 1e-6 * p.max_normal_force
    # momentum: B ends with A's lost momentum (no external forces)
    u_a = ts.striking_u.iloc[-1]
    v_b = -ts.struck_v.iloc[-1]                        # B is pushed towards −y
    assert ma * (v - u_a) == pytest.approx(mb * v_b, rel=1e-9)


def test_stage_wise_contact_update_also_matches_and_is_closer_in_penetration():
    scn = symmetric_closed_form_scenario(**{"solver.contact_update": "stage"})
    res = collsim.simulate(scn, timeseries=False)
    a, b = scn.striking, scn.struck
    ma, mb = a.mass * (1 + a.added_mass[0]), b.mass * (1 + b.added_mass[1])
    mstar = ma * mb / (ma + mb)
    pen_closed = scn.collision.speed * math.sqrt(mstar / scn.contact_stiffness)
    step_pen = collsim.simulate(symmetric_closed_form_scenario(), timeseries=False).penetration.iloc[0].max_penetration
    stage_pen = res.penetration.iloc[0].max_penetration
    assert res.energy.iloc[0].deformation_energy == pytest.approx(0.5 * mstar * scn.collision.speed ** 2, rel=0.01)
    assert abs(stage_pen - pen_closed) < abs(step_pen - pen_closed)
    assert stage_pen == pytest.approx(pen_closed, rel=0.005)


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_scenarios_balance_energy_and_converge_in_the_time_step(path):
    scn = collsim.load_scenario(path)
    res = collsim.simulate(scn, timeseries=False)
    e = res.energy.iloc[0]
    assert res.status == "ok"
    assert abs(e.energy_balance_error) < 0.005
    assert e.max_energy_balance_error < 0.005
    assert e.deformation_energy > 0 and e.plastic_energy <= e.deformation_energy
    parts = (e.kinetic_energy_striking + e.kinetic_energy_struck + e.plastic_energy + e.drag_work_striking
             + e.drag_work_struck + e.restoring_energy + e.sloshing_energy + e.bending_energy
             + e.radiation_damping_work_striking + e.radiation_damping_work_struck)
    assert parts == pytest.approx(e.available_energy, rel=0.005)
    half = collsim.simulate(scn.replace(**{"solver.time_step": scn.time_step / 2}), timeseries=False)
    e2, p1, p2 = half.energy.iloc[0], res.penetration.iloc[0], half.penetration.iloc[0]
    d_e = e.deformation_energy / e2.deformation_energy - 1
    d_p = p1.max_penetration / p2.max_penetration - 1
    print(f"{path.stem}: E_def {e.deformation_energy:.5g} J (dt/2: {e2.deformation_energy:.5g}, {100 * d_e:+.2f} %), "
          f"δ_max {p1.max_penetration * 1e3:.3f} mm (dt/2: {p2.max_penetration * 1e3:.3f}, {100 * d_p:+.2f} %), "
          f"balance {e.energy_balance_error:.1e}")
    assert abs(d_e) < 0.005
    assert abs(d_p) < 0.005            # the midpoint contact is second order (the held force: up to 1.8 %)


def test_model_scale_energies_are_in_the_measured_order_of_magnitude():
    for path in SHIPPED:
        if path.stem.startswith("model_scale"):
            e = collsim.simulate(collsim.load_scenario(path), timeseries=False).energy.iloc[0]
            assert 0.5 < e.deformation_energy < 10.0, path.stem     # measured: 2–5 J


def _energy(mu, angle=60.0):
    scn = scenario(**{"collision.angle": angle, "struck.side.friction_coefficient": mu,
                      "struck.side.springback": 0.0, "solver.drag": False})
    return collsim.simulate(scn, timeseries=False).energy.iloc[0]


def test_friction_slides_below_and_sticks_above_the_critical_coefficient():
    """Sliding: the absorbed energy grows with μ.  Sticking: once μ exceeds what sticking needs,
    more friction changes nothing (the ships move together at the contact)."""
    e0, e1, e3 = _energy(0.0), _energy(0.1), _energy(0.3)
    assert e0.friction_work == 0.0
    assert e0.deformation_energy < e1.deformation_energy < e3.deformation_energy
    s1, s2 = _energy(3.0), _energy(6.0)
    assert s1.deformation_energy > e3.deformation_energy
    assert s2.deformation_energy == pytest.approx(s1.deformation_energy, rel=0.01)


def test_mirror_symmetric_collisions_give_equal_energy_without_rotational_asymmetry():
    """β ↔ 180° − β with the eccentricity mirrored gives the same energy when both ships are
    fore-aft symmetric (lcg = 0) and nothing else breaks the mirror (no drag: its Reynolds number
    and the surge friction are fore-aft symmetric too, but keep the test exact)."""
    over = {"solver.drag": False, "striking.lcg": 0.0, "struck.lcg": 0.0}
    a = collsim.simulate(scenario(**{"collision.angle": 60.0, "collision.eccentricity": 0.1, **over}), timeseries=False)
    b = collsim.simulate(scenario(**{"collision.angle": 120.0, "collision.eccentricity": -0.1, **over}), timeseries=False)
    ea, eb = a.energy.iloc[0], b.energy.iloc[0]
    for col in ("deformation_energy", "elastic_energy", "friction_work", "crushing_work"):
        assert ea[col] == pytest.approx(eb[col], rel=1e-9), col          # measured: 1e-15 … 4e-13
    pa, pb = a.penetration.iloc[0], b.penetration.iloc[0]
    for col in ("damage_length", "max_penetration", "crushed_volume"):
        assert pa[col] == pytest.approx(pb[col], rel=1e-9), col


def test_status_codes_bow_overrun_and_roll_limit():
    short_bow = scenario(**{"collision.angle": 90.0, "collision.eccentricity": 0.0, "striking.bow.length": 0.015})
    assert collsim.simulate(short_bow, timeseries=False).status == "bow_overrun"
    tight_roll = scenario(**{"solver.roll_limit": 0.05})
    assert collsim.simulate(tight_roll, timeseries=False).status == "roll_limit"
    short = scenario(**{"solver.max_duration": 0.05})
    assert collsim.simulate(short, timeseries=False).status == "max_duration"


def _contact_stiffness(scn):
    bow, side = scn.striking.bow, scn.struck.side
    return math.pi * side.crushing_strength * bow.a * bow.b / bow.c


@pytest.mark.parametrize("mu", [0.0, 0.3])
@pytest.mark.parametrize("springback", [0.0005, 0.002])
def test_a_straight_withdrawal_returns_the_pressure_work_whatever_the_friction(mu, springback):
    """Symmetric impact, straight withdrawal along the side's normal: the recovering foam follows the
    bulb along that normal, so friction does no work in unloading and the elastic energy is the
    recovery work of the pressure alone, k·(δ_max·s/2 − s²/6) for the paraboloid (the friction along
    the bulb's velocity relative to the rigid hull gave 0.28 of it at μ = 0.3)."""
    scn = symmetric_closed_form_scenario(**{"struck.side.friction_coefficient": mu,
                                            "struck.side.springback": springback})
    res = collsim.simulate(scn)
    assert res.status == "ok"
    e, d = res.energy.iloc[0], res.penetration.iloc[0].max_penetration
    analytic = _contact_stiffness(scn) * (d * springback / 2 - springback ** 2 / 6)
    assert e.elastic_energy == pytest.approx(analytic, rel=0.02)
    ts = res.timeseries
    unloading = ts.index > ts.deformation_energy.idxmax()
    fr = ts.friction_work[unloading]
    assert fr.max() - fr.min() <= 1e-9 * max(e.deformation_energy, 1e-300)   # no rubbing in unloading
    if mu > 0:
        assert e.friction_work > 0.1 * e.deformation_energy                       # but friction while loading


@pytest.mark.parametrize("angle", [60.0, 120.0])
def test_oblique_springback_against_the_independent_numpy_reference(angle):
    """Oblique impact with a large springback (2 mm) and friction: the elastic energy, friction and
    crushing work of the kernel against benchmarks/reference.py, a separate vectorised NumPy
    implementation of the same contact rules stepped by scipy's RK45."""
    from benchmarks.reference import ReferenceCase

    scn = scenario(**{"collision.angle": angle, "struck.side.springback": 0.002, "solver.radiation": "constant"})
    e = collsim.simulate(scn, timeseries=False).energy.iloc[0]
    ref = ReferenceCase(scn).run()
    assert ref["status"] == "ok"
    assert e.elastic_energy > 0.005 * e.deformation_energy
    for col in ("elastic_energy", "friction_work", "crushing_work", "deformation_energy"):
        assert e[col] == pytest.approx(ref[col], rel=1e-8), col


@pytest.mark.parametrize("springback", [0.1, 1.0])
def test_large_springback_returns_no_more_than_was_stored(springback):
    """A springback larger than the penetration returns nearly everything: the plastic energy left is
    k·δ³/(6·s) (1 m: under 1 % of the deformation energy), and the ships never leave with more kinetic
    energy than they had (the force held at the step's start returned 5.04 J of 4.86 J)."""
    scn = symmetric_closed_form_scenario(**{"struck.side.springback": springback})
    res = collsim.simulate(scn, timeseries=False)
    e, d = res.energy.iloc[0], res.penetration.iloc[0].max_penetration
    assert d < springback
    analytic = _contact_stiffness(scn) * d ** 3 / (6 * springback)
    assert e.plastic_energy == pytest.approx(analytic, rel=0.02)
    assert e.kinetic_energy_striking + e.kinetic_energy_struck < e.available_energy


def test_the_midpoint_contact_is_second_order_and_the_held_force_first():
    """Maximum penetration of the symmetric case against its step-converged value: the midpoint
    evaluation is within 0.5 % at the default step and its error falls ~4x per halving; the force
    held at the step's start ("step", the thesis's scheme) is 1.4 % deep and falls ~2x."""
    def pen(mode, f):
        scn = symmetric_closed_form_scenario(**{"solver.contact_update": mode})
        scn = scn.replace(**{"solver.time_step": scn.time_step / f})
        return collsim.simulate(scn, timeseries=False).penetration.iloc[0].max_penetration

    ref = pen("midpoint", 8)
    err = {m: [abs(pen(m, f) / ref - 1) for f in (1, 2)] for m in ("midpoint", "step")}
    print(f"\nmax penetration error vs dt/8: midpoint {err['midpoint']}, step {err['step']}")
    assert err["midpoint"][0] < 0.005
    assert err["step"][0] > 0.01 and 1.5 < err["step"][0] / err["step"][1] < 3.0
    assert err["midpoint"][1] < err["midpoint"][0] / 3 or err["midpoint"][0] < 1e-4


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_crushing_work_equals_crushing_strength_times_crushed_volume(path):
    """The geometric check the energy balance cannot make: the work of the crushing tractions against
    σ_c × the crushed volume recorded by the crush history (a layered side: Σ p_k × the volume
    crushed in layer k), at the default step.  The force held at
    the step's start does 1.3–6.4 % less work than the volume it crushes (1.3 and 1.7 % for the
    full-scale bulb-and-stem cases with their 90 steps of contact); the midpoint force closes it to the
    contact's spatial resolution (second order in the element size: ±0.1 % at the default 24 elements
    across the patch for the homogeneous sides, 0.5 % for the layered ones, ≤ 0.06 % at 96, used here).  The check must tell the two apart: the held force's
    deficit beyond three times the midpoint's own error and beyond 1 %."""
    scn = collsim.load_scenario(path).replace(**{"solver.contact_elements": 96})
    ratios = {}
    for mode, tol in (("midpoint", 0.005), ("step", None)):
        res = collsim.simulate(scn.replace(**{"solver.contact_update": mode}), timeseries=False)
        e = res.energy.iloc[0]
        members = sum(e[f"member_energy_{m}"] for m in L.MEMBER_TYPES)
        if scn.struck.side.model == "homogeneous":
            sv = scn.struck.side.crushing_strength * res.penetration.iloc[0].crushed_volume
            assert members == pytest.approx(sv, rel=1e-12)
        else:                                   # a layered side: Σ p_k·V_k (tests/test_sides.py)
            sv = members
        ratio = ratios[mode] = res.energy.iloc[0].crushing_work / sv - 1
        if tol is not None:
            assert abs(ratio) < tol
        else:                             # the check sees the held force's error
            assert ratio < -max(3 * abs(ratios["midpoint"]), 0.01)


TWO_LAYERS = [{"depth": [0.0, 0.65], "pressure": 5.0e6, "member": "outer_shell"},
              {"depth": [0.65, 12.0], "pressure": 0.4e6, "member": "web_frames"}]


@pytest.mark.parametrize("over", [
    {"striking.bow.entrance_angle": 45.0, "struck.side": {"model": "homogeneous", "crushing_strength": 1.0e6}},
    {"collision.angle": 60.0, "struck.side": {"model": "homogeneous", "crushing_strength": 1.0e6}},
    {"struck.side": {"model": "homogeneous", "crushing_strength": 2.0e6}},
    {"struck.side": {"model": "layers", "layers": TWO_LAYERS}},
], ids=["blunt_stem", "oblique", "soft", "two_layers"])
def test_a_bulb_and_stem_bow_buried_to_its_deck_crushes_what_it_records(over):
    """A bulb-and-stem bow driven deep into a soft side (no friction: it goes deeper), where the ships
    heave and pitch with the stem buried to the deck: the crushing work against Σ p × the crushed
    volume of the crush history, at 48 elements across the patch (the deck's mechanism, not the
    default resolution, is what this checks).  When a bow's deck rose into the side,
    the columns it entered counted their whole section (−15 % for the blunt stem, −6 % oblique, −4 % soft,
    −9.5 % two layers, non-convergent) while the deck did no work; with the section fraction recorded and
    the deck a face (docs/model.md §4.1) the two agree to the contact's resolution (≤ 0.3 %)."""
    scn = collsim.load_scenario(SCENARIOS / "full_scale_layered_double_side.toml").replace(
        **over, **{"struck.side.friction_coefficient": 0.0, "struck.side.springback": 0.02,
                   "solver.contact_elements": 48})
    res = collsim.simulate(scn, timeseries=False)
    e = res.energy.iloc[0]
    members = sum(e[f"member_energy_{m}"] for m in L.MEMBER_TYPES)
    print(f"\n{over}: work {e.crushing_work:.6g} J, Σ p·V {members:.6g} J ({100 * (e.crushing_work / members - 1):+.3f} %), "
          f"δ_max {res.penetration.iloc[0].max_penetration:.3f} m")
    assert res.status == "ok"
    assert res.penetration.iloc[0].max_penetration > 3.0           # the stem is in the side to its deck
    assert e.crushing_work == pytest.approx(members, rel=0.005)


def test_a_glancing_angle_gets_its_own_status_and_a_warning():
    """At β below atan(a / (2√(length·c))) the bulb's rim meets the side first: not a bow overrun
    with 0 J, but a status that says so, and validate/run warn with the bulb's range of angles."""
    from collsim.single import preflight

    scn = scenario(**{"collision.angle": 60.0})
    lim = scn.striking.bow.glancing_angle
    a = scn.striking.bow.a
    assert math.tan(math.radians(lim)) == pytest.approx(a / (2 * math.sqrt(scn.striking.bow.length * scn.striking.bow.c)))
    for angle in (0.9 * lim, 180.0 - 0.9 * lim):
        g = scn.replace(**{"collision.angle": angle})
        assert collsim.simulate(g, timeseries=False).status == "glancing_angle"
        assert any("glancing_angle" in w for w in preflight(g))
    inside = scn.replace(**{"collision.angle": 1.2 * lim})
    assert not any("glancing_angle" in w for w in preflight(inside))
    assert collsim.simulate(inside, timeseries=False).status != "glancing_angle"
