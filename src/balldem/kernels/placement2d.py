"""Random sequential placement of discs without overlap in a rectangle or through
the images of a periodic cell, over a cell grid (the hot loops of
:func:`balldem.generate.placement.random_placement`; the periodic ones at the end).

Every disc tries uniformly random centres until one overlaps no disc placed
before it (or given as an obstacle); the overlap test looks at the 3 × 3 cells
around the candidate in a grid of cells of side 2·r_max (two discs that overlap
are less than r_i + r_j ≤ 2·r_max apart, so they lie in neighbouring cells), so a
try costs O(1) for a bounded radius ratio and a placement O(N) tries' worth of
work (Allen & Tildesley 1987, *Computer Simulation of Liquids*, § 5.3.2: the
linked-list cell method).  The random numbers come from the caller, two per try
(u_x, u_y in [0, 1)), so the result is the caller's generator's, bit for bit.
"""

import numpy as np
from numba import njit

from balldem.kernels.cell2d import wrap_bin

#: statuses of :func:`place_discs`
DONE = 0
NEED_RANDOM = 1
FAILED = 2


@njit(cache=True)
def grid_insert(k, x, y, head, nxt, gx0, gy0, cell, ncx, ncy):
    """Put disc k (centre x, y) into the linked-list grid."""
    cx = min(max(int((x - gx0) / cell), 0), ncx - 1)
    cy = min(max(int((y - gy0) / cell), 0), ncy - 1)
    c = cy * ncx + cx
    nxt[k] = head[c]
    head[c] = k


@njit(cache=True)
def fits(x, y, r, px, py, pr, head, nxt, gx0, gy0, cell, ncx, ncy):
    """True when the disc (x, y, r) overlaps none in the grid (touching is allowed)."""
    cx = min(max(int((x - gx0) / cell), 0), ncx - 1)
    cy = min(max(int((y - gy0) / cell), 0), ncy - 1)
    for gy in range(max(cy - 1, 0), min(cy + 2, ncy)):
        for gx in range(max(cx - 1, 0), min(cx + 2, ncx)):
            j = head[gy * ncx + gx]
            while j >= 0:
                dx = px[j] - x
                dy = py[j] - y
                s = pr[j] + r
                if dx * dx + dy * dy < s * s:
                    return False
                j = nxt[j]
    return True


@njit(cache=True)
def place_discs(k, tries, count, radii, rand, x0, y0, x1, y1, max_tries, px, py, pr, head, nxt,
                gx0, gy0, cell, ncx, ncy):
    """Place discs ``radii[k:]`` in order, from try ``tries`` of disc ``k``.

    ``px, py, pr`` hold the ``count`` discs in the grid so far (obstacles, then the
    placed ones); a placed disc is appended there.  Each try of a disc of radius r
    takes two numbers u of ``rand`` and puts the centre at
    (x0 + r + u_x(x1 − x0 − 2r), y0 + r + u_y(y1 − y0 − 2r)), so the disc lies
    inside the box.  Returns (k, tries, count, used, status): the next disc to
    place, the tries it has had, the discs in the grid, the numbers of ``rand``
    used, and DONE (every disc placed), NEED_RANDOM (``rand`` ran out: call again
    with fresh numbers) or FAILED (disc k found no place in ``max_tries`` tries).
    """
    m = radii.shape[0]
    p = 0
    nr = rand.shape[0]
    while k < m:
        r = radii[k]
        if tries >= max_tries:
            return k, tries, count, p, FAILED
        if p + 2 > nr:
            return k, tries, count, p, NEED_RANDOM
        x = x0 + r + rand[p] * (x1 - x0 - 2.0 * r)
        y = y0 + r + rand[p + 1] * (y1 - y0 - 2.0 * r)
        p += 2
        tries += 1
        if fits(x, y, r, px, py, pr, head, nxt, gx0, gy0, cell, ncx, ncy):
            px[count] = x
            py[count] = y
            pr[count] = r
            grid_insert(count, x, y, head, nxt, gx0, gy0, cell, ncx, ncy)
            count += 1
            k += 1
            tries = 0
    return k, tries, count, p, DONE


@njit(cache=True)
def min_gap(x, y, r, cell):
    """The smallest gap d_ij − r_i − r_j over all pairs closer than ``cell`` centre to
    centre (a cell grid; negative: an overlap), and the pair (i, j); +inf and
    (−1, −1) when no pair is that close.  A check of a placement, O(N)."""
    n = x.shape[0]
    if n == 0:
        return np.inf, -1, -1
    gx0 = x.min()
    gy0 = y.min()
    ncx = int((x.max() - gx0) / cell) + 1
    ncy = int((y.max() - gy0) / cell) + 1
    head = -np.ones(ncx * ncy, np.int64)
    nxt = -np.ones(n, np.int64)
    for k in range(n):
        grid_insert(k, x[k], y[k], head, nxt, gx0, gy0, cell, ncx, ncy)
    best = np.inf
    bi = -1
    bj = -1
    for i in range(n):
        cx = min(int((x[i] - gx0) / cell), ncx - 1)
        cy = min(int((y[i] - gy0) / cell), ncy - 1)
        for gy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for gx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                j = head[gy * ncx + gx]
                while j >= 0:
                    if j > i:
                        g = np.sqrt((x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2) - r[i] - r[j]
                        if g < best:
                            best = g
                            bi = i
                            bj = j
                    j = nxt[j]
    return best, bi, bj


# ---------------------------------------------------------------------- the periodic cell
# A periodic cell is the parallelogram of the columns of its matrix h; a point is
# x = h·s with fractional coordinates s ∈ [0, 1)².  The grid is n1 × n2 bins in s,
# each at least 2·r_max wide between its sides (:func:`periodic_bins`), so a disc
# that overlaps a candidate — through any image — lies in one of the 3 × 3 bins
# around the candidate's, the image given by the wrap of the bin index: a bin
# index that runs past n is bin 0 of the next copy of the cell (image k = +1).
# With n < 3 a bin is reached by two offsets, with two images: both are tested.


@njit(cache=True)
def periodic_bins(h00, h01, h10, h11, size):
    """Bins of the fractional grid along s₁ and s₂, each at least ``size`` wide: the
    distance between the cell's sides along s₁ is det h / ‖a₂‖ (a₂ = (h01, h11)),
    along s₂ det h / ‖a₁‖ (as :func:`balldem.kernels.cell2d.cell_bins`).  (0, 0) when
    the cell is narrower than ``size`` in either direction."""
    det = abs(h00 * h11 - h01 * h10)
    len1 = np.sqrt(h00 * h00 + h10 * h10)
    len2 = np.sqrt(h01 * h01 + h11 * h11)
    return int(det / len2 / size), int(det / len1 / size)


@njit(cache=True)
def periodic_insert(k, s1, s2, head, nxt, n1, n2):
    """Put disc k (fractional centre s1, s2 in [0, 1)) into the periodic grid."""
    b1 = min(max(int(s1 * n1), 0), n1 - 1)
    b2 = min(max(int(s2 * n2), 0), n2 - 1)
    c = b2 * n1 + b1
    nxt[k] = head[c]
    head[c] = k


@njit(cache=True)
def fits_periodic(s1, s2, r, ps1, ps2, pr, head, nxt, n1, n2, h00, h01, h10, h11):
    """True when the disc of radius r at fractional centre (s1, s2) overlaps no disc
    in the periodic grid nor any of their images (touching is allowed)."""
    b1 = min(max(int(s1 * n1), 0), n1 - 1)
    b2 = min(max(int(s2 * n2), 0), n2 - 1)
    for o2 in range(-1, 2):
        c2, k2 = wrap_bin(b2 + o2, n2)
        for o1 in range(-1, 2):
            c1, k1 = wrap_bin(b1 + o1, n1)
            j = head[c2 * n1 + c1]
            while j >= 0:
                d1 = ps1[j] + k1 - s1
                d2 = ps2[j] + k2 - s2
                dx = h00 * d1 + h01 * d2
                dy = h10 * d1 + h11 * d2
                s = pr[j] + r
                if dx * dx + dy * dy < s * s:
                    return False
                j = nxt[j]
    return True


@njit(cache=True)
def place_discs_periodic(k, tries, count, radii, rand, max_tries, ps1, ps2, pr, head, nxt, n1, n2,
                         h00, h01, h10, h11):
    """Place discs ``radii[k:]`` in the periodic cell h, in order, from try ``tries``
    of disc ``k`` (as :func:`place_discs`): each try takes two numbers u of ``rand``
    as the fractional centre s = (u₁, u₂), uniform over the cell whatever its shape
    (x = h·s is a linear map), and the disc may cross the cell's sides.  ``ps1, ps2,
    pr`` hold the ``count`` discs in the grid (obstacles, then the placed ones), by
    fractional centre.  Returns (k, tries, count, used, status)."""
    m = radii.shape[0]
    p = 0
    nr = rand.shape[0]
    while k < m:
        r = radii[k]
        if tries >= max_tries:
            return k, tries, count, p, FAILED
        if p + 2 > nr:
            return k, tries, count, p, NEED_RANDOM
        s1 = rand[p]
        s2 = rand[p + 1]
        p += 2
        tries += 1
        if fits_periodic(s1, s2, r, ps1, ps2, pr, head, nxt, n1, n2, h00, h01, h10, h11):
            ps1[count] = s1
            ps2[count] = s2
            pr[count] = r
            periodic_insert(count, s1, s2, head, nxt, n1, n2)
            count += 1
            k += 1
            tries = 0
    return k, tries, count, p, DONE


@njit(cache=True)
def min_gap_periodic(s1, s2, r, n1, n2, h00, h01, h10, h11):
    """The smallest gap between the discs (fractional centres s1, s2 in [0, 1), radii
    r) by the minimum image through the cell h, over the pairs in neighbouring bins
    of an n1 × n2 grid of bins at least 2·r_max wide (:func:`periodic_bins`), and the
    pair (i, j); +inf and (−1, −1) when no pair is that close.  A check, O(N)."""
    n = s1.shape[0]
    head = -np.ones(n1 * n2, np.int64)
    nxt = -np.ones(n, np.int64)
    for k in range(n):
        periodic_insert(k, s1[k], s2[k], head, nxt, n1, n2)
    best = np.inf
    bi = -1
    bj = -1
    for i in range(n):
        b1 = min(max(int(s1[i] * n1), 0), n1 - 1)
        b2 = min(max(int(s2[i] * n2), 0), n2 - 1)
        for o2 in range(-1, 2):
            c2, k2 = wrap_bin(b2 + o2, n2)
            for o1 in range(-1, 2):
                c1, k1 = wrap_bin(b1 + o1, n1)
                j = head[c2 * n1 + c1]
                while j >= 0:
                    if j > i:
                        d1 = s1[j] + k1 - s1[i]
                        d2 = s2[j] + k2 - s2[i]
                        dx = h00 * d1 + h01 * d2
                        dy = h10 * d1 + h11 * d2
                        g = np.sqrt(dx * dx + dy * dy) - r[i] - r[j]
                        if g < best:
                            best = g
                            bi = i
                            bj = j
                    j = nxt[j]
    return best, bi, bj
