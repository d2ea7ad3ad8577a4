"""Property tests over random valid scenarios: the kernel never raises, every case ends with a known
status, and the energy balance holds whenever the case ran through."""
import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import collsim
from collsim.kernels import layout as L
from helpers import scenario


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(angle=st.floats(5.0, 175.0), ecc=st.floats(-0.35, 0.35), speed=st.floats(0.05, 1.5),
       mu=st.floats(0.0, 1.0), springback=st.floats(0.0, 0.002), struck_speed=st.floats(0.0, 0.3),
       drag=st.booleans(), restoring=st.booleans(), update=st.sampled_from(["midpoint", "step", "stage"]), radiation=st.sampled_from(["memory", "constant", "none"]),
       tank=st.one_of(st.none(), st.floats(0.3, 0.9)))
def test_random_cases_end_with_a_status_and_balance_energy(angle, ecc, speed, mu, springback, struck_speed, drag,
                                                            restoring, update, radiation, tank):
    over = {"collision.angle": angle, "collision.eccentricity": ecc, "collision.speed": speed,
            "collision.struck_speed": struck_speed, "struck.side.friction_coefficient": mu,
            "struck.side.springback": springback, "solver.drag": drag, "solver.restoring": restoring,
            "solver.contact_update": update, "solver.radiation": radiation}
    if tank is not None:
        over["striking.tanks"] = [{"center": [0.4, 0.0, 0.06], "size": [0.5, 0.2, 0.1], "filling": tank}]
    res = collsim.simulate(scenario(**over), timeseries=False)
    assert res.status in L.STATUS_NAMES
    e = res.energy.iloc[0]
    assert math.isfinite(e.available_energy) and e.available_energy > 0
    if res.status in ("ok", "sloshing_roof"):
        assert e.max_energy_balance_error < 0.005
        assert e.deformation_energy >= 0.0 and e.plastic_energy <= e.deformation_energy + 1e-12
        # the normal work (deformation − friction) is ≥ 0 physically; numerically it is a difference of
        # two integrated works, exact only to the integration error that the balance bounds (0.5 % of
        # the available energy): a grazing 11° impact with μ = 1 gives −0.4 %, −0.07 %, +0.1 % of E_def
        # at dt, dt/2, dt/4
        assert e.friction_work - e.deformation_energy <= 0.005 * e.available_energy
        # no energy from nowhere: the ships never leave with more than they brought
        assert e.kinetic_energy_striking + e.kinetic_energy_struck <= 1.005 * e.available_energy
        assert e.crushing_work >= 0.0 and p_ok(res)
        p = res.penetration.iloc[0]
        assert np.isfinite(p.max_penetration) and p.max_penetration >= 0
        assert p.contact_duration > 0


def p_ok(res):
    """The crushed volume is recorded wherever work was done on the side."""
    p, e = res.penetration.iloc[0], res.energy.iloc[0]
    return p.crushed_volume >= 0.0 and (p.crushed_volume > 0.0 or e.crushing_work == 0.0)


def test_an_unresolved_case_is_flagged_by_its_energy_balance_and_a_finer_step_resolves_it():
    """Stage-wise contact with full stiction at 1 m/s is too stiff for eight times the default step (17
    steps per contact period): its balance residual reaches 8 %, so the case gets status
    ``energy_balance`` (not ``ok``); at half that step it closes to 0.07 % and is ``ok``.  (Four times
    the default step was flagged, at 0.9 %, while a face back in its crater re-crushed within the crest
    allowance: a stage behind the record an earlier stage had advanced crushed again.  At the default
    step it was flagged too while the apex element's linear coverage made the first contact stiffer.)"""
    over = {"collision.angle": 72.0, "collision.eccentricity": 0.0, "collision.speed": 1.0, "struck.side.friction_coefficient": 1.0,
            "struck.side.springback": 0.0, "solver.drag": False, "solver.restoring": False,
            "solver.contact_update": "stage", "solver.radiation": "none"}
    scn = scenario(**over)
    scn = scn.replace(**{"solver.time_step": 8 * scn.time_step})
    coarse = collsim.simulate(scn, timeseries=False)
    fine = collsim.simulate(scn.replace(**{"solver.time_step": scn.time_step / 2}), timeseries=False)
    assert coarse.energy.max_energy_balance_error.iloc[0] > L.BALANCE_LIMIT
    assert coarse.status == "energy_balance"
    assert fine.energy.max_energy_balance_error.iloc[0] < L.BALANCE_LIMIT
    assert fine.status == "ok"
