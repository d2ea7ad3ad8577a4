"""Hydromechanics (docs/model.md §3): ITTC-1957, Hoerner drag, hydrostatics, restoring periods, drag integrals."""
import math

import numba
import numpy as np
import pytest
from scipy.integrate import quad

from collsim.hydro import hoerner_cd, hydrostatics, ittc_cf
from collsim.kernels import hydro as khydro
from collsim.kernels import layout as L
from collsim.kernels.rigid_body import ship_rhs, ship_rotation
from collsim.pack import pack_ship
from helpers import dp5_history, no_hook, scenario

NO_MOMENTUM = np.zeros(6)          # no sloshing masses: nothing beyond M·ν in the gyroscopic terms


def test_ittc_1957_published_values():
    assert ittc_cf(1e7) == pytest.approx(3.000000e-3, abs=5e-10)
    assert ittc_cf(1e9) == pytest.approx(1.530612e-3, abs=5e-10)
    assert khydro.ittc_cf(1e7) == pytest.approx(3.000000e-3, abs=5e-10)
    assert khydro.ittc_cf(1e9) == pytest.approx(1.530612e-3, abs=5e-10)
    # laminar-safe floor: finite and constant below 1e5, never the singularity at Re = 100
    assert khydro.ittc_cf(100.0) == khydro.ittc_cf(1e5) == pytest.approx(0.075 / 9)


def test_hoerner_cross_flow_drag_coefficient():
    assert hoerner_cd(4.0, 1.0) == pytest.approx(0.649, abs=5e-4)       # B/2T = 2
    assert hoerner_cd(100.0, 1.0) == pytest.approx(0.559315)              # held beyond the table
    assert hoerner_cd(2.0, 1.0) > hoerner_cd(8.0, 1.0)                     # falls with B/2T


def test_hydrostatics_of_a_box_are_exact():
    scn = scenario(**{"struck.block_coefficient": 1.0, "struck.waterplane_coefficient": 1.0,
                      "struck.mass": 1000.0 * 2.29 * 0.271 * 0.06})
    s, env = scn.struck, scn.environment
    hs = hydrostatics(s, env)
    L_, B, T = s.length, s.breadth, s.draught
    assert hs.volume == pytest.approx(L_ * B * T)
    assert hs.waterplane_area == pytest.approx(L_ * B)
    assert hs.kb == pytest.approx(T / 2)
    assert hs.gm_t == pytest.approx(T / 2 + B * B / (12 * T) - s.kg)
    assert hs.gm_l == pytest.approx(T / 2 + L_ * L_ / (12 * T) - s.kg)
    rg = env.water_density * env.gravity
    assert hs.c33 == pytest.approx(rg * L_ * B)
    assert hs.c44 == pytest.approx(rg * hs.volume * hs.gm_t)
    np.testing.assert_allclose(hs.restoring_matrix, hs.restoring_matrix.T)


def test_pitch_restoring_about_an_off_centre_cog_against_strip_integration():
    """A box whose COG is 0.05 L forward of the centre of flotation: heave and pitch restoring about
    the COG from the buoyancy of waterplane strips, ∫ρgB(ζ − xθ)dx and its moment, plus the
    ρg∇(KB − KG) term of the volume's shift; and a pitch about the centre of flotation gives no heave
    force and the moment ρg∇GM_L·θ (the parallel-axis term ρgA_w·x_f² was missing)."""
    L_, B, T = 2.29, 0.271, 0.06
    scn = scenario(**{"struck.block_coefficient": 1.0, "struck.waterplane_coefficient": 1.0,
                      "struck.mass": 1000.0 * L_ * B * T, "struck.lcg": 0.05 * L_})
    s, env = scn.struck, scn.environment
    hs = hydrostatics(s, env)
    rg = env.water_density * env.gravity
    x = np.linspace(-0.5 * L_ - s.lcg, 0.5 * L_ - s.lcg, 200001)      # waterplane, from the COG
    c35 = rg * B * np.trapezoid(x, x)
    c55 = rg * B * np.trapezoid(x * x, x) + rg * hs.volume * (T / 2 - s.kg)
    assert hs.c35 == pytest.approx(c35, rel=1e-9)
    assert hs.c55 == pytest.approx(c55, rel=1e-9)
    C = hs.restoring_matrix
    theta = 1e-3
    q = np.zeros(6)
    q[2], q[4] = hs.x_flotation * theta, theta                       # rotate about the centre of flotation
    f = -C @ q
    assert abs(f[2]) < 1e-12 * hs.c33 * abs(hs.x_flotation * theta)
    assert f[4] == pytest.approx(-rg * hs.volume * hs.gm_l * theta, rel=1e-12)
    assert rg * hs.waterplane_area * hs.x_flotation ** 2 > 0.025 * hs.c55     # 2.9 % here


def test_explicit_gm_overrides_the_estimate():
    scn = scenario(**{"struck.gm_t": 0.05, "struck.gm_l": 3.0})
    hs = hydrostatics(scn.struck, scn.environment)
    assert hs.gm_t == 0.05 and hs.gm_l == 3.0


@numba.njit
def _ship_on_its_restoring(y, dydt, args):
    row, R, w = args
    ship_rotation(y, 0, R)
    khydro.restoring_wrench(row, y, 0, R, w)
    ship_rhs(row, y, 0, w, NO_MOMENTUM, R, dydt)


def free_oscillation(row, y0, h, n):
    return dp5_history(_ship_on_its_restoring, no_hook, (row, np.zeros((3, 3)), np.zeros(6)), y0, h, n)


def _period(signal, h):
    s = signal - signal.mean()
    idx = np.where((s[:-1] < 0) & (s[1:] >= 0))[0]
    t = idx + (-s[idx]) / (s[idx + 1] - s[idx])          # linear interpolation of up-crossings
    return float(np.mean(np.diff(t)) * h)


@pytest.mark.parametrize("dof, index", [("heave", 2), ("roll", 3)])
def test_free_heave_and_roll_oscillate_at_the_hydrostatic_natural_period(dof, index):
    scn = scenario(**{"striking.lcg": 0.0})
    row = pack_ship(scn.striking, scn)
    M = row[L.SH_M:L.SH_M + 36].reshape(6, 6)
    y0 = np.zeros(12)
    y0[2] = row[L.SH_KG] - row[L.SH_T]
    y0[index] += 1e-3 if dof == "heave" else math.radians(1.0)
    c = row[L.SH_C33] if dof == "heave" else row[L.SH_C44]
    period = 2 * math.pi * math.sqrt(M[index if dof == "heave" else 3, index if dof == "heave" else 3] / c)
    h = period / 200
    out = free_oscillation(row, y0, h, 2000)
    measured = _period(out[:, index], h)
    assert measured == pytest.approx(period, rel=2e-3)


def test_cross_flow_drag_and_surge_friction_integrals():
    scn = scenario()
    env = scn.environment
    row = pack_ship(scn.striking, scn)
    rho, nu = env.water_density, env.kinematic_viscosity
    xa, xf = row[L.SH_X_AFT], row[L.SH_X_FWD]
    for u, v, r in [(0.3, 0.05, 0.0), (0.3, 0.05, 0.2), (-0.2, -0.1, -0.5)]:
        y = np.zeros(12)
        y[6], y[7], y[11] = u, v, r
        w = np.zeros(6)
        khydro.drag_wrench(row, y, 0, rho, nu, w)
        cd, T = row[L.SH_CD], row[L.SH_T]
        f = lambda x: -0.5 * rho * T * cd * (v + x * r) * abs(v + x * r)
        kink = [-v / r] if r != 0 and xa < -v / r < xf else None
        Y = quad(f, xa, xf, points=kink)[0]
        N = quad(lambda x: x * f(x), xa, xf, points=kink)[0]
        assert w[1] == pytest.approx(Y, rel=2e-3)
        assert w[5] == pytest.approx(N, rel=2e-3, abs=1e-12)
        re = abs(u) * row[L.SH_L] / nu
        assert w[0] == pytest.approx(-0.5 * rho * row[L.SH_WETTED] * ittc_cf(re) * u * abs(u), rel=1e-12)
