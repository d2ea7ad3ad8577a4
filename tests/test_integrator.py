"""DP5 oracles (docs/model.md §7): one step of y' = y, scipy's RK45 step, 5th-order convergence."""
import math

import numpy as np
import pytest
from scipy.integrate._ivp import rk as scipy_rk

from collsim.kernels.integrator import (DP5_A, DP5_B, DP5_C, DP5_E, ERR_ATOL, ERR_RTOL, N_STAGES, dp5_error_norm,
                                        dp5_solution, dp5_stage_state)


def dp5_step(f, t, y, h):
    """One fixed DP5 step with collsim's helpers and a Python right-hand side."""
    K = np.zeros((N_STAGES, y.size))
    ytmp = np.zeros_like(y)
    ynew = np.zeros_like(y)
    K[0] = f(t, y)
    for s in range(1, 6):
        dp5_stage_state(y, K, s, h, ytmp)
        K[s] = f(t + DP5_C[s] * h, ytmp)
    dp5_solution(y, K, h, ynew)
    K[6] = f(t + h, ynew)
    return ynew, dp5_error_norm(K, h, y, ynew, y.size), K


def test_one_step_of_exponential_matches_published_value():
    y1, _, _ = dp5_step(lambda t, y: y, 0.0, np.array([1.0]), 0.1)
    assert y1[0] == pytest.approx(1.1051709183333334, rel=0, abs=2e-16)


def test_tableau_is_scipys_rk45():
    np.testing.assert_array_equal(DP5_C[:6], scipy_rk.RK45.C)
    np.testing.assert_array_equal(DP5_B, scipy_rk.RK45.B)
    np.testing.assert_array_equal(DP5_E, scipy_rk.RK45.E)
    for i in range(6):
        np.testing.assert_array_equal(DP5_A[i, :i], scipy_rk.RK45.A[i, :i])


def test_step_matches_scipy_rk45_on_random_smooth_system():
    rng = np.random.default_rng(7)
    n = 6
    A = rng.normal(size=(n, n))
    b = rng.normal(size=n)

    def f(t, y):
        return A @ np.sin(y) + b * np.cos(t)

    y0 = rng.normal(size=n)
    h = 0.05
    ours, err, K = dp5_step(f, 0.3, y0, h)
    Ks = np.zeros((N_STAGES, n))
    ys, _ = scipy_rk.rk_step(f, 0.3, y0, f(0.3, y0), h, scipy_rk.RK45.A, scipy_rk.RK45.B, scipy_rk.RK45.C, Ks)
    np.testing.assert_allclose(ours, ys, rtol=1e-14, atol=1e-15)
    # the embedded error estimate, scaled as scipy does
    scale = 1e-6 + 1e-3 * np.maximum(np.abs(y0), np.abs(ys))
    ref = np.linalg.norm((Ks.T @ scipy_rk.RK45.E) * h / scale) / math.sqrt(n)
    assert err == pytest.approx(ref, rel=1e-10)


def test_harmonic_oscillator_error_falls_32_times_per_halving():
    def f(t, y):
        return np.array([y[1], -y[0]])

    errors = []
    for n_steps in (20, 40, 80):
        h = 2 * math.pi / n_steps
        y = np.array([1.0, 0.0])
        for k in range(n_steps):
            y, _, _ = dp5_step(f, k * h, y, h)
        errors.append(math.hypot(y[0] - 1.0, y[1]))
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    print("oscillator errors", errors, "ratios", ratios)
    for r in ratios:
        assert 26.0 < r < 38.0


def test_the_stage_helpers_are_the_tableau_loops_to_the_last_bit():
    """The helpers write each stage's sum out (one loop over the states per stage, which LLVM
    vectorizes); they must be the plain loop over the tableau — every term, zero weights included,
    summed from j = 0 — to the last bit, and a non-finite stage derivative must reach the result
    (the kernel's ``non_finite`` status) even where its weight is zero (b_1 = 0)."""
    rng = np.random.default_rng(3)
    n, h = 141, 0.01
    y = rng.normal(size=n) * 10.0 ** rng.integers(-6, 6, n)
    K = rng.normal(size=(N_STAGES, n)) * 10.0 ** rng.integers(-8, 8, (N_STAGES, n))

    def naive(w, m):
        out = np.empty(n)
        for i in range(n):
            acc = 0.0
            for j in range(m):
                acc += w[j] * K[j, i]
            out[i] = y[i] + h * acc
        return out

    ytmp, ynew = np.empty(n), np.empty(n)
    for s in range(1, 6):
        dp5_stage_state(y, K, s, h, ytmp)
        np.testing.assert_array_equal(ytmp.view(np.int64), naive(DP5_A[s], s).view(np.int64))
    dp5_solution(y, K, h, ynew)
    np.testing.assert_array_equal(ynew.view(np.int64), naive(DP5_B, 6).view(np.int64))
    acc = 0.0
    for i in range(n):
        e = 0.0
        for j in range(N_STAGES):
            e += DP5_E[j] * K[j, i]
        r = h * e / (ERR_ATOL + ERR_RTOL * max(abs(y[i]), abs(ynew[i])))
        acc += r * r
    assert dp5_error_norm(K, h, y, ynew, n) == math.sqrt(acc / n)
    K[1, 7] = math.inf                      # b_1 = 0: 0·inf is NaN, as in the loop
    dp5_solution(y, K, h, ynew)
    assert math.isnan(ynew[7]) and np.isfinite(np.delete(ynew, 7)).all()
