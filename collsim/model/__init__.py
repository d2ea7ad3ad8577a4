"""Frozen, validated model of a collision scenario (SI units; angles in degrees)."""
from .scenario import Collision, Environment, Scenario, Solver, load_scenario, scenario_from_dict
from .ship import Bow, HullGirder, Ship, Side, Tank, Waterline

__all__ = ["Bow", "Collision", "Environment", "HullGirder", "Scenario", "Ship", "Side", "Solver", "Tank", "Waterline",
           "load_scenario", "scenario_from_dict"]
