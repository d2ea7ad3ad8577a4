"""Sloshing (Graham & Rodriguez) and hull-girder bending (docs/model.md §5, §6): oracles, free decay,
energy balance with both on, the thesis's wet/dry and bending figures."""
import math

import numba
import numpy as np
import pytest
from scipy.optimize import brentq

import collsim
from collsim.hydro.beam import mode_shape, natural_frequency
from collsim.hydro.sloshing import sloshing_modes
from collsim.kernels import layout as L
from collsim.kernels.complementary import beam_rhs, slosh_rhs
from collsim.pack import pack_batch
from helpers import SCENARIOS, dp5_history, no_hook, scenario


def rigid_fraction(length, depth, modes):
    """m_0 / m_F: the share of the liquid that moves rigidly with the ship (1 − Σ m_n / m_F)."""
    return 1.0 - sum(m.mass for m in sloshing_modes(length, depth, 1.0, modes))


def test_sloshing_oracles():
    m = sloshing_modes(10.0, 5.0, 1.0, 3)
    assert m[0].omega == pytest.approx(1.681242, abs=5e-7)
    assert m[0].mass == pytest.approx(0.473273, abs=5e-7)
    # h/l = 1/2: exactly half the liquid oscillates (all modes)
    assert rigid_fraction(10.0, 5.0, 400) == pytest.approx(0.5, abs=1e-5)
    # shallow water: everything sloshes
    assert 1.0 - rigid_fraction(10.0, 0.01, 400) == pytest.approx(1.0, abs=2e-3)
    fr = [1.0 - rigid_fraction(10.0, h, 400) for h in (5.0, 2.0, 1.0, 0.2)]
    assert all(b > a for a, b in zip(fr, fr[1:]))


def test_beam_oracles():
    assert natural_frequency(1e12, 1e5, 100.0) == pytest.approx(7.075054, abs=5e-7)
    L_ = 100.0
    f = lambda x: float(mode_shape(x, L_))
    assert brentq(f, 10, 40) / L_ == pytest.approx(0.22415, abs=1e-5)       # published to 5 digits
    assert brentq(f, 60, 90) / L_ == pytest.approx(0.77585, abs=1e-5)
    x = np.linspace(0, L_, 100001)
    assert np.trapezoid(mode_shape(x, L_) ** 2, x) == pytest.approx(L_, rel=1e-6)
    assert f(0.0) == pytest.approx(2.0) and f(L_) == pytest.approx(2.0, abs=1e-6)


@numba.njit
def _slosh_on_a_fixed_ship(y, dydt, args):
    osc, row = args
    dydt[:] = 0.0                                         # the ship is held fixed
    slosh_rhs(osc, row, y, L.ST_A, L.N_STATE, dydt)


def _free_decay_slosh(osc, row, y0, h, n):
    return dp5_history(_slosh_on_a_fixed_ship, no_hook, (osc, row), y0, h, n)[:, L.N_STATE]


def _decay_fit(signal, h):
    """Damped frequency from up-crossings and the damping ratio from the logarithmic decrement."""
    idx = np.where((signal[:-1] < 0) & (signal[1:] >= 0))[0]
    tc = (idx + (-signal[idx]) / (signal[idx + 1] - signal[idx])) * h
    wd = 2 * math.pi / np.mean(np.diff(tc))
    peaks = [np.max(signal[i:j]) for i, j in zip(idx[:-1], idx[1:])]
    delta = np.mean(np.log(np.array(peaks[:-1]) / np.array(peaks[1:])))
    zeta = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    return wd, zeta


def test_free_decay_of_one_tank_on_a_fixed_ship_reproduces_omega1_and_damping():
    zeta = 0.04
    scn = scenario(**{"striking.tanks": [{"center": [0.4, 0.0, 0.06], "size": [0.5, 0.2, 0.1], "filling": 0.5,
                                          "damping_ratio": zeta, "modes": 1}]})
    p = pack_batch([scn])
    row = p.ship_table[p.ship_a[0]]
    osc = p.osc_table
    assert int(row[L.SH_OSC_COUNT]) == 2                 # one mode in surge, one in sway
    mode = sloshing_modes(0.5, 0.05, 1.0, 1)[0]
    y0 = np.zeros(L.N_STATE + 4)
    y0[L.N_STATE] = 1e-3                                  # surge mass displaced
    h = 2 * math.pi / mode.omega / 400
    out = _free_decay_slosh(osc, row, y0, h, 4000)
    wd, z = _decay_fit(out, h)
    assert wd == pytest.approx(mode.omega * math.sqrt(1 - zeta ** 2), rel=1e-4)
    assert z == pytest.approx(zeta, rel=2e-3)


@numba.njit
def _free_beam(y, dydt, args):
    row = args[0]
    dydt[:] = 0.0
    beam_rhs(row, y, 0.0, dydt)


def _free_decay_beam(row, y0, h, n):
    return dp5_history(_free_beam, no_hook, (row,), y0, h, n)[:, L.BEAM_P]


@pytest.mark.parametrize("radiation", ["memory", "constant"])
def test_free_vibration_of_the_girder_decays_at_the_set_damping_ratio(radiation):
    """The girder's modal mass carries the sway added mass of the mode: A∞ (the bending mode is fast)
    with memory radiation, the constant coefficient otherwise."""
    from collsim.hydro.strip import hull_hydro

    scn = collsim.load_scenario(SCENARIOS / "full_scale_inland_tanker.toml").replace(**{"solver.radiation": radiation})
    p = pack_batch([scn])
    row = p.ship_table[p.ship_b[0]]
    om = row[L.SH_BEAM_OMEGA]
    b, env = scn.struck, scn.environment
    a22 = (hull_hydro(b, env.water_density, env.gravity).A_inf[1, 1] if radiation == "memory"
           else b.mass * b.added_mass[1])
    mu = (b.mass + a22) / b.length
    assert om == pytest.approx(natural_frequency(b.hull_girder.flexural_rigidity, mu, b.length), rel=1e-12)
    y0 = np.zeros(L.N_STATE)
    y0[L.BEAM_P] = 1e-3
    h = 2 * math.pi / om / 400
    wd, z = _decay_fit(_free_decay_beam(row, y0, h, 4000), h)
    zeta = b.hull_girder.damping_ratio
    assert wd == pytest.approx(om * math.sqrt(1 - zeta ** 2), rel=1e-4)
    assert z == pytest.approx(zeta, rel=2e-3)


def test_oscillating_masses_leave_the_mass_matrix_with_their_rotational_share():
    """A mass m at r moving along e_d takes m·J·Jᵀ, J = (e_d, r × e_d), out of the frozen ship's mass:
    surge masses their surge, pitch (z·m) and yaw (y·m) share, sway masses their sway, roll and yaw
    (x²·m: the tanks at ±0.4 m fore and aft of the COG) share."""
    scn = collsim.load_scenario(SCENARIOS / "model_scale_wet.toml").replace(**{"solver.radiation": "constant"})
    p = pack_batch([scn])
    row = p.ship_table[p.ship_a[0]]
    M = row[L.SH_M:L.SH_M + 36].reshape(6, 6)
    dry = pack_batch([scn.replace(**{"solver.sloshing": False})])
    M_frozen = dry.ship_table[dry.ship_a[0]][L.SH_M:L.SH_M + 36].reshape(6, 6)
    osc = p.osc_table
    sx, sy = osc[osc[:, L.OS_DIR] == 0], osc[osc[:, L.OS_DIR] == 1]
    d = M_frozen - M
    assert d[0, 0] == pytest.approx(sx[:, L.OS_MASS].sum(), rel=1e-12)
    assert d[1, 1] == pytest.approx(sy[:, L.OS_MASS].sum(), rel=1e-12)
    assert d[5, 5] == pytest.approx((sy[:, L.OS_MASS] * sy[:, L.OS_X] ** 2).sum(), rel=1e-12)
    assert d[4, 4] == pytest.approx((sx[:, L.OS_MASS] * sx[:, L.OS_Z] ** 2).sum(), rel=1e-12)
    assert d[3, 3] == pytest.approx((sy[:, L.OS_MASS] * sy[:, L.OS_Z] ** 2).sum(), rel=1e-12)
    assert d[1, 5] == pytest.approx((sy[:, L.OS_MASS] * sy[:, L.OS_X]).sum(), abs=1e-12)
    assert d[2, 2] == 0.0
    assert d[5, 5] > 0.05 * M[5, 5]                 # the rotational share is not negligible here


def _run_with_oscillators(scn, omega=None):
    """Run a case with every sloshing frequency replaced by ``omega`` (None: as packed)."""
    from collsim.kernels.case import simulate_case

    p = pack_batch([scn])
    osc = p.osc_table.copy()
    if omega is not None:
        osc[:, L.OS_OMEGA] = omega
    out = np.zeros(L.N_OUT)
    code = simulate_case(p.ship_table[p.ship_a[0]], p.ship_table[p.ship_b[0]], p.case_table[0], osc, p.mem_table,
                         p.ss_table, p.bow_table, out, np.zeros((L.PATH_N, 2)), np.zeros((0, L.N_TS)))
    return L.STATUS_NAMES[code], out


@pytest.mark.parametrize("path, dt", [("model_scale_wet.toml", 1.5e-4), ("full_scale_inland_tanker.toml", 1e-3)])
@pytest.mark.parametrize("angle", [30.0, 45.0, 90.0])
def test_stiff_oscillators_move_as_the_frozen_liquid(path, dt, angle):
    """Sloshing springs far stiffer than the contact (ω·Δt = 0.5, some 20–70 times the contact's
    frequency) must give the frozen-liquid run: a mass counted twice in the rotational inertia or
    missing from the gyroscopic terms shows here (it gave +6.3 % at 30°, model scale)."""
    scn = collsim.load_scenario(SCENARIOS / path).replace(**{"collision.angle": angle, "solver.time_step": dt})
    st, stiff = _run_with_oscillators(scn, omega=0.5 / dt)
    st_f, frozen = _run_with_oscillators(scn.replace(**{"solver.sloshing": False}))
    assert st == st_f == "ok"
    for slot in (L.OUT_DEFORMATION, L.OUT_MAX_PEN, L.OUT_KE_B):
        assert stiff[slot] == pytest.approx(frozen[slot], rel=2e-3)
    assert stiff[L.OUT_MAX_BALANCE] < 1e-9


@pytest.mark.parametrize("path", ["model_scale_wet.toml", "full_scale_inland_tanker.toml"])
def test_the_energy_balance_with_sloshing_closes_to_round_off(path):
    """Ship and oscillators form one conservative system (up to the dampers, whose work is counted):
    the residual is the integrator's, at the default step and at half of it, not a model error
    (the model with the masses counted twice stalled at 1.4e-4 whatever the step)."""
    scn = collsim.load_scenario(SCENARIOS / path)
    res = []
    for dt in (scn.time_step, scn.time_step / 2, scn.time_step / 4):
        st, out = _run_with_oscillators(scn.replace(**{"solver.time_step": dt}))
        assert st == "ok"
        assert out[L.OUT_SLOSHING] > 0.05 * out[L.OUT_AVAILABLE]
        res.append(out[L.OUT_MAX_BALANCE])
    print(f"\n{path}: max balance residual at dt, dt/2, dt/4: " + ", ".join(f"{r:.2e}" for r in res))
    assert res[0] < 1e-7
    for coarse, fine in zip(res, res[1:]):          # 5th order: 32x per halving, until round-off
        assert fine < coarse / 16 or fine < 1e-12


def test_frozen_liquid_is_the_same_mass_without_tanks():
    wet = collsim.load_scenario(SCENARIOS / "model_scale_wet.toml")
    frozen = collsim.simulate(wet.replace(**{"solver.sloshing": False}), timeseries=False)
    d = wet.to_dict()
    d["striking"]["tanks"] = []
    from collsim.model import scenario_from_dict

    no_tanks = collsim.simulate(scenario_from_dict(d), timeseries=False)
    for col in ("deformation_energy", "plastic_energy", "kinetic_energy_striking"):
        assert frozen.energy[col].iloc[0] == no_tanks.energy[col].iloc[0]
    assert frozen.energy.sloshing_energy.iloc[0] == 0.0


def test_wet_versus_dry_and_bending_share_against_the_thesis():
    wet = collsim.simulate(collsim.load_scenario(SCENARIOS / "model_scale_wet.toml"), timeseries=False).energy.iloc[0]
    dry = collsim.simulate(collsim.load_scenario(SCENARIOS / "model_scale_wet_rigid.toml"),
                           timeseries=False).energy.iloc[0]
    ratio = wet.deformation_energy / dry.deformation_energy
    full = collsim.simulate(collsim.load_scenario(SCENARIOS / "full_scale_inland_tanker.toml"))
    e = full.energy.iloc[0]
    bend_share = e.bending_energy / e.available_energy
    print(f"\nwet/dry deformation energy: {wet.deformation_energy:.4f} / {dry.deformation_energy:.4f} J = {ratio:.3f} "
          f"(thesis 0.70–0.80); sloshing takes {100 * wet.sloshing_energy / wet.available_energy:.1f} %")
    print(f"full scale: bending {100 * bend_share:.2f} % of the available energy (thesis 1–2 %), sloshing "
          f"{100 * e.sloshing_energy / e.available_energy:.1f} %, balance {e.energy_balance_error:.1e}, "
          f"max deflection {1e3 * full.penetration.max_bending_deflection.iloc[0]:.1f} mm")
    assert 0.6 < ratio < 0.95                 # sloshing water takes part of the striking ship's mass out
    assert wet.sloshing_energy > 0 and dry.sloshing_energy == 0
    assert 0.0 < bend_share < 0.1
    assert abs(e.energy_balance_error) < 0.005 and e.max_energy_balance_error < 0.005
    ts = full.timeseries
    assert np.abs(ts.bending_deflection).max() > 0
    assert not np.allclose(ts.struck_v_midship, ts.struck_v)


def test_a_stiff_girder_behaves_as_a_rigid_ship():
    full = collsim.load_scenario(SCENARIOS / "full_scale_inland_tanker.toml").replace(**{"solver.time_step": 1e-3})
    stiff = collsim.simulate(full.replace(**{"struck.hull_girder.flexural_rigidity": 1e15}), timeseries=False)
    rigid = collsim.simulate(full.replace(**{"solver.hull_bending": False}), timeseries=False)
    assert stiff.energy.deformation_energy.iloc[0] == pytest.approx(rigid.energy.deformation_energy.iloc[0], rel=1e-3)
    assert stiff.energy.bending_energy.iloc[0] < 1e-4 * stiff.energy.available_energy.iloc[0]


def test_sloshing_up_to_the_roof_is_flagged_not_ignored():
    nearly_full = scenario(**{"striking.tanks": [{"center": [0.4, 0.0, 0.06], "size": [0.5, 0.2, 0.1],
                                                   "filling": 0.97}], "striking.mass": 25.72,
                              "collision.angle": 90.0, "collision.eccentricity": 0.0, "collision.speed": 0.9})
    res = collsim.simulate(nearly_full, timeseries=False)
    assert res.status == "sloshing_roof"
    assert res.energy.max_sloshing_wave_ratio.iloc[0] > 1.0


def test_shallow_filling_is_warned_about():
    from collsim.single import preflight

    shallow = scenario(**{"striking.tanks": [{"center": [0.4, 0.0, 0.06], "size": [0.5, 0.2, 0.1],
                                               "filling": 0.1}]})
    assert any("shallow" in w for w in preflight(shallow))


def test_a_girder_too_stiff_for_the_time_step_is_refused():
    from collsim.errors import ScenarioError

    full = collsim.load_scenario(SCENARIOS / "full_scale_inland_tanker.toml")
    with pytest.raises(ScenarioError, match="hull girder's first bending mode"):
        pack_batch([full.replace(**{"struck.hull_girder.flexural_rigidity": 1e17})])


def test_the_girder_is_loaded_where_the_contact_is_now():
    """A contact that starts at a node of the first bending mode (0.22415 L from the aft end): pushed
    straight in (β = 90°) it stays at the node and hardly bends the girder; sliding forward
    (β = 45°, 1.5 m) it moves to where φ ≠ 0 and the mode shape at the *current* contact point loads
    the girder — with φ frozen at the initial point both would be the same.  The recorded deflection
    φ·p follows the contact along the girder."""
    full = collsim.load_scenario(SCENARIOS / "full_scale_inland_tanker.toml")
    ecc = 0.22415 - 0.5 - full.struck.lcg / full.struck.length
    bend, phi_range = {}, {}
    for angle in (90.0, 45.0):
        res = collsim.simulate(full.replace(**{"collision.eccentricity": ecc, "collision.angle": angle}))
        assert res.status == "ok"
        e = res.energy.iloc[0]
        bend[angle] = e.bending_energy / e.available_energy
        ts = res.timeseries
        live = ts[np.abs(ts.bending_coordinate) > 1e-12]
        phi = live.bending_deflection / live.bending_coordinate
        phi_range[angle] = phi.max() - phi.min()
    assert bend[45.0] > 50 * bend[90.0]
    assert phi_range[45.0] > 0.1 > 10 * phi_range[90.0]
