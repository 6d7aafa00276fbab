"""Random placement of polydisperse discs without overlap (issue 12, point 4).

:func:`random_placement` draws radii from a :mod:`~balldem.generate.distributions`
distribution, sorts them largest first and places each at uniformly random
centres until one overlaps nothing (random sequential addition, RSA: Feder 1980,
J. Theor. Biol. 87, 237; largest first as PFC's and YADE's generators do, since a
large disc finds no room late), the disc lying wholly inside the box — or, in a
periodic cell, anywhere in the cell, crossing its sides, its overlaps tested
against every periodic image (:func:`place_periodic`).  The hot
loop is :func:`balldem.kernels.placement2d.place_discs` (numba, a cell grid: O(1)
per try for a bounded radius ratio); the random numbers are those of one NumPy
generator seeded with ``seed`` (PCG64), radii first, then two per try, so the
same arguments give the same assembly bit for bit.

RSA has a limit: monodisperse discs jam at a solid fraction of about 0.547
(Hinrichsen, Feder & Jøssang 1986, J. Stat. Phys. 44, 793), polydisperse ones,
largest first, somewhat higher; well before that the tries per disc grow fast.
Place loosely (0.3–0.5) and compact (:mod:`balldem.generate.compaction`) to reach
dense states.  When the target cannot be reached in ``max_tries`` tries of one
disc the placement stops and :class:`PlacementShortfall` says how many were placed
(or, with ``allow_shortfall=True``, a warning says it and the discs placed are
kept).

BALL's AUTO (:meth:`balldem.Model.auto_discs`) stays as BALL had it: one radius,
a total number of tries.
"""

from __future__ import annotations

import math
import numbers
import warnings
from dataclasses import dataclass

import numpy as np

from balldem.errors import InputError
from balldem.generate.distributions import RadiusDistribution
from balldem.kernels.placement2d import (
    DONE, FAILED, min_gap, min_gap_periodic, periodic_bins, periodic_insert, place_discs, place_discs_periodic,
)

#: uniforms drawn per call of the kernel (two per try)
RANDOM_BLOCK = 1 << 16
#: radii drawn per block when the count follows from a solid fraction
RADIUS_BLOCK = 1024


class PlacementShortfall(InputError):
    """The placement could not reach its target: ``placed`` discs of ``requested``
    found room (solid fraction ``solid_fraction`` of ``target_solid_fraction``);
    disc ``placed + 1`` (radius ``radius``, largest first) found none in
    ``max_tries`` tries.  Nothing was created in the model."""

    def __init__(self, message, *, placed, requested, solid_fraction, target_solid_fraction, radius, max_tries):
        super().__init__(message, argument="max_tries", reason=message)
        self.placed = placed
        self.requested = requested
        self.solid_fraction = solid_fraction
        self.target_solid_fraction = target_solid_fraction
        self.radius = radius
        self.max_tries = max_tries


class PlacementShortfallWarning(UserWarning):
    """A placement with ``allow_shortfall=True`` placed fewer discs than asked."""


@dataclass(frozen=True)
class Placement:
    """What :func:`random_placement` placed: centres ``x``, ``y`` and radii ``r``
    (largest first, the order of placement), the box, ``requested`` discs, the
    ``solid_fraction`` Σπr²/area of the discs placed (the box's area, or the
    cell's), ``tries`` in all, ``numbers`` (the model's disc numbers, or None for a
    box), and ``cell``: the periodic cell's matrix h when the discs were placed
    through its images (``box`` is then the rectangle around the cell), else None."""

    x: np.ndarray
    y: np.ndarray
    r: np.ndarray
    box: tuple
    requested: int
    tries: int
    numbers: np.ndarray | None = None
    cell: np.ndarray | None = None

    @property
    def n(self):
        return int(self.r.size)

    @property
    def area(self):
        """The area the solid fraction is over: det h of the cell, or the box's."""
        if self.cell is not None:
            return float(abs(np.linalg.det(self.cell)))
        x0, y0, x1, y1 = self.box
        return (x1 - x0) * (y1 - y0)

    @property
    def solid_fraction(self):
        return float(math.pi * np.sum(self.r * self.r) / self.area)

    @property
    def complete(self):
        return self.n == self.requested


def _box(box, name="box"):
    try:
        x0, y0, x1, y1 = (float(v) for v in box)
    except (TypeError, ValueError):
        raise InputError(argument=name, reason=f"must be (x0, y0, x1, y1), got {box!r}") from None
    if not all(math.isfinite(v) for v in (x0, y0, x1, y1)) or not (x1 > x0 and y1 > y0):
        raise InputError(argument=name, reason=f"must be a rectangle (x0, y0, x1, y1) with x1 > x0 and y1 > y0, "
                         f"got {box!r}")
    return x0, y0, x1, y1


def _rng(seed):
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise InputError(argument="seed", reason=f"must be a non-negative integer or a numpy.random.Generator, "
                         f"got {seed!r}")
    return np.random.default_rng(int(seed))


def draw_radii(distribution, rng, n=None, area=None):
    """Radii from ``distribution``: ``n`` of them, or (``area``) as many as make the
    total disc area Σπr² reach ``area`` (blocks of :data:`RADIUS_BLOCK` drawn until
    it does, cut at the first disc that reaches it)."""
    if n is not None:
        return distribution.sample(n, rng)
    out = []
    total = 0.0
    while True:
        block = distribution.sample(RADIUS_BLOCK, rng)
        cum = total + np.cumsum(math.pi * block * block)
        k = int(np.searchsorted(cum, area, side="left"))
        if k < block.size:
            out.append(block[:k + 1])
            return np.concatenate(out)
        out.append(block)
        total = float(cum[-1])


def place(radii, box, rng, max_tries, obstacles=None):
    """Place ``radii`` (in the order given) in ``box`` without overlap, each taking
    at most ``max_tries`` tries; ``obstacles`` (x, y, r arrays) are discs already
    there.  Returns (x, y, placed, tries): the centres of the first ``placed``
    radii (all, unless one found no room) and the tries made."""
    x0, y0, x1, y1 = box
    radii = np.ascontiguousarray(radii, float)
    ox, oy, orr = (np.zeros(0), np.zeros(0), np.zeros(0)) if obstacles is None else (
        np.asarray(v, float) for v in obstacles)
    near = (ox + orr > x0) & (ox - orr < x1) & (oy + orr > y0) & (oy - orr < y1)
    ox, oy, orr = ox[near], oy[near], orr[near]
    m, nob = radii.size, ox.size
    rmax = max(float(radii.max()) if m else 0.0, float(orr.max()) if nob else 0.0)
    if m == 0:
        return np.zeros(0), np.zeros(0), 0, 0
    cell = 2.0 * rmax
    ncx = max(1, int((x1 - x0) / cell) + 1)
    ncy = max(1, int((y1 - y0) / cell) + 1)
    cap = m + nob
    px, py, pr = np.zeros(cap), np.zeros(cap), np.zeros(cap)
    px[:nob], py[:nob], pr[:nob] = ox, oy, orr
    head = -np.ones(ncx * ncy, np.int64)
    nxt = -np.ones(cap, np.int64)
    from balldem.kernels.placement2d import grid_insert

    for j in range(nob):  # obstacles: few, once
        grid_insert(j, px[j], py[j], head, nxt, x0, y0, cell, ncx, ncy)
    k, t, count, total = 0, 0, nob, 0
    while True:
        rand = rng.random(RANDOM_BLOCK)
        k, t, count, used, status = place_discs(k, t, count, radii, rand, x0, y0, x1, y1, max_tries, px, py, pr,
                                                head, nxt, x0, y0, cell, ncx, ncy)
        total += used // 2
        if status == DONE or status == FAILED:
            break
    return px[nob:nob + k].copy(), py[nob:nob + k].copy(), k, total


def _cell(h, name="target"):
    """A periodic cell's matrix h (2 × 2, columns the cell vectors), checked."""
    try:
        h = np.array(h, float)
    except (TypeError, ValueError):
        raise InputError(argument=name, reason=f"must be a 2 × 2 cell matrix, got {h!r}"[:300]) from None
    if h.shape != (2, 2) or not np.isfinite(h).all() or not abs(float(np.linalg.det(h))) > 0:
        raise InputError(argument=name, reason=f"must be a 2 × 2 cell matrix with a positive area (its columns the "
                         f"cell vectors), got {h.tolist()!r}"[:300])
    return h


def cell_box(h):
    """The rectangle (x0, y0, x1, y1) around the parallelogram of the cell h."""
    corners = h @ np.array([[0.0, 1.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]])
    return (float(corners[0].min()), float(corners[1].min()), float(corners[0].max()), float(corners[1].max()))


def image_obstacles(obstacles, h, box=None):
    """The discs ``obstacles`` (x, y, r) with their images through the periodic cell
    h (the 3 × 3 copies shifted by h·k, k ∈ {−1, 0, 1}²), as arrays: what a disc
    placed in ``box`` inside the cell must avoid.  The copies that reach nowhere near
    the box are left out by :func:`place`."""
    ox, oy, orr = (np.asarray(v, float) for v in obstacles)
    s = np.linalg.solve(h, np.vstack([ox, oy])) if ox.size else np.zeros((2, 0))
    s -= np.floor(s)  # wrapped into the cell: the copies below reach every image that can touch it
    xs, ys, rs = [], [], []
    for k2 in (-1.0, 0.0, 1.0):
        for k1 in (-1.0, 0.0, 1.0):
            xs.append(h[0, 0] * (s[0] + k1) + h[0, 1] * (s[1] + k2))
            ys.append(h[1, 0] * (s[0] + k1) + h[1, 1] * (s[1] + k2))
            rs.append(orr)
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(rs)


def place_periodic(radii, h, rng, max_tries, obstacles=None):
    """Place ``radii`` (in the order given) in the periodic cell h without overlap
    through its images (:func:`balldem.kernels.placement2d.place_discs_periodic`):
    fractional centres uniform in [0, 1)², a disc may cross the cell's sides;
    ``obstacles`` (x, y, r arrays) are discs already there (wrapped into the cell).
    Returns (x, y, placed, tries) as :func:`place`, the centres x = h·s inside the
    parallelogram."""
    radii = np.ascontiguousarray(radii, float)
    ox, oy, orr = (np.zeros(0), np.zeros(0), np.zeros(0)) if obstacles is None else (
        np.asarray(v, float) for v in obstacles)
    m, nob = radii.size, ox.size
    if m == 0:
        return np.zeros(0), np.zeros(0), 0, 0
    rmax = max(float(radii.max()), float(orr.max()) if nob else 0.0)
    h00, h01, h10, h11 = float(h[0, 0]), float(h[0, 1]), float(h[1, 0]), float(h[1, 1])
    n1, n2 = periodic_bins(h00, h01, h10, h11, 2.0 * rmax)
    if n1 < 1 or n2 < 1:
        raise InputError(argument="distribution", reason=f"has discs up to radius {rmax:g}, wider than the periodic "
                         f"cell {h.tolist()!r} across (a disc would overlap its own image)")
    cap = m + nob
    ps1, ps2, pr = np.zeros(cap), np.zeros(cap), np.zeros(cap)
    if nob:
        s = np.linalg.solve(h, np.vstack([ox, oy]))
        s -= np.floor(s)
        ps1[:nob], ps2[:nob] = np.minimum(s[0], np.nextafter(1.0, 0.0)), np.minimum(s[1], np.nextafter(1.0, 0.0))
        pr[:nob] = orr
    head = -np.ones(n1 * n2, np.int64)
    nxt = -np.ones(cap, np.int64)
    for j in range(nob):
        periodic_insert(j, ps1[j], ps2[j], head, nxt, n1, n2)
    k, t, count, total = 0, 0, nob, 0
    while True:
        rand = rng.random(RANDOM_BLOCK)
        k, t, count, used, status = place_discs_periodic(k, t, count, radii, rand, max_tries, ps1, ps2, pr, head,
                                                         nxt, n1, n2, h00, h01, h10, h11)
        total += used // 2
        if status == DONE or status == FAILED:
            break
    s1, s2 = ps1[nob:nob + k], ps2[nob:nob + k]
    return h00 * s1 + h01 * s2, h10 * s1 + h11 * s2, k, total


def _inside_cell(box, h):
    """Whether the rectangle ``box`` lies inside the parallelogram of the cell h."""
    x0, y0, x1, y1 = box
    s = np.linalg.solve(h, np.array([[x0, x1, x0, x1], [y0, y0, y1, y1]]))
    eps = 1e-12
    return bool((s >= -eps).all() and (s <= 1.0 + eps).all())


def _into_working_space(model, x, y, h):
    """The images of the centres (x, y) inside the model's working space, where a
    centre of a deformed cell lies outside it (``create_discs`` creates discs
    only there); raises InputError when a centre has no image inside."""
    W, H = model.width, model.height
    x, y = x.copy(), y.copy()
    out = (x < 0) | (x > W) | (y < 0) | (y > H)
    for k2 in (0.0, -1.0, 1.0):
        for k1 in (0.0, -1.0, 1.0):
            if not out.any():
                return x, y
            xi = x + h[0, 0] * k1 + h[0, 1] * k2
            yi = y + h[1, 0] * k1 + h[1, 1] * k2
            ok = out & (xi >= 0) & (xi <= W) & (yi >= 0) & (yi <= H)
            x[ok], y[ok] = xi[ok], yi[ok]
            out &= ~ok
    if out.any():
        k = int(np.argmax(out))
        raise InputError(argument="target", reason=f"is a periodic cell deformed past its working space "
                         f"0 ≤ x ≤ {W:g}, 0 ≤ y ≤ {H:g}: the centre ({x[k]:.6g}, {y[k]:.6g}) has no image in it, "
                         "and discs are created only there; place the discs before the cell deforms")
    return x, y


def random_placement(target, distribution, n=None, solid_fraction=None, *, seed=0, type=1, box=None,
                     max_tries=10_000, allow_shortfall=False):
    """Place polydisperse discs without overlap in a rectangle or a periodic cell,
    largest first.

    Parameters
    ----------
    target : balldem.Model, (x0, y0, x1, y1) or a 2 × 2 cell matrix
        A model (the discs are created in it with :meth:`~balldem.Model.create_discs`
        and given their radii and masses with :meth:`~balldem.Model.set_radii`,
        avoiding the discs it has); a box (only the arrays are returned); or the
        matrix h of a periodic cell (its columns the cell vectors; arrays only,
        placed through the images as in a periodic model).
    distribution : RadiusDistribution
        Where the radii come from (:mod:`balldem.generate.distributions`).
    n, solid_fraction : int or float
        Exactly one: the number of discs, or the solid fraction Σπr²/A of the box or
        cell they are to reach (radii are drawn until their area reaches it).
    seed : int or numpy.random.Generator
        Seeds NumPy's PCG64; the same seed gives the same discs bit for bit.
    type : int
        Model only: the discs' type.  It must have a density and no discs yet; its
        radius is set to the smallest radius placed.  A later ``set_type`` of its
        radius gives every disc of the type that one radius again.
    box : (x0, y0, x1, y1), optional
        Model only: the rectangle the discs lie wholly inside.  Default: the working
        space, or in a periodic model the whole cell, through its images (below).
        In a periodic model a box must lie inside the cell; the discs it has and
        their images are avoided.
    max_tries : int
        Tries of one disc before the placement gives up (default 10 000).
    allow_shortfall : bool
        False (default): a placement that cannot place every disc raises
        :class:`PlacementShortfall` (creating nothing); True: it warns
        (:class:`PlacementShortfallWarning`) and keeps the discs placed.

    Returns
    -------
    Placement
        Centres, radii (largest first), the solid fraction reached, the tries, for
        a model the new discs' ``numbers``, and for a periodic cell its ``cell``.

    Notes
    -----
    In a periodic model with no box (and for a cell matrix target) the centres are
    uniform over the cell, whatever its shape (fractional coordinates s uniform in
    [0, 1)², x = h·s), a disc may cross the cell's sides, and overlaps are tested
    against every periodic image (:func:`balldem.kernels.placement2d.place_discs_periodic`),
    so the assembly has no gaps along the sides and a solid fraction over the cell's
    area det h.  A centre of a cell deformed past the working space is created at
    an image inside it.
    """
    from balldem.model.model import Model

    model = target if isinstance(target, Model) else None
    cell = None  # the matrix h when the placement is periodic (through the images)
    if model is None:
        if box is not None:
            raise InputError(argument="box", reason="is for a model target; for a box target pass the box as "
                             f"target, got target {target!r} and box {box!r}"[:300])
        if np.shape(target) == (2, 2):
            cell = _cell(target)
            box = cell_box(cell)
        else:
            box = _box(target, "target")
    elif model.periodic and box is None:
        cell = model.cell_matrix
        box = cell_box(cell)
    else:
        box = _box((0.0, 0.0, model.width, model.height) if box is None else box)
        if model.periodic:
            if not _inside_cell(box, model.cell_matrix):
                raise InputError(argument="box", reason=f"must lie inside the periodic cell {model.cell_matrix.tolist()!r} "
                                 f"(its discs would overlap images of others), got {box!r}")
        elif box[0] < 0 or box[1] < 0 or box[2] > model.width or box[3] > model.height:
            raise InputError(argument="box", reason=f"must lie in the working space 0 ≤ x ≤ {model.width}, "
                             f"0 ≤ y ≤ {model.height}, got {box!r}")
    if not isinstance(distribution, RadiusDistribution):
        raise InputError(argument="distribution", reason=f"must be a radius distribution of "
                         f"balldem.generate.distributions (UniformRadius, UniformArea, LogNormal, Grading), "
                         f"got {distribution!r}")
    if (n is None) == (solid_fraction is None):
        raise InputError(argument="n", reason=f"or solid_fraction: give exactly one, got n={n!r} and "
                         f"solid_fraction={solid_fraction!r}")
    if n is not None and (isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 0):
        raise InputError(argument="n", reason=f"must be a non-negative integer, got {n!r}")
    if solid_fraction is not None:
        if isinstance(solid_fraction, bool) or not isinstance(solid_fraction, numbers.Real) or \
                not 0.0 < float(solid_fraction) < 1.0:
            raise InputError(argument="solid_fraction", reason=f"must be a number between 0 and 1, got "
                             f"{solid_fraction!r}")
    if isinstance(max_tries, bool) or not isinstance(max_tries, numbers.Integral) or max_tries < 1:
        raise InputError(argument="max_tries", reason=f"must be a positive integer, got {max_tries!r}")
    x0, y0, x1, y1 = box
    if cell is not None:
        n1, n2 = periodic_bins(cell[0, 0], cell[0, 1], cell[1, 0], cell[1, 1], 2.0 * distribution.rmax)
        if n1 < 1 or n2 < 1:
            raise InputError(argument="distribution", reason=f"has discs up to radius {distribution.rmax:g}, wider "
                             f"than the periodic cell {cell.tolist()!r} across (a disc would overlap its own image)")
        area = float(abs(np.linalg.det(cell)))
    else:
        if 2.0 * distribution.rmax > min(x1 - x0, y1 - y0):
            raise InputError(argument="distribution", reason=f"has discs up to radius {distribution.rmax:g}, which "
                             f"do not fit in the box {box!r}")
        area = (x1 - x0) * (y1 - y0)
    if model is not None:
        types = model.types
        types.require(type, "density", what="disc")  # raises, naming the type and what it lacks
        d = model.state.discs
        if d.n and (d.type_number[:d.n] == int(type)).any():
            raise InputError(argument="type", reason=f"must be a type without discs (its radius becomes the "
                             f"smallest radius placed), got type {type!r}, which has "
                             f"{int((d.type_number[:d.n] == int(type)).sum())} discs")
    rng = _rng(seed)
    radii = draw_radii(distribution, rng, n=n, area=None if solid_fraction is None else float(solid_fraction) * area)
    radii = radii[np.argsort(-radii, kind="stable")]
    if model is not None:
        obstacles = (model.state.discs.x, model.state.discs.y, model.state.discs.radius)
        if model.periodic and cell is None and model.n:
            obstacles = image_obstacles(obstacles, model.cell_matrix, box)
        if model.max_discs is not None:
            model.state.discs.check_room(radii.size)
    else:
        obstacles = None
    if cell is not None:
        x, y, placed, tries = place_periodic(radii, cell, rng, int(max_tries), obstacles)
    else:
        x, y, placed, tries = place(radii, box, rng, int(max_tries), obstacles)
    if placed < radii.size:
        phi = math.pi * float(np.sum(radii[:placed] ** 2)) / area
        target_phi = math.pi * float(np.sum(radii ** 2)) / area
        msg = (f"random placement stopped: disc {placed + 1} of {radii.size} (radius {radii[placed]:.6g}, largest "
               f"first) found no room in {max_tries} tries; {placed} discs placed, solid fraction {phi:.4f} of "
               f"the {target_phi:.4f} asked for. Random sequential placement jams near 0.55 (monodisperse "
               f"discs): place fewer (a lower solid_fraction) and compact with balldem.generate.expand_radii, "
               f"or raise max_tries")
        if not allow_shortfall:
            raise PlacementShortfall(msg, placed=placed, requested=int(radii.size), solid_fraction=phi,
                                     target_solid_fraction=target_phi, radius=float(radii[placed]),
                                     max_tries=int(max_tries))
        warnings.warn(msg, PlacementShortfallWarning, stacklevel=2)
    r = radii[:placed].copy()
    numbers_ = None
    if model is not None and placed:
        cx, cy = (x, y) if cell is None else _into_working_space(model, x, y, cell)
        model.set_type(type, radius=float(r.min()))
        numbers_ = model.create_discs(cx, cy, type)
        model.set_radii(numbers_, r)
    return Placement(x, y, r, box, int(radii.size), int(tries), numbers_, cell)


def set_radii(model, discs, radii):
    """Give discs ``discs`` (numbers) the radii ``radii`` and the masses of their
    type's density: :meth:`balldem.Model.set_radii` (kept here for the scripts that
    call it from :mod:`balldem.generate`)."""
    model.set_radii(discs, radii)


def check_no_overlap(x, y, r, tolerance=0.0, cell=None):
    """The smallest gap between the discs (x, y, r) and the pair, (gap, i, j), from a
    cell grid (:func:`balldem.kernels.placement2d.min_gap`); gap < −tolerance is an
    overlap.  With ``cell`` (a periodic cell's matrix h) the gaps are by the minimum
    image through the cell (:func:`balldem.kernels.placement2d.min_gap_periodic`)."""
    x, y, r = (np.ascontiguousarray(v, float) for v in (x, y, r))
    if x.size < 2:
        return math.inf, -1, -1
    if cell is not None:
        h = _cell(cell, "cell")
        s = np.linalg.solve(h, np.vstack([x, y]))
        s -= np.floor(s)
        s = np.minimum(s, np.nextafter(1.0, 0.0))
        n1, n2 = periodic_bins(h[0, 0], h[0, 1], h[1, 0], h[1, 1], 2.0 * float(r.max()))
        if n1 < 1 or n2 < 1:
            raise InputError(argument="r", reason=f"has discs up to radius {float(r.max()):g}, wider than the "
                             f"periodic cell {h.tolist()!r} across")
        gap, i, j = min_gap_periodic(np.ascontiguousarray(s[0]), np.ascontiguousarray(s[1]), r, n1, n2,
                                     h[0, 0], h[0, 1], h[1, 0], h[1, 1])
        return float(gap), int(i), int(j)
    gap, i, j = min_gap(x, y, r, 2.0 * float(r.max()))
    return float(gap), int(i), int(j)
