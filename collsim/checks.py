"""The checks of a scenario that need more than one field's rule: hydrostatic stability, the sloshing
liquid's inertia against the ship's, and a time step that resolves every sloshing and bending mode.

They run where the rest of the validation runs — ``collsim validate``/``run`` before anything is
written, and for every case of a sweep while it is planned, so that failures are grouped — and again
while packing.  None of them needs strip theory, except the girder's frequency with memory radiation
(its modal mass carries A∞ sway), and that only when the bound without added mass fails.
"""
from __future__ import annotations

import numpy as np

from .errors import ScenarioError
from .hydro import hydrostatics
from .hydro.added_mass import rigid_body_mass
from .hydro.beam import natural_frequency
from .kernels import layout as L

#: largest ω·Δt of a sloshing or bending mode: DP5 is stable to about 3.3 on the imaginary axis, and
#: the held contact force needs the modes resolved (20 steps per period ≈ 0.31; 1.0 is 6 steps)
MAX_OMEGA_DT = 1.0


def check_stability(ship, env):
    """GM_T > 0 and GM_L > 0 (given or estimated); returns the ship's hydrostatics."""
    hs = hydrostatics(ship, env)
    if hs.gm_t <= 0:
        raise ScenarioError(f"{ship.key}.kg", f"the ship is unstable: GM_T = {hs.gm_t:.4g} m <= 0 "
                            f"(KB = {hs.kb:.4g} m, estimated from the main dimensions)", ship.kg,
                            f"a lower KG, or an explicit {ship.key}.gm_t > 0")
    if hs.gm_l <= 0:
        raise ScenarioError(f"{ship.key}.kg", f"the ship is unstable in pitch: GM_L = {hs.gm_l:.4g} m <= 0",
                            ship.kg, f"a lower KG, or an explicit {ship.key}.gm_l > 0")
    return hs


def check_liquid_inertia(ship, osc: np.ndarray) -> None:
    """The rigid-body mass less the oscillating masses' share (``collsim.pack.oscillator_mass``) must stay
    positive definite: the liquid cannot carry more inertia about the COG than the whole ship."""
    if not len(osc):
        return
    from .pack import oscillator_mass

    m = rigid_body_mass(ship) - oscillator_mass(osc)
    if np.linalg.eigvalsh(0.5 * (m + m.T)).min() <= 0.0:
        raise ScenarioError(f"{ship.key}.gyradius", "the ship's inertia must exceed that of the sloshing "
                            "liquid about the COG (the oscillating masses sit at their tank centres)",
                            list(ship.gyradius), "larger radii of gyration, or tanks nearer the COG")


def check_sloshing_step(ship, osc: np.ndarray, dt: float) -> None:
    if len(osc) and osc[:, L.OS_OMEGA].max() * dt > MAX_OMEGA_DT:
        w = osc[:, L.OS_OMEGA].max()
        raise ScenarioError("solver.time_step", f"too coarse for the fastest sloshing mode of {ship.key}.tanks "
                            f"(ω = {w:.4g} rad/s: ω·Δt must stay below {MAX_OMEGA_DT})", dt,
                            f"<= {MAX_OMEGA_DT / w:.3g} s, or fewer modes")


def check_bending_step(ship, om: float, dt: float) -> None:
    if om * dt > MAX_OMEGA_DT:
        raise ScenarioError("solver.time_step", f"too coarse for the hull girder's first bending mode "
                            f"(ω1 = {om:.4g} rad/s from {ship.key}.hull_girder.flexural_rigidity: ω1·Δt must "
                            f"stay below {MAX_OMEGA_DT})", dt, f"<= {MAX_OMEGA_DT / om:.3g} s")


def girder_mass_per_length(ship, scenario) -> float:
    """μ of the girder's first mode: the ship's mass and its sway added mass (A∞ of strip theory with
    memory radiation, the constant coefficient otherwise) per length [kg/m]."""
    rad = scenario.solver.radiation
    if rad == "memory":
        from .hydro.strip import hull_hydro

        env = scenario.environment
        hh = hull_hydro(ship, env.water_density, env.gravity, method=scenario.solver.hull_coefficients)
        return (ship.mass + hh.A_inf[1, 1]) / ship.length
    return ship.mass * (1.0 + (ship.added_mass[1] if rad != "none" else 0.0)) / ship.length


def check_scenario(scenario) -> None:
    """Every check of this module for both ships of a valid scenario; raises ScenarioError."""
    from .pack import sloshing_oscillators

    dt = scenario.time_step
    for ship in (scenario.striking, scenario.struck):
        check_stability(ship, scenario.environment)
        osc = sloshing_oscillators(ship, scenario)
        check_liquid_inertia(ship, osc)
        check_sloshing_step(ship, osc, dt)
        if ship.hull_girder is not None and scenario.solver.hull_bending:
            ei = ship.hull_girder.flexural_rigidity
            if natural_frequency(ei, ship.mass / ship.length, ship.length) * dt > MAX_OMEGA_DT:   # bound: no added mass
                check_bending_step(ship, natural_frequency(ei, girder_mass_per_length(ship, scenario), ship.length),
                                   dt)
