"""Measurement regions (PFC's measurement circles, and rectangles): what lies inside.

* :class:`Region` — a circle or an axis-aligned rectangle;
* :func:`porosity` — 1 − (area of the discs inside) / (region area), the disc areas
  clipped to the region exactly (circle–circle lens; circle–rectangle by the
  closed-form integral of the chord, ∫√(r² − u²) du = ½(u√(r² − u²) + r² asin(u/r)));
* :func:`region_coordination` — contacts per disc for the discs whose centre lies
  inside (PFC's convention for the coordination number in a measurement circle);
* the stress in a region is :func:`balldem.measure.stress_tensor` with ``region=``.

**In a periodic cell** a region sees the periodic images of the discs: a region
across the cell's side holds the parts of discs from the other side, and a region
larger than the cell holds some discs more than once (every image inside counts).
:meth:`Region.count_inside` with ``cell=h`` counts the images of points inside
(what a contact-point sum in a region weights its contacts by), :func:`porosity`
clips every image of every disc, and :func:`region_coordination` averages over the
disc images whose centres lie inside.  The results are unchanged when the whole
assembly is translated through the cell (with the region kept where it is).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from balldem.errors import InputError


@dataclass(frozen=True)
class Region:
    """A measurement region: a circle (``radius``) or an axis-aligned rectangle
    (``width``, ``height``) centred at (``x``, ``y``)."""

    x: float
    y: float
    radius: float | None = None
    width: float | None = None
    height: float | None = None

    def __post_init__(self):
        circle = self.radius is not None
        rect = self.width is not None or self.height is not None
        if circle == rect:
            raise InputError("a Region is a circle (radius=...) or a rectangle (width=..., height=...), not both or neither")
        for name in ("x", "y", "radius", "width", "height"):
            v = getattr(self, name)
            if v is not None and not math.isfinite(v):
                raise InputError(f"Region {name} must be a finite number, got {v!r}")
            if name not in ("x", "y") and v is not None and not v > 0:
                raise InputError(f"Region {name} must be a positive number, got {v!r}")
        if rect and (self.width is None or self.height is None):
            raise InputError("a rectangular Region needs both width and height")

    @property
    def area(self) -> float:
        return math.pi * self.radius ** 2 if self.radius is not None else self.width * self.height

    def contains(self, x, y):
        x, y = np.asarray(x, float), np.asarray(y, float)
        if self.radius is not None:
            return (x - self.x) ** 2 + (y - self.y) ** 2 <= self.radius ** 2
        return (np.abs(x - self.x) <= 0.5 * self.width) & (np.abs(y - self.y) <= 0.5 * self.height)

    @property
    def reach(self) -> float:
        """The radius of the circle about (x, y) that holds the region."""
        return self.radius if self.radius is not None else 0.5 * math.hypot(self.width, self.height)

    def image_offsets(self, h, margin=0.0):
        """(K, 2) lattice vectors h·k (k integer) of the images, about the minimum
        image, that can lie within ``margin`` of the region in a periodic cell of
        matrix ``h`` (:meth:`count_inside`)."""
        h = np.asarray(h, float)
        det = abs(float(np.linalg.det(h)))
        if not det > 0:
            raise InputError(f"the cell matrix must have a positive area, got {h.tolist()!r}")
        widths = det / np.hypot(h[0, ::-1], h[1, ::-1])  # between the sides along a₂, then a₁
        reach = self.reach + float(margin)
        k1, k2 = (int(math.ceil(reach / w)) + 1 for w in widths)
        a, b = np.meshgrid(np.arange(-k1, k1 + 1), np.arange(-k2, k2 + 1), indexing="ij")
        k = np.stack([a.ravel(), b.ravel()], 1).astype(float)
        return k @ h.T

    def _images(self, x, y, h, margin=0.0):
        """The images of points (x, y) near the region through the cell ``h``: the
        minimum image of each point about the region's centre, then every lattice
        shift of :meth:`image_offsets`; (M, K) arrays of x and y."""
        from balldem.measure.particle_stress import minimum_image

        x, y = np.asarray(x, float).ravel(), np.asarray(y, float).ravel()
        vx, vy = minimum_image(x - self.x, y - self.y, h)
        off = self.image_offsets(h, margin)
        return self.x + vx[:, None] + off[None, :, 0], self.y + vy[:, None] + off[None, :, 1]

    def count_inside(self, x, y, cell=None):
        """(M,) int: how many images of each point (x, y) lie inside — through the
        periodic cell of matrix ``cell`` (2×2, columns the cell vectors), or the
        point itself (0 or 1) when ``cell`` is None."""
        if cell is None:
            return np.asarray(self.contains(x, y)).astype(np.int64).ravel()
        ix, iy = self._images(x, y, cell)
        return self.contains(ix, iy).sum(axis=1).astype(np.int64)

    def disc_area_inside(self, x, y, r):
        """The area of the disc (x, y, r) that lies inside the region (exact)."""
        if self.radius is not None:
            return _lens(math.hypot(x - self.x, y - self.y), r, self.radius)
        return _circle_in_rectangle(x, y, r, self.x - 0.5 * self.width, self.x + 0.5 * self.width,
                                    self.y - 0.5 * self.height, self.y + 0.5 * self.height)


def _lens(d, r, R):
    """Area of the intersection of circles of radii r and R whose centres are d apart."""
    if d >= r + R:
        return 0.0
    if d <= abs(R - r):
        return math.pi * min(r, R) ** 2
    a = r * r * math.acos(max(-1.0, min(1.0, (d * d + r * r - R * R) / (2 * d * r))))
    b = R * R * math.acos(max(-1.0, min(1.0, (d * d + R * R - r * r) / (2 * d * R))))
    c = 0.5 * math.sqrt(max(0.0, (-d + r + R) * (d + r - R) * (d - r + R) * (d + r + R)))
    return a + b - c


def _chord_integral(u, r):
    """∫₀ᵘ √(r² − t²) dt for ``|u| ≤ r``."""
    u = max(-r, min(r, u))
    return 0.5 * (u * math.sqrt(max(0.0, r * r - u * u)) + r * r * math.asin(u / r))


def _circle_in_rectangle(xc, yc, r, x0, x1, y0, y1):
    """Area of the disc (xc, yc, r) inside [x0, x1] × [y0, y1]: ∫ (top − bottom) dx over
    the pieces where top = min(y1, yc + s), bottom = max(y0, yc − s), s = √(r² − (x − xc)²),
    each piece integrated in closed form."""
    a, b = max(x0, xc - r), min(x1, xc + r)
    if a >= b or y0 >= yc + r or y1 <= yc - r:
        return 0.0
    cuts = {a, b}
    for h in (abs(y1 - yc), abs(y0 - yc)):  # where each edge line crosses the circle
        if h < r:
            w = math.sqrt(r * r - h * h)
            cuts |= {xc - w, xc + w}
    pts = sorted(c for c in cuts if a <= c <= b)
    total = 0.0
    for p, q in zip(pts[:-1], pts[1:]):
        if q <= p:
            continue
        m = 0.5 * (p + q)
        s = math.sqrt(max(0.0, r * r - (m - xc) ** 2))
        top_is_circle = yc + s < y1
        bottom_is_circle = yc - s > y0
        if (y1 if not top_is_circle else yc + s) <= (y0 if not bottom_is_circle else yc - s):
            continue
        chord = _chord_integral(q - xc, r) - _chord_integral(p - xc, r)  # ∫ s dx
        top = yc * (q - p) + chord if top_is_circle else y1 * (q - p)
        bottom = yc * (q - p) - chord if bottom_is_circle else y0 * (q - p)
        total += top - bottom
    return total


def _region(region):
    if not isinstance(region, Region):
        raise InputError(f"region must be a balldem.measure.Region, got {type(region).__name__}")
    return region


def _cell(model):
    return np.array(model.cell.h, float) if getattr(model, "periodic", False) else None


def porosity(model, region):
    """1 − (area of the discs inside ``region``) / (its area), the discs clipped exactly;
    in a periodic cell every image of every disc is clipped (module docstring)."""
    region = _region(region)
    d = model.discs
    h = _cell(model)
    if h is not None:
        r = np.asarray(d["radius"], float)
        ix, iy = region._images(d["x"], d["y"], h, float(r.max()) if r.size else 0.0)
        rr = np.broadcast_to(r[:, None], ix.shape)
        near = np.hypot(ix - region.x, iy - region.y) <= region.reach + rr
        solid = sum(region.disc_area_inside(float(x), float(y), float(q))
                    for x, y, q in zip(ix[near], iy[near], rr[near]))
        return 1.0 - solid / region.area
    reach = (region.radius if region.radius is not None else 0.5 * math.hypot(region.width, region.height))
    near = np.hypot(d["x"] - region.x, d["y"] - region.y) <= reach + d["radius"]
    solid = sum(region.disc_area_inside(float(x), float(y), float(r))
                for x, y, r in zip(d["x"][near], d["y"][near], d["radius"][near]))
    return 1.0 - solid / region.area


def region_coordination(model, region, walls=True):
    """Mean number of contacts (positive stored normal force, :mod:`balldem.measure.contacts`)
    of the discs whose centre lies inside ``region``; NaN when none does.  In a
    periodic cell: of the disc images whose centres lie inside (module docstring)."""
    region = _region(region)
    d = model.discs
    from balldem.measure.contacts import contacts_per_disc

    h = _cell(model)
    if h is not None:
        times = region.count_inside(d["x"], d["y"], h)
        if not times.any():
            return float("nan")
        return float(np.sum(times * contacts_per_disc(model, walls)) / times.sum())
    inside = region.contains(d["x"], d["y"])
    if not inside.any():
        return float("nan")
    return float(contacts_per_disc(model, walls)[inside].mean())
