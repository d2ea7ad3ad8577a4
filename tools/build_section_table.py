"""Write collsim/hydro/data/section_table.npz: the non-dimensional 2-D coefficients of Lewis sections
over collsim.hydro.section_table's R_GRID × SIGMA_GRID × NU_GRID (docs/model.md §3).

    .venv/bin/python tools/build_section_table.py [--processes N]

About 9 minutes on two cores (363 sections × 132 panel solves); the result is deterministic (the same
code on the same machine gives the same bits; tests/test_section_table.py recomputes a few entries and
compares them to round-off).
"""
from __future__ import annotations

import argparse
import itertools
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from collsim._atomic import write_atomic  # noqa: E402
from collsim.hydro import section_table as T  # noqa: E402


def _entry(args):
    return T.section_entry(*args)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--processes", type=int, default=2)
    args = ap.parse_args(argv)
    points = list(itertools.product(T.R_GRID, T.SIGMA_GRID))
    with ProcessPoolExecutor(args.processes) as ex:
        results = list(ex.map(_entry, points, chunksize=1))
    table = np.array([r[0] for r in results]).reshape(len(T.R_GRID), len(T.SIGMA_GRID), len(T.NU_GRID), len(T.KEYS))
    inf = np.array([r[1] for r in results]).reshape(len(T.R_GRID), len(T.SIGMA_GRID), 4)
    T.TABLE_PATH.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(T.TABLE_PATH, lambda tmp: np.savez_compressed(
        tmp, version=T.TABLE_VERSION, r=T.R_GRID, sigma=T.SIGMA_GRID, nu=T.NU_GRID, table=table, inf=inf),
        suffix=".tmp.npz")
    print(f"wrote {T.TABLE_PATH} ({table.size + inf.size} values)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
