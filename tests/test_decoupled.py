"""Decoupled models (docs/model.md §9): analytic limits, Minorsky, properties, and the coupled kernel in
the impulsive limit against Zhang."""
import math

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import collsim
from collsim.cli import main
from collsim.decoupled import first_contact_point, minorsky, zhang
from helpers import BASE, scenario


def scalar_mobility(scn, direction):
    """Independent scalar form: dᵀ W d = Σ_ships (d·e_x)²/m_x + (d·e_y)²/m_y + (r × d)²/I_z."""
    a, b, c = scn.striking, scn.struck, scn.collision
    beta = math.radians(c.angle)
    psi = -beta
    qx, qy = first_contact_point(a, beta)
    rax, ray = math.cos(psi) * qx - math.sin(psi) * qy, math.sin(psi) * qx + math.cos(psi) * qy
    rbx, rby = c.eccentricity * b.length - b.lcg, b.breadth / 2
    dx, dy = direction
    total = 0.0
    for ship, (ex, ey), (rx, ry) in ((a, (math.cos(psi), math.sin(psi)), (rax, ray)), (b, (1.0, 0.0), (rbx, rby))):
        m = ship.mass
        am = ship.added_mass
        mx, my, iz = m * (1 + am[0]), m * (1 + am[1]), m * ship.gyradius[2] ** 2 * (1 + am[5])
        along = dx * ex + dy * ey
        across = -dx * ey + dy * ex
        total += along ** 2 / mx + across ** 2 / my + (rx * dy - ry * dx) ** 2 / iz
    return total


def test_symmetric_impact_at_midship_equals_minorsky():
    scn = scenario(**{"collision.angle": 90.0, "collision.eccentricity": 0.0})
    z = zhang(scn)
    assert z.sticking and z.critical_friction == pytest.approx(0.0, abs=1e-12)
    assert z.energy == pytest.approx(minorsky(scn), rel=1e-12)
    assert z.tangential == pytest.approx(0.0, abs=1e-12 * z.energy)


@pytest.mark.parametrize("angle", [30.0, 60.0, 90.0, 150.0])
def test_minorsky_at_oblique_angles_uses_the_mass_along_the_side_normal(angle):
    """Closed form: A's mass along the side's normal combines surge and sway (not m_A(1 + a11) at every
    angle, which made the column 7 % low at 60° and 22 % at 30°).  Independent oracle: Zhang's
    frictionless impact with yaw frozen (huge yaw added mass) is the same 1-DOF normal impact."""
    scn = scenario(**{"collision.angle": angle, "collision.eccentricity": 0.1,
                      "struck.side.friction_coefficient": 0.0})
    a, b = scn.striking, scn.struck
    beta = math.radians(angle)
    mx, my = a.mass * (1 + a.added_mass[0]), a.mass * (1 + a.added_mass[1])
    mn = mx * my / (my * math.sin(beta) ** 2 + mx * math.cos(beta) ** 2)
    mb = b.mass * (1 + b.added_mass[1])
    vn = scn.collision.speed * math.sin(beta)
    closed = 0.5 * mn * mb / (mn + mb) * vn ** 2
    assert minorsky(scn) == pytest.approx(closed, rel=1e-12)
    frozen_yaw = scn.replace(**{"striking.added_mass": [*a.added_mass[:5], 1e12],
                                "struck.added_mass": [*b.added_mass[:5], 1e12]})
    z = zhang(frozen_yaw, mu=0.0)
    assert z.normal == pytest.approx(minorsky(frozen_yaw), rel=1e-8)
    if angle != 90.0:
        assert minorsky(scn) > 0.5 * mx * mb / (mx + mb) * vn ** 2 * 1.01      # the old column was low


@pytest.mark.parametrize("angle, ecc", [(90.0, 0.18), (60.0, 0.1), (120.0, -0.25), (35.0, 0.3)])
def test_frictionless_and_sticking_limits_by_their_analytic_forms(angle, ecc):
    scn = scenario(**{"collision.angle": angle, "collision.eccentricity": ecc})
    v = scn.collision.speed * np.array([math.cos(-math.radians(angle)), math.sin(-math.radians(angle))])
    # frictionless: E = ½ v_n² / (nᵀWn)
    z0 = zhang(scn, mu=0.0)
    assert z0.energy == pytest.approx(0.5 * v[1] ** 2 / scalar_mobility(scn, (0.0, 1.0)), rel=1e-10)
    assert z0.tangential == pytest.approx(0.0, abs=1e-12)
    # sticking: E = ½ v0ᵀ W⁻¹ v0 with W from the scalar forms (polarisation of the quadratic form)
    wxx, wyy = scalar_mobility(scn, (1.0, 0.0)), scalar_mobility(scn, (0.0, 1.0))
    wxy = 0.5 * (scalar_mobility(scn, (1.0, 1.0)) - wxx - wyy)
    W = np.array([[wxx, wxy], [wxy, wyy]])
    assert zhang(scn, mu=100.0).energy == pytest.approx(0.5 * v @ np.linalg.solve(W, v), rel=1e-10)
    assert zhang(scn, mu=100.0).sticking


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(angle=st.floats(15.0, 165.0), ecc=st.floats(-0.35, 0.35), mu=st.floats(0.0, 1.5),
       mass_ratio=st.floats(0.5, 1.6), speed=st.floats(0.1, 1.0))
def test_energy_is_bounded_by_sticking_and_never_negative(angle, ecc, mu, mass_ratio, speed):
    scn = scenario(**{"collision.angle": angle, "collision.eccentricity": ecc, "collision.speed": speed,
                      "struck.side.friction_coefficient": mu, "struck.mass": 29.79 * mass_ratio,
                      "struck.draught": 0.06 * mass_ratio})
    z = zhang(scn)
    assert 0.0 <= z.energy <= z.energy_sticking * (1 + 1e-12)
    assert 0.0 <= z.energy_sliding <= z.energy_sticking * (1 + 1e-12)
    if z.sticking:
        assert z.energy_sliding == pytest.approx(z.energy_sticking, rel=1e-9)
    # the split into normal and tangential parts sums to the total (each part alone may be slightly
    # negative: W couples the directions, e.g. sticking near 90° with an eccentric contact)
    assert z.normal + z.tangential == pytest.approx(z.energy, rel=1e-12, abs=1e-15)
    assert z.energy <= scn.collision.speed ** 2 * 0.5 * scn.striking.mass * (1 + scn.striking.added_mass[0])
    assert z.sticking == (mu >= z.critical_friction)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(angle=st.floats(15.0, 165.0), ecc=st.floats(-0.35, 0.35), mu=st.floats(0.0, 1.0))
def test_mirror_symmetric_impacts_give_equal_energies(angle, ecc, mu):
    over = {"striking.lcg": 0.0, "struck.lcg": 0.0, "struck.side.friction_coefficient": mu}
    a = zhang(scenario(**{"collision.angle": angle, "collision.eccentricity": ecc, **over}))
    b = zhang(scenario(**{"collision.angle": 180.0 - angle, "collision.eccentricity": -ecc, **over}))
    assert a.energy == pytest.approx(b.energy, rel=1e-9)
    assert a.sticking == b.sticking or abs(a.critical_friction - mu) < 1e-9


def impulsive(**extra):
    """Constant added mass, no drag, contact through both COGs' height, rigid–plastic side."""
    over = {"striking.bow.tip": [1.20, 0.07], "struck.side.springback": 0.0, "solver.drag": False,
            "solver.restoring": False, "solver.radiation": "constant"}
    over.update(extra)
    return scenario(**over)


def test_coupled_kernel_against_zhang_in_the_impulsive_limit():
    rows = []
    cases = [("frictionless, perpendicular, eccentric", impulsive(**{"collision.angle": 90.0,
              "collision.eccentricity": 0.18, "struck.side.friction_coefficient": 0.0}), "frictionless"),
             ("frictionless, perpendicular, midship", impulsive(**{"collision.angle": 90.0,
              "collision.eccentricity": 0.0, "struck.side.friction_coefficient": 0.0}), "frictionless"),
             ("sticking, 60°", impulsive(**{"collision.angle": 60.0, "struck.side.friction_coefficient": 3.0}),
              "sticking"),
             ("sticking, 120°", impulsive(**{"collision.angle": 120.0, "struck.side.friction_coefficient": 3.0}),
              "sticking"),
             ("sliding, 60°, μ = 0.3", impulsive(**{"collision.angle": 60.0}), "sliding"),
             ("sliding, 45°, μ = 0.2", impulsive(**{"collision.angle": 45.0,
              "struck.side.friction_coefficient": 0.2}), "sliding")]
    for name, scn, kind in cases:
        e = collsim.simulate(scn, timeseries=False).energy.iloc[0].deformation_energy
        z = zhang(scn)
        rows.append((name, e, z.energy_sticking, z.energy_sliding, z.energy))
        if kind == "frictionless":
            assert e == pytest.approx(z.energy, rel=0.05), name
        elif kind == "sticking":
            assert z.sticking
            assert e == pytest.approx(z.energy_sticking, rel=0.05), name
        else:
            assert not z.sticking
            assert z.energy_sliding <= e <= z.energy_sticking, name
    print("\ncase                                     coupled   Zhang stick  Zhang slide  Zhang")
    for r in rows:
        print(f"{r[0]:40} {r[1]:8.4f} {r[2]:12.4f} {r[3]:12.4f} {r[4]:8.4f}   ({100 * (r[1] / r[4] - 1):+.1f} %)")


def test_energy_tables_carry_the_decoupled_columns():
    res = collsim.simulate(collsim.load_scenario(BASE), timeseries=False)
    scn = res.scenario
    assert res.energy.zhang_energy.iloc[0] == pytest.approx(zhang(scn).energy, rel=1e-15)
    assert res.energy.minorsky_energy.iloc[0] == pytest.approx(minorsky(scn), rel=1e-15)


def test_compare_command_prints_the_table():
    res = CliRunner().invoke(main, ["compare", str(BASE)])
    assert res.exit_code == 0, res.output
    for word in ("coupled, total", "coupled, plastic", "Zhang, sticking", "Zhang, sliding", "Minorsky",
                 "depth [mm]", "vs coupled"):
        assert word in res.output


def test_run_plot_writes_non_empty_png_figures(tmp_path):
    res = CliRunner().invoke(main, ["run", str(BASE), "--out", str(tmp_path), "--plot", "--quiet"])
    assert res.exit_code == 0, res.output
    for name in ("force_penetration", "time_histories", "energy_distribution", "penetration_path"):
        data = (tmp_path / f"{name}.png").read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_zhang_over_many_cases_equals_one_case_at_a_time_to_the_bit():
    """The sweep's column and `collsim compare` share one stacked solve: the stacking (40 cases in
    one batch, random angles, eccentricities, μ and struck speeds, both stick and slide) must not
    change a single bit — the same case gives the same number whatever batch it is in."""
    from collsim.decoupled import zhang_energy_batch

    rng = np.random.default_rng(3)
    scns = [scenario(**{"collision.angle": float(a), "collision.eccentricity": float(e),
                        "struck.side.friction_coefficient": float(m), "collision.struck_speed": float(u)})
            for a, e, m, u in zip(rng.uniform(10, 170, 40), rng.uniform(-0.35, 0.35, 40), rng.uniform(0, 1.5, 40),
                                  rng.uniform(0, 0.2, 40))]
    single = [zhang(s) for s in scns]
    assert {z.sticking for z in single} == {True, False}
    np.testing.assert_array_equal(zhang_energy_batch(scns), [z.energy for z in single])
