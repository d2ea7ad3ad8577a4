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
    """Write ``table`` to ``path`` (zstd Parquet) atomically (:func:`collsim._atomic.write_atomic`).

    Dictionary encoding only for the text columns (the status, the labels): a column of distinct
    floats gains nothing from a dictionary, and trying one made the tip-path lists 2.5× slower to
    write and 20 % larger (a 512-case penetration part: 10.9 → 4.3 ms, 682 → 550 kB)."""
    text = [f.name for f in table.schema if pa.types.is_string(f.type) or pa.types.is_large_string(f.type)]
    try:
        return write_atomic(path, lambda tmp: pq.write_table(table, tmp, compression="zstd", use_dictionary=text))
    except FolderError as exc:
        raise OutputError(f"{Path(path).parent}: cannot write results there: {exc.strerror or exc}") from None


def read_metadata(path: str | Path) -> dict:
    import json

    md = pq.read_schema(path).metadata or {}
    return json.loads(md.get(b"collsim", b"{}"))
