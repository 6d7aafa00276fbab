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


def _ratio(c, d, weight=None):
    if c.size == 0:
        return math.nan
    w = np.ones(c.size) if weight is None else weight
    i, j = c["disc1"] - 1, c["disc2"] - 1
    lx, ly = d["x"][j] - d["x"][i], d["y"][j] - d["y"][i]
    fx = c["fn"] * c["nx"] - c["fs"] * c["ny"]
    fy = c["fn"] * c["ny"] + c["fs"] * c["nx"]
    sxx, syy = float(np.sum(w * lx * fx)), float(np.sum(w * ly * fy))
    return syy / sxx if sxx != 0.0 else math.nan


def stress_ratio_applied(model, convention="W+D"):
    """Platen stress over the applied cell stress (the thesis's stress ratio)."""
    sx = float(model.boundary.stress[0])
    if not sx > 0:
        raise InputError(f"the applied cell stress is {sx}; the applied stress ratio needs a positive one")
    return B.platen_stress(model, convention) / sx


def stress_ratio_contacts(model):
    """Σ l_y f_y / Σ l_x f_x over every disc–disc contact (see the module docstring)."""
    return _ratio(model.contacts, model.discs)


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


def stress_ratio_interior(model, depth=None):
    """The ratio of the interior discs' particle stresses (:func:`interior_discs`): each
    contact weighted by half the number of its discs that are interior (Σ over discs of
    ½ Σ over their contacts, the particle-stress average; Bagi 1996), so that the
    patch's edge does not bias the orientations counted."""
    if not B.has_boundary_box(model):
        raise InputError("the interior stress ratio needs a stress-controlled boundary (its sides define the interior)")
    inner = interior_discs(model, depth).astype(float)
    c = model.contacts
    return _ratio(c, model.discs, 0.5 * (inner[c["disc1"] - 1] + inner[c["disc2"] - 1]))
