"""The radiation memory term μ(t) = ∫0^t K(t − τ)·v(τ) dτ (docs/model.md §3) for the kernel.

Two evaluations of the same convolution:

- *state space* (the default for batches: cost per step independent of the history): K is
  approximated by a rational transfer function K̂(s) = C (sI − A)⁻¹ B, the states x' = A x + B v are
  integrated with the ship, and μ = C x;
- *direct convolution* (the reference): the trapezoidal sum over the velocity history at the fixed
  step, μ_n = Δt·[½K_n v_0 + Σ_{k=1}^{n−1} K_{n−k} v_k + ½K_0 v_n], K tabulated at the step.

A single mode is written here (one DOF pair); the ship's 6×6 memory is a sum of such terms.
"""
import numpy as np

from ._jit import jit
from .layout import (MEM_PAIRS, N_MEM_PAIRS, S_NU, SH_MEM_N, SH_MEM_START, SH_SS_COUNT, SH_SS_START, SS_A, SS_B,
                     SS_C, SS_IN, SS_OUT, SS_SIZE)

MEM_I = np.array([p[0] for p in MEM_PAIRS], dtype=np.int64)
MEM_J = np.array([p[1] for p in MEM_PAIRS], dtype=np.int64)


@jit
def convolution(k_tab, v_hist, n, dt):
    """μ at step n from the velocity history v_0 … v_n and K tabulated at k·Δt (trapezoidal rule)."""
    if n == 0:
        return 0.0
    acc = 0.5 * (k_tab[n] * v_hist[0] + k_tab[0] * v_hist[n])
    for k in range(1, n):
        acc += k_tab[n - k] * v_hist[k]
    return acc * dt


@jit
def memory_force(mem, row, vh, s, n, dt, out):
    """Radiation memory force −μ on a ship (body frame) at step n by direct convolution of the
    ship's velocity history ``vh[s, :, 0..n]`` with its retardation tables (trapezoidal rule; the
    history older than the tables' length is dropped: K has decayed there).  Couplings K_ij = K_ji."""
    for i in range(6):
        out[i] = 0.0
    nk = int(row[SH_MEM_N])
    if nk == 0 or n == 0:
        return
    start = int(row[SH_MEM_START])
    m = min(n, nk - 1)                       # lags 0 … m
    for p in range(N_MEM_PAIRS):
        i = MEM_I[p]
        j = MEM_J[p]
        tab = mem[start + p]
        acc_ij = 0.0                          # ∫K_ij ν_j
        acc_ji = 0.0                          # ∫K_ji ν_i (couplings only)
        for q in range(m + 1):
            k = n - q
            w = 0.5 if (q == 0 or q == m) else 1.0
            acc_ij += w * tab[q] * vh[s, j, k]
            if i != j:
                acc_ji += w * tab[q] * vh[s, i, k]
        out[i] -= acc_ij * dt
        if i != j:
            out[j] -= acc_ji * dt


@jit
def ss_memory_rhs(ss, row, y, o, o_x, dydt):
    """x' = A x + B ν_in for every state-space memory block of the ship (states from ``o_x``)."""
    start = int(row[SH_SS_START])
    r = o_x
    for b in range(int(row[SH_SS_COUNT])):
        blk = ss[start + b]
        v = y[o + S_NU + int(blk[SS_IN])]
        if blk[SS_SIZE] > 1.5:
            x0, x1 = y[r], y[r + 1]
            dydt[r] = blk[SS_A] * x0 + blk[SS_A + 1] * x1 + blk[SS_B] * v
            dydt[r + 1] = blk[SS_A + 2] * x0 + blk[SS_A + 3] * x1 + blk[SS_B + 1] * v
            r += 2
        else:
            dydt[r] = blk[SS_A] * y[r] + blk[SS_B] * v
            r += 1


@jit
def ss_memory_force(ss, row, y, o_x, out):
    """Memory force −μ, μ_i = Σ C·x over the ship's blocks (body frame)."""
    for i in range(6):
        out[i] = 0.0
    start = int(row[SH_SS_START])
    r = o_x
    for b in range(int(row[SH_SS_COUNT])):
        blk = ss[start + b]
        i = int(blk[SS_OUT])
        if blk[SS_SIZE] > 1.5:
            out[i] -= blk[SS_C] * y[r] + blk[SS_C + 1] * y[r + 1]
            r += 2
        else:
            out[i] -= blk[SS_C] * y[r]
            r += 1
