"""The disc state: one structure-of-arrays object that owns every per-disc array.

Layout (:mod:`balldem.kernels.layout`): the float quantities of disc slot ``s``
are column ``s`` of one ``(NFIELDS, capacity)`` float64 array, so each quantity is
a contiguous row the kernels stream through; the type index and the fixity flags
are separate arrays.  Slots are kept in spatial order (:mod:`balldem.model.ordering`)
while the disc *numbers* users see are 1-based and stable: ``order[slot]`` is the
number − 1 of a slot, ``slot[number − 1]`` its slot.

Nothing outside this class writes these arrays, except the compiled cycle, which
receives them as a :class:`DiscKernel` bundle.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from balldem.errors import InputError
from balldem.kernels import layout as L
from balldem.model.validate import integer

DISC_DTYPE = np.dtype([
    ("number", "i8"), ("type", "i8"), ("x", "f8"), ("y", "f8"), ("rotation", "f8"),
    ("vx", "f8"), ("vy", "f8"), ("spin", "f8"), ("fx", "f8"), ("fy", "f8"), ("moment", "f8"),
    ("radius", "f8"), ("mass", "f8"), ("fix_x", "?"), ("fix_y", "?"), ("fix_spin", "?"),
])

_RECORD_ROWS = (("x", L.X), ("y", L.Y), ("rotation", L.ROT), ("vx", L.VX), ("vy", L.VY), ("spin", L.SPIN),
                ("fx", L.FX), ("fy", L.FY), ("moment", L.MOMENT), ("radius", L.RADIUS))
_FIX_FLAGS = {"x": L.FIX_X, "y": L.FIX_Y, "spin": L.FIX_SPIN}


class DiscKernel(NamedTuple):
    """What the compiled cycle reads and writes of the discs."""

    n: int
    D: np.ndarray  # (NFIELDS, capacity) float64
    type_index: np.ndarray  # (capacity,) int32, row/column of the material tables
    fix: np.ndarray  # (capacity,) uint8, FIX_X | FIX_Y | FIX_SPIN


class DiscArrays:
    """Every per-disc array of a model, in slot order (see the module docstring)."""

    _INT_ARRAYS = ("type_number", "type_index", "fix", "order", "slot")

    def __init__(self, max_discs=None):
        self.max_discs = max_discs
        self.n = 0
        self.D = np.zeros((L.NFIELDS, 16))
        self.type_number = np.zeros(16, np.int64)  # user type numbers
        self.type_index = np.zeros(16, np.int32)  # material-table indices (kernel)
        self.fix = np.zeros(16, np.uint8)
        self.order = np.zeros(16, np.int64)  # slot -> disc number - 1
        self.slot = np.zeros(16, np.int64)  # disc number - 1 -> slot
        self.sorted = True  # slots in spatial order

    def __len__(self):
        return self.n

    # ------------------------------------------------------------- views
    def row(self, field):
        """A view of one float quantity over the discs, in slot order (``field``: a
        :mod:`balldem.kernels.layout` row index)."""
        return self.D[field, :self.n]

    @property
    def x(self):
        return self.D[L.X, :self.n]

    @property
    def y(self):
        return self.D[L.Y, :self.n]

    @property
    def radius(self):
        return self.D[L.RADIUS, :self.n]

    def kernel(self) -> DiscKernel:
        return DiscKernel(self.n, self.D, self.type_index, self.fix)

    # ------------------------------------------------------------- numbers and slots
    def number(self, slot) -> int:
        """User disc number (1-based) of an array slot."""
        return int(self.order[slot]) + 1

    def slot_of(self, disc) -> int:
        d = integer("disc", disc)
        if not 1 <= d <= self.n:
            raise InputError(f"disc {disc!r} does not exist; discs are numbered 1 to {self.n}")
        return int(self.slot[d - 1])

    def slots_of(self, discs):
        """Slots of the given disc numbers (any integer sequence), checked."""
        arr = np.atleast_1d(np.asarray(discs))
        if arr.size == 0:
            return np.zeros(0, np.int64)
        if not np.issubdtype(arr.dtype, np.integer):
            if np.issubdtype(arr.dtype, np.floating) and np.all(arr == np.round(arr)):
                arr = arr.astype(np.int64)
            else:
                raise InputError(f"disc numbers must be integers, got {discs!r}")
        bad = (arr < 1) | (arr > self.n)
        if bad.any():
            raise InputError(f"disc {int(arr[bad][0])} does not exist; discs are numbered 1 to {self.n}")
        return self.slot[arr.astype(np.int64) - 1]

    # ------------------------------------------------------------- creation
    def check_room(self, extra):
        need = self.n + extra
        if self.max_discs is not None and need > self.max_discs:
            raise InputError(f"cannot create {extra} more disc(s): the limit NBALL = {self.max_discs} discs would "
                             f"be exceeded ({self.n} exist)")

    def _grow(self, extra):
        self.check_room(extra)
        need = self.n + extra
        cap = self.D.shape[1]
        if need <= cap:
            return
        new = max(need, 2 * cap)
        D = np.zeros((L.NFIELDS, new))
        D[:, :self.n] = self.D[:, :self.n]
        self.D = D
        for name in self._INT_ARRAYS:
            old = getattr(self, name)
            arr = np.zeros(new, old.dtype)
            arr[:self.n] = old[:self.n]
            setattr(self, name, arr)

    def append(self, x, y, radius, type_number):
        """New discs at the end; returns the slice of their slots (numbers = slots + 1)."""
        m = x.size
        self._grow(m)
        s = slice(self.n, self.n + m)
        self.D[:, s] = 0.0
        self.D[L.X, s] = x
        self.D[L.Y, s] = y
        self.D[L.RADIUS, s] = radius
        self.type_number[s] = int(type_number)
        self.fix[s] = 0
        self.order[s] = np.arange(self.n, self.n + m)
        self.slot[s] = np.arange(self.n, self.n + m)
        self.sorted = False
        self.n += m
        return s

    def set_mass(self, mask, mass, inertia):
        self.D[L.INV_MASS, :self.n][mask] = 1.0 / mass
        self.D[L.INV_INERTIA, :self.n][mask] = 1.0 / inertia

    def set_radii(self, slots, radius, mass, inertia):
        """Give the discs in ``slots`` their own ``radius``, ``mass`` and moment of
        ``inertia`` (arrays of one value per slot, checked by the caller:
        :meth:`balldem.Model.set_radii`)."""
        self.D[L.RADIUS, slots] = radius
        self.D[L.INV_MASS, slots] = 1.0 / mass
        self.D[L.INV_INERTIA, slots] = 1.0 / inertia

    # ------------------------------------------------------------- kinematics
    @staticmethod
    def fix_flags(x=False, y=False, spin=False):
        return (L.FIX_X if x else 0) | (L.FIX_Y if y else 0) | (L.FIX_SPIN if spin else 0)

    def hold(self, slots, x=False, y=False, spin=False):
        """Fix the given velocity components at zero."""
        self.fix[slots] |= self.fix_flags(x, y, spin)
        for flag, row in ((x, L.VX), (y, L.VY), (spin, L.SPIN)):
            self.D[row, slots] *= 0.0 if flag else 1.0

    def release(self, slots, x=True, y=True, spin=True):
        self.fix[slots] &= np.uint8(~self.fix_flags(x, y, spin) & 0xFF)

    # ------------------------------------------------------------- ordering
    def permute(self, perm):
        """Move every per-disc array to the new slots (new slot -> old slot ``perm``);
        returns the inverse map (old slot -> new slot) for the lists that index discs."""
        n = self.n
        inv = np.empty(n, np.int64)
        inv[perm] = np.arange(n)
        self.D[:, :n] = self.D[:, perm]
        for name in ("type_number", "type_index", "fix", "order"):
            a = getattr(self, name)
            a[:n] = a[:n][perm]
        self.slot[self.order[:n]] = np.arange(n)
        return inv

    # ------------------------------------------------------------- records and state
    def records(self):
        """Snapshot as a structured array in disc-number order (:data:`DISC_DTYPE`)."""
        n = self.n
        slots = self.slot[:n]
        D = self.D[:, slots]
        out = np.zeros(n, DISC_DTYPE)
        out["number"] = np.arange(1, n + 1)
        out["type"] = self.type_number[slots]
        for field, row in _RECORD_ROWS:
            out[field] = D[row]
        with np.errstate(divide="ignore"):
            out["mass"] = np.where(D[L.INV_MASS] > 0, 1.0 / np.where(D[L.INV_MASS] > 0, D[L.INV_MASS], 1.0), 0.0)
        fix = self.fix[slots]
        for name, flag in _FIX_FLAGS.items():
            out[f"fix_{name}"] = fix & flag != 0
        return out

    def state_arrays(self):
        n = self.n
        return {"discs_D": self.D[:, :n].copy(), "discs_type_number": self.type_number[:n].copy(),
                "discs_fix": self.fix[:n].copy(), "discs_order": self.order[:n].copy()}

    def state_meta(self):
        return {"n": self.n, "sorted": self.sorted, "max_discs": self.max_discs}

    @classmethod
    def check_state(cls, arrays, meta):
        """Check this component's part of a saved state (raises
        :class:`~balldem.errors.RestartError` naming the field); returns n."""
        from balldem.model import statecheck as sc

        sc.mapping(meta, "discs")
        n = sc.integer(sc.get(meta, "n", "discs"), "discs.n", minimum=0)
        sc.boolean(sc.get(meta, "sorted", "discs"), "discs.sorted")
        max_discs = sc.get(meta, "max_discs", "discs")
        if max_discs is not None:
            sc.integer(max_discs, "discs.max_discs", minimum=n)
        # a file from before the total-velocity rows has NFIELDS_V1 rows (the first cycle refills them from u)
        given = arrays.get("discs_D") if isinstance(arrays, dict) else None
        rows = given.shape[0] if isinstance(given, np.ndarray) and given.ndim == 2 else L.NFIELDS
        D = sc.array(arrays, "discs_D", np.float64, (L.NFIELDS_V1 if rows == L.NFIELDS_V1 else L.NFIELDS, n))
        sc.positive(D[L.RADIUS], "discs_D radius row")
        for row, name in ((L.INV_MASS, "inverse mass"), (L.INV_INERTIA, "inverse moment of inertia")):
            sc.nonnegative(D[row], f"discs_D {name} row")
        if ((D[L.INV_MASS] > 0) != (D[L.INV_INERTIA] > 0)).any():
            sc.fail("discs_D", "gives a disc a mass without a moment of inertia, or the other way round")
        types = sc.array(arrays, "discs_type_number", np.int64, (n,))
        sc.positive(types, "discs_type_number", "must hold type numbers (positive)")
        fix = sc.array(arrays, "discs_fix", np.uint8, (n,))
        sc.in_range(fix, "discs_fix", 0, (L.FIX_X | L.FIX_Y | L.FIX_SPIN) + 1)
        sc.permutation(sc.array(arrays, "discs_order", np.int64, (n,)), "discs_order")
        return n

    @classmethod
    def from_state(cls, arrays, meta):
        cls.check_state(arrays, meta)
        d = cls(meta["max_discs"])
        n = int(meta["n"])
        d._grow(n)
        d.n = n
        D = arrays["discs_D"]
        d.D[:D.shape[0], :n] = D
        d.type_number[:n] = arrays["discs_type_number"]
        d.fix[:n] = arrays["discs_fix"]
        d.order[:n] = arrays["discs_order"]
        d.slot[d.order[:n]] = np.arange(n)
        d.sorted = bool(meta["sorted"])
        return d
