"""Neighbour search: a cell grid (BALL's boxes, thesis 6.2.4) feeding a Verlet
neighbour list with a skin (a pair is listed when the gap between the discs is
below ``skin``), rebuilt only when some body has moved far enough for a pair not
listed to come into contact (thesis 6.3.3 uses a similar displacement trigger).

The list is stored as compressed rows (CSR): the neighbours j > i of disc i are
``pj[start[i]:start[i+1]]``, sorted ascending, so that persistent contact data
(the incremental shear force) is carried across rebuilds by a linear merge.

The grid covers the bounding box of the discs at build time, with cells of side
2·r_max + skin, so discs of any size mix (radius ratio 10 gives at most 100 small
discs per cell, still O(N)), and the domain is not a fixed box.  The cell count is
capped near 4N: a disc that has flown far away enlarges the cells, not memory.
"""

import numpy as np
from numba import njit

from balldem.kernels.contact2d import closest_point_on_wall
from balldem.kernels.layout import RADIUS, X, X_REF, Y, Y_REF, W_XC, W_YC, W_ANGLE, W_XC_REF, W_YC_REF, W_ANGLE_REF


@njit(cache=True)
def _cell_grid(n, D, skin):
    rmax = 0.0
    xmin = np.inf
    ymin = np.inf
    xmax = -np.inf
    ymax = -np.inf
    for i in range(n):
        rmax = max(rmax, D[RADIUS, i])
        xmin = min(xmin, D[X, i])
        xmax = max(xmax, D[X, i])
        ymin = min(ymin, D[Y, i])
        ymax = max(ymax, D[Y, i])
    cs = 2.0 * rmax + skin
    while True:
        # (the cell counts are converted to integers only when they fit: a disc far
        # away, 1e200 say, would overflow them and index outside the grid)
        fx = (xmax - xmin) / cs
        fy = (ymax - ymin) / cs
        if fx < 2e9 and fy < 2e9:
            ncx = int(fx) + 1
            ncy = int(fy) + 1
            if ncx * ncy <= 4 * n + 16:
                break
        cs *= 1.5
    cell_of = np.empty(n, np.int64)
    for i in range(n):
        cx = int((D[X, i] - xmin) / cs)
        cy = int((D[Y, i] - ymin) / cs)
        cell_of[i] = cy * ncx + cx
    counts, order = bin_order(cell_of, ncx * ncy)
    return cell_of, counts, order, ncx, ncy


@njit(cache=True)
def bin_order(cell_of, ncells):
    """Counting sort of the discs (or spheres: :mod:`balldem.spheres.neighbours`) by grid
    bin: (start of each bin's run, with the total at the end, and the bodies in bin order,
    stable within a bin)."""
    n = cell_of.shape[0]
    counts = np.zeros(ncells + 1, np.int64)
    for i in range(n):
        counts[cell_of[i] + 1] += 1
    for c in range(ncells):
        counts[c + 1] += counts[c]
    fill = counts[:-1].copy()
    order = np.empty(n, np.int32)
    for i in range(n):
        c = cell_of[i]
        order[fill[c]] = i
        fill[c] += 1
    return counts, order


@njit(cache=True)
def _scan(n, D, skin, cell_of, cell_start, order, ncx, ncy, start, pj, fill):
    """Count (fill=False) or write (fill=True) the neighbours j > i of every disc."""
    for i in range(n):
        xi = D[X, i]
        yi = D[Y, i]
        ri = D[RADIUS, i]
        c = cell_of[i]
        cx = c % ncx
        cy = c // ncx
        m = start[i] if fill else 0
        for gy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for gx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                g = gy * ncx + gx
                for q in range(cell_start[g], cell_start[g + 1]):
                    j = order[q]
                    if j <= i:
                        continue
                    dx = D[X, j] - xi
                    dy = D[Y, j] - yi
                    reach = ri + D[RADIUS, j] + skin
                    if dx * dx + dy * dy < reach * reach:
                        if fill:
                            pj[m] = j
                        m += 1
        if fill:
            # insertion sort of the (short) row, for the merge with the old list
            for a in range(start[i] + 1, m):
                v = pj[a]
                b = a - 1
                while b >= start[i] and pj[b] > v:
                    pj[b + 1] = pj[b]
                    b -= 1
                pj[b + 1] = v
        else:
            start[i + 1] = m


@njit(cache=True)
def carry_pair_values(n, old_start, old_pj, old_v, start, pj):
    """Per-pair values of the old CSR list carried to the pairs of the new one (0 for
    new pairs): both lists are sorted by j within each disc's row, so one merge finds
    the pairs present in both.  The one rule for the shear and normal forces
    (:func:`build_disc_pairs`) and the rolling moments (:mod:`balldem.model.contacts`)."""
    v = np.zeros(pj.shape[0])
    nold = old_start.shape[0] - 1
    for i in range(min(n, nold)):
        a = old_start[i]
        a1 = old_start[i + 1]
        for k in range(start[i], start[i + 1]):
            j = pj[k]
            while a < a1 and old_pj[a] < j:
                a += 1
            if a < a1 and old_pj[a] == j:
                v[k] = old_v[a]
    return v


@njit(cache=True)
def carry_wall_values(old_disc, old_wall, old_v, disc, wall):
    """Per-candidate values of the old disc–wall list carried to the new one (0 for new
    candidates): both are ordered by disc, then wall (:func:`build_wall_pairs`)."""
    v = np.zeros(disc.shape[0])
    a = 0
    for k in range(disc.shape[0]):
        while a < old_disc.shape[0] and (old_disc[a] < disc[k] or (old_disc[a] == disc[k] and old_wall[a] < wall[k])):
            a += 1
        if a < old_disc.shape[0] and old_disc[a] == disc[k] and old_wall[a] == wall[k]:
            v[k] = old_v[a]
    return v


@njit(cache=True)
def build_disc_pairs(n, D, skin, old_start, old_pj, old_fs, old_fn):
    """New CSR neighbour list; contact data of pairs present in the old list is kept."""
    cell_of, cell_start, order, ncx, ncy = _cell_grid(n, D, skin)
    start = np.zeros(n + 1, np.int64)
    pj = np.empty(0, np.int32)
    _scan(n, D, skin, cell_of, cell_start, order, ncx, ncy, start, pj, False)
    for i in range(n):
        start[i + 1] += start[i]
    pj = np.empty(start[n], np.int32)
    _scan(n, D, skin, cell_of, cell_start, order, ncx, ncy, start, pj, True)
    pfs = carry_pair_values(n, old_start, old_pj, old_fs, start, pj)
    pfn = carry_pair_values(n, old_start, old_pj, old_fn, start, pj)
    for i in range(n):
        D[X_REF, i] = D[X, i]
        D[Y_REF, i] = D[Y, i]
    return start, pj, pfs, pfn


@njit(cache=True)
def build_wall_pairs(n, D, WL, skin, old_disc, old_wall, old_fs, old_fn):
    """Disc–wall candidates (gap below ``skin``), ordered by disc then wall,
    carrying the shear force of candidates already listed."""
    nw = WL.shape[1]
    cnt = 0
    for pass_ in range(2):
        if pass_ == 1:
            disc = np.empty(cnt, np.int32)
            wall = np.empty(cnt, np.int32)
            cnt = 0
        for i in range(n):
            xi = D[X, i]
            yi = D[Y, i]
            reach = D[RADIUS, i] + skin
            for w in range(nw):
                px, py = closest_point_on_wall(WL, w, xi, yi)
                if (xi - px) ** 2 + (yi - py) ** 2 < reach * reach:
                    if pass_ == 1:
                        disc[cnt] = i
                        wall[cnt] = w
                    cnt += 1
    fs = carry_wall_values(old_disc, old_wall, old_fs, disc, wall)
    fn = carry_wall_values(old_disc, old_wall, old_fn, disc, wall)
    for w in range(nw):
        WL[W_XC_REF, w] = WL[W_XC, w]
        WL[W_YC_REF, w] = WL[W_YC, w]
        WL[W_ANGLE_REF, w] = WL[W_ANGLE, w]
    return disc, wall, fs, fn


def balanced_chunks(start, nchunks):
    """Boundaries of ``nchunks`` ranges of discs holding about equal numbers of pairs
    (a pure function of the list, so results depend only on ``nchunks``)."""
    n = start.shape[0] - 1
    targets = np.linspace(0, start[n], nchunks + 1)
    chunks = np.searchsorted(start, targets, side="left").astype(np.int64)
    chunks[0], chunks[-1] = 0, n
    return np.maximum.accumulate(np.minimum(chunks, n))
