"""The contact state: the neighbour lists and the persistent contact forces.

Disc–disc pairs are a compressed-row (CSR) Verlet list over slots: the pairs of
slot i are ``pj[start[i]:start[i+1]]`` (every j > i), each with its normal and
shear force ``pfn``, ``pfs`` (the shear force is incremental, Cundall & Strack
1979, so it lives as long as the pair is listed).  Disc–wall candidates are
parallel arrays ``wall_disc``, ``wall_index``, ``wall_fs``, ``wall_fn``, ordered by
disc then wall.  The lists are rebuilt (:mod:`balldem.kernels.neighbours2d`) when a
disc has moved more than half the skin; forces of pairs present in both lists are
carried over.

In a periodic cell each pair also carries the image k of its second disc,
``image`` (2, pairs) int8, the branch vector being x_j + h·k − x_i
(:mod:`balldem.kernels.cell2d`); outside one it is empty, (2, 0).

With rolling resistance on (docs/engine.md, "Rolling resistance") each pair and each
disc–wall candidate also carries its rolling moment, ``pmr`` and ``wall_mr`` (the
moment on the lower slot, resp. the disc), carried over, permuted and saved exactly as
the shear force is.  With it off these arrays are empty (every rolling moment zero).

Nothing outside this class writes these arrays, except the compiled cycle, which
receives them as :class:`PairKernel` and :class:`WallContactKernel` bundles.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from balldem.kernels import layout as L
from balldem.kernels.cell2d import build_cell_pairs
from balldem.kernels.contact2d import closest_point_on_wall
from balldem.kernels.neighbours2d import (
    balanced_chunks, build_disc_pairs, build_wall_pairs, carry_pair_values, carry_wall_values,
)

CONTACT_DTYPE = np.dtype([
    ("disc1", "i8"), ("disc2", "i8"), ("x", "f8"), ("y", "f8"), ("nx", "f8"), ("ny", "f8"),
    ("overlap", "f8"), ("fn", "f8"), ("fs", "f8"), ("sliding", "?"), ("lx", "f8"), ("ly", "f8"),
])

WALL_CONTACT_DTYPE = np.dtype([
    ("disc", "i8"), ("wall", "U16"), ("x", "f8"), ("y", "f8"), ("nx", "f8"), ("ny", "f8"),
    ("overlap", "f8"), ("fn", "f8"), ("fs", "f8"), ("sliding", "?"),
])

_ARRAYS = ("start", "pj", "pfs", "pfn", "wall_disc", "wall_index", "wall_fs", "wall_fn")
#: arrays added later (absent from older restart files: empty, no rolling moments)
_LATER_ARRAYS = ("pmr", "wall_mr", "image")


class PairKernel(NamedTuple):
    """The disc–disc list as the compiled cycle reads it."""

    start: np.ndarray  # (n + 1,) int64
    pj: np.ndarray  # (pairs,) int32
    fs: np.ndarray  # (pairs,) shear force along t = (−n_y, n_x), n from the lower slot to the higher
    fn: np.ndarray  # (pairs,) normal force, compression positive
    chunks: np.ndarray  # (threads + 1,) slot ranges of about equal pair counts
    mr: np.ndarray  # (pairs,) rolling moment on the lower slot (on the other −mr); (0,) with rolling off
    image: np.ndarray  # (2, pairs) int8 image of the higher slot in a periodic cell; (2, 0) otherwise


class WallContactKernel(NamedTuple):
    disc: np.ndarray  # (m,) int32 slots
    wall: np.ndarray  # (m,) int32 wall indices
    fs: np.ndarray
    fn: np.ndarray
    mr: np.ndarray  # (m,) rolling moment on the disc; (0,) with rolling off


class ContactLists:
    """Neighbour lists and contact forces of a model (see the module docstring)."""

    def __init__(self):
        self.start = np.zeros(1, np.int64)
        self.pj = np.zeros(0, np.int32)
        self.pfs = np.zeros(0)
        self.pfn = np.zeros(0)
        self.wall_disc = np.zeros(0, np.int32)
        self.wall_index = np.zeros(0, np.int32)
        self.wall_fs = np.zeros(0)
        self.wall_fn = np.zeros(0)
        self.pmr = np.zeros(0)
        self.wall_mr = np.zeros(0)
        self.image = np.zeros((2, 0), np.int8)
        self.chunks = np.zeros(2, np.int64)
        self.stale = True
        self.rebuilds = 0

    def current_for(self, n):
        """True when the lists are up to date for ``n`` discs."""
        return not self.stale and self.start.shape[0] == n + 1

    def pairs(self) -> PairKernel:
        return PairKernel(self.start, self.pj, self.pfs, self.pfn, self.chunks, self.pmr, self.image)

    def wall_contacts(self) -> WallContactKernel:
        return WallContactKernel(self.wall_disc, self.wall_index, self.wall_fs, self.wall_fn, self.wall_mr)

    def set_rolling(self, on):
        """Size the rolling-moment arrays for rolling resistance ``on`` (zero moments
        for contacts that had none), or empty them when it is off."""
        if on:
            if self.pmr.shape[0] != self.pj.shape[0]:
                self.pmr = np.zeros(self.pj.shape[0])
            if self.wall_mr.shape[0] != self.wall_disc.shape[0]:
                self.wall_mr = np.zeros(self.wall_disc.shape[0])
        else:
            if self.pmr.shape[0]:
                self.pmr = np.zeros(0)
            if self.wall_mr.shape[0]:
                self.wall_mr = np.zeros(0)

    def rebuild(self, n, D, walls_data, skin, threads, cell=None):
        """New lists from the positions (cell grid, Verlet skin), the forces of pairs
        in both lists carried over; the reference positions for the next rebuild
        test are set (inside the kernels); rolling moments, when in use, likewise.
        ``cell`` (a :class:`balldem.model.cell.PeriodicCell`, or None): the discs are
        wrapped into the cell and the pairs found through its images."""
        old = (self.start, self.pj, self.wall_disc, self.wall_index)
        if cell is None:
            self.start, self.pj, self.pfs, self.pfn = build_disc_pairs(n, D, skin, self.start, self.pj, self.pfs,
                                                                       self.pfn)
            self.image = np.zeros((2, 0), np.int8)
        else:
            n1, n2 = cell.bins(D, n, skin)
            self.start, self.pj, self.image, self.pfs, self.pfn = build_cell_pairs(
                n, D, cell.h, skin, n1, n2, self.start, self.pj, self.pfs, self.pfn)
            cell.built(D, n, skin)
        self.wall_disc, self.wall_index, self.wall_fs, self.wall_fn = build_wall_pairs(
            n, D, walls_data, skin, self.wall_disc, self.wall_index, self.wall_fs, self.wall_fn)
        if self.pmr.shape[0]:
            self.pmr = carry_pair_values(n, old[0], old[1], self.pmr, self.start, self.pj)
        if self.wall_mr.shape[0]:
            self.wall_mr = carry_wall_values(old[2], old[3], self.wall_mr, self.wall_disc, self.wall_index)
        self.chunks = balanced_chunks(self.start, threads)
        self.stale = False
        self.rebuilds += 1

    def permute(self, inv, n):
        """Re-index after the discs moved to new slots (``inv``: old slot -> new slot).

        The shear force of a pair is a scalar along t = (−n_y, n_x) with n from the
        lower to the higher slot; swapping the two discs flips both n and t, so the
        force on each disc, and the scalar, are unchanged: re-indexing alone carries
        the pairs over."""
        old_n = self.start.shape[0] - 1
        i = np.repeat(np.arange(old_n), np.diff(self.start))
        a, b = inv[i], inv[self.pj.astype(np.int64)]
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        order = np.lexsort((hi, lo))
        start = np.zeros(n + 1, np.int64)
        np.cumsum(np.bincount(lo, minlength=n), out=start[1:])
        self.start = start
        self.pj = hi[order].astype(np.int32)
        self.pfs = self.pfs[order].copy()
        self.pfn = self.pfn[order].copy()
        if self.pmr.shape[0]:
            self.pmr = self.pmr[order].copy()
        if self.image.shape[1]:
            # the image is that of the higher slot: a swapped pair sees the other side
            sign = np.where(a > b, -1, 1).astype(np.int8)
            self.image = (self.image * sign)[:, order].copy()

        d = inv[self.wall_disc.astype(np.int64)]
        order = np.lexsort((self.wall_index, d))
        self.wall_disc = d[order].astype(np.int32)
        self.wall_index = self.wall_index[order].copy()
        self.wall_fs = self.wall_fs[order].copy()
        self.wall_fn = self.wall_fn[order].copy()
        if self.wall_mr.shape[0]:
            self.wall_mr = self.wall_mr[order].copy()

    def remove_wall(self, k):
        """Drop the disc–wall candidates of wall ``k`` and renumber the walls after it
        (their shear forces are kept)."""
        keep = self.wall_index != k
        self.wall_disc = self.wall_disc[keep].copy()
        self.wall_fs = self.wall_fs[keep].copy()
        self.wall_fn = self.wall_fn[keep].copy()
        if self.wall_mr.shape[0]:
            self.wall_mr = self.wall_mr[keep].copy()
        w = self.wall_index[keep]
        self.wall_index = np.where(w > k, w - 1, w).astype(np.int32)

    def pair_slots(self, k):
        """(slot i, slot j) of list entry ``k``."""
        i = int(np.searchsorted(self.start, k, side="right") - 1)
        return i, int(self.pj[k])

    # ------------------------------------------------------------- records
    def count(self):
        """(disc–disc, disc–wall) contacts: listed pairs whose stored normal force (the
        force of the last cycle) is positive.  This is the one definition of a contact;
        :meth:`records` and :meth:`wall_records` list the same pairs."""
        return int(np.count_nonzero(self.pfn > 0)), int(np.count_nonzero(self.wall_fn > 0))

    def records(self, discs, sliding, h=None):
        """Disc–disc contacts (:meth:`count`) as :data:`CONTACT_DTYPE`, disc1 < disc2,
        the normal from disc1 to disc2 and the overlap from the current positions (it
        can be ≤ 0 for a pair that opened in the last motion step);
        ``sliding(fn, fs, type_i, type_j)`` marks contacts at the Coulomb limit.
        ``lx``, ``ly``: the branch vector from the centre of disc1 to that of disc2 —
        in a periodic cell (cell matrix ``h``) to the image of disc2 that touches
        disc1, so that it differs from the difference of the centres for a contact
        across the cell's edge; the contact point (x, y) is the one beside the
        lower slot's centre."""
        n = discs.n
        D = discs.D
        i = np.repeat(np.arange(n), np.diff(self.start))
        j = self.pj.astype(np.int64)
        dx = D[L.X, j] - D[L.X, i]
        dy = D[L.Y, j] - D[L.Y, i]
        if self.image.shape[1] and h is not None:
            kx, ky = self.image[0].astype(float), self.image[1].astype(float)
            dx = dx + h[0, 0] * kx + h[0, 1] * ky
            dy = dy + h[1, 0] * kx + h[1, 1] * ky
        d = np.hypot(dx, dy)
        u = D[L.RADIUS, i] + D[L.RADIUS, j] - d
        sel = self.pfn > 0  # a contact: a positive stored normal force (see count)
        i, j, dx, dy, d, u = i[sel], j[sel], dx[sel], dy[sel], d[sel], u[sel]
        out = np.zeros(i.size, CONTACT_DTYPE)
        nx, ny = dx / d, dy / d
        a = D[L.RADIUS, i] - 0.5 * u
        n1, n2 = discs.order[i] + 1, discs.order[j] + 1
        flip = n1 > n2  # report disc1 < disc2; the normal turns, the forces along n and t do not
        out["disc1"], out["disc2"] = np.where(flip, n2, n1), np.where(flip, n1, n2)
        out["x"], out["y"] = D[L.X, i] + a * nx, D[L.Y, i] + a * ny
        sign = np.where(flip, -1.0, 1.0)
        out["nx"], out["ny"], out["overlap"] = sign * nx, sign * ny, u
        out["lx"], out["ly"] = sign * dx, sign * dy
        out["fn"], out["fs"] = self.pfn[sel], self.pfs[sel]
        if i.size:
            out["sliding"] = sliding(out["fn"], out["fs"], discs.type_index[i], discs.type_index[j])
        return out

    def wall_records(self, discs, walls, sliding, wall_type_index):
        """Disc–wall contacts (:meth:`count`) as :data:`WALL_CONTACT_DTYPE`, the normal
        from the wall to the disc, the overlap from the current positions."""
        D = discs.D
        WL = walls.data
        rows = []
        slots = []
        for k in range(self.wall_disc.size):
            i = int(self.wall_disc[k])
            w = int(self.wall_index[k])
            px, py = closest_point_on_wall(WL, w, D[L.X, i], D[L.Y, i])
            dx, dy = D[L.X, i] - px, D[L.Y, i] - py
            d = float(np.hypot(dx, dy))
            u = D[L.RADIUS, i] - d
            if not self.wall_fn[k] > 0 or d == 0:
                continue
            nx, ny = dx / d, dy / d
            a = D[L.RADIUS, i] - 0.5 * u
            rows.append((discs.number(i), walls.names[w], D[L.X, i] - a * nx, D[L.Y, i] - a * ny, nx, ny, u,
                         self.wall_fn[k], self.wall_fs[k], False))
            slots.append((i, w))
        out = np.array(rows, WALL_CONTACT_DTYPE) if rows else np.zeros(0, WALL_CONTACT_DTYPE)
        if out.size:
            si = np.array([s for s, _ in slots])
            sw = np.array([w for _, w in slots])
            out["sliding"] = sliding(out["fn"], out["fs"], discs.type_index[si], wall_type_index[sw])
        return out

    # ------------------------------------------------------------- state
    def state_arrays(self):
        return {f"contacts_{name}": np.array(getattr(self, name)) for name in _ARRAYS + _LATER_ARRAYS}

    def state_meta(self):
        return {"stale": self.stale, "rebuilds": self.rebuilds}

    @staticmethod
    def check_state(arrays, meta, n, nwalls):
        """Check this component's part of a saved state for ``n`` discs and ``nwalls``
        walls (raises :class:`~balldem.errors.RestartError` naming the field)."""
        from balldem.model import statecheck as sc

        sc.mapping(meta, "contacts")
        stale = sc.boolean(sc.get(meta, "stale", "contacts"), "contacts.stale")
        sc.integer(sc.get(meta, "rebuilds", "contacts"), "contacts.rebuilds", minimum=0)
        start = sc.array(arrays, "contacts_start", np.int64, (None,))
        nold = start.shape[0] - 1
        if nold < 0 or nold > n or (not stale and nold != n):
            sc.fail("contacts_start", f"has {start.shape[0]} entries for {n} discs (expected {n + 1}"
                    f"{', or fewer for a stale list' if stale else ''})")
        npairs = int(start[-1])
        if start[0] != 0 or (np.diff(start) < 0).any():
            sc.fail("contacts_start", "must rise from 0 (row starts of the pair list)")
        pj = sc.array(arrays, "contacts_pj", np.int32, (npairs,))
        for key in ("contacts_pfs", "contacts_pfn"):
            sc.array(arrays, key, np.float64, (npairs,))
        sc.nonnegative(arrays["contacts_pfn"], "contacts_pfn")
        if npairs:
            rows = np.repeat(np.arange(nold), np.diff(start))
            sc.in_range(pj, "contacts_pj", 0, nold)
            if (pj <= rows).any():
                sc.fail("contacts_pj", "must list each pair once, from its lower disc slot (j > i)")
            if (np.diff(pj.astype(np.int64))[np.diff(rows) == 0] <= 0).any():
                sc.fail("contacts_pj", "must be sorted within each row")
        wd = sc.array(arrays, "contacts_wall_disc", np.int32, (None,))
        m = wd.shape[0]
        wi = sc.array(arrays, "contacts_wall_index", np.int32, (m,))
        for key in ("contacts_wall_fs", "contacts_wall_fn"):
            sc.array(arrays, key, np.float64, (m,))
        sc.nonnegative(arrays["contacts_wall_fn"], "contacts_wall_fn")
        for key, size in (("contacts_pmr", npairs), ("contacts_wall_mr", m)):
            if key in arrays:  # files written before rolling resistance have none
                a = sc.array(arrays, key, np.float64, (None,))
                if a.shape[0] not in (0, size):
                    sc.fail(key, f"has {a.shape[0]} entries, expected 0 (rolling resistance off) or {size}")
        if "contacts_image" in arrays:  # files written before the periodic cell have none: not periodic
            im = sc.array(arrays, "contacts_image", np.int8, (2, None))
            if im.shape[1] not in (0, npairs):
                sc.fail("contacts_image", f"has {im.shape[1]} entries, expected 0 (no periodic cell) or {npairs}")
            if im.shape[1]:
                sc.in_range(im, "contacts_image", -1, 2)
        sc.in_range(wd, "contacts_wall_disc", 0, n)
        sc.in_range(wi, "contacts_wall_index", 0, nwalls)
        if m > 1:
            key = wd.astype(np.int64) * (nwalls + 1) + wi
            if (np.diff(key) <= 0).any():
                sc.fail("contacts_wall_disc", "must list the disc–wall candidates once each, by disc then wall")

    @classmethod
    def from_state(cls, arrays, meta, threads, n=None, nwalls=None):
        if n is not None:
            cls.check_state(arrays, meta, n, nwalls)
        c = cls()
        for name in _ARRAYS:
            setattr(c, name, np.array(arrays[f"contacts_{name}"]))
        for name in _LATER_ARRAYS:
            if f"contacts_{name}" in arrays:
                setattr(c, name, np.array(arrays[f"contacts_{name}"]))
        c.rebuilds = int(meta["rebuilds"])
        c.stale = bool(meta["stale"])
        if not c.stale:
            c.chunks = balanced_chunks(c.start, threads)
        return c
