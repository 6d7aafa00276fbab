"""The cycle as the sphere model runs it (the 3-D sibling of :mod:`balldem.model.stepper`):

    neighbour update → [compiled: contact forces → motion → wall motion] → next call

(in a deforming periodic cell the controller sits between the contact forces and the
motion, :mod:`balldem.spheres.cellkernels`).  The bracket is one compiled call (:func:`balldem.spheres.cycle.run_cycles`) that runs
many cycles and returns when the neighbour list must be rebuilt or the run went
unstable; this module prepares the bundles, rebuilds the lists (re-sorting the spheres
spatially now and then), and turns the kernel's status into errors that name the cycle
and the spheres.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from balldem.errors import InputError, InstabilityError, WorkingSpaceError
from balldem.kernels.neighbours2d import balanced_chunks
from balldem.spheres import layout as L
from balldem.spheres.boundary import SphereBoundary
from balldem.spheres.contact import NW, PB
from balldem.spheres.cycle import run_cycles
from balldem.spheres.state import PairKernel, WallKernel


class MaterialKernel(NamedTuple):
    kn: np.ndarray
    ks: np.ndarray
    mu: np.ndarray
    cohesion: np.ndarray


class MotionKernel(NamedTuple):
    dt: float
    alpha: float
    beta: float
    local_damping: float
    gx: float
    gy: float
    gz: float
    skin: float
    overlap_limit: float
    track_energy: bool
    lo: np.ndarray  # (3,) the working space the centres must stay in (±1e300: no bound)
    hi: np.ndarray


class WorkKernel(NamedTuple):
    F: np.ndarray  # (chunks, 6, capacity) per-chunk force and moment buffers
    energy: np.ndarray  # (chunks, NENERGY)
    info: np.ndarray  # (2,) status details
    W: np.ndarray  # (chunks, NW) per-chunk scratch of the blocked pair kernel (:mod:`balldem.spheres.contact`)
    WK: np.ndarray  # (chunks, PB) its pair indices (unsigned, as every index of that kernel)
    wall_work: np.ndarray  # (1,) the moving walls' work on the spheres, for the energy guard (every cycle)


def spatial_permutation(D, n):
    """Slots in the order of a grid of cells of side 2·r_max (x slowest, z fastest,
    as the neighbour grid), stable within a cell: spheres that touch sit near each
    other in memory (:mod:`balldem.model.ordering` measured 2–4× in 2-D)."""
    r = D[L.RADIUS, :n]
    cell = 2.0 * float(r.max())
    keys = [np.floor((D[row, :n] - D[row, :n].min()) / cell).astype(np.int64) for row in (L.Z, L.Y, L.X)]
    return np.lexsort(keys)


class Stepper:
    """Runs cycles of a :class:`balldem.spheres.Model`."""

    REORDER_MIN_SPHERES = 1000
    REORDER_EVERY = 50

    def __init__(self, model):
        self.m = model
        self.F = None
        self.tables = None
        self.wall_types = np.zeros(0, np.int32)
        self.chunks = None
        self._W = None  # the blocked pair kernel's scratch (:meth:`scratch`)
        self._WK = None
        self._no_boundary = SphereBoundary.inactive()

    def rebuild(self):
        m = self.m
        s, c = m.state, m.contacts_state
        if s.n >= self.REORDER_MIN_SPHERES and (not s.sorted or (c.rebuilds + 1) % self.REORDER_EVERY == 0):
            perm = spatial_permutation(s.D, s.n)
            if np.any(perm != np.arange(s.n)):
                s.permute(perm)
                c.permute(perm)
                if m.boundary is not None:
                    m.boundary.permute(perm)
            s.sorted = True
        if m.cell.active:
            # the cell may have narrowed since the last build: below twice the reach the images of
            # the list would no longer be the nearest (a collapse, BoundaryCollapsedError)
            m.check_periodic_room(during_run=True)
            c.rebuild_cell(s.n, s.D, m.walls_table.data, m.skin_length(), m.cell.h)
            m.cell.built(2.0 * float(s.D[L.RADIUS, :s.n].max()) + m.skin_length())
        else:
            c.rebuild(s.n, s.D, m.walls_table.data, m.skin_length(), m.periodic_lengths)
        self.chunks = None

    def prepare(self):
        """Check the materials, refresh the type indices, tables, lists and buffers."""
        m = self.m
        s, types = m.state, m.types
        if s.n == 0:
            raise InputError("there are no spheres to cycle")
        for number in np.unique(s.type_number[:s.n]):
            types.require(int(number), "radius", "density", "normal_stiffness", "shear_stiffness", what="sphere")
        for k, number in enumerate(m.walls_table.type_numbers):
            types.require(number, "normal_stiffness", "shear_stiffness", what=f"wall {m.walls_table.names[k]}")
        lookup = {int(num): idx for idx, num in enumerate(types.number_of_index())}
        u, inv = np.unique(s.type_number[:s.n], return_inverse=True)
        s.type_index[:s.n] = np.array([lookup[int(v)] for v in u], np.int32)[inv]
        self.wall_types = np.array([types.index(t) for t in m.walls_table.type_numbers], np.int32)
        self.tables = MaterialKernel(*types.pair_tables())
        if self.tables.kn.shape == (1, 1):
            # the pair kernel takes one type for one radius (spheres/contact.py); set_type keeps it so
            r = s.D[L.RADIUS, :s.n]
            if np.any(r != r[0]):
                raise RuntimeError(f"spheres of one type with radii {r.min()!r} to {r.max()!r}: the radius is a "
                                   "type's (set_type), not a sphere's")
        m.check_periodic_room()
        if not m.contacts_state.current_for(s.n):
            self.rebuild()
        shape = (m.threads, 6, s.D.shape[1])
        if self.F is None or self.F.shape != shape:
            self.F = np.zeros(shape)

    def pairs(self):
        c = self.m.contacts_state
        if self.chunks is None or self.chunks.shape[0] != self.m.threads + 1:
            self.chunks = balanced_chunks(c.start, self.m.threads)
        return PairKernel(c.start, c.pj, c.img, c.P, self.chunks, self.m.shift)

    def scratch(self):
        """The pair kernel's scratch, a block's rows per chunk (allocated when the chunk
        count changes, not per cycle)."""
        threads = self.m.threads
        if self._W is None or self._W.shape[0] != threads:
            self._W = np.zeros((threads, NW))
            self._WK = np.zeros((threads, PB), np.uint64)
        return self._W, self._WK

    def run(self, ncycles, dt):
        m = self.m
        s, c = m.state, m.contacts_state
        gx, gy, gz = m.gravity
        lo, hi = m.bounds
        motion = MotionKernel(dt, m.damping.alpha, m.damping.beta, m.local_damping, gx, gy, gz, m.skin_length(),
                              m.overlap_limit, m.track_energy, lo, hi)
        done = 0
        rmin = float(s.D[L.RADIUS, :s.n].min())
        while done < ncycles:
            if c.stale:
                self.rebuild()
            work = WorkKernel(self.F, m.energy_accumulators, m._info, *self.scratch(), m._guard.wall_work)
            walls = WallKernel(m.walls_table.data, self.wall_types, c.wall_sphere, c.wall_index, c.wall_P)
            cell = m.cell.kernel(m.threads, dt, rmin, m.cycles)
            boundary = m.boundary.kernel() if m.boundary is not None else self._no_boundary
            ran, status = run_cycles(ncycles - done, s.kernel(), self.pairs(), walls, self.tables, motion, work,
                                     cell, boundary)
            done += ran
            m.cycles += ran
            m.cell.h_after_run = m.cell.h.copy()  # (a narrower cell at the next call is the run's doing)
            if status == L.NEEDS_REBUILD:
                c.stale = True
            elif status != L.OK:
                self._raise(status)
        return done

    def _raise(self, status):
        m = self.m
        s = m.state
        info = m._info
        if status == L.OVERLAP_TOO_LARGE:
            code = int(info[0])
            if code > 0:
                i, j = m.contacts_state.pair_slots(code - 1)
                a, b = sorted((int(s.order[i]) + 1, int(s.order[j]) + 1))
                what = f"spheres {a} and {b}"
            else:
                k = -code - 1
                what = (f"sphere {int(s.order[m.contacts_state.wall_sphere[k]]) + 1} and wall "
                        f"{m.walls_table.names[int(m.contacts_state.wall_index[k])]}")
            raise InstabilityError(
                f"the run went unstable at cycle {m.cycles}: the overlap of {what} exceeds {m.overlap_limit} of "
                f"the smaller radius; reduce fraction (now {m.fraction}), the loading rate, or raise the stiffness")
        if status == L.TOO_FAST:
            D = s.D[:, :s.n]
            disp = np.sqrt((D[L.X] - D[L.X_REF]) ** 2 + (D[L.Y] - D[L.Y_REF]) ** 2 + (D[L.Z] - D[L.Z_REF]) ** 2)
            k = int(np.argmax(disp))
            speed = math.sqrt(D[L.VX, k] ** 2 + D[L.VY, k] ** 2 + D[L.VZ, k] ** 2)
            raise InstabilityError(
                f"the run went unstable at cycle {m.cycles}: sphere {int(s.order[k]) + 1} moved more than the "
                f"neighbour skin ({m.skin_length():.3g}) in one cycle (speed {speed:.3g}); reduce fraction "
                f"(now {m.fraction}) or the velocities")
        if status == L.OUTSIDE:
            k = int(info[0])
            number = int(s.order[k]) + 1
            x, y, z = (float(s.D[r, k]) for r in (L.X, L.Y, L.Z))
            raise WorkingSpaceError(
                f"the run went unstable at cycle {m.cycles}: sphere {number} left the working space "
                f"0 ≤ x ≤ {m.lx}, 0 ≤ y ≤ {m.ly}, 0 ≤ z ≤ {m.lz} (its centre is at ({x:.6g}, {y:.6g}, {z:.6g})); "
                f"contain the spheres with walls, make the box periodic, or pass bounded=False",
                disc=number, cycle=m.cycles, x=x, y=y)
        if status == L.NOT_FINITE:
            raise InstabilityError(
                f"the run went unstable at cycle {m.cycles}: sphere {int(s.order[int(info[0])]) + 1} has a "
                f"non-finite position or velocity; reduce fraction (now {m.fraction}) or check the stiffnesses")
        raise InstabilityError(f"the cycle returned an unknown status {status} at cycle {m.cycles}")
