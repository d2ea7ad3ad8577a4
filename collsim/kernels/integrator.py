"""Explicit Runge–Kutta 5(4) of Dormand & Prince at a fixed step (docs/model.md §7).

J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comp. Appl. Math. 6
(1980) 19–26 — the tableau of scipy's ``RK45`` (``scipy/integrate/_ivp/rk.py``), 7 stages, FSAL.
The step is split into three allocation-free helpers so that each system (the collision, the
oracles in the tests) writes its own 7-call stage loop around the same arithmetic::

    K[0] = f(t, y)
    for s in 1..5:  dp5_stage_state(y, K, s, h, ytmp);  K[s] = f(t + C[s]·h, ytmp)
    dp5_solution(y, K, h, ynew);   K[6] = f(t + h, ynew)
    err = dp5_error_norm(K, h, y, ynew, n_err)
"""
import math

import numpy as np

from ._jit import jit

N_STAGES = 7
#: nodes c_i
DP5_C = np.array([0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0])
#: coupling coefficients a_ij (lower triangular, row i = stage i)
DP5_A = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
])
#: 5th-order weights b_i (stage 7 has weight 0: it is the FSAL evaluation at the new point)
DP5_B = np.array([35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0])
#: error weights e_i = b_i − b*_i (5th minus embedded 4th order), as in scipy's RK45.E
DP5_E = np.array([-71.0 / 57600.0, 0.0, 71.0 / 16695.0, -71.0 / 1920.0, 17253.0 / 339200.0, -22.0 / 525.0,
                  1.0 / 40.0])
#: tolerances that scale the error norm: a value <= 1 means scipy's RK45 with its default
#: rtol = 1e-3, atol = 1e-6 would accept the step.
ERR_RTOL = 1e-3
ERR_ATOL = 1e-6


@jit
def dp5_stage_state(y, K, s, h, ytmp):
    """ytmp = y + h·Σ_{j<s} a_sj K_j  (the argument of stage s)."""
    n = y.shape[0]
    for i in range(n):
        acc = 0.0
        for j in range(s):
            acc += DP5_A[s, j] * K[j, i]
        ytmp[i] = y[i] + h * acc


@jit
def dp5_solution(y, K, h, ynew):
    """ynew = y + h·Σ b_i K_i  (5th-order solution)."""
    n = y.shape[0]
    for i in range(n):
        acc = 0.0
        for j in range(6):
            acc += DP5_B[j] * K[j, i]
        ynew[i] = y[i] + h * acc


@jit
def dp5_error_norm(K, h, y, ynew, n_err):
    """RMS norm of the embedded error estimate h·Σ e_i K_i over the first ``n_err`` states,
    each scaled by ERR_ATOL + ERR_RTOL·max(|y|, |ynew|) (scipy's RK45 convention)."""
    acc = 0.0
    for i in range(n_err):
        e = 0.0
        for j in range(N_STAGES):
            e += DP5_E[j] * K[j, i]
        sc = ERR_ATOL + ERR_RTOL * max(abs(y[i]), abs(ynew[i]))
        r = h * e / sc
        acc += r * r
    return math.sqrt(acc / max(n_err, 1))
