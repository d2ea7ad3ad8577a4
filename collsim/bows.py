"""Front surfaces of the striking bow (docs/model.md §4): the tables the kernel integrates over,
and the shape's own force law for the decoupled estimates and the checks.

Every bow is a front surface seen from ahead, a graph over A's (y, z) plane::

    x_front(y, z) = x_ref − F(y, z),   F >= 0 the axial depth behind the bow's foremost point x_ref

(A's body frame: x forward, z up from the COG).  The columns of the contact integrator run along A's
x axis, so each meets the front once; a bulb's neck or anything else hidden behind the front from
ahead is never reached by the flat side and is not described.

- ``paraboloid``: F = (x_ref − x_tip) + c[(y/a)² + ((z − z_tip)/b)²] in closed form in the kernel.
- ``bulb_and_stem``: F = min(F_bulb, F_hull), the union of the paraboloid bulb and the hull above
  and behind it.  The hull's stem line is raked: x_stem(z) = x_s + (z − z_s)·tan(rake) above the
  stem foot z_s, below it the forefoot stands vertically behind the bulb, the knuckle between them
  rounded, x_stem = x_s + tan(rake)·ℓ·ln(1 + e^{(z − z_s)/ℓ}) with ℓ 5 % of the stem's height; its waterlines leave the stem at the
  entrance half-angle α, rounded at the stem: half-breadth y at the axial distance h behind the stem
  with h(y) = (sqrt(y² + ρ²) − ρ)/tan α (a hyperbola: radius of curvature ρ·tan α at the stem,
  asymptotically the wedge y = h·tan α), described out to the ship's half-breadth.  The bulb is
  described to its usable length, the hull to the half-breadth; beyond either the bow is not
  described and a contact there ends the case as ``bow_overrun``.
- ``waterlines``: a lines plan.  Each waterline's offsets (x, y) from its stem aft give x(y) by a
  cubic spline through the waterline mirrored about the centre plane (smooth at the stem, exact
  for a parabola); at each half-breadth the waterlines are joined by a cubic spline in z.  Offsets
  that the part of the waterline ahead of them hides (the half-breadth falling again aft, a bulb's
  neck) are dropped: the front seen from ahead is their running maximum.  Described up to the last
  offset of each waterline and between the lowest and the highest waterline; beyond the last offset
  the spline's end polynomial continues the surface (so that the splines in z stay exact for a
  paraboloid), marked undescribed.

Table (both table shapes): F on a regular grid of nodes y_j = j·h_y (y >= 0; the bow is mirror
symmetric, F(−y, z) = F(y, z)), z_i = z_0 + i·h_z, node derivatives by central differences
(mirrored at y = 0), one bicubic Hermite patch per cell (C¹, exact for quadratics, so a paraboloid
is reproduced exactly), and a margin M >= 0 where the bow is described, interpolated bilinearly.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

#: bicubic Hermite basis: p(t, u) = [1 t t² t³]·A·K·Aᵀ·[1 u u² u³]ᵀ
_A = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [-3.0, 3.0, -2.0, -1.0], [2.0, -2.0, 1.0, 1.0]])
#: sample cells of the front for the force law and the first contact, per direction
FORCE_LAW_SAMPLES = 401
#: the knuckle where the raked stem leaves the vertical forefoot is rounded over this fraction of the
#: stem's height (x_stem = x_s + tan(rake)·ℓ·ln(1 + e^{(z − z_s)/ℓ}): within 1 % of the sharp line a
#: few ℓ away from the foot)
KNUCKLE_FRACTION = 0.05
#: default stem radius as a fraction of the ship's breadth (an estimate: bar and plate stems of
#: 80–150 m ships are rounded with some 0.2–0.5 m)
STEM_RADIUS_FRACTION = 0.02


@dataclass(frozen=True, eq=False)
class FrontTable:
    """A bow's front on a node grid (body frame): F[i, j] at y_j = j·hy, z_i = z0 + i·hz, and the
    described margin M[i, j] (axial metres, >= 0 where described).  ``tip`` is the bow's reference
    point (x, z) for the penetration path: the bulb tip, or the foremost point of the stem."""

    x_ref: float
    hy: float
    z0: float
    hz: float
    F: np.ndarray
    M: np.ndarray
    tip: tuple

    @property
    def ny(self) -> int:
        return self.F.shape[1]

    @property
    def nz(self) -> int:
        return self.F.shape[0]

    @property
    def y_max(self) -> float:
        return (self.ny - 1) * self.hy

    @property
    def z_max(self) -> float:
        return self.z0 + (self.nz - 1) * self.hz

    @functools.cached_property
    def derivatives(self):
        """Node derivatives (F_y, F_z, F_yz) by central differences, F mirrored about y = 0."""
        F = self.F
        ext = np.concatenate([F[:, 1:2], F], axis=1)                # F(−h_y) = F(h_y)
        Fy = np.empty_like(F)
        Fy[:, :-1] = (ext[:, 2:] - ext[:, :-2]) / (2 * self.hy)
        Fy[:, -1] = (3 * F[:, -1] - 4 * F[:, -2] + F[:, -3]) / (2 * self.hy)

        def dz(G):
            out = np.empty_like(G)
            out[1:-1] = (G[2:] - G[:-2]) / (2 * self.hz)
            out[0] = (-3 * G[0] + 4 * G[1] - G[2]) / (2 * self.hz)
            out[-1] = (3 * G[-1] - 4 * G[-2] + G[-3]) / (2 * self.hz)
            return out

        return Fy, dz(F), dz(Fy)

    @functools.cached_property
    def coefficients(self) -> np.ndarray:
        """(nz − 1, ny − 1, 4, 4): a[p, q] of t^p u^q, t = (y − y_j)/h_y, u = (z − z_i)/h_z."""
        F, (Fy, Fz, Fyz) = self.F, self.derivatives
        hy, hz = self.hy, self.hz
        K = np.empty((self.nz - 1, self.ny - 1, 4, 4))
        for (a, b), (di, dj) in {(0, 0): (0, 0), (1, 0): (0, 1), (0, 1): (1, 0), (1, 1): (1, 1)}.items():
            s_i = slice(di, di + self.nz - 1)
            s_j = slice(dj, dj + self.ny - 1)
            K[:, :, a, b] = F[s_i, s_j]
            K[:, :, a, 2 + b] = Fz[s_i, s_j] * hz
            K[:, :, 2 + a, b] = Fy[s_i, s_j] * hy
            K[:, :, 2 + a, 2 + b] = Fyz[s_i, s_j] * hy * hz
        return np.einsum("pa,ijab,qb->ijpq", _A, K, _A)

    def evaluate(self, y, z):
        """(F, F_y, F_z, F_yy, F_yz, F_zz) at body (y, z) (arrays), the patches extrapolated outside."""
        y, z = np.broadcast_arrays(np.asarray(y, float), np.asarray(z, float))
        sg = np.where(y < 0.0, -1.0, 1.0)
        ty, uz = np.abs(y) / self.hy, (z - self.z0) / self.hz
        j = np.clip(np.floor(ty).astype(int), 0, self.ny - 2)
        i = np.clip(np.floor(uz).astype(int), 0, self.nz - 2)
        t, u = ty - j, uz - i
        a = self.coefficients[i, j]
        P = np.arange(4)
        tp, up = t[..., None] ** P, u[..., None] ** P
        dtp = np.concatenate([np.zeros_like(t)[..., None], tp[..., :3] * P[1:]], -1)
        dup = np.concatenate([np.zeros_like(u)[..., None], up[..., :3] * P[1:]], -1)
        d2tp = np.concatenate([np.zeros(t.shape + (2,)), tp[..., :2] * (P[2:] * (P[2:] - 1))], -1)
        d2up = np.concatenate([np.zeros(u.shape + (2,)), up[..., :2] * (P[2:] * (P[2:] - 1))], -1)

        def form(bt, bu):
            return np.einsum("...p,...pq,...q->...", bt, a, bu)

        hy, hz = self.hy, self.hz
        return (form(tp, up), sg * form(dtp, up) / hy, form(tp, dup) / hz, form(d2tp, up) / hy ** 2,
                sg * form(dtp, dup) / (hy * hz), form(tp, d2up) / hz ** 2)

    def margin(self, y, z):
        """Described margin (bilinear in the node values); < 0 where the bow is not described."""
        y, z = np.broadcast_arrays(np.abs(np.asarray(y, float)), np.asarray(z, float))
        ty, uz = y / self.hy, (z - self.z0) / self.hz
        j = np.clip(np.floor(ty).astype(int), 0, self.ny - 2)
        i = np.clip(np.floor(uz).astype(int), 0, self.nz - 2)
        t, u = ty - j, uz - i
        M = self.M
        return ((1 - t) * (1 - u) * M[i, j] + t * (1 - u) * M[i, j + 1] + (1 - t) * u * M[i + 1, j]
                + t * u * M[i + 1, j + 1])

    @functools.cached_property
    def cell_min(self) -> np.ndarray:
        """(nz − 1, ny − 1): a lower bound of F over each cell's patch — its least Bernstein coefficient
        (:func:`_bernstein`: no value of the patch is below it, and it is the corner value where a
        corner is the least): no point of the cell lies further forward."""
        return _bernstein(self.coefficients).min(axis=(-1, -2))

    @functools.cached_property
    def slope_max(self) -> float:
        Fy, Fz, _ = self.derivatives
        return float(np.sqrt(Fy ** 2 + Fz ** 2).max())

    @functools.cached_property
    def bilinear_deviation(self) -> float:
        """A bound [m] of |F − F̄| over every cell, F̄ the bilinear interpolant of the cell's corner
        values: the largest Bernstein coefficient of the difference (bicubic in the cell's (t, u); the
        Bernstein polynomials are nonnegative and sum to one, so no value exceeds the largest
        coefficient).  How far a point of the front between a cell's corners can lie from their
        interpolation, which the kernel's footprint scan adds to the corners' box."""
        a = self.coefficients                                       # (nz − 1, ny − 1, 4, 4), a[p, q] t^p u^q
        p00, p10, p01, p11 = a[..., 0, 0], a[..., :, 0].sum(-1), a[..., 0, :].sum(-1), a.sum((-1, -2))
        d = a.copy()
        d[..., 0, 0] -= p00
        d[..., 1, 0] -= p10 - p00
        d[..., 0, 1] -= p01 - p00
        d[..., 1, 1] -= p11 - p10 - p01 + p00
        return float(np.abs(_bernstein(d)).max())


#: power basis t^p (p = 0…3) to the cubic Bernstein basis on [0, 1]: b_r = Σ_p C(r, p)/C(3, p)·a_p
_TO_BERNSTEIN = np.array([[math.comb(r, p) / math.comb(3, p) if p <= r else 0.0 for p in range(4)] for r in range(4)])


def _bernstein(a: np.ndarray) -> np.ndarray:
    """The bicubic Bernstein coefficients (…, 4, 4) of patches given by their power coefficients a[…, p, q]
    of t^p u^q on the unit cell: the Bernstein polynomials are nonnegative and sum to one, so every
    value of a patch lies between its least and its largest coefficient."""
    return np.einsum("kp,...pq,lq->...kl", _TO_BERNSTEIN, a, _TO_BERNSTEIN)


# ----------------------------------------------------------------------------- the shapes
def _node_counts(extent_y: float, extent_z: float, h_y: float, h_z: float) -> tuple[int, int]:
    ny = int(min(max(math.ceil(extent_y / h_y), 24), 160)) + 1
    nz = int(min(max(math.ceil(extent_z / h_z), 24), 160)) + 1
    return ny, nz


def _stem(ship) -> tuple[float, float, float]:
    """(ρ, tan α, ℓ) of a ``bulb_and_stem`` bow: the stem's radius, its waterlines' entrance slope
    (from ``entrance_angle`` or through ``stem_half_breadth``) and the knuckle's rounding length."""
    bow = ship.bow
    rho = bow.stem_radius if bow.stem_radius is not None else STEM_RADIUS_FRACTION * ship.breadth
    if bow.entrance_angle is not None:
        ta = math.tan(math.radians(bow.entrance_angle))
    else:
        dist, hb = bow.stem_half_breadth
        ta = (math.hypot(hb, rho) - rho) / dist
    return rho, ta, KNUCKLE_FRACTION * max(ship.depth - bow.stem_foot[1], 1e-3)


def bulb_and_stem_closed_form(ship):
    """(F(y, z), M(y, z), x_ref, tip) of a ``bulb_and_stem`` bow, vectorised, body frame: the closed
    form the table samples (the module docstring)."""
    bow = ship.bow
    a, b, c, blen = bow.a, bow.b, bow.c, bow.length
    xt, zt = bow.tip[0], ship.z_body(bow.tip[1])
    xs, zs = bow.stem_foot[0], ship.z_body(bow.stem_foot[1])
    tr = math.tan(math.radians(bow.stem_rake))
    rho, ta, knuckle = _stem(ship)
    h_end = (math.hypot(0.5 * ship.breadth, rho) - rho) / ta
    z_deck = ship.z_body(ship.depth)

    def x_stem(z):
        t = (np.asarray(z, float) - zs) / knuckle
        return xs + tr * knuckle * np.logaddexp(0.0, t)            # ℓ·ln(1 + e^{(z − z_s)/ℓ})

    x_ref = max(xt, float(x_stem(z_deck)))

    def F_M(y, z):
        y, z = np.asarray(y, float), np.asarray(z, float)
        fb = (x_ref - xt) + c * ((y / a) ** 2 + ((z - zt) / b) ** 2)
        h = (np.sqrt(y * y + rho * rho) - rho) / ta
        fh = x_ref - x_stem(z) + h
        bulb = fb < fh
        return np.where(bulb, fb, fh), np.where(bulb, (x_ref - xt + blen) - fb, h_end - h)

    return F_M, x_ref, (xt, zt)


def _bulb_and_stem_table(ship) -> FrontTable:
    bow = ship.bow
    F_M, x_ref, tip = bulb_and_stem_closed_form(ship)
    rr = math.sqrt(bow.length / bow.c)
    rho, ta, knuckle = _stem(ship)
    y_max = 1.05 * max(0.5 * ship.breadth, bow.a * rr)
    z_lo, z_hi = ship.z_body(0.0), ship.z_body(ship.depth)
    # nodes resolve the bulb (8 across its half-width and half-height), the stem's nose (radius of
    # curvature ρ·tan α) and the knuckle
    ny, nz = _node_counts(y_max, z_hi - z_lo, min(bow.a * rr / 8, 0.5 * rho * ta), min(bow.b * rr / 8, knuckle))
    y = np.linspace(0.0, y_max, ny)
    z = np.linspace(z_lo, z_hi, nz)
    F, M = F_M(y[None, :], z[:, None])
    return FrontTable(x_ref=x_ref, hy=y[1], z0=z_lo, hz=z[1] - z[0], F=F, M=M, tip=tip)


def _spline(x, y):
    from scipy.interpolate import CubicSpline

    if len(x) == 2:
        return lambda v, nu=0: (np.interp(v, x, y) if nu == 0 else np.full_like(np.asarray(v, float),
                                                                                  (y[1] - y[0]) / (x[1] - x[0])))
    return CubicSpline(x, y)


def visible_offsets(offsets) -> tuple[np.ndarray, np.ndarray]:
    """A waterline's (x, y) offsets as seen from ahead: the running maximum of the half-breadth from
    the stem aft, keeping the foremost offset of each new half-breadth (hidden ones dropped)."""
    xs, ys = [offsets[0][0]], [0.0]
    for x, y in offsets[1:]:
        if y > ys[-1]:
            xs.append(x)
            ys.append(y)
    return np.array(xs), np.array(ys)


def _waterline_table(ship) -> FrontTable:
    wls = ship.bow.waterlines
    lines = [visible_offsets(w.offsets) for w in wls]
    x_ref = max(x[0] for x, _ in lines)
    y_max = 1.25 * max(y[-1] for _, y in lines)       # beyond the widest offset: extrapolated, not described
    zk = np.array([ship.z_body(w.z) for w in wls])
    n_off = max(len(x) for x, _ in lines)
    ny, nz = _node_counts(y_max, zk[-1] - zk[0], y_max / max(4 * n_off, 24), (zk[-1] - zk[0]) / max(4 * len(zk), 24))
    yn = np.linspace(0.0, y_max, ny)
    Fk = np.empty((len(zk), ny))
    Mk = np.empty((len(zk), ny))
    for k, (x, y) in enumerate(lines):
        if len(y) >= 3:          # x(y) through the waterline mirrored about the centre plane
            sp = _spline(np.concatenate([-y[:0:-1], y]), np.concatenate([x[:0:-1], x]))
        else:
            sp = _spline(y, x)
        xv = sp(yn)                  # beyond the last offset: the end polynomial (not described)
        Fk[k] = x_ref - xv
        Mk[k] = xv - x[-1]
    zn = np.linspace(zk[0], zk[-1], nz)
    F = np.empty((nz, ny))
    M = np.empty((nz, ny))
    for j in range(ny):
        F[:, j] = _spline(zk, Fk[:, j])(zn)
        M[:, j] = np.interp(zn, zk, Mk[:, j])
    i0 = int(np.argmin(F[:, 0]))
    return FrontTable(x_ref=x_ref, hy=yn[1], z0=zk[0], hz=zn[1] - zn[0], F=F, M=M, tip=(x_ref - F[i0, 0], zn[i0]))


@functools.lru_cache(maxsize=64)
def front_table(ship) -> FrontTable:
    """The front table of a ship's ``bulb_and_stem`` or ``waterlines`` bow (memoised per ship)."""
    shape = ship.bow.shape
    if shape == "bulb_and_stem":
        return _bulb_and_stem_table(ship)
    if shape == "waterlines":
        return _waterline_table(ship)
    raise ValueError(f"no front table for shape {shape!r}")


# ----------------------------------------------------------------------------- the force law
@dataclass(frozen=True)
class Sample:
    """The front sampled at the centres of a regular grid of cells over its (y, z) domain."""

    y: np.ndarray          # (nz, ny) cell centres
    z: np.ndarray
    F: np.ndarray
    Fy: np.ndarray
    Fz: np.ndarray
    described: np.ndarray
    hy: float
    hz: float


@functools.lru_cache(maxsize=64)
def _sample(ship) -> Sample:
    tab = front_table(ship)
    n = FORCE_LAW_SAMPLES
    hy, hz = 2.0 * tab.y_max / n, (tab.z_max - tab.z0) / n
    ys = -tab.y_max + hy * (np.arange(n) + 0.5)
    zs = tab.z0 + hz * (np.arange(n) + 0.5)
    Y, Z = np.meshgrid(ys, zs)
    F, Fy, Fz, *_ = tab.evaluate(Y, Z)
    return Sample(y=Y, z=Z, F=F, Fy=Fy, Fz=Fz, described=tab.margin(Y, Z) >= 0.0, hy=hy, hz=hz)


def _phi(s: Sample, x_ref: float, beta: float) -> np.ndarray:
    """Depth along the side's inward normal n = (sin β, −cos β, 0) (A frame at t = 0), up to a constant."""
    return math.sin(beta) * (x_ref - s.F) - math.cos(beta) * s.y


@functools.lru_cache(maxsize=4096)
def first_contact(ship, angle_deg: float) -> tuple[float, float, float, bool]:
    """(x, y, z) in A's body frame of the front point that touches a side at angle β first, and
    whether that point is beyond the described bow (the case would be ``glancing_angle``); memoised
    per ship and angle (packing, the force law and Zhang's impact all ask for it)."""
    tab, s = front_table(ship), _sample(ship)
    beta = math.radians(angle_deg)
    y0, z0, phi0 = _best_point(tab, s, beta)
    y, z = y0, z0
    # refine on the smooth surface: maximise sin β (x_ref − F) − cos β y (Newton, few steps)
    sb, cb = math.sin(beta), math.cos(beta)
    for _ in range(6):
        F, Fy, Fz, Fyy, Fyz, Fzz = (float(v) for v in tab.evaluate(y, z))
        g = np.array([-sb * Fy - cb, -sb * Fz])
        H = -sb * np.array([[Fyy, Fyz], [Fyz, Fzz]])
        if np.linalg.det(H) <= 0 or H[0, 0] >= 0:
            break
        step = -np.linalg.solve(H, g)
        if not np.all(np.isfinite(step)) or np.hypot(*step) > 2 * max(s.hy, s.hz):
            break
        y, z = float(np.clip(y + step[0], -tab.y_max, tab.y_max)), float(np.clip(z + step[1], tab.z0, tab.z_max))
    F = float(tab.evaluate(y, z)[0])
    if math.sin(beta) * (tab.x_ref - F) - math.cos(beta) * y < phi0:      # the refinement left the top
        y, z = y0, z0
        F = float(tab.evaluate(y, z)[0])
    return tab.x_ref - F, y, z, bool(tab.margin(y, z) < 0.0)


def _best_point(tab: FrontTable, s: Sample, beta: float) -> tuple[float, float, float]:
    """(y, z, φ) of the deepest of the sample centres and the table's nodes (which include the
    domain's edges, where a raked stem's top or a bulb's lowest line may lie foremost)."""
    phi = _phi(s, tab.x_ref, beta)
    k = np.unravel_index(int(np.argmax(phi)), phi.shape)
    best = (float(s.y[k]), float(s.z[k]), float(phi[k]))
    yn = np.arange(tab.ny) * tab.hy
    zn = tab.z0 + np.arange(tab.nz) * tab.hz
    for sgn in (1.0, -1.0):
        pn = math.sin(beta) * (tab.x_ref - tab.F) - math.cos(beta) * sgn * yn[None, :]
        i, j = np.unravel_index(int(np.argmax(pn)), pn.shape)
        if pn[i, j] > best[2]:
            best = (sgn * float(yn[j]), float(zn[i]), float(pn[i, j]))
    return best


def _ramp_integral(x, width):
    """∫ clamp(½ + x/width, 0, 1) dx from −∞: 0, (x + w/2)²/(2w), then x."""
    return np.where(x <= -0.5 * width, 0.0, np.where(x >= 0.5 * width, x, (x + 0.5 * width) ** 2 / (2 * width)))


@dataclass(frozen=True)
class ForceLaw:
    """σ_c-free force law of a bow pressed into a side at angle β along the side's normal (A frame at
    t = 0, no rotation): at normal depth δ below the first contact the side plane's cut through the
    described bow has the area A(δ) (on the side plane), so the normal force is σ_c·A(δ) and the work
    σ_c·W(δ), W = ∫A dδ.  Each sample cell counts with the part of it that is deeper than δ (its depth
    taken linear over the cell, as the contact integrator's coverage), so A and W are smooth in δ."""

    depth: np.ndarray       # depth of each described sample cell's centre below the first contact [m]
    spread: np.ndarray      # the depth range over that cell [m]
    weight: float           # side-plane area of one sample cell [m²]
    described_depth: float  # the depth at which the cut first reaches an undescribed part [m]
    rows: tuple             # (depth over all cells (nz, ny), described mask, y, z, h_y) for the extents
    beta: float

    def area(self, delta):
        x = np.asarray(delta, float)[..., None] - self.depth
        return self.weight * np.clip(0.5 + x / self.spread, 0.0, 1.0).sum(axis=-1)

    def work(self, delta):
        x = np.asarray(delta, float)[..., None] - self.depth
        return self.weight * _ramp_integral(x, self.spread).sum(axis=-1)

    def depth_for(self, work: float) -> float:
        """δ with W(δ) = work (the decoupled penetration for the normal energy / σ_c), by bisection."""
        if work <= 0.0:
            return 0.0
        lo, hi = 0.0, max(float(self.depth.max()), 1e-9)
        while self.work(hi) < work:
            hi *= 2.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self.work(mid) < work else (lo, mid)
        return 0.5 * (lo + hi)

    def extent(self, delta: float) -> tuple[float, float]:
        """(damage length along the side, vertical extent) of the cut at depth δ [m]: the outermost
        crossings of the depth δ along the rows and columns of the sample, interpolated linearly
        between the last cell inside and the first outside."""
        d, desc, y, z, hy = self.rows
        inside = (d <= delta) & desc
        if not inside.any():
            return 0.0, 0.0
        hz = float(z[1, 0] - z[0, 0])

        def edges(axis, coord, h):
            lo, hi = math.inf, -math.inf
            for shift in (-1, 1):                   # neighbour towards lower / higher coordinate
                nb = np.roll(d, -shift, axis=axis)
                nb_in = np.roll(inside, -shift, axis=axis)
                border = np.zeros_like(inside)
                if axis == 0:
                    border[(0 if shift < 0 else -1), :] = True
                else:
                    border[:, (0 if shift < 0 else -1)] = True
                edge = inside & ~nb_in & ~border
                frac = np.clip((delta - d[edge]) / np.maximum(nb[edge] - d[edge], 1e-300), 0.0, 1.0)
                pos = np.concatenate([coord[edge] + shift * h * frac, coord[inside & border] + shift * 0.5 * h])
                if pos.size:
                    lo, hi = min(lo, float(pos.min())), max(hi, float(pos.max()))
            return lo, hi

        ylo, yhi = edges(1, y, hy)
        zlo, zhi = edges(0, z, hz)
        return (yhi - ylo) / math.sin(self.beta), zhi - zlo


@functools.lru_cache(maxsize=512)
def force_law(ship, angle_deg: float) -> ForceLaw:
    tab, s = front_table(ship), _sample(ship)
    beta = math.radians(angle_deg)
    sb, cb = math.sin(beta), math.cos(beta)
    phi = _phi(s, tab.x_ref, beta)
    fx, fy, _, _ = first_contact(ship, angle_deg)
    d = (sb * fx - cb * fy) - phi                           # below the true first contact, not a sample's
    spread = np.abs(-sb * s.Fy - cb) * s.hy + np.abs(sb * s.Fz) * s.hz
    undesc = d[~s.described]
    return ForceLaw(depth=d[s.described], spread=np.maximum(spread[s.described], 1e-12),
                    weight=s.hy * s.hz / sb, described_depth=float(undesc.min()) if len(undesc) else math.inf,
                    rows=(d, s.described, s.y, s.z, s.hy), beta=beta)


def stiffness(ship, angle_deg: float) -> float:
    """Largest slope dA/dδ [m] of the cut area over the described depth (times σ_c: the stiffest the
    contact gets), from secants over 2 % of the described depth."""
    law = force_law(ship, angle_deg)
    top = min(law.described_depth, float(law.depth.max()))
    if top <= 1e-6 * float(law.depth.max()):          # glancing: the first contact is not described
        top = float(law.depth.max())
    dd = np.linspace(0.0, top, 51)
    a = law.area(dd)
    k = float(max(np.max(np.diff(a) / np.diff(dd)), a[-1] / max(top, 1e-12)))
    if not k > 0.0 and angle_deg != 90.0:      # nothing described in reach (glancing): not integrated
        return stiffness(ship, 90.0)
    return k


def glancing_angle(ship) -> float:
    """Smallest β [deg] (and 180° − β the largest) at which the first contact is on the described bow."""
    if ship.bow.shape == "paraboloid":
        return ship.bow.glancing_angle
    lo, hi = 0.5, 90.0
    if first_contact(ship, lo)[3] is False:
        return lo
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if first_contact(ship, mid)[3]:
            lo = mid
        else:
            hi = mid
    return hi


# ----------------------------------------------------------------------------- packing
def block_reduce(a: np.ndarray, size: int, reduce) -> np.ndarray:
    """``reduce`` (np.minimum or np.maximum) of ``a`` over blocks of size × size, the last ones
    partial: shape (⌈rows/size⌉, ⌈columns/size⌉)."""
    rows = reduce.reduceat(a, np.arange(0, a.shape[0], size), axis=0)
    return reduce.reduceat(rows, np.arange(0, a.shape[1], size), axis=1)


def table_rows(tab: FrontTable) -> np.ndarray:
    """The flat float64 block the kernel reads (layout BT_*): header, cell coefficients, node F, node M,
    the cells' lower bounds of F, then the blocks' bounds (least and largest node F of each node
    block, least cell bound of each cell block) that let the kernel's scans skip whole blocks."""
    from .kernels import layout as L

    head = np.zeros(L.BT_HEAD)
    head[L.BT_NY], head[L.BT_NZ] = tab.ny, tab.nz
    head[L.BT_HY], head[L.BT_Z0], head[L.BT_HZ] = tab.hy, tab.z0, tab.hz
    head[L.BT_XREF] = tab.x_ref
    head[L.BT_DEV] = tab.bilinear_deviation
    blocks = [block_reduce(tab.F, L.BT_BLOCK, np.minimum), block_reduce(tab.F, L.BT_BLOCK, np.maximum),
              block_reduce(tab.cell_min, L.BT_BLOCK, np.minimum)]
    return np.concatenate([head, tab.coefficients.ravel(), tab.F.ravel(), tab.M.ravel(), tab.cell_min.ravel()]
                          + [b.ravel() for b in blocks])
