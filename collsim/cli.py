"""Command-line interface (thin: parse, call the library, map CollsimError to exit code 2).

    collsim run SCENARIO --out DIR      simulate one scenario, write Parquet tables, print a summary
    collsim validate SCENARIO           check a scenario file and print its derived settings
"""
from __future__ import annotations

import sys
import traceback
import warnings
from pathlib import Path

import click

from . import __version__
from .errors import CollsimError


class _Ctx:
    debug = False


def _fail(exc: BaseException, debug: bool) -> None:
    if debug:
        traceback.print_exception(exc)
    click.echo(f"error: {exc}", err=True)
    sys.exit(getattr(exc, "exit_code", 2))


def _guard(fn):
    """Map CollsimError to a one-line message and exit code 2; --debug shows the traceback."""
    import functools

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        debug = click.get_current_context().find_root().params.get("debug", False)
        try:
            return fn(*args, **kwargs)
        except CollsimError as exc:
            _fail(exc, debug)
    return wrapper


def _load(path: str):
    from .model import load_scenario
    from .pack import pack_batch

    scn = load_scenario(path)
    pack_batch([scn])          # runs the packing-time checks (stability, …) before anything is written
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
@click.option("--quiet", is_flag=True, help="Print nothing but errors.")
@_guard
def run(scenario: str, out_dir: str, no_timeseries: bool, quiet: bool) -> None:
    """Simulate one SCENARIO (a .toml file) and write its result tables to --out."""
    from .single import CollsimWarning, simulate

    scn = _load(scenario)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CollsimWarning)
        res = simulate(scn, timeseries=not no_timeseries)
    for w in caught:
        click.echo(f"warning: {w.message}", err=True)
    paths = res.write(Path(out_dir))
    if not quiet:
        click.echo(res.summary())
        click.echo("wrote " + ", ".join(str(p) for p in paths))


@main.command()
@click.argument("scenario", type=click.Path(dir_okay=False))
@_guard
def validate(scenario: str) -> None:
    """Check a SCENARIO file; print its hash and derived solver settings."""
    from .single import preflight

    scn = _load(scenario)
    click.echo(f"{scenario}: valid  [{scn.hash}]")
    click.echo(f"  time step {scn.time_step:.4g} s, max duration {scn.max_duration:.4g} s, "
               f"contact period {scn.contact_period:.4g} s, contact stiffness {scn.contact_stiffness:.4g} N/m")
    for msg in preflight(scn):
        click.echo(f"warning: {msg}", err=True)


if __name__ == "__main__":  # pragma: no cover
    main()
