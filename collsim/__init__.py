"""collsim — coupled time-domain ship-collision dynamics (after Tabri, Dynamics of Ship Collisions, 2010).

Python API::

    import collsim
    scn = collsim.load_scenario("scenarios/model_scale_oblique_60.toml")
    res = collsim.simulate(scn)          # Result: .status, .energy, .penetration, .timeseries
    res.write("results/run1")            # energy.parquet, penetration.parquet, timeseries.parquet

The names below are loaded lazily (PEP 562), so that importing ``collsim.kernels`` loads nothing of
the model, I/O or CLI layers.
"""
__version__ = "0.1.0"

_LAZY = {
    "CollsimError": ("collsim.errors", "CollsimError"),
    "ScenarioError": ("collsim.errors", "ScenarioError"),
    "Scenario": ("collsim.model", "Scenario"),
    "load_scenario": ("collsim.model", "load_scenario"),
    "scenario_from_dict": ("collsim.model", "scenario_from_dict"),
    "simulate": ("collsim.single", "simulate"),
    "Result": ("collsim.single", "Result"),
}

__all__ = ["__version__", *_LAZY]


def __getattr__(name):
    if name in _LAZY:
        import importlib

        module, attr = _LAZY[name]
        value = getattr(importlib.import_module(module), attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'collsim' has no attribute {name!r}")


def __dir__():
    return sorted(__all__)
