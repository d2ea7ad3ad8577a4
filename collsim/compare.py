"""Coupled vs decoupled, case by case (the thesis's comparison tables)."""
from __future__ import annotations

import math
from dataclasses import dataclass

from .decoupled import decoupled_damage, minorsky, zhang


@dataclass(frozen=True)
class Comparison:
    name: str
    coupled_total: float
    coupled_plastic: float
    coupled_depth: float
    coupled_length: float
    zhang_energy: float
    zhang_sticking: float
    zhang_sliding: float
    sticking: bool
    critical_friction: float
    minorsky: float
    zhang_depth: float
    zhang_length: float
    minorsky_depth: float
    minorsky_length: float
    steel_volume: float = math.nan          # a double hull's destroyed steel [m³] and the energy–volume
    minorsky_volume: float = math.nan       #  methods on it [J] (NaN for other sides)
    pedersen_zhang: float = math.nan
    coupled_crushing: float = math.nan      # the coupled run's crushing work [J] (what the methods estimate)


def compare(scenario) -> Comparison:
    from .single import simulate

    res = simulate(scenario, timeseries=False)
    e, p = res.energy.iloc[0], res.penetration.iloc[0]
    z = zhang(scenario)
    m = minorsky(scenario)
    zd, zl = decoupled_damage(scenario, z.normal)
    md, ml = decoupled_damage(scenario, m)
    return Comparison(scenario.name, e.deformation_energy, e.plastic_energy, p.max_penetration, p.damage_length,
                      z.energy, z.energy_sticking, z.energy_sliding, z.sticking, z.critical_friction, m, zd, zl,
                      md, ml, _nan(e.destroyed_steel_volume), _nan(e.minorsky_volume_energy),
                      _nan(e.pedersen_zhang_energy), e.crushing_work)


def _nan(v) -> float:
    return math.nan if v is None or (isinstance(v, float) and math.isnan(v)) else float(v)


def format_table(rows: list[Comparison]) -> str:
    def rel(x, ref):
        return f"{100 * (x / ref - 1):+6.1f} %" if ref else "     –"

    out = []
    for c in rows:
        mode = "sticks" if c.sticking else "slides"
        out += [c.name,
                f"  {'model':30}{'energy [J]':>12}{'vs coupled':>12}{'depth [mm]':>12}{'length [mm]':>13}",
                f"  {'coupled, total':30}{c.coupled_total:12.4g}{'':>12}{c.coupled_depth * 1e3:12.2f}"
                f"{c.coupled_length * 1e3:13.2f}",
                f"  {'coupled, plastic':30}{c.coupled_plastic:12.4g}{rel(c.coupled_plastic, c.coupled_total):>12}",
                f"  {'Zhang, sticking':30}{c.zhang_sticking:12.4g}{rel(c.zhang_sticking, c.coupled_total):>12}",
                f"  {'Zhang, sliding':30}{c.zhang_sliding:12.4g}{rel(c.zhang_sliding, c.coupled_total):>12}",
                f"  {f'Zhang (μ0 = {c.critical_friction:.3g}: {mode})':30}{c.zhang_energy:12.4g}"
                f"{rel(c.zhang_energy, c.coupled_total):>12}{c.zhang_depth * 1e3:12.2f}{c.zhang_length * 1e3:13.2f}",
                f"  {'Minorsky':30}{c.minorsky:12.4g}{rel(c.minorsky, c.coupled_total):>12}"
                f"{c.minorsky_depth * 1e3:12.2f}{c.minorsky_length * 1e3:13.2f}"]
        if math.isfinite(c.steel_volume):
            out += [f"  on the coupled run's destroyed steel, {c.steel_volume:.4g} m³ (vs its crushing work, "
                    "friction and springback excluded):",
                    f"  {'coupled, crushing work':30}{c.coupled_crushing:12.4g}",
                    f"  {'Minorsky, 47.2 R_T + 32.7 MJ':30}{c.minorsky_volume:12.4g}"
                    f"{rel(c.minorsky_volume, c.coupled_crushing):>12}",
                    f"  {'Pedersen–Zhang, per member':30}{c.pedersen_zhang:12.4g}"
                    f"{rel(c.pedersen_zhang, c.coupled_crushing):>12}"]
        out.append("")
    return "\n".join(out).rstrip()
