"""The one place where Numba options live.

- ``cache=True``: compiled machine code is kept on disk, so only the first run on a machine pays
  the compile time.  Numba invalidates a cached function only when *its own* source file changes,
  not when a function it calls (in another file) does; so the cache folder is keyed by a hash of
  all kernel sources (``__pycache__/numba-<hash>`` beside them, unless ``NUMBA_CACHE_DIR`` is set):
  an edited kernel can never run stale machine code, and the caches of earlier sources are removed;
- ``fastmath=False``: IEEE semantics, so the same inputs give the same bits on every run, thread
  count and chunking (results are reproducible to the last bit);
- ``error_model="numpy"``: division by zero gives inf/nan (caught as status ``non_finite``)
  instead of raising inside a kernel;
- ``nogil=True``: kernels release the GIL (threads of a Dask worker can run them side by side).

And the kernels' two low-level tools: :func:`borrow`, a view of an array that does not count
references, for the hot loops, and :func:`take_next`, an atomic counter, for the batch kernel's
dynamic scheduling (see their docstrings).
"""
import hashlib
import os
from pathlib import Path

import numba
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic
from numba.np.arrayobj import make_array

JIT_OPTIONS = dict(cache=True, nogil=True, fastmath=False, error_model="numpy", boundscheck=False)


def _kernel_source_hash() -> str:
    h = hashlib.sha256(numba.__version__.encode())
    for p in sorted(Path(__file__).parent.glob("*.py")):
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


def _prune_stale(current: Path) -> None:
    """Remove the caches of earlier kernel sources beside ``current`` (they can never be used again:
    the sources they were compiled from are gone); errors (a read-only install) are ignored."""
    import shutil

    for old in current.parent.glob("numba-*"):
        if old != current and old.is_dir():
            shutil.rmtree(old, ignore_errors=True)


if not os.environ.get("NUMBA_CACHE_DIR"):
    _cache = Path(__file__).parent / "__pycache__" / f"numba-{_kernel_source_hash()}"
    numba.config.CACHE_DIR = str(_cache)
    _prune_stale(_cache)


def jit(fn=None, **overrides):
    """``numba.njit`` with collsim's options; usable as ``@jit`` or ``@jit(parallel=True)``."""
    opts = {**JIT_OPTIONS, **overrides}
    if fn is None:
        return lambda f: numba.njit(**opts)(f)
    return numba.njit(**opts)(fn)


prange = numba.prange


@intrinsic
def borrow(typingctx, arr):
    """The same array without its reference count (a null meminfo), for a hot loop whose inlined
    helpers take arrays: Numba counts a reference each time an array is bound to an inlined
    function's parameter, with atomic increments and decrements that LLVM's pruning gives up on in
    functions as large as the contact's column loop (they were 40–65 % of the kernel's time in
    ``python -m benchmarks.family`` cases, measured with perf).  Valid only while the array it was
    taken from is alive: take it of a function's own argument, use it inside that function, never
    return or store it."""
    if not isinstance(arr, types.Array):
        return None

    def codegen(context, builder, sig, args):
        ary = make_array(arr)(context, builder, value=args[0])
        ary.meminfo = context.get_constant_null(types.MemInfoPointer(types.voidptr))
        return ary._getvalue()

    return arr(arr), codegen


@intrinsic
def take_next(typingctx, counter):
    """counter[0] += 1 as one atomic operation; returns the value before.  The batch kernel's threads
    each take their next case this way (:func:`collsim.kernels.batch.simulate_batch`): every value is
    handed out once, whichever thread asks.  ``counter`` is a 1-element int64 array."""
    if not (isinstance(counter, types.Array) and counter.dtype == types.int64):
        return None

    def codegen(context, builder, sig, args):
        ary = make_array(sig.args[0])(context, builder, value=args[0])
        ptr = cgutils.get_item_pointer(context, builder, sig.args[0], ary, [context.get_constant(types.intp, 0)])
        return builder.atomic_rmw("add", ptr, context.get_constant(types.int64, 1), "monotonic")

    return types.int64(counter), codegen
