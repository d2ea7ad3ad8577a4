"""Atomic Parquet writing and reading.

A file is written to a temporary name in the target folder and moved into place with
``os.replace`` (atomic on POSIX), so a reader never sees a half-written table and an interrupted
run leaves no partial result under a final name.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from ..errors import OutputError


def write_table_atomic(table: pa.Table, path: str | Path) -> Path:
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        raise OutputError(f"{path.parent}: cannot write results there: {exc.strerror or exc}") from None
    os.close(fd)
    try:
        pq.write_table(table, tmp, compression="zstd")
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return path


def read_metadata(path: str | Path) -> dict:
    import json

    md = pq.read_schema(path).metadata or {}
    return json.loads(md.get(b"collsim", b"{}"))
