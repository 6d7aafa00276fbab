"""Neighbour search for spheres: a cell grid feeding a Verlet list with a skin (a pair
is listed when the gap between the spheres is below ``skin``), rebuilt when a body
has moved far enough for a pair not listed to come into contact; the 3-D sibling of
:mod:`balldem.kernels.neighbours2d` and the same design:

* the list is compressed rows (CSR) over slots, the neighbours j > i of sphere i in
  ``pj[start[i]:start[i+1]]``, sorted ascending, so that the per-pair record (the
  shear force vector, the normal force) is carried across rebuilds by a linear merge;
* in a periodic box each pair has an image code (:data:`balldem.spheres.layout.NO_SHIFT`
  for none): j's image is shifted by ``shift[code]``, a table of 27 vectors the cycle
  reads.  For a deforming cell the table becomes the cell matrix times the integer
  shifts; nothing else changes.  The minimum image is unique because every periodic
  length exceeds twice the reach 2 r_max + skin (checked by the model);
* the grid has cells of side at least 2 r_max + skin: in a periodic direction the box
  divided into whole cells, in an open one the bounding box of the spheres at build
  time; the cell count is capped near 4N, so a sphere flown far away enlarges the
  cells, not memory.
"""

import numpy as np
from numba import njit

from balldem.kernels.neighbours2d import bin_order

from balldem.spheres.layout import (
    NO_SHIFT, NPAIR, RADIUS, W_NX, W_NY, W_NZ, W_PX, W_PX_REF, W_PY, W_PY_REF, W_PZ, W_PZ_REF, X, X_REF, Y, Y_REF,
    Z, Z_REF,
)


def shift_table(lengths):
    """(27, 3) image shifts of the codes 9(sx+1) + 3(sy+1) + (sz+1): (sx lx, sy ly, sz lz);
    ``lengths`` 0 where not periodic."""
    s = np.array([(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)], float)
    return np.ascontiguousarray(s * np.asarray(lengths, float)[None, :])


@njit(cache=True)
def wrap_positions(n, D, lengths):
    """Bring the centres back into the periodic box [0, L) of every periodic direction
    (done only at a rebuild, so the image codes of the list in use stay valid)."""
    for a in range(3):
        L = lengths[a]
        if L > 0.0:
            row = X + a
            for i in range(n):
                x = D[row, i]
                if x < 0.0 or x >= L:
                    x -= np.floor(x / L) * L
                    if x >= L:  # (−tiny + L rounds to L)
                        x = 0.0
                    D[row, i] = x


@njit(cache=True)
def _grid(n, D, skin, lengths):
    rmax = 0.0
    lo = np.empty(3)
    hi = np.empty(3)
    for a in range(3):
        lo[a] = np.inf
        hi[a] = -np.inf
    for i in range(n):
        rmax = max(rmax, D[RADIUS, i])
        for a in range(3):
            v = D[X + a, i]
            lo[a] = min(lo[a], v)
            hi[a] = max(hi[a], v)
    for a in range(3):
        if lengths[a] > 0.0:
            lo[a] = 0.0
            hi[a] = lengths[a]
    cs = 2.0 * rmax + skin
    nc = np.ones(3, np.int64)
    width = np.empty(3)
    while True:
        ok = True
        for a in range(3):
            f = (hi[a] - lo[a]) / cs
            if not f < 2e6:
                ok = False
                break
            if lengths[a] > 0.0:
                nc[a] = max(1, int(f))
                width[a] = lengths[a] / nc[a]
            else:
                nc[a] = int(f) + 1
                width[a] = cs
        if ok and nc[0] * nc[1] * nc[2] <= 4 * n + 64:
            break
        cs *= 1.5
    ncell = nc[0] * nc[1] * nc[2]
    cell_of = np.empty(n, np.int64)
    for i in range(n):
        c = 0
        for a in range(3):
            k = int((D[X + a, i] - lo[a]) / width[a])
            k = min(max(k, 0), nc[a] - 1)
            c = c * nc[a] + k
        cell_of[i] = c
    counts, order = bin_order(cell_of, ncell)
    return cell_of, counts, order, nc


@njit(cache=True)
def _offsets(nc, periodic):
    """The distinct neighbour-cell offsets along one direction (a periodic direction of
    one or two cells has fewer: its neighbours are the same cells)."""
    if periodic and nc == 1:
        return np.array([0])
    if periodic and nc == 2:
        return np.array([0, 1])
    return np.array([-1, 0, 1])


@njit(cache=True)
def _scan(n, D, skin, lengths, cell_of, cell_start, order, nc, start, pj, img, fill):
    """Count (fill=False) or write (fill=True) the neighbours j > i of every sphere."""
    ox = _offsets(nc[0], lengths[0] > 0.0)
    oy = _offsets(nc[1], lengths[1] > 0.0)
    oz = _offsets(nc[2], lengths[2] > 0.0)
    half = 0.5 * lengths
    for i in range(n):
        xi = D[X, i]
        yi = D[Y, i]
        zi = D[Z, i]
        ri = D[RADIUS, i]
        c = cell_of[i]
        cz = c % nc[2]
        cy = (c // nc[2]) % nc[1]
        cx = c // (nc[2] * nc[1])
        m = start[i] if fill else 0
        for a in ox:
            gx = cx + a
            if lengths[0] > 0.0:
                gx %= nc[0]
            elif gx < 0 or gx >= nc[0]:
                continue
            for b in oy:
                gy = cy + b
                if lengths[1] > 0.0:
                    gy %= nc[1]
                elif gy < 0 or gy >= nc[1]:
                    continue
                for e in oz:
                    gz = cz + e
                    if lengths[2] > 0.0:
                        gz %= nc[2]
                    elif gz < 0 or gz >= nc[2]:
                        continue
                    g = (gx * nc[1] + gy) * nc[2] + gz
                    for q in range(cell_start[g], cell_start[g + 1]):
                        j = order[q]
                        if j <= i:
                            continue
                        dx = D[X, j] - xi
                        dy = D[Y, j] - yi
                        dz = D[Z, j] - zi
                        sx = 0
                        sy = 0
                        sz = 0
                        # minimum image in the periodic directions
                        if lengths[0] > 0.0:
                            if dx > half[0]:
                                dx -= lengths[0]
                                sx = -1
                            elif dx < -half[0]:
                                dx += lengths[0]
                                sx = 1
                        if lengths[1] > 0.0:
                            if dy > half[1]:
                                dy -= lengths[1]
                                sy = -1
                            elif dy < -half[1]:
                                dy += lengths[1]
                                sy = 1
                        if lengths[2] > 0.0:
                            if dz > half[2]:
                                dz -= lengths[2]
                                sz = -1
                            elif dz < -half[2]:
                                dz += lengths[2]
                                sz = 1
                        reach = ri + D[RADIUS, j] + skin
                        if dx * dx + dy * dy + dz * dz < reach * reach:
                            if fill:
                                pj[m] = j
                                img[m] = 9 * (sx + 1) + 3 * (sy + 1) + (sz + 1)
                            m += 1
        if fill:
            sort_row(pj, img, start[i], m)
        else:
            start[i + 1] = m


@njit(cache=True, inline="always")
def sort_row(pj, img, a, b):
    """Insertion sort of one (short) row pj[a:b] of the neighbour list by j, the image
    codes moving with it: the rows are sorted for the merge with the old list
    (:func:`carry_pair_records`)."""
    for p in range(a + 1, b):
        v = pj[p]
        w = img[p]
        r = p - 1
        while r >= a and pj[r] > v:
            pj[r + 1] = pj[r]
            img[r + 1] = img[r]
            r -= 1
        pj[r + 1] = v
        img[r + 1] = w


@njit(cache=True)
def carry_pair_records(n, old_start, old_pj, old_P, start, pj):
    """The per-pair records of the old CSR list carried to the same pairs of the new one
    (zero for new pairs): both are sorted by j within each row, so one merge finds them
    (a pair has one image, so j alone identifies it)."""
    P = np.zeros((NPAIR, pj.shape[0]))
    nold = old_start.shape[0] - 1
    for i in range(min(n, nold)):
        a = old_start[i]
        a1 = old_start[i + 1]
        for k in range(start[i], start[i + 1]):
            j = pj[k]
            while a < a1 and old_pj[a] < j:
                a += 1
            if a < a1 and old_pj[a] == j:
                for f in range(NPAIR):
                    P[f, k] = old_P[f, a]
    return P


@njit(cache=True)
def build_pairs(n, D, skin, lengths, old_start, old_pj, old_P):
    """The new CSR list (start, pj, image codes, records); records of pairs in the old
    list are kept.  Periodic centres are wrapped into the box first; the reference
    positions of the displacement trigger are set."""
    wrap_positions(n, D, lengths)
    cell_of, cell_start, order, nc = _grid(n, D, skin, lengths)
    start = np.zeros(n + 1, np.int64)
    pj = np.empty(0, np.int32)
    img = np.empty(0, np.int8)
    _scan(n, D, skin, lengths, cell_of, cell_start, order, nc, start, pj, img, False)
    for i in range(n):
        start[i + 1] += start[i]
    pj = np.empty(start[n], np.int32)
    img = np.full(start[n], NO_SHIFT, np.int8)
    _scan(n, D, skin, lengths, cell_of, cell_start, order, nc, start, pj, img, True)
    P = carry_pair_records(n, old_start, old_pj, old_P, start, pj)
    for i in range(n):
        D[X_REF, i] = D[X, i]
        D[Y_REF, i] = D[Y, i]
        D[Z_REF, i] = D[Z, i]
    return start, pj, img, P


@njit(cache=True)
def build_wall_pairs(n, D, WL, skin, old_sphere, old_wall, old_P):
    """Sphere–wall candidates (gap below ``skin``), ordered by sphere then wall, carrying
    the records of candidates already listed."""
    nw = WL.shape[1]
    cnt = 0
    sphere = np.empty(0, np.int32)
    wall = np.empty(0, np.int32)
    for pass_ in range(2):
        if pass_ == 1:
            sphere = np.empty(cnt, np.int32)
            wall = np.empty(cnt, np.int32)
            cnt = 0
        for i in range(n):
            reach = D[RADIUS, i] + skin
            for w in range(nw):
                h = ((D[X, i] - WL[W_PX, w]) * WL[W_NX, w] + (D[Y, i] - WL[W_PY, w]) * WL[W_NY, w]
                     + (D[Z, i] - WL[W_PZ, w]) * WL[W_NZ, w])
                if h < reach:
                    if pass_ == 1:
                        sphere[cnt] = i
                        wall[cnt] = w
                    cnt += 1
    P = np.zeros((NPAIR, cnt))
    a = 0
    for k in range(cnt):
        while a < old_sphere.shape[0] and (old_sphere[a] < sphere[k] or
                                           (old_sphere[a] == sphere[k] and old_wall[a] < wall[k])):
            a += 1
        if a < old_sphere.shape[0] and old_sphere[a] == sphere[k] and old_wall[a] == wall[k]:
            for f in range(NPAIR):
                P[f, k] = old_P[f, a]
    for w in range(nw):
        WL[W_PX_REF, w] = WL[W_PX, w]
        WL[W_PY_REF, w] = WL[W_PY, w]
        WL[W_PZ_REF, w] = WL[W_PZ, w]
    return sphere, wall, P


def permute_pairs(perm, start, pj, img, P):
    """The CSR list renumbered for new slot = ``inverse(perm)`` (``perm``: new slot → old
    slot, as :func:`balldem.model.ordering.spatial_permutation`): a pair whose order
    flips gets the negated shear force (it is the force on the higher slot) and the
    opposite image; the result is sorted as a built list is.  Done at re-sorting only."""
    n = start.shape[0] - 1
    new_of_old = np.empty(n, np.int64)
    new_of_old[perm] = np.arange(n)
    i_old = np.repeat(np.arange(n), np.diff(start))
    a = new_of_old[i_old]
    b = new_of_old[pj]
    flip = a > b
    i_new = np.where(flip, b, a)
    j_new = np.where(flip, a, b)
    img2 = np.where(flip, 26 - img.astype(np.int64), img).astype(np.int8)
    P2 = P.copy()
    P2[:3, flip] *= -1.0
    o = np.lexsort((j_new, i_new))
    start2 = np.zeros(n + 1, np.int64)
    np.cumsum(np.bincount(i_new, minlength=n), out=start2[1:])
    return start2, j_new[o].astype(np.int32), img2[o], np.ascontiguousarray(P2[:, o])
