"""Radiation with memory in the kernel (issue 3, in progress): A∞ on the mass side, the convolution
of the velocity history with the strip-theory retardation functions, the damping work W_K."""
import numpy as np
import pytest

import collsim
from collsim.kernels import layout as L
from collsim.kernels.radiation import convolution, memory_force
from collsim.pack import pack_batch
from helpers import SCENARIOS, dp5_history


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
    const = collsim.simulate(scn, timeseries=False).energy.iloc[0]
    mem = collsim.simulate(scn.replace(**{"solver.radiation": "memory"}), timeseries=False)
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
        ship_rhs(row, y, 0, rest, R, dydt)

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
