"""Pinned results (issue 8): what the code computed before the package was reshaped.

Each case runs one thing end to end on one thread and returns a dict of arrays:
the final discs, contacts and walls (user-facing views, by disc number) and the
records it wrote.  ``python -m tests.regression.pinned --write`` stores them in
``tests/regression/pins/<case>.npz``; ``test_pinned.py`` reruns every case and
asserts bit-identical arrays.  A deliberate change of a number regenerates the
file in the commit that explains it.
"""

from __future__ import annotations

import csv
import hashlib
import io
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
PINS = Path(__file__).resolve().parent / "pins"
DECKS = ("validation_18_discs", "biaxial_124_discs", "biaxial_124_discs_8_3")
DISC_FIELDS = ("x", "y", "rotation", "vx", "vy", "spin", "fx", "fy", "moment", "radius")
CONTACT_FIELDS = ("disc1", "disc2", "fn", "fs")
WALL_FIELDS = ("xc", "yc", "angle_deg", "vx", "vy", "fx", "fy", "moment")


def model_arrays(m, prefix=""):
    out = {}
    d, c, w = m.discs, m.contacts, m.walls
    for f in DISC_FIELDS:
        out[f"{prefix}disc_{f}"] = np.asarray(d[f])
    for f in CONTACT_FIELDS:
        out[f"{prefix}contact_{f}"] = np.asarray(c[f])
    for f in WALL_FIELDS:
        out[f"{prefix}wall_{f}"] = np.asarray(w[f])
    out[f"{prefix}cycles"] = np.array([m.cycles])
    out[f"{prefix}time"] = np.array([m.time])
    return out


def digest(key, a, every=97):
    """A long array as its SHA-256 (bit-identity of the whole) and every
    ``every``-th row (so that a difference can be seen), to keep the pins small."""
    a = np.ascontiguousarray(a)
    return {f"{key}_sha256": np.array([hashlib.sha256(a.tobytes()).hexdigest()]),
            f"{key}_shape": np.array(a.shape), f"{key}_rows": a[::every]}


def csv_arrays(path, prefix):
    """Every column of a CSV as an array of strings (the exact text written)."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    return {f"{prefix}{name}": np.array([r[k] for r in body], dtype="U40") for k, name in enumerate(header)}


def deck_case(name):
    from balldem.deck import run_deck

    with tempfile.TemporaryDirectory() as tmp:
        run = run_deck(ROOT / "examples" / f"{name}.ball", out=Path(tmp) / "run", threads=1, progress=False)
        out = model_arrays(run.model)
        for table in ("record", "summary", "contacts", "history"):
            p = Path(tmp) / "run" / f"{table}.csv"
            if p.is_file():
                out.update(csv_arrays(p, f"{table}_csv_"))
    return out


def chapter8_case(test_id):
    from balldem.experiments import chapter8 as c8
    from balldem.experiments.biaxial import biaxial

    (test,) = c8.select(c8.chapter8_series(), [test_id])
    r = biaxial(test.parameters)
    out = model_arrays(r.model)
    for name in r.record.dtype.names:
        out[f"record_{name}"] = r.record[name]
        out.update(digest(f"full_record_{name}", r.full_record[name]))
    out["horizontal_pairs"] = r.horizontal_pairs
    out.update(digest("horizontal_gap", r.horizontal_gap))
    for k in sorted(r.consolidation):
        out[f"consolidation_{k}"] = np.asarray(r.consolidation[k])
    return out


def cases():
    from balldem.experiments.chapter8 import QUICK

    c = {f"deck_{name}": (lambda name=name: deck_case(name)) for name in DECKS}
    c.update({f"chapter8_{t}": (lambda t=t: chapter8_case(t)) for t in QUICK})
    return c


def write(names=None):
    PINS.mkdir(exist_ok=True)
    for name, make in cases().items():
        if names and name not in names:
            continue
        data = make()
        buf = io.BytesIO()
        np.savez_compressed(buf, **data)
        (PINS / f"{name}.npz").write_bytes(buf.getvalue())
        print(f"{name}: {len(data)} arrays, {len(buf.getvalue()) / 1024:.0f} kB")


if __name__ == "__main__":
    if "--write" not in sys.argv:
        sys.exit("usage: python -m tests.regression.pinned --write [CASE ...]")
    write([a for a in sys.argv[1:] if a != "--write"])
