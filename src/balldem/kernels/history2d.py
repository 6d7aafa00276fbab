"""Per-cycle history of a run, compiled (thesis 7.3.3 and 7.3.7: BALL's "complete
stress-ratio/strain record file ... cycle by cycle").

One row per cycle, taken at the end of the cycle from the same quantities as
:meth:`Model.stress`, :meth:`Model.contact_count`, :meth:`Model.kinetic_energy`,
:meth:`Model.packing_dimensions` and :attr:`Model.walls`:

    0 W, 1 H (stress-boundary packing dimensions; NaN without a boundary),
    2–5 Σ l_i f_j over contacts (xx, xy, yx, yy; eq. 4.13, unit thickness),
    6 disc–disc and 7 disc–wall contacts carrying force, 8 kinetic energy,
    9, 10 Σ l_x f_x and Σ l_y f_y over the disc–disc contacts alone,
    11, 12 the same sums with each contact weighted by ½(w_i + w_j), w a weight
    per disc slot (the interior discs of :func:`balldem.measure.interior_discs`),
    13 Σ m|v_y| over the discs (the global damping's drag is α times it),
    then for each wall: its fx, fy (force on the wall this cycle), xc, yc.
"""

import numpy as np
from numba import njit

from balldem.kernels.boundary2d import boundary_dimensions
from balldem.kernels.layout import INV_INERTIA, INV_MASS, SPIN, VX, VY, W_FX, W_FY, W_XC, W_YC
from balldem.kernels.measure2d import pair_stress_sum, wall_stress_sum

FIXED_COLUMNS = ("width", "height", "sum_xx", "sum_xy", "sum_yx", "sum_yy", "disc_contacts", "wall_contacts",
                 "kinetic_energy", "pair_xx", "pair_yy", "weighted_xx", "weighted_yy", "momentum_y_abs")
NFIXED = len(FIXED_COLUMNS)


WALL_COLUMNS = ("fx", "fy", "xc", "yc")


@njit(cache=True)
def history_row(n, D, start, pj, image, h, pfs, pfn, wc_disc, wc_wall, wc_fs, wc_fn, WL,
                sides, side_start, side_axis, shares, platens, platen_inset, has_box, weight, row):
    # one pass over the pairs: their sums alone (9–12) before the walls join them (2–5)
    s = np.zeros((2, 2))
    ndd, wxx, wyy = pair_stress_sum(n, D, start, pj, image, h, pfs, pfn, weight, s)
    pxx = s[0, 0]
    pyy = s[1, 1]
    ndw = wall_stress_sum(D, wc_disc, wc_wall, wc_fs, wc_fn, WL, s)
    if has_box:
        w, h = boundary_dimensions(D, sides, side_start, side_axis, shares, WL, platens, platen_inset)
    else:
        w = np.nan
        h = np.nan
    ke = 0.0
    py = 0.0
    for i in range(n):
        if D[INV_MASS, i] > 0.0:
            ke += 0.5 * ((D[VX, i] ** 2 + D[VY, i] ** 2) / D[INV_MASS, i] + D[SPIN, i] ** 2 / D[INV_INERTIA, i])
            py += abs(D[VY, i]) / D[INV_MASS, i]
    row[0] = w
    row[1] = h
    row[2] = s[0, 0]
    row[3] = s[0, 1]
    row[4] = s[1, 0]
    row[5] = s[1, 1]
    row[6] = ndd
    row[7] = ndw
    row[8] = ke
    row[9] = pxx
    row[10] = pyy
    row[11] = wxx
    row[12] = wyy
    row[13] = py
    for k in range(WL.shape[1]):
        row[NFIXED + 4 * k] = WL[W_FX, k]
        row[NFIXED + 1 + 4 * k] = WL[W_FY, k]
        row[NFIXED + 2 + 4 * k] = WL[W_XC, k]
        row[NFIXED + 3 + 4 * k] = WL[W_YC, k]
