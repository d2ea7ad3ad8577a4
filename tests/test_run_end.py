"""The run's end (``solver.end_dwell``, docs/model.md §7): by default at the first separation; with a
dwell, only once the ships have stayed out of contact, separating, for that many contact periods —
so that a second impact after a momentary separation is simulated.  The oracles: the dwell cannot
change the run before the first separation (the same time series to the last bit), the run ends no
earlier than the dwell after the last contact, the energy balance still closes over the longer run,
and the full-scale inland tankers at 80°, whose struck ship is pushed clear and then struck again,
take more deformation energy with the second impact than without it (3 % more; at 90° midship the
second contact only touches the crater within its springback and adds nothing)."""
import numpy as np
import pytest

import collsim
from collsim.errors import ScenarioError
from collsim.model import scenario_from_dict
from helpers import SCENARIOS, read_toml

INLAND = SCENARIOS / "full_scale_inland_tanker.toml"


def run(dwell):
    scn = collsim.load_scenario(INLAND).replace(**{"collision.angle": 80.0})
    if dwell is not None:
        scn = scn.replace(**{"solver.end_dwell": dwell})
    return scn, collsim.simulate(scn, timeseries=True)


@pytest.fixture(scope="module")
def runs():
    return run(None), run(1.0)


def contact_times(ts):
    return ts.t[ts.normal_force != 0.0].to_numpy()


def test_the_default_ends_at_the_first_separation_and_the_dwell_later(runs):
    (scn, first), (_, dwelt) = runs
    t0 = contact_times(first.timeseries)
    assert first.penetration.end_time.iloc[0] == pytest.approx(t0[-1] + scn.time_step, abs=1e-9)
    t1 = contact_times(dwelt.timeseries)
    assert dwelt.penetration.end_time.iloc[0] >= t1[-1] + scn.contact_period - 1e-9
    assert first.energy.status.iloc[0] == dwelt.energy.status.iloc[0] == "ok"


def test_the_dwell_leaves_the_run_before_the_first_separation_unchanged_to_the_last_bit(runs):
    (_, first), (_, dwelt) = runs
    a, b = first.timeseries, dwelt.timeseries
    n = len(a)
    assert len(b) > n
    for col in a.columns:
        assert np.array_equal(a[col].to_numpy(), b[col].to_numpy()[:n], equal_nan=True), col


def test_a_second_impact_after_the_separation_adds_deformation_energy_and_the_balance_closes(runs):
    (_, first), (_, dwelt) = runs
    ts = dwelt.timeseries
    t0 = first.penetration.end_time.iloc[0]
    again = ts[(ts.t > t0) & (ts.normal_force != 0.0)]
    assert len(again) > 10                                   # the ships touch again after the separation
    e0 = first.energy.deformation_energy.iloc[0]
    e1 = dwelt.energy.deformation_energy.iloc[0]
    assert e1 > 1.005 * e0                                   # and the second impact crushes more
    assert dwelt.penetration.contact_duration.iloc[0] > first.penetration.contact_duration.iloc[0]
    assert abs(dwelt.energy.max_energy_balance_error.iloc[0]) < 5e-3


def test_a_dwell_at_the_default_step_is_warned_about_and_an_explicit_step_is_not():
    """The preflight names the key and the documented setting (a quarter of the default step) for a dwell
    at the default step; with the step given, or without a dwell, it says nothing of it."""
    from collsim.single import preflight

    base = collsim.load_scenario(INLAND)
    dwell = base.replace(**{"solver.end_dwell": 1.0})
    msgs = [m for m in preflight(dwell) if m.startswith("solver.end_dwell")]
    assert len(msgs) == 1 and "quarter" in msgs[0] and f"{dwell.time_step:.3g} s" in msgs[0], msgs
    assert not any(m.startswith("solver.end_dwell") for m in preflight(base))
    given = dwell.replace(**{"solver.time_step": dwell.time_step / 4})
    assert not any(m.startswith("solver.end_dwell") for m in preflight(given))


def test_end_dwell_is_validated_and_left_out_of_the_hash_at_its_default():
    d = read_toml(INLAND)
    base = scenario_from_dict(d)
    d["solver"] = {**d.get("solver", {}), "end_dwell": 0.0}
    assert scenario_from_dict(d).hash == base.hash             # datasets written before it stay resumable
    d["solver"]["end_dwell"] = 0.5
    assert scenario_from_dict(d).hash != base.hash
    d["solver"]["end_dwell"] = -1.0
    with pytest.raises(ScenarioError) as exc:
        scenario_from_dict(d)
    assert str(exc.value).startswith("solver.end_dwell: must be in [0, 20] (got -1")


def test_a_shallow_second_impact_converges_with_the_step_and_a_quarter_of_it_resolves_it():
    """docs/model.md §7, "A second impact needs a finer step": one of the family benchmark's inland-tanker
    cases, whose tanks swing the struck ship back onto the bow after the first impact (over by 0.41 s),
    and whose second impact crushes only 15–18 mm past the first's record. Its deformation energy
    with the dwell converges as the step falls — the error against ⅛ of the default step shrinks at
    each halving — and the documented setting, a quarter of the default step, is within 0.1 % of it
    (measured: +0.95, +0.29, +0.02 % at 1, ½, ¼)."""
    scn = collsim.load_scenario(INLAND).replace(**{
        "collision.angle": 83.337, "collision.eccentricity": -0.05473, "collision.speed": 3.4183,
        "solver.end_dwell": 1.0})
    dt = scn.time_step
    energy = {f: collsim.simulate(scn.replace(**{"solver.time_step": f * dt}), timeseries=False)
              .energy.deformation_energy.iloc[0] for f in (1.0, 0.5, 0.25, 0.125)}
    first = collsim.simulate(scn.replace(**{"solver.end_dwell": 0.0, "solver.time_step": 0.125 * dt}),
                             timeseries=False).energy.deformation_energy.iloc[0]
    assert energy[0.125] > 1.01 * first                     # the second impact crushes: over 1 % more
    err = {f: abs(e / energy[0.125] - 1.0) for f, e in energy.items()}
    print(f"\nsecond impact: energy errors against 1/8 of the step {err}")
    assert err[1.0] > err[0.5] > err[0.25]
    assert err[0.25] < 1e-3
