"""Regular arrays of spheres in the orientations the theory of thesis ch. 3–4 assumes,
as centres in an orthorhombic periodic box.

:func:`fcc_lattice` is the face-centred cubic array in its cubic cell (the
conventional cell of side a = √2·D, 4 spheres, 12 contacts along the face diagonals).
"""

from __future__ import annotations

import numpy as np

from balldem.errors import InputError
from balldem.model.validate import integer, real


def _lattice(basis, cell, nx, ny, nz):
    """Centres of the ``basis`` (fractions of ``cell``) repeated nx × ny × nz times,
    offset by a quarter of the smallest cell edge's basis spacing so no centre lies on
    a face of the box; returns x, y, z and the box lengths."""
    nx, ny, nz = (integer(k, v, minimum=1) for k, v in (("nx", nx), ("ny", ny), ("nz", nz)))
    cell = np.asarray(cell, float)
    basis = np.asarray(basis, float)
    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    cells = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1).astype(float)
    frac = (cells[:, None, :] + basis[None, :, :]).reshape(-1, 3)
    frac += 0.25 / np.array([nx, ny, nz])[None, :] * 0.0 + 0.125  # away from the faces
    pts = frac * cell[None, :]
    box = cell * np.array([nx, ny, nz])
    return pts[:, 0].copy(), pts[:, 1].copy(), pts[:, 2].copy(), tuple(float(b) for b in box)


def fcc_lattice(nx, ny, nz, spacing):
    """Face-centred cubic array of nearest-neighbour distance ``spacing`` (the cubic cell
    a = √2·spacing, 4 spheres per cell): x, y, z, (lx, ly, lz)."""
    spacing = real("spacing", spacing, positive=True)
    a = np.sqrt(2.0) * spacing
    basis = [(0, 0, 0), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5)]
    return _lattice(basis, (a, a, a), nx, ny, nz)


def simple_cubic_lattice(nx, ny, nz, spacing):
    """Simple cubic array of spacings ``spacing`` (a number, or three: one per axis)."""
    s = np.broadcast_to(np.asarray(spacing, float), (3,))
    if not (np.isfinite(s).all() and (s > 0).all()):
        raise InputError(argument="spacing", reason=f"must be positive, got {spacing!r}")
    return _lattice([(0, 0, 0)], s, nx, ny, nz)
