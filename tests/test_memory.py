"""Radiation with memory in the kernel (issue 3, in progress): A∞ on the mass side, the convolution
of the velocity history with the strip-theory retardation functions, the damping work W_K."""
import numpy as np
import pytest

import collsim
from collsim.kernels import layout as L
from collsim.kernels.radiation import convolution, memory_force
from collsim.pack import pack_batch
from helpers import SCENARIOS


def test_kernel_memory_force_is_the_convolution_of_each_pair():
    scn = collsim.load_scenario(SCENARIOS / "model_scale_oblique_60.toml").replace(**{"solver.radiation": "memory"})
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
