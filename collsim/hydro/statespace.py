"""Rational (state-space) approximation of a retardation function from its frequency response.

K̂(iω) = B(ω) + iω·(A(ω) − A∞) is fitted by K̂(s) ≈ N(s)/D(s) with D monic of order n and N of
order n − 1 without a constant term (K̂(0) = 0 for a floating body), by linearised least squares
with Sanathanan–Koerner reweighting (Perez & Fossen 2008 use the same family).  Unstable poles are
reflected into the left half plane and the numerator refitted.  The realisation is the controllable
canonical form: x' = A x + B v, μ = C x, so that the memory force of a velocity history v is μ.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class StateSpace:
    A: np.ndarray     # (n, n)
    B: np.ndarray     # (n,)
    C: np.ndarray     # (n,)
    error: float      # relative RMS error of the fit over the table

    def response(self, omega: np.ndarray) -> np.ndarray:
        """K̂(iω) of the realisation."""
        n = len(self.B)
        out = np.empty(len(omega), complex)
        for k, w in enumerate(omega):
            out[k] = self.C @ np.linalg.solve(1j * w * np.eye(n) - self.A, self.B)
        return out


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


def fit_retardation(t, k, order: int = 4, samples: int = 400) -> StateSpace:
    """Fit K(t) itself by a sum of damped exponentials (matrix pencil method, Hua & Sarkar 1990)
    and realise it in real block form: a conjugate pole pair σ ± iω contributes the block
    [[σ, −ω], [ω, σ]] with B = (1, 0), a real pole σ the scalar block; C by least squares on K(t).

    Unlike the rational frequency-domain fit this is stable by construction (only poles inside the
    unit circle are kept) and follows every mode of a strip-theory hull (heave's slow low-frequency
    behaviour included): 1–3 % at order 4 on the model hull (tests)."""
    t = np.asarray(t, float)
    k = np.asarray(k, float)
    step = max(1, len(t) // (samples + samples // 2))
    ts, ys = t[::step][:samples], k[::step][:samples]
    dt = ts[1] - ts[0]
    n = len(ys)
    lp = n // 2
    Y = np.array([ys[i:i + lp + 1] for i in range(n - lp)])
    _, _, vh = np.linalg.svd(Y, full_matrices=False)
    V = vh[:order].conj().T
    z = np.linalg.eigvals(np.linalg.pinv(V[:-1]) @ V[1:])
    z = z[(np.abs(z) < 1.0) & (np.abs(z) > 1e-12)]
    lam = np.log(z) / dt
    tol = 1e-8 * np.max(np.abs(lam)) if len(lam) else 0.0
    blocks = [(l.real, l.imag) for l in lam if l.imag > tol] + [(l.real, 0.0) for l in lam if abs(l.imag) <= tol]
    # least-squares output weights on the real basis
    cols = []
    for s_, w_ in blocks:
        if w_ > 0:
            cols += [np.exp(s_ * ts) * np.cos(w_ * ts), np.exp(s_ * ts) * np.sin(w_ * ts)]
        else:
            cols.append(np.exp(s_ * ts))
    basis = np.column_stack(cols)
    coef, *_ = np.linalg.lstsq(basis, ys, rcond=None)
    size = sum(2 if w_ > 0 else 1 for _, w_ in blocks)
    A = np.zeros((size, size))
    B = np.zeros(size)
    C = np.zeros(size)
    r = 0
    c = 0
    for s_, w_ in blocks:
        if w_ > 0:
            A[r:r + 2, r:r + 2] = [[s_, -w_], [w_, s_]]
            B[r] = 1.0
            C[r], C[r + 1] = coef[c], coef[c + 1]          # e^{At}B = e^{σt}(cos ωt, sin ωt)
            r += 2
            c += 2
        else:
            A[r, r] = s_
            B[r] = 1.0
            C[r] = coef[c]
            r += 1
            c += 1
    fit = basis @ coef                                # = C·e^{At}·B at the samples
    err = float(np.sqrt(np.mean((fit - ys) ** 2)) / max(np.max(np.abs(ys)), 1e-300))
    return StateSpace(A=A, B=B, C=C, error=err)
