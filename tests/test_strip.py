"""Strip theory (issue 3, in progress): A∞ against the 3-D peer's figure for a box, heave/pitch
Ogilvie consistency, the disk cache."""
import numpy as np
import pytest

import collsim
from collsim.hydro.strip import hull_hydro, stations
from collsim.model import Ship
from helpers import BASE


def box(**kw):
    d = dict(key="striking", length=100.0, breadth=20.0, depth=8.0, draught=5.0, mass=1025.0 * 100 * 20 * 5,
             kg=4.0, gyradius=(7.0, 25.0, 25.0), block_coefficient=1.0, midship_coefficient=0.995)
    d.update(kw)
    return Ship(**d)


def test_box_barge_infinite_frequency_sway_added_mass_against_capytaine(tmp_path, monkeypatch):
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path))
    b = box()
    h = hull_hydro(b, 1025.0, 9.81, n_stations=8, n_freq=6)
    # REFERENCE.md: capytaine 3.0, 100 × 20 × 5 m box, sway A∞ ≈ 0.20 of the mass
    assert h.A_inf[1, 1] / b.mass == pytest.approx(0.20, abs=0.02)
    assert np.all(np.diag(h.A_inf)[1:] > 0)
    np.testing.assert_allclose(h.A_inf, h.A_inf.T)
    st = stations(b, 1025.0, 8)
    assert np.allclose(st[:, 1], 20.0)            # a box: every station is the midship section


def test_the_model_hull_is_ogilvie_consistent_in_every_mode():
    """The stated tolerance of the strip-theory tables: 10 % of each mode's frequency dependence
    (the table runs to 4 × the first irregular frequency, with the spoilt frequencies detected and
    interpolated over; the tail beyond is a power law)."""
    scn = collsim.load_scenario(BASE)
    h = hull_hydro(scn.struck, 1000.0, 9.81)
    err = h.ogilvie_errors()
    print("Ogilvie errors:", {k: round(v, 4) for k, v in err.items()})
    for pair in ("22", "33", "44", "55", "66", "24"):
        assert err[pair] < 0.10, pair
    for i in (1, 2, 3):            # damping is non-negative, to within the method's noise (0.1 % of the peak)
        assert np.all(h.B[:, i, i] >= -1e-3 * h.B[:, i, i].max())
    # the peak sway added mass is several times A∞, as the 3-D peer finds for a box (0.90 vs 0.20)
    assert h.A[:, 1, 1].max() > 2.5 * h.A_inf[1, 1]


def test_coefficients_are_cached_on_disk_by_hull(tmp_path, monkeypatch):
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path))
    b = box()
    first = hull_hydro(b, 1025.0, 9.81, n_stations=6, n_freq=4)
    files = list((tmp_path / "hydro").glob("*.npz"))
    assert len(files) == 1
    again = hull_hydro(b, 1025.0, 9.81, n_stations=6, n_freq=4)
    np.testing.assert_array_equal(first.A, again.A)
    hull_hydro(box(draught=4.0, mass=1025.0 * 100 * 20 * 4), 1025.0, 9.81, n_stations=6, n_freq=4)
    assert len(list((tmp_path / "hydro").glob("*.npz"))) == 2


def test_hydro_command_prints_tables_and_draws(tmp_path):
    from click.testing import CliRunner

    from collsim.cli import main

    res = CliRunner().invoke(main, ["hydro", str(BASE), "--plot", str(tmp_path)])
    assert res.exit_code == 0, res.output
    for word in ("striking: strip theory", "struck: strip theory", "A∞ diagonal", "Ogilvie check", "K(t)"):
        assert word in res.output
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert pngs == ["striking_radiation_coefficients.png", "striking_retardation.png",
                    "struck_radiation_coefficients.png", "struck_retardation.png"]
    assert all((tmp_path / p).stat().st_size > 10_000 for p in pngs)
