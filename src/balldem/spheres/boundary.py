"""Stress-controlled boundary spheres: BALL's facility (thesis 7.3.2, 7.3.3, fig 7.3)
in three dimensions, for membrane-like samples (issue 13, point 1).

The 2-D boundary (:mod:`balldem.model.boundary`) gives the discs of the left and right
sides a force σ_x·H·share along the inward normal of their side.  Here the sample is a
prism along an ``axis`` (x, y or z) whose lateral surface is a polygon of ``sides``
faces (4: a square or rectangular sample; 8: an octagon), with outward normals n_k in
the plane normal to the axis at the angles φ_k = ``angle`` + 2πk/sides (measured from
the first lateral direction towards the second: y → z for axis x, z → x for axis y,
x → y for axis z).

**The faces.**  When the list is given, each boundary sphere is put on every face k on
which it is outermost: x_i · n_k ≥ max_j (x_j · n_k) − ``tolerance`` (default half a
mean radius), so an edge sphere of a square sample is on two faces and receives both
forces (as BALL's corner discs); a listed sphere on no face is an error.  The spheres of
a face share its force equally (fig 7.3's rule: "add in the restraining horizontal force
to each horizontally constrained disc" — the same force for each; ``shares="equal"``,
the default), or by their tributary areas (``shares="tributary"``: the product of the
1-D tributary shares along the face and along the axis, :func:`row_shares` — half the
distance to the neighbouring rows, as the 2-D rule; for a face whose spheres form a
rectangular grid, a lattice face, each sphere's share is its area of the centre-line
face, so the interior ones carry σ3 on their own area and an edge or end row half of
it), normalised to 1 over the face; shares fixed when the list is given.

**The dimensions, each cycle.**  Face k's plane is the mean of its spheres' centres,
d_k = Σ w_i x_i · n_k; the cross-section is the polygon these planes bound (the widths
w_k, area A: :func:`balldem.spheres.boundarykernels.polygon`); the height H is the gap
between the platens less one mean diameter of the boundary spheres (two plane walls
normal to the axis, which move at their prescribed velocities), or without platens the
axial extent of the boundary spheres' centres plus one mean diameter.

**The turn.**  The faces' normals turn with the sample about its axis: by ψ, the
least-squares rigid rotation of the boundary spheres' lateral positions since the list
was given (:func:`balldem.spheres.boundarykernels.turned_normals`), as the 2-D boundary
fits its sides — with fixed directions the load potential σ3·A·H falls as cos²ψ and
drives a sample that is free to turn (frictionless platens) round its axis.

**The force.**  Each face carries σ3 · w_k · H along −n_k, so the lateral stress acts
over the centre-line prism (as the 2-D ``"tributary"`` rule's centre-line lengths): in
equilibrium the Love–Weber stress (thesis 4.13) over V = A·H has lateral normal
components σ3 exactly for a polygon of equal face distances (the divergence theorem on
the closed polygon; :func:`balldem.spheres.boundarykernels.boundary_forces`).

**How it differs from a membrane.**  A membrane is a continuous sheet: it presses on
the outer surface (area larger than the centre-line one by about (1 + D/w)(1 + D/H)),
has its own stiffness, and transmits its pressure to whichever spheres it touches,
more to a sphere that bulges out and none to a sphere that has moved in.  Here the
set of loaded spheres and their shares are fixed once, the face forces follow the
current dimensions, and a sphere that moves inwards keeps its share — the same
idealisation as BALL's constrained discs.  Its work goes to the ``wall_work`` account
of :func:`balldem.spheres.measure.energy_balance` (it is work of the boundary on the
spheres) and separately to :attr:`SphereBoundary.work`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from balldem.errors import InputError, RestartError
from balldem.model.validate import integer, real
from balldem.spheres import layout as L

AXES = ("x", "y", "z")

#: how a face's force is shared among its spheres (see the module docstring)
SHARE_RULES = ("equal", "tributary")


def row_shares(c, tol):
    """1-D tributary shares of the values ``c`` (positions along a line): the values
    within ``tol`` of each other form a row, each row's share is half the distance
    between its neighbouring rows (an end row's: half the distance to its one
    neighbour) over the whole extent; every member of a row gets its row's share.
    One row: 1 for all."""
    order = np.argsort(c, kind="stable")
    row = np.zeros(c.size, np.int64)
    starts = [float(c[order[0]])]
    for k in range(1, c.size):
        if c[order[k]] - c[order[k - 1]] > tol:
            starts.append(float(c[order[k]]))
        row[order[k]] = len(starts) - 1
    pos = np.array([c[row == r].mean() for r in range(len(starts))])
    if pos.size == 1:
        return np.ones(c.size)
    lo = np.concatenate([[pos[0]], 0.5 * (pos[:-1] + pos[1:])])
    hi = np.concatenate([0.5 * (pos[:-1] + pos[1:]), [pos[-1]]])
    return ((hi - lo) / (pos[-1] - pos[0]))[row]


class SphereBoundaryKernel(NamedTuple):
    active: bool
    entries: np.ndarray  # (m,) int32 slots, face by face
    face_start: np.ndarray  # (nf + 1,) int64
    ref: np.ndarray  # (m, 2) the entries' lateral positions about their centroid when the list was given
    base: np.ndarray  # (nf, 3) the outward unit normals then
    normals: np.ndarray  # (nf, 3) scratch: the normals turned with the sample this cycle
    shares: np.ndarray  # (m,)
    stress: float  # σ3, compression positive
    axis: int
    platens: np.ndarray  # (2,) int64 wall indices (bottom, top), −1 without
    inset: float
    d: np.ndarray  # (nf,) scratch: the face distances of the last cycle
    widths: np.ndarray  # (nf,) scratch: the face widths
    force: np.ndarray  # (m, 3) the force on each entry this cycle
    vold: np.ndarray  # (m, 3) scratch: the entries' velocities before the motion
    work: np.ndarray  # (1,) the boundary's work on the spheres (energy tracking on)


def face_normals(axis, sides, angle):
    """(sides, 3) outward unit normals at φ_k = angle + 2πk/sides about ``axis``."""
    a = AXES.index(axis)
    e1, e2 = (a + 1) % 3, (a + 2) % 3
    phi = angle + 2.0 * np.pi * np.arange(sides) / sides
    n = np.zeros((sides, 3))
    n[:, e1] = np.cos(phi)
    n[:, e2] = np.sin(phi)
    return n


class SphereBoundary:
    """Stress-controlled boundary spheres of a :class:`balldem.spheres.Model` (see the
    module docstring).  Built by :meth:`balldem.spheres.Model.set_boundary`."""

    def __init__(self, entries, face_start, normals, shares, stress, axis, platens, inset, sides, angle, tolerance,
                 ref, rule="equal"):
        self.rule = rule
        self.entries = np.ascontiguousarray(entries, np.int32)
        self.face_start = np.ascontiguousarray(face_start, np.int64)
        self.normals = np.ascontiguousarray(normals, float)  # the base normals
        self.ref = np.ascontiguousarray(ref, float)
        self._turned = self.normals.copy()
        self.shares = np.ascontiguousarray(shares, float)
        self.stress = float(stress)
        self.axis = int(axis)
        self.platens = np.array(platens, np.int64)
        self.inset = float(inset)
        self.sides = int(sides)
        self.angle = float(angle)
        self.tolerance = float(tolerance)
        self.work = np.zeros(1)
        m, nf = self.entries.shape[0], self.normals.shape[0]
        self._d = np.zeros(nf)
        self._w = np.zeros(nf)
        self._force = np.zeros((m, 3))
        self._vold = np.zeros((m, 3))

    # ------------------------------------------------------------- building
    @classmethod
    def build(cls, model, spheres, stress, axis="z", sides=4, angle=0.0, platens=None, tolerance=None,
              shares="equal"):
        """Check everything, then make the boundary (nothing changes on an error)."""
        if model.cell.active:
            raise InputError(argument="spheres", reason="(boundary): a model periodic in all three directions has "
                             "the periodic cell as its boundary; make it with periodic=False")
        s = model.state
        if s.n == 0:
            raise InputError(argument="spheres", reason="(boundary) must be sphere numbers, but there are no spheres")
        slots = s.slots_of(spheres, "spheres")
        if np.unique(slots).size != slots.size:
            raise InputError(argument="spheres", reason="(boundary) must not repeat a sphere")
        if not isinstance(axis, str) or axis.lower() not in AXES:
            raise InputError(argument="axis", reason=f"must be 'x', 'y' or 'z', got {axis!r}")
        a = AXES.index(axis.lower())
        sides = integer("sides", sides, minimum=3)
        rule = shares.lower() if isinstance(shares, str) else shares
        if rule not in SHARE_RULES:
            raise InputError(argument="shares", reason=f"must be one of {', '.join(SHARE_RULES)}, got {shares!r}")
        angle = real("angle", angle)
        stress = real("stress", stress, nonnegative=True)
        D = s.D
        rmean = float(D[L.RADIUS, slots].mean())
        tol = 0.5 * rmean if tolerance is None else real("tolerance", tolerance, nonnegative=True)
        normals = face_normals(axis.lower(), sides, angle)
        if slots.size < sides:
            raise InputError(argument="spheres", reason=f"(boundary) must number at least one sphere per face "
                             f"({sides}), got {slots.size}")
        pos = np.stack([D[L.X, slots], D[L.Y, slots], D[L.Z, slots]], axis=1)
        proj = pos @ normals.T  # (m, nf)
        on = proj >= proj.max(axis=0)[None, :] - tol
        lonely = ~on.any(axis=1)
        if lonely.any():
            k = int(np.argmax(lonely))
            raise InputError(argument="spheres", reason=f"(boundary) must lie on the lateral surface: sphere "
                             f"{int(s.order[slots[k]]) + 1} is more than tolerance = {tol:.6g} inside every face "
                             f"of the {sides}-sided prism about {axis.lower()}")
        entries, start = [], [0]
        for k in range(sides):
            members = slots[on[:, k]]
            entries.append(members[np.argsort(s.order[members], kind="stable")])
            start.append(start[-1] + members.size)
        if rule == "equal":
            shares = np.concatenate([np.full(start[k + 1] - start[k], 1.0 / (start[k + 1] - start[k]))
                                     for k in range(sides)])
        else:
            axial = np.zeros(3)
            axial[a] = 1.0
            parts = []
            for k in range(sides):
                members = entries[k]
                p = np.stack([D[L.X, members], D[L.Y, members], D[L.Z, members]], axis=1)
                tangent = np.cross(axial, normals[k])
                w = row_shares(p @ tangent, tol) * row_shares(p[:, a], tol)
                parts.append(w / w.sum())
            shares = np.concatenate(parts)
        entries = np.concatenate(entries)
        if platens is None:
            pl = (-1, -1)
        else:
            try:
                bottom, top = platens
            except (TypeError, ValueError):
                raise InputError(argument="platens", reason=f"must be two wall names (bottom, top) or None, got "
                                 f"{platens!r}") from None
            pl = (model.walls_table.index(bottom), model.walls_table.index(top))
            if pl[0] == pl[1]:
                raise InputError(argument="platens", reason=f"must be two different walls, got {platens!r}")
            W = model.walls_table.data
            for k in pl:
                if abs(W[L.W_NX + a, k]) < 1.0 - 1e-9:
                    raise InputError(argument="platens", reason=f"must be walls normal to the axis {axis.lower()}: "
                                     f"wall {model.walls_table.names[k]} has the normal "
                                     f"({W[L.W_NX, k]:.6g}, {W[L.W_NY, k]:.6g}, {W[L.W_NZ, k]:.6g})")
        inset = 2.0 * rmean
        e1, e2 = (a + 1) % 3, (a + 2) % 3
        lat = np.stack([D[L.X + e1, entries], D[L.X + e2, entries]], axis=1)
        ref = lat - lat.mean(axis=0)[None, :]
        return cls(entries, start, normals, shares, stress, a, pl, inset, sides, angle, tol, ref, rule)

    # ------------------------------------------------------------- use
    def kernel(self, active=True):
        return SphereBoundaryKernel(bool(active), self.entries, self.face_start, self.ref, self.normals,
                                    self._turned, self.shares, self.stress, self.axis, self.platens, self.inset, self._d, self._w,
                                    self._force, self._vold, self.work)

    @staticmethod
    def inactive():
        """The bundle of a model without a boundary."""
        z = np.zeros(0)
        return SphereBoundaryKernel(False, np.zeros(0, np.int32), np.zeros(2, np.int64), np.zeros((0, 2)),
                                    np.zeros((1, 3)), np.zeros((1, 3)), z, 0.0,
                                    2, np.array([-1, -1], np.int64), 0.0, np.zeros(1), np.zeros(1),
                                    np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(1))

    def permute(self, perm):
        """The spheres moved (``perm``: new slot → old slot)."""
        inv = np.empty(perm.shape[0], np.int64)
        inv[perm] = np.arange(perm.shape[0])
        self.entries = inv[self.entries].astype(np.int32)

    def dimensions(self, model):
        """The boundary's geometry now: a dict of ``height`` H, ``area`` A of the
        cross-section, ``volume`` A·H, face ``distances`` d_k and ``widths`` w_k, and
        ``forces`` (the lateral force σ3 w_k H of each face), the ``turn`` ψ of the
        sample about its axis and the turned ``normals``."""
        from balldem.spheres.boundarykernels import face_distances, polygon, sample_height, turned_normals

        D = model.state.D
        d = np.zeros(self.normals.shape[0])
        w = np.zeros_like(d)
        nrm = np.zeros_like(self.normals)
        psi = float(turned_normals(D, self.entries, self.axis, self.ref, self.normals, nrm))
        face_distances(D, self.entries, self.face_start, nrm, self.shares, d)
        area = float(polygon(d, w))
        h = float(sample_height(D, self.entries, self.axis, model.walls_table.data, self.platens, self.inset))
        return {"height": h, "area": area, "volume": area * h, "distances": d, "widths": w,
                "forces": self.stress * w * h, "turn": psi, "normals": nrm}

    def spheres(self, model):
        """The boundary's sphere numbers, face by face (a list of arrays)."""
        order = model.state.order
        return [order[self.entries[self.face_start[k]:self.face_start[k + 1]]] + 1
                for k in range(self.normals.shape[0])]

    # ------------------------------------------------------------- state
    def state_arrays(self):
        return {"boundary_entries": self.entries.copy(), "boundary_face_start": self.face_start.copy(),
                "boundary_normals": self.normals.copy(), "boundary_shares": self.shares.copy(),
                "boundary_ref": self.ref.copy(),
                "boundary_platens": self.platens.copy(), "boundary_work": self.work.copy()}

    def state_meta(self):
        return {"stress": self.stress, "axis": self.axis, "inset": self.inset, "sides": self.sides,
                "angle": self.angle, "tolerance": self.tolerance, "shares": self.rule}

    @classmethod
    def from_state(cls, arrays, meta, n, nwalls):
        """The boundary of a checkpoint; a damaged part raises RestartError naming it."""
        def field(key, dtype, shape_ok):
            if key not in arrays:
                raise RestartError(f"{key} is missing from the sphere restart file's boundary")
            a = np.asarray(arrays[key])
            if a.dtype != dtype or not shape_ok(a.shape):
                raise RestartError(f"{key} of the sphere restart file has dtype {a.dtype} and shape {a.shape}")
            return a

        sides = int(meta["sides"])
        entries = field("boundary_entries", np.int32, lambda sh: len(sh) == 1)
        start = field("boundary_face_start", np.int64, lambda sh: sh == (sides + 1,))
        normals = field("boundary_normals", np.float64, lambda sh: sh == (sides, 3))
        shares = field("boundary_shares", np.float64, lambda sh: sh == entries.shape)
        platens = field("boundary_platens", np.int64, lambda sh: sh == (2,))
        work = field("boundary_work", np.float64, lambda sh: sh == (1,))
        ref = field("boundary_ref", np.float64, lambda sh: sh == (entries.shape[0], 2))
        if entries.size and (entries.min() < 0 or entries.max() >= n):
            raise RestartError(f"boundary_entries of the sphere restart file must be slots 0..{n - 1}")
        if start[0] != 0 or start[-1] != entries.size or (np.diff(start) <= 0).any():
            raise RestartError("boundary_face_start of the sphere restart file must rise from 0 to the entries")
        if platens[0] >= nwalls or platens[1] >= nwalls:
            raise RestartError(f"boundary_platens of the sphere restart file must be walls 0..{nwalls - 1} or -1")
        if not (math.isfinite(float(meta["stress"])) and 0 <= int(meta["axis"]) <= 2):
            raise RestartError("the boundary stress or axis of the sphere restart file is damaged")
        b = cls(entries, start, normals, shares, meta["stress"], meta["axis"], platens, meta["inset"], sides,
                meta["angle"], meta["tolerance"], ref, meta.get("shares", "equal"))
        b.work[:] = work
        return b
