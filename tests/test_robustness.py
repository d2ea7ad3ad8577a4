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
       drag=st.booleans(), restoring=st.booleans(), stage=st.booleans(), radiation=st.sampled_from(["constant", "none"]),
       tank=st.one_of(st.none(), st.floats(0.3, 0.9)))
def test_random_cases_end_with_a_status_and_balance_energy(angle, ecc, speed, mu, springback, struck_speed, drag,
                                                            restoring, stage, radiation, tank):
    over = {"collision.angle": angle, "collision.eccentricity": ecc, "collision.speed": speed,
            "collision.struck_speed": struck_speed, "struck.side.friction_coefficient": mu,
            "struck.side.springback": springback, "solver.drag": drag, "solver.restoring": restoring,
            "solver.contact_update": "stage" if stage else "step", "solver.radiation": radiation}
    if tank is not None:
        over["striking.tanks"] = [{"center": [0.4, 0.0, 0.06], "size": [0.5, 0.2, 0.1], "filling": tank}]
    res = collsim.simulate(scenario(**over), timeseries=False)
    assert res.status in L.STATUS_NAMES
    e = res.energy.iloc[0]
    assert math.isfinite(e.available_energy) and e.available_energy > 0
    if res.status in ("ok", "sloshing_roof"):
        assert e.max_energy_balance_error < 0.005
        assert e.deformation_energy >= 0.0 and e.plastic_energy <= e.deformation_energy + 1e-12
        assert e.friction_work <= e.deformation_energy + 1e-12
        p = res.penetration.iloc[0]
        assert np.isfinite(p.max_penetration) and p.max_penetration >= 0
        assert p.contact_duration > 0
