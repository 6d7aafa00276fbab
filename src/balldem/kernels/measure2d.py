"""Compiled measurements over the contact lists (see :mod:`balldem.measure`)."""

import numpy as np
from numba import njit

from balldem.kernels.contact2d import closest_point_on_wall
from balldem.kernels.layout import RADIUS, X, Y


@njit(cache=True)
def pair_stress_sum(n, D, start, pj, image, h, pfs, pfn, weight, s):
    """Adds to ``s`` (2×2) Σ l_i f_j over the disc pairs carrying force (thesis eq. 4.13 /
    8.3, unit thickness; l the branch vector from centre i to centre j, f the force on
    j; elastic forces only).  ``weight`` (one per disc slot, or empty): also the sums
    Σ l_x f_x, Σ l_y f_y with each pair weighted by ½(w_i + w_j), the particle-stress
    average of the weighted discs (Bagi 1996).  In a periodic cell (``image`` of shape
    (2, pairs); (2, 0) otherwise) l reaches the image of j, x_j + h·k − x_i.  Returns
    (pairs with a positive normal force, weighted xx, weighted yy)."""
    ndd = 0
    wxx = 0.0
    wyy = 0.0
    weighted = weight.shape[0] >= n
    periodic = image.shape[1] > 0
    for i in range(n):
        for k in range(start[i], start[i + 1]):
            fn = pfn[k]
            fs = pfs[k]
            if fn == 0.0 and fs == 0.0:
                continue
            j = pj[k]
            dx = D[X, j] - D[X, i]
            dy = D[Y, j] - D[Y, i]
            if periodic:
                dx += h[0, 0] * image[0, k] + h[0, 1] * image[1, k]
                dy += h[1, 0] * image[0, k] + h[1, 1] * image[1, k]
            d = np.sqrt(dx * dx + dy * dy)
            nx = dx / d
            ny = dy / d
            fx = fn * nx - fs * ny
            fy = fn * ny + fs * nx
            s[0, 0] += dx * fx
            s[0, 1] += dx * fy
            s[1, 0] += dy * fx
            s[1, 1] += dy * fy
            if weighted:
                w = 0.5 * (weight[i] + weight[j])
                wxx += w * (dx * fx)
                wyy += w * (dy * fy)
            if fn > 0.0:
                ndd += 1
    return ndd, wxx, wyy


@njit(cache=True)
def wall_stress_sum(D, wc_disc, wc_wall, wc_fs, wc_fn, WL, s):
    """Adds to ``s`` Σ l_i f_j over the disc–wall contacts carrying force (l from the
    wall contact point to the disc centre, f the force on the disc); returns how many
    have a positive normal force."""
    ndw = 0
    for k in range(wc_disc.shape[0]):
        fn = wc_fn[k]
        fs = wc_fs[k]
        if fn == 0.0 and fs == 0.0:
            continue
        i = wc_disc[k]
        px, py = closest_point_on_wall(WL, wc_wall[k], D[X, i], D[Y, i])
        dx = D[X, i] - px
        dy = D[Y, i] - py
        d = np.sqrt(dx * dx + dy * dy)
        nx = dx / d
        ny = dy / d
        # lever from the contact point (middle of the overlap) to the disc centre
        u = D[RADIUS, i] - d
        a = D[RADIUS, i] - 0.5 * u
        fx = fn * nx - fs * ny
        fy = fn * ny + fs * nx
        s[0, 0] += a * nx * fx
        s[0, 1] += a * nx * fy
        s[1, 0] += a * ny * fx
        s[1, 1] += a * ny * fy
        if fn > 0.0:
            ndw += 1
    return ndw


@njit(cache=True)
def contact_stress_sum(n, D, start, pj, image, h, pfs, pfn, wc_disc, wc_wall, wc_fs, wc_fn, WL):
    """Σ over contacts of l_i f_j (thesis eq. 4.13 / 8.3 with unit thickness): the disc
    pairs (:func:`pair_stress_sum`), then the disc–wall contacts (:func:`wall_stress_sum`).
    Also returns the number of contacts carrying force (disc–disc, disc–wall).
    """
    s = np.zeros((2, 2))
    ndd, _, _ = pair_stress_sum(n, D, start, pj, image, h, pfs, pfn, np.zeros(0), s)
    ndw = wall_stress_sum(D, wc_disc, wc_wall, wc_fs, wc_fn, WL, s)
    return s, ndd, ndw


@njit(cache=True)
def strain_energy(n, dtype, start, pj, pfs, pfn, wc_disc, wc_wall, wtype, wc_fs, wc_fn, KN, KS):
    """Energy stored in the contact springs, Σ F_n²/(2k_n) + F_s²/(2k_s)."""
    e = 0.0
    for i in range(n):
        for k in range(start[i], start[i + 1]):
            if pfn[k] != 0.0 or pfs[k] != 0.0:
                a = dtype[i]
                b = dtype[pj[k]]
                e += 0.5 * pfn[k] ** 2 / KN[a, b] + 0.5 * pfs[k] ** 2 / KS[a, b]
    for k in range(wc_disc.shape[0]):
        if wc_fn[k] != 0.0 or wc_fs[k] != 0.0:
            a = dtype[wc_disc[k]]
            b = wtype[wc_wall[k]]
            e += 0.5 * wc_fn[k] ** 2 / KN[a, b] + 0.5 * wc_fs[k] ** 2 / KS[a, b]
    return e


@njit(cache=True)
def rolling_energy(n, D, dtype, start, pj, pmr, wc_disc, wc_wall, wtype, wc_mr, KR, KS):
    """Energy stored in the rolling springs, Σ M_r²/(2k_r), with the contacts' k_r (the
    table's, or k_s R_eff² where it has 0; see :func:`balldem.kernels.contact2d.rolling_pairs_range`).
    Empty moment arrays (rolling resistance off): 0."""
    e = 0.0
    if pmr.shape[0]:
        for i in range(n):
            for k in range(start[i], start[i + 1]):
                m = pmr[k]
                if m != 0.0:
                    j = pj[k]
                    a = dtype[i]
                    b = dtype[j]
                    kr = KR[a, b]
                    if kr == 0.0:
                        reff = D[RADIUS, i] * D[RADIUS, j] / (D[RADIUS, i] + D[RADIUS, j])
                        kr = KS[a, b] * reff * reff
                    e += 0.5 * m * m / kr
    if wc_mr.shape[0]:
        for k in range(wc_disc.shape[0]):
            m = wc_mr[k]
            if m != 0.0:
                i = wc_disc[k]
                a = dtype[i]
                b = wtype[wc_wall[k]]
                kr = KR[a, b]
                if kr == 0.0:
                    kr = KS[a, b] * D[RADIUS, i] ** 2
                e += 0.5 * m * m / kr
    return e
