"""Figures of one run (PNG, headless matplotlib): what a user would rather look at than read.

- ``force_penetration.png``: normal and tangential contact force vs penetration;
- ``time_histories.png``: contact forces, penetration and both ships' velocities vs time;
- ``energy_distribution.png``: the energy components vs time as a stacked area (like the thesis's
  energy-distribution figures), with the available energy as a line;
- ``penetration_path.png``: the bulb tip's path in B's frame (x from midship vs depth into the
  side) with the decoupled straight indentation for comparison.
"""
from __future__ import annotations

import math

from pathlib import Path

import numpy as np


#: the figures of one run (``collsim run --plot``)
RUN_FIGURES = ("force_penetration.png", "time_histories.png", "energy_distribution.png", "penetration_path.png")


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

    paths.append(_force_penetration(result, ts, title, plt, out_dir))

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
    _path_limits(ax, np.r_[np.asarray(pen.path_x) * 1e3, x0], np.r_[np.asarray(pen.path_y) * 1e3, 0.0, y0 + depth * 1e3])
    ax.set_xlabel("x of B from midship [mm]")
    ax.set_ylabel("depth into the side [mm]")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    paths.append(_save(fig, out_dir / "penetration_path.png", plt))
    return paths


def _force_penetration(result, ts, title, plt, out_dir: Path) -> Path:
    """Normal and tangential force over the penetration, with each breach marked where the penetration
    first reached the plating's depth."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    pen_mm = np.asarray(ts.penetration) * 1e3
    ax.plot(pen_mm, ts.normal_force, label="normal")
    ax.plot(pen_mm, ts.tangential_force, label="tangential")
    p = result.penetration.iloc[0]
    for which, name, marker in (("outer", "outer shell", "o"), ("inner", "inner hull", "s")):
        flag = p[f"{which}_breach"]
        if flag is None or not bool(flag) or (isinstance(flag, float) and math.isnan(flag)):
            continue
        depth = p[f"{which}_breach_penetration"] * 1e3
        i = int(np.argmax(pen_mm >= depth))
        ax.axvline(depth, color="grey", lw=0.8, ls=":")
        ax.plot([depth], [np.asarray(ts.normal_force)[i]], marker, color="crimson", ms=7,
                label=f"{name} breached, t = {p[f'{which}_breach_time']:.3g} s, "
                      f"{p[f'{which}_breach_energy']:.3g} J")
    ax.set_xlabel("penetration [mm]")
    ax.set_ylabel("contact force on the struck ship [N]")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, out_dir / "force_penetration.png", plt)


def _path_limits(ax, xs, ys) -> None:
    """Equal scales for the tip's path (it is a shape: x and depth in the same units), each axis at
    least as wide as the other's data span — a path straight into the side (the symmetric case, x
    constant to round-off) gets a sensible x range, not ±6e-9 mm. Depth grows downwards."""
    xs, ys = xs[np.isfinite(xs)], ys[np.isfinite(ys)]
    if not len(xs) or not len(ys):
        return
    span = max(np.ptp(xs), np.ptp(ys), 1e-9) * 1.1
    cx, cy = 0.5 * (xs.min() + xs.max()), 0.5 * (ys.min() + ys.max())
    ax.set_xlim(cx - 0.5 * span, cx + 0.5 * span)
    ax.set_ylim(cy + 0.5 * span, cy - 0.5 * span)
    ax.set_aspect("equal", adjustable="box")


def _save(fig, path: Path, plt) -> Path:
    from ._atomic import write_atomic

    fig.tight_layout()
    try:
        return write_atomic(path, lambda tmp: fig.savefig(tmp, dpi=110, format="png"), suffix=".png")
    finally:
        plt.close(fig)


def write_hydro_plots(name: str, hh, out_dir: str | Path) -> list[Path]:
    """A(ω), B(ω) and K(t) of one ship's strip-theory coefficients (``collsim hydro --plot``)."""
    plt = _plt()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    labels = {(1, 1): "sway 22", (2, 2): "heave 33", (3, 3): "roll 44", (4, 4): "pitch 55", (5, 5): "yaw 66"}
    fig, axes = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
    for (i, j), lab in labels.items():
        ref = max(np.max(np.abs(hh.A[:, i, j])), 1e-300)
        axes[0].plot(hh.omega, hh.A[:, i, j] / ref, label=lab)
        axes[1].plot(hh.omega, hh.B[:, i, j] / max(np.max(np.abs(hh.B[:, i, j])), 1e-300), label=lab)
    axes[0].set_ylabel("A(ω) / max")
    axes[1].set_ylabel("B(ω) / max")
    axes[1].set_xlabel("ω [rad/s]")
    axes[0].legend(fontsize=8)
    axes[0].set_title(f"{name}: strip-theory radiation coefficients", fontsize=9)
    paths = [_save(fig, out_dir / f"{name}_radiation_coefficients.png", plt)]
    t = hh.time_grid()
    k = hh.retardation(t)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for (i, j), lab in labels.items():
        ax.plot(t, k[:, i, j] / max(np.max(np.abs(k[:, i, j])), 1e-300), label=lab)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("K(t) / max")
    ax.set_xlim(0, t[-1] / 4)
    ax.legend(fontsize=8)
    ax.set_title(f"{name}: retardation functions", fontsize=9)
    paths.append(_save(fig, out_dir / f"{name}_retardation.png", plt))
    return paths


def write_damage_plots(ds, out_dir: str | Path) -> list[Path]:
    """``collsim damage DIR --plot OUT``: per damage quantity, its density (histogram) and its exceedance
    curve 1 − F with the DKW confidence band, against the reference distributions
    (:class:`collsim.damage.DamageStatistics`): damage_length.png, penetration.png, vertical_extent.png."""
    plt = _plt()
    out_dir = Path(out_dir)
    paths = []
    for column in dict.fromkeys(c.column for c in ds.comparisons):
        group = [c for c in ds.comparisons if c.column == column]
        v = group[0].values
        fig, (ax_d, ax_e) = plt.subplots(1, 2, figsize=(10.0, 4.0))
        ends = [c.reference.end for c in group if c.reference] + [float(v.max())]
        x = np.linspace(0.0, max(ends) * 1.05, 600)
        ax_d.hist(v, bins=min(40, max(5, int(np.sqrt(v.size)))), density=True, alpha=0.45, label=f"collsim ({v.size} cases)")
        xs = np.r_[0.0, v]
        exceed = np.r_[1.0, 1.0 - np.arange(1, v.size + 1) / v.size]
        ax_e.step(xs, exceed, where="post", label="collsim")
        band = group[0].band
        ax_e.fill_between(xs, np.clip(exceed - band, 0, 1), np.clip(exceed + band, 0, 1), step="post", alpha=0.2,
                          label=f"{100 * group[0].confidence:g} % band")
        for c in group:
            if c.reference is None:
                continue
            d, p = c.ks()
            lab = f"{c.reference.name} (KS D = {d:.3f})"
            ax_d.plot(x, c.reference.pdf(x), label=lab)
            ax_e.plot(x, 1.0 - c.reference.cdf(x), label=lab)
        ax_d.set_xlabel(group[0].quantity)
        ax_d.set_ylabel("probability density")
        ax_e.set_xlabel(group[0].quantity)
        ax_e.set_ylabel("probability of exceedance")
        ax_e.set_ylim(0.0, 1.02)
        for a in (ax_d, ax_e):
            a.grid(alpha=0.3)
            a.legend(fontsize=7)
        paths.append(_save(fig, out_dir / f"{column}.png", plt))
    return paths


#: the outputs ``collsim plot DIR`` draws against the swept keys, and as exceedance curves
SWEEP_OUTPUTS = (("deformation_energy", "deformation energy", "J"), ("max_penetration", "max. penetration", "m"),
                 ("damage_length", "damage length", "m"))


def write_sweep_plots(df, swept: list[str], out_dir: str | Path, units: dict | None = None) -> list[Path]:
    """``collsim plot DIR``: each main output against each swept key (``vs_<key>.png``, the ok cases
    as points, the others marked by status) and the exceedance curves of the outputs over the ok cases
    (``exceedance.png``)."""
    plt = _plt()
    out_dir = Path(out_dir)
    units = units or {}
    ok = df[df.status == "ok"]
    other = df[df.status != "ok"]
    paths = []
    for key in swept:
        fig, axes = plt.subplots(1, len(SWEEP_OUTPUTS), figsize=(4.2 * len(SWEEP_OUTPUTS), 3.6))
        for ax, (col, label, unit) in zip(axes, SWEEP_OUTPUTS):
            ax.plot(ok[key], ok[col], ".", ms=4, label=f"ok ({len(ok)})")
            for status, part in other.groupby("status"):
                ax.plot(part[key], part[col], "x", ms=5, label=f"{status} ({len(part)})")
            ax.set_xlabel(f"{key} [{units.get(key) or '–'}]")
            ax.set_ylabel(f"{label} [{unit}]")
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=7)
        paths.append(_save(fig, out_dir / f"vs_{key.replace('.', '_')}.png", plt))
    fig, axes = plt.subplots(1, len(SWEEP_OUTPUTS), figsize=(4.2 * len(SWEEP_OUTPUTS), 3.6))
    for ax, (col, label, unit) in zip(axes, SWEEP_OUTPUTS):
        v = np.sort(ok[col].dropna().to_numpy())
        if len(v):
            ax.step(np.r_[v[0], v], np.r_[1.0, 1.0 - np.arange(1, len(v) + 1) / len(v)], where="post")
        ax.set_xlabel(f"{label} [{unit}]")
        ax.set_ylabel(f"probability of exceedance ({len(v)} ok cases)")
        ax.grid(alpha=0.3)
    paths.append(_save(fig, out_dir / "exceedance.png", plt))
    return paths
