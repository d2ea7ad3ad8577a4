"""Strip theory (issue 3, in progress): A∞ against the 3-D peer's figure for a box, heave/pitch
Ogilvie consistency, the disk cache."""
import dataclasses

import numpy as np
import pytest

import collsim
from collsim.errors import ScenarioError
from collsim.hydro import strip
from collsim.hydro.strip import hull_hydro, shape_path, stations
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
    # docs/references.md: capytaine 3.0, 100 × 20 × 5 m box, sway A∞ ≈ 0.20 of the mass
    assert h.A_inf[1, 1] / b.mass == pytest.approx(0.20, abs=0.02)
    assert np.all(np.diag(h.A_inf)[1:] > 0)
    np.testing.assert_allclose(h.A_inf, h.A_inf.T)
    st, dx = stations(b, 1025.0, 8)
    assert dx == pytest.approx(100.0 / 8)
    assert np.allclose(st[:, 1], 20.0)            # a box: every station is the midship section


def _shipped_hulls():
    """Every distinct hull of the shipped scenarios: (label, ship, rho, g)."""
    from helpers import SCENARIO_FILES
    from collsim.hydro.memory import hull_key

    seen = {}
    for path in SCENARIO_FILES:
        scn = collsim.load_scenario(path)
        for ship in (scn.striking, scn.struck):
            seen.setdefault(hull_key(ship, scn), (f"{path.stem}:{ship.key}", ship, scn.environment.water_density,
                                                  scn.environment.gravity))
    return [pytest.param(label, ship, rho, g) for label, ship, rho, g in seen.values()]


@pytest.mark.parametrize("label, ship, rho, g", _shipped_hulls(), ids=lambda v: v if isinstance(v, str) else "")
def test_every_shipped_hull_is_ogilvie_consistent_in_every_mode(label, ship, rho, g):
    """The stated tolerance of the strip-theory tables: 6 % of each mode's frequency dependence
    (the table runs to 4 × the plain method's first irregular frequency, which the lid removes; the
    tail beyond is a power law).  The deep hulls (B/T ≈ 2.5–2.7: the full-scale cargo ship and
    product tanker) missed it in sway, roll and yaw by 9–46 % while spoilt frequencies were
    detected and interpolated over instead."""
    h = hull_hydro(ship, rho, g)
    err = h.ogilvie_errors()
    print(f"{label} Ogilvie errors:", {k: round(v, 4) for k, v in err.items()})
    for pair in ("22", "33", "44", "55", "66", "24"):
        assert err[pair] < 0.06, pair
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


def test_a_hull_far_narrower_than_its_draught_gets_finite_coefficients(tmp_path, monkeypatch):
    """breadth/draught 0.12 (a hostile hull the scenario checks let through with an explicit GM): the
    top of its frequency range put its deepest panels where e^w·E1(w) was NaN, and the NaN reached
    the retardation functions' transform (a traceback).  Finite now, and its retardation too."""
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path))
    narrow = box(breadth=0.6, mass=1025.0 * 100 * 0.6 * 5, gyradius=(0.2, 25.0, 25.0))
    hh = hull_hydro(narrow, 1025.0, 9.81, n_stations=6, n_freq=16, n_panels=16)
    assert all(np.all(np.isfinite(a)) for a in (hh.A, hh.B, hh.A_inf))
    assert np.all(np.isfinite(hh.retardation(hh.time_grid()[:50])))
    assert hh.omega[-1] ** 2 / 9.81 * narrow.draught * 2 > 709          # the range reaches the old NaN


def test_a_cached_file_that_is_damaged_or_not_finite_is_solved_again(tmp_path, monkeypatch):
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path))
    b = box()
    first = hull_hydro(b, 1025.0, 9.81, n_stations=6, n_freq=4, cache=False)
    path = shape_path(b, 1025.0, n_stations=6, n_freq=4)
    path.parent.mkdir(parents=True)
    for bad in ("nan", "truncated"):
        np.savez(path, omega=first.omega, A=first.A * np.nan, B=first.B, A_inf=first.A_inf, stations=first.stations)
        if bad == "truncated":
            path.write_bytes(path.read_bytes()[:200])
        strip._LOADED.clear()
        again = hull_hydro(b, 1025.0, 9.81, n_stations=6, n_freq=4)
        np.testing.assert_array_equal(again.A, first.A)
        strip._LOADED.clear()                      # and the file is the solved one now
        np.testing.assert_array_equal(hull_hydro(b, 1025.0, 9.81, n_stations=6, n_freq=4).A, first.A)


def test_a_section_the_panel_method_does_not_solve_is_an_error_naming_the_ship(tmp_path, monkeypatch):
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path))
    real = strip._section_table

    def broken(b, t, sigma, *a):
        tab, inf = real(b, t, sigma, *a)
        return {k: v * np.nan for k, v in tab.items()}, inf
    monkeypatch.setattr(strip, "_section_table", broken)
    with pytest.raises(ScenarioError) as e:
        hull_hydro(box(key="struck"), 1025.0, 9.81, n_stations=6, n_freq=4)
    assert e.value.key == "struck" and "not finite" in e.value.rule and "breadth/draught" in str(e.value)
    assert not list(tmp_path.rglob("*.npz"))                # nothing cached


def test_a_sweep_over_fillings_speeds_and_angles_fits_each_hull_once(monkeypatch):
    """Tank fillings change the ship (its packed rows) but not its hull: the retardation functions
    are transformed and fitted once per hull and process, not once per case."""
    import collsim.hydro.memory as memory
    import collsim.pack as pack

    calls = []
    real = memory._fit_shape
    monkeypatch.setattr(memory, "_fit_shape", lambda ship, scn: calls.append(ship.key) or real(ship, scn))
    monkeypatch.setattr(memory, "_MEMO", {})
    base = collsim.load_scenario(BASE.parent / "model_scale_wet.toml")
    scns = [base.replace(**{"striking.tanks.0.filling": f, "collision.speed": v, "collision.angle": a})
            for f in (0.3, 0.5, 0.7) for v in (0.4, 0.6) for a in (60.0, 90.0)]
    p = pack.pack_batch(scns)
    assert len(set(p.ship_a)) == 3                      # three distinct striking ships (fillings) …
    assert sorted(calls) == ["striking", "struck"]     # … one hull each: two fits in all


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


def test_a_sections_table_of_one_section_is_that_section_times_the_length(tmp_path, monkeypatch):
    """Given sections (x, b, t, σ): a prismatic table integrates to L × the 2-D section's a22∞,
    a33∞, and a fore–aft symmetric one has no sway–yaw coupling."""
    from collsim.hydro.lewis import lewis_section
    from collsim.hydro.section2d import panels_from_contour, solve_section

    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path))
    rows = ((-50.0, 20.0, 5.0, 0.95), (0.0, 20.0, 5.0, 0.95), (50.0, 20.0, 5.0, 0.95))
    h = hull_hydro(box(sections=rows), 1025.0, 9.81, n_stations=8, n_freq=4)
    sec = solve_section(panels_from_contour(lewis_section(20.0, 5.0, 0.95).contour(33)), None, 1025.0, 9.81)
    assert h.A_inf[1, 1] == pytest.approx(100.0 * sec["a22"], rel=1e-12)
    assert h.A_inf[2, 2] == pytest.approx(100.0 * sec["a33"], rel=1e-12)
    assert abs(h.A_inf[1, 5]) < 1e-9 * h.A_inf[1, 1] * 100.0


def test_an_aft_half_hull_from_sections_acts_at_the_aft_half_centroid(tmp_path, monkeypatch):
    """Sections with no breadth forward of midship: half the prismatic hull's sway added mass, and
    A26 / A22 = the aft half's centroid, −L/4 from the COG (strip integration is linear in x)."""
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path))
    full = hull_hydro(box(sections=((-50.0, 20.0, 5.0, 0.95), (0.0, 20.0, 5.0, 0.95), (50.0, 20.0, 5.0, 0.95))),
                      1025.0, 9.81, n_stations=8, n_freq=4)
    aft = hull_hydro(box(sections=((-50.0, 20.0, 5.0, 0.95), (0.0, 20.0, 5.0, 0.95), (0.001, 0.0, 0.0, 0.95),
                                   (50.0, 0.0, 0.0, 0.95))), 1025.0, 9.81, n_stations=8, n_freq=4)
    assert aft.A_inf[1, 1] == pytest.approx(0.5 * full.A_inf[1, 1], rel=1e-12)
    assert aft.A_inf[1, 5] / aft.A_inf[1, 1] == pytest.approx(-25.0, rel=1e-12)
    np.testing.assert_allclose(aft.B[:, 1, 1], 0.5 * full.B[:, 1, 1], rtol=1e-12)


def test_the_estimated_stations_given_as_a_table_give_the_same_coefficients(tmp_path, monkeypatch):
    """The form-coefficient estimate written out as a sections table (its strip centres, closed by
    the end strips' edges) reproduces the estimate's A∞ to the strip-interpolation error."""
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path))
    ship = collsim.load_scenario(BASE).struck
    st, dx = stations(ship, 1000.0, 48)
    rows = [(x + ship.lcg, b, t, s) for x, b, t, s in st]
    rows = [(-0.5 * ship.length,) + rows[0][1:]] + rows + [(0.5 * ship.length,) + rows[-1][1:]]
    table = dataclasses.replace(ship, sections=tuple(rows))
    est = hull_hydro(ship, 1000.0, 9.81, n_freq=4)
    tab = hull_hydro(table, 1000.0, 9.81, n_freq=4)
    for i in (1, 2, 3, 5):
        assert tab.A_inf[i, i] == pytest.approx(est.A_inf[i, i], rel=0.03), i


@pytest.mark.parametrize("rows, key, words", [
    (((-1.0, 0.2, 0.06, 0.9), (1.0, 0.2, 0.06, 0.9)), "struck.sections", "at least 3"),
    (((-1.0, 0.2, 0.06, 0.9), (0.5, 0.2, 0.06, 0.9), (0.2, 0.2, 0.06, 0.9)), "struck.sections[2]", "increase"),
    (((-1.0, 0.2, 0.06, 0.9), (0.0, 0.3, 0.06, 0.9), (1.0, 0.2, 0.06, 0.9)), "struck.sections[1]", "breadth"),
    (((-1.0, 0.2, 0.06, 0.9), (0.0, 0.2, 0.07, 0.9), (1.0, 0.2, 0.06, 0.9)), "struck.sections[1]", "draught"),
    (((-1.0, 0.2, 0.06, 0.9), (0.0, 0.2, 0.06, 1.2), (1.0, 0.2, 0.06, 0.9)), "struck.sections[1]", "area"),
    (((-2.0, 0.2, 0.06, 0.9), (0.0, 0.2, 0.06, 0.9), (1.0, 0.2, 0.06, 0.9)), "struck.sections[0]", "outside"),
    (((-1.0, 0.2, 0.06), (0.0, 0.2, 0.06, 0.9), (1.0, 0.2, 0.06, 0.9)), "struck.sections[0]", "row of 4"),
    (((-1.0, 0.0, 0.06, 0.9), (0.0, 0.2, 0.0, 0.9), (1.0, 0.0, 0.0, 0.9)), "struck.sections", "no section"),
])
def test_bad_sections_tables_name_the_row_and_the_rule(rows, key, words):
    from helpers import scenario
    from collsim.errors import ScenarioError

    with pytest.raises(ScenarioError) as e:
        scenario(**{"struck.sections": [list(r) for r in rows]})
    assert e.value.key == key and words in str(e.value), str(e.value)


def test_a_hull_computation_is_announced_and_a_cached_one_is_not(tmp_path, monkeypatch, caplog):
    import logging

    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path))
    with caplog.at_level(logging.INFO, logger="collsim.hydro"):
        hull_hydro(box(), 1025.0, 9.81, n_stations=6, n_freq=4)
        assert [r.getMessage().split(" (")[0] for r in caplog.records] == [
            "computing the radiation coefficients of the striking hull"]
        caplog.clear()
        hull_hydro(box(), 1025.0, 9.81, n_stations=6, n_freq=4)
        assert caplog.records == []


def test_the_cli_shows_the_hull_notices_on_stderr_unless_quiet(tmp_path, monkeypatch):
    """The CLI routes the hydro layer's notices to stderr (a cold hull takes about 16 s)."""
    from click.testing import CliRunner

    import collsim.pack as pack
    from collsim.cli import main
    from collsim.hydro.strip import log

    real = pack.hull_hydro

    def noisy(ship, rho, g, **kw):                 # as if the hull were not cached
        log.info("computing the radiation coefficients of the %s hull", ship.key)
        return real(ship, rho, g, **kw)

    monkeypatch.setattr(pack, "hull_hydro", noisy)
    args = ["run", str(BASE), "--out", str(tmp_path / "o"), "--no-timeseries"]
    loud = CliRunner().invoke(main, args)
    assert loud.exit_code == 0
    assert "computing the radiation coefficients of the struck hull" in loud.stderr
    quiet = CliRunner().invoke(main, args + ["--quiet"])
    assert quiet.exit_code == 0 and quiet.stderr == ""
