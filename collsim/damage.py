"""Damage statistics of a sweep, next to the casualty statistics behind SOLAS and MARPOL.

A probabilistic damage study runs a fleet of collisions (a Monte Carlo sweep over angle, location,
speed and ships) and compares the distribution of the damage it produces with the statistics the
rules were built from:

- **SOLAS II-1 Reg. 7-1 (2009)**: the density of the non-dimensional damage length J = l / L_s
  (L_s the struck ship's subdivision length, here its ``length``), piecewise linear with a knuckle at
  J_k, ending at J_m = min(10/33, 60 m / L_s) (ships up to 260 m; longer ones scaled), built so that
  F(J_k) = 11/12 (:func:`solas_coefficients`, :func:`solas_pdf`, :func:`solas_cdf`);
- **MARPOL Annex I (MEPC.110(49))**, tanker side damage: the densities of the longitudinal extent
  y = l / L and the transverse penetration z = t / B (:func:`marpol_length_pdf` … ,
  :func:`marpol_penetration_cdf` — the latter is MARPOL's PS_y).

:func:`damage_statistics` reads a sweep folder (or the frame of ``collsim.read_results``), makes each
case's damage non-dimensional with its own struck ship (a swept ``struck.length``, ``struck.breadth``,
``struck.depth`` per case, otherwise the base scenario's), and gives for each quantity the empirical
distribution with its Dvoretzky–Kiefer–Wolfowitz confidence band, the reference distribution (for a
fleet of different struck ships the mixture of their own SOLAS densities), their Kolmogorov–Smirnov
distance and p-value (``scipy.stats.kstest``), and the breach probabilities where the side model
has platings (:func:`collsim.statistics.breach_probability`).  ``collsim damage DIR [--plot DIR]``
prints it and draws the densities and exceedance curves.

The rules' statistics come from real casualties (a few hundred SOLAS damage cards; 52 tanker
collisions of 1980–1990 for MARPOL): a simulated fleet is compared with them, not fitted to them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import optimize, stats

from .errors import OutputError
from .statistics import PLATINGS, BreachProbability, breach_probability

# SOLAS II-1 Reg. 7-1 (2009), the damage-length density's constants
J_MAX = 10.0 / 33.0        # the largest non-dimensional damage length
J_KN = 5.0 / 33.0          # its knuckle
P_K = 11.0 / 12.0          # the probability of a damage length up to the knuckle
L_MAX = 60.0               # [m] the largest damage length
L_STAR = 260.0             # [m] the ship length beyond which the density is scaled


@dataclass(frozen=True)
class SolasCoefficients:
    """The SOLAS damage-length density f(J) = b11·J + b12 (J ≤ J_k), b21·J + b22 (J_k < J ≤ J_m)."""

    j_m: float
    j_k: float
    b11: float
    b12: float
    b21: float
    b22: float


def _solas_knuckle(length: float) -> tuple[float, float, float]:
    b0 = 2.0 * (P_K / J_KN - (1.0 - P_K) / (J_MAX - J_KN))
    j_m = min(J_MAX, L_MAX / length)
    j_k = 0.5 * j_m + (1.0 - math.sqrt(1.0 + (1.0 - 2.0 * P_K) * b0 * j_m + 0.25 * b0 * b0 * j_m * j_m)) / b0
    return j_m, j_k, b0


def solas_coefficients(length: float) -> SolasCoefficients:
    """SOLAS II-1 Reg. 7-1's damage-length density for a subdivision length ``length`` [m]."""
    if not length > 0.0:
        raise ValueError(f"the subdivision length must be > 0 m, not {length!r}")
    if length <= L_STAR:
        j_m, j_k, b12 = _solas_knuckle(length)
    else:
        j_ms, j_ks, _ = _solas_knuckle(L_STAR)
        j_m, j_k = j_ms * L_STAR / length, j_ks * L_STAR / length
        b12 = 2.0 * (P_K / j_k - (1.0 - P_K) / (j_m - j_k))
    b11 = 4.0 * (1.0 - P_K) / ((j_m - j_k) * j_k) - 2.0 * P_K / j_k ** 2
    b21 = -2.0 * (1.0 - P_K) / (j_m - j_k) ** 2
    return SolasCoefficients(j_m, j_k, b11, b12, b21, -b21 * j_m)


def solas_pdf(j, length: float):
    """SOLAS's density of the non-dimensional damage length J = l / L_s [1] for L_s = ``length``."""
    c = solas_coefficients(length)
    j = np.asarray(j, dtype=float)
    return np.where((j >= 0.0) & (j <= c.j_k), c.b11 * j + c.b12,
                    np.where((j > c.j_k) & (j <= c.j_m), c.b21 * j + c.b22, 0.0))


def solas_cdf(j, length: float):
    """The integral of :func:`solas_pdf` from 0 to J."""
    c = solas_coefficients(length)
    j = np.asarray(j, dtype=float)
    lo = np.clip(j, 0.0, c.j_k)
    hi = np.clip(j, c.j_k, c.j_m)
    return (0.5 * c.b11 * lo * lo + c.b12 * lo
            + 0.5 * c.b21 * (hi * hi - c.j_k ** 2) + c.b22 * (hi - c.j_k))


def _piecewise(x, edges, slopes, intercepts):
    x = np.asarray(x, dtype=float)
    out = np.zeros_like(x)
    for a, b, s, i in zip(edges[:-1], edges[1:], slopes, intercepts):
        inside = (x > a) & (x <= b) if a > 0.0 else (x >= a) & (x <= b)
        out = np.where(inside, s * x + i, out)
    return out


def _piecewise_cdf(x, edges, slopes, intercepts):
    x = np.asarray(x, dtype=float)
    acc = np.zeros_like(x)
    for a, b, s, i in zip(edges[:-1], edges[1:], slopes, intercepts):
        t = np.clip(x, a, b)
        acc = acc + 0.5 * s * (t * t - a * a) + i * (t - a)
    return acc


#: MARPOL Annex I (MEPC.110(49)) tanker side damage: the densities' pieces (edges, slopes, intercepts)
MARPOL_LENGTH = ((0.0, 0.1, 0.2, 0.3), (-84.5, -31.5, 0.0), (11.95, 6.65, 0.35))
MARPOL_PENETRATION = ((0.0, 0.05, 0.1, 0.3), (-399.2, -88.8, 0.0), (24.96, 9.44, 0.56))


def marpol_length_pdf(y):
    """MARPOL's density of the longitudinal extent y = l / L of a tanker's side damage [1]."""
    return _piecewise(y, *MARPOL_LENGTH)


def marpol_length_cdf(y):
    return _piecewise_cdf(y, *MARPOL_LENGTH)


def marpol_penetration_pdf(z):
    """MARPOL's density of the transverse penetration z = t / B of a tanker's side damage [1]."""
    return _piecewise(z, *MARPOL_PENETRATION)


def marpol_penetration_cdf(z):
    """MARPOL's PS_y: (24.96 − 199.6·z)·z to z = 0.05, 0.749 + (5 − 44.4(z − 0.05))(z − 0.05) to 0.1,
    0.888 + 0.56(z − 0.1) beyond, at most 1 — the integral of :func:`marpol_penetration_pdf`."""
    return _piecewise_cdf(z, *MARPOL_PENETRATION)


@dataclass(frozen=True)
class Reference:
    """A reference distribution of a non-dimensional damage quantity: its name, its cdf and pdf
    (vectorised) and the end of its support."""

    name: str
    cdf: object
    pdf: object
    end: float

    def mean(self) -> float:
        x = np.linspace(0.0, self.end, 8001)
        return float(np.trapezoid(1.0 - self.cdf(x), x))

    def quantile(self, q: float) -> float:
        return float(optimize.brentq(lambda x: float(self.cdf(np.array([x]))[0]) - q, 0.0, self.end, xtol=1e-12))


def solas_mixture(lengths) -> Reference:
    """SOLAS's damage-length distribution of a fleet of struck ships of these subdivision lengths [m]
    (one per case): the mixture of their own densities, each case weighted once."""
    vals, counts = np.unique(np.asarray(lengths, dtype=float), return_counts=True)
    w = counts / counts.sum()

    def cdf(j):
        j = np.asarray(j, dtype=float)
        return sum(wk * solas_cdf(j, lk) for lk, wk in zip(vals, w))

    def pdf(j):
        j = np.asarray(j, dtype=float)
        return sum(wk * solas_pdf(j, lk) for lk, wk in zip(vals, w))

    end = max(solas_coefficients(lk).j_m for lk in vals)
    span = f"L_s = {vals[0]:.4g} m" if len(vals) == 1 else f"L_s = {vals[0]:.4g} … {vals[-1]:.4g} m"
    return Reference(f"SOLAS II-1 Reg. 7-1 ({span})", cdf, pdf, end)


MARPOL_Y = Reference("MARPOL Annex I, tankers", marpol_length_cdf, marpol_length_pdf, 0.3)
MARPOL_Z = Reference("MARPOL Annex I, tankers", marpol_penetration_cdf, marpol_penetration_pdf, 0.3)


@dataclass(frozen=True)
class Comparison:
    """One damage quantity's sample against one reference distribution."""

    quantity: str           # e.g. "J = damage length / L"
    column: str             # short name: damage_length, penetration, vertical_extent
    values: np.ndarray      # the non-dimensional sample, sorted
    reference: Reference | None
    confidence: float

    @property
    def n(self) -> int:
        return int(self.values.size)

    @property
    def band(self) -> float:
        """Half-width of the DKW confidence band of the empirical cdf: sqrt(ln(2/α) / 2n)."""
        return math.sqrt(math.log(2.0 / (1.0 - self.confidence)) / (2.0 * self.n)) if self.n else math.nan

    def ks(self) -> tuple[float, float]:
        """Kolmogorov–Smirnov distance sup|F_n − F| to the reference and its p-value."""
        if self.reference is None or not self.n:
            return math.nan, math.nan
        r = stats.kstest(self.values, self.reference.cdf)
        return float(r.statistic), float(r.pvalue)

    def row(self) -> dict:
        d, p = self.ks()
        ref = self.reference
        v = self.values
        return {"quantity": self.quantity, "reference": ref.name if ref else "", "n": self.n,
                "mean": float(v.mean()) if self.n else math.nan,
                "reference_mean": ref.mean() if ref else math.nan,
                "median": float(np.median(v)) if self.n else math.nan,
                "reference_median": ref.quantile(0.5) if ref else math.nan,
                "q90": float(np.quantile(v, 0.9)) if self.n else math.nan,
                "reference_q90": ref.quantile(0.9) if ref else math.nan,
                "ks_distance": d, "ks_pvalue": p, "band": self.band}


@dataclass(frozen=True)
class DamageStatistics:
    """What :func:`damage_statistics` finds (``.text()`` prints it, ``.table()`` is a DataFrame,
    ``.plot(DIR)`` draws it)."""

    cases: int                              # cases in the dataset
    counted: int                            # cases whose damage enters the distributions
    excluded: dict                          # status → cases left out for it
    no_damage: int                          # counted statuses without damage (no contact, damage length 0)
    comparisons: tuple[Comparison, ...]
    breaches: tuple[BreachProbability, ...]
    method: str | None = None               # the sweep's method, if known
    statuses: tuple[str, ...] = ("ok",)
    notes: tuple[str, ...] = field(default=())

    def table(self) -> pd.DataFrame:
        return pd.DataFrame([c.row() for c in self.comparisons])

    def text(self) -> str:
        lines = [f"damage statistics of {self.counted} of {self.cases} cases (status {', '.join(self.statuses)}, "
                 f"damaged; the distributions are conditional on damage, as the rules' statistics are)"]
        left = [f"{k} {v}" for k, v in self.excluded.items()]
        if self.no_damage:
            left.append(f"no damage {self.no_damage}")
        if left:
            lines.append("left out: " + ", ".join(left))
        lines.extend(self.notes)
        head = (f"{'':24}{'n':>6}{'mean':>9}{'ref':>9}{'median':>9}{'ref':>9}{'q90':>9}{'ref':>9}"
                f"{'KS D':>8}{'p-value':>10}  reference")
        lines.append(head)
        for c in self.comparisons:
            r = c.row()
            cells = "".join(_cell(r[k], w, f) for k, w, f in (
                ("mean", 9, ".4f"), ("reference_mean", 9, ".4f"), ("median", 9, ".4f"),
                ("reference_median", 9, ".4f"), ("q90", 9, ".4f"), ("reference_q90", 9, ".4f"),
                ("ks_distance", 8, ".3f"), ("ks_pvalue", 10, ".3g")))
            lines.append(f"{c.quantity:24}{r['n']:6d}{cells}  {r['reference'] or '(no reference)'}")
        if self.comparisons and self.comparisons[0].n:
            lines.append(f"the empirical cdfs are within ±{self.comparisons[0].band:.3f} of the fleet's own "
                         f"({100 * self.comparisons[0].confidence:g} % DKW band)")
        lines.extend(b.text() for b in self.breaches if b.cases)
        return "\n".join(lines)

    def plot(self, out_dir: str | Path) -> list[Path]:
        from .plots import write_damage_plots

        return write_damage_plots(self, out_dir)


def _cell(v: float, width: int, fmt: str) -> str:
    return f"{'–':>{width}}" if not math.isfinite(v) else f"{v:{width}{fmt}}"


#: the struck ship's dimensions a damage is made non-dimensional with
DIMENSIONS = ("struck.length", "struck.breadth", "struck.depth")


def _base_dimensions(out_dir: Path, manifest: dict) -> dict:
    from .model import scenario_from_dict

    base = manifest.get("base")
    if base is None and manifest.get("sweep_file"):
        from .design import load_sweep

        try:
            base = load_sweep(manifest["sweep_file"]).base
        except Exception as exc:
            raise OutputError(f"{out_dir}: the manifest does not hold the base scenario and its sweep file "
                              f"{manifest['sweep_file']} cannot be read ({exc}); pass the struck ship's "
                              f"dimensions (API: damage_statistics(df, ship=...))") from None
    if base is None:
        raise OutputError(f"{out_dir}: the manifest holds no base scenario to take the struck ship's dimensions "
                          f"from; pass them (API: damage_statistics(df, ship=...))")
    s = scenario_from_dict(base).struck
    return {"struck.length": s.length, "struck.breadth": s.breadth, "struck.depth": s.depth}


def _dimensions(df: pd.DataFrame, base: dict) -> dict:
    out = {}
    for key in DIMENSIONS:
        out[key] = df[key].to_numpy(dtype=float) if key in df else np.full(len(df), float(base[key]))
    return out


def damage_statistics(source, *, ship=None, statuses=("ok",), confidence: float = 0.95) -> DamageStatistics:
    """The damage distributions of a sweep against SOLAS and MARPOL.

    ``source``: a sweep folder or the frame of ``collsim.read_results``. ``ship``: the struck ship's
    dimensions where the dataset does not say them — a Scenario, a Ship or a mapping with ``length``,
    ``breadth``, ``depth`` [m] (for a folder, the base scenario recorded by the sweep is used).
    ``statuses``: which cases count (default only ``ok``: a ``bow_overrun`` case's damage is a lower
    bound, a numerically failed one has none; the left-out cases are counted in the result).
    """
    method = None
    if isinstance(source, (str, Path)):
        from .runner import read_manifest, read_results

        out_dir = Path(source)
        df = read_results(out_dir)
        manifest = read_manifest(out_dir)
        method = manifest.get("method")
        base = _ship_dimensions(ship) if ship is not None else (
            {} if all(k in df for k in DIMENSIONS) else _base_dimensions(out_dir, manifest))
    else:
        df = source
        if ship is None and not all(k in df for k in DIMENSIONS):
            raise ValueError("the frame does not say the struck ship's dimensions: pass ship=")
        base = _ship_dimensions(ship) if ship is not None else {}
    return _statistics(df, base, tuple(statuses), confidence, method)


def _ship_dimensions(ship) -> dict:
    s = getattr(ship, "struck", ship)
    get = s.get if isinstance(s, dict) else (lambda k: getattr(s, k))
    return {f"struck.{k}": float(get(k)) for k in ("length", "breadth", "depth")}


def _statistics(df, base, statuses, confidence, method) -> DamageStatistics:
    counted = df[df.status.isin(statuses)]
    excluded = {k: int(v) for k, v in df.status[~df.status.isin(statuses)].value_counts().items()}
    damaged = counted[(counted.damage_length > 0.0) & (counted.max_penetration > 0.0)]
    dims = _dimensions(damaged, base)
    length, breadth, depth = (dims[k] for k in DIMENSIONS)
    j = np.sort(damaged.damage_length.to_numpy(dtype=float) / length)
    z = np.sort(damaged.max_penetration.to_numpy(dtype=float) / breadth)
    v = np.sort((damaged.damage_z_max - damaged.damage_z_min).to_numpy(dtype=float) / depth)
    comparisons = []
    if len(damaged):
        comparisons = [Comparison("J = damage length / L", "damage_length", j, solas_mixture(length), confidence),
                       Comparison("y = damage length / L", "damage_length", j, MARPOL_Y, confidence),
                       Comparison("z = penetration / B", "penetration", z, MARPOL_Z, confidence),
                       Comparison("vertical extent / D", "vertical_extent", v, None, confidence)]
    notes = []
    if method == "grid":
        notes.append("note: a grid sweep's cases are not a sample of a fleet — each grid point weighs the same")
    breaches = tuple(breach_probability(df[df.status.isin(statuses)].assign(status="ok"), p, confidence)
                     for p in PLATINGS)
    return DamageStatistics(len(df), len(damaged), excluded, len(counted) - len(damaged), tuple(comparisons),
                            breaches, method, statuses, tuple(notes))
