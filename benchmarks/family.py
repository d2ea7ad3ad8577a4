"""Throughput over a family of cases that spans what users run (#16's benchmark), not the favourable one.

    .venv/bin/python -m benchmarks.family            # 64 cases per member, a few minutes on 2 cores
    .venv/bin/python -m benchmarks.family --quick    # 8 cases per member (the smoke test)
    .venv/bin/python -m benchmarks.family --json results/family.json

The family is fixed and seeded: each member is a shipped scenario or a documented variant of one
(model and full scale, paraboloid and bulb-and-stem bows, a blunter bulb at a finer step, tanks and no
tanks, a double hull), every one with memory radiation; its cases vary angle, eccentricity and speed
around the member by a seeded generator (``numpy.random.default_rng(2026)``). Per member it reports:

- throughput on all cores (the batch kernel over its cases, after a warm-up);
- cost per case, median and 95th percentile (each case run alone on one core, serial kernel);
- steps per case and cost per step (median), the quantity #16 wants nearly constant across members;
- the share of the columns visited that the column loop passed over, bounded to carry nothing
  ("passed", docs/model.md §4 "Columns passed over");
- accuracy of the default resolution against a four-times-refined run (contact elements × 4, at
  most 400, and half the time step — #16's reference) on the member's first eight cases: the worst
  error of the deformation energy and of the maximum penetration, how many of the cases are within
  the targets (0.1 %, 1 %), and how many of them end their contact at a different time in the two
  runs (a momentary separation one run stops at and the other runs past: "ends≠"); and the same
  comparison with ``solver.end_dwell = 1`` in both runs ("ΔE dw", "Δδ dw", "within"), where both go on
  past a momentary separation and what differs is the resolution alone;
- on the same cases, what a second impact after a momentary separation changes (``solver.end_dwell
  = 1`` against the default end at the first separation): the largest change of the deformation
  energy and of the damage length ("2nd ΔE", "2nd ΔL").

And for the whole family: all its cases over all its time (cases/s), and the spread of the cost per
step (largest / smallest member).
"""
from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numba
import numpy as np

import collsim
from collsim.kernels import layout as L
from collsim.pack import pack_batch
from collsim.runner import run_chunk

ROOT = Path(__file__).resolve().parents[1]
SC = ROOT / "scenarios"

#: (name, scenario file, overrides) — the family
MEMBERS = [
    ("model oblique 60° (favourable)", "model_scale_oblique_60.toml", {}),
    ("model symmetric 90°", "model_scale_symmetric.toml", {}),
    ("model blunter bulb, 1 ms step", "model_scale_oblique_60.toml",
     {"striking.bow.a": 0.05, "striking.bow.b": 0.05, "striking.bow.c": 0.25, "striking.bow.length": 0.12,
      "solver.time_step": 1e-3}),
    ("model two tanks", "model_scale_wet.toml", {}),
    ("full inland tankers (tanks, girder)", "full_scale_inland_tanker.toml", {}),
    ("full bulb-and-stem into tanker", "full_scale_cargo_ship_into_product_tanker.toml", {}),
    ("full double hull", "full_scale_inland_tanker_double_hull.toml", {}),
]


def member_cases(path, over, n, seed=2026):
    base = collsim.load_scenario(SC / path).replace(**over)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        ang = float(np.clip(base.collision.angle + rng.uniform(-15, 15), 40, 140))
        ecc = float(np.clip(base.collision.eccentricity + rng.uniform(-0.1, 0.1), -0.3, 0.3))
        v = base.collision.speed * float(rng.uniform(0.7, 1.2))
        out.append(base.replace(**{"collision.angle": ang, "collision.eccentricity": ecc, "collision.speed": v}))
    return out


def per_case_costs(packed, n):
    """Each case alone on one core: [s] per case."""
    old = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        costs = []
        for i in range(n):
            args = packed.kernel_args(i, i + 1)
            t = time.perf_counter()
            run_chunk(*args, parallel=False)
            costs.append(time.perf_counter() - t)
    finally:
        numba.set_num_threads(old)
    return costs


#: cases of each member compared with the refined run (three hid a member's worst case: docs/benchmarks.md)
ACCURACY_CASES = 8
#: the default and refined runs "end differently" when their contact durations differ by more than this
END_DIFFERS = 0.1


def _errors(a, b):
    """|a/b − 1| of the deformation energy and of the maximum penetration of two runs' results."""
    return (abs(a.energy.deformation_energy.iloc[0] / b.energy.deformation_energy.iloc[0] - 1),
            abs(a.penetration.max_penetration.iloc[0] / b.penetration.max_penetration.iloc[0] - 1))


def accuracy(scns, k=ACCURACY_CASES):
    """Default vs four-times refined (contact elements × 4, at most 400, and half the step) on the first
    ``k`` cases: the worst relative errors of energy and penetration, the number of cases within #16's
    targets (0.1 %, 1 %), and the number whose two runs' contact durations differ by more than
    END_DIFFERS of the refined one's (one run ended at a momentary separation the other ran past).
    The same with ``solver.end_dwell = 1`` in both runs (both go on past a momentary separation, so that
    what differs is the resolution alone): the worst errors and the number within the targets.  And the
    default against ``solver.end_dwell = 1`` (a second impact simulated): the largest relative change of
    the deformation energy and of the damage length."""
    r = {"e": [], "p": [], "within": 0, "ends": 0, "e_dw": [0.0], "l_dw": [0.0], "e_both": [], "p_both": [],
         "within_both": 0}
    dwell = {"solver.end_dwell": 1.0}
    for scn in scns[:k]:
        a = collsim.simulate(scn, timeseries=False)
        c = collsim.simulate(scn.replace(**dwell), timeseries=False)
        r["e_dw"].append(c.energy.deformation_energy.iloc[0] / a.energy.deformation_energy.iloc[0] - 1)
        la, lc = a.penetration.damage_length.iloc[0], c.penetration.damage_length.iloc[0]
        r["l_dw"].append(lc / la - 1 if la > 0 else 0.0)
        fine = scn.replace(**{"solver.contact_elements": min(400, 4 * scn.solver.contact_elements),
                              "solver.time_step": scn.time_step / 2})
        b = collsim.simulate(fine, timeseries=False)
        d = collsim.simulate(fine.replace(**dwell), timeseries=False)
        for tag, x, y in (("", a, b), ("_both", c, d)):
            e, p = _errors(x, y)
            r["e" + tag].append(e)
            r["p" + tag].append(p)
            r["within" + tag] += int(e <= 1e-3 and p <= 1e-2)
        da, db = a.penetration.contact_duration.iloc[0], b.penetration.contact_duration.iloc[0]
        r["ends"] += int(abs(da - db) > END_DIFFERS * db)
    return {"energy_err_refined": max(r["e"]), "penetration_err_refined": max(r["p"]), "within_targets": r["within"],
            "ends_differ": r["ends"], "energy_err_refined_dwell": max(r["e_both"]),
            "penetration_err_refined_dwell": max(r["p_both"]), "within_targets_dwell": r["within_both"],
            "second_impact_energy": max(r["e_dw"], key=abs), "second_impact_damage_length": max(r["l_dw"], key=abs)}


def run_member(name, path, over, n):
    scns = member_cases(path, over, n)
    packed = pack_batch(scns)
    run_chunk(*packed.kernel_args(0, 1))                 # compile / load, warm the caches
    t = time.perf_counter()
    out, status, _ = run_chunk(*packed.kernel_args())
    wall = time.perf_counter() - t
    costs = per_case_costs(packed, n)
    steps = out[:, L.OUT_N_STEPS]
    per_step = [c / s for c, s in zip(costs, steps) if s > 0]
    return {"member": name, "cases": n, "cases_per_s": n / wall, "cost_median_ms": 1e3 * statistics.median(costs),
            "cost_p95_ms": 1e3 * float(np.quantile(costs, 0.95)), "steps_median": float(np.median(steps)),
            "us_per_step": 1e6 * statistics.median(per_step), "ok": int(np.sum(status == L.STATUS_OK)),
            "passed_over": float(out[:, L.OUT_SKIPPED].sum() / max(out[:, L.OUT_COLUMNS].sum(), 1.0)),
            "accuracy_cases": min(ACCURACY_CASES, n), **accuracy(scns), "wall_s": wall}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks.family", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="8 cases per member")
    ap.add_argument("--cases", type=int, default=64)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    n = 8 if args.quick else args.cases
    rows = [run_member(name, path, over, n) for name, path, over in MEMBERS]
    head = (f"{'member':38}{'cases/s':>9}{'median ms':>11}{'p95 ms':>9}{'steps':>7}{'µs/step':>9}{'passed':>8}"
            f"{'ΔE ref':>9}"
            f"{'Δδ ref':>9}{'within':>8}{'ends≠':>6}{'ΔE dw':>8}{'Δδ dw':>8}{'within':>8}{'2nd ΔE':>9}{'2nd ΔL':>9}")
    print(f"family of {len(rows)} members × {n} cases, memory radiation, {numba.get_num_threads()} threads")
    print(head)
    for r in rows:
        print(f"{r['member']:38}{r['cases_per_s']:9.0f}{r['cost_median_ms']:11.2f}{r['cost_p95_ms']:9.2f}"
              f"{r['steps_median']:7.0f}{r['us_per_step']:9.1f}{100 * r['passed_over']:7.0f}%"
              f"{100 * r['energy_err_refined']:8.2f}%"
              f"{100 * r['penetration_err_refined']:8.2f}%{r['within_targets']:>5}/{r['accuracy_cases']}"
              f"{r['ends_differ']:>6}{100 * r['energy_err_refined_dwell']:7.2f}%"
              f"{100 * r['penetration_err_refined_dwell']:7.2f}%{r['within_targets_dwell']:>5}/{r['accuracy_cases']}"
              f"{100 * r['second_impact_energy']:+8.2f}%"
              f"{100 * r['second_impact_damage_length']:+8.1f}%")
    total = sum(r["cases"] for r in rows) / sum(r["wall_s"] for r in rows)
    spread = max(r["us_per_step"] for r in rows) / min(r["us_per_step"] for r in rows)
    print(f"whole family: {total:.0f} cases/s; cost per step, largest / smallest member: {spread:.1f}×")
    print("targets (#16): every member ≥ 150 cases/s, the family ≥ 300 cases/s, cost per step within 1.5×, "
          "energy within 0.1 % and penetration within 1 % of the refined run (\"dw\": both runs with end_dwell = 1)")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"members": rows, "family_cases_per_s": total, "step_cost_spread": spread},
                                        indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
