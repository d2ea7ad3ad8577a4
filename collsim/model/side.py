"""The struck ship's side: its model (homogeneous, layers, double hull) and the layers it resists with
(docs/model.md §4 "Side models").  SI units, frozen, validated like the rest of the scenario."""
from __future__ import annotations

import dataclasses
import math

from ..errors import ScenarioError
from ..kernels.layout import MAX_LAYERS, MEMBER_TYPES
from ._fields import MODEL, check, fld, keyfield, nonneg, one_of, positive, Rule


#: the side models and the keys each one needs (besides ``model`` and the common keys)
SIDE_KEYS = {"homogeneous": ("crushing_strength",), "layers": ("layers",), "double_hull": ("double_hull",)}
#: sublayers of a shell plating's membrane law (its pressure rising with the depth, in steps)
SHELL_SUBLAYERS = 6
#: mean crushing force of a folding web or stringer: F_m = C·(t/b)^0.67·σ0·t per unit length of the cut
#: (Pedersen & Zhang 1998; Zhang 1999)
FOLDING_C, FOLDING_EXP = 3.5, 0.67
#: Cowper–Symonds constants of mild steel: σ_d/σ0 = 1 + (ε̇/D)^(1/q)
COWPER_D, COWPER_Q = 40.4, 5.0


@dataclasses.dataclass(frozen=True)
class Structure:
    """What the kernel and the decoupled models need of a side: its layers (start, end depth [m],
    pressure, residual pressure [Pa], member type index, plating 0 / 1 / −1) and its platings' breach
    depths [m] (None: no such plating), and the positional members of a double hull (None otherwise):
    line forces q [N/m] of the web frames and the stringers, where one of each sits (x from midship,
    z above the keel [m]), their spacings [m], and the depth range [m] they fill."""

    layers: tuple
    breach_depths: tuple
    members: tuple | None = None

    @property
    def reference_pressure(self) -> float:
        return max(layer[2] for layer in self.layers)


@MODEL
class Layer:
    """One layer of a layered side: the depth range it fills (normal to the side, from the outer shell
    inward), its crushing pressure, and whether it is a plating that ruptures where it ends."""

    key: str = keyfield("struck.side.layers.0")
    depth: tuple = fld(kind=tuple, length=2, unit="m", rule=nonneg(),
                       doc="[from, to]: depth range below the undeformed side, normal to it")
    pressure: float = fld(kind=float, unit="Pa", rule=nonneg(), doc="crushing pressure of the layer's material")
    ruptures: bool = fld(False, kind=bool, doc="a plating that ruptures when the bow reaches its inner face "
                                              "(the first such layer is the outer shell, the second the inner hull)")
    residual_pressure: float | None = fld(None, kind=float, unit="Pa", rule=nonneg(), optional=True,
                                          doc="a rupturing layer's pressure once it has ruptured (default 0: a torn "
                                              "plate carries nothing)")
    member: str = fld("other", kind=str, rule=one_of(*MEMBER_TYPES),
                      doc="member type its energy is reported under")

    def __post_init__(self):
        check(self)
        if self.depth[1] <= self.depth[0]:
            raise ScenarioError(f"{self.key}.depth", "a layer must end deeper than it starts", list(self.depth),
                                f"[from, to] with to > {self.depth[0]:g} m")
        if self.residual_pressure is not None and not self.ruptures:
            raise ScenarioError(f"{self.key}.residual_pressure", "only a layer that ruptures has a residual pressure",
                                self.residual_pressure, "ruptures = true, or leave it out")


def build_layers(value, key: str):
    from ._fields import from_mapping

    if not isinstance(value, list) or not value:
        raise ScenarioError(key, "must be an array of tables", value, "[[" + key + "]] entries with depth and pressure")
    return tuple(from_mapping(Layer, v, f"{key}.{i}") for i, v in enumerate(value))


def _t(doc):
    return fld(kind=float, unit="m", rule=positive(), doc=doc)


@MODEL
class DoubleHull:
    """The structural particulars of a double side (docs/model.md §4 "Side models"): both shells, the
    web frames and stringers between them, the material.  Each member resists where it is."""

    key: str = keyfield("struck.side.double_hull")
    outer_shell_thickness: float = _t("outer shell plating")
    inner_hull_thickness: float = _t("inner hull (inner side) plating")
    width: float = _t("double-side width: clear distance between the shells")
    web_spacing: float = _t("web frame spacing along the ship")
    web_thickness: float = _t("web frame plating")
    stringer_spacing: float = _t("side stringer spacing in height")
    stringer_thickness: float = _t("stringer plating")
    yield_strength: float = fld(kind=float, unit="Pa", rule=positive(), doc="σ_y of the steel")
    ultimate_strength: float = fld(kind=float, unit="Pa", rule=positive(), doc="σ_u of the steel (>= σ_y)")
    rupture_strain: float = fld(0.1, kind=float, rule=Rule(lambda v: 0 < v < 1, "must be in (0, 1)"),
                                doc="membrane strain at which a shell plate tears (rupture_criterion = \"constant\")")
    rupture_criterion: str = fld("constant", kind=str, rule=one_of("constant", "gl"),
                                 doc="\"constant\": rupture_strain; \"gl\": ε_f = 0.056 + 0.54·t/l_e (Scharrer, "
                                     "Zhang & Egge 2002), l_e = rupture_length")
    rupture_length: float | None = fld(None, kind=float, unit="m", rule=positive(), optional=True,
                                       doc="l_e of the GL criterion (default 5 × the plate's thickness)")
    web_x: float = fld(0.0, kind=float, unit="m", doc="x from midship of one web frame (the others every web_spacing)")
    stringer_z: float | None = fld(None, kind=float, unit="m", rule=positive(), optional=True,
                                   doc="height above the keel of one stringer (default: stringer_spacing)")
    strain_rate: bool = fld(False, kind=bool, doc="Cowper–Symonds: σ0 × (1 + (ε̇/40.4 s⁻¹)^(1/5)), ε̇ = v_n/web_spacing")

    def __post_init__(self):
        check(self)
        if self.ultimate_strength < self.yield_strength:
            raise ScenarioError(f"{self.key}.ultimate_strength", "the ultimate strength is below the yield strength",
                                self.ultimate_strength, f">= yield_strength = {self.yield_strength:g} Pa")
        if self.rupture_length is not None and self.rupture_criterion != "gl":
            raise ScenarioError(f"{self.key}.rupture_length", "only the GL criterion has an element length",
                                self.rupture_length, 'rupture_criterion = "gl", or leave it out')
        depth = self.rupture_depth(self.outer_shell_thickness)
        if depth >= self.width:
            raise ScenarioError(f"{self.key}.width", f"the outer shell would stretch {depth:.3g} m, onto the inner hull, "
                                "before it tears (its panel's span and rupture strain)", self.width,
                                f"> {depth:.3g} m, or smaller spacings or rupture strain")

    @property
    def span(self) -> float:
        """The shell panels' short span ℓ [m]: the smaller of the web and stringer spacings."""
        return min(self.web_spacing, self.stringer_spacing)

    def rupture_strain_of(self, t: float) -> float:
        """ε_f of a plate of thickness t: the constant, or the GL criterion with l_e (default 5t)."""
        if self.rupture_criterion == "gl":
            return 0.056 + 0.54 * t / (self.rupture_length or 5.0 * t)
        return self.rupture_strain

    def rupture_depth(self, t: float) -> float:
        """Depth [m] at which a shell panel of thickness t stretched over the bow tears: a plate strip of
        span ℓ pulled at mid-span to the depth δ stretches by sqrt(1 + (2δ/ℓ)²) − 1, so it reaches ε_f at
        δ_r = (ℓ/2)·sqrt((1 + ε_f)² − 1)."""
        e = self.rupture_strain_of(t)
        return 0.5 * self.span * math.sqrt((1.0 + e) ** 2 - 1.0)

    def flow_stress(self, normal_speed: float = 0.0) -> float:
        """σ0 = (σ_y + σ_u)/2 [Pa], times the Cowper–Symonds factor at ε̇ = v_n/web_spacing with strain_rate."""
        s0 = 0.5 * (self.yield_strength + self.ultimate_strength)
        if self.strain_rate and normal_speed > 0.0:
            s0 *= 1.0 + (normal_speed / self.web_spacing / COWPER_D) ** (1.0 / COWPER_Q)
        return s0

    def folding_force(self, t: float, b: float, s0: float) -> float:
        """Mean crushing force per unit length of a folding plate member [N/m]: C·(t/b)^0.67·σ0·t."""
        return FOLDING_C * (t / b) ** FOLDING_EXP * s0 * t

    def torn_pressure(self, t: float, s0: float) -> float:
        """Pressure of a torn shell's layer [Pa]: what makes the widening bow tear it at Pedersen & Zhang's
        energy per destroyed plate volume, E1 = 0.77·ε_f·σ0·R1 — a bow whose cut through the side grows
        by dA per unit depth destroys t·dA of plate, and crushes the torn layer of thickness δ_r at the
        pressure p over dA·δ_r, so p = 0.77·ε_f·σ0·t/δ_r."""
        return 0.77 * self.rupture_strain_of(t) * s0 * t / self.rupture_depth(t)

    def structure(self, normal_speed: float = 0.0) -> Structure:
        """The shells as layers — each a membrane whose pressure at the depth d into it is that of a strip
        of tension σ0·t over the span ℓ deflected by d, p = 8·σ0·t·d/ℓ², in SHELL_SUBLAYERS steps to its
        rupture depth, then torn (:meth:`torn_pressure`) — and the webs and stringers as line forces
        between the shells."""
        s0 = self.flow_stress(normal_speed)
        rows = []
        for plating, (t, start, member) in enumerate(((self.outer_shell_thickness, 0.0, "outer_shell"),
                                                      (self.inner_hull_thickness, self.width, "inner_hull"))):
            if plating == 1 and rows[-1][1] < start:       # the void between the shells: members only
                rows.append((rows[-1][1], start, 0.0, 0.0, MEMBER_TYPES.index("other"), -1))
            d_r = self.rupture_depth(t)
            torn = self.torn_pressure(t, s0)
            for i in range(SHELL_SUBLAYERS):
                a, b = start + d_r * i / SHELL_SUBLAYERS, start + d_r * (i + 1) / SHELL_SUBLAYERS
                p = 8.0 * s0 * t * (0.5 * (a + b) - start) / self.span ** 2
                rows.append((a, b, p, torn, MEMBER_TYPES.index(member), plating))
        members = (self.folding_force(self.web_thickness, self.stringer_spacing, s0), self.web_x, self.web_spacing,
                   self.folding_force(self.stringer_thickness, self.web_spacing, s0),
                   self.stringer_z if self.stringer_z is not None else self.stringer_spacing, self.stringer_spacing,
                   self.width)
        return Structure(tuple(rows), (self.rupture_depth(self.outer_shell_thickness),
                                       self.width + self.rupture_depth(self.inner_hull_thickness)), members)


@MODEL
class Side:
    """Struck ship's side, the plane y_B = +B/2 from keel to deck, crushed rigid–plastically
    (docs/model.md §4 "Side models"):

    - ``model = "homogeneous"``: a block of constant crushing strength ``crushing_strength``
      (Tabri's foam);
    - ``model = "layers"``: ``[[struck.side.layers]]`` from the outer shell inward, each a depth range
      with its crushing pressure; a layer that ``ruptures`` is a plating breached when the bow's
      deepest point reaches its inner face, after which it crushes at its ``residual_pressure``
      everywhere (default 0: a torn plate).  Below the last layer nothing resists (the cargo tank).
    - ``model = "double_hull"``: ``[struck.side.double_hull]``, the structural particulars
      (:class:`DoubleHull`): the shells as membranes that tear, webs and stringers where they are.
    """

    key: str = keyfield("struck.side")
    model: str = fld("homogeneous", kind=str, rule=one_of(*SIDE_KEYS), omit_default=True)
    crushing_strength: float | None = fld(None, kind=float, unit="Pa", rule=positive(), optional=True,
                                          doc="crushing strength of a homogeneous side")
    friction_coefficient: float = fld(0.3, kind=float, rule=nonneg())
    springback: float = fld(0.0, kind=float, unit="m", rule=nonneg(), doc="elastic recovery distance")
    parallel_midbody: float = fld(0.8, kind=float, rule=Rule(lambda v: 0 < v <= 1, "must be in (0, 1]"),
                                  doc="length of the parallel side, centred at midship, as a fraction of L "
                                      "(estimate: 0.8 for inland tankers and barge-like hulls)")
    layers: tuple = dataclasses.field(default=(), metadata=dict(kind="nested", omit_default=True))
    double_hull: DoubleHull | None = dataclasses.field(default=None, metadata=dict(kind="nested", omit_default=True))

    def __post_init__(self):
        check(self)
        if self.model != "double_hull" and self.double_hull is not None:
            raise ScenarioError(f"{self.key}.double_hull", f"not a key of model = {self.model!r}", None,
                                'model = "double_hull" to give the structure')
        if self.model == "double_hull":
            for name, v in (("crushing_strength", self.crushing_strength), ("layers", self.layers or None)):
                if v is not None:
                    raise ScenarioError(f"{self.key}.{name}", "not a key of model = 'double_hull' (the structure "
                                        "gives the resistance)", v if name != "layers" else len(v), "leave it out")
            if self.double_hull is None:
                raise ScenarioError(f"{self.key}.double_hull", "missing required table for model = 'double_hull'",
                                    None, "a [struck.side.double_hull] table")
            return
        if self.model == "homogeneous":
            if self.crushing_strength is None:
                raise ScenarioError(f"{self.key}.crushing_strength", "missing required key for model = "
                                    "'homogeneous'", None, "a finite number > 0 [Pa]")
            if self.layers:
                raise ScenarioError(f"{self.key}.layers", "not a key of model = 'homogeneous'", len(self.layers),
                                    'model = "layers" to give layers')
            return
        if self.crushing_strength is not None:
            raise ScenarioError(f"{self.key}.crushing_strength", "not a key of model = 'layers' (each layer has "
                                "its pressure)", self.crushing_strength, "leave it out")
        if not self.layers:
            raise ScenarioError(f"{self.key}.layers", "missing required key for model = 'layers'", None,
                                "[[struck.side.layers]] tables with depth and pressure")
        self._check_layers()

    def _check_layers(self):
        k = f"{self.key}.layers"
        if len(self.layers) > MAX_LAYERS:
            raise ScenarioError(k, "too many layers", len(self.layers), f"at most {MAX_LAYERS}")
        end = 0.0
        for i, layer in enumerate(self.layers):
            if abs(layer.depth[0] - end) > 1e-12 * max(end, 1.0):
                what = "the outer shell (depth 0)" if i == 0 else f"where layer {i - 1} ends ({end:g} m)"
                raise ScenarioError(f"{k}.{i}.depth", f"layers must follow each other: this one must start at {what}",
                                    list(layer.depth), f"[{end:g}, to]")
            end = layer.depth[1]
        if max(layer.pressure for layer in self.layers) <= 0.0:
            raise ScenarioError(k, "no layer resists: every pressure is 0", None, "some pressure > 0")
        plated = [i for i, layer in enumerate(self.layers) if layer.ruptures]
        if len(plated) > 2:
            raise ScenarioError(f"{k}.{plated[2]}.ruptures", "at most two layers rupture (the outer shell and the "
                                "inner hull)", True, "false")

    def mapping_fields(self) -> tuple[str, ...]:
        """The keys that are set: a homogeneous side's canonical form (hashes) is what it was before
        side models existed."""
        return tuple(f.name for f in dataclasses.fields(self)
                     if f.name != "key" and getattr(self, f.name) not in (None, ()))

    def structure(self, normal_speed: float = 0.0) -> Structure:
        """The side's layers, breach depths and members (a double hull's strain-rate factor from the
        normal impact speed [m/s]); a homogeneous side is one layer from 0 to ∞ at σ_c."""
        if self.model == "homogeneous":
            return Structure(((0.0, math.inf, self.crushing_strength, self.crushing_strength,
                               MEMBER_TYPES.index("other"), -1),), (None, None))
        if self.model == "double_hull":
            return self.double_hull.structure(normal_speed)
        plating, rows, ends = 0, [], []
        for layer in self.layers:
            k = -1
            if layer.ruptures:
                k, plating = plating, plating + 1
                ends.append(layer.depth[1])
            residual = (layer.residual_pressure or 0.0) if layer.ruptures else layer.pressure
            rows.append((layer.depth[0], layer.depth[1], layer.pressure, residual, MEMBER_TYPES.index(layer.member), k))
        return Structure(tuple(rows), (ends[0] if ends else None, ends[1] if len(ends) > 1 else None))

    @property
    def breach_depths(self) -> tuple[float | None, float | None]:
        """Depths [m] at which the outer shell and the inner hull are breached (None: no such plating)."""
        return self.structure().breach_depths

    def reference_pressure(self, normal_speed: float = 0.0) -> float:
        """σ_c of a homogeneous side, the largest layer pressure of another [Pa] (the stiffest the side can
        be: time-step and grid sizing)."""
        if self.model == "homogeneous":                 # every case's time step asks: no Structure built
            return self.crushing_strength
        if self.model == "layers":
            return max(layer.pressure for layer in self.layers)
        return self.structure(normal_speed).reference_pressure
