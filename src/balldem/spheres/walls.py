"""Plane walls: infinite planes given by a point and a unit normal (towards the side
the spheres are on), translating with a prescribed velocity.  (BALL's 2-D walls are
segments, :mod:`balldem.model.walls`; a bounded 3-D wall — a polygon — would add its
closest-point test beside the plane's.)"""

from __future__ import annotations

import numpy as np

from balldem.errors import InputError
from balldem.model.validate import integer, real
from balldem.spheres import layout as L

WALL_DTYPE = np.dtype([("name", "U16"), ("px", "f8"), ("py", "f8"), ("pz", "f8"), ("nx", "f8"), ("ny", "f8"),
                       ("nz", "f8"), ("vx", "f8"), ("vy", "f8"), ("vz", "f8"), ("type", "i8"), ("fx", "f8"),
                       ("fy", "f8"), ("fz", "f8")])


def _vector(name, v):
    try:
        a, b, c = v
    except (TypeError, ValueError):
        raise InputError(argument=name, reason=f"must be three numbers (x, y, z), got {v!r}") from None
    return real(f"{name}[0]", a), real(f"{name}[1]", b), real(f"{name}[2]", c)


class PlaneWalls:
    """The walls of a sphere model: float data ``(NWALL_FIELDS, nwalls)``, names, types."""

    def __init__(self):
        self.data = np.zeros((L.NWALL_FIELDS, 0))
        self.names: list[str] = []
        self.type_numbers: list[int] = []

    def __len__(self):
        return len(self.names)

    def define(self, name, point, normal, velocity=(0.0, 0.0, 0.0), type=1):
        """Add a wall; everything is checked before anything changes.  Returns its index."""
        if not isinstance(name, str) or not name.strip() or len(name.strip()) > 16:
            raise InputError(argument="name", reason=f"must be a non-empty string of at most 16 characters, "
                                                     f"got {name!r}")
        name = name.strip().upper()
        if name in self.names:
            raise InputError(argument="name", reason=f"must be new: a wall {name!r} exists already")
        p = _vector("point", point)
        nv = np.array(_vector("normal", normal))
        length = float(np.sqrt(nv @ nv))
        if not length > 0.0:
            raise InputError(argument="normal", reason=f"must not be the zero vector, got {tuple(normal)!r}")
        nv /= length
        v = _vector("velocity", velocity)
        type = integer("type", type, minimum=1)
        col = np.zeros(L.NWALL_FIELDS)
        col[[L.W_PX, L.W_PY, L.W_PZ]] = p
        col[[L.W_NX, L.W_NY, L.W_NZ]] = nv
        col[[L.W_VX, L.W_VY, L.W_VZ]] = v
        col[[L.W_PX_REF, L.W_PY_REF, L.W_PZ_REF]] = p
        self.data = np.ascontiguousarray(np.concatenate([self.data, col[:, None]], axis=1))
        self.names.append(name)
        self.type_numbers.append(type)
        return len(self.names) - 1

    def index(self, name):
        key = str(name).strip().upper()
        if key not in self.names:
            raise InputError(argument="wall", reason=f"{name!r} is not defined; walls: {self.names or 'none'}")
        return self.names.index(key)

    def set_velocity(self, name, velocity):
        k = self.index(name)
        self.data[[L.W_VX, L.W_VY, L.W_VZ], k] = _vector("velocity", velocity)

    def records(self):
        out = np.zeros(len(self), WALL_DTYPE)
        W = self.data
        out["name"] = self.names
        for f, row in (("px", L.W_PX), ("py", L.W_PY), ("pz", L.W_PZ), ("nx", L.W_NX), ("ny", L.W_NY),
                       ("nz", L.W_NZ), ("vx", L.W_VX), ("vy", L.W_VY), ("vz", L.W_VZ), ("fx", L.W_FX),
                       ("fy", L.W_FY), ("fz", L.W_FZ)):
            out[f] = W[row]
        out["type"] = self.type_numbers
        return out
