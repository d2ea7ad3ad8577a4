"""Write, or compare against, a snapshot of every result table collsim produces for the shipped files.

    python tools/results_snapshot.py write DIR     run every scenario in scenarios/ and the example grid
                                                   sweep, store their tables in DIR
    python tools/results_snapshot.py check DIR     run them again and compare bit for bit
    python tools/results_snapshot.py check DIR --rtol 1e-12
                                                   … or to a relative tolerance (a change that moves
                                                   numbers by rounding only), with the largest
                                                   relative difference of each table that is not
                                                   identical

For refactors that must not change a number: take a snapshot before, check after.  Tables are
compared exactly (NaN equal to NaN) unless ``--rtol`` is given; the provenance metadata (version,
hashes) is not compared, nor are columns added since the snapshot (they are listed).
"""
from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

import collsim

ROOT = Path(__file__).resolve().parents[1]


def tables() -> dict[str, pd.DataFrame]:
    out = {}
    for path in sorted((ROOT / "scenarios").glob("*.toml")):
        if path.name.startswith("sweep_"):
            continue
        res = collsim.simulate(collsim.load_scenario(path))
        for name in ("energy", "penetration", "timeseries"):
            out[f"{path.stem}.{name}"] = getattr(res, name)
    with tempfile.TemporaryDirectory() as tmp:
        collsim.sweep(ROOT / "scenarios" / "sweep_grid.toml", Path(tmp) / "grid", progress=False)
        out["sweep_grid"] = collsim.read_results(Path(tmp) / "grid").sort_values("case_id").reset_index(drop=True)
    return out


def _largest_difference(df: pd.DataFrame, ref: pd.DataFrame) -> float:
    """The largest relative difference over the numeric columns of two tables of the same shape."""
    worst = 0.0
    for c in ref.columns:
        if pd.api.types.is_numeric_dtype(ref[c]) and pd.api.types.is_numeric_dtype(df[c]):
            a, b = df[c].to_numpy(dtype=float), ref[c].to_numpy(dtype=float)
            both = np.isfinite(a) & np.isfinite(b)
            if both.any():
                worst = max(worst, float(np.max(np.abs(a[both] - b[both]) / np.maximum(np.abs(b[both]), 1e-300))))
    return worst


def main(argv: list[str]) -> int:
    rtol = None
    if len(argv) == 4 and argv[0] == "check" and argv[2] == "--rtol":
        try:
            rtol = float(argv[3])
        except ValueError:
            rtol = -1.0
        if not rtol >= 0.0:
            print(f"--rtol: a relative tolerance >= 0 is needed, not {argv[3]!r}")
            return 2
        argv = argv[:2]
    if len(argv) != 2 or argv[0] not in ("write", "check"):
        print(__doc__)
        return 2
    mode, folder = argv[0], Path(argv[1])
    now = tables()
    if mode == "write":
        folder.mkdir(parents=True, exist_ok=True)
        for k, df in now.items():
            df.to_pickle(folder / f"{k}.pkl")
        print(f"wrote {len(now)} tables to {folder}")
        return 0
    bad = new = close = 0
    for k, df in now.items():
        if not (folder / f"{k}.pkl").exists():
            new += 1
            print(f"NEW {k}: not in the snapshot (a scenario added since)")
            continue
        ref = pd.read_pickle(folder / f"{k}.pkl")
        added = [c for c in df.columns if c not in ref.columns]
        if added and set(ref.columns) <= set(df.columns):
            print(f"{k}: {len(added)} new columns not compared ({', '.join(added[:4])}{', …' if len(added) > 4 else ''})")
            df = df[list(ref.columns)]
        try:
            pd.testing.assert_frame_equal(df, ref, check_exact=True)
            continue
        except AssertionError as exc:
            exact_failure = exc
        if rtol is not None and df.shape == ref.shape:
            try:
                pd.testing.assert_frame_equal(df, ref, check_exact=False, rtol=rtol, atol=0.0)
                close += 1
                print(f"WITHIN rtol {k}: largest relative difference {_largest_difference(df, ref):.3g}")
                continue
            except AssertionError as exc:
                exact_failure = exc
        bad += 1
        print(f"DIFFERENT {k}: {str(exact_failure).splitlines()[0:3]}")
    same = len(now) - bad - new - close
    print(f"{same} of {len(now) - new} tables identical bit for bit"
          + (f", {close} within rtol {rtol:g}" if rtol is not None else ""))
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
