"""The batch kernel: a thin parallel loop over cases around :func:`simulate_case`."""
import numpy as np

from ._jit import jit, prange, take_next
from .case import simulate_case
from .layout import N_TS


@jit(parallel=True)
def simulate_batch(ship_table, ship_a, ship_b, case_table, osc_table, mem_table, ss_table, bow_table, out, status, path,
                   workers):
    """Run every case of a packed batch in parallel; each case writes only its own rows.

    Scheduled dynamically: ``workers`` loops (one per thread: pass ``numba.get_num_threads()``; Numba
    cannot cache a kernel that asks for it itself) each take the next case not yet taken
    (:func:`take_next`) until none is left.  Numba deals a ``prange`` out statically, in one block
    per thread, so a block of costly cases, or a thread slowed by other work on its core (the
    sweep's writer, the planning of the next cases), held the whole batch back; now the other
    threads take up the slack.  Which thread runs a case changes nothing in its numbers (every case
    is computed alone)."""
    n = case_table.shape[0]
    counter = np.zeros(1, dtype=np.int64)
    for _ in prange(workers):                            # one iteration per thread
        while True:
            i = take_next(counter)
            if i >= n:
                break
            ts = np.empty((0, N_TS))
            status[i] = simulate_case(ship_table[ship_a[i]], ship_table[ship_b[i]], case_table[i], osc_table,
                                      mem_table, ss_table, bow_table, out[i], path[i], ts)


@jit
def simulate_batch_serial(ship_table, ship_a, ship_b, case_table, osc_table, mem_table, ss_table, bow_table, out, status, path):
    """The same loop without ``prange``: for callers that bring their own parallelism (Dask worker
    threads; the kernels release the GIL) — Numba's threading layer is not re-entrant."""
    n = case_table.shape[0]
    for i in range(n):
        ts = np.empty((0, N_TS))
        status[i] = simulate_case(ship_table[ship_a[i]], ship_table[ship_b[i]], case_table[i], osc_table, mem_table,
                                  ss_table, bow_table, out[i], path[i], ts)
