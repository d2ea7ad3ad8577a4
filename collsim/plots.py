"""Figures of one run (PNG, headless matplotlib): what a user would rather look at than read.

- ``force_penetration.png``: normal and tangential contact force vs penetration;
- ``time_histories.png``: contact forces, penetration and both ships' velocities vs time;
- ``energy_distribution.png``: the energy components vs time as a stacked area (like the thesis's
  energy-distribution figures), with the available energy as a line;
- ``penetration_path.png``: the bulb tip's path in B's frame (x from midship vs depth into the
  side) with the decoupled straight indentation for comparison.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def write_plots(result, out_dir: str | Path) -> list[Path]:
    """Write the four figures of ``result`` (a :class:`collsim.single.Result`) into ``out_dir``."""
    from .decoupled import decoupled_damage, zhang

    plt = _plt()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ts = result.timeseries
    if len(ts) == 0:
        raise ValueError("plots need the time series: simulate(..., timeseries=True)")
    scn = result.scenario
    title = scn.name or "collsim run"
    paths = []

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(ts.penetration * 1e3, ts.normal_force, label="normal")
    ax.plot(ts.penetration * 1e3, ts.tangential_force, label="tangential")
    ax.set_xlabel("penetration [mm]")
    ax.set_ylabel("contact force on the struck ship [N]")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend()
    paths.append(_save(fig, out_dir / "force_penetration.png", plt))

    fig, axes = plt.subplots(3, 1, figsize=(6.4, 7.5), sharex=True)
    axes[0].plot(ts.t, ts.normal_force, label="normal")
    axes[0].plot(ts.t, ts.tangential_force, label="tangential")
    axes[0].set_ylabel("force [N]")
    axes[0].legend()
    axes[1].plot(ts.t, ts.penetration * 1e3)
    axes[1].set_ylabel("penetration [mm]")
    for col, lab in (("striking_u", "A surge u"), ("striking_v", "A sway v"), ("struck_u", "B surge u"),
                     ("struck_v", "B sway v")):
        axes[2].plot(ts.t, ts[col], label=lab)
    axes[2].set_ylabel("velocity, body frame [m/s]")
    axes[2].set_xlabel("time [s]")
    axes[2].legend(fontsize=8, ncol=2)
    for a in axes:
        a.grid(alpha=0.3)
    axes[0].set_title(title, fontsize=9)
    paths.append(_save(fig, out_dir / "time_histories.png", plt))

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    parts = [("kinetic, striking", ts.kinetic_energy_striking), ("kinetic, struck", ts.kinetic_energy_struck),
             ("deformation (normal)", ts.deformation_energy - ts.friction_work),
             ("friction", ts.friction_work),
             ("drag", ts.drag_work_striking + ts.drag_work_struck), ("restoring", ts.restoring_energy),
             ("radiation damping", ts.radiation_damping_work_striking + ts.radiation_damping_work_struck),
             ("sloshing", ts.sloshing_energy), ("bending", ts.bending_energy)]
    parts = [(lab, np.asarray(v)) for lab, v in parts if np.abs(np.asarray(v)).max() > 0]
    ax.stackplot(ts.t, *[v for _, v in parts], labels=[lab for lab, _ in parts], alpha=0.85)
    ax.axhline(result.energy.available_energy.iloc[0], color="k", lw=1, ls="--", label="available")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("energy [J]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8, loc="lower left")
    paths.append(_save(fig, out_dir / "energy_distribution.png", plt))

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    pen = result.penetration.iloc[0]
    ax.plot(np.asarray(pen.path_x) * 1e3, np.asarray(pen.path_y) * 1e3, label="coupled (bulb tip)")
    z = zhang(scn)
    depth, length = decoupled_damage(scn, z.normal)
    x0 = np.asarray(pen.path_x)[0] * 1e3 if len(pen.path_x) else 0.0
    y0 = np.asarray(pen.path_y)[0] * 1e3 if len(pen.path_y) else 0.0
    ax.plot([x0, x0], [y0, y0 + depth * 1e3], "--", label="decoupled (Zhang, normal indentation)")
    ax.axhline(0.0, color="grey", lw=0.8)
    ax.invert_yaxis()
    ax.set_xlabel("x of B from midship [mm]")
    ax.set_ylabel("depth into the side [mm]")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    paths.append(_save(fig, out_dir / "penetration_path.png", plt))
    return paths


def _save(fig, path: Path, plt) -> Path:
    import os
    import tempfile

    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".png", dir=path.parent)
    os.close(fd)
    fig.tight_layout()
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)
    return path
