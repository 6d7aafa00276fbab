"""Stress-controlled boundary spheres, compiled: the lateral faces' planes, the
polygon they bound, the sample height and the forces (definitions in
:mod:`balldem.spheres.boundary`; the 3-D sibling of :mod:`balldem.kernels.boundary2d`).

The bundle :class:`balldem.spheres.boundary.SphereBoundaryKernel` carries: ``entries``
(slots, face by face; a sphere on two faces appears twice), ``face_start``, the faces'
outward unit ``normals`` (nf, 3, in the plane normal to the axis, at equal angles
2π/nf), the ``shares`` (each face's sum to 1), the lateral stress, the axis, the
platens and the inset.
"""

import numpy as np
from numba import njit

from balldem.spheres.layout import W_PX, X


@njit(cache=True)
def face_distances(D, entries, face_start, normals, shares, d):
    """d_k = Σ_i w_i (x_i · n_k): the share-weighted mean plane of face k, as its
    signed distance from the origin along its outward normal n_k."""
    nf = normals.shape[0]
    for k in range(nf):
        acc = 0.0
        for e in range(face_start[k], face_start[k + 1]):
            i = entries[e]
            acc += shares[e] * (D[X, i] * normals[k, 0] + D[X + 1, i] * normals[k, 1] + D[X + 2, i] * normals[k, 2])
        d[k] = acc


@njit(cache=True)
def polygon(d, widths):
    """The widths of the faces of the prism whose cross-section is bounded by the nf
    planes n_k · x = d_k (normals at equal angles θ = 2π/nf): face k runs between its
    intersections with faces k − 1 and k + 1, of width
    w_k = (d_{k+1} + d_{k−1} − 2 d_k cos θ)/sin θ (plane geometry; 2 d tan(π/nf) for a
    regular polygon).  Returns the cross-section's area ½ Σ d_k w_k (the polygon as
    triangles on its faces; independent of the origin for a closed polygon)."""
    nf = d.shape[0]
    theta = 2.0 * np.pi / nf
    c = np.cos(theta)
    s = np.sin(theta)
    area = 0.0
    for k in range(nf):
        w = (d[(k + 1) % nf] + d[(k - 1 + nf) % nf] - 2.0 * d[k] * c) / s
        widths[k] = w
        area += 0.5 * d[k] * w
    return area


@njit(cache=True)
def sample_height(D, entries, axis, WL, platens, inset):
    """H: with platens (walls ``platens`` = [bottom, top]) their gap along the axis less
    ``inset`` (one mean diameter of the boundary spheres: the centre-line height of
    spheres touching both); without, the axial extent of the boundary spheres' centres
    plus ``inset``."""
    if platens[0] >= 0:
        g = WL[W_PX + axis, platens[1]] - WL[W_PX + axis, platens[0]]
        return abs(g) - inset
    lo = 1e300
    hi = -1e300
    for e in range(entries.shape[0]):
        z = D[X + axis, entries[e]]
        lo = min(lo, z)
        hi = max(hi, z)
    return hi - lo + inset


@njit(cache=True)
def turned_normals(D, entries, axis, ref, base, normals):
    """The face normals turned with the boundary spheres about the axis: ψ, the
    least-squares rigid rotation of their lateral positions about their centroid since
    the list was given (``ref``: (m, 2) those positions then, about the centroid then;
    the 2-D Procrustes angle ψ = atan2(Σ r₀ × r, Σ r₀ · r)), applied to the ``base``
    normals.  As the 2-D boundary's fitted sides (:func:`balldem.kernels.boundary2d.side_direction`):
    with fixed directions the load potential σ3·A·H would fall as cos²ψ, so a sample free to
    turn about its axis (frictionless platens) would be driven round.  Returns ψ."""
    e1 = (axis + 1) % 3
    e2 = (axis + 2) % 3
    m = entries.shape[0]
    cx = 0.0
    cy = 0.0
    for e in range(m):
        cx += D[X + e1, entries[e]]
        cy += D[X + e2, entries[e]]
    cx /= m
    cy /= m
    sn = 0.0
    cs = 0.0
    for e in range(m):
        rx = D[X + e1, entries[e]] - cx
        ry = D[X + e2, entries[e]] - cy
        sn += ref[e, 0] * ry - ref[e, 1] * rx
        cs += ref[e, 0] * rx + ref[e, 1] * ry
    psi = np.arctan2(sn, cs)
    c = np.cos(psi)
    s = np.sin(psi)
    for k in range(base.shape[0]):
        a = base[k, e1]
        b = base[k, e2]
        normals[k, axis] = 0.0
        normals[k, e1] = c * a - s * b
        normals[k, e2] = s * a + c * b
    return psi


@njit(cache=True)
def boundary_forces(D, entries, face_start, ref, base, normals, shares, stress, axis, WL, platens, inset, d,
                    widths, force_out, bforce):
    """The stress-controlled boundary of the lateral surface (thesis 7.3.2 in 3-D).

    Each face k of the prism (:func:`face_distances`, :func:`polygon`,
    :func:`sample_height`) carries σ3 · w_k · H, shared among its spheres by their
    shares, along its inward normal −n_k: entry e of face k receives
    −σ3 w_k H s_e n_k (added to ``force_out`` (3, capacity); ``bforce[e]`` gets it).
    With the normals at equal angles, Σ_e x_e ⊗ f_e over the lateral plane is
    −σ3 H Σ_k d_k w_k n_k ⊗ n_k = −σ3 A H I₂ for a polygon of equal distances (the
    divergence theorem for a uniform pressure on a closed polygon), so in equilibrium
    the Love–Weber stress (thesis 4.13) over V = A·H has lateral components σ3.
    The normals turn with the sample (:func:`turned_normals`).  Returns (H, A)."""
    turned_normals(D, entries, axis, ref, base, normals)
    face_distances(D, entries, face_start, normals, shares, d)
    area = polygon(d, widths)
    height = sample_height(D, entries, axis, WL, platens, inset)
    for k in range(normals.shape[0]):
        total = stress * widths[k] * height
        for e in range(face_start[k], face_start[k + 1]):
            i = entries[e]
            f = total * shares[e]
            fx = -f * normals[k, 0]
            fy = -f * normals[k, 1]
            fz = -f * normals[k, 2]
            force_out[0, i] += fx
            force_out[1, i] += fy
            force_out[2, i] += fz
            bforce[e, 0] = fx
            bforce[e, 1] = fy
            bforce[e, 2] = fz
    return height, area
