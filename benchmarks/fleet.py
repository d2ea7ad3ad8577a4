"""Fleet throughput: a sweep whose every case has its own striking ship against the same sweep with one
ship (issue: at most twice as long).

    .venv/bin/python -m benchmarks.fleet                 # 10 000 cases (a few minutes on 2 cores)
    .venv/bin/python -m benchmarks.fleet --samples 500   # quicker

Both sweeps are ``scenarios/sweep_fleet.toml`` with ``samples`` cases: the fleet draws each striking
ship's length (every other particular scaled with it, so the fleet has one hull shape), the single-ship
sweep pins the length to the base's 80.15 m (a one-value discrete distribution: the same uniform
numbers, hence the same angles, locations and speed fractions).  Each is timed end to end — planning
and validating every case, packing (hydrodynamics, sloshing, bows per distinct ship), the kernel,
writing Parquet — after a warm-up that puts the hull shapes in the cache, alternately, best of
``--repeats``.

A third sweep, ``--shape-samples`` cases (0: skip it), is the fleet with its ships' loading varied as
well: each striking ship's draught (and displacement) drawn between 75 % and 100 % of the scaled
design draught, so that every case has a hull shape of its own (B/T differs), with
``solver.hull_coefficients = "interpolated"`` — what a fleet of different shapes costs per ship
(the hull's coefficients from the section table, its retardation functions transformed and fitted).
"""
from __future__ import annotations

import argparse
import copy
import os
import tempfile
import time
from pathlib import Path

from collsim.design import load_sweep, sweep_from_dict
from collsim.model.scenario import read_toml
from collsim.runner import run_sweep

ROOT = Path(__file__).resolve().parents[1]


def _fleet_source(samples: int) -> dict:
    """scenarios/sweep_fleet.toml as a dict, with ``samples`` cases in chunks of 1024."""
    src = copy.deepcopy(load_sweep(ROOT / "scenarios" / "sweep_fleet.toml").source)
    src["base"] = str(ROOT / "scenarios" / src["base"])
    src["sweep"].update(samples=samples, chunk_size=1024)
    return src


def sweeps(samples: int):
    src = _fleet_source(samples)
    one = copy.deepcopy(src)
    one["sweep"]["parameters"]["striking.length"] = {"distribution": "discrete", "values": [80.15]}
    return sweep_from_dict(src), sweep_from_dict(one)


def shapes_sweep(samples: int, seed: int = 2028):
    """The fleet with each ship's loading drawn too: a hull shape per case, interpolated coefficients."""
    src = _fleet_source(samples)
    base = read_toml(src["base"])
    base.setdefault("solver", {})["hull_coefficients"] = "interpolated"
    src["base"] = base
    src["sweep"]["seed"] = seed
    src["sweep"]["parameters"]["var.load"] = {"distribution": "uniform", "low": 0.75, "high": 1.0}
    src["sweep"]["derived"]["striking.draught"] = "2.1 * var.scale * var.load"
    src["sweep"]["derived"]["striking.mass"] = "1.1304e6 * var.scale^3 * var.load"
    return sweep_from_dict(src)


def timed(sw) -> tuple[float, int]:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        rep = run_sweep(sw, Path(tmp) / "out", progress=False)
        return time.perf_counter() - t0, rep.status_counts.get("ok", 0)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks.fleet", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, default=10_000)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--shape-samples", type=int, default=500)
    args = ap.parse_args(argv)
    fleet, one = sweeps(args.samples)
    small_fleet, small_one = sweeps(64)
    timed(small_fleet)
    timed(small_one)                                   # compile, and the hull shapes into the cache
    best = {"fleet": float("inf"), "one ship": float("inf")}
    ok = {}
    for _ in range(args.repeats):
        for name, sw in (("one ship", one), ("fleet", fleet)):
            t, ok[name] = timed(sw)
            best[name] = min(best[name], t)
    print(f"{args.samples} cases end to end (best of {args.repeats}; ok cases in brackets):")
    for name in ("one ship", "fleet"):
        print(f"  {name:9} {best[name]:8.1f} s  {args.samples / best[name]:7.0f} cases/s  ({ok[name]} ok)")
    print(f"  fleet / one ship: {best['fleet'] / best['one ship']:.2f} (target ≤ 2)")
    if args.shape_samples:
        n = args.shape_samples
        with tempfile.TemporaryDirectory() as cache:   # every shape new, none on disk from an earlier run
            before = os.environ.get("COLLSIM_CACHE_DIR")
            os.environ["COLLSIM_CACHE_DIR"] = cache
            try:
                t, n_ok = timed(shapes_sweep(n))
            finally:
                if before is None:
                    os.environ.pop("COLLSIM_CACHE_DIR")
                else:
                    os.environ["COLLSIM_CACHE_DIR"] = before
        print(f"{n} cases, each with a hull shape of its own (draught 75–100 %, interpolated coefficients), "
              f"cold cache, once:\n  shapes    {t:8.1f} s  {n / t:7.1f} cases/s  ({n_ok} ok): "
              f"{1000 * (t / n - best['fleet'] / args.samples):.0f} ms more per case than the one-shape fleet")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
