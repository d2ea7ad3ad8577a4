"""collsim — coupled time-domain ship-collision dynamics (after Tabri, Dynamics of Ship Collisions, 2010).

Python API::

    import collsim
    scn = collsim.load_scenario("scenarios/model_scale_oblique_60.toml")
    res = collsim.simulate(scn)          # Result: .status, .energy, .penetration, .timeseries
    res.write("results/run1")            # energy.parquet, penetration.parquet, timeseries.parquet
"""
__version__ = "0.1.0"

from .errors import CollsimError, ScenarioError  # noqa: E402
from .model import Scenario, load_scenario, scenario_from_dict  # noqa: E402


def simulate(scenario, **kwargs):
    """Run one scenario; see :func:`collsim.single.simulate`."""
    from .single import simulate as _simulate

    return _simulate(scenario, **kwargs)


__all__ = ["CollsimError", "Scenario", "ScenarioError", "__version__", "load_scenario", "scenario_from_dict",
           "simulate"]
