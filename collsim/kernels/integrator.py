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
    """ytmp = y + h·Σ_{j<s} a_sj K_j  (the argument of stage s).  Written out per stage, so that each
    is one loop over the states that reads the stage derivatives' rows in order (LLVM vectorizes
    it); the sum is the tableau's, term by term from j = 0 (the same bits as the loop over j)."""
    n = y.shape[0]
    a0, a1, a2, a3, a4 = DP5_A[s, 0], DP5_A[s, 1], DP5_A[s, 2], DP5_A[s, 3], DP5_A[s, 4]
    if s == 1:
        for i in range(n):
            ytmp[i] = y[i] + h * (a0 * K[0, i])
    elif s == 2:
        for i in range(n):
            ytmp[i] = y[i] + h * (a0 * K[0, i] + a1 * K[1, i])
    elif s == 3:
        for i in range(n):
            ytmp[i] = y[i] + h * (a0 * K[0, i] + a1 * K[1, i] + a2 * K[2, i])
    elif s == 4:
        for i in range(n):
            ytmp[i] = y[i] + h * (a0 * K[0, i] + a1 * K[1, i] + a2 * K[2, i] + a3 * K[3, i])
    else:
        for i in range(n):
            ytmp[i] = y[i] + h * (a0 * K[0, i] + a1 * K[1, i] + a2 * K[2, i] + a3 * K[3, i] + a4 * K[4, i])


@jit
def dp5_solution(y, K, h, ynew):
    """ynew = y + h·Σ b_i K_i  (5th-order solution; every weight's term, b_1 = 0 too, so that a
    non-finite stage is never dropped)."""
    n = y.shape[0]
    b0, b1, b2, b3, b4, b5 = DP5_B[0], DP5_B[1], DP5_B[2], DP5_B[3], DP5_B[4], DP5_B[5]
    for i in range(n):
        ynew[i] = y[i] + h * (b0 * K[0, i] + b1 * K[1, i] + b2 * K[2, i] + b3 * K[3, i] + b4 * K[4, i]
                              + b5 * K[5, i])


@jit
def dp5_error_norm(K, h, y, ynew, n_err):
    """RMS norm of the embedded error estimate h·Σ e_i K_i over the first ``n_err`` states,
    each scaled by ERR_ATOL + ERR_RTOL·max(|y|, |ynew|) (scipy's RK45 convention)."""
    e0, e1, e2, e3, e4, e5, e6 = DP5_E[0], DP5_E[1], DP5_E[2], DP5_E[3], DP5_E[4], DP5_E[5], DP5_E[6]
    acc = 0.0
    for i in range(n_err):
        e = (e0 * K[0, i] + e1 * K[1, i] + e2 * K[2, i] + e3 * K[3, i] + e4 * K[4, i] + e5 * K[5, i]
             + e6 * K[6, i])
        sc = ERR_ATOL + ERR_RTOL * max(abs(y[i]), abs(ynew[i]))
        r = h * e / sc
        acc += r * r
    return math.sqrt(acc / max(n_err, 1))
