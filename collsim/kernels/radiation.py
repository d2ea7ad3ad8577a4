"""The radiation memory term μ(t) = ∫0^t K(t − τ)·v(τ) dτ (PHYSICS.md §3) for the kernel.

Two evaluations of the same convolution:

- *state space* (the default for batches: cost per step independent of the history): K is
  approximated by a rational transfer function K̂(s) = C (sI − A)⁻¹ B, the states x' = A x + B v are
  integrated with the ship, and μ = C x;
- *direct convolution* (the reference): the trapezoidal sum over the velocity history at the fixed
  step, μ_n = Δt·[½K_n v_0 + Σ_{k=1}^{n−1} K_{n−k} v_k + ½K_0 v_n], K tabulated at the step.

A single mode is written here (one DOF pair); the ship's 6×6 memory is a sum of such terms.
"""
from ._jit import jit


@jit
def ss_rhs(a, b, x, v, dx):
    """dx = A·x + B·v for a state-space memory term (A: n×n, B: n)."""
    n = x.shape[0]
    for i in range(n):
        acc = b[i] * v
        for j in range(n):
            acc += a[i, j] * x[j]
        dx[i] = acc


@jit
def ss_output(c, x):
    """μ = C·x."""
    acc = 0.0
    for i in range(x.shape[0]):
        acc += c[i] * x[i]
    return acc


@jit
def convolution(k_tab, v_hist, n, dt):
    """μ at step n from the velocity history v_0 … v_n and K tabulated at k·Δt (trapezoidal rule)."""
    if n == 0:
        return 0.0
    acc = 0.5 * (k_tab[n] * v_hist[0] + k_tab[0] * v_hist[n])
    for k in range(1, n):
        acc += k_tab[n - k] * v_hist[k]
    return acc * dt
