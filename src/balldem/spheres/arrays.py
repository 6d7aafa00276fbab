"""Regular arrays of spheres in the orientations the theory of thesis ch. 3–4 assumes,
as centres in an orthorhombic periodic box (issue 13, point 3).

* :func:`body_centred_orthorhombic`: the arrays of ch. 4 (fig 4.1) given by their
  direction cosines l, m, n (:mod:`balldem.theory.orthorhombic.geometry`; components
  there are ordered (z, y, x): l on z, m on y, n on x): the cell 2nD × 2mD × 2lD (x, y, z)
  holding a sphere at a corner and one at the centre, the eight contacts at
  D(±n, ±m, ±l);  :func:`bct_array` (``D′``, 4.26–4.27; ``D′ = 2`` is face-centred
  cubic in this tetragonal orientation, with four more contacts along x and y,
  ``D′ = 1`` body-centred cubic);
* :func:`fcc_lattice`, the face-centred cubic array in its cubic cell (side √2·D, 4
  spheres, 12 contacts along the face diagonals), the benchmark's scene;
* :func:`simple_cubic_lattice`;
* :func:`cph_lattice`, close-packed hexagonal with the hexad (c) axis along z (the
  orientation of Dantu's axisymmetric solution, thesis 3.30).
"""

from __future__ import annotations

import numpy as np

from balldem.errors import InputError
from balldem.model.validate import integer, real


def _lattice(basis, cell, nx, ny, nz):
    """Centres of the ``basis`` (fractions of ``cell``) repeated nx × ny × nz times,
    shifted by an eighth of a cell so that no centre lies on a face of the box; returns
    x, y, z and the box lengths."""
    nx, ny, nz = (integer(k, v, minimum=1) for k, v in (("nx", nx), ("ny", ny), ("nz", nz)))
    cell = np.asarray(cell, float)
    basis = np.asarray(basis, float)
    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    cells = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1).astype(float)
    frac = (cells[:, None, :] + basis[None, :, :]).reshape(-1, 3)
    frac += 0.125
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


def cph_lattice(nx, ny, nz, spacing):
    """Close-packed hexagonal array (ABAB layers normal to z) of nearest-neighbour
    distance ``spacing`` = a: the orthorhombic cell a × √3·a × c, c = √(8/3)·a, holding
    four spheres (layer A at (0, 0, 0), (½, ½, 0); layer B at (½, 1/6, ½), (0, 2/3, ½)
    in cell fractions), each with six neighbours in its layer and three above and three
    below at j₀ = arctan √2 from the layers: x, y, z, (lx, ly, lz)."""
    a = real("spacing", spacing, positive=True)
    basis = [(0, 0, 0), (0.5, 0.5, 0), (0.5, 1.0 / 6.0, 0.5), (0.0, 2.0 / 3.0, 0.5)]
    return _lattice(basis, (a, np.sqrt(3.0) * a, np.sqrt(8.0 / 3.0) * a), nx, ny, nz)


def body_centred_orthorhombic(l, m, n, nx, ny, nz, diameter=1.0):
    """The body-centred orthorhombic array of direction cosines (l, m, n) (thesis §4.1,
    fig 4.1; checked by :func:`balldem.theory.orthorhombic.geometry.check_cosines`) of
    spheres of ``diameter``, nx × ny × nz cells of 2nD × 2mD × 2lD (x, y, z), two
    spheres each: x, y, z, (lx, ly, lz)."""
    from balldem.theory.orthorhombic.geometry import check_cosines

    l, m, n = (float(v) for v in check_cosines(l, m, n))
    d = real("diameter", diameter, positive=True)
    return _lattice([(0, 0, 0), (0.5, 0.5, 0.5)], (2 * n * d, 2 * m * d, 2 * l * d), nx, ny, nz)


def bct_array(dprime, nx, ny, nz, diameter=1.0):
    """The body-centred tetragonal array of packing factor D′ (4.26–4.27): cosines from
    :func:`balldem.theory.orthorhombic.geometry.bct_cosines`."""
    from balldem.theory.orthorhombic.geometry import bct_cosines

    l, m, n = bct_cosines(dprime)
    return body_centred_orthorhombic(float(l), float(m), float(n), nx, ny, nz, diameter)
