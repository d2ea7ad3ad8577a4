"""Radiation with memory in the kernel (issue 3, in progress): A∞ on the mass side, the convolution
of the velocity history with the strip-theory retardation functions, the damping work W_K."""
import numpy as np
import pytest

import collsim
from collsim.kernels import layout as L
from collsim.kernels.radiation import convolution, memory_force
from collsim.pack import pack_batch
from helpers import SCENARIOS, dp5_history

NO_MOMENTUM = np.zeros(6)          # no sloshing masses: nothing beyond M·ν in the gyroscopic terms


def test_kernel_memory_force_is_the_convolution_of_each_pair():
    scn = collsim.load_scenario(SCENARIOS / "model_scale_oblique_60.toml").replace(
        **{"solver.radiation": "memory", "solver.memory_method": "convolution"})
    p = pack_batch([scn])
    row = p.ship_table[p.ship_b[0]]
    n = 40
    dt = scn.time_step
    rng = np.random.default_rng(5)
    vh = np.zeros((2, 6, n + 1))
    vh[1] = rng.normal(size=(6, n + 1))
    out = np.zeros(6)
    memory_force(p.mem_table, row, vh, 1, n, dt, out)
    start = int(row[L.SH_MEM_START])
    expect = np.zeros(6)
    for k, (i, j) in enumerate(L.MEM_PAIRS):
        tab = p.mem_table[start + k]
        expect[i] -= convolution(tab, vh[1, j], n, dt)
        if i != j:
            expect[j] -= convolution(tab, vh[1, i], n, dt)
    np.testing.assert_allclose(out, expect, rtol=1e-12, atol=1e-12 * np.abs(expect).max())
    M = row[L.SH_M:L.SH_M + 36].reshape(6, 6)
    np.testing.assert_allclose(M, M.T)
    assert np.all(np.linalg.eigvalsh(M) > 0)


@pytest.mark.parametrize("name", ["model_scale_symmetric", "model_scale_oblique_60"])
def test_memory_mode_balances_energy_and_reports_the_damping_work(name):
    scn = collsim.load_scenario(SCENARIOS / f"{name}.toml")
    assert scn.solver.radiation == "memory"                       # the shipped files use the default
    const = collsim.simulate(scn.replace(**{"solver.radiation": "constant"}), timeseries=False).energy.iloc[0]
    mem = collsim.simulate(scn, timeseries=False)
    e = mem.energy.iloc[0]
    assert mem.status == "ok"
    assert e.max_energy_balance_error < 0.005
    wk = e.radiation_damping_work_striking + e.radiation_damping_work_struck
    assert wk > 0
    print(f"\n{name}: W_K = {wk:.4f} J = {100 * wk / e.available_energy:.1f} % of the available energy "
          f"(thesis: about 10 % symmetric, 17 % non-symmetric); deformation energy memory {e.deformation_energy:.4f} J "
          f"vs constant {const.deformation_energy:.4f} J ({100 * (e.deformation_energy / const.deformation_energy - 1):+.1f} %, "
          f"thesis: about 5 %)")


def test_free_heave_decay_with_memory_follows_the_frequency_domain_coefficients():
    """A struck model released 2 mm out of equilibrium in heave, memory radiation only: it oscillates
    near ω_n = sqrt(C33/(m + A33(ω_n))) and decays near ζ = B33(ω_n)/(2(m + A33)ω_n).  Approximate
    (the coefficients vary across the decaying transient's spectrum): 7 % in ω, 20 % in ζ."""
    import math

    import numba

    from collsim.hydro.strip import hull_hydro
    from collsim.kernels.hydro import restoring_wrench
    from collsim.kernels.rigid_body import ship_rhs, ship_rotation

    @numba.njit
    def hold_memory(k, y, args):                           # the memory force held over the step
        row, mem, vh, mu, R, rest, dt = args
        for i in range(6):
            vh[0, i, k] = y[6 + i]
        memory_force(mem, row, vh, 0, k, dt, mu)

    @numba.njit
    def heave(y, dydt, args):
        row, mem, vh, mu, R, rest, dt = args
        ship_rotation(y, 0, R)
        restoring_wrench(row, y, 0, R, rest)
        for i in range(6):
            rest[i] += mu[i]
        ship_rhs(row, y, 0, rest, NO_MOMENTUM, R, dydt)

    def decay(row, mem, y0, dt, n):
        args = (row, mem, np.zeros((2, 6, n + 1)), np.zeros(6), np.zeros((3, 3)), np.zeros(6), dt)
        return dp5_history(heave, hold_memory, args, y0, dt, n)[:, 2]

    scn = collsim.load_scenario(SCENARIOS / "model_scale_symmetric.toml").replace(
        **{"solver.radiation": "memory", "solver.memory_method": "convolution", "solver.max_duration": 8.0})
    p = pack_batch([scn])
    row = p.ship_table[p.ship_b[0]]
    dt = scn.time_step
    z_eq = row[L.SH_KG] - row[L.SH_T]
    y0 = np.zeros(12)
    y0[2] = z_eq + 2e-3
    z = decay(row, p.mem_table, y0, dt, int(6.0 / dt)) - z_eq
    idx = np.where((z[:-1] < 0) & (z[1:] >= 0))[0]
    tc = (idx + (-z[idx]) / (z[idx + 1] - z[idx])) * dt
    wd = 2 * math.pi / np.mean(np.diff(tc[:3]))
    peaks = [z[a:b].max() for a, b in zip(idx[:-1], idx[1:])]
    delta = math.log(peaks[0] / peaks[1])
    zeta_m = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    h = hull_hydro(scn.struck, scn.environment.water_density, scn.environment.gravity)
    m, c33 = scn.struck.mass, row[L.SH_C33]
    w = 7.0
    for _ in range(50):
        a = np.interp(w, h.omega, h.A[:, 2, 2])
        w = math.sqrt(c33 / (m + a))
    zeta = np.interp(w, h.omega, h.B[:, 2, 2]) / (2 * (m + a) * w)
    wn_m = wd / math.sqrt(1 - zeta_m ** 2)
    print(f"\nheave decay with memory: ω_n {wn_m:.3f} (frequency domain {w:.3f}), ζ {zeta_m:.3f} ({zeta:.3f})")
    assert wn_m == pytest.approx(w, rel=0.07)
    assert zeta_m == pytest.approx(zeta, rel=0.20)


def test_state_space_and_convolution_give_the_same_energies():
    scn = collsim.load_scenario(SCENARIOS / "model_scale_oblique_60.toml").replace(**{"solver.radiation": "memory"})
    res = {}
    for method in ("state_space", "convolution"):
        r = collsim.simulate(scn.replace(**{"solver.memory_method": method}), timeseries=False)
        e = r.energy.iloc[0]
        res[method] = (e.deformation_energy, e.radiation_damping_work_striking + e.radiation_damping_work_struck,
                       e.max_energy_balance_error)
    print(f"\nstate space: E_def {res['state_space'][0]:.5f} J, W_K {res['state_space'][1]:.5f} J; "
          f"convolution: E_def {res['convolution'][0]:.5f} J, W_K {res['convolution'][1]:.5f} J")
    assert res["state_space"][0] == pytest.approx(res["convolution"][0], rel=0.005)
    assert res["state_space"][1] == pytest.approx(res["convolution"][1], rel=0.03)
    assert res["state_space"][2] < 0.005 and res["convolution"][2] < 0.005
    p = pack_batch([scn])
    assert p.ship_table[p.ship_a[0], L.SH_SS_COUNT] > 0 and p.ship_table[p.ship_a[0], L.SH_MEM_N] == 0


def _naive_damping_work(scn):
    """(kernel W_K of the struck ship, W_K from its recorded body-frame velocities convolved by the
    trapezoid rule with K(t) from the cosine transform of B(ω) at the needed lags)."""
    from collsim.hydro.strip import hull_hydro

    res = collsim.simulate(scn)
    ts = res.timeseries
    t = ts.t.to_numpy()
    dt = scn.time_step
    assert np.allclose(np.diff(t), dt)
    nu = ts[[f"struck_{c}" for c in "uvwpqr"]].to_numpy()            # (n, 6)
    env = scn.environment
    K = hull_hydro(scn.struck, env.water_density, env.gravity).retardation(t - t[0])   # (n, 6, 6)
    power = np.zeros(len(t))
    for k in range(1, len(t)):
        w = np.full(k + 1, dt)
        w[0] = w[-1] = 0.5 * dt
        f = -np.einsum("l,lij,lj->i", w, K[k::-1], nu[:k + 1])          # F(t_k) = −∫0^t K(t−τ) ν(τ) dτ
        power[k] = -f @ nu[k]                                            # work done on the water
    return res.energy.radiation_damping_work_struck.iloc[0], np.trapezoid(power, t)


@pytest.mark.parametrize("name", ["model_scale_symmetric", "model_scale_oblique_60"])
def test_damping_work_equals_a_naive_convolution_of_the_recorded_velocities(name):
    """W_K against an independent evaluation, independent of the state-space fit and the kernel's
    tables.  State space (the default): within the fit error (0.7–3.2 % in K̂) at the default step.
    Direct convolution: the memory force is held over the step, a first-order error that halves with
    the step."""
    scn = collsim.load_scenario(SCENARIOS / f"{name}.toml")
    wk, naive = _naive_damping_work(scn)
    print(f"\n{name}: W_K struck, state space {wk:.5f} J, naive convolution {naive:.5f} J "
          f"({100 * (wk / naive - 1):+.2f} %)", end="")
    assert wk > 0
    assert wk == pytest.approx(naive, rel=0.02)
    errs = []
    for f in (1, 2):
        c = scn.replace(**{"solver.memory_method": "convolution", "solver.time_step": scn.time_step / f})
        wk_c, naive_c = _naive_damping_work(c)
        errs.append(wk_c / naive_c - 1)
    print(f"; direct convolution {100 * errs[0]:+.2f} %, at dt/2 {100 * errs[1]:+.2f} %")
    assert abs(errs[0]) < 0.05 and abs(errs[1]) < 0.6 * abs(errs[0])


def test_the_contact_is_short_against_the_hull_s_wave_periods():
    """Why the damping work is below the thesis's 10 % / 17 % (README, Model choices): the model-scale
    contact (≈ 0.07–0.09 s) is short against the struck hull's sway wave periods (B22 peaks near
    11 rad/s, 0.6 s), so the struck ship answers with about its infinite-frequency added mass:
    E_def with memory is within 1 % of a constant-A∞ run and below the 0.85 m of "constant"; the
    damping work's share grows with the contact duration (a side of a quarter of the crushing strength) and
    is larger in the non-symmetric case."""
    from collsim.hydro.strip import hull_hydro

    def shares(scn):
        r = collsim.simulate(scn, timeseries=False)
        e, tc = r.energy.iloc[0], r.penetration.contact_duration.iloc[0]
        return (e.radiation_damping_work_striking + e.radiation_damping_work_struck) / e.available_energy, tc, e

    rows = {}
    for name in ("model_scale_symmetric", "model_scale_oblique_60"):
        scn = collsim.load_scenario(SCENARIOS / f"{name}.toml")
        env = scn.environment
        ainf = {}
        for role in ("striking", "struck"):
            s = getattr(scn, role)
            inertia = [s.mass] * 3 + [s.mass * g * g for g in s.gyradius]
            a = hull_hydro(s, env.water_density, env.gravity).A_inf
            ainf[f"{role}.added_mass"] = [float(a[i, i] / inertia[i]) for i in range(6)]
        const = collsim.simulate(scn.replace(**{"solver.radiation": "constant"}), timeseries=False).energy.iloc[0]
        const_inf = collsim.simulate(scn.replace(**{"solver.radiation": "constant", **ainf}),
                                     timeseries=False).energy.iloc[0]
        wk, tc, e = shares(scn)
        soft = scn.replace(**{"struck.side.crushing_strength": 0.25 * scn.struck.side.crushing_strength})
        wk_soft, tc_soft, _ = shares(soft)
        rows[name] = wk
        print(f"\n{name}: contact {tc:.3f} s, W_K {100 * wk:.1f} % of the available energy; quarter-strength side: "
              f"contact {tc_soft:.3f} s, W_K {100 * wk_soft:.1f} %; E_def memory {e.deformation_energy:.4f} J, "
              f"constant A∞ {const_inf.deformation_energy:.4f} J, constant (0.85 m sway) {const.deformation_energy:.4f} J",
              end="")
        assert e.deformation_energy == pytest.approx(const_inf.deformation_energy, rel=0.01)
        assert e.deformation_energy < 0.95 * const.deformation_energy
        assert tc_soft > 1.2 * tc and wk_soft > 1.3 * wk
    assert rows["model_scale_oblique_60"] > 2 * rows["model_scale_symmetric"]
