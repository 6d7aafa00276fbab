"""The arguments of a periodic cell's mixed control, checked once for the disc cell
(:mod:`balldem.model.cell`) and the sphere cell (:mod:`balldem.spheres.cell`)."""

from __future__ import annotations

import math
import numbers
from typing import NamedTuple

import numpy as np

from balldem.errors import InputError


class CellControl(NamedTuple):
    held: np.ndarray  # (components,) bool: the component holds a stress (else its strain rate is prescribed)
    target: np.ndarray  # (components,) the stress held or the strain rate, compression positive
    gain: float
    max_strain_rate: float | None
    tolerance: float
    window: int
    stress_scale: float | None


def real(name, value, *, positive=False, nonnegative=False):
    """A finite real number named ``name`` (InputError naming it otherwise)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise InputError(argument=name, reason=f"must be a real number, got {value!r}")
    value = float(value)
    if positive and not value > 0:
        raise InputError(argument=name, reason=f"must be positive, got {value!r}")
    if nonnegative and value < 0:
        raise InputError(argument=name, reason=f"must not be negative, got {value!r}")
    return value


def check_control(components, stress=None, strain_rate=None, gain=0.5, max_strain_rate=None, tolerance=1e-3,
                  window=100, stress_scale=None) -> CellControl:
    """Check ``set_cell_control``'s arguments for the cell components ``components``
    (e.g. ("xx", "yy", "xy")): ``stress`` and ``strain_rate`` map components to
    numbers, a component in at most one of them; the gain in (0, 1); a positive
    cap, tolerance and whole window; a stress scale where every held stress is 0."""
    stress = {} if stress is None else stress
    strain_rate = {} if strain_rate is None else strain_rate
    for arg, given in (("stress", stress), ("strain_rate", strain_rate)):
        if not isinstance(given, dict):
            raise InputError(argument=arg, reason=f"must map components {', '.join(components)} to numbers, "
                             f"got {given!r}")
        for key in given:
            if key not in components:
                raise InputError(argument=arg, reason=f"has component {key!r}; expected one of "
                                 f"{', '.join(components)}")
    both = set(stress) & set(strain_rate)
    if both:
        raise InputError(argument="stress", reason=f"component {sorted(both)[0]} is given both a stress and a "
                         "strain rate; a component holds one or the other")
    held = np.zeros(len(components), bool)
    target = np.zeros(len(components))
    for c, name in enumerate(components):
        if name in stress:
            held[c] = True
            target[c] = real(f"stress[{name!r}]", stress[name])
        elif name in strain_rate:
            target[c] = real(f"strain_rate[{name!r}]", strain_rate[name])
    gain = real("gain", gain, positive=True)
    if not gain < 1.0:
        raise InputError(argument="gain", reason=f"must be below 1 (a fraction of the error removed per step), "
                         f"got {gain!r}")
    cap = None if max_strain_rate is None else real("max_strain_rate", max_strain_rate, positive=True)
    tol = real("tolerance", tolerance, positive=True)
    if isinstance(window, bool) or not isinstance(window, numbers.Integral) or window < 1:
        raise InputError(argument="window", reason=f"must be a positive whole number of cycles, got {window!r}")
    scale = None if stress_scale is None else real("stress_scale", stress_scale, positive=True)
    if scale is None and held.any() and not np.abs(target[held]).max() > 0:
        raise InputError(argument="stress_scale", reason="is needed when every held stress is 0 (the "
                         "tolerance is a fraction of it)")
    return CellControl(held, target, gain, cap, tol, int(window), scale)
