"""Ships and their parts: bow, side, tanks, hull girder (SI units, frozen, validated).

Body frame of a ship (docs/model.md §1): origin at the centre of gravity, x forward, y to port,
z up.  Positions in the scenario file are given as a user measures them (x forward of the COG,
z above the keel) and converted here by the helper properties.
"""
from __future__ import annotations

import dataclasses
import math

from ..errors import ScenarioError
from ._fields import MODEL, check, closed, fld, keyfield, nonneg, one_of, positive, Rule
from .side import Side

#: Default constant-radiation coefficients (surge, sway, heave as fractions of mass; roll, pitch,
#: yaw as fractions of the inertia), the usual values of the decoupled literature (docs/references.md).
DEFAULT_ADDED_MASS = (0.05, 0.85, 1.0, 0.2, 1.0, 0.21)


#: the bow shapes and the keys each one needs (besides ``shape``); the others must be absent
BOW_KEYS = {
    "paraboloid": ("a", "b", "c", "length", "tip"),
    "bulb_and_stem": ("a", "b", "c", "length", "tip", "stem_foot", "stem_rake", "entrance_angle|stem_half_breadth"),
    "waterlines": ("waterlines",),
}
_BOW_OPTIONAL = {"bulb_and_stem": ("stem_radius",)}


def _angle(lo: float, hi: float, doc: str):
    return fld(None, kind=float, unit="deg", rule=Rule(lambda v: lo <= v < hi, f"must be in [{lo:g}, {hi:g})"),
               optional=True, doc=doc)


@MODEL
class Waterline:
    """One waterline of a lines plan: its height and its half-breadths from the stem aft."""

    key: str = keyfield("striking.bow.waterlines.0")
    z: float = fld(kind=float, unit="m", doc="height above the keel")
    offsets: tuple = fld(kind="table", length=2, unit="m, m",
                         doc="[x forward of the COG, half-breadth] from the stem (half-breadth 0) aft")

    def __post_init__(self):
        check(self)
        rows, k = self.offsets, f"{self.key}.offsets"
        if len(rows) < 3:
            raise ScenarioError(k, "a waterline needs at least 3 offsets (the stem and two aft of it)", len(rows),
                                ">= 3 rows [x, half_breadth]")
        if rows[0][1] != 0.0:
            raise ScenarioError(f"{k}[0]", "the waterline must start at the stem with half-breadth 0 (the bow does "
                                "not close)", list(rows[0]), "[x_stem, 0.0]")
        for i in range(1, len(rows)):
            if rows[i][0] >= rows[i - 1][0]:
                raise ScenarioError(f"{k}[{i}]", "offsets must run from the stem aft, x decreasing (the waterline "
                                    "turns back on itself)", list(rows[i]), f"x < {rows[i - 1][0]:g} m")
            if rows[i][1] < 0.0:
                raise ScenarioError(f"{k}[{i}]", "half-breadth must be >= 0", list(rows[i]), ">= 0 m")
        if max(r[1] for r in rows) <= 0.0:
            raise ScenarioError(k, "the waterline has no breadth", None, "some half-breadth > 0")


def build_waterlines(value, key: str):
    from ._fields import from_mapping

    if not isinstance(value, list) or not value:
        raise ScenarioError(key, "must be an array of tables", value, "[[" + key + "]] entries with z and offsets")
    return tuple(from_mapping(Waterline, v, f"{key}.{i}") for i, v in enumerate(value))


@MODEL
class Bow:
    """Rigid bow of the striking ship (docs/model.md §4): its front surface, one of three shapes.

    - ``paraboloid``: the bulb x = x_tip − c·[(y/a)² + ((z − z_tip)/b)²], usable to the axial depth
      ``length`` behind the tip; ``tip`` = (x forward of the COG, z above the keel) [m].
    - ``bulb_and_stem``: that bulb plus the hull above and behind it: a stem raked ``stem_rake``
      degrees from the vertical (its top forward) from ``stem_foot`` (x, z) up to the deck, with
      waterlines of entrance half-angle ``entrance_angle`` (or reaching the half-breadth
      ``stem_half_breadth[1]`` at ``stem_half_breadth[0]`` behind the stem), rounded at the stem
      with the radius ``stem_radius`` (default 2 % of the breadth), out to the ship's half-breadth.
    - ``waterlines``: a lines plan, ``[[striking.bow.waterlines]]`` tables of a height ``z`` and its
      ``offsets`` [x, half-breadth] from the stem aft (``collsim.bows``).
    """

    key: str = keyfield("striking.bow")
    shape: str = fld("paraboloid", kind=str, rule=one_of(*BOW_KEYS))
    a: float | None = fld(None, kind=float, unit="m", rule=positive(), optional=True, doc="bulb half-breadth parameter")
    b: float | None = fld(None, kind=float, unit="m", rule=positive(), optional=True, doc="bulb half-height parameter")
    c: float | None = fld(None, kind=float, unit="m", rule=positive(), optional=True,
                          doc="axial depth at which the bulb's section is a by b")
    length: float | None = fld(None, kind=float, unit="m", rule=positive(), optional=True,
                               doc="usable axial length of the bulb")
    tip: tuple | None = fld(None, kind=tuple, length=2, unit="m", optional=True,
                            doc="bulb tip x forward of COG, z above keel")
    stem_foot: tuple | None = fld(None, kind=tuple, length=2, unit="m", optional=True,
                                  doc="where the stem starts: x forward of COG, z above keel")
    stem_rake: float | None = _angle(0.0, 60.0, "stem rake from the vertical, its top forward")
    entrance_angle: float | None = fld(None, kind=float, unit="deg", optional=True,
                                       rule=Rule(lambda v: 0 < v < 80, "must be in (0, 80)"),
                                       doc="waterline entrance half-angle at the stem")
    stem_half_breadth: tuple | None = fld(None, kind=tuple, length=2, unit="m", rule=positive(), optional=True,
                                          doc="[distance behind the stem, half-breadth there] (instead of "
                                              "entrance_angle)")
    stem_radius: float | None = fld(None, kind=float, unit="m", rule=positive(), optional=True,
                                    doc="radius of the rounded stem (default 0.02 × breadth)")
    waterlines: tuple = dataclasses.field(default=(), metadata=dict(kind="nested"))

    def __post_init__(self):
        check(self)
        need = BOW_KEYS[self.shape]
        allowed = {n for alt in need for n in alt.split("|")} | set(_BOW_OPTIONAL.get(self.shape, ()))
        for alt in need:
            given = [n for n in alt.split("|") if getattr(self, n) not in (None, ())]
            if not given:
                raise ScenarioError(f"{self.key}.{alt.split('|')[0]}", f"missing required key for shape = "
                                    f"{self.shape!r}", None, " or ".join(alt.split("|")))
            if len(given) > 1:
                raise ScenarioError(f"{self.key}.{given[1]}", f"give one of {' or '.join(given)}, not both",
                                    getattr(self, given[1]))
        for f in dataclasses.fields(self):
            if f.name not in allowed and f.name not in ("key", "shape") and getattr(self, f.name) not in (None, ()):
                raise ScenarioError(f"{self.key}.{f.name}", f"not a key of shape = {self.shape!r}",
                                    getattr(self, f.name), "one of " + ", ".join(sorted(allowed)))
        if self.shape == "waterlines":
            zs = [w.z for w in self.waterlines]
            if len(zs) < 2:
                raise ScenarioError(f"{self.key}.waterlines", "at least 2 waterlines are needed", len(zs), ">= 2")
            for i in range(1, len(zs)):
                if zs[i] <= zs[i - 1]:
                    raise ScenarioError(f"{self.key}.waterlines.{i}.z", "waterline heights must increase",
                                        zs[i], f"> {zs[i - 1]:g} m")

    def mapping_fields(self) -> tuple[str, ...]:
        """The keys of this shape that are set: the canonical form (hashes, provenance) of a bow holds
        nothing of the other shapes."""
        return ("shape",) + tuple(f.name for f in dataclasses.fields(self)
                                  if f.name not in ("key", "shape") and getattr(self, f.name) not in (None, ()))

    @property
    def has_bulb(self) -> bool:
        return self.shape in ("paraboloid", "bulb_and_stem")

    @property
    def rim_radius(self) -> float:
        """Normalised radius sqrt(length/c) of the bulb's section at its usable length."""
        return math.sqrt(self.length / self.c)

    @property
    def glancing_angle(self) -> float:
        """Paraboloid: the smallest collision angle β [deg] (and 180° − β the largest) at which the
        bulb still meets the side with its front: below it the first contact lies on the rim of the
        usable bulb, |cot β| >= 2·sqrt(length·c)/a (``collsim.kernels.case.glancing``).  Other shapes
        depend on the ship too: ``collsim.bows.glancing_angle(ship)``."""
        return math.degrees(math.atan(self.a / (2.0 * math.sqrt(self.length * self.c))))


@MODEL
class Tank:
    """Rectangular tank, partially filled with water (used by the sloshing model)."""

    key: str = keyfield("tanks.0")
    center: tuple = fld(kind=tuple, length=3, unit="m", doc="x forward of COG, y to port, z above keel")
    size: tuple = fld(kind=tuple, length=3, unit="m", rule=positive(), doc="inner length, breadth, height")
    filling: float = fld(kind=float, rule=closed(0.0, 1.0), doc="water height / tank height")
    damping_ratio: float = fld(0.05, kind=float, rule=nonneg())
    modes: int = fld(3, kind=int, rule=Rule(lambda v: 1 <= v <= 10, "must be in [1, 10]"))

    def __post_init__(self):
        check(self)

    def water_mass(self, rho: float) -> float:
        l, b, h = self.size
        return rho * l * b * h * self.filling


@MODEL
class HullGirder:
    """First horizontal bending mode of the struck ship's hull girder."""

    key: str = keyfield("struck.hull_girder")
    flexural_rigidity: float = fld(kind=float, unit="N m2", rule=positive())
    damping_ratio: float = fld(0.02, kind=float, rule=nonneg())

    def __post_init__(self):
        check(self)


def _opt_pos(doc: str, unit: str = ""):
    return fld(None, kind=float, unit=unit, rule=positive(), optional=True, doc=doc)


@MODEL
class Ship:
    """One ship: main dimensions, mass properties, hull-form coefficients, parts.

    ``mass`` is the displacement including all liquids [kg]; ``kg`` the COG above the keel and
    ``lcg`` the COG forward of midship [m]; ``gyradius`` the roll, pitch, yaw radii of gyration
    about the COG [m].  Optional form coefficients are estimated when absent (``collsim.hydro``).
    """

    key: str = keyfield("striking")
    length: float = fld(kind=float, unit="m", rule=positive(), doc="waterline length")
    breadth: float = fld(kind=float, unit="m", rule=positive())
    depth: float = fld(kind=float, unit="m", rule=positive())
    draught: float = fld(kind=float, unit="m", rule=positive())
    mass: float = fld(kind=float, unit="kg", rule=positive())
    kg: float = fld(kind=float, unit="m", rule=positive(), doc="COG above keel")
    lcg: float = fld(0.0, kind=float, unit="m", doc="COG forward of midship")
    gyradius: tuple = fld(kind=tuple, length=3, unit="m", rule=positive())
    block_coefficient: float | None = fld(None, kind=float, rule=Rule(lambda v: 0.3 <= v <= 1.0, "must be in [0.3, 1]"),
                                          optional=True)
    midship_coefficient: float | None = fld(None, kind=float, rule=Rule(lambda v: 0.5 <= v <= 1.0, "must be in [0.5, 1]"),
                                            optional=True)
    waterplane_coefficient: float | None = fld(None, kind=float, rule=Rule(lambda v: 0.5 <= v <= 1.0, "must be in [0.5, 1]"),
                                               optional=True)
    wetted_surface: float | None = _opt_pos("wetted surface", "m2")
    gm_t: float | None = _opt_pos("transverse metacentric height", "m")
    gm_l: float | None = _opt_pos("longitudinal metacentric height", "m")
    drag_coefficient: float | None = _opt_pos("sectional cross-flow drag coefficient")
    added_mass: tuple = fld(DEFAULT_ADDED_MASS, kind=tuple, length=6, rule=nonneg())
    sections: tuple = fld((), kind="table", length=4, unit="m, m, m, –",
                          doc="optional hull sections for the radiation model, aft to forward: x forward of "
                              "midship, local waterline breadth, local draught, sectional area coefficient")
    bow: Bow | None = dataclasses.field(default=None, metadata=dict(kind="nested"))
    side: Side | None = dataclasses.field(default=None, metadata=dict(kind="nested"))
    hull_girder: HullGirder | None = dataclasses.field(default=None, metadata=dict(kind="nested"))
    tanks: tuple = dataclasses.field(default=(), metadata=dict(kind="nested"))

    def __post_init__(self):
        check(self)
        k = self.key
        if self.draught >= self.depth:
            raise ScenarioError(f"{k}.draught", "must be below the depth", self.draught, f"< depth = {self.depth:g} m")
        if self.kg >= self.depth:
            raise ScenarioError(f"{k}.kg", "COG must be below the depth (KG < D)", self.kg, f"< {self.depth:g} m")
        if abs(self.lcg) >= 0.25 * self.length:
            raise ScenarioError(f"{k}.lcg", "COG must lie within the middle half of the length", self.lcg,
                                f"|lcg| < {0.25 * self.length:g} m")
        for name, g, ref in (("roll", self.gyradius[0], self.breadth), ("pitch", self.gyradius[1], self.length),
                             ("yaw", self.gyradius[2], self.length)):
            if g > ref:
                raise ScenarioError(f"{k}.gyradius", f"{name} radius of gyration larger than the ship", self.gyradius,
                                    f"<= {ref:g} m")
        self._check_tanks()
        self._check_sections()
        if self.bow is not None:
            self._check_bow()

    def _check_bow(self):
        k, bow = self.key, self.bow
        x_fp, x_aft = 0.5 * self.length - self.lcg, -0.5 * self.length - self.lcg
        half = 0.5 * self.breadth * (1 + 1e-9)
        if bow.has_bulb:
            if bow.tip[0] <= x_fp:
                raise ScenarioError(f"{k}.bow.tip", "bulb tip inside the hull: its x must lie ahead of the bow "
                                    "(x_tip > L/2 − lcg, measured forward of the COG)", bow.tip, f"x > {x_fp:g} m")
            if not 0.0 < bow.tip[1] < self.depth:
                raise ScenarioError(f"{k}.bow.tip", "bulb tip height must lie between keel and deck", bow.tip,
                                    f"0 < z < {self.depth:g} m")
            if bow.length >= bow.tip[0] + 0.5 * self.length + self.lcg:
                raise ScenarioError(f"{k}.bow.length", "usable bulb length longer than the ship", bow.length)
        if bow.shape == "bulb_and_stem":
            xs, zs = bow.stem_foot
            if not 0.0 <= zs < self.depth:
                raise ScenarioError(f"{k}.bow.stem_foot", "the stem must start between keel and deck",
                                    bow.stem_foot, f"0 <= z < {self.depth:g} m")
            if not x_fp - 0.25 * self.length < xs <= bow.tip[0]:
                raise ScenarioError(f"{k}.bow.stem_foot", "the stem foot must lie behind the bulb tip and near the "
                                    "bow (within L/4 behind the forward end)", bow.stem_foot,
                                    f"{x_fp - 0.25 * self.length:g} m < x <= {bow.tip[0]:g} m")
            if bow.stem_half_breadth is not None and bow.stem_half_breadth[1] > half:
                raise ScenarioError(f"{k}.bow.stem_half_breadth", "half-breadth wider than the ship",
                                    bow.stem_half_breadth, f"half-breadth <= {0.5 * self.breadth:g} m")
            if bow.stem_radius is not None and bow.stem_radius >= 0.5 * self.breadth:
                raise ScenarioError(f"{k}.bow.stem_radius", "stem radius as wide as the ship", bow.stem_radius,
                                    f"< {0.5 * self.breadth:g} m")
        if bow.shape == "waterlines":
            for i, w in enumerate(bow.waterlines):
                wk = f"{k}.bow.waterlines.{i}"
                if not -0.5 * self.depth <= w.z <= 1.5 * self.depth:
                    raise ScenarioError(f"{wk}.z", "waterline far outside the hull's height (keel at 0, deck at "
                                        f"{self.depth:g} m)", w.z, f"{-0.5 * self.depth:g} <= z <= {1.5 * self.depth:g} m")
                for j, (x, y) in enumerate(w.offsets):
                    if y > half:
                        raise ScenarioError(f"{wk}.offsets[{j}]", "half-breadth wider than the ship", [x, y],
                                            f"<= {0.5 * self.breadth:g} m")
                    if x <= x_aft:
                        raise ScenarioError(f"{wk}.offsets[{j}]", "offset behind the ship's aft end", [x, y],
                                            f"x > {x_aft:g} m")
            stem = max(w.offsets[0][0] for w in bow.waterlines)
            if stem < x_fp - 0.1 * self.length:
                raise ScenarioError(f"{k}.bow.waterlines", "the bow lies behind the ship's forward end: no stem "
                                    "reaches within L/10 of it", stem, f"a stem x >= {x_fp - 0.1 * self.length:g} m")

    def _check_sections(self):
        """Sections (x, b, t, σ): at least 3, x increasing within ±L/2, 0 <= b <= B, 0 <= t <= T,
        σ in (0, 1], and some section with b·t > 0.  Non-conformal (b, t, σ) are clamped by the
        Lewis mapping (``collsim.hydro.lewis``), not rejected here."""
        rows = self.sections
        if not rows:
            return
        k = f"{self.key}.sections"
        allowed = "rows [x, breadth, draught, area_coefficient], x increasing"
        if len(rows) < 3:
            raise ScenarioError(k, "at least 3 sections are needed", len(rows), allowed)
        half, tol = 0.5 * self.length, 1e-9 * self.length
        for i, (x, b, t, sig) in enumerate(rows):
            rk = f"{k}[{i}]"
            if abs(x) > half + tol:
                raise ScenarioError(rk, "section x outside the hull (|x| > L/2, x forward of midship)", list(rows[i]),
                                    f"|x| <= {half:g} m")
            if i and x <= rows[i - 1][0]:
                raise ScenarioError(rk, "section x must increase from aft to forward", list(rows[i]),
                                    f"x > {rows[i - 1][0]:g} m")
            if not 0.0 <= b <= self.breadth * (1 + 1e-9):
                raise ScenarioError(rk, "local breadth must be in [0, breadth]", list(rows[i]),
                                    f"0 <= b <= {self.breadth:g} m")
            if not 0.0 <= t <= self.draught * (1 + 1e-9):
                raise ScenarioError(rk, "local draught must be in [0, draught]", list(rows[i]),
                                    f"0 <= t <= {self.draught:g} m")
            if not 0.0 < sig <= 1.0:
                raise ScenarioError(rk, "sectional area coefficient must be in (0, 1]", list(rows[i]), "0 < σ <= 1")
        if not any(b * t > 0 for _, b, t, _ in rows):
            raise ScenarioError(k, "no section has both breadth and draught", None, allowed)

    def section_volume(self) -> float | None:
        """Displaced volume of the given sections by the trapezoid rule [m³] (None without sections)."""
        if not self.sections:
            return None
        x = [r[0] for r in self.sections]
        a = [r[1] * r[2] * r[3] for r in self.sections]
        return sum(0.5 * (a[i] + a[i + 1]) * (x[i + 1] - x[i]) for i in range(len(x) - 1))

    def _check_tanks(self):
        k = self.key
        x_aft, x_fwd = -0.5 * self.length - self.lcg, 0.5 * self.length - self.lcg
        boxes = []
        for i, t in enumerate(self.tanks):
            (x, y, z), (l, b, h) = t.center, t.size
            tk = f"{k}.tanks.{i}"
            if x - l / 2 < x_aft or x + l / 2 > x_fwd:
                raise ScenarioError(f"{tk}.center", "tank outside the hull (longitudinally)", t.center,
                                    f"x ± l/2 within [{x_aft:g}, {x_fwd:g}] m forward of COG")
            if abs(y) + b / 2 > self.breadth / 2:
                raise ScenarioError(f"{tk}.center", "tank outside the hull (transversely)", t.center,
                                    f"|y| + b/2 <= {self.breadth / 2:g} m")
            if z - h / 2 < 0 or z + h / 2 > self.depth:
                raise ScenarioError(f"{tk}.center", "tank outside the hull (vertically)", t.center,
                                    f"z ± h/2 within [0, {self.depth:g}] m above keel")
            box = [(x - l / 2, x + l / 2), (y - b / 2, y + b / 2), (z - h / 2, z + h / 2)]
            for j, other in enumerate(boxes):
                if all(lo < o_hi - 1e-12 and o_lo < hi - 1e-12 for (lo, hi), (o_lo, o_hi) in zip(box, other)):
                    raise ScenarioError(f"{tk}.center", f"tank overlaps {k}.tanks.{j}", t.center)
            boxes.append(box)

    # ----- derived geometry (body frame: origin at COG, z up) -----
    def z_body(self, z_keel: float) -> float:
        """Body-frame z of a height measured above the keel."""
        return z_keel - self.kg


def build_tanks(value, key: str):
    from ._fields import from_mapping

    if not isinstance(value, list):
        raise ScenarioError(key, "must be an array of tables", value, "[[" + key + "]] entries")
    return tuple(from_mapping(Tank, v, f"{key}.{i}") for i, v in enumerate(value))
