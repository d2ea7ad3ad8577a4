"""The batch kernel: a thin ``prange`` loop over cases around :func:`simulate_case`."""
import numpy as np

from ._jit import jit, prange
from .case import simulate_case
from .layout import N_TS


@jit(parallel=True)
def simulate_batch(ship_table, ship_a, ship_b, case_table, osc_table, mem_table, ss_table, bow_table, out, status, path):
    """Run every case of a packed batch in parallel; each case writes only its own rows."""
    n = case_table.shape[0]
    for i in prange(n):
        ts = np.empty((0, N_TS))
        status[i] = simulate_case(ship_table[ship_a[i]], ship_table[ship_b[i]], case_table[i], osc_table, mem_table,
                                  ss_table, bow_table, out[i], path[i], ts)


@jit
def simulate_batch_serial(ship_table, ship_a, ship_b, case_table, osc_table, mem_table, ss_table, bow_table, out, status, path):
    """The same loop without ``prange``: for callers that bring their own parallelism (Dask worker
    threads; the kernels release the GIL) — Numba's threading layer is not re-entrant."""
    n = case_table.shape[0]
    for i in range(n):
        ts = np.empty((0, N_TS))
        status[i] = simulate_case(ship_table[ship_a[i]], ship_table[ship_b[i]], case_table[i], osc_table, mem_table,
                                  ss_table, bow_table, out[i], path[i], ts)
