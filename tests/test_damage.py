"""Damage statistics (collsim.damage, ``collsim damage``): the SOLAS and MARPOL reference densities
against their published check values and their own integrals, the empirical statistics of samples
drawn from them, and a sweep's dataset through the command."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from scipy import integrate

import collsim
from collsim import damage as D
from collsim.cli import main
from helpers import SCENARIOS

LENGTHS = (30.0, 120.0, 198.0, 230.0, 260.0, 300.0, 420.0)


def test_solas_damage_length_density_has_its_published_check_values():
    """REFERENCE values for L_s ≤ 198 m: J_m = 0.3030, J_k = 0.1515, b11 = −65.34, b21 = −7.26,
    b22 = 2.20, b12 = b0 = 11.0; mean J = 0.0673, median 0.0542, F(J_k) = 11/12."""
    c = D.solas_coefficients(150.0)
    assert (c.j_m, c.j_k) == pytest.approx((0.3030, 0.1515), abs=5e-5)
    assert (c.b11, c.b12, c.b21, c.b22) == pytest.approx((-65.34, 11.0, -7.26, 2.20), abs=5e-3)
    ref = D.solas_mixture([150.0])
    assert ref.mean() == pytest.approx(0.0673, abs=5e-5)
    assert ref.quantile(0.5) == pytest.approx(0.0542, abs=5e-5)
    assert float(D.solas_cdf(c.j_k, 150.0)) == pytest.approx(11 / 12, rel=1e-12)


@pytest.mark.parametrize("length", LENGTHS)
def test_solas_density_integrates_to_one_and_its_cdf_is_its_integral(length):
    """For every length (below 198 m, between 198 and 260 m where J_m = 60/L_s, beyond L* = 260 m
    where the density is scaled): ∫f = 1 over [0, J_m], F(J_k) = 11/12, the density ≥ 0, and the closed
    cdf is the quadrature of the density at random points."""
    c = D.solas_coefficients(length)
    assert c.j_m == pytest.approx(min(10 / 33, 60.0 / length), rel=1e-12)
    total, _ = integrate.quad(lambda j: float(D.solas_pdf(j, length)), 0.0, c.j_m, points=[c.j_k])
    assert total == pytest.approx(1.0, abs=1e-10)
    assert float(D.solas_cdf(c.j_k, length)) == pytest.approx(11 / 12, rel=1e-12)
    assert float(D.solas_cdf(2 * c.j_m, length)) == pytest.approx(1.0, abs=1e-12)
    assert (D.solas_pdf(np.linspace(0, c.j_m, 1001), length) >= -1e-12).all()
    for j in np.random.default_rng(7).uniform(0.0, c.j_m, 5):
        q, _ = integrate.quad(lambda t: float(D.solas_pdf(t, length)), 0.0, j, points=[c.j_k] if j > c.j_k else None)
        assert float(D.solas_cdf(j, length)) == pytest.approx(q, abs=1e-10)


def test_solas_density_is_continuous_in_the_ship_length_at_198_and_260_m():
    """The two regimes meet: J_m = 60/L_s reaches 10/33 at 198 m, and the scaled density beyond 260 m
    starts where the unscaled one ends."""
    for at in (198.0, 260.0):
        lo, hi = D.solas_coefficients(at * (1 - 1e-9)), D.solas_coefficients(at * (1 + 1e-9))
        for name in ("j_m", "j_k", "b11", "b12", "b21", "b22"):
            assert getattr(hi, name) == pytest.approx(getattr(lo, name), rel=1e-6), (at, name)


def test_marpol_side_damage_densities_have_their_published_check_values():
    """REFERENCE: mean y = 0.0666; mean z = 0.0465, median z = 0.0251, P(z > 0.1) = 0.112; both
    densities integrate to 1; the penetration's cdf is MARPOL's PS_y as printed."""
    for pdf in (D.marpol_length_pdf, D.marpol_penetration_pdf):
        total, _ = integrate.quad(lambda x: float(pdf(x)), 0.0, 0.3, points=[0.05, 0.1, 0.2])
        assert total == pytest.approx(1.0, abs=1e-10)
    assert D.MARPOL_Y.mean() == pytest.approx(0.0666, abs=5e-5)
    assert D.MARPOL_Z.mean() == pytest.approx(0.0465, abs=5e-5)
    assert D.MARPOL_Z.quantile(0.5) == pytest.approx(0.0251, abs=5e-5)
    assert 1.0 - float(D.marpol_penetration_cdf(0.1)) == pytest.approx(0.112, abs=1e-12)

    def ps_y(z):                                       # as printed in MEPC.110(49)
        if z <= 0.05:
            return (24.96 - 199.6 * z) * z
        if z < 0.1:
            return 0.749 + (5 - 44.4 * (z - 0.05)) * (z - 0.05)
        return min(1.0, 0.888 + 0.56 * (z - 0.1))

    for z in np.linspace(0.0, 0.4, 81):
        assert float(D.marpol_penetration_cdf(z)) == pytest.approx(ps_y(z), abs=1e-12)


def _rejection_sample(pdf, end, top, n, seed):
    """n draws from a density on [0, end] bounded by ``top``, by rejection (independent of any cdf)."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        x = rng.uniform(0.0, end, 4 * n)
        keep = x[rng.uniform(0.0, top, x.size) < pdf(x)]
        out.extend(keep.tolist())
    return np.sort(np.array(out[:n]))


def test_statistics_of_a_sample_drawn_from_solas_converge_to_it():
    """Samples of 200, 2 000, 20 000 damage lengths drawn from SOLAS's density (L_s = 150 m) by
    rejection: the KS distance shrinks like 1/√n and stays inside the DKW band, the sample mean tends to
    0.0673; the same samples against MARPOL's penetration density are rejected (the test has power)."""
    ref = D.solas_mixture([150.0])
    dist = []
    for n in (200, 2000, 20000):
        j = _rejection_sample(lambda x: D.solas_pdf(x, 150.0), 10 / 33, 11.0, n, seed=n)
        c = D.Comparison("J", "damage_length", j, ref, 0.95)
        d, p = c.ks()
        assert d < c.band
        assert j.mean() == pytest.approx(0.0673, abs=4 * j.std() / math.sqrt(n))
        dist.append(d * math.sqrt(n))
        wrong = D.Comparison("J", "damage_length", j, D.MARPOL_Z, 0.95).ks()
        assert wrong[1] < 1e-6 and wrong[0] > 3 * c.band
    assert max(dist) < 1.36 * 1.2                    # √n·D stays O(1): the 95 % point of Kolmogorov's law


def test_a_fleet_of_struck_ships_is_compared_with_the_mixture_of_their_densities():
    """Half the cases on 150 m ships (J ≤ 0.303), half on 400 m ones (J ≤ 0.15): the sample matches the
    mixture, not either ship's own density."""
    a = _rejection_sample(lambda x: D.solas_pdf(x, 150.0), 10 / 33, 11.0, 3000, seed=1)
    b = _rejection_sample(lambda x: D.solas_pdf(x, 400.0), 0.15, 25.0, 3000, seed=2)
    j = np.sort(np.concatenate([a, b]))
    lengths = np.r_[np.full(3000, 150.0), np.full(3000, 400.0)]
    mix = D.Comparison("J", "damage_length", j, D.solas_mixture(lengths), 0.95)
    assert mix.ks()[0] < mix.band
    for one in (150.0, 400.0):
        assert D.Comparison("J", "damage_length", j, D.solas_mixture([one]), 0.95).ks()[0] > 3 * mix.band
    assert "150 … 400 m" in D.solas_mixture(lengths).name


GRID_OVER_LENGTH = """format = 1
base = "{base}"
[sweep]
method = "grid"
[sweep.parameters]
"struck.length" = { values = [2.0, 2.6] }
"collision.angle" = { values = [60.0, 90.0, 120.0] }
"""


@pytest.fixture(scope="module")
def mc_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("damage") / "mc"
    text = (SCENARIOS / "sweep_monte_carlo.toml").read_text().replace("samples = 400", "samples = 60")
    sweep = out.parent / "mc.toml"
    sweep.write_text(text.replace('base = "model_scale_wet.toml"',
                                  f'base = "{(SCENARIOS / "model_scale_wet.toml").as_posix()}"'))
    collsim.sweep(sweep, out, progress=False)
    return out


def test_damage_command_reads_a_sweep_and_draws_its_curves(mc_dir, tmp_path):
    """``collsim damage DIR --plot OUT``: the counted and the left-out cases add up to the dataset, the
    sample is each damaged ok case's damage length / L, penetration / B, vertical extent / D of the base
    scenario's struck ship, and three figures are written."""
    res = CliRunner().invoke(main, ["damage", str(mc_dir), "--plot", str(tmp_path / "fig")])
    assert res.exit_code == 0, res.output
    df = collsim.read_results(mc_dir)
    ds = collsim.damage_statistics(mc_dir)
    assert ds.cases == len(df) == ds.counted + ds.no_damage + sum(ds.excluded.values())
    struck = collsim.load_scenario(SCENARIOS / "model_scale_wet.toml").struck
    ok = df[(df.status == "ok") & (df.damage_length > 0)]
    by = {c.quantity: c for c in ds.comparisons}
    assert by["J = damage length / L"].values == pytest.approx(np.sort(ok.damage_length / struck.length), rel=1e-12)
    assert by["z = penetration / B"].values == pytest.approx(np.sort(ok.max_penetration / struck.breadth), rel=1e-12)
    assert by["vertical extent / D"].values == pytest.approx(
        np.sort((ok.damage_z_max - ok.damage_z_min) / struck.depth), rel=1e-12)
    for c in ds.comparisons[:3]:
        assert f"{c.ks()[0]:.3f}" in res.output
    assert f"{ds.counted} of {ds.cases} cases" in res.output
    for k, v in ds.excluded.items():
        assert f"{k} {v}" in res.output
    assert sorted(p.name for p in (tmp_path / "fig").iterdir()) == ["damage_length.png", "penetration.png",
                                                                  "vertical_extent.png"]
    more = collsim.damage_statistics(mc_dir, statuses=("ok", "sloshing_roof"))
    assert more.counted + more.no_damage == int(df.status.isin(["ok", "sloshing_roof"]).sum())


def test_a_sweep_over_the_struck_ship_makes_each_damage_non_dimensional_with_its_own_ship(tmp_path):
    """A grid over struck.length: J uses each case's own length (and the reference is the mixture over
    them), and a grid's cases are flagged as no sample of a fleet."""
    base = tmp_path / "base.toml"
    base.write_text((SCENARIOS / "model_scale_oblique_60.toml").read_text()
                    .replace('radiation = "memory"', 'radiation = "constant"'))
    sweep = tmp_path / "grid.toml"
    sweep.write_text(GRID_OVER_LENGTH.replace("{base}", base.as_posix()))
    collsim.sweep(sweep, tmp_path / "out", progress=False)
    df = collsim.read_results(tmp_path / "out")
    ds = collsim.damage_statistics(tmp_path / "out")
    ok = df[(df.status == "ok") & (df.damage_length > 0)]
    assert ok["struck.length"].nunique() == 2
    j = ds.comparisons[0]
    assert j.values == pytest.approx(np.sort(ok.damage_length / ok["struck.length"]), rel=1e-12)
    assert "2 … 2.6 m" in j.reference.name
    assert "grid sweep" in ds.text()


def test_damage_of_a_folder_that_is_no_sweep_or_lost_its_base_is_one_line(mc_dir, tmp_path):
    res = CliRunner().invoke(main, ["damage", str(tmp_path)])
    assert res.exit_code == 2 and "not a collsim sweep folder" in res.output and "Traceback" not in res.output
    # a folder written before the manifest held the base scenario, whose sweep file is gone
    import shutil

    old = tmp_path / "old"
    shutil.copytree(mc_dir, old)
    m = json.loads((old / "manifest.json").read_text())
    m.pop("base")
    m["sweep_file"] = str(tmp_path / "gone.toml")
    (old / "manifest.json").write_text(json.dumps(m))
    res = CliRunner().invoke(main, ["damage", str(old)])
    assert res.exit_code == 2 and "gone.toml" in res.output and "Traceback" not in res.output
    assert len(res.output.strip().splitlines()) == 1
    struck = collsim.load_scenario(SCENARIOS / "model_scale_wet.toml")
    again = collsim.damage_statistics(collsim.read_results(old), ship=struck)
    assert again.table().equals(collsim.damage_statistics(mc_dir).table())
    assert Path(old / "manifest.json").exists()
