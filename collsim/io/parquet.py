"""Atomic Parquet writing and reading.

A file is written to a temporary name in the target folder and moved into place with
``os.replace`` (atomic on POSIX), so a reader never sees a half-written table and an interrupted
run leaves no partial result under a final name.
"""
from __future__ import annotations

from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from .._atomic import FolderError, write_atomic
from ..errors import OutputError


def write_table_atomic(table: pa.Table, path: str | Path) -> Path:
    """Write ``table`` to ``path`` (zstd Parquet) atomically (:func:`collsim._atomic.write_atomic`)."""
    try:
        return write_atomic(path, lambda tmp: pq.write_table(table, tmp, compression="zstd"))
    except FolderError as exc:
        raise OutputError(f"{Path(path).parent}: cannot write results there: {exc.strerror or exc}") from None


def read_metadata(path: str | Path) -> dict:
    import json

    md = pq.read_schema(path).metadata or {}
    return json.loads(md.get(b"collsim", b"{}"))
