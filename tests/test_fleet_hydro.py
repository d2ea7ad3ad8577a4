"""Hydrodynamics for a fleet at the cost of one hull: each hull shape is solved once at a canonical size
and Froude-scaled to every ship of that shape (collsim.hydro.strip.hull_hydro, scale_hydro;
collsim.hydro.memory.retardation_fits).  The oracles: the strip theory solved directly at the ship's
own size, a fit of the ship's own retardation functions, and a whole collision scaled by Froude's law."""
from __future__ import annotations

import logging

import numpy as np
import pytest

import collsim
from collsim.hydro import strip
from collsim.hydro.memory import MEMORY_ORDER, retardation_fits
from collsim.hydro.statespace import fit_retardation
from collsim.kernels.layout import MEM_PAIRS
from helpers import SCENARIOS


def scaled_ship(ship, lam):
    """The hull scaled geometrically by λ: lengths × λ, mass × λ³ (same water; no tanks, no bow)."""
    over = {"tanks": (), "bow": None, "hull_girder": None, "length": ship.length * lam, "breadth": ship.breadth * lam, "depth": ship.depth * lam,
            "draught": ship.draught * lam, "kg": ship.kg * lam, "lcg": ship.lcg * lam, "mass": ship.mass * lam ** 3,
            "gyradius": tuple(g * lam for g in ship.gyradius)}
    import dataclasses

    return dataclasses.replace(ship, **over)


def direct(ship, rho, g):
    """Strip theory at the ship's own size, without the canonical solve: the strips and frequencies
    of the ship itself, the 2-D sections solved in its own units."""
    st, dx = strip.stations(ship, rho, 12)
    live = (st[:, 1] > 1e-3 * ship.breadth) & (st[:, 2] > 1e-3 * ship.draught)
    w_irr = strip.first_irregular_frequency(float(st[live, 1].max()), float(st[live, 2].max()), g)
    om = np.linspace(0.02 * w_irr, 4.0 * w_irr, 64)
    A, B, Ai = strip._strip_sums(st[live], dx, ship.kg - ship.draught, om, rho, g, 32)
    return om, A, B, Ai


@pytest.fixture(scope="module")
def tanker():
    scn = collsim.load_scenario(SCENARIOS / "full_scale_inland_tanker.toml")
    import dataclasses

    return scn, scaled_ship(dataclasses.replace(scn.struck, lcg=1.2), 0.37)


def _rel(a, d, i, j):
    """Largest difference over the table relative to the pair's size (a coupling: the geometric mean
    of its two diagonal terms')."""
    scale = np.sqrt(np.max(np.abs(d[..., i, i])) * np.max(np.abs(d[..., j, j])))
    return float(np.max(np.abs(a[..., i, j] - d[..., i, j])) / scale)


def test_a_scaled_hull_has_the_directly_computed_coefficients_at_every_frequency(tanker):
    """A 30 m hull (the inland tanker scaled by 0.37, its COG moved forward) against strip theory
    solved at its own size: ω, A(ω), B(ω) and A∞ of every pair within 0.5 % at every frequency —
    measured: 1e-11, the shape's rounding to 12 digits (the panel method is exactly Froude-similar)."""
    scn, ship = tanker
    env = scn.environment
    om, A, B, Ai = direct(ship, env.water_density, env.gravity)
    hh = strip.hull_hydro(ship, env.water_density, env.gravity)
    assert hh.omega == pytest.approx(om, rel=1e-10)      # the shape is keyed (and solved) to 12 digits
    worst = max(max(_rel(hh.A, A, i, j), _rel(hh.B, B, i, j), _rel(hh.A_inf[None], Ai[None], i, j))
                for i, j in strip.PAIRS)
    print(f"\nscaled vs direct, worst pair and frequency: {worst:.2e}")
    assert worst < 0.005
    assert worst < 1e-9                     # what it is: round-off and the key's rounding, no approximation


def test_the_scaled_state_space_fits_are_the_fits_of_the_ship_s_own_retardation(tanker):
    """The memory force's fits, fitted once per shape and scaled, against a matrix-pencil fit of the
    ship's own K_ij(t): the same K_ij(t) to 1e-6 of its peak over its time grid."""
    scn, ship = tanker
    env = scn.environment
    hh = strip.hull_hydro(ship, env.water_density, env.gravity)
    t = hh.time_grid()
    k = hh.retardation(t)
    fits = retardation_fits(ship, scn)
    for i, j in MEM_PAIRS:
        if not np.any(k[:, i, j]):
            continue
        own = fit_retardation(t, k[:, i, j], order=MEMORY_ORDER)
        f = fits[(i, j)]
        ks = np.array([f.C @ _expm(f.A * tt) @ f.B for tt in t[::25]])
        ko = np.array([own.C @ _expm(own.A * tt) @ own.B for tt in t[::25]])
        assert np.max(np.abs(ks - ko)) < 1e-6 * np.max(np.abs(k[:, i, j])), (i, j)


def _expm(a):
    from scipy.linalg import expm

    return expm(a)


def test_a_fleet_of_similar_ships_costs_one_solve(tmp_path, monkeypatch, caplog):
    """Eight geometrically similar striking ships of different lengths: one hull computation for them
    all (and one for the struck ship), and a ship's coefficients do not depend on which of its
    similar siblings was computed first."""
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(strip, "_LOADED", {})
    scn = collsim.load_scenario(SCENARIOS / "model_scale_oblique_60.toml")
    env = scn.environment
    ships = [scaled_ship(scn.striking, lam) for lam in np.linspace(0.8, 1.3, 8)]
    with caplog.at_level(logging.INFO, logger="collsim.hydro"):
        first = [strip.hull_hydro(s, env.water_density, env.gravity) for s in ships]
    assert sum("computing the radiation coefficients" in r.getMessage() for r in caplog.records) == 1
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path / "other"))
    monkeypatch.setattr(strip, "_LOADED", {})
    again = [strip.hull_hydro(s, env.water_density, env.gravity) for s in reversed(ships)][::-1]
    for a, b in zip(first, again):
        assert np.array_equal(a.A, b.A) and np.array_equal(a.B, b.B) and np.array_equal(a.omega, b.omega)


def test_a_froude_scaled_collision_scales_its_energies_by_lambda_to_the_fourth():
    """The whole coupled model under Froude's law: both ships, the bulb, tanks and speeds scaled (lengths
    × λ, masses × λ³, speed × √λ, crushing strength and springback × λ, time step × √λ), drag off (its friction
    line is Reynolds', not Froude's): every energy scales by λ⁴ and the penetration by λ. The memory
    force enters with λ-scaled coefficients — a wrong power in A, B or K would break it."""
    lam = 4.0
    scn = collsim.load_scenario(SCENARIOS / "model_scale_wet.toml")
    scn = scn.replace(**{"solver.drag": False, "solver.time_step": scn.time_step,
                         "solver.max_duration": scn.max_duration})
    base = collsim.simulate(scn, timeseries=False)
    over = {"collision.speed": scn.collision.speed * lam ** 0.5, "solver.time_step": scn.time_step * lam ** 0.5,
            "solver.max_duration": scn.max_duration * lam ** 0.5,
            "struck.side.crushing_strength": scn.struck.side.crushing_strength * lam,
            "struck.side.springback": scn.struck.side.springback * lam}
    for who in ("striking", "struck"):
        ship = getattr(scn, who)
        for k in ("length", "breadth", "depth", "draught", "kg", "lcg"):
            over[f"{who}.{k}"] = getattr(ship, k) * lam
        over[f"{who}.mass"] = ship.mass * lam ** 3
        over[f"{who}.gyradius"] = [g * lam for g in ship.gyradius]
        for n, t in enumerate(ship.tanks):
            over[f"{who}.tanks.{n}.center"] = [c * lam for c in t.center]
            over[f"{who}.tanks.{n}.size"] = [c * lam for c in t.size]
    bow = scn.striking.bow
    for k in ("a", "b", "c", "length"):
        over[f"striking.bow.{k}"] = getattr(bow, k) * lam
    over["striking.bow.tip"] = [c * lam for c in bow.tip]
    big = collsim.simulate(scn.replace(**over), timeseries=False)
    assert big.status == base.status == "ok"
    e0, e1 = base.energy.iloc[0], big.energy.iloc[0]
    for col in ("deformation_energy", "radiation_damping_work_struck", "sloshing_energy", "kinetic_energy_struck"):
        assert e1[col] == pytest.approx(e0[col] * lam ** 4, rel=1e-6), col
    assert e1.max_sloshing_wave_ratio == pytest.approx(e0.max_sloshing_wave_ratio, rel=1e-6)
    assert big.penetration.max_penetration.iloc[0] == pytest.approx(base.penetration.max_penetration.iloc[0] * lam,
                                                                    rel=1e-6)


def test_the_fits_are_cached_on_disk_and_read_back_to_the_bit(tmp_path, monkeypatch):
    """A warm run does not redo the transform and the fit (seconds): they are read from the cache, the
    same bits as fitted; a damaged cache file is fitted again."""
    from collsim.hydro import memory

    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(memory, "_MEMO", {})
    scn = collsim.load_scenario(SCENARIOS / "model_scale_oblique_60.toml")
    first = memory.retardation_fits(scn.struck, scn)
    files = list((tmp_path / "cache" / "hydro").glob("*-fits*.npz"))
    assert len(files) == 1
    monkeypatch.setattr(memory, "_MEMO", {})
    monkeypatch.setattr(memory, "fit_retardation", lambda *a, **k: pytest.fail("fitted again"))
    again = memory.retardation_fits(scn.struck, scn)
    assert again.keys() == first.keys()
    for ij in first:
        for name in ("A", "B", "C"):
            assert np.array_equal(getattr(first[ij], name), getattr(again[ij], name))
    files[0].write_bytes(b"damaged")
    monkeypatch.setattr(memory, "_MEMO", {})
    monkeypatch.undo()
    monkeypatch.setenv("COLLSIM_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(memory, "_MEMO", {})
    third = memory.retardation_fits(scn.struck, scn)
    assert all(np.array_equal(first[ij].C, third[ij].C) for ij in first)
