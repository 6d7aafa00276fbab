"""Atomic file writes: nothing written before is lost if a write is interrupted."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def atomic_write_bytes(path, write):
    """Call ``write(fileobj)`` on a temporary file in the target's folder, flush it
    to disk, then rename it over ``path``; on any failure the temporary file is
    removed and the previous file at ``path`` is untouched."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
