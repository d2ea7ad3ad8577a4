"""Single-run API: ``simulate(scenario)`` → :class:`Result` with pandas tables.

    >>> import collsim
    >>> res = collsim.simulate(collsim.load_scenario("scenarios/model_scale_oblique_60.toml"))
    >>> res.energy[["deformation_energy", "plastic_energy"]]
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from . import __version__
from .bows import glancing_angle
from .hydro.sloshing import SHALLOW_RATIO
from .io import energy_table, penetration_table, timeseries_table, write_table_atomic
from .errors import ScenarioError
from .io.schema import attach_units
from .kernels import layout as L
from .kernels.layout import MEMBER_TYPES
from .model import Scenario
from .model._fields import IdentityMemo
from .decoupled import decoupled_columns
from .pack import n_steps, pack_batch


class CollsimWarning(UserWarning):
    """A scenario runs, but something in it is outside the model's scope or suspicious."""


def preflight(scenario: Scenario, memo: IdentityMemo | None = None) -> list[str]:
    """Warnings about a valid scenario that the user should know of (printed by the CLI).  ``memo``:
    shared by the cases of a sweep, it keeps the part that depends on the ships, the environment and
    the solver only once per set of those (frozen) objects."""
    objs = (scenario.striking, scenario.struck, scenario.environment, scenario.solver)
    lim, ships = (memo.get(objs, lambda: _ship_warnings(scenario)) if memo is not None
                  else _ship_warnings(scenario))
    out = []
    if scenario.collision.angle < 3.2:
        out.append(f"collision.angle = {scenario.collision.angle:g}: degrees are expected; this looks like radians")
    if not lim < scenario.collision.angle < 180.0 - lim:
        out.append(f"collision.angle = {scenario.collision.angle:g}: at this angle the bow meets the side first "
                   f"with a part that is not described (the rim of the bulb, the end of the lines); this bow "
                   f"covers {lim:.3g}° < β < {180 - lim:.4g}°, and the case ends with status glancing_angle")
    period, dt = scenario.contact_period, scenario.time_step
    if dt > period / 40:
        out.append(f"solver.time_step = {dt:g} s gives only {period / dt:.0f} steps per contact period "
                   f"({period:.3g} s); results may not be converged")
    sol = scenario.solver
    if sol.end_dwell > 0.0 and sol.time_step is None:
        out.append(f"solver.end_dwell = {sol.end_dwell:g} at the default time step ({dt:.3g} s): a second impact "
                   f"that crushes only a little past the first one's depth needs about a quarter of that step "
                   f"for its energy within 0.1 % (docs/model.md §7); check the energies with a smaller "
                   f"solver.time_step")
    return out + ships


def _ship_warnings(scenario: Scenario) -> tuple[float, list[str]]:
    """(the striking bow's glancing-angle limit [deg], the warnings on the ships' tanks and sections)."""
    out = []
    if scenario.solver.sloshing:
        for ship in (scenario.striking, scenario.struck):
            for i, t in enumerate(ship.tanks):
                if 0.0 < t.filling < 1.0:
                    ratio = t.filling * t.size[2] / max(t.size[0], t.size[1])
                    if ratio < SHALLOW_RATIO:
                        out.append(f"{ship.key}.tanks.{i}.filling: water depth / tank length = {ratio:.3f} < "
                                   f"{SHALLOW_RATIO}: shallow-water sloshing is outside the linear model's range")
    if scenario.solver.radiation == "memory":
        rho = scenario.environment.water_density
        for ship in (scenario.striking, scenario.struck):
            vol = ship.section_volume()
            if vol is not None and abs(vol * rho / ship.mass - 1.0) > 0.10:
                out.append(f"{ship.key}.sections: the sections displace {vol * rho:.4g} kg, the mass is "
                           f"{ship.mass:.4g} kg ({100 * (vol * rho / ship.mass - 1):+.0f} %); the radiation "
                           f"coefficients follow the sections")
    return glancing_angle(scenario.striking), out


@dataclass
class Result:
    """Outcome of one case: status, energy and penetration rows, time series."""

    scenario: Scenario
    status: str
    energy: pd.DataFrame
    penetration: pd.DataFrame
    timeseries: pd.DataFrame
    meta: dict = field(default_factory=dict)
    _tables: dict = field(default_factory=dict, repr=False)
    #: whether the time series was recorded (``simulate(..., timeseries=False)`` leaves it empty)
    recorded: bool = True

    def write(self, out_dir: str | Path) -> list[Path]:
        """Write energy.parquet, penetration.parquet and, when it was recorded, timeseries.parquet
        (each atomically); without a time series a stale timeseries.parquet of an earlier run in
        the folder is removed, so that the folder holds one run."""
        out_dir = Path(out_dir)
        names = ("energy", "penetration", "timeseries") if self.recorded else ("energy", "penetration")
        written = [write_table_atomic(self._tables[name], out_dir / f"{name}.parquet") for name in names]
        if not self.recorded:
            (out_dir / "timeseries.parquet").unlink(missing_ok=True)
        return written

    def summary(self) -> str:
        """A readable multi-line summary of the case."""
        e = self.energy.iloc[0]
        p = self.penetration.iloc[0]
        s = self.scenario
        avail = e.available_energy
        pct = (lambda v: f"{100 * v / avail:5.1f} %") if avail > 0 else (lambda v: "")
        rad = e.radiation_damping_work_striking + e.radiation_damping_work_struck
        drag = e.drag_work_striking + e.drag_work_struck
        lines = [
            f"collsim {__version__} — {s.name or 'scenario'}  [{s.hash}]",
            f"  angle {s.collision.angle:g}°, eccentricity {s.collision.eccentricity:g} L_B, "
            f"speed {s.collision.speed:g} m/s, radiation {s.solver.radiation}, "
            f"time step {s.time_step:.4g} s",
            f"status            {self.status}",
            "energy [J]",
            f"  available         {avail:12.5g}",
            f"  deformation       {e.deformation_energy:12.5g}  {pct(e.deformation_energy)}   (total, max over time)",
            f"    plastic         {e.plastic_energy:12.5g}  {pct(e.plastic_energy)}",
            f"    elastic         {e.elastic_energy:12.5g}  {pct(e.elastic_energy)}",
            f"    of which friction {e.friction_work:10.5g}  {pct(e.friction_work)}",
            f"  crushing work     {e.crushing_work:12.5g}  (pressure × crushed volume "
            f"{sum(e[f'member_energy_{m}'] for m in MEMBER_TYPES):.5g}: the contact's resolution check)",
            "  where the available energy is at the end (adds up to 100 % with the residual)",
            f"    plastic work    {e.plastic_energy:12.5g}  {pct(e.plastic_energy)}",
            f"    kinetic, striking {e.kinetic_energy_striking:10.5g}  {pct(e.kinetic_energy_striking)}",
            f"    kinetic, struck {e.kinetic_energy_struck:12.5g}  {pct(e.kinetic_energy_struck)}",
            f"    radiation damping {rad:10.5g}  {pct(rad)}",
            f"    drag            {drag:12.5g}  {pct(drag)}",
            f"    restoring       {e.restoring_energy:12.5g}  {pct(e.restoring_energy)}",
            f"    sloshing        {e.sloshing_energy:12.5g}  {pct(e.sloshing_energy)}",
            f"    hull bending    {e.bending_energy:12.5g}  {pct(e.bending_energy)}",
            f"    residual        {e.energy_balance_error * avail:12.3g}  {pct(e.energy_balance_error * avail)}"
            f"   (balance error {e.energy_balance_error:.3e}, max over run {e.max_energy_balance_error:.3e})",
            f"  decoupled         Zhang {e.zhang_energy:.5g}, Minorsky {e.minorsky_energy:.5g}",
            *([f"  energy–volume     on {e.destroyed_steel_volume:.4g} m³ of destroyed steel: Pedersen–Zhang "
               f"{e.pedersen_zhang_energy:.5g}, Minorsky {e.minorsky_volume_energy:.5g} (crushing work "
               f"{e.crushing_work:.5g})"] if pd.notna(e.destroyed_steel_volume) else []),
            *_damage_lines(e, p, s.struck.side)]
        return "\n".join(lines)


def _damage_lines(e, p, side) -> list[str]:
    """The damage part of the run summary: penetration, the breach of each plating the side has, the
    energy per member type of a layered side, the damage box, forces and the path."""
    lines = ["damage", f"  max penetration   {p.max_penetration:12.5g} m"]
    for which in ("outer", "inner"):
        plating = {"outer": "outer shell", "inner": "inner hull"}[which]
        flag = p[f"{which}_breach"]
        if flag is None or (isinstance(flag, float) and math.isnan(flag)):
            continue
        lines.append(f"  {plating + ' breached':17} {'yes' if flag else 'no':>12}" + (
            f"  at t = {p[f'{which}_breach_time']:.4g} s, penetration {p[f'{which}_breach_penetration']:.4g} m, "
            f"deformation energy {p[f'{which}_breach_energy']:.5g} J" if flag else ""))
    if side.model != "homogeneous":
        lines.append("  energy per member " + ", ".join(f"{m} {e[f'member_energy_{m}']:.4g} J" for m in MEMBER_TYPES
                                                       if e[f"member_energy_{m}"] > 0.0))
    return lines + [
        f"  crushed volume    {p.crushed_volume:12.5g} m³",
        f"  damage box        x {p.damage_x_min:.4g} … {p.damage_x_max:.4g} m from midship "
        f"(length {p.damage_length:.4g} m), z {p.damage_z_min:.4g} … {p.damage_z_max:.4g} m above keel",
        f"  tip at end        x {p.tip_x_end:.4g} m, depth {p.tip_y_end:.4g} m",
        f"  peak forces       normal {p.max_normal_force:.5g} N, tangential {p.max_tangential_force:.5g} N",
        f"  contact duration  {p.contact_duration:.4g} s   (run ended at {p.end_time:.4g} s)",
        f"  sliding distance  {p.sliding_distance:.4g} m",
        f"  DP5 max error     {e.max_error_estimate:.3g}  (scaled; <= 1 means RK45 defaults would accept)",
    ]


def _meta(scenario: Scenario) -> dict:
    return {"collsim_version": __version__, "scenario_hash": scenario.hash, "scenario_name": scenario.name,
            "scenario": scenario.to_dict(), "time_step": scenario.time_step, "max_duration": scenario.max_duration,
            "seed": None}


#: the most rows a run's time series may have (53 columns: 424 MB)
MAX_TS_ROWS = 1_000_000


def simulate(scenario: Scenario, *, timeseries: bool = True, case_id: int = 0) -> Result:
    """Run one scenario with the compiled kernel; returns its result tables as DataFrames."""
    from .kernels.case import simulate_case

    interval = scenario.solver.output_interval
    if timeseries and n_steps(scenario) // interval > MAX_TS_ROWS:
        need = -(-n_steps(scenario) // MAX_TS_ROWS)
        raise ScenarioError("solver.output_interval", f"the time series would have {n_steps(scenario) // interval:,} "
                            f"rows, more than the {MAX_TS_ROWS:,} a run records", interval,
                            f">= {need} (or run without the time series: --no-timeseries)")
    for msg in preflight(scenario):
        warnings.warn(msg, CollsimWarning, stacklevel=2)
    packed = pack_batch([scenario])
    out = np.zeros(L.N_OUT)
    path = np.zeros((L.PATH_N, 2))
    n_rows = (n_steps(scenario) // interval + 2) if timeseries else 0
    ts = np.zeros((n_rows, L.N_TS))
    sa = packed.ship_table[packed.ship_a[0]]
    sb = packed.ship_table[packed.ship_b[0]]
    code = simulate_case(sa, sb, packed.case_table[0], packed.osc_table, packed.mem_table, packed.ss_table,
                         packed.bow_table, out, path, ts)
    ts = ts[: int(out[L.OUT_TS_ROWS])]
    meta = _meta(scenario)
    status = np.array([code])
    tables = {
        "energy": energy_table([case_id], status, out[None, :], decoupled_columns([scenario], out[None, :]), meta),
        "penetration": penetration_table([case_id], status, out[None, :], path[None], meta),
        "timeseries": timeseries_table(case_id, ts, meta),
    }
    frames = {k: v.to_pandas() for k, v in tables.items()}
    for k, frame in frames.items():
        attach_units(frame, [tables[k].schema])
    return Result(scenario=scenario, status=L.STATUS_NAMES[code], energy=frames["energy"],
                  penetration=frames["penetration"], timeseries=frames["timeseries"], meta=meta, _tables=tables,
                  recorded=bool(timeseries))


