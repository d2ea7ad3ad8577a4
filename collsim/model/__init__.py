"""Frozen, validated model of a collision scenario (SI units; angles in degrees)."""
from .scenario import Collision, Environment, Scenario, Solver, load_scenario, scenario_from_dict
from .ship import Bow, HullGirder, Ship, Tank, Waterline
from .side import DoubleHull, Layer, Side

__all__ = ["Bow", "Collision", "DoubleHull", "Environment", "HullGirder", "Layer", "Scenario", "Ship", "Side", "Solver", "Tank", "Waterline",
           "load_scenario", "scenario_from_dict"]
