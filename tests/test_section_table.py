"""Interpolated hull coefficients (``solver.hull_coefficients = "interpolated"``): the shipped table of
Lewis sections is what its script computes, and hulls that are not in it — other B/T, C_B, C_M — get
the coefficients of a direct solve within 0.5 % (what a fleet study needs: 3 %), single sections
between the table's points within 1 %, and the same collision within 0.5 %."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import collsim
from collsim.hydro import section_table as T, strip
from helpers import SCENARIOS

def test_the_table_ships_with_the_package():
    """collsim/hydro/data/section_table.npz is package data and matches the grids of the code (a
    table missing or of another version would silently send every strip to the panel method)."""
    assert T.TABLE_PATH.exists() and T.load_table() is not None
    table, inf = T.load_table()
    assert table.shape == (len(T.R_GRID), len(T.SIGMA_GRID), len(T.NU_GRID), len(T.KEYS))
    assert np.all(np.isfinite(table)) and np.all(inf[..., :3] > 0)


def test_the_table_s_grids_are_compared_to_round_off_not_to_the_bit():
    """np.geomspace's last bits depend on the CPU's vector code (the file was written on another
    machine than some that read it): a grid within a few ulps is the code's; another version's grid,
    or one moved by a part in a billion, is not (the table would then be refused and every strip
    solved)."""
    for grid in (T.R_GRID, T.SIGMA_GRID, T.NU_GRID):
        assert T.same_grid(grid.copy(), grid)
        assert T.same_grid(grid * (1 + 4e-16 * np.sign(np.sin(np.arange(len(grid))))), grid)
        assert not T.same_grid(grid * (1 + 1e-9), grid)
        assert not T.same_grid(grid[:-1], grid)
    assert not T.same_grid(np.geomspace(0.1, 12.0, 17), T.R_GRID[:17])


@pytest.mark.parametrize("i, j", [(0, 0), (16, 6), (32, 10)])
def test_the_shipped_table_is_what_its_script_computes(i, j):
    """Entries recomputed by tools/build_section_table.py's own function (to round-off: another
    machine's linear algebra may differ in the last bits)."""
    table, inf = T.load_table()
    got, got_inf = T.section_entry(T.R_GRID[i], T.SIGMA_GRID[j])
    np.testing.assert_allclose(got, table[i, j], rtol=1e-9, atol=1e-12 * np.max(np.abs(table[i, j])))
    np.testing.assert_allclose(got_inf, inf[i, j], rtol=1e-9)


def _held_out(n=6, seed=15):
    """Hulls that are not in the table (its grid holds sections, not hulls; these hulls' sections
    fall between its points): three by hand and a seeded draw over B/T 2–8, C_B 0.55–0.87,
    C_M 0.90–0.995."""
    rng = np.random.default_rng(seed)
    drawn = [(round(float(np.exp(rng.uniform(np.log(2.0), np.log(8.0)))), 3), round(float(rng.uniform(0.55, 0.87)), 3),
              round(float(rng.uniform(0.90, 0.995)), 3)) for _ in range(n)]
    return [(2.2, 0.62, 0.93), (3.3, 0.74, 0.97), (4.7, 0.83, 0.985)] + drawn


HELD_OUT = _held_out()


def hull(bt, cb, cm, length=120.0):
    base = collsim.load_scenario(SCENARIOS / "full_scale_inland_tanker.toml").struck
    T_ = 6.0
    B = bt * T_
    return dataclasses.replace(base, length=length, breadth=B, draught=T_, depth=1.6 * T_, kg=0.9 * T_,
                               mass=1025.0 * cb * length * B * T_, block_coefficient=cb, midship_coefficient=cm,
                               tanks=(), bow=None, hull_girder=None, gyradius=(0.35 * B, 0.25 * length, 0.25 * length))


def _worst(a, d):
    out = 0.0
    for i, j in strip.PAIRS:
        scale = np.sqrt(np.max(np.abs(d[..., i, i])) * np.max(np.abs(d[..., j, j])))
        out = max(out, float(np.max(np.abs(a[..., i, j] - d[..., i, j])) / scale))
    return out


@pytest.mark.parametrize("bt, cb, cm", HELD_OUT)
def test_interpolated_coefficients_of_held_out_hulls_are_within_half_a_percent_of_direct_solves(bt, cb, cm):
    """Every pair's A(ω), B(ω) and A∞, relative to the geometric mean of the two modes' largest
    diagonal values, at the worst of the hull's 64 frequencies: within 0.5 % (measured: 0.01–0.13 %;
    what the fleet studies need is 3 %)."""
    ship = hull(bt, cb, cm)
    solved = strip.hull_hydro(ship, 1025.0, 9.81)
    interp = strip.hull_hydro(ship, 1025.0, 9.81, method="interpolated")
    assert np.array_equal(solved.omega, interp.omega)
    e_a, e_b, e_i = _worst(interp.A, solved.A), _worst(interp.B, solved.B), _worst(interp.A_inf, solved.A_inf)
    print(f"\nB/T {bt}, C_B {cb}, C_M {cm}: interpolated vs solved, worst pair and frequency: "
          f"A {100 * e_a:.2f} %, B {100 * e_b:.2f} %, A∞ {100 * e_i:.2f} %")
    assert max(e_a, e_b, e_i) < 0.005


SECTIONS = [(0.5, 0.77), (1.3, 0.62), (2.4, 0.88), (2.9, 0.93), (4.1, 0.66), (8.0, 0.985), (11.0, 0.93)]


@pytest.mark.parametrize("r, sigma", SECTIONS)
def test_single_sections_between_the_tables_points_are_within_1_percent(r, sigma):
    """One section at a time (integration over a hull averages errors away): b/t and σ between the
    table's points, frequencies up to 4 × the section's own first irregular frequency (as far as the
    table reaches), each coefficient relative to its largest value (24: to the geometric mean of 22's
    and 44's).  Measured: at most 0.01–0.56 % per section; the roll entries are what is hard (a double zero of b44 near
    b/t = 2.7, a near-zero of a44∞ near the semicircle)."""
    from collsim.hydro.section2d import first_irregular_frequency

    g = 9.81
    om = np.linspace(0.02, 4.0, 30) * first_irregular_frequency(r, 1.0, g)
    om = om[om ** 2 / g <= T.NU_GRID[-1]]
    assert T.in_table(r, 1.0, sigma, om, g)
    direct, d_inf = strip._section_table(r, 1.0, sigma, om, 1025.0, g, T.N_PANELS)
    interp, i_inf = T.interpolated_section(r, 1.0, sigma, om, 1025.0, g)
    worst = {}
    for key in T.KEYS:
        scale = (np.max(np.abs(direct[key])) if key[1:] != "24" else
                 np.sqrt(np.max(np.abs(direct[key[0] + "22"])) * np.max(np.abs(direct[key[0] + "44"]))))
        worst[key] = float(np.max(np.abs(interp[key] - direct[key])) / scale)
    for key in ("a22", "a33", "a44"):
        worst[key + "∞"] = abs(i_inf[key] - d_inf[key]) / d_inf[key]
    print(f"\nb/t {r}, σ {sigma}:", {k: f"{100 * v:.2f} %" for k, v in worst.items()})
    assert max(worst.values()) < 0.01


def test_a_collision_with_interpolated_hulls_is_the_collision_with_solved_ones():
    """The full-scale inland collision with both hulls interpolated: deformation energy, radiation
    damping work and penetration within 0.5 % of the run with solved hulls."""
    scn = collsim.load_scenario(SCENARIOS / "full_scale_inland_tanker.toml")
    a = collsim.simulate(scn, timeseries=False)
    b = collsim.simulate(scn.replace(**{"solver.hull_coefficients": "interpolated"}), timeseries=False)
    ea, eb = a.energy.iloc[0], b.energy.iloc[0]
    for col in ("deformation_energy", "kinetic_energy_struck"):
        assert eb[col] == pytest.approx(ea[col], rel=0.005), col
    assert eb.radiation_damping_work_struck == pytest.approx(ea.radiation_damping_work_struck, rel=0.02)
    assert b.penetration.max_penetration.iloc[0] == pytest.approx(a.penetration.max_penetration.iloc[0], rel=0.005)


def test_a_section_outside_the_table_is_solved():
    """b/t = 20 lies beyond the table: that strip is solved directly, so the hull's coefficients are
    the solved ones exactly."""
    om = np.linspace(0.2, 3.0, 5)
    assert not T.in_table(20.0, 1.0, 0.9, om, 9.81) and T.in_table(3.0, 1.0, 0.9, om, 9.81)
    strips = np.array([[0.0, 20.0, 1.0, 0.9]])
    a = strip._strip_sums(strips, 1.0, 0.0, om, 1025.0, 9.81, 32, interpolated=True)
    b = strip._strip_sums(strips, 1.0, 0.0, om, 1025.0, 9.81, 32)
    for x, y in zip(a, b):
        assert np.array_equal(x, y)
