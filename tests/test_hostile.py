"""Hostile inputs of #17, each the exact input that failed: refused by validate and run with one line
that names the key and what would be accepted (nothing written), and a blow-up that slips past
validation gets a numerical status, never a physical one."""
from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

import collsim
from collsim.cli import main
from collsim.errors import ScenarioError
from helpers import SCENARIOS

OBL = SCENARIOS / "model_scale_oblique_60.toml"


def edited(tmp_path, pattern, repl):
    text = OBL.read_text()
    new, n = re.subn(pattern, repl, text, count=1, flags=re.M)
    assert n == 1, pattern
    path = tmp_path / "bad.toml"
    path.write_text(new)
    return path


HOSTILE = [
    ("angle 179.999", r"^angle = .*$", "angle = 179.999", "solver.time_step", "glancing collision.angle"),
    ("angle 1e-6", r"^angle = .*$", "angle = 1e-6", "solver.time_step", "more than the 5e+06 a case may take"),
    ("time_step 1e-12", r"^\[solver\]$", "[solver]\ntime_step = 1e-12", "solver.time_step", "time_step >= "),
    ("max_duration 1e9", r"^\[solver\]$", "[solver]\nmax_duration = 1e9", "solver.max_duration", "max_duration <= "),
    ("c 1e-9", r"^c = .*$", "c = 1e-9", "solver.time_step", "far too stiff"),
    ("crushing strength 1e15", r"^crushing_strength = .*$", "crushing_strength = 1e15", "solver.time_step",
     "far too stiff"),
    ("speed 1e6", r"^speed = .*$", "speed = 1e6", "collision.speed", "Froude number <= 1"),
    ("friction 1e6", r"^friction_coefficient = .*$", "friction_coefficient = 1e6",
     "struck.side.friction_coefficient", "in [0, 10]"),
    ("gm_t 1e4", r"^\[striking\]$", "[striking]\ngm_t = 1e4", "striking.gm_t", "the breadth"),
]


@pytest.mark.parametrize("name, pattern, repl, key, words", HOSTILE, ids=[h[0] for h in HOSTILE])
def test_inputs_beyond_what_a_case_may_take_or_the_model_describes_are_refused(tmp_path, name, pattern, repl, key,
                                                                               words):
    bad = edited(tmp_path, pattern, repl)
    for args in (["validate", str(bad)], ["run", str(bad), "--out", str(tmp_path / "out")]):
        res = CliRunner().invoke(main, args)
        assert res.exit_code == 2, res.output
        line = res.output.strip()
        assert "\n" not in line and "Traceback" not in line
        assert line.startswith(f"error: {key}:") and words in line, line
    assert not (tmp_path / "out").exists()


def test_a_long_time_series_is_refused_before_the_run_and_points_to_the_interval():
    scn = collsim.load_scenario(OBL)
    fine = scn.replace(**{"solver.time_step": 4e-6})          # 1.27 million steps: allowed without a time series
    with pytest.raises(ScenarioError) as err:
        collsim.simulate(fine, timeseries=True)
    assert err.value.key == "solver.output_interval" and ">= 2" in str(err.value)


def test_a_blow_up_gets_a_numerical_status_not_a_physical_one():
    """The friction of 1e6 that ended as roll_limit with 5.7e10 J out of 4.7 J, forced past the
    validation: the broken energy balance is seen first — status energy_balance."""
    import copy

    scn = copy.deepcopy(collsim.load_scenario(OBL))        # a private copy: validated objects are shared
    object.__setattr__(scn.struck.side, "friction_coefficient", 1e6)
    res = collsim.simulate(scn, timeseries=False)
    assert res.energy.max_energy_balance_error.iloc[0] > 1.0
    assert res.status == "energy_balance"


def test_failures_only_packing_finds_are_grouped_not_one_at_a_time():
    """Cases whose ship turns out unstable only when packed (forced past validation here): every
    failing case is named in one grouped error, with the others still checked."""
    import dataclasses

    from collsim.pack import pack_batch

    import copy

    base = collsim.load_scenario(OBL)
    scns = [copy.deepcopy(base.replace(**{"collision.angle": a})) for a in (50.0, 60.0, 70.0, 80.0)]
    for k in (1, 3):
        unstable = dataclasses.replace(scns[k].struck, kg=0.05)
        object.__setattr__(unstable, "kg", 5.0)            # COG far above the deck: GM < 0
        object.__setattr__(scns[k], "struck", unstable)
    with pytest.raises(ScenarioError) as err:
        pack_batch(scns, labels=pd.DataFrame({"collision.angle": [s.collision.angle for s in scns]}))
    msg = str(err.value)
    assert "2 of 4 cases fail validation: 2 × struck.kg: the ship is unstable" in msg
    assert "case 1: collision.angle = 60" in msg and "case 3: collision.angle = 80" in msg
    chunk = pd.DataFrame({"collision.angle": [s.collision.angle for s in scns]}, index=[4000, 4001, 4002, 4003])
    with pytest.raises(ScenarioError) as err:          # a streamed chunk's cases: their ids in the sweep
        pack_batch(scns, labels=chunk)
    assert "case 4001: collision.angle = 60" in str(err.value) and "case 4003: collision.angle = 80" in str(err.value)


@pytest.mark.slow
def test_an_unreachable_scheduler_is_one_line_and_the_folder_resumes(tmp_path):
    base = tmp_path / "base.toml"
    base.write_text(OBL.read_text().replace('radiation = "memory"', 'radiation = "constant"'))
    sweep = tmp_path / "s.toml"
    sweep.write_text(f'format = 1\nbase = "{base.as_posix()}"\n[sweep]\nmethod = "grid"\n[sweep.parameters]\n'
                     '"collision.angle" = { values = [60.0, 90.0] }\n')
    out = tmp_path / "out"
    res = CliRunner().invoke(main, ["sweep", str(sweep), "--out", str(out), "--executor", "dask",
                                    "--scheduler", "tcp://127.0.0.1:1"])
    assert res.exit_code == 2 and "cannot connect" in res.output and "Traceback" not in res.output
    assert len(res.output.strip().splitlines()) == 1
    assert not [p for p in out.rglob("*") if ".tmp" in p.name]
    res = CliRunner().invoke(main, ["sweep", str(sweep), "--out", str(out), "--resume", "--quiet"])
    assert res.exit_code == 0 and collsim.read_results(out).attrs["complete"]


def test_a_ship_far_narrower_than_its_draught_runs_to_finite_numbers(tmp_path, monkeypatch):
    """breadth/draught 0.12 with an explicit GM (the checks let it through): the strip theory's
    free-surface Green function was NaN on its deepest panels at the top of the hull's frequency
    range, and the run ended in a traceback from the retardation transform.  Now it runs, its energies
    balance, and nothing in its rows is NaN but what is NaN by definition."""
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path / "cache"))       # solved here, not read
    text = OBL.read_text()
    for pattern, repl in ((r"^breadth = 0\.234$", "breadth = 0.007"), (r"^mass = 25\.72$", "mass = 0.77"),
                          (r"^gyradius = \[0\.089, 0\.57, 0\.57\]$", "gyradius = [0.003, 0.57, 0.57]\ngm_t = 0.005")):
        text, n = re.subn(pattern, repl, text, count=1, flags=re.M)
        assert n == 1, pattern
    path = tmp_path / "narrow.toml"
    path.write_text(text)
    res = CliRunner().invoke(main, ["run", str(path), "--out", str(tmp_path / "out"), "--no-timeseries", "--quiet"])
    assert res.exit_code == 0 and "Traceback" not in res.output, res.output
    e = pd.read_parquet(tmp_path / "out" / "energy.parquet")
    p = pd.read_parquet(tmp_path / "out" / "penetration.parquet")
    assert e.status.iloc[0] == "ok"
    assert e.deformation_energy.iloc[0] > 0 and p.max_penetration.iloc[0] > 0
    assert abs(e.energy_balance_error.iloc[0]) < 1e-9
    assert all(np.isfinite(e[c].iloc[0]) for c in ("radiation_damping_work_striking", "radiation_damping_work_struck"))
    assert e.radiation_damping_work_striking.iloc[0] > 0
