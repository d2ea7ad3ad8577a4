"""Single-run outputs: Parquet tables with docs/outputs.md's columns, units, provenance; CLI and API;
the batch kernel equals single runs bit for bit."""
import json
import subprocess
import sys

import numba
import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
from click.testing import CliRunner

import collsim
from collsim.cli import main
from collsim.kernels import layout as L
from collsim.kernels.batch import simulate_batch
from collsim.pack import pack_batch
from helpers import BASE, SCENARIO_FILES

ENERGY = ["available_energy", "deformation_energy", "plastic_energy", "elastic_energy", "friction_work",
          "kinetic_energy_striking", "kinetic_energy_struck", "radiation_damping_work_striking",
          "radiation_damping_work_struck", "drag_work_striking", "drag_work_struck", "restoring_energy",
          "sloshing_energy", "bending_energy", "energy_balance_error", "max_error_estimate"]
PENETRATION = ["max_penetration", "damage_x_min", "damage_x_max", "damage_length", "damage_z_min", "damage_z_max",
               "tip_x_end", "tip_y_end", "path_x", "path_y", "max_normal_force", "max_tangential_force",
               "contact_duration", "sliding_distance"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    res = CliRunner().invoke(main, ["run", str(BASE), "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "deformation" in res.output and "status            ok" in res.output
    return out


def test_tables_have_the_public_columns_units_and_provenance(run_dir):
    scn = collsim.load_scenario(BASE)
    for name, cols in (("energy", ENERGY), ("penetration", PENETRATION)):
        t = pq.read_table(run_dir / f"{name}.parquet")
        assert t.column_names[:2] == ["case_id", "status"]
        assert set(cols) <= set(t.column_names)
        assert t.num_rows == 1
        for f in t.schema:
            assert b"unit" in f.metadata
        meta = json.loads(t.schema.metadata[b"collsim"])
        assert meta["collsim_version"] == collsim.__version__
        assert meta["scenario_hash"] == scn.hash
        assert meta["scenario"]["collision"]["angle"] == 60.0
    energy = pd.read_parquet(run_dir / "energy.parquet")
    assert energy.status.iloc[0] == "ok"
    for c in ("sloshing_energy", "bending_energy"):
        assert energy[c].iloc[0] == 0.0                           # no tanks, no girder in this scenario
    assert energy.radiation_damping_work_struck.iloc[0] > 0       # the default radiation has memory
    pen = pd.read_parquet(run_dir / "penetration.parquet")
    assert len(pen.path_x.iloc[0]) == L.PATH_N
    assert pq.read_schema(run_dir / "penetration.parquet").field("max_penetration").metadata[b"unit"] == b"m"


def test_timeseries_is_consistent_with_the_summary_tables(run_dir):
    ts = pd.read_parquet(run_dir / "timeseries.parquet")
    e = pd.read_parquet(run_dir / "energy.parquet").iloc[0]
    p = pd.read_parquet(run_dir / "penetration.parquet").iloc[0]
    assert np.all(np.diff(ts.t) > 0)
    assert ts.deformation_energy.max() == pytest.approx(e.deformation_energy, rel=1e-12)
    assert ts.penetration.max() == pytest.approx(p.max_penetration, rel=1e-12)
    assert ts.normal_force.abs().max() == pytest.approx(p.max_normal_force, rel=1e-12)
    assert np.abs(ts.energy_balance_error).max() < 0.005
    for col in ("striking_x", "struck_v", "force_y", "moment_z", "tip_x", "kinetic_energy_struck"):
        assert col in ts.columns


def test_results_are_reproducible_and_api_matches_cli(run_dir):
    a = collsim.simulate(collsim.load_scenario(BASE))
    b = collsim.simulate(collsim.load_scenario(BASE))
    pd.testing.assert_frame_equal(a.energy, b.energy)
    pd.testing.assert_frame_equal(a.timeseries, b.timeseries)
    pd.testing.assert_frame_equal(a.energy, pd.read_parquet(run_dir / "energy.parquet"))


def test_no_partial_files_are_left(run_dir):
    assert sorted(p.name for p in run_dir.iterdir()) == ["energy.parquet", "penetration.parquet",
                                                         "timeseries.parquet"]


def test_batch_kernel_equals_single_runs_bit_for_bit():
    scns = [collsim.load_scenario(p) for p in SCENARIO_FILES]
    packed = pack_batch(scns)
    n = packed.n_cases
    out = np.zeros((n, L.N_OUT))
    status = np.zeros(n, dtype=np.int64)
    path = np.zeros((n, L.PATH_N, 2))
    simulate_batch(*packed.kernel_args(), out, status, path, numba.get_num_threads())
    for i, scn in enumerate(scns):
        single = collsim.simulate(scn, timeseries=False)
        assert L.STATUS_NAMES[status[i]] == single.status
        np.testing.assert_array_equal(out[i, L.OUT_DEFORMATION], single.energy.deformation_energy.iloc[0])
        np.testing.assert_array_equal(out[i, L.OUT_MAX_PEN], single.penetration.max_penetration.iloc[0])
        np.testing.assert_array_equal(path[i, :, 0], single.penetration.path_x.iloc[0])
    # distinct ships are packed once: the dry model-scale scenarios share their two ships
    def distinct(p, k):
        d = collsim.load_scenario(p).to_dict()
        return json.dumps([d[k], d["environment"], d["solver"]["sloshing"], d["solver"]["hull_bending"],
                           d["solver"]["radiation"]], sort_keys=True)

    n_distinct = len({distinct(p, k) for p in SCENARIO_FILES for k in ("striking", "struck")})
    assert packed.ship_table.shape[0] == n_distinct < 2 * len(scns)


def test_python_dash_m_and_version():
    res = subprocess.run([sys.executable, "-m", "collsim", "--version"], capture_output=True, text=True)
    assert res.returncode == 0 and collsim.__version__ in res.stdout
    res = subprocess.run([sys.executable, "-m", "collsim", "validate", str(BASE)], capture_output=True, text=True)
    assert res.returncode == 0 and "valid" in res.stdout


def test_the_run_summary_accounts_for_every_energy_component(tmp_path):
    """Issue #17's item: the summary left out radiation damping, sloshing and bending (80 % of the
    available energy for the full-scale case).  Its end-of-run lines must add up to 100 % with the
    residual, and each equal its column."""
    import re

    from click.testing import CliRunner

    from collsim.cli import main
    from helpers import SCENARIOS

    res = CliRunner().invoke(main, ["run", str(SCENARIOS / "full_scale_inland_tanker.toml"), "--out",
                                    str(tmp_path / "r"), "--no-timeseries"])
    assert res.exit_code == 0, res.output
    lines = res.output.split("where the available energy is at the end")[1].split("decoupled")[0].splitlines()[1:]
    shares = {re.match(r"\s*([a-z ,]+?)\s+-?\d", ln).group(1): float(re.findall(r"(-?[\d.]+) %", ln)[0])
              for ln in lines if "%" in ln}
    assert set(shares) == {"plastic work", "kinetic, striking", "kinetic, struck", "radiation damping", "drag",
                           "restoring", "sloshing", "hull bending", "residual"}
    assert shares["sloshing"] > 5 and shares["radiation damping"] > 0.5 and shares["hull bending"] > 0.5
    assert sum(shares.values()) == pytest.approx(100.0, abs=0.3)       # rounding of nine 0.1 % figures
    e = pd.read_parquet(tmp_path / "r" / "energy.parquet").iloc[0]
    total = (e.plastic_energy + e.kinetic_energy_striking + e.kinetic_energy_struck + e.radiation_damping_work_striking
             + e.radiation_damping_work_struck + e.drag_work_striking + e.drag_work_struck + e.restoring_energy
             + e.sloshing_energy + e.bending_energy)
    assert total / e.available_energy == pytest.approx(1.0 - e.energy_balance_error, abs=1e-12)


def test_no_timeseries_writes_none_and_removes_a_stale_one(tmp_path):
    """Issue #17's item: `run --no-timeseries` wrote an empty timeseries.parquet; a run without one
    into a folder of an earlier run left the old one beside the new tables."""
    from click.testing import CliRunner

    from collsim.cli import main
    from helpers import BASE

    out = tmp_path / "r"
    assert CliRunner().invoke(main, ["run", str(BASE), "--out", str(out), "--quiet"]).exit_code == 0
    assert (out / "timeseries.parquet").exists()
    assert CliRunner().invoke(main, ["run", str(BASE), "--out", str(out), "--quiet", "--no-timeseries"]).exit_code == 0
    assert sorted(p.name for p in out.iterdir()) == ["energy.parquet", "penetration.parquet"]
