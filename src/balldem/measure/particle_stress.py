"""The stress in each disc (issue 12, point 6; ``docs/measurements.md``, "Fabric and
force chains").

Particle stress (Love 1927 and Weber 1966 applied to one particle; Bagi 1996,
Mech. Mater. 22, 165–177; the particle stress of Peters et al. 2005):

    σ^p_ij = −(1/A_p) Σ_{c ∈ p} (x^c − x^p)_i f^c_j        (compression positive)

over the contacts c of disc p carrying force, x^c the contact point (the middle of
the overlap, as ``model.contacts`` gives it: x₁ + (r₁ − u/2) n), x^p the centre,
f^c the force *on p* (f_n n + f_s t on the second disc of a pair, the opposite on
the first; t = (−n_y, n_x)).  A_p is the disc's own area π r² by default — the
particle stress of Peters et al. (2005), which compares discs with one another —
or any areas given (e.g. Voronoi cells, for a continuum stress; none is computed
here).  Disc–wall contacts count by default (``walls=True``; contact point and
force as ``model.wall_contacts``).  Forces applied at a disc centre (the
stress-controlled boundary's, BALL's applied forces, gravity) have no lever arm
and add nothing.

Because each disc–disc contact enters its two discs with levers that add up to the
branch vector l = x₂ − x₁ and with opposite forces,

    Σ_p A_p σ^p = Σ_c l_i f_j        (the Love–Weber sum, :func:`balldem.measure.stress_sum`),

exactly, whatever the contact point; with walls the disc–wall terms are those of
``stress_sum`` too (lever from the contact point to the centre).

**In a periodic cell** (``Model(..., periodic=True)``) a contact across the cell's
edge joins disc1 to an image of disc2: the branch vector l is the record's
(``lx``, ``ly``), not x₂ − x₁, and the contact point (x, y) lies beside one of the
two centres, not necessarily beside both.  The levers are therefore taken from the
branch vector: disc1's lever is the contact point minus disc1's centre, reduced to
its minimum image through the cell (it is shorter than a radius, the cell at least
six radii across), and disc2's lever is disc1's minus l.  The two levers differ by
exactly l, so the identity above holds in the cell too: the mean of A_p σ^p over
the cell area is the cell stress :func:`balldem.measure.stress_tensor` (``area``
"cell"), and every σ^p is unchanged when the whole assembly is translated through
the cell.

σ^p is symmetric when the disc's moment is balanced (its antisymmetric part is
the moment of the contact forces about the centre over A_p); the principal values
σ₁ ≥ σ₂ (major = most compressive) and the direction of σ₁ are those of the
symmetric part.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from balldem.errors import InputError


@dataclass(frozen=True)
class ParticleStress:
    """Per-disc stresses (by disc number − 1), compression positive (module docstring)."""

    tensor: np.ndarray  # (N, 2, 2) σ^p_ij, i the lever, j the force
    area: np.ndarray  # (N,) A_p
    major: np.ndarray  # (N,) σ₁ of the symmetric part
    minor: np.ndarray  # (N,) σ₂
    direction_deg: np.ndarray  # (N,) direction of σ₁ in [−90, 90); NaN for a disc without contacts
    contacts: np.ndarray  # (N,) contacts of each disc counted

    @property
    def direction(self):
        """(N, 2) unit vectors along σ₁ (NaN for a disc without contacts)."""
        t = np.radians(self.direction_deg)
        return np.stack([np.cos(t), np.sin(t)], 1)

    @property
    def mean_stress(self):
        """(N,) ½(σ₁ + σ₂)."""
        return 0.5 * (self.major + self.minor)

    @property
    def deviator(self):
        """(N,) ½(σ₁ − σ₂)."""
        return 0.5 * (self.major - self.minor)


def _principal(s):
    """σ₁ ≥ σ₂ and the direction of σ₁ (degrees, [−90, 90)) of each symmetric part."""
    a, b, d = s[:, 0, 0], 0.5 * (s[:, 0, 1] + s[:, 1, 0]), s[:, 1, 1]
    m, r = 0.5 * (a + d), np.hypot(0.5 * (a - d), b)
    theta = 0.5 * np.degrees(np.arctan2(2.0 * b, a - d))
    theta = (theta + 90.0) % 180.0 - 90.0
    return m + r, m - r, theta


def minimum_image(vx, vy, h):
    """The vectors (vx, vy) reduced to their images nearest zero through the cell of
    matrix ``h`` (2×2, columns the cell vectors): v − h·round(h⁻¹ v).  Exact for
    any vector shorter than half the smallest width between the cell's opposite
    sides (any shape of cell)."""
    h = np.asarray(h, float)
    vx, vy = np.asarray(vx, float), np.asarray(vy, float)
    inv = np.linalg.inv(h)
    k1 = np.rint(inv[0, 0] * vx + inv[0, 1] * vy)
    k2 = np.rint(inv[1, 0] * vx + inv[1, 1] * vy)
    return vx - h[0, 0] * k1 - h[0, 1] * k2, vy - h[1, 0] * k1 - h[1, 1] * k2


def model_cell(model):
    """The cell matrix h of a periodic ``model`` (a copy), None for a bounded one."""
    if not getattr(model, "periodic", False):
        return None
    return np.array(model.cell.h, float)


def periodic_result(result):
    """True for the result of a test in a periodic cell: marked ``periodic``, with a
    ``cell`` matrix, or holding a periodic ``model`` (a PeriodicResult)."""
    return bool(getattr(result, "periodic", False) or getattr(result, "cell", None) is not None
                or getattr(getattr(result, "model", None), "periodic", False))

def contact_segments(model, contacts=None):
    """Where the contact lines of a model are drawn: (start (C, 2), end (C, 2),
    crossing (C,) bool) for the rows of ``contacts`` (default ``model.contacts``).

    From disc1's centre to disc1 + l, l the branch vector (``lx``, ``ly``): in a
    bounded model, and for a contact inside a periodic cell, that is disc2's centre;
    for a contact across the cell's edge (``crossing``) it is the image of disc2 that
    touches disc1 (:mod:`balldem.io.vtk` draws them so)."""
    d = model.discs
    c = model.contacts if contacts is None else contacts
    i, j = c["disc1"].astype(np.int64) - 1, c["disc2"].astype(np.int64) - 1
    start = np.c_[d["x"][i], d["y"][i]]
    h = model_cell(model)
    if h is None:
        return start, np.c_[d["x"][j], d["y"][j]], np.zeros(c.shape[0], bool)
    end = start + np.c_[c["lx"], c["ly"]]
    gap = np.c_[d["x"][j], d["y"][j]] - end  # 0 or a lattice vector h·k
    k = np.rint(gap @ np.linalg.inv(h).T)
    return start, end, np.any(k != 0, axis=1)


def particle_stress_from_arrays(x, y, radius, pairs, fn, fs=None, *, contact_points=None, wall_contacts=None,
                                area=None, branch=None, cell=None):
    """Per-disc stresses from arrays (module docstring).

    Parameters
    ----------
    x, y, radius : (N,) arrays
        Centres and radii, by disc number − 1.
    pairs : (C, 2) array
        Disc numbers (1-based) of the disc–disc contacts.
    fn, fs : (C,) arrays
        Normal and shear force on the second disc along n (from the first centre
        to the second) and t = (−n_y, n_x); ``fs`` default 0 (a snapshot of a
        biaxial test keeps only normal forces).
    contact_points : (C, 2) array, optional
        Default the middle of the overlap on the line of centres,
        x₁ + (r₁ − u/2) n, u = r₁ + r₂ − d, d the centre distance.
    wall_contacts : tuple, optional
        (disc, cx, cy, nx, ny, fn, fs): disc numbers, contact points, normals from
        the wall to the disc and the forces on the disc along n and t.
    area : (N,) or None
        A_p; default π r².
    branch : (C, 2) array, optional
        The branch vectors l from the first disc's centre to the second's (in a
        periodic cell to the image of the second that touches the first,
        ``model.contacts["lx"], ["ly"]``); default x₂ − x₁.  When given, n = l/‖l‖,
        the default contact point is x₁ + (r₁ − u/2) n with u = r₁ + r₂ − ‖l‖, and
        the second disc's lever is the first's minus l (module docstring).
    cell : (2, 2) array, optional
        The cell matrix h of a periodic cell: the first disc's lever (contact point
        minus its centre) is reduced to its minimum image (:func:`minimum_image`),
        so that a contact point given beside either disc, or a centre a little
        outside the cell, gives the same levers.  Needs ``branch``.
    """
    x, y, radius = (np.asarray(v, float).ravel() for v in (x, y, radius))
    n = x.size
    if not (y.size == n and radius.size == n):
        raise InputError("x, y and radius must have one value per disc")
    pairs = np.asarray(pairs, np.int64).reshape(-1, 2)
    fn = np.asarray(fn, float).ravel()
    fs = np.zeros_like(fn) if fs is None else np.asarray(fs, float).ravel()
    if not (fn.shape == fs.shape == (pairs.shape[0],)):
        raise InputError(f"fn and fs must have one value per contact pair ({pairs.shape[0]})")
    if pairs.size and (pairs.min() < 1 or pairs.max() > n):
        raise InputError(f"contact pairs must name discs 1 to {n}")
    area = math.pi * radius ** 2 if area is None else np.asarray(area, float).ravel()
    if area.shape != (n,) or not np.all(area > 0):
        raise InputError(f"area must be {n} positive values (one per disc)")
    s = np.zeros((n, 2, 2))
    count = np.zeros(n, np.int64)
    i, j = pairs[:, 0] - 1, pairs[:, 1] - 1
    if cell is not None and branch is None:
        raise InputError("cell needs branch: in a periodic cell the branch vectors (model.contacts['lx'], "
                         "['ly']) are not the differences of the centres")
    if branch is not None:
        _periodic_pair_terms(x, y, radius, i, j, fn, fs, contact_points, branch, cell, s, count)
    elif i.size:
        dx, dy = x[j] - x[i], y[j] - y[i]
        d = np.hypot(dx, dy)
        if np.any(d == 0):
            raise InputError("two discs of a contact have the same centre")
        ex, ey = dx / d, dy / d
        if contact_points is None:
            a = radius[i] - 0.5 * (radius[i] + radius[j] - d)
            cx, cy = x[i] + a * ex, y[i] + a * ey
        else:
            cp = np.asarray(contact_points, float).reshape(-1, 2)
            if cp.shape[0] != i.size:
                raise InputError(f"contact_points must be ({i.size}, 2)")
            cx, cy = cp[:, 0], cp[:, 1]
        fx, fy = fn * ex - fs * ey, fn * ey + fs * ex  # the force on disc j
        for p, sign in ((i, -1.0), (j, 1.0)):  # −(x^c − x^p) ⊗ f_on_p, f_on_i = −f
            lx, ly = x[p] - cx, y[p] - cy
            for a_, b_, v in ((0, 0, lx * fx), (0, 1, lx * fy), (1, 0, ly * fx), (1, 1, ly * fy)):
                np.add.at(s[:, a_, b_], p, sign * v)
            np.add.at(count, p, 1)
    if wall_contacts is not None:
        wd, wx, wy, wnx, wny, wfn, wfs = (np.asarray(v).ravel() for v in wall_contacts)
        k = wd.astype(np.int64) - 1
        if k.size and (k.min() < 0 or k.max() >= n):
            raise InputError(f"wall contacts must name discs 1 to {n}")
        wfn, wfs, wnx, wny = (v.astype(float) for v in (wfn, wfs, wnx, wny))
        fx, fy = wfn * wnx - wfs * wny, wfn * wny + wfs * wnx  # on the disc
        lx, ly = x[k] - wx.astype(float), y[k] - wy.astype(float)
        for a_, b_, v in ((0, 0, lx * fx), (0, 1, lx * fy), (1, 0, ly * fx), (1, 1, ly * fy)):
            np.add.at(s[:, a_, b_], k, v)
        np.add.at(count, k, 1)
    s /= area[:, None, None]
    major, minor, theta = _principal(s)
    theta = np.where(count > 0, theta, np.nan)
    return ParticleStress(s, area, major, minor, theta, count)


def _periodic_pair_terms(x, y, radius, i, j, fn, fs, contact_points, branch, cell, s, count):
    """Add the disc–disc terms with levers from the branch vectors (module docstring,
    periodic cell) to ``s`` and ``count``."""
    b = np.asarray(branch, float).reshape(-1, 2)
    if b.shape[0] != i.size:
        raise InputError(f"branch must be ({i.size}, 2), one branch vector per contact pair")
    if i.size == 0:
        return
    bx, by = b[:, 0], b[:, 1]
    d = np.hypot(bx, by)
    if np.any(d == 0):
        raise InputError("a branch vector of a contact is zero (its two discs have the same centre)")
    ex, ey = bx / d, by / d
    if contact_points is None:
        a = radius[i] - 0.5 * (radius[i] + radius[j] - d)
        v1x, v1y = a * ex, a * ey
    else:
        cp = np.asarray(contact_points, float).reshape(-1, 2)
        if cp.shape[0] != i.size:
            raise InputError(f"contact_points must be ({i.size}, 2)")
        v1x, v1y = cp[:, 0] - x[i], cp[:, 1] - y[i]
    if cell is not None:
        h = np.asarray(cell, float)
        if h.shape != (2, 2) or not abs(np.linalg.det(h)) > 0:
            raise InputError(f"cell must be a 2×2 cell matrix with a positive area, got {cell!r}")
        v1x, v1y = minimum_image(v1x, v1y, h)
    fx, fy = fn * ex - fs * ey, fn * ey + fs * ex  # the force on disc j
    # −(x^c − x^p) ⊗ f_on_p: disc i has lever v1 and force −f, disc j lever v1 − l and force f
    for p, lx, ly, sign in ((i, -v1x, -v1y, -1.0), (j, bx - v1x, by - v1y, 1.0)):
        for a_, b_, v in ((0, 0, lx * fx), (0, 1, lx * fy), (1, 0, ly * fx), (1, 1, ly * fy)):
            np.add.at(s[:, a_, b_], p, sign * v)
        np.add.at(count, p, 1)


def particle_stress(model, *, walls=True, area=None):
    """The stress σ^p of every disc of ``model`` from the contacts carrying force
    (module docstring): ``walls`` counts the disc–wall contacts (default True);
    ``area`` the discs' areas (default π r²).  In a periodic cell the levers come
    from the branch vectors (``lx``, ``ly``) and the cell (module docstring), so the
    result is the same wherever the assembly lies in the cell.  Returns
    :class:`ParticleStress`."""
    d = model.discs
    c = model.contacts
    c = c[c["fn"] > 0]
    wall = None
    if walls:
        w = model.wall_contacts
        w = w[w["fn"] > 0]
        wall = (w["disc"], w["x"], w["y"], w["nx"], w["ny"], w["fn"], w["fs"])
    h = model_cell(model)
    periodic = {} if h is None else {"branch": np.c_[c["lx"], c["ly"]], "cell": h}
    return particle_stress_from_arrays(d["x"], d["y"], d["radius"], np.c_[c["disc1"], c["disc2"]], c["fn"], c["fs"],
                                       contact_points=np.c_[c["x"], c["y"]], wall_contacts=wall, area=area,
                                       **periodic)
