"""Atomic file writes: nothing written before is lost if a write is interrupted."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_path(path, write_tmp, *, sync=False):
    """Call ``write_tmp(tmp_path)`` to write a temporary file beside ``path`` (for
    writers that take a file name), then rename it over ``path``; on any failure the
    temporary file is removed and the previous file at ``path`` is untouched.
    ``sync``: flush the file to disk before the rename (checkpoints)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        # mkstemp makes 0600; give the file the mode an ordinary open would (0666 less the umask)
        os.chmod(tmp, 0o666 & ~_umask())
        write_tmp(tmp)
        if sync:
            with open(tmp, "rb") as fh:
                os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    return path


def atomic_write_bytes(path, write):
    """Call ``write(fileobj)`` on a temporary file in the target's folder, flush it to
    disk, then rename it over ``path`` (see :func:`atomic_write_path`)."""

    def write_tmp(tmp):
        with open(tmp, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())

    return atomic_write_path(path, write_tmp)
