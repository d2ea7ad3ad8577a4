"""collsim — coupled time-domain ship-collision dynamics (after Tabri, Dynamics of Ship Collisions, 2010).

Python API::

    import collsim
    scn = collsim.load_scenario("scenarios/model_scale_oblique_60.toml")
    res = collsim.simulate(scn)          # Result: .status, .energy, .penetration, .timeseries
    res.write("results/run1")            # energy.parquet, penetration.parquet, timeseries.parquet

    collsim.sweep("scenarios/sweep_grid.toml", "results/grid")
    df = collsim.read_results("results/grid")     # cases ⋈ energy ⋈ penetration on case_id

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
    "load_sweep": ("collsim.design", "load_sweep"),
    "read_results": ("collsim.runner", "read_results"),
    "summarize": ("collsim.runner", "summarize"),
    "breach_probability": ("collsim.statistics", "breach_probability"),
    "damage_statistics": ("collsim.damage", "damage_statistics"),
    "columns": ("collsim.io.schema", "columns"),
}

__all__ = ["__version__", "sweep", *_LAZY]


def sweep(sweep_file, out_dir, **options):
    """Run (or with ``resume=True`` finish) a sweep file into ``out_dir``; returns a SweepReport.

    ``sweep_file`` is a path or a loaded :class:`collsim.design.Sweep`; options as
    :func:`collsim.runner.run_sweep` (``executor``, ``workers``, ``scheduler``, ``resume``,
    ``chunk_size``, ``threads``, ``progress``).  Read the results with ``collsim.read_results``.
    """
    from .design import Sweep, load_sweep
    from .runner import run_sweep

    sw = sweep_file if isinstance(sweep_file, Sweep) else load_sweep(sweep_file)
    return run_sweep(sw, out_dir, **options)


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
