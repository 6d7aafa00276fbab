"""The periodic cell, compiled (issue 12, point 1; docs/periodic.md).

The cell is the parallelogram spanned by the columns a₁, a₂ of the cell matrix h
(x = h·s, s the fractional coordinates in [0, 1)²).  It deforms homogeneously with
a velocity gradient L, ḣ = L·h (the formulation of YADE's periodic cell: Šmilauer
et al., *Yade documentation*, "Periodic boundary conditions", and its
PeriTriaxController; also Thornton 2000's periodic cell):

* disc velocities are **fluctuations** u about the mean field L·x: a disc moves by
  x ← x + (u + L·x)Δt, so every contact sees the relative velocity
  Δu + L·d (d the branch vector, image included), and the damping acts on the
  fluctuation only (it does not resist the cell's deformation).  Within a cycle
  call the state is the total velocity w = u + L·x (YADE's form: there the bodies'
  velocities are total ones): the contact pass reads it, Δu + L·d = w_j − w_i + L·h·k,
  so only the pairs across a side (k ≠ 0) have a mean-field term; the motion reads
  u = w − L·x (:func:`fluctuation`) and stores w; u is written out at the call's end
  (:func:`write_fluctuations`), and w refilled at its start where u or x were set
  since (:func:`refresh_total_velocities`);
* a pair is listed with the **image** k ∈ {−1, 0, 1}² of its second disc, so that
  its branch vector is d = x_j + h·k − x_i: the minimum image, found on a grid in
  fractional coordinates (any shape of cell, sheared or not);
* discs are wrapped into the cell (s ← s − ⌊s⌋) when the list is rebuilt, and
  only then, so that the images of listed pairs stay valid between builds.

The stress the controller reads is the Love–Weber average over the cell area
det h (thesis eq. 4.13), summed per thread in the contact pass; the controller
(:func:`cell_control`) then sets L for the next step, component by component.
"""

import numpy as np
from numba import njit

from balldem.kernels.contact2d import pair_contact, pair_rows
from balldem.kernels.intrinsics import fused_multiply_add
from balldem.kernels.layout import (E_CONTACT_DAMPING, E_FRICTION, FIX_X, FIX_Y, RADIUS, SPIN, VX, VX_TOTAL, VY, VY_TOTAL, X, X_REF, Y,
                                    Y_REF)
from balldem.kernels.neighbours2d import bin_order, carry_pair_values

#: the component modes of the mixed control
STRAIN_RATE, STRESS = 0, 1
#: per-thread sums written by the contact pass: Σ l_a f_b (xx, xy, yx, yy) of the elastic
#: forces, the stiffness sums of the three controlled components (xx, yy, xy), and the
#: power of the mean field on the whole contact forces, Σ f·(L·d)
S_XX, S_XY, S_YX, S_YY, K_XX, K_YY, K_XY, S_WORK = range(8)
NSUMS = 8
#: the cell's status vector: consecutive cycles within tolerance, then the
#: last measured stress (xx, xy, yx, yy over det h), stiffnesses (xx, yy, xy) and the
#: integral terms of the held components' rates (xx, yy, xy)
C_WITHIN, C_SXX, C_SXY, C_SYX, C_SYY, C_KXX, C_KYY, C_KXY, C_IXX, C_IYY, C_IXY = range(11)
NSTATUS = 11
#: the controller acts (and the contact pass sums the cell's stress) every this many steps ...
CONTROL_EVERY = 4
#: the integral gain of the controller, a fraction of its proportional gain per control step
INTEGRAL_GAIN = 0.1
#: ... and sums the affine stiffness of its gain every this many
STIFFNESS_EVERY = 16


@njit(cache=True)
def wrap_into_cell(n, D, h):
    """Moves every disc centre into the cell (s ← s − ⌊s⌋), its reference position
    with it."""
    det = h[0, 0] * h[1, 1] - h[0, 1] * h[1, 0]
    i00 = h[1, 1] / det
    i01 = -h[0, 1] / det
    i10 = -h[1, 0] / det
    i11 = h[0, 0] / det
    for i in range(n):
        x = D[X, i]
        y = D[Y, i]
        s1 = i00 * x + i01 * y
        s2 = i10 * x + i11 * y
        f1 = np.floor(s1)
        f2 = np.floor(s2)
        if f1 != 0.0 or f2 != 0.0:
            D[X, i] = x - h[0, 0] * f1 - h[0, 1] * f2
            D[Y, i] = y - h[1, 0] * f1 - h[1, 1] * f2


@njit(cache=True, inline="always")
def total_velocity(ux, uy, x, y, l00, l01, l10, l11):
    """The total velocity w = u + L·x of a disc at x with fluctuation u (two fused
    multiply-adds a component): what the motion stores and the contact pass reads."""
    return (fused_multiply_add(l01, y, fused_multiply_add(l00, x, ux)),
            fused_multiply_add(l11, y, fused_multiply_add(l10, x, uy)))


@njit(cache=True, inline="always")
def fluctuation(wx, wy, x, y, l00, l01, l10, l11):
    """The fluctuation u = w − L·x of a disc at x with total velocity w: how the motion
    reads a disc's velocity (this one expression, in the motion, :func:`write_fluctuations`
    and :func:`refresh_total_velocities`, rounded the same in each: a run split into calls
    goes on as one, bit for bit)."""
    return (fused_multiply_add(-l01, y, fused_multiply_add(-l00, x, wx)),
            fused_multiply_add(-l11, y, fused_multiply_add(-l10, x, wy)))


@njit(cache=True, fastmath={"nsz", "contract"})
def refresh_total_velocities(n, D, L):
    """At the start of a cycle call: where the rows ``VX_TOTAL``, ``VY_TOTAL`` still hold
    the total velocity of the disc's fluctuation u (VX, VY: ``fluctuation(w) == u`` bit for
    bit, as :func:`write_fluctuations` left them), they are kept; elsewhere (u or x set since,
    the disc wrapped into the cell at a rebuild, a file without the rows) w ← u + L·x.
    Returns how many discs were refilled.

    The motion's state in the cell is w (it reads u = w − L·x and stores w): storing u as
    well every step would cost two more rows of memory traffic a step (about 2 % of a
    step at 10⁵ discs, docs/performance.md)."""
    l00 = L[0, 0]
    l01 = L[0, 1]
    l10 = L[1, 0]
    l11 = L[1, 1]
    count = 0
    for i in range(n):
        ux, uy = fluctuation(D[VX_TOTAL, i], D[VY_TOTAL, i], D[X, i], D[Y, i], l00, l01, l10, l11)
        if not (ux == D[VX, i] and uy == D[VY, i]):
            D[VX_TOTAL, i], D[VY_TOTAL, i] = total_velocity(D[VX, i], D[VY, i], D[X, i], D[Y, i], l00, l01, l10, l11)
            count += 1
    return count


@njit(cache=True, fastmath={"nsz", "contract"})
def write_fluctuations(n, D, fix, L):
    """At the end of a cycle call: the fluctuations u = w − L·x into the rows VX, VY (what
    the user, the writers and the energy guard read), 0 on the fixed components (as the
    motion makes them)."""
    l00 = L[0, 0]
    l01 = L[0, 1]
    l10 = L[1, 0]
    l11 = L[1, 1]
    for i in range(n):
        ux, uy = fluctuation(D[VX_TOTAL, i], D[VY_TOTAL, i], D[X, i], D[Y, i], l00, l01, l10, l11)
        flags = fix[i]
        D[VX, i] = 0.0 if flags & FIX_X else ux
        D[VY, i] = 0.0 if flags & FIX_Y else uy


@njit(cache=True)
def cell_bins(h, cell_size):
    """Bins of the fractional grid along s₁ and s₂: the distance between the lines of
    constant s₁ is det h / ‖a₂‖ (likewise for s₂), divided into bins at least
    ``cell_size`` wide."""
    det = abs(h[0, 0] * h[1, 1] - h[0, 1] * h[1, 0])
    len1 = np.sqrt(h[0, 0] ** 2 + h[1, 0] ** 2)
    len2 = np.sqrt(h[0, 1] ** 2 + h[1, 1] ** 2)
    return int(det / len2 / cell_size), int(det / len1 / cell_size)


@njit(cache=True)
def _grid(n, D, h, n1, n2):
    det = h[0, 0] * h[1, 1] - h[0, 1] * h[1, 0]
    i00 = h[1, 1] / det
    i01 = -h[0, 1] / det
    i10 = -h[1, 0] / det
    i11 = h[0, 0] / det
    cell_of = np.empty(n, np.int64)
    for i in range(n):
        s1 = i00 * D[X, i] + i01 * D[Y, i]
        s2 = i10 * D[X, i] + i11 * D[Y, i]
        b1 = min(max(int(s1 * n1), 0), n1 - 1)
        b2 = min(max(int(s2 * n2), 0), n2 - 1)
        cell_of[i] = b2 * n1 + b1
    counts, order = bin_order(cell_of, n1 * n2)
    return cell_of, counts, order


@njit(cache=True, inline="always")
def wrap_bin(g, nbins):
    """Bin g of a periodic row of ``nbins`` (g may be −1 or nbins) and the image it is
    reached through (−1, 0, 1); also the placement's grid (:mod:`balldem.kernels.placement2d`)."""
    if g < 0:
        return g + nbins, -1
    if g >= nbins:
        return g - nbins, 1
    return g, 0


@njit(cache=True)
def _scan(n, D, h, skin, n1, n2, cell_of, cell_start, order, start, pj, image, fill):
    """Count (fill=False) or write (fill=True) the neighbours j > i of every disc,
    with the image of j; n1, n2 ≥ 3, so each disc appears once among the nine bins."""
    for i in range(n):
        xi = D[X, i]
        yi = D[Y, i]
        ri = D[RADIUS, i]
        c = cell_of[i]
        b1 = c % n1
        b2 = c // n1
        m = start[i] if fill else 0
        for o2 in range(-1, 2):
            g2, k2 = wrap_bin(b2 + o2, n2)
            for o1 in range(-1, 2):
                g1, k1 = wrap_bin(b1 + o1, n1)
                g = g2 * n1 + g1
                for q in range(cell_start[g], cell_start[g + 1]):
                    j = order[q]
                    if j <= i:
                        continue
                    dx = D[X, j] + h[0, 0] * k1 + h[0, 1] * k2 - xi
                    dy = D[Y, j] + h[1, 0] * k1 + h[1, 1] * k2 - yi
                    reach = ri + D[RADIUS, j] + skin
                    if dx * dx + dy * dy < reach * reach:
                        if fill:
                            pj[m] = j
                            image[0, m] = k1
                            image[1, m] = k2
                        m += 1
        if fill:
            # insertion sort of the (short) row by j, the images moving with it
            for a in range(start[i] + 1, m):
                v = pj[a]
                v1 = image[0, a]
                v2 = image[1, a]
                b = a - 1
                while b >= start[i] and pj[b] > v:
                    pj[b + 1] = pj[b]
                    image[0, b + 1] = image[0, b]
                    image[1, b + 1] = image[1, b]
                    b -= 1
                pj[b + 1] = v
                image[0, b + 1] = v1
                image[1, b + 1] = v2
        else:
            start[i + 1] = m


@njit(cache=True)
def build_cell_pairs(n, D, h, skin, n1, n2, old_start, old_pj, old_fs, old_fn):
    """The CSR neighbour list of a periodic cell with the image of each pair (after
    wrapping the discs into the cell); the forces of pairs (i, j) in the old list are
    carried over (a pair has one image at a time: the cell is at least three bins
    across, each wider than the reach)."""
    wrap_into_cell(n, D, h)
    cell_of, cell_start, order = _grid(n, D, h, n1, n2)
    start = np.zeros(n + 1, np.int64)
    pj = np.empty(0, np.int32)
    image = np.empty((2, 0), np.int8)
    _scan(n, D, h, skin, n1, n2, cell_of, cell_start, order, start, pj, image, False)
    for i in range(n):
        start[i + 1] += start[i]
    pj = np.empty(start[n], np.int32)
    image = np.empty((2, start[n]), np.int8)
    _scan(n, D, h, skin, n1, n2, cell_of, cell_start, order, start, pj, image, True)
    pfs = carry_pair_values(n, old_start, old_pj, old_fs, start, pj)
    pfn = carry_pair_values(n, old_start, old_pj, old_fn, start, pj)
    for i in range(n):
        D[X_REF, i] = D[X, i]
        D[Y_REF, i] = D[Y, i]
    return start, pj, image, pfs, pfn


@njit(cache=True)
def advance_cell(cell, dt, f):
    """The cell's step, before the motion of the discs: L ← the controller's L for
    this step (``vel_next``, set at the end of the last cycle), h ← h + L·h·Δt
    (ḣ = L·h), and into ``f`` the deformation since the last neighbour build,
    F = h·h_ref⁻¹ (the discs' reference positions move with it).  Returns the area
    det h before the step: the area of this cycle's stress sums."""
    h = cell.h
    L = cell.vel
    area = h[0, 0] * h[1, 1] - h[0, 1] * h[1, 0]
    for a in range(2):
        for b in range(2):
            L[a, b] = cell.vel_next[a, b]
    h00 = h[0, 0] + (L[0, 0] * h[0, 0] + L[0, 1] * h[1, 0]) * dt
    h01 = h[0, 1] + (L[0, 0] * h[0, 1] + L[0, 1] * h[1, 1]) * dt
    h10 = h[1, 0] + (L[1, 0] * h[0, 0] + L[1, 1] * h[1, 0]) * dt
    h11 = h[1, 1] + (L[1, 0] * h[0, 1] + L[1, 1] * h[1, 1]) * dt
    h[0, 0] = h00
    h[0, 1] = h01
    h[1, 0] = h10
    h[1, 1] = h11
    deformation_since_build(cell, f)
    return area


@njit(cache=True)
def cell_control(cell, nt, dt, sample, new_stiffness, area, track_energy):
    """The mixed controller (after the motion): returns the work the cell did on the
    discs in this step and, on its control steps (``sample``: every
    :data:`CONTROL_EVERY` steps, counted from the model's first step), reads the
    stress from the per-thread sums and sets the velocity gradient of the next steps
    (``vel_next``) component by component.

    The stress is the Love–Weber sum Σ_c d ⊗ f (thesis eq. 4.13) of this cycle's
    elastic contact forces over the cell area ``area`` (det h of this cycle), summed
    in the contact pass: :func:`balldem.measure.stress_tensor`'s, to round-off.  The
    work is −Σ_c f·(L·d) Δt over the whole contact forces (dashpots included: they
    dissipate the mean field's motion too), summed in the same pass with the L of the
    last step (first order in Δt, as the rest of the energy balance).

    For a component c = xx, yy, xy:

    * strain rate prescribed: L_c = −ε̇_c (compression positive, ε_xy tensorial and
      L symmetric, so the cell does not spin);
    * stress held: L_c = g·(σ_c − σ*_c)/(K_c M Δt), ``abs(L_c)`` ≤ the cap, with K_c the
      affine stiffness of the contacts for that component, (1/A) Σ (k_n a_n² + k_s a_t²),
      a_n = n·E_c·d, a_t = t·E_c·d (E_c the unit strain of the component): over the
      M = :data:`CONTROL_EVERY` steps it acts, the strain that removes the error if
      the discs followed the cell affinely, times the gain g < 1.  The stress answers
      an affine step at once (every disc moves with the cell) and the non-affine
      relaxation only softens it; the rate set from one control step's stress acts
      until the next, whose stress has seen M − 1 of its steps, so the error follows
      e₊₁ = e − g(1 − 1/M)e − (g/M)e₋₁ at worst, which decays for every 0 < g < 1 (the
      servo walls' argument, :mod:`balldem.model.servo`); K = 0 (no contact)
      compresses or extends at the cap.  An integral term, :data:`INTEGRAL_GAIN` of
      the proportional one added up over the control steps, supplies the rate that a
      steady loading needs (a held side following the dilatancy of a prescribed one),
      so that no steady error is needed to make it (a proportional-integral control
      in velocity form; bounded by the cap).  Summing the stress only on the control
      steps saves about a tenth of a step (docs/performance.md).  (The derivation of PFC's servo gain, here per component
      of the cell; YADE's PeriTriaxController uses the same stiffness estimate.)

    K is summed every :data:`STIFFNESS_EVERY` steps (``new_stiffness``; counted from
    the model's first step, so a restarted run sums on the same steps) and kept in
    between: it only sets the gain.
    """
    h = cell.h
    nxt = cell.vel_next
    sums = cell.sums
    st = cell.status
    acc = np.zeros(NSUMS)
    for t in range(nt):
        for q in range(NSUMS):
            acc[q] += sums[t, q]
            sums[t, q] = 0.0
    # the cell's work on the discs: exact with energy tracking (the power summed every step), else the
    # energy guard's estimate −M Δt L : Σ d ⊗ f from the control steps' stress (its margin is ample)
    L = cell.vel
    work = -acc[S_WORK] * dt if track_energy else 0.0
    if not sample:
        return work
    if not track_energy:
        work = -CONTROL_EVERY * dt * (L[0, 0] * acc[S_XX] + L[0, 1] * acc[S_YX] + L[1, 0] * acc[S_XY]
                                      + L[1, 1] * acc[S_YY])
    sxx = acc[S_XX] / area
    syy = acc[S_YY] / area
    sxy = 0.5 * (acc[S_XY] + acc[S_YX]) / area
    st[C_SXX] = sxx
    st[C_SXY] = acc[S_XY] / area
    st[C_SYX] = acc[S_YX] / area
    st[C_SYY] = syy
    if new_stiffness:
        st[C_KXX] = acc[K_XX] / area
        st[C_KYY] = acc[K_YY] / area
        st[C_KXY] = acc[K_XY] / area
    cap = cell.max_rate
    if cap == 0.0:
        # the default cap, from the present cell (a function of the state alone, so that
        # a run split into calls or restarted goes on as one)
        size = max(np.sqrt(h[0, 0] ** 2 + h[1, 0] ** 2), np.sqrt(h[0, 1] ** 2 + h[1, 1] ** 2))
        cap = max(cell.cap_speed / size, cell.rate_floor)
    within = True
    rates = np.zeros(3)
    for c in range(3):
        if cell.mode[c] == STRAIN_RATE:
            rates[c] = -cell.target[c]
            continue
        sigma = sxx if c == 0 else (syy if c == 1 else sxy)
        err = sigma - cell.target[c]
        if abs(err) > cell.tolerance * cell.scale:
            within = False
        k = st[C_KXX + c]
        if k > 0.0:
            p = cell.gain * err / (k * dt * CONTROL_EVERY)
            # the integral term: the rate a steady loading needs (the dilatancy a held side follows),
            # so that the proportional term need not keep an error to make it; bounded by the cap
            i = min(max(st[C_IXX + c] + INTEGRAL_GAIN * p, -cap), cap)
            st[C_IXX + c] = i
            r = p + i
        else:
            r = cap if err > 0.0 else -cap
        if r > cap:
            r = cap
        elif r < -cap:
            r = -cap
        rates[c] = r
    st[C_WITHIN] = st[C_WITHIN] + CONTROL_EVERY if within else 0.0
    nxt[0, 0] = rates[0]
    nxt[1, 1] = rates[1]
    nxt[0, 1] = rates[2]
    nxt[1, 0] = rates[2]
    return work


@njit(cache=True)
def deformation_since_build(cell, f):
    """F = h·h_ref⁻¹ into ``f``: the deformation of the cell since the last neighbour
    build, which carries the discs' reference positions (the rebuild test compares a
    disc with F·x_ref, so that it sees the fluctuations alone)."""
    h = cell.h
    r = cell.h_ref
    det = r[0, 0] * r[1, 1] - r[0, 1] * r[1, 0]
    i00 = r[1, 1] / det
    i01 = -r[0, 1] / det
    i10 = -r[1, 0] / det
    i11 = r[0, 0] / det
    f[0, 0] = h[0, 0] * i00 + h[0, 1] * i10
    f[0, 1] = h[0, 0] * i01 + h[0, 1] * i11
    f[1, 0] = h[1, 0] * i00 + h[1, 1] * i10
    f[1, 1] = h[1, 0] * i01 + h[1, 1] * i11


@njit(cache=True)
def affine_since_build(cell, f):
    """The largest relative displacement the cell's deformation since the last
    neighbour build can give two discs a reach apart: ‖F − I‖ × reach, F = h·h_ref⁻¹
    as :func:`deformation_since_build` gave it this cycle (the Frobenius norm bounds
    the operator norm)."""
    f00 = f[0, 0] - 1.0
    f01 = f[0, 1]
    f10 = f[1, 0]
    f11 = f[1, 1] - 1.0
    return np.sqrt(f00 * f00 + f01 * f01 + f10 * f10 + f11 * f11) * cell.reach


@njit(cache=True)
def split_image_pairs(n, start, pj, image):
    """The half list's pairs across a side (image k ≠ 0) apart from the others: a copy of
    ``pj`` with those entries −1 (which the box's loop, :func:`balldem.kernels.contact2d.pair_rows`,
    skips), their list entries and their rows, in the list's order.  About one pair in a
    hundred at 10⁵ discs; :func:`cell_pairs_range` runs them after the rest."""
    count = 0
    for k in range(pj.shape[0]):
        if image[0, k] != 0 or image[1, k] != 0:
            count += 1
    plain = pj.copy()
    entries = np.empty(count, np.int64)
    rows = np.empty(count, np.int64)
    count = 0
    for i in range(n):
        for k in range(start[i], start[i + 1]):
            if image[0, k] != 0 or image[1, k] != 0:
                plain[k] = -1
                entries[count] = k
                rows[count] = i
                count += 1
    return plain, entries, rows


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _plain_rows(i0, i1, D, dtype, start, pj, pfs, pfn, KN, KS, MU, COH, dt, beta, out, track_energy, overlap_limit,
                bad, acc):
    """The pairs inside the cell (``pj`` with the others −1, :func:`split_image_pairs`) of rows
    i0 ≤ i < i1: the box's loop on the total velocities, without the cell's sums (each
    variant its own compiled function, so that the common one compiles as the box's does)."""
    return pair_rows(i0, i1, VX_TOTAL, VY_TOTAL, D, dtype, start, pj, pfs, pfn, KN, KS, MU, COH, dt, beta, out,
                     track_energy, overlap_limit, bad, False, False, acc)


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _plain_rows_summing(i0, i1, D, dtype, start, pj, pfs, pfn, KN, KS, MU, COH, dt, beta, out, track_energy,
                        overlap_limit, bad, pair_stress, stiffness, acc):
    """:func:`_plain_rows` with the sums asked (bit 1: the stress, bit 2: the stiffness)
    compiled in."""
    if pair_stress:
        if stiffness:
            return pair_rows(i0, i1, VX_TOTAL, VY_TOTAL, D, dtype, start, pj, pfs, pfn, KN, KS, MU, COH, dt, beta, out,
                             track_energy, overlap_limit, bad, True, True, acc)
        return pair_rows(i0, i1, VX_TOTAL, VY_TOTAL, D, dtype, start, pj, pfs, pfn, KN, KS, MU, COH, dt, beta, out,
                         track_energy, overlap_limit, bad, True, False, acc)
    return pair_rows(i0, i1, VX_TOTAL, VY_TOTAL, D, dtype, start, pj, pfs, pfn, KN, KS, MU, COH, dt, beta, out,
                     track_energy, overlap_limit, bad, False, True, acc)


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _image_pairs(q0, q1, entries, rows, D, dtype, pj, image, pfs, pfn, KN, KS, MU, COH, dt, beta, out, track_energy,
                 overlap_limit, bad, cellmat, sums, acc):
    """The pairs across a side q0 ≤ q < q1 of :func:`split_image_pairs`'s lists (list entry
    ``entries[q]``, row ``rows[q]``): d = x_j + h·k − x_i and the relative velocity
    w_j − w_i + L·h·k (``cellmat``: h and L, eight numbers); ``acc`` as
    :func:`balldem.kernels.contact2d.pair_rows`'s with the image pairs' power Σ f·(L·h·k) last."""
    e_fric, e_damp, sxx, sxy, syx, syy, kxx, kyy, kxy, pw = acc
    h00, h01, h10, h11, l00, l01, l10, l11 = cellmat
    pair_stress = sums & 1
    disc_stress = sums & 4
    stiffness = sums & 2
    for q in range(q0, q1):
        k = entries[q]
        i = rows[q]
        j = pj[k]
        if j < 0:
            continue  # never taken: no negative-index wrap-around through j (contact2d.pair_rows)
        ri = D[RADIUS, i]
        sx = h00 * image[0, k] + h01 * image[1, k]  # the image's shift h·k and velocity L·h·k
        sy = h10 * image[0, k] + h11 * image[1, k]
        dx = (D[X, j] - D[X, i]) + sx
        dy = (D[Y, j] - D[Y, i]) + sy
        ax = l00 * sx + l01 * sy
        ay = l10 * sx + l11 * sy
        rj = D[RADIUS, j]
        rs = ri + rj
        d2 = dx * dx + dy * dy
        if d2 >= rs * rs:
            pfs[k] = 0.0
            pfn[k] = 0.0
            continue
        nx, ny, u, kn, ks, fn, fs, fx, fy, fst, ai, aj, de_fric, de_damp = pair_contact(
            k, j, d2, dx, dy, rs, ri, rj, D[SPIN, i], dtype[i], D[VX_TOTAL, j] - D[VX_TOTAL, i] + ax,
            D[VY_TOTAL, j] - D[VY_TOTAL, i] + ay, D, dtype, pfs, pfn, KN, KS, MU, COH, dt, beta, track_energy)
        e_fric += de_fric
        e_damp += de_damp
        if u > overlap_limit * min(ri, rj):
            bad[0] = k + 1
        out[0, j] += fx
        out[1, j] += fy
        out[2, j] -= aj * fst
        out[0, i] -= fx
        out[1, i] -= fy
        out[2, i] -= ai * fst
        pw += fx * ax + fy * ay
        if pair_stress:
            ex = fn * nx - fs * ny
            ey = fn * ny + fs * nx
            sxx += dx * ex
            sxy += dx * ey
            syx += dy * ex
            syy += dy * ey
        elif disc_stress:
            sxx += sx * fx
            sxy += sx * fy
            syx += sy * fx
            syy += sy * fy
        if stiffness:
            kxx += (kn * nx * nx + ks * ny * ny) * dx * dx
            kyy += (kn * ny * ny + ks * nx * nx) * dy * dy
            an = nx * dy + ny * dx
            at = -ny * dy + nx * dx
            kxy += 0.5 * (kn * an * an + ks * at * at)
    return e_fric, e_damp, sxx, sxy, syx, syy, kxx, kyy, kxy, pw


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def cell_pairs_range(i0, i1, D, dtype, start, pj, image, plain_pj, image_entries, image_rows, pfs, pfn, KN, KS, MU,
                     COH, dt, beta, out, energy, track_energy, overlap_limit, bad, h, L, csum, sums):
    """:func:`balldem.kernels.contact2d.disc_pairs_range` in the periodic cell: the
    branch vector reaches the image of j, d = x_j + h·k − x_i, and the relative velocity
    is that of the total velocities, w_j − w_i + L·h·k, with w = u + L·x the rows
    ``VX_TOTAL``, ``VY_TOTAL`` (the motion writes them, :func:`refresh_total_velocities` at a
    call's start): equal to Δu + L·d (the fluctuations u and the mean field), but a pair
    inside the cell (k = 0) has no mean-field term.  So the rows i0 ≤ i < i1 run the box's
    loop (:func:`balldem.kernels.contact2d.pair_rows`) over the pairs inside the cell
    (``plain_pj``: the list with the others −1), with only the sums asked compiled in, and
    then the pairs across a side of the same rows (``image_entries``, ``image_rows``,
    in order; :func:`split_image_pairs`), about one in a hundred at 10⁵ discs.

    What it sums into ``csum`` for the cell (the rest of each sum is the motion's,
    :func:`balldem.kernels.motion2d.cell_motion`; the forces on i and j being opposite,
    Σ_c d ⊗ f = Σ_i x_i ⊗ F_i + Σ_c (h·k) ⊗ f, F_i the contact force on disc i):

    * every step, the image pairs' share of the mean field's power Σ f·(L·d), Σ f·(L·h·k);
    * with bit 1 of ``sums`` (the controller's steps, contact dashpots on): the Love–Weber
      sums Σ d ⊗ f of the elastic forces on the second discs, pair by pair (as the
      measurements; the dashpots would make the control noisy);
    * with bit 4 (the controller's steps, no contact dashpots, β = 0: the whole force is
      the elastic one): the image pairs' share Σ (h·k) ⊗ f of the same sums;
    * with bit 2 (the stiffness schedule): the affine stiffness sums
      k_n a_n² + k_s a_t² per component (a_n = n·E_c·d, a_t = t·E_c·d, ½ for xy); see
      :func:`cell_control`.

    Each sum takes the pairs inside the cell in the list's order, then those across a
    side in theirs; so do the forces on each disc."""
    pair_stress = sums & 1
    stiffness = sums & 2
    # read once: the compiler can't tell the force buffer from h and L, and would reload them after each store
    cellmat = (h[0, 0], h[0, 1], h[1, 0], h[1, 1], L[0, 0], L[0, 1], L[1, 0], L[1, 1])
    zero = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if pair_stress or stiffness:
        e_fric, e_damp, sxx, sxy, syx, syy, kxx, kyy, kxy = _plain_rows_summing(
            i0, i1, D, dtype, start, plain_pj, pfs, pfn, KN, KS, MU, COH, dt, beta, out, track_energy, overlap_limit,
            bad, pair_stress, stiffness, zero)
    else:
        e_fric, e_damp, sxx, sxy, syx, syy, kxx, kyy, kxy = _plain_rows(
            i0, i1, D, dtype, start, plain_pj, pfs, pfn, KN, KS, MU, COH, dt, beta, out, track_energy, overlap_limit,
            bad, zero)
    q0 = np.searchsorted(image_rows, i0)
    q1 = np.searchsorted(image_rows, i1)
    e_fric, e_damp, sxx, sxy, syx, syy, kxx, kyy, kxy, pw = _image_pairs(
        q0, q1, image_entries, image_rows, D, dtype, pj, image, pfs, pfn, KN, KS, MU, COH, dt, beta, out,
        track_energy, overlap_limit, bad, cellmat, sums, (e_fric, e_damp, sxx, sxy, syx, syy, kxx, kyy, kxy, 0.0))
    csum[S_XX] += sxx
    csum[S_XY] += sxy
    csum[S_YX] += syx
    csum[S_YY] += syy
    csum[K_XX] += kxx
    csum[K_YY] += kyy
    csum[K_XY] += kxy
    csum[S_WORK] += pw
    if track_energy:
        energy[E_FRICTION] += e_fric
        energy[E_CONTACT_DAMPING] += e_damp
