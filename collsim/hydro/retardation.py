"""Retardation functions and the Ogilvie relation (docs/model.md §3; Cummins 1962, Ogilvie 1964).

    K(t) = (2/π) ∫0^∞ B(ω) cos(ωt) dω
    A(ω) = A∞ − (1/ω) ∫0^∞ K(t) sin(ωt) dt

``retardation(omega, b, t)`` evaluates the cosine transform of a tabulated damping curve: the table
by the trapezoidal rule on its own points (refined by linear interpolation), and the high-frequency
tail beyond the last point as B(ω) = B_N·(ω_N/ω)^p with the exponent p from the last points' log-log
slope, clamped to [1.05, 8] (p = 2 in closed form with the sine and cosine integrals, otherwise
numerically for ω_N·t up to 30 or more and by the asymptotic series of integration by parts beyond).  ``ogilvie_added_mass`` maps K back to A(ω); their difference from an
independently computed A(ω) is the consistency check reported for every hull.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.special import sici


def tail_exponent(omega: np.ndarray, b: np.ndarray, points: int = 4) -> float:
    """Log-log slope −d ln B/d ln ω over the last ``points`` table entries."""
    w, v = np.asarray(omega[-points:], float), np.abs(np.asarray(b[-points:], float))
    if np.any(v <= 0):
        return 4.0
    return float(-np.polyfit(np.log(w), np.log(v), 1)[0])


def _tail_integral(wn: float, bn: float, p: float, t: np.ndarray) -> np.ndarray:
    """∫_{ωN}^∞ B_N (ω_N/ω)^p cos(ωt) dω for each t: p = 2 in closed form; otherwise numerically
    (to 50·ω_N, the leading term of integration by parts beyond) where x = ω_N·t ≤ 30, and beyond by
    the asymptotic series of repeated integration by parts, summed while its terms
    p(p+1)…(p+k−1)/x^k still fall (k < 30 − p: at worst, p = 8 and x = 30, to 1e-5 of the leading
    term; the quadrature, at ω_N·t = 300, had fewer than one point a period of cos ωt and cost 2 s of
    every hull's 2.4 s of transforms)."""
    t = np.asarray(t, dtype=float)
    c = bn * wn ** p
    if abs(p - 2.0) < 1e-9:
        si, ci = sici(wn * t)
        # ∫_a^∞ cos(tω)/ω² dω = cos(at)/a − t(π/2 − Si(at))
        return c * (np.cos(wn * t) / wn - t * (0.5 * math.pi - si))
    x = wn * t
    x0 = 30.0
    out = np.empty_like(t)
    near = x <= x0
    if np.any(near):
        tn = t[near]
        w = np.geomspace(wn, 50.0 * wn, 4001)
        f = (w[None, :] ** -p) * np.cos(w[None, :] * tn[:, None])
        num = np.trapezoid(f, w, axis=1)
        wm = w[-1]
        with np.errstate(divide="ignore", invalid="ignore"):
            rest = np.where(tn > 0, -np.sin(wm * tn) / (tn * wm ** p), wm ** (1 - p) / (p - 1))
        out[near] = c * (num + rest)
    far = ~near
    if np.any(far):
        xf = x[far]
        s_, c_ = np.sin(xf), np.cos(xf)
        # −s + p c/x + p(p+1) s/x² − p(p+1)(p+2) c/x³ − …: the trigonometric factor cycles with period 4
        cycle = (-s_, c_, s_, -c_)
        total = np.zeros_like(xf)
        m = np.ones_like(xf)
        for k in range(max(1, int(x0 - p))):
            total += m * cycle[k % 4]
            m = m * (p + k) / xf
            if np.max(m) < 1e-17:
                break
        out[far] = c * wn ** -p * total / t[far]
    return out


def retardation(omega, b, t, refine: int = 8, tail: bool = True) -> np.ndarray:
    """K(t) from B(ω) tabulated on increasing ``omega`` (from 0 or near it) [same units as B per s]."""
    omega = np.asarray(omega, dtype=float)
    b = np.asarray(b, dtype=float)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if omega[0] > 0:                                   # B(0) = 0 for a floating body
        omega = np.concatenate([[0.0], omega])
        b = np.concatenate([[0.0], b])
    fine = np.interp(np.linspace(0, len(omega) - 1, (len(omega) - 1) * refine + 1), np.arange(len(omega)), omega)
    bf = np.interp(fine, omega, b)
    k = np.empty_like(t)
    step = max(1, 2_000_000 // len(fine))              # bounded memory: t in blocks
    for i in range(0, len(t), step):
        tb = t[i:i + step]
        k[i:i + step] = np.trapezoid(bf[None, :] * np.cos(fine[None, :] * tb[:, None]), fine, axis=1)
    if tail:
        # clamp the exponent: slower than 1/ω would not converge, faster than ω^-8 is negligible anyway
        p = min(max(tail_exponent(omega, b), 1.05), 8.0)
        k = k + _tail_integral(omega[-1], b[-1], p, t)
    return 2.0 / math.pi * k


def ogilvie_added_mass(omega, k, t, a_inf: float) -> np.ndarray:
    """A(ω) = A∞ − (1/ω)∫0^T K(t) sin(ωt) dt for K tabulated on ``t`` (from 0, up to the truncation T)."""
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    t = np.asarray(t, dtype=float)
    k = np.asarray(k, dtype=float)
    integral = np.empty_like(omega)
    step = max(1, 2_000_000 // len(t))
    for i in range(0, len(omega), step):
        ob = omega[i:i + step]
        integral[i:i + step] = np.trapezoid(k[None, :] * np.sin(ob[:, None] * t[None, :]), t, axis=1)
    return a_inf - integral / omega


def ogilvie_error(omega, a, b, a_inf: float, t) -> float:
    """Largest |A_Ogilvie(ω) − A(ω)| over the table, relative to max |A − A∞| (0 for a consistent pair)."""
    k = retardation(omega, b, t)
    a_o = ogilvie_added_mass(omega, k, t, a_inf)
    scale = max(np.max(np.abs(np.asarray(a) - a_inf)), 1e-300)
    return float(np.max(np.abs(a_o - np.asarray(a))) / scale)
