"""Interpolated hull coefficients: the 2-D section coefficients of Lewis sections tabulated once, non-
dimensionally, over breadth/draught, area coefficient and frequency — so that a fleet whose ships
differ in shape (B/T, C_B, C_M, sections) is integrated from the table instead of solved ship by ship
(``solver.hull_coefficients = "interpolated"``, docs/model.md §3).

A Lewis section of breadth b, draught t and area coefficient σ has coefficients that depend on its
shape (r = b/t, σ) and on ν = ω²t/g only, once made non-dimensional with t:

    a22, a33 / (ρt²)    a24 / (ρt³)    a44 / (ρt⁴)        (about the waterline's centre)
    b.. / (ρt^p·sqrt(g/t))                                 (the same powers p)

The table holds them on R_GRID × SIGMA_GRID × NU_GRID (33 × 11 × 131, and at ν = ∞), computed by
the same panel method as a direct solve (:func:`collsim.hydro.strip._section_table`, free of
irregular frequencies).  It ships with the package (``collsim/hydro/data/section_table.npz``,
2.9 MB), written by ``python tools/build_section_table.py`` (deterministic; the tests recompute a
few entries and compare them).  A section outside the table's range of r or σ (σ < SIGMA_MIN), or
a frequency outside its ν range, is solved directly instead.

Interpolation: cubic (4-point Lagrange) in log r, in σ and in log ν, of each coefficient over its
section's scale (:func:`_scales`: a22∞, a33∞, a22∞ + a33∞·(r/2)², which vanish nowhere), the scales
from the cubic of log a22∞, log a33∞; roll damping as b44 − b24²/b22 (:func:`_coupled_share`).
What each choice bought, on the held-out sections and hulls of ``tests/test_section_table.py``:
before them (17 values of r, linear in σ, roll over a44∞) a single section's roll entries missed by
up to 87 %, a hull's roll damping by 14 %; the grid of 33 values of r brought that to 22 % / 1.8 %,
b44 − b24²/b22 to 4.7 % / 0.13 %, the scales that vanish nowhere to at most 0.56 % for a section
(r 2.4–11) and 0.13 % for a hull.
"""
from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np

TABLE_PATH = Path(__file__).with_name("data") / "section_table.npz"
TABLE_VERSION = 2
R_GRID = np.geomspace(0.1, 12.0, 33)            # breadth / draught
SIGMA_GRID = np.linspace(0.5, 1.0, 11)          # sectional area coefficient
NU_GRID = np.geomspace(1e-5, 64.0, 131)         # ω²t/g
#: below it the table's lower σ entries include Lewis forms clamped to conformality (σ ≥ 0.54–0.57
#: depending on b/t), whose kink a cubic in σ does not follow: such sections are solved directly
SIGMA_MIN = 0.6
KEYS = ("a22", "a33", "a44", "a24", "b22", "b33", "b44", "b24")
POWERS = {"22": 2, "33": 2, "44": 4, "24": 3}
N_PANELS = 32
_RHO, _G, _T = 1025.0, 9.81, 1.0                # the units the table is computed in


def section_entry(r: float, sigma: float, n_panels: int = N_PANELS) -> tuple[np.ndarray, np.ndarray]:
    """One table entry: the non-dimensional coefficients (len(NU_GRID), 8) and at ν = ∞ (4,) of the
    Lewis section of b/t = r and area coefficient σ."""
    from .strip import _section_table

    omegas = np.sqrt(NU_GRID * _G / _T)
    tab, inf = _section_table(r * _T, _T, sigma, omegas, _RHO, _G, n_panels)
    w0 = math.sqrt(_G / _T)
    out = np.empty((len(NU_GRID), len(KEYS)))
    for k, key in enumerate(KEYS):
        scale = _RHO * _T ** POWERS[key[1:]] * (w0 if key[0] == "b" else 1.0)
        out[:, k] = tab[key] / scale
    return out, np.array([inf[key] / (_RHO * _T ** POWERS[key[1:]]) for key in KEYS[:4]])


def same_grid(stored: np.ndarray, grid: np.ndarray) -> bool:
    """Whether a grid read from the file is the code's, to round-off: ``np.geomspace`` evaluates its
    powers with the CPU's own vector code, so the same call gives grids that differ in the last bit
    on another machine (an AMD EPYC's R_GRID and NU_GRID differ from the Xeon's that wrote the file
    by 1.8e-15 and 1.1e-16 relative); a grid of another version differs by far more."""
    return stored.shape == grid.shape and bool(np.all(np.abs(stored - grid) <= 1e-12 * np.abs(grid)))


@functools.cache
def load_table():
    """(coefficients (R, S, NU, 8), at infinity (R, S, 4)) from the shipped file, or None without it."""
    if not TABLE_PATH.exists():
        return None
    d = np.load(TABLE_PATH)
    if int(d["version"]) != TABLE_VERSION or not (same_grid(d["r"], R_GRID) and same_grid(d["sigma"], SIGMA_GRID)
                                                  and same_grid(d["nu"], NU_GRID)):
        return None
    return d["table"], d["inf"]


def in_table(b: float, t: float, sigma: float, omegas: np.ndarray, g: float) -> bool:
    """Whether a section and a frequency range lie inside the table (else: solve it directly)."""
    r = b / t
    nu = omegas ** 2 * t / g
    return (R_GRID[0] <= r <= R_GRID[-1] and SIGMA_MIN <= sigma <= SIGMA_GRID[-1]
            and NU_GRID[0] <= nu.min() and nu.max() <= NU_GRID[-1])


def _cubic_weights(grid: np.ndarray, x: float) -> tuple[int, np.ndarray]:
    """Indices start and the 4 weights of cubic Lagrange interpolation on a (log-)grid at x (clamped
    to 2 points from the ends, where it falls back to the nearest 4)."""
    i = int(np.clip(np.searchsorted(grid, x) - 2, 0, len(grid) - 4))
    xs = grid[i:i + 4]
    w = np.ones(4)
    for j in range(4):
        for m in range(4):
            if m != j:
                w[j] *= (x - xs[m]) / (xs[j] - xs[m])
    return i, w


def _scales(n22, n33, r):
    """The four keys' scales (non-dimensional, t = 1) of a section of b/t = r from its a22∞, a33∞:
    a22∞ and a33∞, N44 = a22∞ + a33∞·(r/2)² (roll about O moves water like sway for a deep section
    and like heave of its sides, at their half-breadth, for a wide one) and N24 = sqrt(a22∞·N44).
    Neither vanishes: a44∞ itself nearly does where the section is nearly a semicircle (no roll
    flow about its centre), and dividing by it would put that zero into every roll entry."""
    n44 = n22 + n33 * (0.5 * r) ** 2
    return n22, n33, n44, np.sqrt(n22 * n44)


@functools.cache
def _normalised():
    """The table in the form it is interpolated in: each coefficient over its section's scale
    (:func:`_scales`) — numbers of order one that vary smoothly with the shape — and the logarithms
    of a22∞, a33∞ (positive; they grow like a power of b/t, which a cubic in log r of the log
    reproduces and of the value would not: ~r⁴ alone costs 5 % between grid points)."""
    table, inf = load_table()
    scales = np.stack(_scales(inf[..., 0], inf[..., 1], R_GRID[:, None]), axis=-1)   # (R, S, 4)
    f = table / np.concatenate([scales, scales], axis=-1)[:, :, None, :]              # a.. then b..
    f[..., B44] -= _coupled_share(f[..., B24], f[..., B22])
    f_inf = inf[..., 2:4] / scales[..., 2:4]                                          # a44∞, a24∞
    return f, f_inf, np.log(inf[..., :2])


B22, B44, B24 = KEYS.index("b22"), KEYS.index("b44"), KEYS.index("b24")


def _coupled_share(b24, b22):
    """b24²/b22 (normalised): the part of roll damping that sway's wave carries.  The damping of the
    two antisymmetric modes is ρω·Re(a·aᴴ) of their far-field amplitudes a = (A2, A4), so
    b44 − b24²/b22 = ρω·Im(A2·A4*)²/|A2|² ≥ 0 — small and smooth, where b44 itself has a double zero
    between the table's sections (the roll wave vanishing as b/t passes ~2.7) that no cubic
    follows.  The table holds that difference; the interpolated b44 adds b24²/b22 back."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(b22 > 1e-12, b24 * b24 / b22, 0.0)


def _shape_weights(r: float, sigma: float):
    """The 4 × 4 cells and weights of a section (r = b/t, σ) in the table: cubic in log r and in σ."""
    i, wr = _cubic_weights(np.log(R_GRID), math.log(r))
    j, ws = _cubic_weights(SIGMA_GRID, sigma)
    return i, j, np.outer(wr, ws)


def interpolated_section(b: float, t: float, sigma: float, omegas: np.ndarray, rho: float, g: float):
    """The section's coefficients on ``omegas`` (and at ∞) from the table, in the form of
    :func:`collsim.hydro.strip._section_table`: (dict of arrays, dict at ∞)."""
    f, f_inf, logn = _normalised()
    r = b / t
    i, j, w = _shape_weights(r, sigma)
    cell = ([0, 1], [0, 1])
    col = np.tensordot(w, f[i:i + 4, j:j + 4], axes=cell)                       # (NU, 8)
    n22, n33 = np.exp(np.tensordot(w, logn[i:i + 4, j:j + 4], axes=cell))
    n44, n24 = _scales(n22, n33, r)[2:]
    f44, f24 = np.tensordot(w, f_inf[i:i + 4, j:j + 4], axes=cell)
    norm = dict(zip(("22", "33", "44", "24"), (n22, n33, n44, n24)))
    lnu = np.log(NU_GRID)
    nu = np.log(omegas ** 2 * t / g)
    vals = np.empty((len(omegas), len(KEYS)))
    for n, x in enumerate(nu):
        k, wn = _cubic_weights(lnu, x)
        vals[n] = wn @ col[k:k + 4]
    vals[:, B44] += _coupled_share(vals[:, B24], vals[:, B22])
    w0 = math.sqrt(g / t)
    dims = {key: rho * t ** POWERS[key[1:]] for key in KEYS}
    tab = {key: vals[:, c] * norm[key[1:]] * dims[key] * (w0 if key[0] == "b" else 1.0) for c, key in enumerate(KEYS)}
    at_inf = {"a22": n22 * dims["a22"], "a33": n33 * dims["a33"], "a44": f44 * n44 * dims["a44"],
              "a24": f24 * n24 * dims["a24"]}
    return tab, at_inf
