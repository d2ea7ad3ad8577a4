"""Sweep runner: chunking, executors (local, Dask), manifest, resume, progress (tqdm).

Output folder (docs/outputs.md)::

    DIR/manifest.json            collsim version, sweep and base-scenario hashes, seed, chunk list + states
    DIR/cases/part-00000.parquet     case_id, status, every swept key, scenario_hash
    DIR/energy/part-00000.parquet    the energy columns
    DIR/penetration/part-00000.parquet

Every part file is written atomically (temporary name, then ``os.replace``) and a chunk is marked
``done`` in the manifest (itself replaced atomically) only after its three parts are in place.
``resume`` redoes every chunk that is not marked done, overwriting any part it left under the same
name: an interruption at any instant, SIGKILL included, loses and duplicates nothing.  Each case
is computed independently by the same compiled kernel, so the numbers are identical for any chunk
size, thread count or executor.

Executors
---------
- ``local`` (default): in-process, the parallel kernel on all cores (or ``threads``);
- ``dask``: one task per chunk on a Dask distributed cluster — an existing one (``scheduler``
  address) or a local one of ``workers`` processes.  Workers *return* the result arrays and the
  client writes the part files, so the output folder needs to exist only where the client runs
  (no shared storage needed).  A worker that dies mid-chunk costs that chunk only: the scheduler
  reruns it on another worker.
"""
from __future__ import annotations

import contextlib
import json
import logging
import os
import re
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from . import __version__
from .decoupled import decoupled_columns
from .errors import OutputError, ScenarioError
from ._atomic import write_atomic
from .io import energy_table, penetration_table, write_table_atomic
from .io.schema import cases_table, status_names
from .kernels import layout as L
from .pack import pack_batch
from .statistics import PLATINGS, breach_probability
from .design import Plan, Sweep, plan

log = logging.getLogger("collsim.sweep")

MANIFEST = "manifest.json"
DATASETS = ("cases", "energy", "penetration")


@dataclass
class SweepReport:
    out_dir: Path
    n_cases: int
    n_chunks: int
    chunks_run: int
    status_counts: dict = field(default_factory=dict)
    seconds: float = 0.0

    def text(self, status: bool = True) -> str:
        counts = ", ".join(f"{k} {v}" for k, v in sorted(self.status_counts.items(), key=lambda kv: -kv[1]))
        head = (f"{self.n_cases} cases in {self.n_chunks} chunks ({self.chunks_run} run now, "
                f"{self.seconds:.1f} s) → {self.out_dir}")
        return head + (f"\nstatus: {counts}" if status else "")


def _progress(total: int, already: int, enabled: bool | None):
    """The sweep's progress bar (tqdm) on standard error: cases done, rate, time left; off when
    standard error is not a terminal unless asked for."""
    from tqdm import tqdm

    on = sys.stderr.isatty() if enabled is None else enabled
    return tqdm(total=total, initial=already, unit="case", disable=not on, file=sys.stderr,
                dynamic_ncols=True, smoothing=0.1)


def _write_json_atomic(obj, path: Path):
    def write(tmp):
        with open(tmp, "w") as fh:
            json.dump(obj, fh, indent=1, sort_keys=True)

    write_atomic(path, write)


def _chunks(n: int, size: int) -> list[dict]:
    return [{"index": i, "start": s, "stop": min(s + size, n), "state": "pending"}
            for i, s in enumerate(range(0, n, size))]


def _part(out_dir: Path, ds: str, index: int) -> Path:
    return out_dir / ds / f"part-{index:05d}.parquet"


def _new_manifest(sweep: Sweep, n_cases: int, chunk_size: int) -> dict:
    return {"format": 1, "collsim_version": __version__, "sweep_hash": sweep.hash,
            "base_scenario_hash": sweep.base_scenario.hash, "sweep_file": str(sweep.path) if sweep.path else None,
            "sweep": sweep.source, "base": sweep.base, "seed": sweep.seed, "method": sweep.method, "n_cases": n_cases,
            "chunk_size": chunk_size, "parameters": [p.key for p in sweep.parameters],
            "derived": {d.key: d.expression.text for d in sweep.derived},
            "chunks": _chunks(n_cases, chunk_size)}


#: a manifest with more chunks than this stores which are done as ranges, not chunk by chunk
COMPACT_CHUNKS = 2000
#: a streamed sweep rewrites its manifest at most this often [s]
MANIFEST_PERIOD = 5.0


def write_manifest(m: dict, out_dir: Path) -> None:
    """Write the manifest atomically; one of many chunks as ``chunk_count`` and ``done_ranges``
    ([[first, last], …] of chunk indices) instead of a list of chunks."""
    doc = {k: v for k, v in m.items() if not k.startswith("_")}
    chunks = m["chunks"]
    if len(chunks) > COMPACT_CHUNKS:
        ranges, first = [], None
        for c in chunks:
            if c["state"] == "done" and first is None:
                first = c["index"]
            elif c["state"] != "done" and first is not None:
                ranges.append([first, c["index"] - 1])
                first = None
        if first is not None:
            ranges.append([first, chunks[-1]["index"]])
        doc.pop("chunks")
        doc.update(chunk_count=len(chunks), done_ranges=ranges)
    _write_json_atomic(doc, out_dir / MANIFEST)


def _expand(m: dict) -> dict:
    """A compact manifest's chunk list, as the small ones have it."""
    if "chunks" in m:
        return m
    chunks = _chunks(int(m["n_cases"]), int(m["chunk_size"]))
    if len(chunks) != int(m["chunk_count"]):
        raise ValueError("chunk_count does not match n_cases and chunk_size")
    for first, last in m["done_ranges"]:
        for c in chunks[int(first):int(last) + 1]:
            c["state"] = "done"
    m["chunks"] = chunks
    return m


def read_manifest(out_dir: Path) -> dict:
    """The folder's manifest; a missing or damaged one is an OutputError that says how to recover."""
    mpath = out_dir / MANIFEST
    if not mpath.exists():
        raise OutputError(f"{out_dir}: not a collsim sweep folder (no {MANIFEST})")
    try:
        m = json.loads(mpath.read_text())
        if not isinstance(m, dict) or "sweep_hash" not in m:
            raise ValueError("not a sweep manifest")
        m = _expand(m)
        if not isinstance(m.get("chunks"), list):
            raise ValueError("not a sweep manifest")
        return m
    except (ValueError, UnicodeDecodeError, KeyError, TypeError) as exc:
        raise OutputError(f"{out_dir}: {MANIFEST} is damaged ({type(exc).__name__}: {str(exc)[:80]}); "
                          f"'collsim sweep SWEEP --out {out_dir} --resume' rebuilds it from the part files") from None


def _rebuilt_manifest(out_dir: Path, sweep: Sweep, n_cases: int, chunk_size: int) -> dict:
    """A new manifest for a folder whose manifest is damaged: every chunk whose three part files are
    intact and were written by this sweep is done, every other one pending (and rerun)."""
    m = _new_manifest(sweep, n_cases, chunk_size)
    for c in m["chunks"]:
        if not _chunk_problem(out_dir, c, m["sweep_hash"], check_state=False):
            c["state"] = "done"
    log.warning("%s: %s was damaged; rebuilt from the part files (%d of %d chunks intact)", out_dir, MANIFEST,
                sum(c["state"] == "done" for c in m["chunks"]), len(m["chunks"]))
    write_manifest(m, out_dir)
    return m


def _check_new_folder(out_dir: Path) -> None:
    """A new sweep needs a folder that does not exist or is empty (a killed first run's empty part folders
    and lock excepted)."""
    if (out_dir / MANIFEST).exists():
        raise OutputError(f"{out_dir}: holds a sweep already; pass --resume to finish it, or choose a new folder")
    if out_dir.exists() and any(p.name not in (*DATASETS, ".collsim.lock") or (p.is_dir() and any(p.iterdir()))
                                for p in out_dir.iterdir()):
        raise OutputError(f"{out_dir}: exists and is not empty; choose a new folder")


def _open_manifest(out_dir: Path, sweep: Sweep, n_cases: int, chunk_size: int, resume: bool) -> dict:
    mpath = out_dir / MANIFEST
    if mpath.exists() and resume:
        try:
            m = read_manifest(out_dir)
        except OutputError:
            return _rebuilt_manifest(out_dir, sweep, n_cases, chunk_size)
        for key, want in (("sweep_hash", sweep.hash), ("n_cases", n_cases), ("chunk_size", chunk_size)):
            if m.get(key) != want:
                raise OutputError(f"{out_dir}: cannot resume: the folder's {key} is {m.get(key)!r}, this sweep's "
                                  f"is {want!r} (same sweep file, base scenario and chunk size are needed)")
        return m
    if resume:
        raise OutputError(f"{out_dir}: no sweep to resume there (no {MANIFEST})")
    _check_new_folder(out_dir)                          # a sweep there already, or other files
    try:
        for ds in DATASETS:
            (out_dir / ds).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{out_dir}: cannot create the output folder: {exc.strerror or exc}") from None
    m = _new_manifest(sweep, n_cases, chunk_size)
    try:
        write_manifest(m, out_dir)
    except OutputError:                                 # e.g. a full disk: leave a folder a rerun can use
        for ds in DATASETS:
            with contextlib.suppress(OSError):
                (out_dir / ds).rmdir()
        raise
    return m


def _part_problem(out_dir: Path, ds: str, chunk: dict, sweep_hash: str) -> str | None:
    """What is wrong with one part file of a chunk (None: present, readable, this sweep's, its rows)."""
    import pyarrow.parquet as pq

    path = _part(out_dir, ds, chunk["index"])
    if not path.exists():
        return f"{ds} part missing"
    try:
        md = pq.read_metadata(path)
        meta = json.loads((md.metadata or {}).get(b"collsim", b"{}"))
        ids = pq.read_table(path, columns=["case_id"]).column("case_id").to_numpy()
    except Exception:                                  # truncated or not Parquet: any reader error
        return f"{ds} part unreadable"
    if meta.get("sweep_hash") != sweep_hash or meta.get("chunk") != chunk["index"]:
        return f"{ds} part from another sweep or chunk"
    if not np.array_equal(ids, np.arange(chunk["start"], chunk["stop"])):
        return f"{ds} part has {len(ids)} rows, not cases {chunk['start']}…{chunk['stop'] - 1}"
    return None


def _chunk_problem(out_dir: Path, chunk: dict, sweep_hash: str, check_state: bool = True) -> str | None:
    """None for a chunk whose three part files are intact (its last step, the manifest's mark, may not
    have been written: the parts are the evidence); else what is wrong — "pending" for a chunk that
    never finished."""
    if check_state and chunk.get("state") != "done":
        if not all(_part(out_dir, ds, chunk["index"]).exists() for ds in DATASETS):
            return "pending"
        return None if _chunk_problem(out_dir, chunk, sweep_hash, check_state=False) is None else "pending"
    problems = [p for ds in DATASETS if (p := _part_problem(out_dir, ds, chunk, sweep_hash))]
    return "; ".join(problems) or None


def _is_done(out_dir: Path, chunk: dict, sweep_hash: str) -> bool:
    return _chunk_problem(out_dir, chunk, sweep_hash) is None


@dataclass(frozen=True)
class FolderCheck:
    """What a sweep folder holds: its intact chunks and what is wrong with the others."""

    out_dir: Path
    n_cases: int
    n_chunks: int
    intact: tuple[dict, ...]
    pending: tuple[int, ...]                     # chunks that never finished
    damaged: dict                                # chunk index → what is wrong with a chunk marked done

    @property
    def complete(self) -> bool:
        return not self.pending and not self.damaged

    def text(self) -> str:
        done = sum(c["stop"] - c["start"] for c in self.intact)
        parts = [f"{done} of {self.n_cases} cases in {len(self.intact)} of {self.n_chunks} intact chunks"]
        if self.pending:
            parts.append(f"{len(self.pending)} chunk(s) not finished ({_ranges(self.pending)})")
        for i, what in self.damaged.items():
            parts.append(f"chunk {i} damaged: {what}")
        return "; ".join(parts)


def _ranges(ids) -> str:
    ids = sorted(ids)
    shown = ", ".join(str(i) for i in ids[:8])
    return shown + (f", … ({len(ids)} in all)" if len(ids) > 8 else "")


def check_folder(out_dir: str | Path) -> FolderCheck:
    """Check every chunk of a sweep folder: a done chunk's part files present, readable, written by this
    sweep for this chunk, with its cases' rows."""
    out_dir = Path(out_dir)
    m = read_manifest(out_dir)
    intact, pending, damaged = [], [], {}
    for c in m["chunks"]:
        what = _chunk_problem(out_dir, c, m["sweep_hash"])
        if what is None:
            intact.append(c)
        elif what == "pending":
            pending.append(c["index"])
        else:
            damaged[c["index"]] = what
    return FolderCheck(out_dir, int(m["n_cases"]), len(m["chunks"]), tuple(intact), tuple(pending), damaged)


def run_chunk(ship_table, ship_a, ship_b, case_table, osc_table, mem_table, ss_table, bow_table,
              parallel: bool = True, on_progress=None):
    """Simulate a block of packed cases; returns (out, status, path).  ``on_progress(k)``, if given, is
    called from a watcher thread with the number of cases finished since its last call (the kernel
    writes each case's status when the case ends, and releases the GIL while it runs)."""
    import threading

    import numba

    from .kernels.batch import simulate_batch, simulate_batch_serial

    n = case_table.shape[0]
    out = np.zeros((n, L.N_OUT))
    status = np.full(n, -1, dtype=np.int64)            # −1: not finished yet
    path = np.zeros((n, L.PATH_N, 2))
    stop = threading.Event()
    seen = [0]

    def watch():
        while not stop.wait(PROGRESS_PERIOD):
            done = int(np.count_nonzero(status >= 0))
            if done > seen[0]:
                on_progress(done - seen[0])
                seen[0] = done

    watcher = threading.Thread(target=watch, daemon=True) if on_progress else None
    if watcher:
        watcher.start()
    try:
        args = (ship_table, ship_a, ship_b, np.ascontiguousarray(case_table), osc_table, mem_table, ss_table,
                bow_table, out, status, path)
        if parallel:
            simulate_batch(*args, numba.get_num_threads())
        else:
            simulate_batch_serial(*args)
    finally:
        stop.set()
        if watcher:
            watcher.join()
            if n > seen[0]:
                on_progress(n - seen[0])
    return out, status, path


#: how often the progress bar looks at the running chunk [s]
PROGRESS_PERIOD = 0.25


def _dask_chunk(ship_table, ship_a, ship_b, case_table, osc_table, mem_table, ss_table, bow_table):
    """Dask task: one chunk with the serial kernel (the worker's threads give the parallelism)."""
    return run_chunk(ship_table, ship_a, ship_b, case_table, osc_table, mem_table, ss_table, bow_table,
                     parallel=False)


def _meta(sweep: Sweep, m: dict, chunk: dict) -> dict:
    return {"collsim_version": __version__, "sweep_hash": m["sweep_hash"],
            "base_scenario_hash": m["base_scenario_hash"], "seed": sweep.seed, "method": sweep.method,
            "chunk": chunk["index"]}


def _write_chunk(out_dir, pl: Plan, sweep, m, chunk, out, status, path, lazy: bool = False):
    """Write a chunk's three part files, then mark it done in the manifest (``lazy``: at most every
    MANIFEST_PERIOD seconds — a chunk whose parts are intact counts as done whatever the manifest says)."""
    off = int(pl.cases.case_id.iloc[0]) if len(pl.cases) else 0     # a plan of this chunk only, or of all cases
    s, e = chunk["start"] - off, chunk["stop"] - off
    ids = pl.cases.case_id.to_numpy()[s:e]
    meta = _meta(sweep, m, chunk)
    units = {k: unit for k, (unit, _) in sweep.columns.items()}
    write_table_atomic(cases_table(pl.cases.iloc[s:e], status, meta, units), _part(out_dir, "cases", chunk["index"]))
    dec = decoupled_columns(pl.scenarios[s:e], out)
    write_table_atomic(energy_table(ids, status, out, dec, meta), _part(out_dir, "energy", chunk["index"]))
    write_table_atomic(penetration_table(ids, status, out, path, meta), _part(out_dir, "penetration", chunk["index"]))
    chunk["state"] = "done"
    if not lazy:                                         # a planned-ahead sweep's report counts them from here
        m.setdefault("_counts", {})[chunk["index"]] = Counter(status_names(status))
    now = time.monotonic()
    if not lazy or now - m.get("_written", 0.0) > MANIFEST_PERIOD:
        write_manifest(m, out_dir)
        m["_written"] = now


def run_sweep(sweep: Sweep, out_dir: str | Path, *, executor: str = "local", workers: int | None = None,
              scheduler: str | None = None, resume: bool = False, chunk_size: int | None = None,
              threads: int | None = None, progress: bool | None = None) -> SweepReport:
    """Run (or resume) a sweep into ``out_dir``; see the module docstring."""
    t0 = time.monotonic()
    out_dir = Path(out_dir)
    if executor not in ("local", "dask"):
        raise ScenarioError("--executor", "unknown executor", executor, "'local' or 'dask'")
    cs = chunk_size or sweep.chunk_size
    if sweep.n_cases > PLAN_AHEAD:
        return _run_streaming(sweep, out_dir, cs, executor, resume, threads, progress, t0, workers, scheduler)
    head = _Head.start(sweep, out_dir, cs, threads) if executor == "local" and not resume else None
    try:
        pl, rest, off = _plan_after(sweep, head)       # every case validated before anything is written
        _count_hulls(pl)
        packed = _pack(rest)
        _warn_once(pl)
        m = _open_manifest(out_dir, sweep, len(pl.cases), cs, resume)
    except BaseException:
        if head is not None:
            head.wait()                                # the kernel cannot be stopped: let it end, then report
        raise
    lock = _lock(out_dir)
    pending = [c for c in m["chunks"] if not _is_done(out_dir, c, m["sweep_hash"])]
    bar = _progress(len(pl.cases), len(pl.cases) - sum(c["stop"] - c["start"] for c in pending), progress)
    try:
        if pending:
            if executor == "local":
                _run_local(out_dir, pl, sweep, m, pending, packed, off, head, threads, bar)
            else:
                _run_dask(out_dir, pl, sweep, m, pending, packed, workers, scheduler, bar)
    finally:
        if head is not None:
            head.wait()
        bar.close()
        lock.close()
    return SweepReport(out_dir=out_dir, n_cases=len(pl.cases), n_chunks=len(m["chunks"]), chunks_run=len(pending),
                       status_counts=_status_counts(out_dir, m, m.get("_counts", {})), seconds=time.monotonic() - t0)


def _status_counts(out_dir: Path, m: dict, written: dict) -> dict:
    """The status counts of the whole dataset: the chunks written by this call as they were counted
    (``written``, by chunk index), every other chunk (done by an earlier call: a resumed sweep) from
    its energy part's status column."""
    counts = Counter()
    for c in m["chunks"]:
        counts.update(written[c["index"]] if c["index"] in written else
                      pd.read_parquet(_part(out_dir, "energy", c["index"]), columns=["status"]).status)
    return dict(counts)


#: a sweep of more cases than this is planned, validated, packed and run chunk by chunk (memory
#: proportional to a chunk); smaller ones are validated whole before anything is written
PLAN_AHEAD = 200_000


def _run_streaming(sweep: Sweep, out_dir: Path, cs: int, executor: str, resume: bool, threads, progress,
                   t0: float, workers=None, scheduler=None) -> SweepReport:
    """A large sweep chunk by chunk: the first chunk validated before the folder is made (a broken sweep
    writes nothing), every later one as it comes; a later chunk with invalid cases stops the sweep with
    the grouped report, the chunks before it kept."""
    n = sweep.n_cases
    first = plan(sweep, start=0, stop=min(cs, n))
    _warn_once(first, first_chunk=True)
    m = _open_manifest(out_dir, sweep, n, cs, resume)
    lock = _lock(out_dir)
    counts: dict[int, Counter] = {}                     # by chunk: the report counts the whole dataset
    pending = [c for c in m["chunks"] if not _is_done(out_dir, c, m["sweep_hash"])]
    bar = _progress(n, n - sum(c["stop"] - c["start"] for c in pending), progress)

    def packed_chunk(chunk):
        pl = first if chunk["start"] == 0 else plan(sweep, start=chunk["start"], stop=chunk["stop"])
        return pl, _pack(pl)

    def done(chunk, pl, out, status, path):
        _write_chunk(out_dir, pl, sweep, m, chunk, out, status, path, lazy=True)
        counts[chunk["index"]] = Counter(status_names(status))

    try:
        if executor == "dask" and pending:
            _stream_dask(out_dir, pending, packed_chunk, done, workers, scheduler, bar, m["sweep_hash"])

        def run(chunk):
            pl, packed = packed_chunk(chunk)
            return (pl, *run_chunk(*packed.kernel_args(), on_progress=bar.update))

        with _kernel_threads(threads):
            _pipelined(pending if executor != "dask" else (), run, done)
    finally:
        write_manifest(m, out_dir)
        bar.close()
        lock.close()
    return SweepReport(out_dir=out_dir, n_cases=n, n_chunks=len(m["chunks"]), chunks_run=len(pending),
                       status_counts=_status_counts(out_dir, m, counts), seconds=time.monotonic() - t0)


def _stream_dask(out_dir, pending, packed_chunk, done, workers, scheduler, bar, sweep_hash):
    """Hand a large sweep's chunks to a Dask cluster as they are planned: at most two per worker in
    flight, each with its own packed tables; the client writes each chunk as it comes back."""
    from distributed import as_completed

    client, cluster = _dask_client(out_dir, workers, scheduler)
    try:
        slots = 2 * max(1, len(client.scheduler_info().get("workers", {})) or (workers or 1))
        queue = iter(pending)
        flying: dict = {}
        ac = as_completed()

        def submit():
            chunk = next(queue, None)
            if chunk is None:
                return
            pl, packed = packed_chunk(chunk)
            fut = client.submit(_dask_chunk, *packed.kernel_args(), pure=False, retries=3,
                                key=f"collsim-{sweep_hash}-{chunk['index']}-{time.time_ns()}")
            flying[fut] = (chunk, pl)
            ac.add(fut)

        for _ in range(slots):
            submit()
        for fut in ac:
            chunk, pl = flying.pop(fut)
            done(chunk, pl, *fut.result())
            bar.update(chunk["stop"] - chunk["start"])
            submit()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _lock(out_dir: Path):
    """An exclusive lock on the folder for the run (``DIR/.collsim.lock``): a second sweep into the same
    folder — two ``--resume`` at once — is refused instead of redoing every pending chunk twice."""
    import fcntl

    fh = open(out_dir / ".collsim.lock", "a")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        fh.close()
        raise OutputError(f"{out_dir}: another collsim sweep is running into this folder; wait for it to end "
                          "(or stop it), then --resume") from None
    return fh


#: more distinct hulls than this in a memory-radiation sweep draws a notice before they are computed
MANY_HULLS = 8


def _count_hulls(pl: Plan, uncached: bool = False) -> int:
    """Distinct hull shapes whose radiation coefficients the sweep needs (each about 20 s the first time
    on a machine; geometrically similar ships share one, :func:`collsim.hydro.strip.shape_path`);
    announced on the ``collsim.hydro`` logger when there are many (a sweep over draught).  ``uncached``:
    count only those not yet computed on this machine, and announce nothing."""
    from .hydro.strip import is_cached, log, shape_path

    seen: dict[tuple, Path] = {}
    for s in pl.scenarios:
        if s.solver.radiation != "memory" or s.solver.hull_coefficients == "interpolated":
            continue                                  # interpolated hulls cost milliseconds
        for ship in (s.striking, s.struck):
            ident = (id(ship), s.environment.water_density)
            if ident not in seen:                     # cases share their unchanged ships
                seen[ident] = shape_path(ship, s.environment.water_density)
    hulls = {p for p in seen.values() if not (uncached and is_cached(p))}
    if uncached:
        return len(hulls)
    if len(hulls) > MANY_HULLS:
        log.warning("the sweep has %d distinct hull shapes with radiation = \"memory\": the strip theory takes "
                    "about 20 s for each one not yet cached (up to %.0f min); geometrically similar ships share "
                    "one (scale breadth, draught, KG and LCG with the length), or sweep hull keys on a coarse "
                    "grid, or use radiation = \"constant\"", len(hulls), len(hulls) * 20 / 60)
    return len(hulls)


def _warn_once(pl: Plan, first_chunk: bool = False):
    """Each preflight warning once for the sweep, with the number of its cases it concerns: messages
    that differ only in the key's value and the numbers after it are one warning (a glancing angle
    met at 172° and at 174°), shown as the first case's.  ``first_chunk``: the plan is a streamed
    sweep's first chunk, which the counts then say."""
    import warnings

    from .model._fields import IdentityMemo
    from .single import CollsimWarning, preflight

    first: dict[str, list] = {}
    memo = IdentityMemo()                                # the ships' part once per set of shared objects
    for scn in pl.scenarios:
        for msg in preflight(scn, memo):
            head, _, rest = msg.partition(":")
            key = head.split(" = ")[0] + ":" + _NUMBER.sub("#", rest)
            if key in first:
                first[key][1] += 1
            else:
                first[key] = [msg, 1]
    of = f"of the first {len(pl.scenarios)} cases" if first_chunk else f"of {len(pl.scenarios)} cases"
    for msg, count in first.values():
        warnings.warn(f"{msg} ({count} {of}; reported once for the sweep)", CollsimWarning, stacklevel=3)


#: a number in a preflight message (its value, a limit derived from it)
_NUMBER = re.compile(r"[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?")


@contextlib.contextmanager
def _kernel_threads(threads: int | None):
    """The local kernel's thread count for the block (``--threads``), restored after it."""
    import numba

    old = numba.get_num_threads()
    if threads:
        numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    try:
        yield
    finally:
        numba.set_num_threads(old)


def _pack(pl: Plan):
    """Pack a plan's cases; a failure names each case by its id and swept values (a streamed chunk's
    cases by their ids in the whole sweep)."""
    swept = [c for c in pl.cases.columns if c not in ("case_id", "scenario_hash")]
    return pack_batch(pl.scenarios, labels=pl.cases.set_index("case_id")[swept])


def _pipelined(chunks, run, write):
    """``write(chunk, *run(chunk))`` for each chunk, a chunk's write (its decoupled estimates and Parquet
    parts) done by a writer thread while ``run`` computes the next one — the kernel releases the GIL.
    At most one write is in flight; a failed write is raised as soon as the chunk computed meanwhile is
    done, before that chunk is written or another is started; an interruption (an exception in
    ``run``) still waits for the write under way, which is atomic."""
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="collsim-writer") as writer:
        pending = None
        for chunk in chunks:
            result = run(chunk)
            if pending is not None:
                pending.result()
            pending = writer.submit(write, chunk, *result)
        if pending is not None:
            pending.result()


def _run_local(out_dir, pl, sweep, m, pending, packed, off, head, threads, bar):
    """The pending chunks on this machine; ``packed`` holds the cases from ``off`` on, the ``head`` (if
    any) the first ones, already under way."""
    def run(chunk):
        s, e = chunk["start"], chunk["stop"]
        parts = []
        if head is not None and s < head.stop:            # the head lies within the first chunk
            parts.append(head.result(bar.update))
            s = head.stop
        if e > s:
            parts.append(run_chunk(*packed.kernel_args(s - off, e - off), on_progress=bar.update))
        return parts[0] if len(parts) == 1 else tuple(np.concatenate(x) for x in zip(*parts))

    with _kernel_threads(threads):
        _pipelined(pending, run,
                   lambda chunk, out, status, path: _write_chunk(out_dir, pl, sweep, m, chunk, out, status, path))


#: a fresh local sweep of at least HEAD_MIN cases runs its first 1/HEAD_SHARE (at most a chunk) while
#: the rest are planned, validated and packed (Python, one core) — the kernel releases the GIL
HEAD_MIN = 64
HEAD_SHARE = 8


class _Head:
    """The kernel on a sweep's first cases, in a thread, while the main thread plans the others: their
    results wait in memory until every case is validated (nothing is written before).  If planning
    fails, the head's kernel is waited for (it cannot be stopped; it is short) and its results dropped."""

    def __init__(self, pl: Plan, packed, threads):
        import threading

        import numba

        threads = threads or numba.get_num_threads()        # the caller's count: a new thread has Numba's default
        self.plan, self.stop = pl, len(pl.cases)
        self._out, self._error = None, None
        self._thread = threading.Thread(target=self._run, args=(packed, threads), name="collsim-head")
        self._thread.start()

    @classmethod
    def start(cls, sweep: Sweep, out_dir: Path, chunk_size: int, threads) -> _Head | None:
        """The head under way, or None: a small sweep, an unusable folder (reported now, before any work),
        or failing first cases (the whole plan then reports every failing case)."""
        n = sweep.n_cases
        if n < HEAD_MIN:
            return None
        _check_new_folder(out_dir)
        try:
            pl = plan(sweep, start=0, stop=min(chunk_size, max(1, n // HEAD_SHARE)))
            if _count_hulls(pl, uncached=True):         # a strip-theory solve (~20 s) would come first
                return None
            packed = _pack(pl)
        except ScenarioError:
            return None
        return cls(pl, packed, threads)

    def _run(self, packed, threads):
        try:
            with _kernel_threads(threads):               # numba's thread count is per thread
                self._out = run_chunk(*packed.kernel_args())
        except BaseException as exc:                     # raised where the results are taken
            self._error = exc

    def wait(self):
        self._thread.join()

    def result(self, on_progress):
        """(out, status, path) of the head's cases, counted on the progress bar when they are taken."""
        self.wait()
        if self._error is not None:
            raise self._error
        on_progress(self.stop)
        return self._out


def _plan_after(sweep: Sweep, head: _Head | None):
    """(plan of every case, plan of the cases from ``off`` on, off): the cases after the head planned;
    when some fail, every case is planned again so that the report counts them all."""
    if head is None:
        pl = plan(sweep)
        return pl, pl, 0
    try:
        rest = plan(sweep, start=head.stop)
    except ScenarioError:
        plan(sweep)                                      # raises the report over the whole sweep
        raise
    whole = Plan(sweep=sweep, cases=pd.concat([head.plan.cases, rest.cases], ignore_index=True),
                 scenarios=head.plan.scenarios + rest.scenarios)
    return whole, rest, head.stop


#: how long to wait for a Dask scheduler given with --scheduler [s]
SCHEDULER_TIMEOUT = 10


def _dask_client(out_dir, workers, scheduler):
    """(client, cluster or None): a local cluster of ``workers`` processes, or the one at ``scheduler``."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ScenarioError("--executor", "the Dask executor needs dask and distributed", "dask",
                            "pip install 'collsim[dask]'") from None
    cluster = None
    if scheduler:
        try:
            client = Client(scheduler, timeout=SCHEDULER_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as exc:
            raise OutputError(f"--scheduler {scheduler}: cannot connect ({str(exc)[:120]}); the folder {out_dir} "
                              "is kept and --resume finishes it") from None
    else:
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    return client, cluster


def _run_dask(out_dir, pl, sweep, m, pending, packed, workers, scheduler, bar):
    from distributed import as_completed

    # compile (or load from the on-disk cache) in the parent before fanning out
    first = pending[0]
    run_chunk(*packed.kernel_args(first["start"], first["start"] + 1), parallel=False)
    client, cluster = _dask_client(out_dir, workers, scheduler)
    try:
        ship_table = client.scatter(packed.ship_table, broadcast=True)
        osc_table = client.scatter(packed.osc_table, broadcast=True)
        mem_table = client.scatter(packed.mem_table, broadcast=True)
        ss_table = client.scatter(packed.ss_table, broadcast=True)
        bow_table = client.scatter(packed.bow_table, broadcast=True)
        futures = {}
        for chunk in pending:
            _, a, b, cases, _, _, _, _ = packed.kernel_args(chunk["start"], chunk["stop"])
            fut = client.submit(_dask_chunk, ship_table, a, b, cases, osc_table, mem_table, ss_table, bow_table,
                                pure=False,
                                retries=3,
                                key=f"collsim-{m['sweep_hash']}-{chunk['index']}-{time.time_ns()}")
            futures[fut] = chunk
        for fut in as_completed(futures):
            chunk = futures[fut]
            out, status, path = fut.result()
            _write_chunk(out_dir, pl, sweep, m, chunk, out, status, path)
            bar.update(chunk["stop"] - chunk["start"])
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def read_results(out_dir: str | Path, partial: bool = False) -> pd.DataFrame:
    """cases ⋈ energy ⋈ penetration on case_id, sorted by case_id (one status column).

    The folder is checked first (:func:`check_folder`): an unfinished or damaged sweep is an
    OutputError that says what is missing, unless ``partial=True``, which reads the intact chunks only
    (``df.attrs["complete"]`` False, ``df.attrs["check"]`` the account)."""
    out_dir = Path(out_dir)
    from .io.schema import attach_units

    chk = check_folder(out_dir)
    if not chk.complete and not partial:
        raise OutputError(f"{out_dir}: the sweep is not complete — {chk.text()}; finish it with "
                          f"'collsim sweep SWEEP --out {out_dir} --resume' (or read_results(DIR, partial=True))")
    chunks = sorted(chk.intact, key=lambda c: c["index"])
    frames = []
    for ds in DATASETS:
        parts = [pd.read_parquet(_part(out_dir, ds, c["index"])) for c in chunks]
        frames.append(pd.concat(parts, ignore_index=True) if parts else
                      _schema_of(out_dir, ds).empty_table().to_pandas())
    df = frames[0]
    for f in frames[1:]:
        df = df.merge(f.drop(columns=["status"]), on="case_id", how="outer", validate="one_to_one")
    df = df.sort_values("case_id", kind="stable").reset_index(drop=True)
    attach_units(df, [_schema_of(out_dir, ds) for ds in DATASETS])
    df.attrs["complete"] = chk.complete
    df.attrs["check"] = chk.text()
    df.attrs["intact_chunks"] = len(chk.intact)
    return df


def _schema_of(out_dir: Path, ds: str):
    import pyarrow as pa
    import pyarrow.parquet as pq

    files = sorted((out_dir / ds).glob("part-*.parquet"))
    for f in files:
        try:
            return pq.read_schema(f)
        except Exception:
            continue
    return pa.schema([])


QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)


def summarize(out_dir: str | Path) -> str:
    """Status counts and the distribution of the main outputs of a sweep folder."""
    out_dir = Path(out_dir)
    df = read_results(out_dir, partial=True)
    m = read_manifest(out_dir)
    done = df.attrs["intact_chunks"]
    lines = [] if df.attrs["complete"] else [f"INCOMPLETE — {df.attrs['check']}; the figures below are of the "
                                             f"intact chunks only ('collsim sweep SWEEP --out {out_dir} --resume' "
                                             "finishes it)"]
    lines += [f"{out_dir}: {len(df)} of {m['n_cases']} cases ({done}/{len(m['chunks'])} chunks), "
             f"method {m['method']}, seed {m['seed']}, sweep {m['sweep_hash']}",
             "status: " + ", ".join(f"{k} {v}" for k, v in df.status.value_counts().items())]
    ok = df[df.status == "ok"]
    left = df.status[df.status != "ok"].value_counts()
    if len(left):
        lines.append(f"the quantiles below are over the {len(ok)} ok cases; left out: "
                     + ", ".join(f"{k} {v}" for k, v in left.items())
                     + " — often the worst cases (a bow_overrun's damage is at least what it records); "
                       "read them with collsim.read_results")
    head = "".join(f"{f'q{int(q * 100):02d}':>11}" for q in QUANTILES)
    lines.append(f"{'(ok cases)':28}{'mean':>11}{head}{'max':>11}")
    for col, unit in (("deformation_energy", "J"), ("plastic_energy", "J"), ("max_penetration", "m"),
                      ("damage_length", "m"), ("max_normal_force", "N")):
        if len(ok):
            v = ok[col]
            qs = "".join(f"{x:11.4g}" for x in v.quantile(list(QUANTILES)))
            lines.append(f"{col + ' [' + unit + ']':28}{v.mean():11.4g}{qs}{v.max():11.4g}")
    for plating in PLATINGS:
        bp = breach_probability(df, plating)
        if bp.cases:
            lines.append(bp.text())
    return "\n".join(lines)
