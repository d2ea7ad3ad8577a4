"""The whole scenario: environment, two ships, collision, solver settings; TOML loader.

``load_scenario(path)`` reads a scenario file (docs/formats.md), validates every key and returns a
frozen :class:`Scenario`.  Errors name the key path, the rule, the value and what is allowed.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import tomllib
from pathlib import Path
from typing import Any, Callable

from ..errors import ScenarioError, ScenarioFileError
from ._fields import (MODEL, IdentityMemo, Rule, _key_fields, cachefield, check, derived, fld, from_mapping, keyfield, one_of,
                      open_, positive, to_mapping)
from .ship import Bow, HullGirder, Ship, build_tanks, build_waterlines
from .side import DoubleHull, Side, build_layers

FORMAT_VERSION = 1
#: Full-scale length of the thesis's inland tankers (λ = 35 × 2.29 m): the time step that converged
#: there (10 ms) is Froude-scaled to other ship sizes by sqrt(L_B / FULL_SCALE_LENGTH).
FULL_SCALE_LENGTH = 80.15
FULL_SCALE_TIME_STEP = 0.010
FULL_SCALE_MAX_DURATION = 30.0


@MODEL
class Environment:
    key: str = keyfield("environment")
    water_density: float = fld(1025.0, kind=float, unit="kg/m3", rule=positive())
    kinematic_viscosity: float = fld(1.19e-6, kind=float, unit="m2/s", rule=positive())
    gravity: float = fld(9.81, kind=float, unit="m/s2", rule=positive())

    def __post_init__(self):
        check(self)


@MODEL
class Collision:
    """Initial conditions (docs/model.md §1): speed of A, angle β, eccentricity on B, speed of B."""

    key: str = keyfield("collision")
    speed: float = fld(kind=float, unit="m/s", rule=positive(), doc="striking ship's initial speed")
    angle: float = fld(kind=float, unit="deg", rule=open_(0.0, 180.0), doc="β, 90 = perpendicular")
    eccentricity: float = fld(0.0, kind=float, doc="contact point from B's midship / L_B, + forward")
    struck_speed: float = fld(0.0, kind=float, unit="m/s", doc="struck ship's initial speed")

    def __post_init__(self):
        check(self)


@MODEL
class Solver:
    """Numerical settings.  ``time_step`` and ``max_duration`` default to Froude-scaled values."""

    key: str = keyfield("solver")
    time_step: float | None = fld(None, kind=float, unit="s", rule=positive(), optional=True)
    max_duration: float | None = fld(None, kind=float, unit="s", rule=positive(), optional=True)
    radiation: str = fld("memory", kind=str, rule=one_of("memory", "constant", "none"))
    memory_method: str = fld("state_space", kind=str, rule=one_of("state_space", "convolution"),
                             doc="how the memory integral is evaluated (radiation = 'memory')")
    hull_coefficients: str = fld("solved", kind=str, rule=one_of("solved", "interpolated"),
                                 doc="radiation = 'memory': each hull shape's strips solved by the panel method, "
                                     "or interpolated in the shipped table of Lewis sections (fleets of "
                                     "differently shaped ships)")
    drag: bool = fld(True, kind=bool)
    restoring: bool = fld(True, kind=bool)
    sloshing: bool = fld(True, kind=bool)
    hull_bending: bool = fld(True, kind=bool)
    contact_update: str = fld("midpoint", kind=str, rule=one_of("midpoint", "step", "stage"))
    output_interval: int = fld(1, kind=int, rule=Rule(lambda v: v >= 1, "must be >= 1"))
    contact_elements: int = fld(24, kind=int, rule=Rule(lambda v: 8 <= v <= 400, "must be in [8, 400]"),
                                doc="integration elements across the width and the height of the contact patch "
                                    "the case is expected to develop (the bow's cut at 1.25 × the decoupled "
                                    "penetration)")
    contact_cell: tuple | None = fld(None, kind=tuple, length=2, unit="m", rule=positive(), optional=True,
                                     omit_default=True,
                                     doc="crush-grid cell size [horizontal, vertical] (default: from "
                                         "contact_elements)")
    contact_slide: float = fld(0.25, kind=float, rule=Rule(lambda v: 0 <= v <= 2, "must be in [0, 2]"),
                               doc="sliding allowance of the crush-history grid, fraction of L_B")
    roll_limit: float = fld(10.0, kind=float, unit="deg", rule=Rule(lambda v: 0 < v <= 45, "must be in (0, 45]"))
    end_dwell: float = fld(0.0, kind=float, rule=Rule(lambda v: 0 <= v <= 20, "must be in [0, 20]"), omit_default=True,
                           doc="contact periods the ships must stay out of contact, separating, before the run "
                               "ends (0: at the first separation; a second impact after it is then not simulated)")

    def __post_init__(self):
        check(self)


#: longest scenario name (it travels into every result file's metadata)
MAX_NAME = 500


@MODEL
class Scenario:
    """A validated collision scenario.  All quantities SI, angles in degrees."""

    key: str = keyfield("")
    format: int = fld(FORMAT_VERSION, kind=int, rule=one_of(FORMAT_VERSION))
    name: str = fld("", kind=str, rule=Rule(lambda v: len(v) <= MAX_NAME and v.isprintable(),
                                            f"must be at most {MAX_NAME} printable characters"),
                    doc="what the scenario is (recorded in the result files' metadata)")
    environment: Environment = dataclasses.field(default_factory=Environment, metadata=dict(kind="nested"))
    striking: Ship = dataclasses.field(metadata=dict(kind="nested"))
    struck: Ship = dataclasses.field(metadata=dict(kind="nested"))
    collision: Collision = dataclasses.field(metadata=dict(kind="nested"))
    solver: Solver = dataclasses.field(default_factory=Solver, metadata=dict(kind="nested"))
    #: memo of the derived settings below (time step, contact period, …), computed once per scenario
    derived_values: dict = cachefield()

    def __post_init__(self):
        check(self)
        _check_ships(self)
        half = 0.5 * self.struck.side.parallel_midbody
        if abs(self.collision.eccentricity) > half:
            raise ScenarioError("collision.eccentricity", "contact point off the struck ship's parallel side",
                                self.collision.eccentricity,
                                f"|eccentricity| <= struck.side.parallel_midbody/2 = {half:g}")
        dt = self.time_step
        period = self.contact_period
        if dt > period / 10.0:
            raise ScenarioError("solver.time_step", "far too coarse for the contact stiffness: fewer than 10 steps "
                                f"per contact period 2π·sqrt(m*/k) = {period:.4g} s", dt, f"<= {period / 10:.4g} s")
        if self.max_duration <= 20 * dt:
            raise ScenarioError("solver.max_duration", "shorter than 20 time steps", self.max_duration,
                                f"> {20 * dt:.4g} s")
        _check_work(self)
        _check_ranges(self)

    # ----- derived settings -----
    @property
    def normal_speed(self) -> float:
        """The striking ship's initial speed along the side's normal, v·sin β [m/s] (a double hull's
        strain rate)."""
        return self.collision.speed * math.sin(math.radians(self.collision.angle))

    @derived
    def contact_stiffness(self) -> float:
        """k = π σ_c a b / c [N/m]: force per normal penetration of the paraboloid (oracle 1); for the
        other bow shapes the largest slope σ_c·dA_cut/dδ of the front's own force law at β = 90°
        over its described depth (``collsim.bows.stiffness``)."""
        bow = self.striking.bow
        if bow.shape != "paraboloid":
            from ..bows import stiffness

            return stiffness(self.striking, 90.0) * self.struck.side.reference_pressure(self.normal_speed)
        return math.pi * self.struck.side.reference_pressure(self.normal_speed) * bow.a * bow.b / bow.c

    @derived
    def contact_period(self) -> float:
        """2π·sqrt(m*/k_β) with the rigid-body masses (a lower bound of the contact period) [s].

        k_β = k / sin²β is the normal stiffness of the paraboloid pressed obliquely into the side
        (dA_cut/dδ of the tilted cut, docs/model.md §4 oracle 2)."""
        ma, mb = self.striking.mass, self.struck.mass
        return 2 * math.pi * math.sqrt(ma * mb / (ma + mb) / self.oblique_stiffness)

    @derived
    def oblique_stiffness(self) -> float:
        """k_β = k / sin²β [N/m]: the paraboloid's normal force per normal penetration when pressed
        into the side at the collision angle (the decoupled models' force law); other bow shapes: the
        largest slope of their own force law at the collision angle (``collsim.bows.stiffness``)."""
        if self.striking.bow.shape != "paraboloid":
            from ..bows import stiffness

            return stiffness(self.striking, self.collision.angle) * self.struck.side.reference_pressure(self.normal_speed)
        return self.contact_stiffness / math.sin(math.radians(self.collision.angle)) ** 2

    @derived
    def time_step(self) -> float:
        """Explicit ``solver.time_step``, else 10 ms Froude-scaled to L_B, at most period/100 [s]."""
        if self.solver.time_step is not None:
            return self.solver.time_step
        froude = FULL_SCALE_TIME_STEP * math.sqrt(self.struck.length / FULL_SCALE_LENGTH)
        return min(froude, self.contact_period / 100.0)

    @derived
    def max_duration(self) -> float:
        """Explicit ``solver.max_duration``, else 30 s Froude-scaled to L_B [s]."""
        if self.solver.max_duration is not None:
            return self.solver.max_duration
        return FULL_SCALE_MAX_DURATION * math.sqrt(self.struck.length / FULL_SCALE_LENGTH)

    def to_dict(self) -> dict:
        """Canonical plain-data form (all defaults filled in)."""
        return to_mapping(self)

    @derived
    def hash(self) -> str:
        """sha256 of the canonical JSON form, first 16 hex digits: identifies the inputs."""
        blob = '{"collision":' + _canonical_json(self.collision) + "," + _hash_tail(self) + "}"
        return hashlib.sha256(blob.encode()).hexdigest()[:16]

    def replace(self, **overrides: Any) -> "Scenario":
        """A new validated scenario with dotted keys overridden, e.g. ``{"collision.angle": 60}``."""
        return scenario_from_dict(apply_overrides(self.to_dict(), overrides))


#: the (striking, struck, environment) objects whose case-independent checks passed (cases of a
#: sweep share them: each set is checked once)
_SHIPS_CHECKED = IdentityMemo()


def _check_ships(scn) -> None:
    """The checks of a scenario that depend on its ships and environment only (the tables a ship needs,
    the block coefficient, the tanks' water, the bulb's height on the side), once per set of objects —
    they are frozen, so the same objects pass the same checks."""
    a, b, env = scn.striking, scn.struck, scn.environment
    _SHIPS_CHECKED.get((a, b, env), lambda: _ship_checks(a, b, env))


def _ship_checks(a, b, env) -> bool:
    if a.bow is None:
        raise ScenarioError("striking.bow", "missing required table", None, "a [striking.bow] table")
    if b.side is None:
        raise ScenarioError("struck.side", "missing required table", None, "a [struck.side] table")
    if b.bow is not None:
        raise ScenarioError("struck.bow", "the struck ship has no bow in this model", None, "omit it")
    if b.side.double_hull is not None:
        _check_double_hull(b)
    if a.side is not None:
        raise ScenarioError("striking.side", "the striking ship's bow is rigid; only [struck.side] is used", None,
                            "omit it")
    if a.hull_girder is not None:
        raise ScenarioError("striking.hull_girder", "only the struck ship's girder is modelled", None, "omit it")
    for ship in (a, b):
        cb = ship.mass / (env.water_density * ship.length * ship.breadth * ship.draught)
        if not 0.3 <= cb <= 1.0:
            raise ScenarioError(f"{ship.key}.mass", "mass and main dimensions give a non-physical block "
                                f"coefficient m/(ρLBT) = {cb:.3f}", ship.mass, "0.3 <= m/(ρ L B T) <= 1")
        water = sum(t.water_mass(env.water_density) for t in ship.tanks)
        if water >= ship.mass:
            raise ScenarioError(f"{ship.key}.tanks", "water in the tanks weighs more than the ship",
                                water, f"< mass = {ship.mass:g} kg")
    z_tip_b = a.bow.tip[1] - a.draught + b.draught if a.bow.has_bulb else None  # tip height above B's keel
    if z_tip_b is None:
        lo, hi = (w.z - a.draught + b.draught for w in (a.bow.waterlines[0], a.bow.waterlines[-1]))
        if hi <= 0.0 or lo >= b.depth:
            raise ScenarioError("striking.bow.waterlines", "the bow's waterlines miss the struck ship's side "
                                f"(they span {lo:g} to {hi:g} m above B's keel)", [lo, hi],
                                f"an overlap with 0 to {b.depth:g} m above B's keel")
    elif not 0.0 < z_tip_b < b.depth:
        raise ScenarioError("striking.bow.tip", "bulb tip misses the struck ship's side (its height above "
                            f"B's keel is {z_tip_b:g} m)", a.bow.tip, f"tip z between {a.draught - b.draught:g} and "
                            f"{a.draught - b.draught + b.depth:g} m above A's keel")
    return True


_JSON_CACHE: dict[int, tuple[Any, str]] = {}
#: json.dumps(…, sort_keys=True, separators=(",", ":")) without building an encoder per call
_COMPACT = json.JSONEncoder(sort_keys=True, separators=(",", ":"))
_TAILS = IdentityMemo()
#: the canonical form's keys after "collision", in their sorted order
_TAIL_KEYS = ("environment", "format", "name", "solver", "striking", "struck")


def _hash_tail(scn) -> str:
    """The canonical JSON of a scenario's keys after "collision" (without braces), cached for the cases
    of a sweep that share them as objects (a sweep that varies the collision has one tail)."""
    objs = tuple(getattr(scn, k) for k in _TAIL_KEYS)
    return _TAILS.get(objs, lambda: ",".join(f'"{k}":' + _canonical_json(v) for k, v in zip(_TAIL_KEYS, objs)))


def _scalar_json(v) -> str:
    """json.dumps of a scalar (the JSON encoder writes finite floats and ints by their repr)."""
    if type(v) is float and math.isfinite(v):
        return float.__repr__(v)
    if type(v) is int:
        return int.__repr__(v)
    return json.dumps(v)


_FLAT: dict[type, tuple[tuple[str, str], ...] | None] = {}


def _flat_names(cls) -> tuple[tuple[str, str], ...] | None:
    """(name, '"name":') of the sorted fields of a model class whose fields are all scalars (float,
    int, bool, str: its canonical JSON is written directly), else None."""
    if cls not in _FLAT:
        fields = _key_fields(cls).values()
        flat = (not hasattr(cls, "mapping_fields")
                and all(f.metadata.get("kind") in (float, int, bool, str) and not f.metadata.get("omit_default")
                        for f in fields))
        _FLAT[cls] = tuple((n, f'"{n}":') for n in sorted(f.name for f in fields)) if flat else None
    return _FLAT[cls]


def _canonical_json(obj) -> str:
    """json.dumps(to_mapping(obj), sort_keys=True, separators=(",", ":")), cached for the shared
    (memoised, frozen) sub-objects of many scenarios; a scalar or a flat object (each case's own
    collision) written directly."""
    if isinstance(obj, (str, int, float)) or obj is None:
        return _scalar_json(obj)        # a scalar's JSON does not depend on sort_keys or the separators
    cls = type(obj)
    flat = _FLAT[cls] if cls in _FLAT else _flat_names(cls) if dataclasses.is_dataclass(obj) else None
    if flat is not None:
        return "{" + ",".join([p + _scalar_json(getattr(obj, n)) for n, p in flat]) + "}"
    hit = _JSON_CACHE.get(id(obj))
    if hit is not None and hit[0] is obj:
        return hit[1]
    text = _COMPACT.encode(to_mapping(obj))
    if dataclasses.is_dataclass(obj) and len(_JSON_CACHE) < 8192:
        _JSON_CACHE[id(obj)] = (obj, text)
    return text


def _memo(build):
    """Share validated sub-objects between scenarios built from equal tables (they are frozen): a
    sweep that varies the collision builds each ship once, not once per case."""
    cache: dict[tuple, Any] = {}

    def cached(value, key):
        try:
            k = (key, json.dumps(value, sort_keys=True, allow_nan=True))
        except (TypeError, ValueError):
            return build(value, key)
        obj = cache.get(k)
        if obj is None:
            obj = build(value, key)
            if len(cache) < 4096:
                cache[k] = obj
        return obj
    return cached


def _ship_builder(kind: str):
    def build(value, key):
        nested = {"tanks": build_tanks,
                  "bow": lambda v, k: from_mapping(Bow, v, k, {"waterlines": build_waterlines}),
                  "side": lambda v, k: from_mapping(Side, v, k, {"layers": build_layers,
                                                                 "double_hull": lambda w, kk: from_mapping(DoubleHull, w, kk)}),
                  "hull_girder": lambda v, k: from_mapping(HullGirder, v, k)}
        return from_mapping(Ship, value, key, nested)
    return _memo(build)


_NESTED = {
    "environment": _memo(lambda v, k: from_mapping(Environment, v, k)),
    "striking": _ship_builder("striking"),
    "struck": _ship_builder("struck"),
    "collision": lambda v, k: from_mapping(Collision, v, k),
    "solver": _memo(lambda v, k: from_mapping(Solver, v, k)),
}


def _has_none(d: Any) -> bool:
    if isinstance(d, dict):
        return any(v is None or _has_none(v) for v in d.values())
    if isinstance(d, list):
        return any(v is None or _has_none(v) for v in d)
    return False


def _strip_none(d: Any) -> Any:
    """Drop None values (keys left at their defaults); returns the same object when there is none."""
    if not _has_none(d):
        return d
    if isinstance(d, dict):
        return {k: _strip_none(v) for k, v in d.items() if v is not None}
    if isinstance(d, list):
        return [_strip_none(v) for v in d]
    return d


def scenario_from_dict(data: dict) -> Scenario:
    """Validate a plain mapping (as parsed from TOML) into a :class:`Scenario`."""
    return _from_stripped(_strip_none(data), _NESTED)


def _from_stripped(data: dict, nested: dict) -> Scenario:
    """The scenario of a mapping without None values, its tables built by ``nested``."""
    if "format" not in data:
        raise ScenarioError("format", "missing required key", None, f"format = {FORMAT_VERSION}")
    return from_mapping(Scenario, data, "", nested)


def scenario_builder() -> Callable[[dict], Scenario]:
    """A :func:`scenario_from_dict` for many mappings that share their unchanged tables by object — a
    sweep's cases, each ``apply_overrides`` of one base: a table met again as the same object is
    built (stripped, validated) once, and its sub-object reused without comparing its contents.
    The caller promises not to mutate a table between two calls of one builder (``collsim.design.plan``
    makes one builder per plan); the scenarios are the same as ``scenario_from_dict``'s."""
    seen: dict[tuple[str, int], tuple[Any, Any]] = {}

    def by_identity(name, build):
        def get(value, key):
            hit = seen.get((name, id(value)))
            if hit is not None and hit[0] is value:
                return hit[1]
            obj = build(_strip_none(value), key)
            if len(seen) < 4096:                        # holding the value keeps its id from being reused
                seen[(name, id(value))] = (value, obj)
            return obj
        return get

    # the collision table is each case's own (its swept values): stripped and built every time
    nested = {name: by_identity(name, build) for name, build in _NESTED.items() if name != "collision"}
    nested["collision"] = lambda value, key: _NESTED["collision"](_strip_none(value), key)

    fields = [f.name for f in dataclasses.fields(Scenario) if f.init and f.name not in ("key", "collision")]
    last: list = [None, None]          # the previous mapping (its top-level values) and its scenario's fields

    def build(data: dict) -> Scenario:
        d = {k: v for k, v in data.items() if v is not None}
        prev, kw = last
        if (prev is not None and "collision" in d and d.keys() == prev.keys()
                and all(v is prev[k] for k, v in d.items() if k != "collision")):
            # the common case of a sweep: only the collision differs from the previous mapping, whose
            # keys passed — its sub-objects (defaults included) are this one's
            return Scenario(key="", collision=nested["collision"](d["collision"], "collision"), **kw)
        scn = _from_stripped(d, nested)
        last[:] = d, {n: getattr(scn, n) for n in fields}
        return scn
    return build


#: the most steps a case may take (typical cases take 2 000–5 000): beyond it a case's work and memory
#: (time series, crush history, convolution history) are out of proportion, and the inputs are
#: almost surely not what was meant
MAX_STEPS = 5_000_000
#: the largest Froude number of the striking speed, v / sqrt(g·L_A): beyond it no ship sails
MAX_FROUDE = 1.0
#: the largest friction coefficient of the contact (steel on steel is 0.1–0.8; the sticking limit of the
#: decoupled models is reached well below 10)
MAX_FRICTION = 10.0


def _check_work(scn) -> None:
    """Refuse a case whose step count is beyond MAX_STEPS, naming what drives it."""
    dt, dur = scn.time_step, scn.max_duration
    steps = dur / dt
    if steps <= MAX_STEPS:
        return
    default_duration = FULL_SCALE_MAX_DURATION * math.sqrt(scn.struck.length / FULL_SCALE_LENGTH)
    if scn.solver.time_step is None and not (scn.solver.max_duration is not None
                                             and default_duration / dt <= MAX_STEPS):
        raise ScenarioError("solver.time_step", f"the automatic step {dt:.3g} s (a hundredth of the contact period "
                            f"2π·sqrt(m*/k_β) = {scn.contact_period:.3g} s) gives {steps:.3g} steps over "
                            f"max_duration {dur:.4g} s, more than the {MAX_STEPS:g} a case may take: the contact is "
                            "far too stiff for the ships (k_β grows with the crushing strength, with a·b/c of the "
                            "bulb and as 1/sin²β towards a glancing collision.angle)", dt,
                            f"a contact period of at least {100 * dur / MAX_STEPS:.3g} s, or set solver.time_step "
                            f">= {dur / MAX_STEPS:.3g} s")
    key = "solver.max_duration" if scn.solver.max_duration is not None else "solver.time_step"
    raise ScenarioError(key, f"{steps:.3g} steps (max_duration {dur:.4g} s / time_step {dt:.3g} s), more than "
                        f"the {MAX_STEPS:g} a case may take", scn.max_duration if key.endswith("duration") else dt,
                        f"time_step >= {dur / MAX_STEPS:.3g} s or max_duration <= {MAX_STEPS * dt:.4g} s")


def _check_ranges(scn) -> None:
    """Inputs far outside what the model describes: a striking speed beyond Froude number 1, friction
    beyond 10, a metacentric height beyond the breadth."""
    a, b = scn.striking, scn.struck
    v_max = MAX_FROUDE * math.sqrt(scn.environment.gravity * a.length)
    if scn.collision.speed > v_max:
        raise ScenarioError("collision.speed", "beyond what a ship of this length sails (Froude number "
                            f"v/sqrt(g·L_A) = {scn.collision.speed / math.sqrt(scn.environment.gravity * a.length):.3g})",
                            scn.collision.speed, f"<= {v_max:.4g} m/s (Froude number <= {MAX_FROUDE:g})")
    mu = b.side.friction_coefficient
    if mu > MAX_FRICTION:
        raise ScenarioError("struck.side.friction_coefficient", "far beyond any contact friction", mu,
                            f"in [0, {MAX_FRICTION:g}] (steel on steel 0.1–0.8; above about 1 the contact sticks)")
    for ship in (a, b):
        for name in ("gm_t", "gm_l"):
            gm = getattr(ship, name)
            lim = ship.breadth if name == "gm_t" else 3.0 * ship.length
            if gm is not None and gm > lim:
                raise ScenarioError(f"{ship.key}.{name}", "larger than a floating ship's", gm,
                                    f"<= {lim:g} m ({'the breadth' if name == 'gm_t' else '3 L'})")


def _check_double_hull(ship) -> None:
    """A double hull's spacings and width against the struck ship's size."""
    dh, k = ship.side.double_hull, "struck.side.double_hull"
    for name, v, lim, what in (("web_spacing", dh.web_spacing, 0.25 * ship.length, "L/4"),
                               ("stringer_spacing", dh.stringer_spacing, ship.depth, "the ship's depth"),
                               ("width", dh.width, 0.5 * ship.breadth, "half the breadth")):
        if v >= lim:
            raise ScenarioError(f"{k}.{name}", f"larger than the ship allows ({what})", v, f"< {lim:g} m")
    if dh.stringer_z is not None and dh.stringer_z >= ship.depth:
        raise ScenarioError(f"{k}.stringer_z", "stringer above the deck", dh.stringer_z, f"< {ship.depth:g} m")


def apply_overrides(data: dict, overrides: dict[str, Any]) -> dict:
    """Set dotted keys (``"striking.tanks.0.filling"``) in a copy of a scenario mapping.

    Only the tables on the overridden paths are copied (the rest is shared with ``data``, which is
    never modified); a missing table on the path is created."""
    data = dict(data)
    for dotted, value in overrides.items():
        parts = dotted.split(".")
        node = data
        for i, part in enumerate(parts[:-1]):
            if isinstance(node, list) and part.isdigit() and int(part) < len(node):
                nxt = node[int(part)]
                nxt = dict(nxt) if isinstance(nxt, dict) else list(nxt) if isinstance(nxt, list) else nxt
                node[int(part)] = nxt
            elif isinstance(node, dict):
                nxt = node.get(part, {})
                nxt = dict(nxt) if isinstance(nxt, dict) else list(nxt) if isinstance(nxt, list) else nxt
                node[part] = nxt
            else:
                nxt = None
            if not isinstance(nxt, (dict, list)):
                raise ScenarioError(dotted, "no such key in the scenario", value,
                                    "a dotted path to an existing table or value")
            node = nxt
        last = parts[-1]
        if isinstance(node, list):
            if not last.isdigit() or int(last) >= len(node):
                raise ScenarioError(dotted, "no such list element", value)
            node[int(last)] = value
        else:
            node[last] = value
    return data


def read_toml(path: str | Path) -> dict:
    p = Path(path)
    try:
        with p.open("rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise ScenarioFileError(f"{p}: no such file") from None
    except IsADirectoryError:
        raise ScenarioFileError(f"{p}: is a directory, expected a .toml scenario file") from None
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioFileError(f"{p}: not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise ScenarioFileError(f"{p}: not a text file: {exc}") from None


def load_scenario(path: str | Path, overrides: dict[str, Any] | None = None) -> Scenario:
    """Read and validate a scenario file (docs/formats.md); ``overrides`` set dotted keys first."""
    data = read_toml(path)
    if "base" in data and ("sweep" in data or "striking" not in data):
        raise ScenarioError("base", "this is a sweep file, not a scenario", str(path),
                            f"collsim sweep {Path(path).name} --out DIR (or give a scenario file)")
    if overrides:
        data = apply_overrides(data, overrides)
    return scenario_from_dict(data)
