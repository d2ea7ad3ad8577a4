"""Free-motion oracles of the Kirchhoff equations (docs/model.md §2)."""
import math

import numba
import numpy as np
import pytest

from collsim.kernels import layout as L
from collsim.kernels.rigid_body import kinetic_energy, rotation, ship_rhs, ship_rotation
from collsim.pack import pack_ship
from helpers import dp5_history, no_hook, scenario

NO_MOMENTUM = np.zeros(6)          # no sloshing masses: nothing beyond M·ν in the gyroscopic terms


@numba.njit
def _ship_under_wrench(y, dydt, args):
    row, wrench, R = args
    ship_rotation(y, 0, R)
    ship_rhs(row, y, 0, wrench, NO_MOMENTUM, R, dydt)


def integrate_ship(row, y0, wrench, h, n):
    return dp5_history(_ship_under_wrench, no_hook, (row, wrench, np.zeros((3, 3))), y0, h, n)[-1]


def _row(radiation="constant"):
    scn = scenario(**{"solver.radiation": radiation})
    return pack_ship(scn.striking, scn)


def inertial_momenta(row, y):
    M = row[L.SH_M:L.SH_M + 36].reshape(6, 6)
    ph = M @ y[6:12]
    R = np.zeros((3, 3))
    rotation(y[3], y[4], y[5], R)
    p = R @ ph[:3]
    h = R @ ph[3:] + np.cross(y[:3], p)
    return p, h


def test_generalised_mass_is_mass_plus_added_mass():
    scn = scenario(**{"solver.radiation": "constant"})
    row = pack_ship(scn.striking, scn)
    M = row[L.SH_M:L.SH_M + 36].reshape(6, 6)
    s = scn.striking
    m = s.mass
    expect = np.array([m, m, m, m * s.gyradius[0] ** 2, m * s.gyradius[1] ** 2, m * s.gyradius[2] ** 2])
    np.testing.assert_allclose(np.diag(M), expect * (1 + np.array(s.added_mass)), rtol=1e-14)
    np.testing.assert_allclose(row[L.SH_MINV:L.SH_MINV + 36].reshape(6, 6) @ M, np.eye(6), atol=1e-12)


def test_memory_mode_mass_is_rigid_body_mass_plus_the_strip_theory_infinite_frequency_added_mass():
    from collsim.hydro.added_mass import rigid_body_mass
    from collsim.hydro.strip import hull_hydro

    scn = scenario(**{"solver.radiation": "memory"})
    s, env = scn.striking, scn.environment
    M = pack_ship(s, scn)[L.SH_M:L.SH_M + 36].reshape(6, 6)
    expect = rigid_body_mass(s) + hull_hydro(s, env.water_density, env.gravity).A_inf
    np.testing.assert_allclose(M, expect, rtol=1e-14)
    assert 0.1 < M[1, 1] / s.mass - 1 < 0.4          # A∞ in sway ≈ 0.2 m (docs/model.md), not the 0.85 of "constant"


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_free_motion_conserves_energy_and_inertial_momenta(seed):
    row = _row()
    rng = np.random.default_rng(seed)
    y0 = np.zeros(12)
    y0[:3] = rng.normal(size=3)
    y0[3:6] = rng.normal(scale=0.1, size=3)
    y0[6:9] = rng.normal(scale=0.5, size=3)
    y0[9:12] = rng.normal(scale=0.5, size=3)
    e0 = kinetic_energy(row, y0, 0)
    p0, h0 = inertial_momenta(row, y0)
    y = integrate_ship(row, y0, np.zeros(6), 1e-3, 2000)
    p1, h1 = inertial_momenta(row, y)
    assert kinetic_energy(row, y, 0) == pytest.approx(e0, rel=1e-8)
    np.testing.assert_allclose(p1, p0, rtol=1e-7, atol=1e-9 * np.abs(p0).max())
    np.testing.assert_allclose(h1, h0, rtol=1e-7, atol=1e-9 * np.abs(h0).max())


def test_constant_force_at_cog_changes_momentum_by_its_impulse():
    # without added mass the translational mass is isotropic: no Munk moment, no rotation, so the
    # body axes stay the inertial axes throughout and the force is constant in both
    row = _row("none")
    M = row[L.SH_M:L.SH_M + 36].reshape(6, 6)
    y0 = np.zeros(12)
    y0[6] = 0.4
    force = np.array([3.0, -2.0, 0.5, 0.0, 0.0, 0.0])
    T = 1.5
    y = integrate_ship(row, y0, force, 1e-3, 1500)
    dP = M[:3, :3] @ (y[6:9] - y0[6:9])
    np.testing.assert_allclose(dP, force[:3] * T, rtol=1e-9)
    # and the position follows the constant acceleration exactly
    acc = np.linalg.solve(M[:3, :3], force[:3])
    np.testing.assert_allclose(y[:3], y0[6:9] * T + 0.5 * acc * T * T, rtol=1e-9)


def test_munk_moment_of_unequal_added_mass():
    """With u, v ≠ 0 and a22 ≠ a11 the Kirchhoff equations give the Munk yaw moment (a22 − a11)·u·v."""
    row = _row()
    M = row[L.SH_M:L.SH_M + 36].reshape(6, 6)
    y = np.zeros(12)
    y[6], y[7] = 0.5, 0.2
    d = np.zeros(12)
    R = np.eye(3)
    ship_rhs(row, y, 0, np.zeros(6), NO_MOMENTUM, R, d)
    munk = -(M[1, 1] - M[0, 0]) * y[6] * y[7]       # N = −(m22 − m11) u v  (destabilising)
    assert M[5, 5] * d[11] == pytest.approx(munk, rel=1e-12)
    assert math.isclose(d[0], 0.5) and math.isclose(d[1], 0.2)
