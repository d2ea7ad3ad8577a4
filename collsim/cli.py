"""Command-line interface (thin: parse, call the library, map CollsimError to exit code 2).

    collsim init FILE                   write a commented scenario file to start from
    collsim run SCENARIO --out DIR      simulate one scenario, write Parquet tables, print a summary
    collsim validate SCENARIO           check a scenario file and print its derived settings
    collsim compare SCENARIO [...]      coupled vs decoupled energies, depths and damage lengths
    collsim sweep SWEEP --out DIR       run a sweep into Parquet datasets and summarize it
    collsim summarize DIR               status counts and output quantiles of a sweep folder
    collsim damage DIR [--plot OUT]     damage statistics of a sweep against SOLAS and MARPOL
    collsim columns [TABLE]             the result columns with their units and meanings
    collsim plot DIR [--out FIGDIR]     a sweep's outputs against its swept keys, and exceedance curves
"""
from __future__ import annotations

import logging
import sys
import traceback
import warnings
from pathlib import Path

import click

from . import __version__
from .errors import CollsimError


def _fail(exc: BaseException, debug: bool) -> None:
    if debug:
        traceback.print_exception(exc)
    click.echo(f"error: {exc}", err=True)
    sys.exit(getattr(exc, "exit_code", 2))


def _guard(fn):
    """Map CollsimError to a one-line message and exit code 2; any other exception — a bug of
    collsim's, whatever the input — to one line that says so and exit code 1; --debug shows the
    traceback.  Click's own (usage errors, exits, aborts) pass through."""
    import functools

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        debug = click.get_current_context().find_root().params.get("debug", False)
        try:
            return fn(*args, **kwargs)
        except CollsimError as exc:
            _fail(exc, debug)
        except (click.exceptions.ClickException, click.exceptions.Exit, click.exceptions.Abort):
            raise
        except Exception as exc:
            if debug:
                traceback.print_exception(exc)
            click.echo(f"error: internal error, not a fault of the input ({type(exc).__name__}: {exc}); "
                       f"collsim {__version__} — please report it with the input and the output of --debug",
                       err=True)
            sys.exit(1)
    return wrapper


def _load(path: str, announce: bool = False):
    from .checks import check_scenario
    from .model import load_scenario

    _hydro_notices(announce)
    scn = load_scenario(path)
    check_scenario(scn)        # stability, liquid inertia, modes against the step: before anything is written
    return scn


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="collsim")
@click.option("--debug", is_flag=True, help="Show full tracebacks on errors.")
def main(debug: bool) -> None:
    """collsim: coupled ship-collision dynamics (Tabri 2010), compiled and run as a batch."""


@main.command()
@click.argument("scenario", type=click.Path(dir_okay=False))
@click.option("--out", "out_dir", type=click.Path(file_okay=False), required=True,
              help="Folder for energy.parquet, penetration.parquet, timeseries.parquet.")
@click.option("--no-timeseries", is_flag=True, help="Do not record the time series (faster).")
@click.option("--plot", is_flag=True, help="Also write PNG figures into --out.")
@click.option("--quiet", is_flag=True, help="Print nothing but errors.")
@_guard
def run(scenario: str, out_dir: str, no_timeseries: bool, plot: bool, quiet: bool) -> None:
    """Simulate one SCENARIO (a .toml file) and write its result tables to --out.

    \b
    Examples:
      collsim run scenarios/model_scale_oblique_60.toml --out results/oblique60 --plot
      collsim run my_collision.toml --out results/mine --no-timeseries --quiet
    """
    from .single import CollsimWarning, simulate

    if plot and no_timeseries:
        raise click.UsageError("--plot needs the time series; drop --no-timeseries")
    scn = _load(scenario, announce=not quiet)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CollsimWarning)
        res = simulate(scn, timeseries=not no_timeseries)
    for w in caught:
        click.echo(f"warning: {w.message}", err=True)
    from .plots import RUN_FIGURES

    out = Path(out_dir)
    earlier = [n for n in ("energy.parquet", "penetration.parquet", "timeseries.parquet", *RUN_FIGURES)
               if (out / n).exists()]
    paths = res.write(out)
    if plot:
        from .plots import write_plots

        paths += write_plots(res, out_dir)
    else:
        for name in RUN_FIGURES:                      # the folder holds one run: no figures of another
            (out / name).unlink(missing_ok=True)
    if earlier and not quiet:
        click.echo(f"note: {out_dir} held an earlier run ({', '.join(earlier)}); replaced by this one", err=True)
    if not quiet:
        click.echo(res.summary())
        click.echo("wrote " + ", ".join(str(p) for p in paths))


@main.command()
@click.argument("scenario", type=click.Path(dir_okay=False))
@_guard
def validate(scenario: str) -> None:
    """Check a SCENARIO file; print its hash and derived solver settings.

    \b
    Example:
      collsim validate scenarios/full_scale_inland_tanker_double_hull.toml
    """
    from .single import preflight

    scn = _load(scenario, announce=True)
    click.echo(f"{scenario}: valid  [{scn.hash}]")
    click.echo(f"  time step {scn.time_step:.4g} s, max duration {scn.max_duration:.4g} s, "
               f"contact period {scn.contact_period:.4g} s, contact stiffness {scn.contact_stiffness:.4g} N/m")
    for msg in preflight(scn):
        click.echo(f"warning: {msg}", err=True)


@main.command()
@click.argument("scenarios", nargs=-1, required=True, type=click.Path(dir_okay=False))
@_guard
def compare(scenarios) -> None:
    """Coupled vs decoupled (Zhang sticking/sliding, Minorsky) for one or more SCENARIOS.

    \b
    Example:
      collsim compare scenarios/model_scale_*.toml
    """
    from .compare import compare as _compare, format_table

    from .single import CollsimWarning

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CollsimWarning)
        rows = [_compare(_load(p, announce=True)) for p in scenarios]
    for w in caught:
        click.echo(f"warning: {w.message}", err=True)
    click.echo(format_table(rows))


@main.command()
@click.argument("scenario", type=click.Path(dir_okay=False))
@click.option("--plot", "plot_dir", type=click.Path(file_okay=False),
              help="Also draw A(ω), B(ω) and K(t) of both ships into PNG files in this folder.")
@_guard
def hydro(scenario, plot_dir) -> None:
    """Print each ship's strip-theory A(ω), B(ω), K(t), the Ogilvie check and the state-space fit
    quality: what radiation = "memory" uses."""
    from .hydro.strip import hull_hydro

    scn = _load(scenario, announce=True)
    env = scn.environment
    for ship in (scn.striking, scn.struck):
        hh = hull_hydro(ship, env.water_density, env.gravity, method=scn.solver.hull_coefficients)
        click.echo(_hydro_table(ship, hh, scn))
        if plot_dir:
            from .plots import write_hydro_plots

            for p in write_hydro_plots(ship.key, hh, plot_dir):
                click.echo(f"wrote {p}")


def _hydro_notices(show: bool) -> None:
    """Show (or not) the hydro layer's "computing the radiation coefficients of …" notices on stderr:
    a hull takes about 20 s the first time on a machine, and the user should know why."""
    log = logging.getLogger("collsim.hydro")
    if not any(isinstance(h, _EchoHandler) for h in log.handlers):
        log.addHandler(_EchoHandler())
        log.propagate = False
    log.setLevel(logging.INFO if show else logging.ERROR)


class _EchoHandler(logging.Handler):
    def emit(self, record):
        click.echo(record.getMessage(), err=True)


def _hydro_table(ship, hh, scenario) -> str:
    import numpy as np

    m = ship.mass
    src = f"{len(ship.sections)} given sections" if ship.sections else "sections estimated from C_B, C_M"
    lines = [f"{ship.key}: strip theory, {len(hh.stations)} Lewis stations ({src}), {len(hh.omega)} frequencies "
             f"{hh.omega[0]:.3g} … {hh.omega[-1]:.3g} rad/s",
             "  A∞ diagonal [kg; kg m² for roll, pitch, yaw]: "
             + ", ".join(f"A{i + 1}{i + 1} = {hh.A_inf[i, i]:.4g}" for i in range(6))
             + f"  (A∞22/m = {hh.A_inf[1, 1] / m:.3f})",
             f"  {'ω [rad/s]':>10}" + "".join(f"{k:>11}" for k in ("A22/m", "B22/m", "A33/m", "B33/m", "A44", "B44",
                                                                   "A66", "B66"))]
    for i in np.linspace(0, len(hh.omega) - 1, 12).astype(int):
        a, b = hh.A[i], hh.B[i]
        lines.append(f"  {hh.omega[i]:10.4g}" + "".join(f"{v:11.4g}" for v in (
            a[1, 1] / m, b[1, 1] / m, a[2, 2] / m, b[2, 2] / m, a[3, 3], b[3, 3], a[5, 5], b[5, 5])))
    t = hh.time_grid()
    k = hh.retardation(t)
    picks = np.linspace(0, len(t) - 1, 7).astype(int)
    lines.append("  K(t): " + "; ".join(f"t = {t[j]:.3g} s: K22 {k[j, 1, 1]:.3g}, K33 {k[j, 2, 2]:.3g}" for j in picks[:4]))
    err = hh.ogilvie_errors(t)
    lines.append("  Ogilvie check (max |A_Ogilvie − A| / max |A − A∞|): "
                 + ", ".join(f"{kk} {100 * v:.1f} %" for kk, v in err.items()))
    from .hydro.memory import MEMORY_ORDER, retardation_fits

    def khat(i, j):
        return hh.B[:, i, j] + 1j * hh.omega * (hh.A[:, i, j] - hh.A_inf[i, j])

    fits = []
    for (i, j), fit in retardation_fits(ship, scenario).items():
        scale = np.sqrt(np.max(np.abs(khat(i, i))) * np.max(np.abs(khat(j, j))))   # as the Ogilvie check
        e = np.sqrt(np.mean(np.abs(fit.response(hh.omega) - khat(i, j)) ** 2)) / max(scale, 1e-300)
        fits.append(f"{i + 1}{j + 1} {100 * e:.1f} %")
    lines.append(f"  state-space fit (order {MEMORY_ORDER}, RMS |K̂_fit(iω) − K̂(iω)| / max |K̂|): " + ", ".join(fits))
    return "\n".join(lines)


@main.command()
@click.argument("sweep_file", metavar="SWEEP", type=click.Path(dir_okay=False))
@click.option("--out", "out_dir", type=click.Path(file_okay=False), required=True,
              help="Folder for the datasets cases/, energy/, penetration/ and manifest.json.")
@click.option("--executor", type=click.Choice(["local", "dask"]), default="local", show_default=True,
              help="local: in-process on all cores; dask: one task per chunk on a Dask cluster.")
@click.option("--workers", type=click.IntRange(min=1), help="dask: start a local cluster of N worker processes.")
@click.option("--scheduler", help="dask: address of an existing scheduler (e.g. tcp://host:8786).")
@click.option("--resume", is_flag=True, help="Finish an interrupted sweep in --out (same sweep file).")
@click.option("--chunk-size", type=click.IntRange(min=1), help="Cases per part file (overrides the sweep file).")
@click.option("--threads", type=click.IntRange(min=1), help="local: kernel threads (default: all cores).")
@click.option("--quiet", is_flag=True, help="No progress bar and no summary.")
@_guard
def sweep(sweep_file, out_dir, executor, workers, scheduler, resume, chunk_size, threads, quiet):
    """Run a parametric or Monte Carlo SWEEP into Parquet datasets in --out, then summarize it.

    \b
    Examples:
      collsim sweep scenarios/sweep_monte_carlo.toml --out results/mc
      collsim sweep scenarios/sweep_monte_carlo.toml --out results/mc --resume     # after an interruption
      collsim sweep scenarios/sweep_fleet.toml --out results/fleet --executor dask --workers 4
    """
    from .design import load_sweep
    from .runner import run_sweep, summarize
    from .single import CollsimWarning

    if executor == "local" and (workers or scheduler):
        raise click.UsageError("--workers and --scheduler go with --executor dask")
    if workers and scheduler:
        raise click.UsageError("give --workers (start a local cluster) or --scheduler (connect), not both")
    _hydro_notices(not quiet)
    sw = load_sweep(sweep_file, chunk_size)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CollsimWarning)
        report = run_sweep(sw, out_dir, executor=executor, workers=workers, scheduler=scheduler, resume=resume,
                           threads=threads, progress=False if quiet else None)
    for w in caught:
        click.echo(f"warning: {w.message}", err=True)
    if not quiet:
        click.echo(report.text(status=False))        # the summary below has the status counts
        click.echo(summarize(out_dir))


@main.command()
@click.argument("out_dir", metavar="DIR", type=click.Path(file_okay=False))
@_guard
def summarize(out_dir):
    """Print status counts and the distribution of the main outputs of a sweep folder DIR.

    \b
    Example:
      collsim summarize results/mc
    """
    from .runner import summarize as _summarize

    click.echo(_summarize(out_dir))


@main.command()
@click.argument("path", type=click.Path(dir_okay=False))
@click.option("--force", is_flag=True, help="Replace an existing file.")
@_guard
def init(path, force):
    """Write a commented scenario file to PATH to start from (every key, its unit, default and rule).

    \b
    Example:
      collsim init my_collision.toml
      collsim validate my_collision.toml
      collsim run my_collision.toml --out results/mine --plot
    """
    from ._atomic import write_atomic
    from .errors import OutputError
    from .template import template

    p = Path(path)
    if p.exists() and not force:
        raise OutputError(f"{p}: exists; pass --force to replace it, or choose another name")
    text = template()
    try:
        write_atomic(p, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"), suffix=".toml")
    except OSError as exc:
        raise OutputError(f"{p}: cannot write it: {exc.strerror or exc}") from None
    click.echo(f"wrote {p}: edit it, then `collsim validate {p}`")


@main.command()
@click.argument("out_dir", metavar="DIR", type=click.Path(file_okay=False))
@click.option("--out", "fig_dir", type=click.Path(file_okay=False), default=None,
              help="Folder for the figures (default: DIR/figures).")
@_guard
def plot(out_dir, fig_dir):
    """Draw a sweep folder DIR: each main output against each swept key, and the exceedance curves.

    \b
    Example:
      collsim plot results/mc               # → results/mc/figures/vs_collision_angle.png, exceedance.png, …
    """
    from .plots import write_sweep_plots
    from .runner import read_manifest, read_results

    df = read_results(out_dir)
    m = read_manifest(Path(out_dir))
    swept = [k for k in m.get("parameters", []) if k in df] + [k for k in m.get("derived", {}) if k in df]
    for path in write_sweep_plots(df, swept, fig_dir or Path(out_dir) / "figures", df.attrs.get("units")):
        click.echo(f"wrote {path}")


@main.command()
@click.argument("table", required=False, type=click.Choice(["energy", "penetration", "timeseries"]))
def columns(table):
    """List the result columns (of one TABLE, or all) with their units and meanings."""
    from .io.schema import columns as _columns

    df = _columns(table)
    for tab, part in df.groupby("table", sort=False):
        click.echo(f"{tab}:")
        width = max(len(c) for c in part.column)
        for r in part.itertuples():
            unit = f"[{r.unit}]" if r.unit else ""
            click.echo(f"  {r.column:{width}}  {unit:8} {r.description}")


@main.command()
@click.argument("out_dir", metavar="DIR", type=click.Path(file_okay=False))
@click.option("--plot", "plot_dir", type=click.Path(file_okay=False), default=None,
              help="Also draw each damage quantity's density and exceedance curve into this folder.")
@click.option("--status", "statuses", multiple=True, default=("ok",), show_default=True,
              help="Which cases count (repeat for several, e.g. --status ok --status bow_overrun).")
@_guard
def damage(out_dir, plot_dir, statuses):
    """Damage statistics of a sweep folder DIR against SOLAS and MARPOL.

    The non-dimensional damage length J = l/L, penetration z = t/B and vertical extent /D of the
    damaged cases, as empirical distributions with confidence bands, next to SOLAS II-1 Reg. 7-1's
    damage-length density and MARPOL's side-damage densities, with their Kolmogorov–Smirnov
    distance; and the breach probabilities where the side has platings.

    \b
    Example:
      collsim sweep scenarios/sweep_monte_carlo.toml --out results/mc
      collsim damage results/mc --plot results/mc/figures
    """
    from .damage import damage_statistics

    ds = damage_statistics(out_dir, statuses=statuses)
    click.echo(ds.text())
    if plot_dir is not None and ds.comparisons:
        for path in ds.plot(plot_dir):
            click.echo(f"wrote {path}")


if __name__ == "__main__":  # pragma: no cover
    main()
