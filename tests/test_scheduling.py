"""How a sweep's work is scheduled: the batch kernel's dynamic schedule (each thread takes the next
case), and a fresh sweep's head (its first cases computed while the rest are planned) — neither may
change a number, write before every case is validated, or leave work running behind an error."""
from __future__ import annotations

import threading

import numba
import numpy as np
import pandas as pd
import pytest

import collsim
import collsim.runner as runner
from collsim.errors import OutputError, ScenarioError
from collsim.kernels._jit import take_next
from helpers import SCENARIOS

BASE60 = (SCENARIOS / "model_scale_oblique_60.toml").as_posix()


@numba.njit(parallel=True)
def _take_all(n, per_thread, work):
    """Every thread takes values from one counter until n is reached, each writing what it took into its
    own row (so a value handed out twice shows up twice), and does ``work`` multiply-adds per value (a
    race that lasts: a thread started a few milliseconds late on a busy machine still finds values)."""
    nt = numba.get_num_threads()
    taken = np.full((nt, per_thread), -1, dtype=np.int64)
    count = np.zeros(nt, dtype=np.int64)
    sink = np.zeros(nt)
    counter = np.zeros(1, dtype=np.int64)
    for t in numba.prange(nt):
        acc = 0.0
        while True:
            i = take_next(counter)
            if i >= n:
                break
            taken[t, count[t]] = i
            count[t] += 1
            for k in range(work):
                acc = acc * 0.999999 + 1e-9 * (i + k)
        sink[t] = acc
    return taken, count, sink


def test_the_atomic_counter_hands_out_every_value_exactly_once():
    """Two threads (at least) race for 200 000 values over about half a second: together they took
    each value once — a plain read-increment-write would hand some out twice and the total would
    exceed n."""
    n = 200_000
    taken, count, _ = _take_all(n, n, 1000)
    got = np.sort(np.concatenate([taken[t, :count[t]] for t in range(len(count))]))
    assert count.sum() == n
    np.testing.assert_array_equal(got, np.arange(n))
    if numba.get_num_threads() > 1:
        assert (count > 0).sum() > 1               # the work was shared, not done by one thread


def test_the_dynamic_schedule_gives_the_serial_kernels_numbers_bit_for_bit():
    """Cases of very different cost (angle, speed, tanks) in one batch, on every thread count: the same
    bits as the serial loop, whichever thread took which case."""
    from collsim.pack import pack_batch

    base = collsim.load_scenario(SCENARIOS / "model_scale_wet.toml")
    rng = np.random.default_rng(7)
    scns = [base.replace(**{"collision.angle": float(rng.uniform(40, 140)), "collision.speed": float(rng.uniform(0.2, 1.0))})
            for _ in range(24)]
    args = pack_batch(scns).kernel_args()
    serial = runner.run_chunk(*args, parallel=False)
    old = numba.get_num_threads()
    try:
        for nt in sorted({1, numba.config.NUMBA_NUM_THREADS}):
            numba.set_num_threads(nt)
            par = runner.run_chunk(*args)
            for a, b in zip(serial, par):
                np.testing.assert_array_equal(a, b)
    finally:
        numba.set_num_threads(old)


def _sweep_file(tmp_path, stop=0.3, n=80, chunk=20, radiation="constant"):
    base = tmp_path / "base.toml"
    base.write_text(open(BASE60).read().replace('radiation = "memory"', f'radiation = "{radiation}"'))
    p = tmp_path / f"sweep_{stop}_{radiation}.toml"
    p.write_text(f'format = 1\nbase = "{base.as_posix()}"\n[sweep]\nmethod = "grid"\nchunk_size = {chunk}\n'
                 f'[sweep.parameters]\n"collision.eccentricity" = {{ start = -0.3, stop = {stop}, num = {n} }}\n')
    return p


@pytest.fixture
def heads(monkeypatch):
    """The heads started in the test (None where a sweep ran without one)."""
    started = []
    real = runner._Head.start

    def spy(*a, **k):
        h = real(*a, **k)
        started.append(h)
        return h

    monkeypatch.setattr(runner._Head, "start", spy)
    return started


def _no_head_running():
    return not any(t.name == "collsim-head" and t.is_alive() for t in threading.enumerate())


def test_a_sweep_with_a_head_gives_the_dataset_and_the_progress_of_one_without(tmp_path, heads, monkeypatch,
                                                                               capsys):
    sweep = _sweep_file(tmp_path)
    collsim.sweep(sweep, tmp_path / "head", progress=True)
    assert "80/80" in capsys.readouterr().err
    assert heads[-1] is not None and heads[-1].stop == 80 // runner.HEAD_SHARE
    monkeypatch.setattr(runner, "HEAD_MIN", 10**9)
    collsim.sweep(sweep, tmp_path / "plain", progress=False)
    assert heads[-1] is None
    a, b = collsim.read_results(tmp_path / "head"), collsim.read_results(tmp_path / "plain")
    assert len(a) == 80 and (a.status == "ok").all()
    pd.testing.assert_frame_equal(a, b)
    assert runner.check_folder(tmp_path / "head").complete
    assert _no_head_running()


def test_a_bad_case_after_the_head_writes_nothing_and_is_reported_as_without_a_head(tmp_path, heads, monkeypatch):
    """Eccentricities past the parallel midbody (|e| <= 0.4) come after the head: the head has started,
    but the sweep is refused with the whole sweep's grouped report and no folder appears."""
    sweep = _sweep_file(tmp_path, stop=0.5)
    with pytest.raises(ScenarioError) as with_head:
        collsim.sweep(sweep, tmp_path / "out", progress=False)
    assert heads[-1] is not None
    assert not (tmp_path / "out").exists() and _no_head_running()
    monkeypatch.setattr(runner, "HEAD_MIN", 10**9)
    with pytest.raises(ScenarioError) as without:
        collsim.sweep(sweep, tmp_path / "out", progress=False)
    assert str(with_head.value) == str(without.value) and "collision.eccentricity" in str(with_head.value)


def test_an_interrupted_planning_waits_for_the_head_and_writes_nothing(tmp_path, heads, monkeypatch):
    real = runner.plan

    def plan(sweep, *a, start=0, **k):
        if start > 0:                                  # the cases after the head
            raise KeyboardInterrupt
        return real(sweep, *a, start=start, **k)

    monkeypatch.setattr(runner, "plan", plan)
    with pytest.raises(KeyboardInterrupt):
        collsim.sweep(_sweep_file(tmp_path), tmp_path / "out", progress=False)
    assert heads[-1] is not None and _no_head_running()
    assert not (tmp_path / "out").exists()


def test_no_head_for_an_unusable_folder_a_resume_a_small_sweep_or_an_unsolved_hull(tmp_path, heads, monkeypatch):
    """A folder that holds something else is refused before any case is computed; a resume, a sweep of
    fewer than HEAD_MIN cases and one whose hull is not solved yet on this machine (the solve, ~20 s,
    would delay the validation of the rest) run without a head."""
    calls = []
    real_run = runner.run_chunk
    monkeypatch.setattr(runner, "run_chunk", lambda *a, **k: calls.append(1))
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "notes.txt").write_text("mine")
    with pytest.raises(OutputError, match="not empty"):
        collsim.sweep(_sweep_file(tmp_path), tmp_path / "full", progress=False)
    assert not calls and heads == []
    monkeypatch.setattr(runner, "run_chunk", real_run)
    small = _sweep_file(tmp_path, n=40)
    collsim.sweep(small, tmp_path / "small", progress=False)
    assert heads == [None]
    collsim.sweep(small, tmp_path / "small", resume=True, progress=False)
    assert heads == [None]                             # a resume does not try
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path / "empty-cache"))
    pl = runner.plan(collsim.load_sweep(_sweep_file(tmp_path, radiation="memory")), start=0, stop=10)
    assert runner._count_hulls(pl, uncached=True) == 2            # striking and struck hull, neither solved here
    assert runner._count_hulls(pl) == 2
    assert runner._Head.start(collsim.load_sweep(_sweep_file(tmp_path, radiation="memory")), tmp_path / "new", 20,
                              None) is None
