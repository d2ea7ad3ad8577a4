"""The frequency-domain Sanathanan–Koerner fit of a retardation function, kept as the comparison for
collsim's time-domain fit (``collsim.hydro.statespace.fit_retardation``): it is exact on an analytic
pair and fits sway and yaw of the model hull, but fails for heave and roll.

K̂(iω) = B(ω) + iω·(A(ω) − A∞) is fitted by K̂(s) ≈ N(s)/D(s) with D monic of order n and N of order
n − 1 without a constant term (K̂(0) = 0 for a floating body), by linearised least squares with
Sanathanan–Koerner reweighting (Perez & Fossen 2008 use the same family).  Unstable poles are
reflected into the left half plane and the numerator refitted; the realisation is the controllable
canonical form.
"""
import numpy as np

from collsim.hydro.statespace import StateSpace


def _numerator_fit(s, h, d, n, w):
    """Least-squares numerator (s¹ … s^{n−1}) for a fixed monic denominator."""
    D = np.polyval(np.concatenate([[1.0], d]), s)
    cols = [s ** k for k in range(1, n)]
    M = np.column_stack(cols) * w[:, None]
    rhs = h * D * w
    Mr = np.vstack([M.real, M.imag])
    coef, *_ = np.linalg.lstsq(Mr, np.concatenate([rhs.real, rhs.imag]), rcond=None)
    return coef                                     # n_1 … n_{n−1}


def fit_state_space(omega, kiw, order: int = 4, iterations: int = 12) -> StateSpace:
    """Fit K̂(iω) (complex, on ``omega``) by a stable rational function of ``order``."""
    omega = np.asarray(omega, float)
    h_phys = np.asarray(kiw, complex)
    # fit in the normalised variable s' = s/ω_ref, h' = h/|h|max (conditioning of the monomial basis)
    w_ref = float(omega[np.argmax(np.abs(h_phys))])
    scale = np.max(np.abs(h_phys))
    h = h_phys / scale
    s = 1j * omega / w_ref
    n = order
    w = np.ones_like(omega)
    d = np.zeros(n)
    for _ in range(iterations):
        # N(s) − h·(D(s) − s^n) = h·s^n, unknowns: numerator s¹…s^{n−1}, denominator s⁰…s^{n−1}
        cols = [s ** k for k in range(1, n)] + [-h * s ** k for k in range(0, n)]
        M = np.column_stack(cols) * w[:, None]
        rhs = h * s ** n * w
        Mr = np.vstack([M.real, M.imag])
        sol, *_ = np.linalg.lstsq(Mr, np.concatenate([rhs.real, rhs.imag]), rcond=None)
        d = sol[n - 1:][::-1]                       # d_{n−1} … d_0 (polyval order after the leading 1)
        D = np.polyval(np.concatenate([[1.0], d]), s)
        w = 1.0 / np.maximum(np.abs(D), 1e-300)
    poles = np.roots(np.concatenate([[1.0], d]))
    poles = np.where(poles.real > 0, -np.conj(poles), poles)          # reflect unstable poles
    poles = np.where(np.abs(poles.real) < 1e-9 * np.abs(poles), poles - 1e-6 * np.abs(poles), poles)
    d = np.real(np.poly(poles))[1:]
    num = _numerator_fit(s, h, d, n, np.ones_like(omega))
    # back to physical s: D(s) = s^n + Σ d_k ω_ref^{n−k} s^k, N(s) = scale·Σ num_k ω_ref^{n−k} s^k
    d_phys = d[::-1] * w_ref ** (n - np.arange(n))                  # d_0 … d_{n−1}
    num_phys = scale * num * w_ref ** (n - np.arange(1, n))         # s¹ … s^{n−1}
    # controllable canonical form: x' = A x + B v, μ = C x
    A = np.zeros((n, n))
    A[:-1, 1:] = np.eye(n - 1)
    A[-1, :] = -d_phys
    B = np.zeros(n)
    B[-1] = 1.0
    C = np.concatenate([[0.0], num_phys])
    ss = StateSpace(A=A, B=B, C=C, error=0.0)
    err = np.sqrt(np.mean(np.abs(ss.response(omega) - h_phys) ** 2)) / scale
    return StateSpace(A=A, B=B, C=C, error=float(err))
