"""The quick benchmark runs end to end (a smoke test: speed is reported by it, never asserted here)."""
import json
import subprocess
import sys

import pytest

from helpers import ROOT

pytestmark = pytest.mark.slow


def quick(module, out):
    """Run ``python -m MODULE --quick --json OUT``; its stdout and the JSON it wrote."""
    res = subprocess.run([sys.executable, "-m", module, "--quick", "--json", str(out)], cwd=ROOT,
                         capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, res.stdout + res.stderr
    return res.stdout, json.loads(out.read_text())


def test_quick_benchmark_runs_and_reports(tmp_path):
    stdout, data = quick("benchmarks", tmp_path / "bench.json")
    for key in ("machine", "throughput", "limit", "scaling_cases", "sweep", "convergence", "reference_agreement"):
        assert key in data
    # the reference is an implementation of the same physics: it must agree with the kernel
    assert abs(data["reference_agreement"]["deformation_energy_rel"]) < 0.01
    assert data["sweep"]["dask_same_dataset"] is True
    print(stdout)


def test_quick_family_benchmark_runs_and_reports_every_member(tmp_path):
    from benchmarks.family import MEMBERS

    stdout, data = quick("benchmarks.family", tmp_path / "family.json")
    assert [r["member"] for r in data["members"]] == [m[0] for m in MEMBERS]
    for r in data["members"]:
        assert r["ok"] == r["cases"] and r["us_per_step"] > 0 and r["cost_p95_ms"] >= r["cost_median_ms"]
        assert r["accuracy_cases"] == 8 and 0 <= r["within_targets"] <= 8 and 0 <= r["ends_differ"] <= 8
        assert 0 <= r["within_targets_dwell"] <= 8 and r["energy_err_refined_dwell"] >= 0.0
        # a table bow evaluates every column (not convex); a paraboloid passes over some of a long contact's
        assert (r["passed_over"] == 0.0) if "bulb-and-stem" in r["member"] else (0.0 < r["passed_over"] < 1.0)
        # a dwell runs on past the first separation: it can add deformation and damage, never take any away
        assert r["second_impact_energy"] >= 0.0 and r["second_impact_damage_length"] >= 0.0
    print(stdout)
