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
"""
from __future__ import annotations

import argparse
import copy
import tempfile
import time
from pathlib import Path

from collsim.design import load_sweep, sweep_from_dict
from collsim.runner import run_sweep

ROOT = Path(__file__).resolve().parents[1]


def sweeps(samples: int):
    fleet = load_sweep(ROOT / "scenarios" / "sweep_fleet.toml")
    src = copy.deepcopy(fleet.source)
    src["base"] = str(ROOT / "scenarios" / src["base"])
    src["sweep"]["samples"] = samples
    src["sweep"]["chunk_size"] = 1024
    one = copy.deepcopy(src)
    one["sweep"]["parameters"]["striking.length"] = {"distribution": "discrete", "values": [80.15]}
    return sweep_from_dict(src), sweep_from_dict(one)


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
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
