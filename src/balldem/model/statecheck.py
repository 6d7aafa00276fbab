"""Field-by-field checks of a saved model state (a restart file, a :meth:`Model.state_dict`).

Every check failure is a :class:`~balldem.errors.RestartError` whose message names the
field and says what was expected and what was found, so that a damaged or forged
restart file is refused with a message instead of loading a model that crashes (or,
worse, runs) later.  Each component checks its own part in its ``from_state``
(:mod:`balldem.model.serialize` calls them); the helpers here are what they share.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from balldem.errors import RestartError


def fail(field, message):
    raise RestartError(f"restart state: {field} {message}")


def mapping(value, field):
    if not isinstance(value, dict):
        fail(field, f"must be a mapping, got {type(value).__name__}")
    return value


def get(meta, key, field):
    """``meta[key]``, or a RestartError naming ``field.key`` when it is missing."""
    mapping(meta, field)
    if key not in meta:
        fail(f"{field}.{key}" if field else key, "is missing")
    return meta[key]


def integer(value, field, minimum=None, maximum=None):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        fail(field, f"must be an integer, got {value!r:.80}")
    value = int(value)
    if minimum is not None and value < minimum:
        fail(field, f"must be at least {minimum}, got {value}")
    if maximum is not None and value > maximum:
        fail(field, f"must be at most {maximum}, got {value}")
    return value


def real(value, field, *, positive=False, nonnegative=False, optional=False):
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        fail(field, f"must be a real number{' or null' if optional else ''}, got {value!r:.80}")
    value = float(value)
    if not math.isfinite(value):
        fail(field, f"must be finite, got {value!r}")
    if positive and not value > 0.0:
        fail(field, f"must be positive, got {value!r}")
    if nonnegative and value < 0.0:
        fail(field, f"must not be negative, got {value!r}")
    return value


def boolean(value, field):
    if not isinstance(value, bool):
        fail(field, f"must be true or false, got {value!r:.80}")
    return value


def sequence(value, field, length=None):
    if not isinstance(value, (list, tuple)):
        fail(field, f"must be a list, got {type(value).__name__}")
    if length is not None and len(value) != length:
        fail(field, f"must have {length} entries, got {len(value)}")
    return list(value)


def array(arrays, key, dtype, shape, *, finite=True):
    """``arrays[key]`` checked: an ndarray of exactly ``dtype`` and ``shape`` (entries
    ``None`` match any length), all finite for a float array."""
    mapping(arrays, "arrays")
    if key not in arrays:
        fail(key, "is missing")
    a = arrays[key]
    if not isinstance(a, np.ndarray):
        fail(key, f"must be an array, got {type(a).__name__}")
    if a.dtype != np.dtype(dtype):
        fail(key, f"must be an array of {np.dtype(dtype)}, got {a.dtype}")
    if a.ndim != len(shape) or any(s is not None and a.shape[k] != s for k, s in enumerate(shape)):
        want = "(" + ", ".join("any" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
        fail(key, f"has shape {a.shape}, expected {want}")
    if finite and a.dtype.kind == "f" and a.size and not np.isfinite(a).all():
        k = int(np.argmin(np.isfinite(a).ravel()))
        fail(key, f"holds a non-finite value ({a.ravel()[k]!r} at flat index {k})")
    return a


def in_range(a, key, low, high):
    """Every entry of an integer array in low ≤ a < high."""
    if a.size:
        lo, hi = int(a.min()), int(a.max())
        if lo < low or hi >= high:
            bad = lo if lo < low else hi
            fail(key, f"holds the index {bad}, outside {low} … {high - 1}" if high > low else
                 f"holds the index {bad}, but there is nothing to index")
    return a


def positive(a, key, what="must be positive"):
    if a.size and not (a > 0).all():
        k = int(np.argmin(a > 0))
        fail(key, f"{what}, got {a[k]!r} at entry {k}")


def nonnegative(a, key):
    if a.size and not (a >= 0).all():
        k = int(np.argmin(a >= 0))
        fail(key, f"must not be negative, got {a[k]!r} at entry {k}")


def permutation(a, key):
    """``a`` holds every integer 0 … len(a) − 1 once."""
    n = a.shape[0]
    in_range(a, key, 0, n)
    if n and not (np.bincount(a, minlength=n) == 1).all():
        fail(key, f"must be a permutation of 0 … {n - 1} (each disc number once)")
