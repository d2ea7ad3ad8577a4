"""collsim benchmarks: throughput, scaling and convergence, with a reference in the same run.

    python -m benchmarks             full run (a few minutes on 2 cores)
    python -m benchmarks --quick     the CI smoke run (well under a minute once compiled)
    python -m benchmarks --json out.json

Every figure is the median of several repeats; speed is reported, never asserted.  The reference is
``benchmarks/reference.py`` (scipy RK45 + NumPy, the same physics and scheme), checked against the
kernel in the same run.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import collsim  # noqa: E402
from collsim.kernels import layout as L  # noqa: E402
from collsim.pack import pack_batch  # noqa: E402
from collsim.runner import run_chunk  # noqa: E402

from benchmarks.reference import ReferenceCase  # noqa: E402

BASE = ROOT / "scenarios" / "model_scale_oblique_60.toml"
WET = ROOT / "scenarios" / "model_scale_wet.toml"
STEM = ROOT / "scenarios" / "full_scale_cargo_ship_into_product_tanker.toml"


def machine() -> dict:
    cpu = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu or platform.processor(), "cores": os.cpu_count(), "numba_threads": numba.config.NUMBA_NUM_THREADS,
            "python": platform.python_version(), "numba": numba.__version__, "numpy": np.__version__,
            "platform": platform.platform()}


def median_time(fn, repeats: int) -> float:
    ts = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts)


def cases(scn, n, **over):
    """n distinct cases around a scenario: the angle spread over ±10° (different paths, same cost class),
    by the golden-ratio sequence so that any n covers the whole range (the cost varies with the angle)."""
    base = scn.replace(**over) if over else scn
    phi = (5 ** 0.5 - 1) / 2
    return [base.replace(**{"collision.angle": base.collision.angle - 10 + 20 * ((i * phi) % 1.0)}) for i in range(n)]


def kernel_time(scns, threads, repeats):
    p = pack_batch(scns)
    old = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        run_chunk(*p.kernel_args(0, 1))
        args = p.kernel_args()
        t = median_time(lambda: run_chunk(*args), repeats)
    finally:
        numba.set_num_threads(old)
    return t


#: the family's cheapest member per case (benchmarks.family: full-scale inland tankers, about 1 ms a case
#: on 2 cores): the sweep overhead's target is set on it
CHEAPEST = ROOT / "scenarios" / "full_scale_inland_tanker.toml"


def sweep_overhead(base: Path, ncase: int, cores: int, reps: int, folder: Path) -> dict:
    """End-to-end sweep (plan, validation, packing, kernel, Parquet parts and manifest) against the
    kernel alone on the same packed cases, over the collision angle 70…110°. The two are timed
    alternately, ``reps`` times each: ``io_overhead`` compares the fastest of each (on a shared
    machine the minimum is the reading least disturbed by other work), ``io_overhead_paired`` is the
    median over the pairs of a kernel run and the sweep run right after it (a slow spell of the
    machine then slows both of a pair).  ``cpu_overhead_paired`` is the same median for the process's
    CPU time (all its threads): the Python's added work, which a shared machine's stolen time does
    not enter — the wall-clock readings also hold the cores' idle time, the CPU reading does not."""
    folder.mkdir(parents=True)
    path = folder / "sweep.toml"
    path.write_text(f'format = 1\nbase = "{base}"\n[sweep]\nmethod = "grid"\nchunk_size = {ncase // 4}\n'
                    f'[sweep.parameters]\n"collision.angle" = {{ start = 70.0, stop = 110.0, num = {ncase} }}\n')
    sw = collsim.load_sweep(path)
    from collsim.design import plan

    p = pack_batch(plan(sw).scenarios)
    old = numba.get_num_threads()
    numba.set_num_threads(cores)
    try:
        run_chunk(*p.kernel_args(0, 1))
        args = p.kernel_args()
        kernel, whole, kernel_cpu, whole_cpu = [], [], [], []
        for r in range(reps):
            t, c = time.perf_counter(), time.process_time()
            run_chunk(*args)
            kernel.append(time.perf_counter() - t)
            kernel_cpu.append(time.process_time() - c)
            t, c = time.perf_counter(), time.process_time()
            collsim.sweep(sw, folder / f"out{r}", progress=False)
            whole.append(time.perf_counter() - t)
            whole_cpu.append(time.process_time() - c)
    finally:
        numba.set_num_threads(old)
    return {"cases": ncase, "scenario": base.name, "kernel_s": min(kernel), "sweep_s": min(whole),
            "io_overhead": min(whole) / min(kernel) - 1,
            "io_overhead_paired": statistics.median(w / k for w, k in zip(whole, kernel)) - 1,
            "cpu_overhead_paired": statistics.median(w / k for w, k in zip(whole_cpu, kernel_cpu)) - 1}


def flop_rate() -> float:
    """Achievable scalar double-precision flop rate of one core (a compiled loop of independent
    multiply-adds, the kernel's kind of arithmetic) [flop/s]."""
    @numba.njit(fastmath=False)
    def fma_loop(n):
        a0 = a1 = a2 = a3 = a4 = a5 = a6 = a7 = 1.0
        for _ in range(n):
            a0 = a0 * 0.999999 + 1e-7
            a1 = a1 * 0.999998 + 2e-7
            a2 = a2 * 0.999997 + 3e-7
            a3 = a3 * 0.999996 + 4e-7
            a4 = a4 * 0.999995 + 5e-7
            a5 = a5 * 0.999994 + 6e-7
            a6 = a6 * 0.999993 + 7e-7
            a7 = a7 * 0.999992 + 8e-7
        return a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7

    fma_loop(10)
    n = 20_000_000
    t = median_time(lambda: fma_loop(n), 3)
    return 16 * n / t


def vector_flop_rate() -> float:
    """Achievable vector (SIMD) double-precision flop rate of one core: the same multiply-adds over
    an array that stays in the L1 cache, which LLVM vectorises across its elements with the widest
    registers the machine has (eight chained multiply-adds per element loaded) [flop/s]."""
    @numba.njit(fastmath=False)
    def vec_loop(x, reps):
        for _ in range(reps):
            for i in range(x.shape[0]):
                v = x[i]
                for k in range(1, 9):                 # unrolled by LLVM: eight multiply-adds per element
                    v = v * (1.0 - 1e-6 * k) + 1e-7 * k
                x[i] = v
        return x[0]

    x = np.ones(1024)
    vec_loop(x, 1)
    reps = 20_000
    t = median_time(lambda: vec_loop(x, reps), 3)
    return 16 * x.shape[0] * reps / t


#: floating-point operations per unit of work, counted from the kernel source (adds, multiplies,
#: divisions and square roots count one each): a visited column up to its quadratic solve, an element
#: that carries traction (normal, friction, coverage, advancing fraction, moments), one right-hand side
#: of the coupled rigid-body system (7 per step)
FLOP_COLUMN, FLOP_ELEMENT, FLOP_RHS = 45, 260, 520


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small sizes and few repeats (CI smoke run)")
    ap.add_argument("--json", type=Path, help="also write the results as JSON")
    args = ap.parse_args(argv)
    q = args.quick
    reps = 3 if q else 5
    res: dict = {"machine": machine(), "quick": q}
    scn = collsim.load_scenario(BASE)
    cores = numba.config.NUMBA_NUM_THREADS
    print(f"collsim {collsim.__version__} benchmarks on {res['machine']['cpu']} ({cores} cores), "
          f"{'quick' if q else 'full'} run, medians of {reps}")
    const = scn.replace(**{"solver.radiation": "constant"})
    print(f"default case: {BASE.name}, radiation '{scn.solver.radiation}' ('constant' for the reference, the "
          f"flop count and one throughput line), "
          f"friction, drag, restoring, {scn.solver.contact_elements} contact elements, dt = {scn.time_step:.4g} s")

    # --- compile and first call
    t = time.perf_counter()
    first = collsim.simulate(scn, timeseries=False)
    res["first_call_s"] = time.perf_counter() - t
    if not q:
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, NUMBA_CACHE_DIR=cache)
            code = ("import time, collsim; t = time.perf_counter(); "
                    f"collsim.simulate(collsim.load_scenario({str(BASE)!r}), timeseries=False); "
                    "print(time.perf_counter() - t)")
            out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
            res["cold_compile_s"] = float(out.stdout.strip().splitlines()[-1])
    print(f"\nfirst call in this process {res['first_call_s']:.2f} s (cache load + run)"
          + (f"; cold compile of the single-case kernel {res['cold_compile_s']:.1f} s" if not q else ""))

    # --- throughput and reference
    n = 256 if q else 2048
    batch = cases(const, n)                   # the reference implements constant added mass
    t_all = kernel_time(batch, cores, reps)
    t_one = kernel_time(batch, 1, reps)
    t_mem = kernel_time(cases(scn, n), cores, reps)
    ref_scns = batch[: (2 if q else 5)]
    for s in ref_scns[:1]:
        r = ReferenceCase(s).run()
        k = collsim.simulate(s, timeseries=False)
        res["reference_agreement"] = {"deformation_energy_rel": r["deformation_energy"] / k.energy.deformation_energy[0] - 1,
                                      "max_penetration_rel": r["max_penetration"] / k.penetration.max_penetration[0] - 1}
    t_ref = statistics.median(median_time(lambda s=s: ReferenceCase(s).run(), 1) for s in ref_scns)
    res["throughput"] = {"cases": n, "all_cores_cases_per_s": n / t_all, "one_core_cases_per_s": n / t_one,
                         "all_cores_memory_cases_per_s": n / t_mem,
                         "reference_cases_per_s": 1 / t_ref, "speedup_one_core_vs_reference": t_ref / (t_one / n),
                         "parallel_speedup": t_one / t_all}
    tp = res["throughput"]
    print(f"\n{'throughput':40}{'cases/s':>12}")
    print(f"{'kernel, all ' + str(cores) + ' cores, memory (default)':40}{tp['all_cores_memory_cases_per_s']:12.1f}"
          f"   (state-space memory; target >= 200)")
    print(f"{'kernel, all ' + str(cores) + ' cores, constant':40}{tp['all_cores_cases_per_s']:12.1f}")
    print(f"{'kernel, one core, constant':40}{tp['one_core_cases_per_s']:12.1f}")
    print(f"{'reference (scipy RK45 + NumPy), one core':40}{tp['reference_cases_per_s']:12.2f}")
    print(f"{'kernel / reference, one core':40}{tp['speedup_one_core_vs_reference']:11.0f}×   (target >= 50×)")
    print(f"{'parallel speed-up':40}{tp['parallel_speedup']:11.2f}×")
    ag = res["reference_agreement"]
    print(f"reference vs kernel: deformation energy {ag['deformation_energy_rel']:+.1e}, max penetration "
          f"{ag['max_penetration_rel']:+.1e} (relative)")

    # --- the kernel against the machine's own limit
    p = pack_batch(batch)
    out, status, path = run_chunk(*p.kernel_args())
    # the columns passed over (bounded to carry nothing: a comparison each) are not the columns' work
    evaluated = out[:, L.OUT_COLUMNS].sum() - out[:, L.OUT_SKIPPED].sum()
    flops = (FLOP_COLUMN * evaluated + FLOP_ELEMENT * out[:, L.OUT_ACTIVE].sum()
             + 7 * FLOP_RHS * out[:, L.OUT_N_STEPS].sum()) / n
    rate = flop_rate()
    vrate = vector_flop_rate()
    limit = flops / (rate * cores)
    res["limit"] = {"flop_per_case": flops, "flop_rate_per_core": rate, "limit_s_per_case_all_cores": limit,
                    "measured_over_limit": (t_all / n) / limit, "vector_flop_rate_per_core": vrate,
                    "measured_over_vector_limit": (t_all / n) / (flops / (vrate * cores)),
                    "columns_per_case": out[:, L.OUT_COLUMNS].mean(), "active_per_case": out[:, L.OUT_ACTIVE].mean(),
                    "passed_over_per_case": out[:, L.OUT_SKIPPED].mean(),
                    "steps_per_case": out[:, L.OUT_N_STEPS].mean()}
    lm = res["limit"]
    print(f"\nwork per case: {lm['steps_per_case']:.0f} steps, {lm['columns_per_case']:.0f} columns visited "
          f"({lm['passed_over_per_case']:.0f} of them passed over), "
          f"{lm['active_per_case']:.0f} loaded elements → {flops / 1e6:.2f} Mflop; machine {rate / 1e9:.2f} Gflop/s "
          f"per core → limit {limit * 1e6:.0f} µs/case on {cores} cores; measured {t_all / n * 1e6:.0f} µs: "
          f"{lm['measured_over_limit']:.1f}× the limit (target <= 5×)")
    print(f"vector (SIMD) peak {vrate / 1e9:.2f} Gflop/s per core ({vrate / rate:.1f}× the scalar): the kernel is "
          f"{lm['measured_over_vector_limit']:.0f}× that limit — its per-column work branches on each column "
          f"(found, covered, at the front) and is scalar")

    # --- scaling
    sizes = [16, 64, 256] if q else [16, 64, 256, 1024, 4096]
    res["scaling_cases"] = {}
    print(f"\n{'cases':>8}{'µs/case':>12}")
    for m in sizes:
        tm = kernel_time(cases(scn, m), cores, reps)
        res["scaling_cases"][m] = tm / m
        print(f"{m:8d}{tm / m * 1e6:12.1f}")
    ns = 64 if q else 256
    for key, label, values, fmt in (
            ("solver.contact_elements", "contact elements", [24, 48, 96], "{:.0f}"),
            ("solver.time_step", "time step [s]", [scn.time_step, scn.time_step / 2, scn.time_step / 4], "{:.3g}")):
        res[f"scaling_{label}"] = {}
        print(f"\n{label:>16}{'µs/case':>12}")
        for v in values:
            tm = kernel_time(cases(scn, ns, **{key: v}), cores, reps)
            res[f"scaling_{label}"][fmt.format(v)] = tm / ns
            print(f"{fmt.format(v):>16}{tm / ns * 1e6:12.1f}")
    wet = collsim.load_scenario(WET)
    res["scaling_tanks"] = {}
    print(f"\n{'tanks':>16}{'µs/case':>12}")
    for k in (0, 1, 2, 4):
        d = wet.to_dict()
        tanks = [{"center": [-0.75 + 0.5 * i, 0.0, 0.06], "size": [0.4, 0.2, 0.1], "filling": 0.5} for i in range(k)]
        d["striking"]["tanks"] = tanks
        from collsim.model import scenario_from_dict

        tm = kernel_time(cases(scenario_from_dict(d), ns), cores, reps)
        res["scaling_tanks"][k] = tm / ns
        print(f"{k:>16}{tm / ns * 1e6:12.1f}")

    # --- bow shapes: the same cases on the analytic paraboloid and on its lines plan (a table bow with
    # the paraboloid's cells), and the full-scale bulb-and-stem bow, cost per case and per step
    from collsim.model import scenario_from_dict
    from collsim.model.scenario import read_toml
    from tests.helpers import paraboloid_waterlines

    d = read_toml(BASE)
    bow = d["striking"]["bow"]
    rr = (bow["length"] / bow["c"]) ** 0.5
    d.setdefault("solver", {})["contact_cell"] = [2 * bow["a"] * rr / 48, 2 * bow["b"] * rr / 48]
    d_wl = {**d, "striking": {**d["striking"], "bow": paraboloid_waterlines(bow)}}
    shapes = {"paraboloid (model scale, oblique 60°)": scenario_from_dict(d),
              "its lines plan (waterlines table)": scenario_from_dict(d_wl),
              "bulb_and_stem (full scale, 4 m/s)": collsim.load_scenario(STEM)}
    res["bow_shapes"] = {}
    print(f"\n{'bow shape':40}{'cases/s':>10}{'µs/step':>10}{'columns/step':>14}")
    nsh = 16 if q else 64
    for label, s0 in shapes.items():
        scs = cases(s0, nsh)
        tm = kernel_time(scs, cores, reps)
        p = pack_batch(scs)
        out, _, _ = run_chunk(*p.kernel_args())
        steps = out[:, L.OUT_N_STEPS].sum()
        cols = out[:, L.OUT_COLUMNS].sum() / steps
        res["bow_shapes"][label] = {"cases_per_s": nsh / tm, "us_per_step": tm * cores / steps * 1e6,
                                    "columns_per_step": cols}
        print(f"{label:40}{nsh / tm:10.1f}{tm * cores / steps * 1e6:10.1f}{cols:14.0f}")

    # --- sweep end-to-end vs kernel only: the default case and the family's cheapest member per case
    ncase = 256 if q else 2048
    with tempfile.TemporaryDirectory() as tmp:
        pairs = reps if q else 9                         # a shared machine's noise: more pairs for the median
        res["sweep"] = sweep_overhead(BASE, ncase, cores, pairs, Path(tmp) / "default")
        res["sweep_cheapest"] = sweep_overhead(CHEAPEST, ncase, cores, pairs, Path(tmp) / "cheapest")
        sw = collsim.load_sweep(Path(tmp) / "default" / "sweep.toml")
        t0 = time.perf_counter()
        collsim.sweep(sw, Path(tmp) / "dask", executor="dask", workers=2, progress=False)
        t_dask = time.perf_counter() - t0
        same = collsim.read_results(Path(tmp) / "dask").equals(collsim.read_results(Path(tmp) / "default" / "out0"))
    res["sweep"].update({"dask_local_2_workers_s": t_dask, "dask_same_dataset": bool(same)})
    print()
    for label, sw_ in (("default case", res["sweep"]), (f"cheapest member ({CHEAPEST.stem})", res["sweep_cheapest"])):
        print(f"sweep of {ncase} cases, {label}: kernel only {sw_['kernel_s']:.3f} s, end-to-end with validation, "
              f"packing and Parquet {sw_['sweep_s']:.3f} s: overhead {100 * sw_['io_overhead']:.1f} % (fastest runs), "
              f"{100 * sw_['io_overhead_paired']:.1f} % (median of the pairs; target < 10 %); CPU time "
              f"{100 * sw_['cpu_overhead_paired']:+.1f} % (median of the pairs)")
    print(f"Dask, local cluster of 2 workers (start-up included): {t_dask:.2f} s vs local {res['sweep']['sweep_s']:.2f} s; "
          f"same dataset: {same}")

    # --- convergence
    res["convergence"] = {"time_step": {}, "contact_elements": {}}
    print(f"\n{'convergence (' + BASE.stem + ')':40}{'E_def [J]':>12}{'δ_max [mm]':>12}")
    for f_ in ((1, 2, 4) if q else (1, 2, 4, 8)):
        r = collsim.simulate(scn.replace(**{"solver.time_step": scn.time_step / f_}), timeseries=False)
        e, d = r.energy.deformation_energy[0], r.penetration.max_penetration[0]
        res["convergence"]["time_step"][f"dt/{f_}"] = [e, d]
        print(f"{'time step dt/' + str(f_):40}{e:12.5f}{d * 1e3:12.3f}")
    for el in ((24, 48, 96) if q else (24, 48, 96, 192)):
        r = collsim.simulate(scn.replace(**{"solver.contact_elements": el}), timeseries=False)
        e, d = r.energy.deformation_energy[0], r.penetration.max_penetration[0]
        res["convergence"]["contact_elements"][el] = [e, d]
        print(f"{str(el) + ' contact elements':40}{e:12.5f}{d * 1e3:12.3f}")
    assert first.status == "ok"
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(res, indent=1, default=float))
        print(f"\nwrote {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
