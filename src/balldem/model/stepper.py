"""The cycle as the model runs it: the fixed sequence of operations

    neighbour update → [compiled: boundary controllers (servo walls, stress boundary) → contact forces → motion
    → wall motion → compiled history] → writers

The part in brackets is one compiled call (:func:`balldem.kernels.cycle2d.run_cycles`)
that runs many cycles and returns when the neighbour list must be rebuilt, when a
writer is due, or when the run went unstable; this module prepares the bundles it
receives, rebuilds the lists (re-sorting the discs spatially now and then,
:mod:`balldem.model.ordering`), and turns the kernel's status into errors that name
the cycle and the discs.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from balldem.errors import BoundaryCollapsedError, InputError, InstabilityError, WorkingSpaceError
from balldem.kernels import layout as L
from balldem.kernels.cycle2d import run_cycles
from balldem.model.history import HistoryKernel
from balldem.model.ordering import spatial_permutation


class MaterialKernel(NamedTuple):
    kn: np.ndarray  # (types, types) contact normal stiffness (series of the two bodies)
    ks: np.ndarray
    mu: np.ndarray  # the smaller friction coefficient of the two
    cohesion: np.ndarray
    kr: np.ndarray  # rolling stiffness (series of the two bodies; 0: k_s R_eff² per contact)
    mur: np.ndarray  # the smaller rolling friction coefficient of the two
    rolling: bool  # any pair with rolling friction: the cycle runs the rolling pass


class MotionKernel(NamedTuple):
    dt: float
    alpha: float  # Rayleigh mass-proportional damping
    beta: float  # Rayleigh stiffness-proportional damping
    local_damping: float
    gx: float
    gy: float
    skin: float
    overlap_limit: float
    track_energy: bool
    xmin: float  # the working space, a bound: (0, width, 0, height), or ±inf when not bounded
    xmax: float
    ymin: float
    ymax: float


class WorkKernel(NamedTuple):
    F: np.ndarray  # (threads, 3, capacity) per-thread force and moment buffers
    energy: np.ndarray  # (threads, NENERGY) energy accumulators
    info: np.ndarray  # (3,) status details
    guard: np.ndarray  # (1,) work of the walls since the energy guard's last check


class Stepper:
    """Runs cycles of a :class:`balldem.Model` (see the module docstring)."""

    #: re-sort the arrays spatially from this many discs on ...
    REORDER_MIN_DISCS = 1000
    #: ... after discs were created, and every this many neighbour builds
    REORDER_EVERY = 50

    def __init__(self, model):
        self.m = model
        self.F = None
        self._tables = None
        self._wall_types = None
        self._rolling = False

    # ------------------------------------------------------------- neighbour update
    def rebuild(self):
        m = self.m
        s = m.state
        d = s.discs
        if d.n >= self.REORDER_MIN_DISCS and (not d.sorted or (s.contacts.rebuilds + 1) % self.REORDER_EVERY == 0):
            perm = spatial_permutation(d.D, d.n)
            if np.any(perm != np.arange(d.n)):
                s.permute(perm, m.controllers)
            d.sorted = True
        s.contacts.rebuild(d.n, d.D, s.walls.data, m.skin_length(), m.threads, m.cell if m.periodic else None)
        s.contacts.set_rolling(self._rolling)

    def ensure_lists(self):
        d = self.m.state.discs
        if d.n and not self.m.state.contacts.current_for(d.n):
            self.prepare()

    # ------------------------------------------------------------- preparation
    def prepare(self):
        """Check the materials, refresh the type indices and tables, the lists, the
        controllers and the force buffers before cycling or measuring."""
        m = self.m
        d, walls, types = m.state.discs, m.state.walls, m.types
        if d.n == 0:
            raise InputError("there are no discs to cycle")
        for number in np.unique(d.type_number[:d.n]):
            types.require(int(number), "radius", "density", "normal_stiffness", "shear_stiffness", what="disc")
        for k, number in enumerate(walls.type_numbers):
            types.require(number, "normal_stiffness", "shear_stiffness", what=f"wall {walls.names[k]}")
        for c in m.controllers:
            c.check(d)  # before anything changes (a rebuild may re-sort the discs)
        d.type_index[:d.n] = self._type_index_vector()
        self._wall_types = np.array([types.index(t) for t in walls.type_numbers], np.int32)
        self._tables = MaterialKernel(*types.pair_tables(), *types.rolling_tables())
        self._rolling = self._tables.rolling
        if not m.state.contacts.current_for(d.n):
            self.rebuild()
        m.state.contacts.set_rolling(self._rolling)
        for c in m.controllers:
            c.prepare(d, walls)
        shape = (m.threads, 3, d.D.shape[1])
        if self.F is None or self.F.shape != shape:
            self.F = np.zeros(shape)

    def wall_type_index(self):
        types, walls = self.m.types, self.m.state.walls
        return np.array([types.index(t) for t in walls.type_numbers], np.int32)

    def _type_index_vector(self):
        d = self.m.state.discs
        numbers = self.m.types.number_of_index()
        lookup = {int(num): idx for idx, num in enumerate(numbers)}
        u, inv = np.unique(d.type_number[:d.n], return_inverse=True)
        return np.array([lookup[int(v)] for v in u], np.int32)[inv]

    # ------------------------------------------------------------- the compiled cycles
    def run(self, ncycles, dt, history=None):
        """Run ``ncycles`` cycles, rebuilding the neighbour list when needed; rows of
        the compiled history go to ``history`` (a CompiledHistory) when given."""
        m = self.m
        s = m.state
        done = 0
        gx, gy = m.gravity
        motion = MotionKernel(dt, m.damping.alpha, m.damping.beta, m.local_damping, gx, gy, m.skin_length(),
                              m.overlap_limit, m.track_energy, *m.bounds)
        guard = m._guard
        work = WorkKernel(self.F, m._energy, m._info, guard.wall_work)
        boundary = m.boundary.kernel()
        servo = m.servo.kernel()
        d = s.discs
        rmin = float(d.D[L.RADIUS, :d.n].min()) if m.periodic else None
        cell = m.cell.kernel(m.threads, dt, rmin, m._steps)
        guard.begin(m, self._tables, self._wall_types)
        while done < ncycles:
            if s.contacts.stale:
                self.rebuild()
                boundary = m.boundary.kernel()
            cell = m.cell.kernel(m.threads, dt, rmin, m._steps)  # (its step count: the stiffness schedule)
            s.contacts.set_rolling(self._rolling)  # (the moment arrays sized to the lists)
            ncols = history.width(len(s.walls)) if history is not None else 0
            rows = np.empty((ncycles - done if history is not None else 0, ncols))
            weight = history.weight_by_slot(s.discs.order, s.discs.n) if history is not None else np.zeros(0)
            ran, status = run_cycles(ncycles - done, s.discs.kernel(), s.contacts.pairs(), s.contacts.wall_contacts(),
                                     s.walls.kernel(self._wall_types), self._tables, boundary, servo, cell, motion,
                                     work,
                                     HistoryKernel(rows, weight))
            if history is not None:
                steps = m._steps + 1 + np.arange(ran)
                times = m._time_base + (steps - m._steps_at_base) * m._dt_base
                history.add(m.cycles + 1, times, rows[:ran].copy())
            done += ran
            m.cycles += ran
            m._steps += ran
            if status == L.NEEDS_REBUILD:
                s.contacts.stale = True
            elif status != L.OK:
                self._raise(status)
            guard.after(m, self._tables, self._wall_types)
        return done

    def _raise(self, status):
        m = self.m
        d = m.state.discs
        info = m._info
        if status == L.OVERLAP_TOO_LARGE:
            code = int(info[0])
            if code > 0:
                i, j = m.state.contacts.pair_slots(code - 1)
                a, b = sorted((d.number(i), d.number(j)))
                what = f"discs {a} and {b}"
            else:
                k = -code - 1
                c = m.state.contacts
                what = f"disc {d.number(int(c.wall_disc[k]))} and wall {m.state.walls.names[int(c.wall_index[k])]}"
            raise InstabilityError(
                f"the run went unstable at cycle {m.cycles}: the overlap of {what} exceeds "
                f"{m.overlap_limit} of the smaller radius; reduce FRACTION (now {m.fraction}), "
                f"the loading rate, or raise the stiffness")
        if status == L.TOO_FAST:
            D = d.D[:, :d.n]
            ref = np.vstack([D[L.X_REF], D[L.Y_REF]])
            if m.periodic:  # the reference positions move with the cell (kernels.cell2d.deformation_since_build)
                ref = m.cell.h @ np.linalg.solve(m.cell.h_ref, ref)
            k = int(np.argmax(np.hypot(D[L.X] - ref[0], D[L.Y] - ref[1])))
            raise InstabilityError(
                f"the run went unstable at cycle {m.cycles}: disc {d.number(k)} moved more than the neighbour "
                f"skin ({m.skin_length():.3g}) in one cycle (speed {math.hypot(D[L.VX, k], D[L.VY, k]):.3g}); "
                f"reduce FRACTION (now {m.fraction}) or the velocities")
        if status == L.BOUNDARY_COLLAPSED:
            raise BoundaryCollapsedError(
                f"the stress-controlled boundary collapsed at cycle {m.cycles}: the packing width "
                f"({info[1]:.6g}) or height ({info[2]:.6g}) between opposite sides is no longer "
                f"positive (discs squeezed out of a side); the sample has failed")
        if status == L.OUTSIDE:
            k = int(info[0])
            x, y = float(d.D[L.X, k]), float(d.D[L.Y, k])
            raise WorkingSpaceError(
                f"the run went unstable at cycle {m.cycles}: disc {d.number(k)} left the working space "
                f"0 ≤ x ≤ {m.width}, 0 ≤ y ≤ {m.height} (its centre is at ({x:.6g}, {y:.6g})); "
                f"contain the discs with walls or enlarge the working space (START W H; Model(..., bounded=False) "
                f"makes it no bound)",
                disc=d.number(k), cycle=m.cycles, x=x, y=y)
        if status == L.NOT_FINITE:
            raise InstabilityError(
                f"the run went unstable at cycle {m.cycles}: disc {d.number(int(info[0]))} has a non-finite "
                f"position or velocity; reduce FRACTION (now {m.fraction}) or check the stiffnesses")
        raise InstabilityError(f"the cycle returned an unknown status {status} at cycle {m.cycles}")
