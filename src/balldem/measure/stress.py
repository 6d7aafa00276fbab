"""The average stress tensor of an assembly (thesis eq. 4.13; Love 1927, Weber 1966).

    σ_ij = (1/A) Σ_c l_i f_j        (unit thickness, compression positive)

over the contacts c carrying force (disc–disc: l the branch vector from one centre
to the other, f the contact force on the second disc; disc–wall: l from the
disc centre to the contact point), A the area the sum is divided by.  The area is
a convention a user must see, so it is an argument:

``"boundary"``
    W·H of the stress-controlled boundary (:func:`balldem.measure.boundary.packing_dimensions`,
    thesis 7.3.3): with it the applied stress is recovered exactly in equilibrium.
``"bounding_box"``
    the box around the discs' outer edges.
``"cell"``
    the area det h of the periodic cell (:mod:`balldem.model.cell`).
``"auto"`` (default)
    ``"cell"`` in a periodic model; ``"boundary"`` when the model has one
    (horizontally constrained discs and vertically constrained discs or platens);
    else ``"bounding_box"``.
a number
    that area.

``region`` restricts the sum to the contacts whose contact point lies inside a
:class:`Region`, and divides by the region's area (a PFC-style measurement
circle or rectangle); ``area`` is then ignored.
"""

from __future__ import annotations

import math
import numpy as np

from balldem.errors import BoundaryCollapsedError, InputError
from balldem.measure.region import Region

AREA_CONVENTIONS = ("auto", "boundary", "bounding_box", "cell")


def stress_sum(model):
    """Σ_c l_i f_j over every contact carrying force (2×2, force × length), from the
    stored forces (:func:`balldem.kernels.measure2d.contact_stress_sum`)."""
    from balldem.measure.contacts import contact_stress_and_counts

    return contact_stress_and_counts(model)[0]


def bounding_area(model):
    """Area of the box around the discs' outer edges."""
    d = model.state.discs
    if d.n == 0:
        raise InputError("there are no discs, so there is no bounding box")
    x, y, r = d.x, d.y, d.radius
    return float(((x + r).max() - (x - r).min()) * ((y + r).max() - (y - r).min()))


def stress_area(model, area="auto"):
    """The area A of eq. 4.13 for the convention ``area`` (see the module docstring)."""
    from balldem.measure.boundary import has_boundary_box, packing_dimensions

    if isinstance(area, str):
        if area not in AREA_CONVENTIONS:
            raise InputError(f"area must be a number or one of {', '.join(AREA_CONVENTIONS)}, got {area!r}")
        if area == "auto":
            area = "cell" if model.periodic else ("boundary" if has_boundary_box(model) else "bounding_box")
        if area == "cell":
            if not model.periodic:
                raise InputError("area 'cell' needs a periodic model (Model(..., periodic=True))")
            return model.cell.area
        if area == "bounding_box":
            return bounding_area(model)
        w, h = packing_dimensions(model)
        if not (w > 0 and h > 0):
            raise BoundaryCollapsedError(
                f"the stress-controlled boundary has collapsed at cycle {model.cycles}: width {w:.6g}, "
                f"height {h:.6g} between opposite sides; the sample has failed")
        return w * h
    try:
        a = float(area)
    except (TypeError, ValueError):
        raise InputError(f"area must be a number or one of {', '.join(AREA_CONVENTIONS)}, got {area!r}") from None
    if not (math.isfinite(a) and a > 0):
        raise InputError(f"area must be positive, got {area!r}")
    return a


def stress_tensor(model, area="auto", region=None):
    """The average stress tensor σ_ij (eq. 4.13) as a 2×2 array, compression positive;
    see the module docstring for ``area`` and ``region``."""
    if region is None:
        return stress_sum(model) / stress_area(model, area)
    if not isinstance(region, Region):
        raise InputError(f"region must be a balldem.measure.Region, got {type(region).__name__}")
    # the same sums as the compiled balldem.kernels.measure2d.contact_stress_sum, from
    # the public views: f = fn n + fs t (t = (−n_y, n_x)) on disc2 with l = x2 − x1;
    # for a wall contact f on the disc with l from the contact point to the centre
    s = np.zeros((2, 2))
    d = model.discs
    c = model.contacts
    if c.size and model.periodic:
        # every periodic copy of a contact point inside the region counts (a region may cross the cell's sides)
        times = region.count_inside(c["x"], c["y"], model.cell.h).astype(float)
        s += _branch_force_sum(times * c["lx"], times * c["ly"], c["nx"], c["ny"], c["fn"], c["fs"])
    elif c.size:
        inside = region.contains(c["x"], c["y"])
        lx, ly = c["lx"][inside], c["ly"][inside]
        s += _branch_force_sum(lx, ly, c["nx"][inside], c["ny"][inside], c["fn"][inside], c["fs"][inside])
    w = model.wall_contacts
    if w.size:
        inside = region.contains(w["x"], w["y"])
        i = w["disc"][inside] - 1
        lx, ly = d["x"][i] - w["x"][inside], d["y"][i] - w["y"][inside]
        s += _branch_force_sum(lx, ly, w["nx"][inside], w["ny"][inside], w["fn"][inside], w["fs"][inside])
    return s / region.area


def _branch_force_sum(lx, ly, nx, ny, fn, fs):
    fx, fy = fn * nx - fs * ny, fn * ny + fs * nx
    return np.array([[np.sum(lx * fx), np.sum(lx * fy)], [np.sum(ly * fx), np.sum(ly * fy)]])
