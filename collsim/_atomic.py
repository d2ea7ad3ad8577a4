"""The one atomic file write: every output file (Parquet parts and tables, the sweep manifest, figures,
cached hull coefficients) goes through :func:`write_atomic`.

The content is written to a temporary name in the target folder and moved into place with
``os.replace`` (atomic on POSIX): a reader never sees a half-written file, an interrupted write leaves
no partial file under the final name and no temporary file behind, and the file gets the mode the
user's umask gives (``mkstemp`` alone would leave it readable by its owner only).
"""
from __future__ import annotations

import contextlib
import functools
import os
import tempfile
from pathlib import Path
from typing import Callable

from .errors import OutputError


class FolderError(OutputError):
    """The target folder cannot be created or written to (read-only, full, …): a one-line error for
    the CLI, an OSError for callers that handle those."""

    def __str__(self) -> str:
        return f"{self.filename}: cannot write there: {self.strerror}"


@functools.cache
def _umask() -> int:
    """The process's umask, read once when first needed (os.umask can only be read by setting it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_atomic(path: str | Path, write: Callable[[str], None], suffix: str = ".tmp") -> Path:
    """Create ``path`` by calling ``write(temporary_path)``, then move the result into place."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix, dir=path.parent)
    except OSError as exc:
        raise FolderError(exc.errno, exc.strerror or str(exc), str(path.parent)) from None
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError) and not isinstance(exc, OutputError) and exc.errno is not None:
            raise FolderError(exc.errno, exc.strerror or str(exc), str(path.parent)) from None   # disk full, …
        raise
    return path
