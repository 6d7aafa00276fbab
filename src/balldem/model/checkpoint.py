"""Exact checkpoints of a :class:`balldem.Model` (what OpenMM calls a checkpoint:
exact, for this balldem on this machine, as opposed to a portable saved state).

Guarantee: a model loaded from a checkpoint continues bit-identically to the
model that wrote it (same thread-chunk count, stored in the file, and the same
balldem format version).  The file is a NumPy ``.npz`` archive holding the state
arrays and a JSON metadata record with ``format`` and ``format_version``.

Writes are atomic: the file is written to a temporary name in the same folder,
flushed to disk and renamed over the target, so a crash while writing leaves the
previous checkpoint intact.  A file of another format version is refused.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from balldem.atomic import atomic_write_bytes
from balldem.errors import RestartError

FORMAT = "balldem-checkpoint"
FORMAT_VERSION = 2  # 2: the state written component by component (issue 8)


def save_checkpoint(model, path, extra=None):
    """Write ``model``'s exact state to ``path``; ``extra`` is JSON-able data of the
    caller's (for example a deck interpreter's own state), returned by :func:`read_checkpoint`.
    A write that fails (a full disk, a folder that cannot be written) raises
    :class:`OSError` naming ``path``, and leaves the previous file at ``path`` as it was
    and no temporary file."""
    arrays, meta = model.state_dict()
    header = {"format": FORMAT, "format_version": FORMAT_VERSION, "model": meta, "extra": extra}
    payload = {f"a_{k}": v for k, v in arrays.items()}
    payload["header"] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    try:
        atomic_write_bytes(path, lambda fh: np.savez(fh, **payload))
    except OSError as exc:  # a full disk, a file size limit, a folder that cannot be written
        if exc.errno is None:
            raise
        # the message names the checkpoint (not its temporary file), and what else was at fault
        detail, other = exc.strerror or str(exc), exc.filename
        if other is not None and str(other) != str(path) and not Path(other).name.startswith(f".{Path(path).name}."):
            detail += f" ({other})"
        raise OSError(exc.errno, detail, str(path)) from exc


def read_checkpoint(path):
    """Return (arrays, model_meta, extra) after checking format and version, and the
    model's state field by field (:func:`balldem.model.serialize.check_state`): any
    file that is not a sound restart file raises :class:`RestartError` naming the
    file and what is wrong with it."""
    path = Path(path)
    if path.is_dir():
        raise RestartError(f"{path}: is a folder, not a restart file")
    if not path.is_file():
        raise RestartError(f"{path}: no such restart file")
    try:
        with np.load(path, allow_pickle=False) as z:
            if not isinstance(z, np.lib.npyio.NpzFile):
                raise ValueError("a single array, not an archive")
            if "header" not in z.files:
                raise ValueError("no header")
            raw = z["header"]
            if raw.dtype != np.uint8 or raw.ndim != 1:
                raise ValueError(f"the header is an array of {raw.dtype} with shape {raw.shape}")
            header = json.loads(bytes(raw).decode())
            arrays = {k[2:]: z[k] for k in z.files if k.startswith("a_")}
    except MemoryError:
        raise RestartError(f"{path}: not a readable balldem restart file (it claims more memory than there is)") \
            from None
    except Exception as exc:  # anything a damaged archive raises: zipfile, numpy's format reader, json, EOF
        kind = "empty file" if _is_empty(path) else f"{type(exc).__name__}: {exc}"
        raise RestartError(f"{path}: not a readable balldem restart file ({kind:.300})") from None
    if not isinstance(header, dict):
        raise RestartError(f"{path}: not a balldem restart file (its header is a {type(header).__name__}, "
                           "not a record)")
    if header.get("format") != FORMAT:
        raise RestartError(f"{path}: not a balldem restart file (format {header.get('format')!r:.80})")
    if header.get("format_version") != FORMAT_VERSION:
        raise RestartError(f"{path}: restart file format version {header.get('format_version')!r:.40} "
                           f"cannot be read by this balldem, which reads version {FORMAT_VERSION}")
    if "model" not in header:
        raise RestartError(f"{path}: damaged restart file (its header has no model state)")
    extra = header.get("extra")
    if extra is not None and not isinstance(extra, dict):
        raise RestartError(f"{path}: damaged restart file (its extra data is a {type(extra).__name__}, "
                           "not a record)")
    from balldem.model.serialize import check_state

    try:
        check_state((arrays, header["model"]))
    except RestartError as exc:
        raise RestartError(f"{path}: damaged restart file: {exc}") from None
    return arrays, header["model"], extra


def _is_empty(path):
    try:
        return path.stat().st_size == 0
    except OSError:
        return False


def load_checkpoint(path, cls):
    """A ``cls`` (a :class:`balldem.Model`) continuing exactly from ``path``."""
    arrays, meta, _ = read_checkpoint(path)
    return cls.from_state_dict((arrays, meta))
