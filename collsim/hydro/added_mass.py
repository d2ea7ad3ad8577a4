"""Constant added mass (``radiation = "constant"``) and the 6×6 generalised mass (docs/model.md §2, §3).

``added_mass = [a11, a22, a33, a44, a55, a66]``: surge, sway, heave as fractions of the mass; roll,
pitch, yaw as fractions of the rigid-body inertia m·k².  Minorsky's and the decoupled models'
assumption; the memory mode replaces it by A_inf and the retardation functions.
"""
from __future__ import annotations

import numpy as np


def rigid_body_mass(ship) -> np.ndarray:
    """M_RB = diag(m, m, m, m k_xx², m k_yy², m k_zz²) about the COG (principal axes)."""
    m = ship.mass
    kx, ky, kz = ship.gyradius
    return np.diag([m, m, m, m * kx * kx, m * ky * ky, m * kz * kz])


def added_mass_matrix(ship, radiation: str) -> np.ndarray:
    """Added mass on the mass side of the equations: diagonal coefficients × M_RB, or zero."""
    if radiation == "none":
        return np.zeros((6, 6))
    if radiation == "constant":
        return np.diag(np.asarray(ship.added_mass) * np.diag(rigid_body_mass(ship)))
    raise ValueError(f"unknown radiation mode {radiation!r}")


def generalised_mass(ship, radiation: str) -> np.ndarray:
    """M = M_RB + A (6×6, symmetric positive definite)."""
    return rigid_body_mass(ship) + added_mass_matrix(ship, radiation)
