"""Sweeps: designs and distributions, batch = single, invariance to chunking, threads and executor,
SIGKILL + resume, a Dask worker killed mid-run, bad sweep files refused."""
import itertools
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner
from scipy import stats

import collsim
from collsim.cli import main
from collsim.design import load_sweep, plan, sweep_from_dict, trapezoid_ppf
from collsim.single import CollsimWarning
from helpers import SCENARIOS, SWEEP_FILES

BASE60 = str(SCENARIOS / "model_scale_oblique_60.toml")


def write_sweep(tmp_path, text, name="sweep.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


GRID = f'''format = 1
base = "{BASE60}"
[sweep]
method = "grid"
chunk_size = 5
[sweep.parameters]
"collision.angle" = {{ values = [45, 90, 135] }}
"collision.eccentricity" = {{ start = -0.2, stop = 0.2, num = 3 }}
"collision.speed" = {{ values = [0.4, 0.6] }}
'''


def test_grid_cases_are_the_cartesian_product(tmp_path):
    sw = load_sweep(write_sweep(tmp_path, GRID))
    cases = plan(sw).cases
    expect = list(itertools.product([45.0, 90.0, 135.0], [-0.2, 0.0, 0.2], [0.4, 0.6]))
    got = list(cases[["collision.angle", "collision.eccentricity", "collision.speed"]].itertuples(index=False))
    np.testing.assert_allclose(np.array(got), np.array(expect), atol=1e-15)
    assert list(cases.case_id) == list(range(18))
    assert cases.scenario_hash.nunique() == 18


def _sample(spec, n=20000, seed=11, method="monte_carlo"):
    d = {"format": 1, "base": BASE60, "sweep": {"method": method, "samples": n, "seed": seed,
                                                 "parameters": {"collision.speed": spec}}}
    return sweep_from_dict(d).design()["collision.speed"].to_numpy()


@pytest.mark.parametrize("spec, dist", [
    ({"distribution": "uniform", "low": 0.2, "high": 0.9}, stats.uniform(0.2, 0.7)),
    ({"distribution": "normal", "mean": 0.5, "std": 0.1}, stats.norm(0.5, 0.1)),
    ({"distribution": "normal", "mean": 0.5, "std": 0.2, "low": 0.3, "high": 0.9},
     stats.truncnorm(-1.0, 2.0, loc=0.5, scale=0.2)),
    ({"distribution": "lognormal", "mu": -0.7, "sigma": 0.3}, stats.lognorm(0.3, scale=np.exp(-0.7))),
    ({"distribution": "beta", "a": 2.0, "b": 5.0, "low": 0.1, "high": 0.9}, stats.beta(2.0, 5.0, loc=0.1, scale=0.8)),
])
def test_monte_carlo_samples_follow_their_distributions(spec, dist):
    x = _sample(spec)
    assert stats.kstest(x, dist.cdf).pvalue > 0.01
    assert np.mean(x) == pytest.approx(dist.mean(), rel=0.02)


def trapezoid_pdf(x, low, high, f):
    """The trapezoidal density written out: flat on [low, m], m = low + f·(high − low), linear to 0 at high."""
    w = high - low
    h = 2.0 / (w * (1.0 + f))
    m = low + f * w
    x = np.asarray(x, dtype=float)
    out = np.where((x >= low) & (x <= m), h, 0.0)
    tail = (x > m) & (x <= high)
    return np.where(tail, h * (high - x) / ((1.0 - f) * w) if f < 1 else 0.0, out)


def test_trapezoid_striking_speed_model():
    low, high, f = 0.0, 0.9, 0.75
    x = _sample({"distribution": "trapezoid", "low": low, "high": high, "flat_fraction": f})
    grid = np.linspace(low, high, 2001)
    cdf_tab = np.concatenate([[0], np.cumsum((trapezoid_pdf(grid[1:], low, high, f)
                                              + trapezoid_pdf(grid[:-1], low, high, f)) / 2 * np.diff(grid))])
    assert cdf_tab[-1] == pytest.approx(1.0, abs=1e-6)
    assert stats.kstest(x, lambda v: np.interp(v, grid, cdf_tab)).pvalue > 0.01
    # the density is flat up to 0.675 and falls linearly to zero at 0.9
    assert x.max() <= high and x.min() >= low
    u = np.array([0.0, 2 * f / (1 + f), 1.0])
    np.testing.assert_allclose(trapezoid_ppf(u, low, high, f), [low, low + f * (high - low), high], atol=1e-12)


def test_discrete_distribution_and_weights():
    x = _sample({"distribution": "discrete", "values": [0.3, 0.6, 0.9], "weights": [1, 2, 1]})
    counts = np.array([(x == v).sum() for v in (0.3, 0.6, 0.9)])
    assert counts.sum() == len(x)
    assert stats.chisquare(counts, len(x) * np.array([0.25, 0.5, 0.25])).pvalue > 0.01


def test_latin_hypercube_is_stratified_and_seeded():
    n = 50
    x = _sample({"distribution": "uniform", "low": 0.0, "high": 1.0}, n=n, method="lhs")
    assert sorted(np.floor(x * n).astype(int)) == list(range(n))          # one sample per stratum
    np.testing.assert_array_equal(x, _sample({"distribution": "uniform", "low": 0.0, "high": 1.0}, n=n,
                                             method="lhs"))
    assert not np.array_equal(x, _sample({"distribution": "uniform", "low": 0.0, "high": 1.0}, n=n, seed=12,
                                         method="lhs"))


@pytest.fixture(scope="module")
def grid_reference(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("grid")
    sweep = write_sweep(tmp, GRID)
    report = collsim.sweep(sweep, tmp / "ref", progress=False)
    assert report.status_counts == {"ok": 18}
    return sweep, collsim.read_results(tmp / "ref")


def test_batch_results_equal_single_runs_bit_for_bit(grid_reference):
    sweep, df = grid_reference
    sw = load_sweep(sweep)
    pl = plan(sw)
    for i in (0, 7, 17):
        single = collsim.simulate(pl.scenarios[i], timeseries=False)
        row = df.iloc[i]
        assert row.status == single.status
        for col in ("deformation_energy", "plastic_energy", "friction_work", "energy_balance_error"):
            assert row[col] == single.energy[col].iloc[0]
        for col in ("max_penetration", "damage_length", "max_normal_force", "sliding_distance"):
            assert row[col] == single.penetration[col].iloc[0]
        np.testing.assert_array_equal(row.path_x, single.penetration.path_x.iloc[0])


def test_chunk_size_and_thread_count_do_not_change_the_results(tmp_path, grid_reference):
    sweep, ref = grid_reference
    collsim.sweep(sweep, tmp_path / "a", chunk_size=4, threads=1, progress=False)
    collsim.sweep(sweep, tmp_path / "b", chunk_size=100, progress=False)
    for d in ("a", "b"):
        pd.testing.assert_frame_equal(collsim.read_results(tmp_path / d), ref)
    assert len(list((tmp_path / "a" / "energy").glob("*.parquet"))) == 5


def test_progress_bar_counts_every_case_and_resume_starts_from_the_done_ones(tmp_path, grid_reference, capsys):
    sweep, _ = grid_reference
    n = len(plan(load_sweep(sweep)).cases)
    collsim.sweep(sweep, tmp_path / "a", chunk_size=4, progress=True)
    err = capsys.readouterr().err
    assert f"{n}/{n}" in err and "case/s" in err and "nan" not in err.lower()
    collsim.sweep(sweep, tmp_path / "a", chunk_size=4, resume=True, progress=True)
    err = capsys.readouterr().err.split("\r")
    assert f"{n}/{n}" in err[-1] and not any(f" 0/{n}" in line for line in err)   # starts from the done cases
    collsim.sweep(sweep, tmp_path / "b", chunk_size=4, progress=False)
    assert capsys.readouterr().err == ""


def test_the_progress_moves_with_the_cases_within_a_chunk(monkeypatch):
    """One chunk of 200 cases: the watcher reports finished cases while the kernel runs (several
    updates, not one per chunk), and the updates add up to the chunk exactly."""
    import collsim.runner as runner
    from collsim.pack import pack_batch

    monkeypatch.setattr(runner, "PROGRESS_PERIOD", 0.005)
    base = collsim.load_scenario(BASE60).replace(**{"solver.radiation": "constant"})
    packed = pack_batch([base.replace(**{"collision.angle": 40.0 + 0.4 * k}) for k in range(200)])
    calls = []
    out, status, _ = runner.run_chunk(*packed.kernel_args(), on_progress=calls.append)
    assert sum(calls) == 200 and len(calls) > 1 and (status >= 0).all()
    again, _, _ = runner.run_chunk(*packed.kernel_args())
    assert np.array_equal(out, again, equal_nan=True)


def test_existing_folder_needs_resume_and_resume_checks_the_sweep(tmp_path, grid_reference):
    sweep, _ = grid_reference
    collsim.sweep(sweep, tmp_path / "r", progress=False)
    res = CliRunner().invoke(main, ["sweep", str(sweep), "--out", str(tmp_path / "r"), "--quiet"])
    assert res.exit_code == 2 and "--resume" in res.output
    other = write_sweep(tmp_path, GRID.replace("0.4, 0.6", "0.4, 0.7"), "other.toml")
    res = CliRunner().invoke(main, ["sweep", str(other), "--out", str(tmp_path / "r"), "--resume", "--quiet"])
    assert res.exit_code == 2 and "cannot resume" in res.output
    report = collsim.sweep(sweep, tmp_path / "r", resume=True, progress=False)
    assert report.chunks_run == 0 and report.status_counts == {"ok": 18}


SLOW = f'''format = 1
base = "{BASE60}"
[sweep]
method = "grid"
chunk_size = 2
[sweep.parameters]
"collision.angle" = {{ values = [50, 70, 90, 110, 130, 150] }}
"collision.speed" = {{ values = [0.5, 0.6] }}
"solver.time_step" = {{ values = [0.0002] }}
"solver.contact_elements" = {{ values = [160] }}
'''


def _done_chunks(out: Path) -> int:
    try:
        return sum(c["state"] == "done" for c in json.loads((out / "manifest.json").read_text())["chunks"])
    except (FileNotFoundError, json.JSONDecodeError):
        return 0


@pytest.mark.slow
def test_sigkill_midway_then_resume_gives_exactly_the_uninterrupted_dataset(tmp_path):
    sweep = write_sweep(tmp_path, SLOW)
    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "collsim", "sweep", str(sweep), "--out", str(out), "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    while _done_chunks(out) < 2 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = _done_chunks(out)
    assert 2 <= done < 6, f"killed after {done} of 6 chunks"
    res = subprocess.run([sys.executable, "-m", "collsim", "sweep", str(sweep), "--out", str(out), "--resume",
                          "--quiet"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert _done_chunks(out) == 6
    assert not list(out.rglob("*.tmp"))
    collsim.sweep(sweep, tmp_path / "clean", progress=False)
    pd.testing.assert_frame_equal(collsim.read_results(out), collsim.read_results(tmp_path / "clean"))


@pytest.mark.slow
def test_dask_executor_gives_the_same_dataset_and_survives_a_killed_worker(tmp_path):
    distributed = pytest.importorskip("distributed")
    sweep = write_sweep(tmp_path, SLOW)
    collsim.sweep(sweep, tmp_path / "local", progress=False)
    ref = collsim.read_results(tmp_path / "local")
    # a local cluster of 2 worker processes started by collsim
    collsim.sweep(sweep, tmp_path / "dask", executor="dask", workers=2, progress=False)
    pd.testing.assert_frame_equal(collsim.read_results(tmp_path / "dask"), ref)
    # an existing cluster; one worker is SIGKILLed while chunks run
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        pids = client.run(os.getpid)
        out = tmp_path / "dask_killed"
        errors = []

        def run():
            try:
                collsim.sweep(sweep, out, executor="dask", scheduler=cluster.scheduler_address, progress=False)
            except BaseException as exc:          # pragma: no cover - reported below
                errors.append(exc)

        th = threading.Thread(target=run)
        th.start()
        deadline = time.monotonic() + 300
        while _done_chunks(out) < 1 and th.is_alive() and time.monotonic() < deadline:
            time.sleep(0.01)
        victim = sorted(pids.values())[0]
        os.kill(victim, signal.SIGKILL)
        done_at_kill = _done_chunks(out)
        th.join(timeout=600)
        assert done_at_kill < 6, "the worker was killed after the sweep had finished"
        assert not th.is_alive() and not errors, errors
    assert _done_chunks(out) == 6
    pd.testing.assert_frame_equal(collsim.read_results(out), ref)


BAD = [
    ("unknown top key", lambda t: "foo = 1\n" + t, "foo", "unknown key"),
    ("unknown sweep key", lambda t: t.replace('method = "grid"', 'method = "grid"\nsample = 3'), "sweep.sample",
     "unknown key"),
    ("bad method", lambda t: t.replace('"grid"', '"sobol"'), "sweep.method", "unknown method"),
    ("no such key", lambda t: t.replace('"collision.speed"', '"collision.sped"'), "collision.sped", "no such"),
    ("not numeric", lambda t: t.replace('"collision.speed" = { values = [0.4, 0.6] }',
                                        '"solver.radiation" = { values = [1, 2] }'), "solver.radiation", "numeric"),
    ("no tank", lambda t: t.replace('"collision.speed"', '"striking.tanks.0.filling"'), "striking.tanks.0.filling",
     "no tank"),
    ("distribution in grid", lambda t: t.replace('{ values = [0.4, 0.6] }',
                                                 '{ distribution = "uniform", low = 0.1, high = 0.2 }'),
     "collision.speed", "axes"),
    ("grid of invalid cases", lambda t: t.replace("[45, 90, 135]", "[0, 90, 180]"), "12 of 18 cases",
     "collision.angle"),
    ("bad num", lambda t: t.replace("num = 3", "num = 0"), "collision.eccentricity.num", ">= 1"),
    ("missing base", lambda t: t.replace(BASE60, "/nonexistent.toml"), "base", "cannot read"),
]

MC = f'''format = 1
base = "{BASE60}"
[sweep]
method = "monte_carlo"
samples = 10
seed = 1
[sweep.parameters]
"collision.speed" = {{ distribution = "normal", mean = 0.5, std = 0.1 }}
'''

BAD_MC = [
    ("negative std", lambda t: t.replace("std = 0.1", "std = -0.1"), "collision.speed.std", "> 0"),
    ("unknown distribution", lambda t: t.replace('"normal"', '"gauss"'), "distribution", "unknown distribution"),
    ("missing parameter", lambda t: t.replace(", std = 0.1", ""), "collision.speed.std", "missing"),
    ("extra parameter", lambda t: t.replace("std = 0.1", "std = 0.1, sd = 1"), "collision.speed.sd", "unknown"),
    ("no samples", lambda t: t.replace("samples = 10\n", ""), "sweep.samples", "required"),
    ("axis in mc", lambda t: t.replace('{ distribution = "normal", mean = 0.5, std = 0.1 }', "{ values = [1] }"),
     "collision.speed", "distributions"),
    ("bad trapezoid", lambda t: t.replace('distribution = "normal", mean = 0.5, std = 0.1',
                                          'distribution = "trapezoid", low = 0.1, high = 0.9, flat_fraction = 1.5'),
     "flat_fraction", "[0, 1]"),
    ("bad seed", lambda t: t.replace("seed = 1", "seed = -4"), "sweep.seed", ">= 0"),
]


@pytest.mark.parametrize("name, transform, key, rule", BAD + [(n, t, k, r) for n, t, k, r in BAD_MC],
                         ids=[c[0] for c in BAD + BAD_MC])
def test_bad_sweep_files_are_refused_and_nothing_is_written(tmp_path, name, transform, key, rule):
    text = (GRID if (name, transform, key, rule) in BAD else MC)
    bad = write_sweep(tmp_path, transform(text))
    out = tmp_path / "out"
    res = CliRunner().invoke(main, ["sweep", str(bad), "--out", str(out)])
    assert res.exit_code == 2, res.output
    assert key in res.output and rule in res.output, res.output
    assert "Traceback" not in res.output
    assert not out.exists()


def test_summarize_cli_and_shipped_example_sweeps(tmp_path):
    res = CliRunner().invoke(main, ["sweep", str(SCENARIOS / "sweep_monte_carlo.toml"), "--out",
                                    str(tmp_path / "mc")])
    assert res.exit_code == 0, res.output
    df = collsim.read_results(tmp_path / "mc")
    assert len(df) == 400
    assert set(df.status) <= {"ok", "bow_overrun", "roll_limit", "contact_grid_exceeded", "sloshing_roof", "glancing_angle"}
    assert df.status.isin(["ok", "sloshing_roof"]).mean() > 0.95          # ran through; none failed numerically
    assert df["collision.angle"].between(5, 175).all()
    res = CliRunner().invoke(main, ["summarize", str(tmp_path / "mc")])
    assert res.exit_code == 0 and "deformation_energy" in res.output and "q50" in res.output
    res = CliRunner().invoke(main, ["summarize", str(tmp_path)])
    assert res.exit_code == 2 and "not a collsim sweep folder" in res.output


@pytest.mark.parametrize("path", SWEEP_FILES, ids=[p.stem for p in SWEEP_FILES])
def test_every_shipped_sweep_runs(tmp_path, path):
    report = collsim.sweep(path, tmp_path / "out", progress=False)
    assert report.n_cases == len(plan(load_sweep(path)).cases) > 0
    assert "non_finite" not in report.status_counts
    assert report.status_counts.get("ok", 0) + report.status_counts.get("sloshing_roof", 0) >= 0.95 * report.n_cases


def test_a_sweep_over_draught_counts_its_hulls_and_warns_before_computing_many(tmp_path, caplog):
    """Each distinct hull costs a strip-theory computation: a sweep over the struck draught has one
    striking hull and one struck hull per draught; more than MANY_HULLS draws a notice up front."""
    import logging

    from collsim.runner import MANY_HULLS, _count_hulls

    def sweep(n, radiation="memory"):
        base = tmp_path / f"base_{radiation}.toml"
        base.write_text(Path(BASE60).read_text().replace('radiation = "memory"', f'radiation = "{radiation}"'))
        text = (f'format = 1\nbase = "{base.as_posix()}"\n[sweep]\nmethod = "grid"\n[sweep.parameters]\n'
                f'"struck.draught" = {{ start = 0.055, stop = 0.065, num = {n} }}\n'
                f'"collision.angle" = {{ values = [60.0, 90.0] }}\n')
        return plan(load_sweep(write_sweep(tmp_path, text, f"s{n}{radiation}.toml")))

    with caplog.at_level(logging.INFO, logger="collsim.hydro"):
        assert _count_hulls(sweep(3)) == 1 + 3
        assert not caplog.records
        assert _count_hulls(sweep(MANY_HULLS)) == 1 + MANY_HULLS
        assert len(caplog.records) == 1 and "distinct hull shapes" in caplog.records[0].getMessage()
        caplog.clear()
        assert _count_hulls(sweep(MANY_HULLS, "constant")) == 0
        assert not caplog.records


def test_a_preflight_warning_is_given_once_for_the_sweep_with_its_count(tmp_path):
    """Two glancing angles (5° and 6°: the paraboloid covers 10°…170°) are one warning, shown with the
    first one's value and the count of the cases it concerns; the cases still run (status
    glancing_angle)."""
    sweep = write_sweep(tmp_path, f'format = 1\nbase = "{BASE60}"\n[sweep]\nmethod = "grid"\n'
                                  '[sweep.parameters]\n"collision.angle" = { values = [5, 60, 6, 90] }\n')
    with pytest.warns(CollsimWarning) as record:
        report = collsim.sweep(sweep, tmp_path / "out", progress=False)
    msgs = [str(w.message) for w in record if issubclass(w.category, CollsimWarning)]
    glancing = [m for m in msgs if "glancing_angle" in m]
    assert len(glancing) == 1, msgs
    assert glancing[0].startswith("collision.angle = 5:") and "(2 of 4 cases; reported once for the sweep)" in glancing[0]
    assert report.status_counts.get("glancing_angle") == 2


def test_a_resumed_sweep_s_report_counts_every_case_of_the_folder(tmp_path):
    """The report's status counts: the chunks run now counted as they are written, the ones done
    before read from their parts — together the statuses of the dataset, case for case."""
    import collsim.runner as runner

    sweep = write_sweep(tmp_path, f'format = 1\nbase = "{BASE60}"\n[sweep]\nmethod = "grid"\nchunk_size = 2\n'
                                  '[sweep.parameters]\n"collision.angle" = { values = [5, 60, 6, 90, 7, 100] }\n')
    out = tmp_path / "out"
    with pytest.warns(CollsimWarning):
        first = collsim.sweep(sweep, out, progress=False)
    assert first.status_counts == {"glancing_angle": 3, "ok": 3}
    runner._part(out, "energy", 1).unlink()                  # chunk 1 (angles 6 and 90) is lost
    with pytest.warns(CollsimWarning):
        again = collsim.sweep(sweep, out, resume=True, progress=False)
    assert again.chunks_run == 1
    assert again.status_counts == collsim.read_results(out).status.value_counts().to_dict() == first.status_counts
