"""Building blocks of the frequency-dependent radiation model (issue 3, in progress): Lewis sections,
the retardation transform, the Ogilvie relation, and the kernel's memory term (state space and
direct convolution) against the analytic pair of the issue."""
import math

import numba
import numpy as np
import pytest

from collsim.hydro.lewis import is_conformal, lewis_coefficients, lewis_section
from helpers import heave_added_mass_infinite
from collsim.hydro.retardation import ogilvie_added_mass, ogilvie_error, retardation
from collsim.kernels.radiation import convolution
from helpers import dp5_history, no_hook

K0, ALPHA, C = 1e6, 0.3, 0.8
W0 = math.sqrt(C * C + ALPHA * ALPHA)


# one state-space block by hand (the kernel integrates its blocks in ss_memory_rhs)
@numba.njit
def ss_rhs(a, b, x, v, dx):
    """dx = A·x + B·v for a state-space memory term (A: n×n, B: n)."""
    n = x.shape[0]
    for i in range(n):
        acc = b[i] * v
        for j in range(n):
            acc += a[i, j] * x[j]
        dx[i] = acc


@numba.njit
def ss_output(c, x):
    """μ = C·x."""
    acc = 0.0
    for i in range(x.shape[0]):
        acc += c[i] * x[i]
    return acc


def k_exact(t):
    return K0 * np.exp(-ALPHA * t) * (np.cos(C * t) - ALPHA / C * np.sin(C * t))


def b_exact(w):
    return K0 * 2 * ALPHA * w ** 2 / ((W0 ** 2 - w ** 2) ** 2 + 4 * ALPHA ** 2 * w ** 2)


def test_lewis_closed_form_oracle():
    a1, a3 = lewis_coefficients(1.25, 0.95)              # B/T = 2.5, σ = 0.95
    assert a1 == pytest.approx(0.09945, abs=5e-6)
    assert a3 == pytest.approx(-0.10494, abs=5e-6)
    sec = lewis_section(2.5, 1.0, 0.95)
    assert not sec.clamped
    assert sec.half_breadth == pytest.approx(1.25) and sec.draught == pytest.approx(1.0)
    # the contour's area coefficient equals σ (shoelace over the half-section and its waterline)
    y, z = sec.contour(20001).T
    area = 2 * abs(np.trapezoid(y, z))
    assert area / (2.5 * 1.0) == pytest.approx(0.95, rel=1e-6)


def test_lewis_semicircle_and_clamping():
    sec = lewis_section(2.0, 1.0, math.pi / 4)           # semicircle of radius 1
    assert sec.a1 == pytest.approx(0.0, abs=1e-12) and sec.a3 == pytest.approx(0.0, abs=1e-12)
    assert heave_added_mass_infinite(sec, 1.0) == pytest.approx(math.pi / 2)
    # near-rectangles are conformal Lewis forms; very fine (low-σ) sections are not, and are clamped
    assert not lewis_section(4.0, 1.0, 0.98).clamped
    assert not is_conformal(*lewis_coefficients(2.0, 0.40))
    thin = lewis_section(4.0, 1.0, 0.40)
    assert thin.clamped and thin.sigma > 0.40 and is_conformal(thin.a1, thin.a3)
    assert thin.half_breadth == pytest.approx(2.0) and thin.draught == pytest.approx(1.0)


def test_retardation_transform_reproduces_the_analytic_pair():
    w = np.linspace(0.0, 80.0, 8001)
    k = retardation(w, b_exact(w), [1.0, 2.0])
    assert k[0] == pytest.approx(3.168466e5, rel=5e-5)
    assert k[1] == pytest.approx(-2.217416e5, rel=1e-4)
    np.testing.assert_allclose(k, k_exact(np.array([1.0, 2.0])), rtol=1e-4)


@pytest.mark.parametrize("p", [1.05, 1.5, 3.0, 4.0, 7.9])
def test_the_power_law_tail_of_the_transform_is_the_integral_it_stands_for(p):
    """∫_{ωN}^∞ B_N (ω_N/ω)^p cos ωt dω against scipy's oscillatory quadrature (QAWF), on both
    sides of ω_N·t = 30 where the numerical quadrature hands over to the asymptotic series: within
    0.3 % of the value at t = 0 near the start (the quadrature's own resolution), within 1e-6 of it
    beyond (the series; at worst, p = 7.9 just past the hand-over, 6e-7)."""
    from scipy.integrate import quad

    from collsim.hydro.retardation import _tail_integral

    wn, bn = 1.3, 2.0
    t = np.array([0.0, 5.0, 20.0, 23.0, 23.2, 40.0, 80.0, 300.0])       # ω_N·t up to 390; 30 at t = 23.08
    got = _tail_integral(wn, bn, p, t)
    ref = np.array([bn * wn / (p - 1) if tt == 0 else
                    bn * quad(lambda w: (wn / w) ** p, wn, np.inf, weight="cos", wvar=tt, limlst=200)[0] for tt in t])
    scale = ref[0]
    near = wn * t <= 30.0
    assert np.all(np.abs(got - ref)[near] < 3e-3 * scale)
    assert np.all(np.abs(got - ref)[~near] < 1e-6 * scale)


def test_ogilvie_relation_is_consistent_for_the_analytic_pair():
    w = np.linspace(0.0, 40.0, 2001)
    t = np.linspace(0.0, 40.0, 4001)
    om = np.linspace(0.2, 6.0, 30)
    kiw = K0 * 1j * om / (W0 ** 2 - om ** 2 + 2j * ALPHA * om)     # K̂(iω) = B + iω(A − A∞)
    a_minus_ainf = kiw.imag / om
    np.testing.assert_allclose(kiw.real, b_exact(om), rtol=1e-12)
    a_o = ogilvie_added_mass(om, retardation(w, b_exact(w), t), t, 0.0)
    assert np.max(np.abs(a_o - a_minus_ainf)) / np.max(np.abs(a_minus_ainf)) < 2e-3
    wt = np.linspace(0.05, 40.0, 800)                    # a table as a hydrodynamic solver would give
    kiw_t = K0 * 1j * wt / (W0 ** 2 - wt ** 2 + 2j * ALPHA * wt)
    assert ogilvie_error(wt, kiw_t.imag / wt, kiw_t.real, 0.0, t) < 0.01       # the stated tolerance: 1 %


@numba.njit
def _memory_states_under_unit_velocity(x, dx, args):
    a, b = args
    ss_rhs(a, b, x, 1.0, dx)                        # unit velocity step


def _step_response_state_space(h, n):
    # K̂(s) = k0 s/(s² + 2αs + ω0²): x1' = x2, x2' = −ω0² x1 − 2α x2 + v, μ = k0 x2
    a = np.array([[0.0, 1.0], [-(C ** 2 + ALPHA ** 2), -2 * ALPHA]])
    b = np.array([0.0, 1.0])
    x = dp5_history(_memory_states_under_unit_velocity, no_hook, (a, b), np.zeros(2), h, n)[-1]
    return ss_output(np.array([0.0, K0]), x)


def test_memory_force_after_a_unit_velocity_step():
    expected = K0 / C * math.exp(-ALPHA) * math.sin(C)   # (k0/c) e^(−αt) sin ct at t = 1
    assert expected == pytest.approx(6.642881e5, rel=1e-6)
    assert _step_response_state_space(1e-3, 1000) == pytest.approx(expected, rel=1e-9)
    dt = 1e-3
    n = 1000
    k_tab = k_exact(np.arange(n + 1) * dt)
    assert convolution(k_tab, np.ones(n + 1), n, dt) == pytest.approx(expected, rel=1e-6)
    # the convolution of a tabulated K from the transform (the reference mode's input)
    w = np.linspace(0.0, 40.0, 2001)
    k_tf = retardation(w, b_exact(w), np.arange(n + 1) * dt)
    assert convolution(k_tf, np.ones(n + 1), n, dt) == pytest.approx(expected, rel=5e-4)


def test_state_space_fit_recovers_the_analytic_pair_and_fits_sway():
    from sanathanan_koerner import fit_state_space
    from collsim.hydro.strip import hull_hydro

    om = np.linspace(0.05, 20.0, 200)
    kiw = K0 * 1j * om / (W0 ** 2 - om ** 2 + 2j * ALPHA * om)
    ss = fit_state_space(om, kiw, order=2)
    np.testing.assert_allclose(ss.A, [[0.0, 1.0], [-W0 ** 2, -2 * ALPHA]], atol=1e-9)
    np.testing.assert_allclose(ss.C, [0.0, K0], rtol=1e-9)
    assert ss.error < 1e-12
    # the sway and yaw retardation of the model hull, order 4: stable, a few per cent
    import collsim
    from helpers import BASE

    h = hull_hydro(collsim.load_scenario(BASE).struck, 1000.0, 9.81)
    for i in (1, 5):
        k = h.B[:, i, i] + 1j * h.omega * (h.A[:, i, i] - h.A_inf[i, i])
        fit = fit_state_space(h.omega, k, order=4)
        print(f"state-space fit, mode {i + 1}{i + 1}, order 4: {100 * fit.error:.1f} % RMS")
        assert fit.error < 0.05
        assert np.all(np.linalg.eigvals(fit.A).real < 0)


def test_time_domain_fit_follows_every_mode_of_the_model_hull():
    import collsim
    from collsim.hydro.statespace import fit_retardation
    from collsim.hydro.strip import hull_hydro
    from helpers import BASE

    # the analytic pair: one complex pole pair, recovered
    t = np.linspace(0.0, 30.0, 3001)
    ss = fit_retardation(t, k_exact(t), order=2)
    assert ss.error < 1e-6
    np.testing.assert_allclose(sorted(np.linalg.eigvals(ss.A).imag), [-C, C], rtol=1e-5)
    h = hull_hydro(collsim.load_scenario(BASE).struck, 1000.0, 9.81)
    tg = h.time_grid()
    K = h.retardation(tg)
    for i, j in ((1, 1), (2, 2), (3, 3), (5, 5), (1, 3)):
        fit = fit_retardation(tg, K[:, i, j], order=4)
        kiw = h.B[:, i, j] + 1j * h.omega * (h.A[:, i, j] - h.A_inf[i, j])
        freq_err = np.sqrt(np.mean(np.abs(fit.response(h.omega) - kiw) ** 2)) / np.max(np.abs(kiw))
        print(f"time-domain fit {i + 1}{j + 1}, order 4: K(t) {100 * fit.error:.2f} %, K(iω) {100 * freq_err:.2f} %")
        assert np.all(np.linalg.eigvals(fit.A).real < 0)
        assert freq_err < 0.05
