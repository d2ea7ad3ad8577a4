"""State-space approximation of a retardation function K(t): x' = A x + B v, μ = C x, so that the
memory force of a velocity history v is μ (docs/model.md §3).

:func:`fit_retardation` fits K(t) in the time domain by sums of damped exponentials (matrix pencil),
stable by construction, with a real block realisation.  (A frequency-domain Sanathanan–Koerner fit of
K̂(iω) = B(ω) + iω·(A(ω) − A∞) fails for heave and roll, whose 2-D coefficients grow logarithmically at
low frequency; the tests keep it, ``tests/sanathanan_koerner.py``, as the comparison.)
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
