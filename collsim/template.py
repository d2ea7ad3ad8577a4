"""``collsim init``: a commented scenario file to start from, generated from the model's own field
declarations (so that it names every key collsim accepts, with its unit, default and rule, and cannot
drift from them), filled with the thesis's model-scale oblique collision (values as in
``scenarios/model_scale_oblique_60.toml``: published dimensions, estimated masses and bulb).
"""
from __future__ import annotations

import dataclasses

from .model import Bow, Collision, Environment, Side, Solver
from .model._fields import _allowed
from .model.ship import BOW_KEYS, Ship
from .model.side import SIDE_KEYS

#: the example the template is filled with: the thesis's model-scale test set 3 at β = 60°
EXAMPLE = {
    "format": 1,
    "name": "my collision (from collsim init)",
    "environment": {"water_density": 1000.0, "kinematic_viscosity": 1.14e-6, "gravity": 9.81},
    "striking": {"length": 2.29, "breadth": 0.234, "depth": 0.12, "draught": 0.06, "mass": 25.72, "kg": 0.07,
                 "lcg": 0.0, "gyradius": [0.089, 0.57, 0.57], "block_coefficient": 0.8,
                 "bow": {"shape": "paraboloid", "a": 0.05, "b": 0.04, "c": 0.08, "length": 0.25, "tip": [1.2, 0.05]}},
    "struck": {"length": 2.29, "breadth": 0.271, "depth": 0.12, "draught": 0.06, "mass": 29.79, "kg": 0.07,
               "lcg": 0.0, "gyradius": [0.103, 0.57, 0.57], "block_coefficient": 0.8,
               "side": {"crushing_strength": 0.121e6, "friction_coefficient": 0.3, "springback": 0.0005}},
    "collision": {"speed": 0.6, "angle": 60.0, "eccentricity": 0.18},
    "solver": {},
}

#: (table, model class, keys of the class left out: their own tables or shape/model-specific lists)
TABLES = [
    ("environment", Environment, ()),
    ("striking", Ship, ("side", "hull_girder")),
    ("striking.bow", Bow, tuple(k for keys in BOW_KEYS.values() for k in keys if k not in BOW_KEYS["paraboloid"])
     + ("stem_radius", "entrance_angle", "stem_half_breadth")),
    ("struck", Ship, ("bow",)),
    ("struck.side", Side, tuple(k for m, keys in SIDE_KEYS.items() if m != "homogeneous" for k in keys)),
    ("collision", Collision, ()),
    ("solver", Solver, ()),
]


def toml_value(v) -> str:
    """A value as TOML (numbers, strings, booleans, lists)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(float(v)) if isinstance(v, float) else str(v)


def _lookup(table: str):
    node = EXAMPLE
    for part in table.split("."):
        node = node.get(part, {})
    return node


def template() -> str:
    """The text of the commented scenario file."""
    lines = ["# A collsim scenario (docs/formats.md has every key). Lines starting with '# key =' are optional",
             "# keys at their defaults: uncomment to set them. Filled with the thesis's model-scale oblique",
             "# collision at 60°; replace the values with your ships'.",
             "# Check it with `collsim validate FILE`, run it with `collsim run FILE --out DIR`.",
             f"format = {EXAMPLE['format']}",
             f"name = {toml_value(EXAMPLE['name'])}", ""]
    for table, cls, skip in TABLES:
        values = _lookup(table)
        lines.append(f"[{table}]")
        for f in dataclasses.fields(cls):
            kind = f.metadata.get("kind")
            if kind in ("key", None, "nested") or f.name in skip:
                continue
            note = "; ".join(x for x in (_allowed(f.metadata), f.metadata.get("doc")) if x)
            if f.name in values:
                lines.append(f"{f.name} = {toml_value(values[f.name])}    # {note}")
            elif f.default is not dataclasses.MISSING and f.default is not None and f.default != ():
                lines.append(f"# {f.name} = {toml_value(f.default)}    # {note}")
            else:
                lines.append(f"# {f.name} =    # {note} (optional)")
        lines.append("")
    lines += ["# Partially filled tanks (sloshing), the struck ship's hull girder, other bows and sides:",
              "# [[striking.tanks]], [struck.hull_girder], [striking.bow] shape = \"bulb_and_stem\" or",
              "# \"waterlines\", [struck.side] model = \"layers\" or \"double_hull\" — see docs/formats.md.", ""]
    return "\n".join(lines)
