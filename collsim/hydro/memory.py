"""The radiation memory of a hull, as the kernel needs it: the retardation functions K_ij and their
time-domain state-space fits (docs/model.md §3): fitted once per hull shape at the canonical size and
Froude-scaled to each ship (:func:`retardation_fits`), kept in memory per process — a sweep over tank
fillings, bulbs, speeds, angles or the size of similar ships fits each shape once.

The memo is keyed by a canonical serialisation of what the coefficients depend on (:func:`hull_key`:
the hull fields and the environment; tanks, bow, side, girder and radii of gyration do not enter),
not by object identity; ``functools.lru_cache`` would key by the whole ship instead.
"""
from __future__ import annotations

import json
import math

import numpy as np

from ..kernels.layout import MEM_PAIRS
from ..model._fields import to_mapping
from .statespace import StateSpace, fit_retardation
from .._atomic import write_atomic
from .strip import (REF_G, REF_LENGTH, REF_RHO, _cache_dir, canonical_hydro, hull_hydro, hull_shape, scale_powers,
                    shape_id)

#: order of the state-space fit of each retardation function (2 complex pole pairs)
MEMORY_ORDER = 4
#: the ship fields the radiation coefficients depend on
HULL_FIELDS = ("length", "breadth", "draught", "kg", "lcg", "mass", "block_coefficient", "midship_coefficient",
               "sections")
_MEMO: dict[str, object] = {}
_MEMO_SIZE = 256


def hull_key(ship, scenario) -> str:
    """Canonical text of what a ship's radiation coefficients depend on (its hull and the water)."""
    return json.dumps([{f: to_mapping(getattr(ship, f)) for f in HULL_FIELDS}, to_mapping(scenario.environment)],
                      sort_keys=True)


def _memoised(key: str, build):
    out = _MEMO.get(key)
    if out is None:
        if len(_MEMO) >= _MEMO_SIZE:
            _MEMO.clear()
        out = _MEMO[key] = build()
    return out


def _fit_shape(ship, scenario) -> dict[tuple[int, int], StateSpace]:
    """The fits of the hull shape's canonical retardation functions (:func:`collsim.hydro.strip.canonical_hydro`),
    cached on disk beside the shape's coefficients (the transform and the fit take seconds; reading
    them, milliseconds)."""
    rho = scenario.environment.water_density
    method = scenario.solver.hull_coefficients
    tag = "" if method == "solved" else f"-{method}"
    path = _cache_dir() / f"{shape_id(ship, rho)}{tag}-fits{MEMORY_ORDER}-v{FITS_VERSION}.npz"
    if path.exists():
        try:
            return _read_fits(path)
        except (OSError, ValueError, KeyError):
            pass                                      # a damaged cache file: fit again
    nd, dxl, zgl, live = hull_shape(ship, rho)
    hh = canonical_hydro(nd, dxl, zgl, live, who=ship.key, method=method)
    t = hh.time_grid()
    k = hh.retardation(t)
    fits = {(i, j): fit_retardation(t, k[:, i, j], order=MEMORY_ORDER) for i, j in MEM_PAIRS if np.any(k[:, i, j])}
    arrays = {"pairs": np.array(list(fits), dtype=np.int64).reshape(len(fits), 2),
              "errors": np.array([f.error for f in fits.values()])}
    for n, f in enumerate(fits.values()):
        arrays[f"A{n}"], arrays[f"B{n}"], arrays[f"C{n}"] = f.A, f.B, f.C
    try:
        write_atomic(path, lambda tmp: np.savez(tmp, **arrays), suffix=".tmp.npz")
    except OSError:
        pass                                          # no cache where there is no room: fitted again next time
    return fits


#: the version of the cached fits' layout (part of the file name)
FITS_VERSION = 2


def _read_fits(path) -> dict[tuple[int, int], StateSpace]:
    d = np.load(path)
    return {(int(i), int(j)): StateSpace(A=d[f"A{n}"], B=d[f"B{n}"], C=d[f"C{n}"], error=float(d["errors"][n]))
            for n, (i, j) in enumerate(d["pairs"])}


def retardation_fits(ship, scenario) -> dict[tuple[int, int], StateSpace]:
    """State-space fit of every non-zero retardation function K_ij (DOF pairs of ``MEM_PAIRS``, 0-based),
    fitted in the time domain (matrix pencil, :func:`collsim.hydro.statespace.fit_retardation`) once
    per hull shape at the canonical size and Froude-scaled to the ship: K_ij(t) = s_ij·K°_ij(ω_s·t)
    with ω_s = sqrt((g/g°)/λ) and s_ij = (ρ/ρ°)·λ^p_ij·(g/g°)/λ, so the realisation's A is ω_s·A°, its
    C s_ij·C°, its B unchanged (λ = L/L°; p_ij of :func:`collsim.hydro.strip.scale_powers`)."""
    env = scenario.environment
    nd, dxl, zgl, live = hull_shape(ship, env.water_density)
    key = json.dumps(["fits", np.round(nd, 12).tolist(), live.tolist(), round(dxl, 12), round(zgl, 12),
                      scenario.solver.hull_coefficients])
    canon = _memoised(key, lambda: _fit_shape(ship, scenario))
    lam, r, gam = ship.length / REF_LENGTH, env.water_density / REF_RHO, env.gravity / REF_G
    w_s = math.sqrt(gam / lam)
    p = scale_powers()
    return {ij: StateSpace(A=f.A * w_s, B=f.B.copy(), C=f.C * (r * lam ** p[ij] * gam / lam), error=f.error)
            for ij, f in canon.items()}


def retardation_tables(ship, scenario) -> np.ndarray:
    """(len(MEM_PAIRS), N) retardation functions K_ij(k·Δt) at the scenario's time step, up to the
    shorter of the coefficients' decay time and the case's duration (the direct convolution's input);
    memoised per hull and time grid."""
    def build():
        env = scenario.environment
        hh = hull_hydro(ship, env.water_density, env.gravity, method=scenario.solver.hull_coefficients)
        dt = scenario.time_step
        t_end = min(hh.time_grid()[-1], scenario.max_duration + dt)
        t = np.arange(0.0, t_end + 0.5 * dt, dt)
        k = hh.retardation(t)
        return np.array([k[:, i, j] for i, j in MEM_PAIRS])

    key = json.dumps(["tables", hull_key(ship, scenario), [scenario.time_step, scenario.max_duration],
                      scenario.solver.hull_coefficients])
    return _memoised(key, build)
