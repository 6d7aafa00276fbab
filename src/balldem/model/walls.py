"""Walls (BALL's DEFWALL / ALTWALL, thesis appendix B): named finite line
segments given by a centre (xc, yc), an angle θ, extents H1 behind and H2 ahead
of the centre along (cos θ, sin θ), a translational velocity (ẋ, ẏ), a rotational
velocity θ̇ about the centre (degrees per unit time, as BALL), and a type whose
stiffness and friction the wall contacts use.  Walls are kinematic: they move
with their prescribed velocities whatever the forces on them, which are summed
for output.  Both faces and both ends of a wall are in contact with discs.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from balldem.errors import InputError
from balldem.kernels.layout import (
    NWALL_FIELDS, W_ANGLE, W_ANGLE_REF, W_FX, W_FY, W_H1, W_H2, W_MOMENT, W_SPIN, W_VX, W_VY, W_XC, W_XC_REF, W_YC, W_YC_REF,
)
from balldem.model.validate import integer, real

WALL_DTYPE = np.dtype([
    ("name", "U16"), ("xc", "f8"), ("yc", "f8"), ("angle_deg", "f8"), ("h1", "f8"), ("h2", "f8"),
    ("vx", "f8"), ("vy", "f8"), ("spin_deg", "f8"), ("type", "i8"),
    ("fx", "f8"), ("fy", "f8"), ("moment", "f8"),
    ("x1", "f8"), ("y1", "f8"), ("x2", "f8"), ("y2", "f8"),
])


class WallKernel(NamedTuple):
    data: np.ndarray  # (NWALL_FIELDS, walls) float64, balldem.kernels.layout W_* rows
    type_index: np.ndarray  # (walls,) int32 material-table indices


class WallTable:
    def __init__(self, max_walls=None):
        self.names: list[str] = []
        self.type_numbers: list[int] = []
        self.data = np.zeros((NWALL_FIELDS, 0))
        self.max_walls = max_walls

    def __len__(self):
        return len(self.names)

    def index(self, name) -> int:
        key = str(name).strip().upper()
        for k, n in enumerate(self.names):
            if n == key:
                return k
        raise InputError(f"no wall named {name!r}; walls defined: {', '.join(self.names) or 'none'}")

    def check_new_name(self, name):
        """The name of a new wall (stripped, upper case), checked: not empty, at most
        16 characters (the records' width), not taken."""
        key = str(name).strip().upper()
        if not key:
            raise InputError("wall name must not be empty")
        if len(key) > WALL_DTYPE["name"].itemsize // 4:
            raise InputError(f"wall name {key[:40]!r} is too long (at most {WALL_DTYPE['name'].itemsize // 4} "
                             "characters)")
        if key in self.names:
            raise InputError(problem=f"a wall named {key!r} already exists", use="alter_wall")
        return key

    def define(self, name, xc, yc, angle_deg, h1, h2, vx=0.0, vy=0.0, spin_deg=0.0, type_number=1):
        key = self.check_new_name(name)
        if self.max_walls is not None and len(self.names) >= self.max_walls:
            raise InputError(f"cannot define wall {key!r}: the limit NWALL = {self.max_walls} walls is reached")
        h1 = real("h1", h1, nonnegative=True)
        h2 = real("h2", h2, nonnegative=True)
        if h1 + h2 <= 0.0:
            raise InputError(f"wall {key!r} has zero length (h1 = {h1}, h2 = {h2}); h1 + h2 must be positive")
        col = np.zeros((NWALL_FIELDS, 1))
        col[W_XC] = real("xc", xc)
        col[W_YC] = real("yc", yc)
        col[W_ANGLE] = math.radians(real("angle_deg", angle_deg))
        col[W_H1] = h1
        col[W_H2] = h2
        col[W_VX] = real("vx", vx)
        col[W_VY] = real("vy", vy)
        col[W_SPIN] = math.radians(real("spin_deg", spin_deg))
        col[W_XC_REF] = col[W_XC]
        col[W_YC_REF] = col[W_YC]
        col[W_ANGLE_REF] = col[W_ANGLE]
        type_number = integer("type", type_number, minimum=1)
        # everything is checked: now change the table
        self.data = np.ascontiguousarray(np.concatenate([self.data, col], axis=1))
        self.names.append(key)
        self.type_numbers.append(type_number)
        return len(self.names) - 1

    def alter(self, name, vx=None, vy=None, spin_deg=None, type_number=None, xc=None, yc=None, angle_deg=None,
              h1=None, h2=None):
        """Change any subset of a wall's velocities, type, position, angle (degrees) and
        extents; everything is checked before anything changes.  Returns the wall
        index and whether the geometry changed (the neighbour lists must be rebuilt)."""
        k = self.index(name)
        new = {}
        for field, value, conv in ((W_VX, vx, None), (W_VY, vy, None), (W_XC, xc, None), (W_YC, yc, None)):
            if value is not None:
                new[field] = real({W_VX: "vx", W_VY: "vy", W_XC: "xc", W_YC: "yc"}[field], value)
        if spin_deg is not None:
            new[W_SPIN] = math.radians(real("spin", spin_deg))
        if angle_deg is not None:
            new[W_ANGLE] = math.radians(real("angle", angle_deg))
        for field, value, label in ((W_H1, h1, "h1"), (W_H2, h2, "h2")):
            if value is not None:
                new[field] = real(label, value, nonnegative=True)
        length = new.get(W_H1, self.data[W_H1, k]) + new.get(W_H2, self.data[W_H2, k])
        if length <= 0.0:
            raise InputError(f"wall {self.names[k]!r} would have zero length (h1 + h2 = {length}); "
                             "h1 + h2 must be positive")
        t = None if type_number is None else integer("type", type_number, minimum=1)
        for field, value in new.items():
            self.data[field, k] = value
        if t is not None:
            self.type_numbers[k] = t
        return k, bool(set(new) & {W_XC, W_YC, W_ANGLE, W_H1, W_H2})

    def remove(self, name):
        """Delete a wall; returns its former index (the walls after it move down one)."""
        k = self.index(name)
        self.data = np.ascontiguousarray(np.delete(self.data, k, axis=1))
        del self.names[k]
        del self.type_numbers[k]
        return k

    def records(self):
        out = np.zeros(len(self.names), WALL_DTYPE)
        d = self.data
        for k, name in enumerate(self.names):
            c, s = math.cos(d[W_ANGLE, k]), math.sin(d[W_ANGLE, k])
            out[k] = (name, d[W_XC, k], d[W_YC, k], math.degrees(d[W_ANGLE, k]), d[W_H1, k], d[W_H2, k],
                      d[W_VX, k], d[W_VY, k], math.degrees(d[W_SPIN, k]), self.type_numbers[k],
                      d[W_FX, k], d[W_FY, k], d[W_MOMENT, k],
                      d[W_XC, k] - d[W_H1, k] * c, d[W_YC, k] - d[W_H1, k] * s,
                      d[W_XC, k] + d[W_H2, k] * c, d[W_YC, k] + d[W_H2, k] * s)
        return out

    def kernel(self, type_index) -> WallKernel:
        return WallKernel(self.data, type_index)

    def state_arrays(self):
        return {"walls": self.data.copy()}

    def state_meta(self):
        return {"max_walls": self.max_walls, "names": list(self.names), "types": list(self.type_numbers)}

    @staticmethod
    def check_state(arrays, meta):
        """Check this component's part of a saved state (raises
        :class:`~balldem.errors.RestartError` naming the field); returns the wall count."""
        from balldem.model import statecheck as sc

        sc.mapping(meta, "walls")
        names = sc.sequence(sc.get(meta, "names", "walls"), "walls.names")
        nw = len(names)
        limit = WALL_DTYPE["name"].itemsize // 4
        for k, name in enumerate(names):
            if not isinstance(name, str) or not name or name != name.strip().upper() or len(name) > limit:
                sc.fail(f"walls.names[{k}]", f"must be a wall name (upper case, 1 to {limit} characters), "
                        f"got {name!r:.40}")
        if len(set(names)) != nw:
            sc.fail("walls.names", "must not name a wall twice")
        types = sc.sequence(sc.get(meta, "types", "walls"), "walls.types", nw)
        for k, t in enumerate(types):
            sc.integer(t, f"walls.types[{k}]", minimum=1)
        max_walls = sc.get(meta, "max_walls", "walls")
        if max_walls is not None:
            sc.integer(max_walls, "walls.max_walls", minimum=nw)
        data = sc.array(arrays, "walls", np.float64, (NWALL_FIELDS, nw))
        sc.nonnegative(data[W_H1], "walls h1 row")
        sc.nonnegative(data[W_H2], "walls h2 row")
        sc.positive(data[W_H1] + data[W_H2], "walls h1 + h2", "must be positive (a wall has a length)")
        return nw

    @classmethod
    def from_state(cls, arrays, meta):
        cls.check_state(arrays, meta)
        w = cls(meta["max_walls"])
        w.data = np.ascontiguousarray(arrays["walls"])
        w.names = list(meta["names"])
        w.type_numbers = [int(t) for t in meta["types"]]
        return w
