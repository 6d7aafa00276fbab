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
import zipfile
from pathlib import Path

import numpy as np

from balldem.atomic import atomic_write_bytes
from balldem.errors import RestartError

FORMAT = "balldem-checkpoint"
FORMAT_VERSION = 2  # 2: the state written component by component (issue 8)


def save_checkpoint(model, path, extra=None):
    """Write ``model``'s exact state to ``path``; ``extra`` is JSON-able data of the
    caller's (for example a deck interpreter's own state), returned by :func:`read_checkpoint`."""
    arrays, meta = model.state_dict()
    header = {"format": FORMAT, "format_version": FORMAT_VERSION, "model": meta, "extra": extra}
    payload = {f"a_{k}": v for k, v in arrays.items()}
    payload["header"] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    atomic_write_bytes(path, lambda fh: np.savez(fh, **payload))


def read_checkpoint(path):
    """Return (arrays, model_meta, extra) after checking format and version."""
    path = Path(path)
    if not path.is_file():
        raise RestartError(f"{path}: no such restart file")
    try:
        with np.load(path, allow_pickle=False) as z:
            header = json.loads(bytes(z["header"]).decode())
            arrays = {k[2:]: z[k] for k in z.files if k.startswith("a_")}
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, json.JSONDecodeError) as exc:
        raise RestartError(f"{path}: not a readable balldem restart file ({exc})") from None
    if header.get("format") != FORMAT:
        raise RestartError(f"{path}: not a balldem restart file (format {header.get('format')!r})")
    if header.get("format_version") != FORMAT_VERSION:
        raise RestartError(f"{path}: restart file format version {header.get('format_version')} "
                           f"cannot be read by this balldem, which reads version {FORMAT_VERSION}")
    return arrays, header["model"], header.get("extra")


def load_checkpoint(path, cls):
    """A ``cls`` (a :class:`balldem.Model`) continuing exactly from ``path``."""
    arrays, meta, _ = read_checkpoint(path)
    return cls.from_state_dict((arrays, meta))
