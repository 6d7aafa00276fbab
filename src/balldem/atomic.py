"""Atomic file writes: nothing written before is lost if a write is interrupted."""

from __future__ import annotations

import os
import signal
import tempfile
import threading
from pathlib import Path

#: temporary files of atomic writes in progress (what :func:`abort_process` removes)
IN_PROGRESS: set[str] = set()
_STOP_SIGNALS = {signal.SIGINT, signal.SIGTERM}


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
    # the temporary file is created and registered with SIGINT and SIGTERM held back,
    # so that an abort (abort_process) always knows every temporary file there is
    main = threading.current_thread() is threading.main_thread()
    held = signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS) if main else None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        IN_PROGRESS.add(tmp)
    finally:
        if held is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, held)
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
    finally:
        IN_PROGRESS.discard(tmp)
    return path


def abort_process(signum, message=""):
    """End the process at once, as the signal ``signum`` would with its default action
    (a shell then reports 128 + signum), after removing the temporary files of atomic
    writes in progress (the files they would have replaced are untouched) and writing
    ``message`` to stderr.  Safe in a signal handler: it raises no Python exception,
    which a handler must not do while numba's compiled code calls back into Python
    (the exception would come out as a SystemError traceback), and it only makes
    system calls."""
    for tmp in list(IN_PROGRESS):
        try:
            os.unlink(tmp)
        except OSError:
            pass
    if message:
        try:
            os.write(2, message.encode("utf-8", "replace"))
        except OSError:
            pass
    try:
        signal.signal(signum, signal.SIG_DFL)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signum})
        os.kill(os.getpid(), signum)
    finally:
        os._exit(128 + signum)


def atomic_write_bytes(path, write):
    """Call ``write(fileobj)`` on a temporary file in the target's folder, flush it to
    disk, then rename it over ``path`` (see :func:`atomic_write_path`)."""

    def write_tmp(tmp):
        with open(tmp, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())

    return atomic_write_path(path, write_tmp)
