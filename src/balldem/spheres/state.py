"""The sphere state: the per-sphere arrays and the contact lists, each owning its
arrays (the 2-D engine's :mod:`balldem.model.discs` and :mod:`balldem.model.contacts`
in one module, smaller because spheres have fewer controllers yet).

Spheres: float quantities of slot ``s`` are column ``s`` of one ``(NFIELDS, capacity)``
float64 array (:mod:`balldem.spheres.layout`); slots are kept in spatial order while
the sphere numbers users see are 1-based and stable: ``order[slot]`` is the number − 1
of a slot, ``slot[number − 1]`` its slot.

Contacts: the CSR pair list ``start``, ``pj``, the image codes ``img`` and the per-pair
records ``P`` (shear force vector on the higher slot, elastic normal force), and the
sphere–wall candidates ``wall_sphere``, ``wall_index`` with their records ``wall_P``
(:mod:`balldem.spheres.neighbours`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from balldem.errors import InputError
from balldem.model.validate import integer
from balldem.spheres import layout as L
from balldem.spheres.neighbours import build_pairs, build_wall_pairs, permute_pairs


class SphereKernel(NamedTuple):
    n: int
    D: np.ndarray
    type_index: np.ndarray
    fix: np.ndarray


class PairKernel(NamedTuple):
    start: np.ndarray
    pj: np.ndarray
    img: np.ndarray
    P: np.ndarray
    chunks: np.ndarray
    shift: np.ndarray


class WallKernel(NamedTuple):
    data: np.ndarray
    type_index: np.ndarray
    sphere: np.ndarray
    wall: np.ndarray
    P: np.ndarray


class SphereArrays:
    """Every per-sphere array, in slot order."""

    INT_ARRAYS = ("type_number", "type_index", "fix", "order", "slot")

    def __init__(self):
        self.n = 0
        self.D = np.zeros((L.NFIELDS, 16))
        self.type_number = np.zeros(16, np.int64)
        self.type_index = np.zeros(16, np.int32)
        self.fix = np.zeros(16, np.int32)
        self.order = np.zeros(16, np.int64)
        self.slot = np.zeros(16, np.int64)
        self.sorted = True

    def kernel(self):
        return SphereKernel(self.n, self.D, self.type_index, self.fix)

    def row(self, r):
        return self.D[r, :self.n]

    def append(self, x, y, z, radius, type_number):
        k = x.size
        need = self.n + k
        if need > self.D.shape[1]:
            cap = max(need, 2 * self.D.shape[1])
            D = np.zeros((L.NFIELDS, cap))
            D[:, :self.n] = self.D[:, :self.n]
            self.D = D
            for name in self.INT_ARRAYS:
                old = getattr(self, name)
                new = np.zeros(cap, old.dtype)
                new[:self.n] = old[:self.n]
                setattr(self, name, new)
        s = slice(self.n, need)
        self.D[:, s] = 0.0
        self.D[L.X, s], self.D[L.Y, s], self.D[L.Z, s] = x, y, z
        self.D[L.X_REF, s], self.D[L.Y_REF, s], self.D[L.Z_REF, s] = x, y, z
        self.D[L.RADIUS, s] = radius
        self.type_number[s] = type_number
        self.fix[s] = 0
        numbers = np.arange(self.n, need)
        self.order[s] = numbers
        self.slot[numbers] = np.arange(self.n, need)
        self.n = need
        self.sorted = False
        return s

    def slots_of(self, spheres, name="spheres"):
        """Slots of the given 1-based sphere numbers (an int or a sequence), checked."""
        a = np.atleast_1d(np.asarray(spheres))
        if a.dtype.kind not in "iu" and not (a.dtype.kind == "f" and np.all(np.mod(a, 1) == 0)):
            raise InputError(argument=name, reason=f"must be sphere numbers (integers), got {spheres!r}"[:300])
        a = a.astype(np.int64)
        bad = (a < 1) | (a > self.n)
        if bad.any():
            raise InputError(argument=name, reason=f"must be sphere numbers 1..{self.n}, got {int(a[bad][0])}")
        return self.slot[a - 1]

    def slot_of(self, sphere):
        number = integer("sphere", sphere, minimum=1)
        if number > self.n:
            raise InputError(argument="sphere", reason=f"must be a sphere number 1..{self.n}, got {number}")
        return int(self.slot[number - 1])

    def permute(self, perm):
        """Move slot perm[k] to slot k (new slot → old slot)."""
        n = self.n
        self.D[:, :n] = self.D[:, perm]
        for name in ("type_number", "type_index", "fix", "order"):
            a = getattr(self, name)
            a[:n] = a[perm]
        self.slot[self.order[:n]] = np.arange(n)


class ContactState:
    """The neighbour lists and the per-contact records."""

    ARRAYS = ("start", "pj", "img", "P", "wall_sphere", "wall_index", "wall_P")

    def __init__(self):
        self.start = np.zeros(1, np.int64)
        self.pj = np.zeros(0, np.int32)
        self.img = np.zeros(0, np.int8)
        self.P = np.zeros((L.NPAIR, 0))
        self.wall_sphere = np.zeros(0, np.int32)
        self.wall_index = np.zeros(0, np.int32)
        self.wall_P = np.zeros((L.NPAIR, 0))
        self.stale = True
        self.rebuilds = 0

    def current_for(self, n):
        return not self.stale and self.start.shape[0] == n + 1

    def rebuild(self, n, D, walls, skin, lengths):
        old = (self.start, self.pj, self.P) if self.start.shape[0] == n + 1 else \
            (np.zeros(1, np.int64), np.zeros(0, np.int32), np.zeros((L.NPAIR, 0)))
        self.start, self.pj, self.img, self.P = build_pairs(n, D, skin, lengths, *old)
        self.wall_sphere, self.wall_index, self.wall_P = build_wall_pairs(
            n, D, walls, skin, self.wall_sphere, self.wall_index, self.wall_P)
        self.stale = False
        self.rebuilds += 1

    def rebuild_cell(self, n, D, walls, skin, h):
        """The rebuild in the periodic cell of matrix ``h`` (:func:`balldem.spheres.cellkernels.build_cell_pairs`)."""
        from balldem.spheres.cellkernels import build_cell_pairs

        old = (self.start, self.pj, self.P) if self.start.shape[0] == n + 1 else \
            (np.zeros(1, np.int64), np.zeros(0, np.int32), np.zeros((L.NPAIR, 0)))
        self.start, self.pj, self.img, self.P = build_cell_pairs(n, D, h, skin, *old)
        self.wall_sphere, self.wall_index, self.wall_P = build_wall_pairs(
            n, D, walls, skin, self.wall_sphere, self.wall_index, self.wall_P)
        self.stale = False
        self.rebuilds += 1

    def permute(self, perm):
        """Renumber the lists for a re-sorting of the spheres (``perm``: new slot → old)."""
        if self.start.shape[0] == perm.shape[0] + 1:
            self.start, self.pj, self.img, self.P = permute_pairs(perm, self.start, self.pj, self.img, self.P)
        if self.wall_sphere.size:
            new_of_old = np.empty(perm.shape[0], np.int64)
            new_of_old[perm] = np.arange(perm.shape[0])
            s = new_of_old[self.wall_sphere]
            o = np.lexsort((self.wall_index, s))
            self.wall_sphere = s[o].astype(np.int32)
            self.wall_index = self.wall_index[o]
            self.wall_P = np.ascontiguousarray(self.wall_P[:, o])

    def pair_slots(self, k):
        i = int(np.searchsorted(self.start, k, side="right") - 1)
        return i, int(self.pj[k])
