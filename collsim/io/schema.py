"""The one schema module: every result column, its type, unit and meaning (docs/outputs.md).

Kernels fill float arrays by slot (``collsim.kernels.layout``); the tables here name those slots.
Units travel as Arrow field metadata (``unit``, ``description``); provenance as file metadata.
"""
from __future__ import annotations

import json

import numpy as np
import pyarrow as pa

from ..kernels import layout as L

# (column, slot in the result row, unit, description)
ENERGY_COLUMNS = [
    ("available_energy", L.OUT_AVAILABLE, "J", "initial kinetic energy of both ships, added mass included"),
    ("deformation_energy", L.OUT_DEFORMATION, "J", "total: maximum over time of the cumulative contact work"),
    ("plastic_energy", L.OUT_PLASTIC, "J", "contact work at the end (after springback)"),
    ("elastic_energy", L.OUT_ELASTIC, "J", "deformation_energy − plastic_energy (recovered by springback)"),
    ("friction_work", L.OUT_FRICTION, "J", "part of the contact work done by friction"),
    ("crushing_work", L.OUT_CRUSH_WORK, "J",
     "work of the normal tractions where the side is crushed (no springback, no friction); "
     "equals crushing_strength × crushed_volume when the integration is exact"),
    ("kinetic_energy_striking", L.OUT_KE_A, "J", "kinetic energy of A at the end, added mass included"),
    ("kinetic_energy_struck", L.OUT_KE_B, "J", "kinetic energy of B at the end, added mass included"),
    ("radiation_damping_work_striking", L.OUT_RAD_A, "J", "work of the radiation memory force on A"),
    ("radiation_damping_work_struck", L.OUT_RAD_B, "J", "work of the radiation memory force on B"),
    ("drag_work_striking", L.OUT_DRAG_A, "J", "work of surge friction and cross-flow drag on A"),
    ("drag_work_struck", L.OUT_DRAG_B, "J", "work of surge friction and cross-flow drag on B"),
    ("restoring_energy", L.OUT_RESTORING, "J", "energy stored in hydrostatic restoring, both ships"),
    ("sloshing_energy", L.OUT_SLOSHING, "J", "sloshing kinetic + spring energy + damper work"),
    ("bending_energy", L.OUT_BENDING, "J", "hull-girder modal kinetic + strain energy + damping work"),
    ("energy_balance_error", L.OUT_BALANCE, "1", "(initial energy − sum of all parts) / initial energy, at the end"),
    ("max_energy_balance_error", L.OUT_MAX_BALANCE, "1", "maximum |energy balance error| over the run"),
    ("max_error_estimate", L.OUT_MAX_ERR, "1",
     "maximum DP5 embedded error norm per step, scaled by 1e-6 + 1e-3|y| (<= 1: RK45 would accept)"),
    ("max_sloshing_wave_ratio", L.OUT_MAX_WAVE, "1",
     "largest sloshing wall elevation / tank freeboard over the run (> 1: status sloshing_roof)"),
] + [(f"member_energy_{m}", L.OUT_MEMBER_E + k, "J",
      f"Σ pressure × crushed volume of the side's layers of member type {m} (a ruptured plating: its pressure "
      "up to the breach, its residual pressure after; a homogeneous side: all in 'other', crushing_strength × "
      "crushed_volume); their sum equals crushing_work when the integration is exact")
     for k, m in enumerate(L.MEMBER_TYPES)]

#: decoupled estimates beside the coupled ones (computed in closed form by collsim.decoupled)
DECOUPLED_COLUMNS = [
    ("zhang_energy", "J", "Zhang (1999) decoupled energy with the scenario's friction (stick or slide)"),
    ("minorsky_energy", "J", "Minorsky (1959) energy of the normal velocity component"),
    ("destroyed_steel_volume", "m3",
     "double hull: the steel the coupled run destroyed, R_T (shells' holes × thickness, webs' and stringers' "
     "crushed cut areas × thickness); null for other sides"),
    ("minorsky_volume_energy", "J", "Minorsky's energy–volume relation on that steel, 47.2 MJ/m³ × R_T + 32.7 MJ"),
    ("pedersen_zhang_energy", "J", "Pedersen & Zhang's per-member energy on that steel: 0.77·ε_f·σ0 per m³ of "
     "shell plate, 3.5·(t/b)^0.67·σ0 per m³ of web and stringer"),
]

PENETRATION_COLUMNS = [
    ("max_penetration", L.OUT_MAX_PEN, "m", "maximum depth of the bulb below the side plane, normal to it"),
    ("damage_x_min", L.OUT_DX_MIN, "m", "aft end of the crushed region, B frame, from midship (+ forward)"),
    ("damage_x_max", L.OUT_DX_MAX, "m", "fore end of the crushed region, B frame, from midship"),
    ("damage_length", L.OUT_DLEN, "m", "damage_x_max − damage_x_min"),
    ("damage_z_min", L.OUT_DZ_MIN, "m", "lowest crushed point, above B's keel"),
    ("damage_z_max", L.OUT_DZ_MAX, "m", "highest crushed point, above B's keel"),
    ("tip_x_end", L.OUT_TIP_X_END, "m", "bulb tip at the end of contact: x from B's midship"),
    ("tip_y_end", L.OUT_TIP_Y_END, "m", "bulb tip at the end of contact: depth below B's side plane"),
    ("max_normal_force", L.OUT_MAX_FN, "N", "peak contact force normal to the side"),
    ("max_tangential_force", L.OUT_MAX_FT, "N", "peak contact force in the side plane"),
    ("contact_duration", L.OUT_CONTACT_DUR, "s", "time from first to last step with contact force"),
    ("sliding_distance", L.OUT_SLIDE, "m", "path length of the tip parallel to the side during contact"),
    ("end_time", L.OUT_END_TIME, "s", "simulated time at which the run ended"),
    ("max_bending_deflection", L.OUT_MAX_BEND, "m", "largest hull-girder deflection of B at the contact point"),
    ("crushed_volume", L.OUT_CRUSHED_VOLUME, "m3",
     "side material the bow passed through (from the crush history), what energy–volume methods use"),
] + [col for k, (which, plating) in enumerate((("outer", "outer shell"), ("inner", "inner hull"))) for col in (
    (f"{which}_breach", L.OUT_BREACH + k, "1",
     f"true if the {plating} was breached (the penetration reached its rupture depth); null if the side has no "
     f"{plating} that can rupture"),
    (f"{which}_breach_time", L.OUT_BREACH_T + k, "s", f"time of the {plating}'s breach (null: not breached)"),
    (f"{which}_breach_penetration", L.OUT_BREACH_PEN + k, "m", f"penetration at the {plating}'s breach"),
    (f"{which}_breach_energy", L.OUT_BREACH_E + k, "J", f"deformation energy at the {plating}'s breach"))]

#: columns stored as nullable booleans (the kernel's 1.0 / 0.0 / NaN)
BOOL_COLUMNS = frozenset(("outer_breach", "inner_breach"))
#: float columns where NaN means "does not apply" and is stored as null
NULL_COLUMNS = frozenset([n for n, *_ in PENETRATION_COLUMNS if n.startswith(("outer_breach_", "inner_breach_"))]
                         + ["destroyed_steel_volume", "minorsky_volume_energy", "pedersen_zhang_energy"])

PATH_COLUMNS = [
    ("path_x", "m", f"tip path in B's frame, x from midship, {L.PATH_N} points uniform in time over the contact"),
    ("path_y", "m", "tip path: depth below the side plane (same sampling as path_x)"),
]

_SHIP_TS = [("x", "m", "COG inertial x"), ("y", "m", "COG inertial y"), ("z", "m", "COG inertial z"),
            ("roll", "rad", "Euler angle φ"), ("pitch", "rad", "Euler angle θ"), ("yaw", "rad", "Euler angle ψ"),
            ("u", "m/s", "surge velocity, body frame"), ("v", "m/s", "sway velocity, body frame"),
            ("w", "m/s", "heave velocity, body frame"), ("p", "rad/s", "roll rate"), ("q", "rad/s", "pitch rate"),
            ("r", "rad/s", "yaw rate")]

TIMESERIES_COLUMNS = (
    [("t", L.TS_T, "s", "time")]
    + [(f"striking_{n}", L.TS_A + i, u, f"A: {d}") for i, (n, u, d) in enumerate(_SHIP_TS)]
    + [(f"struck_{n}", L.TS_B + i, u, f"B: {d}") for i, (n, u, d) in enumerate(_SHIP_TS)]
    + [("normal_force", L.TS_FN, "N", "contact force on B along the side's inward normal"),
       ("tangential_force", L.TS_FT, "N", "contact force on B in the side plane (magnitude)"),
       ("force_x", L.TS_FX, "N", "contact force on B, B frame x"),
       ("force_y", L.TS_FX + 1, "N", "contact force on B, B frame y"),
       ("force_z", L.TS_FX + 2, "N", "contact force on B, B frame z"),
       ("moment_x", L.TS_MX, "N m", "contact moment on B about its COG, B frame x"),
       ("moment_y", L.TS_MX + 1, "N m", "contact moment on B about its COG, B frame y"),
       ("moment_z", L.TS_MX + 2, "N m", "contact moment on B about its COG, B frame z"),
       ("penetration", L.TS_PEN, "m", "depth of the deepest bulb point below the side plane"),
       ("tip_x", L.TS_TIP_X, "m", "bulb tip, B frame, x from midship"),
       ("tip_y", L.TS_TIP_Y, "m", "bulb tip depth below the side plane"),
       ("deformation_energy", L.TS_E_DEF, "J", "cumulative contact work (normal + friction)"),
       ("friction_work", L.TS_E_FRIC, "J", "cumulative friction work"),
       ("kinetic_energy_striking", L.TS_E_KIN_A, "J", "kinetic energy of A"),
       ("kinetic_energy_struck", L.TS_E_KIN_B, "J", "kinetic energy of B"),
       ("radiation_damping_work_striking", L.TS_E_RAD_A, "J", "cumulative radiation damping work on A"),
       ("radiation_damping_work_struck", L.TS_E_RAD_B, "J", "cumulative radiation damping work on B"),
       ("drag_work_striking", L.TS_E_DRAG_A, "J", "cumulative drag work on A"),
       ("drag_work_struck", L.TS_E_DRAG_B, "J", "cumulative drag work on B"),
       ("restoring_energy", L.TS_E_REST, "J", "energy stored in hydrostatic restoring"),
       ("sloshing_energy", L.TS_E_SLOSH, "J", "sloshing energy"),
       ("bending_energy", L.TS_E_BEND, "J", "hull-girder bending energy"),
       ("energy_balance_error", L.TS_BALANCE, "1", "relative energy balance residual"),
       ("bending_coordinate", L.TS_BEAM_P, "m", "modal coordinate p of B's first horizontal bending mode"),
       ("bending_velocity", L.TS_BEAM_PD, "m/s", "ṗ"),
       ("bending_deflection", L.TS_BEND_DEFL, "m", "bending deflection of B's side at the contact, φ(x_c)·p"),
       ("struck_v_midship", L.TS_V_MID, "m/s", "B's sway velocity at midship, bending included"),
       ("sloshing_wave_ratio", L.TS_WAVE, "1", "largest sloshing wall elevation / tank freeboard")]
)

COMMON_FIELDS = [
    pa.field("case_id", pa.int64(), metadata={"unit": "1", "description": "case number"}),
    pa.field("status", pa.string(), metadata={"unit": "1", "description": "ok or a failure code"}),
]


def _field(name, unit, desc, typ=pa.float64()):
    return pa.field(name, typ, metadata={"unit": unit, "description": desc})


def energy_schema() -> pa.Schema:
    return pa.schema(COMMON_FIELDS + [_field(n, u, d) for n, _, u, d in ENERGY_COLUMNS]
                     + [_field(n, u, d) for n, u, d in DECOUPLED_COLUMNS])


def penetration_schema() -> pa.Schema:
    return pa.schema(COMMON_FIELDS + [_field(n, u, d, pa.bool_() if n in BOOL_COLUMNS else pa.float64())
                                      for n, _, u, d in PENETRATION_COLUMNS]
                     + [_field(n, u, d, pa.list_(pa.float64())) for n, u, d in PATH_COLUMNS])


def timeseries_schema() -> pa.Schema:
    return pa.schema([pa.field("case_id", pa.int64(), metadata={"unit": "1", "description": "case number"})]
                     + [_field(n, u, d) for n, _, u, d in TIMESERIES_COLUMNS])


def provenance(meta: dict) -> dict[bytes, bytes]:
    """File metadata: every value JSON-encoded under the key ``collsim``."""
    return {b"collsim": json.dumps(meta, sort_keys=True).encode()}


def status_names(codes: np.ndarray) -> list[str]:
    return [L.STATUS_NAMES[int(c)] for c in codes]


def energy_table(case_id, status, out, decoupled, meta) -> pa.Table:
    """``decoupled``: the DECOUPLED_COLUMNS as arrays (collsim.decoupled.decoupled_columns)."""
    cols = [pa.array(np.asarray(case_id, dtype=np.int64)), pa.array(status_names(status), pa.string())]
    cols += [pa.array(out[:, slot]) for _, slot, _, _ in ENERGY_COLUMNS]
    cols += [_column(n, np.asarray(decoupled[n], dtype=float)) for n, _, _ in DECOUPLED_COLUMNS]
    return pa.Table.from_arrays(cols, schema=energy_schema().with_metadata(provenance(meta)))


def _column(name: str, values: np.ndarray) -> pa.Array:
    """A result column from its float slot: booleans and "does not apply" floats with NaN as null."""
    values = np.ascontiguousarray(values)
    if name in BOOL_COLUMNS:
        return pa.array(values == 1.0, pa.bool_(), mask=np.isnan(values))
    if name in NULL_COLUMNS:
        return pa.array(values, mask=np.isnan(values))
    return pa.array(values)


def penetration_table(case_id, status, out, path, meta) -> pa.Table:
    cols = [pa.array(np.asarray(case_id, dtype=np.int64)), pa.array(status_names(status), pa.string())]
    cols += [_column(name, out[:, slot]) for name, slot, _, _ in PENETRATION_COLUMNS]
    n, k = path.shape[0], path.shape[1]
    offsets = pa.array(np.arange(0, (n + 1) * k, k, dtype=np.int32))
    cols += [pa.ListArray.from_arrays(offsets, pa.array(np.ascontiguousarray(path[:, :, 0]).ravel())),
             pa.ListArray.from_arrays(offsets, pa.array(np.ascontiguousarray(path[:, :, 1]).ravel()))]
    return pa.Table.from_arrays(cols, schema=penetration_schema().with_metadata(provenance(meta)))


def timeseries_table(case_id: int, ts: np.ndarray, meta) -> pa.Table:
    cols = [pa.array(np.full(ts.shape[0], case_id, dtype=np.int64))]
    cols += [pa.array(np.ascontiguousarray(ts[:, slot])) for _, slot, _, _ in TIMESERIES_COLUMNS]
    return pa.Table.from_arrays(cols, schema=timeseries_schema().with_metadata(provenance(meta)))


def cases_table(cases, status, meta, units: dict | None = None) -> pa.Table:
    """One row per case: case_id, status, every swept key (dotted, float64), scenario_hash."""
    fields = list(COMMON_FIELDS)
    cols = [pa.array(cases.case_id.to_numpy(dtype=np.int64)), pa.array(status_names(status), pa.string())]
    for name in cases.columns:
        if name in ("case_id", "scenario_hash"):
            continue
        fields.append(_field(name, (units or {}).get(name, ""), f"swept scenario key {name}"))
        cols.append(pa.array(cases[name].to_numpy(dtype=float)))
    fields.append(pa.field("scenario_hash", pa.string(),
                           metadata={"unit": "1", "description": "hash of the case's full scenario"}))
    cols.append(pa.array(list(cases.scenario_hash), pa.string()))
    return pa.Table.from_arrays(cols, schema=pa.schema(fields).with_metadata(provenance(meta)))


def columns(table: str | None = None):
    """Every result column with its table, unit and meaning, as a DataFrame (``collsim columns``);
    ``table``: "energy", "penetration" or "timeseries" only."""
    import pandas as pd

    schemas = {"energy": energy_schema(), "penetration": penetration_schema(), "timeseries": timeseries_schema()}
    if table is not None and table not in schemas:
        raise ValueError(f"table must be one of {', '.join(schemas)}, not {table!r}")
    rows = []
    for name, schema in schemas.items():
        if table is not None and name != table:
            continue
        for f in schema:
            md = f.metadata or {}
            rows.append({"table": name, "column": f.name, "type": str(f.type),
                         "unit": md.get(b"unit", b"").decode(), "description": md.get(b"description", b"").decode()})
    return pd.DataFrame(rows)


def attach_units(df, arrow_schemas) -> None:
    """Put the columns' units and meanings where pandas carries them: ``df.attrs["units"]`` and
    ``df.attrs["descriptions"]`` (dicts by column name)."""
    units, desc = {}, {}
    for schema in arrow_schemas:
        for f in schema:
            md = f.metadata or {}
            if f.name in df.columns and f.name not in units:
                units[f.name] = md.get(b"unit", b"").decode()
                desc[f.name] = md.get(b"description", b"").decode()
    df.attrs["units"] = units
    df.attrs["descriptions"] = desc
