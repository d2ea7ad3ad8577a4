"""Sweeps of any size (#17): a sweep's rows are the same whatever range they are drawn in; beyond
PLAN_AHEAD cases a sweep is planned, validated and run chunk by chunk (to the dataset the whole-plan
run writes), its manifest compact; what one folder cannot hold is refused at once."""
from __future__ import annotations

import json
import time

import pandas as pd
import pytest

import collsim
import collsim.runner as runner
from collsim.design import sweep_from_dict
from collsim.errors import ScenarioError
from helpers import SCENARIOS


@pytest.fixture(scope="module")
def const_base(tmp_path_factory):
    path = tmp_path_factory.mktemp("large") / "base.toml"
    path.write_text((SCENARIOS / "model_scale_oblique_60.toml").read_text()
                    .replace('radiation = "memory"', 'radiation = "constant"'))
    return path.as_posix()


def mc(base, samples=30, chunk=4, **params):
    params = params or {"collision.angle": {"distribution": "uniform", "low": 40.0, "high": 140.0},
                        "collision.speed": {"distribution": "uniform", "low": 0.3, "high": 0.7}}
    return sweep_from_dict({"format": 1, "base": base,
                            "sweep": {"method": "monte_carlo", "samples": samples, "seed": 5, "chunk_size": chunk,
                                      "parameters": params}})


def test_design_rows_are_the_same_whatever_range_they_are_drawn_in(const_base):
    sw = mc(const_base, samples=50)
    whole = sw.design()
    parts = pd.concat([sw.design(a, min(a + 7, 50)) for a in range(0, 50, 7)], ignore_index=True)
    pd.testing.assert_frame_equal(whole, parts)
    grid = sweep_from_dict({"format": 1, "base": const_base, "sweep": {"method": "grid", "parameters": {
        "collision.angle": {"start": 40.0, "stop": 140.0, "num": 7},
        "collision.speed": {"values": [0.3, 0.5, 0.7]}}}})
    g = grid.design()
    assert len(g) == 21 and list(g["collision.angle"][:3]) == [40.0] * 3          # the first axis slowest
    pd.testing.assert_frame_equal(g.iloc[5:17].reset_index(drop=True), grid.design(5, 17))


def test_a_streamed_sweep_writes_the_dataset_of_the_whole_plan(const_base, tmp_path, monkeypatch):
    """The same 30-case sweep planned whole and streamed chunk by chunk (PLAN_AHEAD lowered), its manifest
    compact (COMPACT_CHUNKS lowered): the same datasets; killed after three chunks (parts removed),
    --resume finishes it to the same."""
    sw = mc(const_base)
    whole = collsim.sweep(sw, tmp_path / "whole", progress=False)
    monkeypatch.setattr(runner, "PLAN_AHEAD", 10)
    monkeypatch.setattr(runner, "COMPACT_CHUNKS", 3)
    rep = collsim.sweep(sw, tmp_path / "streamed", progress=False)
    assert rep.chunks_run == 8 and rep.status_counts == whole.status_counts
    assert sum(rep.status_counts.values()) == 30
    m = json.loads((tmp_path / "streamed" / "manifest.json").read_text())
    assert "chunks" not in m and m["chunk_count"] == 8 and m["done_ranges"] == [[0, 7]]
    pd.testing.assert_frame_equal(collsim.read_results(tmp_path / "whole"), collsim.read_results(tmp_path / "streamed"))
    for i in (3, 4, 6):
        (tmp_path / "streamed" / "energy" / f"part-{i:05d}.parquet").unlink()
    assert "INCOMPLETE" in collsim.summarize(tmp_path / "streamed")
    rep = collsim.sweep(sw, tmp_path / "streamed", resume=True, progress=False)
    assert rep.chunks_run == 3
    assert rep.status_counts == whole.status_counts     # the whole dataset's, not the three chunks' run now
    pd.testing.assert_frame_equal(collsim.read_results(tmp_path / "whole"), collsim.read_results(tmp_path / "streamed"))


def test_a_streamed_sweep_refuses_a_broken_first_chunk_before_writing_and_stops_at_a_later_one(
        const_base, tmp_path, monkeypatch):
    monkeypatch.setattr(runner, "PLAN_AHEAD", 10)
    bad_first = mc(const_base, **{"collision.speed": {"distribution": "uniform", "low": -1.0, "high": 0.5}})
    with pytest.raises(ScenarioError) as err:
        collsim.sweep(bad_first, tmp_path / "a", progress=False)
    assert "cases fail validation" in str(err.value) and not (tmp_path / "a").exists()
    grid = sweep_from_dict({"format": 1, "base": const_base, "sweep": {"method": "grid", "chunk_size": 4,
                                                                        "parameters": {
        "collision.speed": {"values": [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 60.0, 0.5]}}}})
    with pytest.raises(ScenarioError) as err:
        collsim.sweep(grid, tmp_path / "b", progress=False)
    assert "case 10: collision.speed = 60" in str(err.value)
    assert collsim.read_results(tmp_path / "b", partial=True).case_id.tolist() == list(range(8))


def test_what_one_folder_cannot_hold_is_refused_at_once(const_base):
    t0 = time.monotonic()
    big_axis = {"start": 40.0, "stop": 140.0, "num": 10_000_000}
    sw = sweep_from_dict({"format": 1, "base": const_base, "sweep": {"method": "grid",
                                                                      "parameters": {"collision.angle": big_axis}}})
    assert sw.n_cases == 10_000_000 and sw.design(9_999_998)["collision.angle"].tolist() == pytest.approx(
        [140.0 - 1e-5, 140.0])
    for over, key in ((dict(method="grid", parameters={"collision.angle": big_axis, "collision.speed": big_axis}),
                       "sweep.parameters"),
                      (dict(method="monte_carlo", samples=10 ** 10, parameters={
                          "collision.angle": {"distribution": "uniform", "low": 40.0, "high": 140.0}}), "sweep.samples"),
                      (dict(method="lhs", samples=10 ** 8, parameters={
                          "collision.angle": {"distribution": "uniform", "low": 40.0, "high": 140.0}}), "sweep.samples")):
        with pytest.raises(ScenarioError) as err:
            sweep_from_dict({"format": 1, "base": const_base, "sweep": over})
        assert err.value.key == key and ("split it" in str(err.value) or "monte_carlo" in str(err.value))
    assert time.monotonic() - t0 < 10


@pytest.mark.slow
def test_a_streamed_sweep_on_dask_writes_the_same_dataset(const_base, tmp_path, monkeypatch):
    """The chunks of a large sweep handed to a local Dask cluster as they are planned: the dataset of
    the whole-plan local run."""
    sw = mc(const_base, samples=22, chunk=3)
    collsim.sweep(sw, tmp_path / "whole", progress=False)
    monkeypatch.setattr(runner, "PLAN_AHEAD", 10)
    rep = collsim.sweep(sw, tmp_path / "dask", executor="dask", workers=2, progress=False)
    assert rep.chunks_run == 8 and sum(rep.status_counts.values()) == 22
    pd.testing.assert_frame_equal(collsim.read_results(tmp_path / "whole"), collsim.read_results(tmp_path / "dask"))
