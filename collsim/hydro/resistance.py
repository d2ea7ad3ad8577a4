"""Surge friction (ITTC-1957) and sway/yaw cross-flow drag coefficients (Hoerner).

docs/model.md §3.  The ITTC line is the kernel's (``collsim.kernels.hydro``), evaluated here over arrays.
"""
from __future__ import annotations

import numpy as np

from ..kernels.hydro import RE_FLOOR, ittc_cf as _ittc_cf_scalar

__all__ = ["RE_FLOOR", "ittc_cf", "hoerner_cd", "HOERNER_TABLE"]


def ittc_cf(re):
    """ITTC-1957 model–ship correlation line C_F = 0.075 / (log10 Re − 2)², Re floored at RE_FLOOR
    (the kernel's formula, ``collsim.kernels.hydro.ittc_cf``, over arrays)."""
    out = np.vectorize(_ittc_cf_scalar, otypes=[float])(np.asarray(re, dtype=float))
    return out if out.ndim else float(out)


#: Hoerner's 2-D cross-flow drag coefficient of ship sections versus B/(2T), as digitised by
#: Leite, Aranha, Umeda & de Conti (1998), Appl. Ocean Res. 20, 145–156, and distributed with
#: Fossen's Marine Systems Simulator (function ``Hoerner``).  Columns: B/(2T), C_D.
HOERNER_TABLE = np.array([
    [0.0108623, 1.96608], [0.176606, 1.96573], [0.353025, 1.89756], [0.451863, 1.78718],
    [0.472838, 1.58374], [0.492877, 1.27862], [0.493252, 1.21082], [0.558473, 1.08356],
    [0.646401, 0.998631], [0.833589, 0.87959], [0.988002, 0.828415], [1.30807, 0.759941],
    [1.63918, 0.691442], [1.85998, 0.657076], [2.31288, 0.630693], [2.59998, 0.596186],
    [3.00877, 0.586846], [3.45075, 0.585909], [3.7379, 0.559877], [4.00309, 0.559315],
])


def hoerner_cd(breadth: float, draught: float) -> float:
    """Sectional cross-flow drag coefficient for B/(2T), linear in the table, held beyond its ends."""
    x = breadth / (2.0 * draught)
    return float(np.interp(x, HOERNER_TABLE[:, 0], HOERNER_TABLE[:, 1]))
