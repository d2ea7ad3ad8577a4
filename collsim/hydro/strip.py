"""Strip theory: a ship's 6×6 added mass A(ω), damping B(ω) and A∞ from 2-D sections (docs/model.md §3.1).

Sections.  Unless the user gives them, stations along the waterline are derived from the main
dimensions: draught T throughout, sectional area coefficient σ = C_M (midship coefficient; the
estimate C_M = 1.006 − 0.0056·C_B^−3.56 of Kerlen 1970 when absent), and local breadth B·a(ξ) with
the sectional-area curve a(ξ) = 1 on a parallel middle body |ξ| ≤ p and 1 − ((|ξ| − p)/(1 − p))^m
towards the ends (ξ = 2x/L from midship), p and m such that the prismatic coefficient
C_P = C_B/C_M is met (m = 2 and p = 3C_P − 2 for C_P ≥ 2/3, else p = 0 and m = C_P/(1 − C_P));
breadths are floored at 5 % of B.  Each station is a Lewis section (``collsim.hydro.lewis``),
clamped to a conformal form where needed.

2-D coefficients per section from ``collsim.hydro.section2d`` (with the interior waterplane's lid,
which removes the irregular frequencies) up to 4 × the first irregular frequency the plain method
would have for the widest section (a rectangle's, a scale of the frequencies that matter), and at
ω = ∞.  Integrated about the COG (x from the COG, roll
about the COG at KG − T above the waterline)::

    A22 = ∫a22 dx   A26 = ∫x a22 dx   A66 = ∫x² a22 dx   A24 = ∫a24,G dx   A46 = ∫x a24,G dx
    A44 = ∫a44,G dx  A33 = ∫a33 dx   A35 = −∫x a33 dx   A55 = ∫x² a33 dx
    a24,G = a24,O + z_G a22,   a44,G = a44,O + 2 z_G a24,O + z_G² a22

Surge: A11 = m/(π·sqrt(L³/∇) − 14) (Söding 1982), frequency independent; B11 = 0.

Each hull *shape* (:func:`hull_shape`: the strips over L, the COG's height over L) is solved once, at
the canonical size REF_LENGTH, REF_RHO, REF_G, and Froude-scaled to each ship (:func:`scale_hydro`):
exact, because the panel method is Froude-similar.  The canonical coefficients are cached on disk
(``$COLLSIM_CACHE_DIR`` or ``~/.cache/collsim/hydro``) under a sha256 of the shape, so each shape is
computed once per machine, whatever the size of the ships that have it.
"""
from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._atomic import write_atomic
from ..errors import ScenarioError

from .lewis import lewis_section
from .retardation import ogilvie_added_mass, retardation
from .section2d import first_irregular_frequency, panels_from_contour, solve_section
from .section_table import KEYS, in_table, interpolated_section, load_table

CACHE_VERSION = 4
#: announces each hull computation (the CLI shows it on stderr)
log = logging.getLogger("collsim.hydro")
#: DOF pairs computed by strip theory (0-based: surge 0 … yaw 5)
PAIRS = ((1, 1), (2, 2), (3, 3), (4, 4), (5, 5), (1, 3), (1, 5), (3, 5), (2, 4))


@dataclass(frozen=True)
class HullHydro:
    omega: np.ndarray        # (n,) rad/s
    A: np.ndarray            # (n, 6, 6) kg, kg m, kg m²
    B: np.ndarray            # (n, 6, 6)
    A_inf: np.ndarray        # (6, 6)
    stations: np.ndarray     # (m, 4): x from COG, breadth, draught, σ used

    def time_grid(self) -> np.ndarray:
        """Times for K(t): step π/(8 ω_max) (16 points per period of the highest tabulated frequency),
        up to 40 periods of the frequency a quarter into the table (K has decayed by then)."""
        dt = math.pi / (8.0 * self.omega[-1])
        t_end = 40.0 * 2.0 * math.pi / self.omega[len(self.omega) // 4]
        return np.arange(0.0, t_end + dt, dt)

    def retardation(self, t: np.ndarray) -> np.ndarray:
        """K(t) (len(t), 6, 6) by the cosine transform of B."""
        k = np.zeros((len(t), 6, 6))
        for i, j in PAIRS:
            if np.any(self.B[:, i, j]):
                k[:, i, j] = retardation(self.omega, self.B[:, i, j], t)
                k[:, j, i] = k[:, i, j]
        return k

    def ogilvie_errors(self, t: np.ndarray | None = None) -> dict[str, float]:
        """Ogilvie consistency per DOF pair: max |A_Ogilvie − A| over the table, relative to
        max |A − A∞| of the pair (for a coupling: the geometric mean of its two diagonal terms',
        so that a coupling that nearly vanishes, e.g. A26 of a fore-aft symmetric hull, is judged
        against the size of the motions it couples)."""
        t = self.time_grid() if t is None else t
        scale = {i: np.max(np.abs(self.A[:, i, i] - self.A_inf[i, i])) for i in range(1, 6)}
        out = {}
        for i, j in PAIRS:
            a = self.A[:, i, j]
            a_o = ogilvie_added_mass(self.omega, retardation(self.omega, self.B[:, i, j], t), t, self.A_inf[i, j])
            ref = scale[i] if i == j else math.sqrt(scale[i] * scale[j])
            if ref > 0:
                out[f"{i + 1}{j + 1}"] = float(np.max(np.abs(a_o - a)) / ref)
        return out


def midship_coefficient(ship, cb: float) -> float:
    """The given C_M, else Kerlen's estimate from the block coefficient ``cb`` (capped at 0.995)."""
    if ship.midship_coefficient is not None:
        return ship.midship_coefficient
    return min(1.006 - 0.0056 * cb ** -3.56, 0.995)


def stations(ship, rho: float, n: int = 16) -> tuple[np.ndarray, float]:
    """(n, 4) strip centres (x from the COG, local breadth, draught, sectional area coefficient) and
    the strip width dx [m].

    With ``ship.sections`` given, the table is interpolated linearly to n equal strips between its
    first and last x (a section with no breadth or draught carries nothing).  Otherwise the
    sections are estimated from the main dimensions: a parallel middle body of 3·C_P − 2 of the
    length (C_P = C_B/C_M) with breadth tapering as 1 − |ξ|^m towards the ends, full draught and
    the midship coefficient as every section's area coefficient."""
    if ship.sections:
        tab = np.asarray(ship.sections, float)
        x0, x1 = tab[0, 0], tab[-1, 0]
        dx = (x1 - x0) / n
        xc = x0 + (np.arange(n) + 0.5) * dx
        cols = [np.interp(xc, tab[:, 0], tab[:, j]) for j in (1, 2, 3)]
        return np.column_stack([xc - ship.lcg] + cols), float(dx)
    L, B, T = ship.length, ship.breadth, ship.draught
    cb = ship.block_coefficient if ship.block_coefficient is not None else ship.mass / (rho * L * B * T)
    cm = midship_coefficient(ship, cb)
    cp = min(cb / cm, 0.999)
    if cp >= 2.0 / 3.0:
        m, p = 2.0, 3.0 * cp - 2.0
    else:
        m, p = cp / (1.0 - cp), 0.0
    xi = -1.0 + (np.arange(n) + 0.5) * 2.0 / n
    a = np.where(np.abs(xi) <= p, 1.0, 1.0 - ((np.abs(xi) - p) / (1.0 - p)) ** m)
    b = np.maximum(B * a, 0.05 * B)
    x = 0.5 * L * xi - ship.lcg
    return np.column_stack([x, b, np.full(n, T), np.full(n, cm)]), L / n


#: hulls already read or computed in this process, by cache path (the path names the cache dir and key)
_LOADED: dict[Path, HullHydro] = {}


def _cache_dir() -> Path:
    """$COLLSIM_CACHE_DIR, else the platform's user cache folder (platformdirs: ~/.cache/collsim on
    Linux, or $XDG_CACHE_HOME/collsim), with hull coefficients under hydro/."""
    from platformdirs import user_cache_path

    return Path(os.environ.get("COLLSIM_CACHE_DIR") or user_cache_path("collsim")) / "hydro"


def _section_table(b, t, sigma, omegas, rho, g, n_panels):
    """A Lewis section's coefficients on ``omegas`` and at ω = ∞ (the panel method with the interior
    waterplane's lid: no irregular frequencies, :func:`collsim.hydro.section2d.solve_section`)."""
    sec = lewis_section(b, t, sigma)
    pan = panels_from_contour(sec.contour(n_panels + 1))
    rows = [solve_section(pan, w, rho, g) for w in omegas]
    inf = solve_section(pan, None, rho, g)
    tab = {k: np.array([r[k] for r in rows]) for k in KEYS}
    return tab, {k: inf[k] for k in KEYS[:4]}


#: the canonical size at which a hull shape is solved: every hull of that shape is this one scaled
REF_LENGTH = 100.0          # m
REF_RHO = 1025.0            # kg/m³
REF_G = 9.81                # m/s²


def scale_powers() -> np.ndarray:
    """(6, 6) powers of the length scale λ in A_ij: 3 for two translations, 4 for a translation and a
    rotation, 5 for two rotations (kg, kg·m, kg·m²)."""
    rot = np.array([0, 0, 0, 1, 1, 1])
    return 3 + rot[:, None] + rot[None, :]


def hull_shape(ship, rho, n_stations: int = 12):
    """The non-dimensional description of what strip theory computes for a hull: its strips (x from
    the COG, breadth and draught over L; σ), the strip width over L, the COG's height above the
    waterline over L, and which strips carry something.  Two hulls with the same shape — geometrically similar, their COGs at the same
    place — have coefficients that differ only by Froude scaling (:func:`scale_hydro`)."""
    st, dx = stations(ship, rho, n_stations)
    L = ship.length
    nd = st.copy()
    nd[:, :3] /= L
    live = (st[:, 1] > 1e-3 * ship.breadth) & (st[:, 2] > 1e-3 * ship.draught)   # strips that carry something
    return nd, dx / L, (ship.kg - ship.draught) / L, live


def _canonical_plan(nd, dxl, zgl, live, n_freq, n_panels, top, ref_length):
    """Strips, frequencies and the cache file of a hull shape solved at the canonical size — from the
    shape as its key rounds it, so that the solve does not depend on which ship of the shape asked."""
    nd, dxl, zgl = np.round(nd, 12), round(dxl, 12), round(zgl, 12)
    st = nd.copy()
    st[:, :3] *= ref_length
    w_irr = first_irregular_frequency(float(st[live, 1].max()), float(st[live, 2].max()), REF_G)
    omegas = np.linspace(0.02 * w_irr, top * w_irr, n_freq)
    key_data = {"v": CACHE_VERSION, "stations": nd.tolist(), "live": live.tolist(), "dx": dxl, "zg": zgl, "n_freq": n_freq, "top": top, "panels": n_panels, "ref": ref_length}
    key = hashlib.sha256(json.dumps(key_data, sort_keys=True).encode()).hexdigest()[:24]
    return st, dxl * ref_length, zgl * ref_length, omegas, _cache_dir() / f"{key}.npz"


def scale_hydro(hh: HullHydro, length: float, rho: float, g: float, ref_length: float = REF_LENGTH) -> HullHydro:
    """Froude scaling of a canonical hull's coefficients to length ``length``, water ``rho``, ``g``:
    ω·sqrt(L/g), A_ij/(ρL^p_ij) and B_ij/(ρL^p_ij·sqrt(g/L)) are the same for every hull of a shape
    (p_ij from :func:`scale_powers`); the strips scale with L.  Surge is left to the caller."""
    lam, r, gam = length / ref_length, rho / REF_RHO, g / REF_G
    w_s = math.sqrt(gam / lam)
    fa = r * lam ** scale_powers()
    st = hh.stations.copy()
    st[:, :3] *= lam
    return HullHydro(omega=hh.omega * w_s, A=hh.A * fa, B=hh.B * fa * w_s, A_inf=hh.A_inf * fa, stations=st)


def surge_added_mass(ship, rho: float) -> float:
    """Söding's (1982) surge added mass m/(π·sqrt(L³/∇) − 14) [kg]."""
    return ship.mass / (math.pi * math.sqrt(ship.length ** 3 / (ship.mass / rho)) - 14.0)


def hull_hydro(ship, rho: float, g: float, n_stations: int = 12, n_freq: int = 64, n_panels: int = 32,
               cache: bool = True, top: float = 4.0, method: str = "solved") -> HullHydro:
    """Strip-theory A(ω), B(ω), A∞ of a ship (about its COG): its hull shape (:func:`hull_shape`) is
    solved once, at the canonical size (REF_LENGTH, REF_RHO, REF_G), and scaled to the ship — so a
    fleet of geometrically similar ships costs one solve, and every ship's numbers are the same
    whichever of them came first.  ``method = "interpolated"``: the strips' 2-D coefficients from the
    shipped section table (:mod:`collsim.hydro.section_table`) instead of the panel method."""
    nd, dxl, zgl, live = hull_shape(ship, rho, n_stations)
    canon = canonical_hydro(nd, dxl, zgl, live, n_freq, n_panels, top, cache, ship.key, method)
    hh = scale_hydro(canon, ship.length, rho, g)
    a11 = surge_added_mass(ship, rho)
    hh.A[:, 0, 0] = a11
    hh.A_inf[0, 0] = a11
    return hh


def shape_path(ship, rho: float, n_stations: int = 12, n_freq: int = 64, n_panels: int = 32,
               top: float = 4.0) -> Path:
    """The cache file of a ship's solved hull shape: the same for geometrically similar ships (their
    COGs alike), whose coefficients come from one solve."""
    nd, dxl, zgl, live = hull_shape(ship, rho, n_stations)
    return _canonical_plan(nd, dxl, zgl, live, n_freq, n_panels, top, REF_LENGTH)[-1]


def shape_id(ship, rho: float, n_stations: int = 12, n_freq: int = 64, n_panels: int = 32, top: float = 4.0) -> str:
    """The name of a ship's hull shape (:func:`shape_path`'s file name)."""
    return shape_path(ship, rho, n_stations, n_freq, n_panels, top).stem


def is_cached(path: Path) -> bool:
    """Whether the solved coefficients of the hull shape at ``path`` (:func:`shape_path`) are at hand:
    read in this process or on disk, so that using them costs no solve."""
    return path in _LOADED or path.exists()


def canonical_hydro(nd, dxl, zgl, live, n_freq=64, n_panels=32, top=4.0, cache=True, who="",
                    method="solved") -> HullHydro:
    """A hull shape's coefficients at the canonical size (without surge), read from or written to
    the disk cache and kept per process; ``method`` "solved" (the panel method per strip) or
    "interpolated" (the section table; cached under its own name — a strip outside the table is
    still solved, e.g. the end strips of a hull with B/T < 2, whose b/t falls below 0.1)."""
    st, dx, zg, omegas, path = _canonical_plan(nd, dxl, zgl, live, n_freq, n_panels, top, REF_LENGTH)
    interpolated = method == "interpolated"
    if interpolated:
        path = path.with_name(path.stem + "-interpolated.npz")
    if cache and path in _LOADED:
        return _LOADED[path]
    if cache and path.exists():
        hh = _read_cached(path)
        if hh is not None:
            _LOADED[path] = hh
            return hh
    if not interpolated:
        log.info("computing the radiation coefficients of the %s hull (once per hull shape, about 16 s; cached in %s)",
                 who or "a", path.parent)
    A, Bm, Ai = _strip_sums(st[live], dx, zg, omegas, REF_RHO, REF_G, n_panels, interpolated=interpolated, who=who)
    hh = HullHydro(omega=omegas, A=A, B=Bm, A_inf=Ai, stations=st)
    if cache:
        if len(_LOADED) > 4096:
            _LOADED.clear()
        try:
            write_atomic(path, lambda tmp: np.savez(tmp, omega=omegas, A=A, B=Bm, A_inf=Ai, stations=st),
                         suffix=".tmp.npz")
            _LOADED[path] = hh
        except OSError:
            pass
    return hh


def _read_cached(path: Path) -> HullHydro | None:
    """A hull shape's cached coefficients, or None for a file that cannot be read or holds a value
    that is not finite (damaged, or written before a section's solve was made finite): solved again."""
    try:
        with np.load(path) as d:
            hh = HullHydro(omega=d["omega"], A=d["A"], B=d["B"], A_inf=d["A_inf"], stations=d["stations"])
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        return None
    if not all(np.all(np.isfinite(a)) for a in (hh.omega, hh.A, hh.B, hh.A_inf)):
        return None
    return hh


def _finite_section(tab, inf, b, t, sigma, who):
    """Raise a ScenarioError naming the ship when a strip's section coefficients are not all finite
    (the panel method did not solve it): never a NaN into the memory fits or the kernel."""
    if all(np.all(np.isfinite(v)) for v in (*tab.values(), *inf.values())):
        return
    raise ScenarioError(who or "ship", "strip theory's panel method gave radiation coefficients that are not "
                        "finite for one of the hull's sections",
                        f"a section of breadth/draught {b / t:.4g}, area coefficient {sigma:.4g}",
                        "a hull whose sections the panel method solves (docs/model.md §3)")


def _strip_sums(strips, dx, zg, omegas, rho, g, n_panels, interpolated=False, who=""):
    """The strips' 2-D coefficients integrated about the COG (``zg`` its height above the waterline);
    ``interpolated``: each strip from the section table where it lies inside it.  ``who`` names the
    ship in the error a section that is not solved raises (:func:`_finite_section`)."""
    use_table = interpolated and load_table() is not None
    n_freq = len(omegas)
    A = np.zeros((n_freq, 6, 6))
    Bm = np.zeros((n_freq, 6, 6))
    Ai = np.zeros((6, 6))
    done: dict[tuple, tuple] = {}
    for x, b, t, sig in strips:
        k = (round(b, 12), round(t, 12), round(sig, 12))
        if k not in done:                              # the parallel middle body repeats one section
            if use_table and in_table(b, t, sig, omegas, g):
                done[k] = interpolated_section(b, t, sig, omegas, rho, g)
            else:
                done[k] = _section_table(b, t, sig, omegas, rho, g, n_panels)
            _finite_section(*done[k], b, t, sig, who)
        tab, inf = done[k]
        for target, src, pre in ((A, tab, "a"), (Bm, tab, "b"), (Ai, inf, "a")):
            s22, s33 = src[pre + "22"], src[pre + "33"]
            s44 = src[pre + "44"] + 2 * zg * src[pre + "24"] + zg * zg * s22
            s24 = src[pre + "24"] + zg * s22
            sl = (Ellipsis,)
            target[sl + (1, 1)] += s22 * dx
            target[sl + (1, 5)] += x * s22 * dx
            target[sl + (5, 5)] += x * x * s22 * dx
            target[sl + (1, 3)] += s24 * dx
            target[sl + (3, 5)] += x * s24 * dx
            target[sl + (3, 3)] += s44 * dx
            target[sl + (2, 2)] += s33 * dx
            target[sl + (2, 4)] += -x * s33 * dx
            target[sl + (4, 4)] += x * x * s33 * dx
    for M in (A, Bm):
        for i, j in PAIRS:
            M[:, j, i] = M[:, i, j]
    for i, j in PAIRS:
        Ai[j, i] = Ai[i, j]
    return A, Bm, Ai
