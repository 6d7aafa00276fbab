"""Stress ratios that say what they are (issue 10; thesis 8.1, 8.1.2).

The thesis defines the stress ratio as "the stress on the plattens divided by the
constant stress applied to the stress controlled boundaries" (ch. 8).  A run can
also be read from the inside, through the contact forces:

``stress_ratio_applied``
    σ_y (platen stress, :func:`balldem.measure.boundary.platen_stress`) over the
    applied cell stress σ_x (the target of the stress-controlled boundary).
``stress_ratio_measured``
    the same σ_y over the measured σ_xx (eq. 4.13 over the boundary area).
``stress_ratio_contacts``
    Σ l_y f_y / Σ l_x f_x over the disc–disc contacts of the whole sample (the
    Love–Weber σ_yy/σ_xx of the discs, walls and boundary forces excluded; the area
    cancels).  For the ideal lattice at failure it is tan²θ of the deformed contact
    angle (§ 8.1.2, 8.35).
``stress_ratio_interior``
    the same for the discs at least ``depth`` (default two mean diameters) inside
    the sample, away from the boundary's own disturbance: the particle-stress
    average, each contact weighted by half the number of its interior discs.
"""

from __future__ import annotations

import math

import numpy as np

from balldem.errors import InputError
from balldem.measure import boundary as B


def contact_sums(model, weight=None):
    """(Σ l_x f_x, Σ l_y f_y, the same weighted) over the disc–disc contacts carrying
    force, each weighted by ½(w_i + w_j) with ``weight`` one per disc (by number − 1);
    the compiled sums the per-cycle history takes too
    (:func:`balldem.kernels.measure2d.pair_stress_sum`), so that the two records agree."""
    from balldem.kernels.measure2d import pair_stress_sum

    model.ensure_lists()
    d = model.state.discs
    p = model.state.contacts.pairs()
    w = np.zeros(0) if weight is None else np.ascontiguousarray(np.asarray(weight, float)[d.order[:d.n]])
    s = np.zeros((2, 2))
    _, wxx, wyy = pair_stress_sum(d.n, d.D, p.start, p.pj, p.image, model.cell.h, p.fs, p.fn, w, s)
    return s[0, 0], s[1, 1], wxx, wyy


def ratio_from(sum_xx, sum_yy):
    """Σ l_y f_y / Σ l_x f_x (NaN where the denominator is 0); arrays or numbers."""
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.divide(sum_yy, sum_xx)
    return float(r) if np.ndim(r) == 0 else r


def stress_ratio_applied(model, convention="W+D"):
    """Platen stress (width ``convention``, :func:`balldem.measure.boundary.platen_width`)
    over the applied cell stress (the thesis's stress ratio)."""
    sx = float(model.boundary.stress[0])
    if not sx > 0:
        raise InputError(f"the applied cell stress is {sx}; the applied stress ratio needs a positive one")
    return B.platen_stress(model, convention) / sx


def stress_ratio_contacts(model):
    """Σ l_y f_y / Σ l_x f_x over every disc–disc contact (see the module docstring)."""
    sxx, syy, _, _ = contact_sums(model)
    return ratio_from(sxx, syy)


def interior_discs(model, depth=None):
    """Mask (by disc number − 1) of the discs at least ``depth`` (default two mean
    diameters) inside the sample: from the side centre lines of the stress-controlled
    boundary and from its bottom and top (or the platens)."""
    d = model.discs
    D = 2.0 * float(d["radius"].mean())
    depth = 2.0 * D if depth is None else float(depth)
    b = model.boundary
    s = model.state.discs
    x_left = float(np.mean(s.x[b.horizontal][s.x[b.horizontal] < s.x[b.horizontal].mean()]))
    x_right = float(np.mean(s.x[b.horizontal][s.x[b.horizontal] >= s.x[b.horizontal].mean()]))
    if B.platen_walls(model) is not None:
        w = model.walls
        bot, top = B.platen_walls(model)
        y_bottom, y_top = float(w["yc"][bot]) + 0.5 * D, float(w["yc"][top]) - 0.5 * D
    else:
        yv = s.y[b.vertical]
        y_bottom, y_top = float(yv[yv < yv.mean()].mean()), float(yv[yv >= yv.mean()].mean())
    return ((d["x"] - x_left >= depth) & (x_right - d["x"] >= depth) & (d["y"] - y_bottom >= depth)
            & (y_top - d["y"] >= depth))


def stress_ratio_interior(model, depth=None, interior=None):
    """The ratio of the interior discs' particle stresses (:func:`interior_discs`): each
    contact weighted by half the number of its discs that are interior (Σ over discs of
    ½ Σ over their contacts, the particle-stress average; Bagi 1996), so that the
    patch's edge does not bias the orientations counted.  ``interior``: a mask of
    the discs to use instead (by number − 1), e.g. those interior at the start of a
    test, followed as they move."""
    if interior is None:
        if not B.has_boundary_box(model):
            raise InputError("the interior stress ratio needs a stress-controlled boundary (its sides define the "
                             "interior)")
        interior = interior_discs(model, depth)
    _, _, wxx, wyy = contact_sums(model, np.asarray(interior, float))
    return ratio_from(wxx, wyy)
