"""Hydromechanical precomputation in NumPy (once per distinct ship, never per case).

- :mod:`collsim.hydro.hydrostatics`: displaced volume, waterplane, GM_T, GM_L, restoring matrix;
- :mod:`collsim.hydro.resistance`: ITTC-1957 friction line, Hoerner cross-flow drag table;
- :mod:`collsim.hydro.added_mass`: constant added-mass matrices.
"""
from .added_mass import added_mass_matrix, generalised_mass
from .hydrostatics import Hydrostatics, hydrostatics
from .resistance import HOERNER_TABLE, hoerner_cd, ittc_cf

__all__ = ["HOERNER_TABLE", "Hydrostatics", "added_mass_matrix", "generalised_mass", "hoerner_cd",
           "hydrostatics", "ittc_cf"]
