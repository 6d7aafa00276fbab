"""The three-dimensional DEM model: spheres and plane walls in a box, optionally
periodic (the 3-D sibling of :class:`balldem.Model`, with the same design and names:
a thin coordinator of the state, the materials, the controls, and the cycle of
:mod:`balldem.spheres.stepper`).

The physics is the 2-D engine's: Cundall & Strack (1979) linear springs with BALL's
pair rule (thesis 6.3.2 step 8), the Coulomb limit on the elastic normal force,
Rayleigh damping as BALL (thesis 8.1.1, appendix B) and optional local damping,
FRACTION × the critical step, gravity (:mod:`balldem.spheres.contact`,
:mod:`balldem.spheres.cycle`).  Sphere numbers are 1-based and stable.

Shared with the disc model: writers on triggers (:meth:`Model.attach`,
:mod:`balldem.model.triggers`), progress of long runs (:mod:`balldem.model.progress`)
and an energy guard of the same design (:mod:`balldem.spheres.guard`); the critical
step follows a named rule (:mod:`balldem.spheres.timestep`).
"""

from __future__ import annotations

import numba
import numpy as np

from balldem.errors import BoundaryCollapsedError, InputError
from balldem.model.damping import RayleighDamping
from balldem.model.model import MAX_CYCLES
from balldem.model.model import _edits as edits
from balldem.model.progress import Progress
from balldem.model.triggers import Writers, as_trigger
from balldem.model.validate import integer, real
from balldem.spheres import layout as L
from balldem.spheres.cell import SphereCell, check_integral
from balldem.spheres.guard import SphereEnergyGuard
from balldem.spheres.materials import SphereTypeTable
from balldem.spheres.neighbours import shift_table
from balldem.spheres.state import ContactState, SphereArrays
from balldem.spheres.stepper import Stepper
from balldem.spheres.timestep import DEFAULT_RULE, check_rule, critical_step
from balldem.spheres.walls import PlaneWalls

SPHERE_DTYPE = np.dtype([
    ("number", "i8"), ("type", "i8"), ("x", "f8"), ("y", "f8"), ("z", "f8"), ("vx", "f8"), ("vy", "f8"),
    ("vz", "f8"), ("wx", "f8"), ("wy", "f8"), ("wz", "f8"), ("fx", "f8"), ("fy", "f8"), ("fz", "f8"),
    ("mx", "f8"), ("my", "f8"), ("mz", "f8"), ("radius", "f8"), ("mass", "f8"), ("fix_x", "?"), ("fix_y", "?"),
    ("fix_z", "?"), ("fix_spin", "?"),
])
_ROWS = (("x", L.X), ("y", L.Y), ("z", L.Z), ("vx", L.VX), ("vy", L.VY), ("vz", L.VZ), ("wx", L.WX),
         ("wy", L.WY), ("wz", L.WZ), ("fx", L.FX), ("fy", L.FY), ("fz", L.FZ), ("mx", L.MX), ("my", L.MY),
         ("mz", L.MZ), ("radius", L.RADIUS))
_FIX = (("fix_x", L.FIX_X), ("fix_y", L.FIX_Y), ("fix_z", L.FIX_Z), ("fix_spin", L.FIX_SPIN))

CONTACT_DTYPE = np.dtype([
    ("sphere1", "i8"), ("sphere2", "i8"), ("x", "f8"), ("y", "f8"), ("z", "f8"), ("dx", "f8"), ("dy", "f8"),
    ("dz", "f8"), ("nx", "f8"), ("ny", "f8"), ("nz", "f8"), ("overlap", "f8"), ("fn", "f8"), ("fsx", "f8"),
    ("fsy", "f8"), ("fsz", "f8"), ("sliding", "?"),
])
WALL_CONTACT_DTYPE = np.dtype([
    ("sphere", "i8"), ("wall", "U16"), ("x", "f8"), ("y", "f8"), ("z", "f8"), ("nx", "f8"), ("ny", "f8"),
    ("nz", "f8"), ("overlap", "f8"), ("fn", "f8"), ("fsx", "f8"), ("fsy", "f8"), ("fsz", "f8"), ("sliding", "?"),
])


def _xyz(name, v, n):
    """An (n, 3) float array from a 3-vector (the same for all) or n of them."""
    try:
        a = np.asarray(v, float)
    except (TypeError, ValueError):
        raise InputError(argument=name, reason=f"must be a 3-vector or one per sphere, got {v!r}"[:300]) from None
    if a.shape == (3,):
        a = np.broadcast_to(a, (n, 3))
    if a.shape != (n, 3):
        raise InputError(argument=name, reason=f"must have shape (3,) or ({n}, 3), got {a.shape}")
    if not np.isfinite(a).all():
        raise InputError(argument=name, reason="must be finite")
    return a


class Model:
    """Spheres and plane walls in the box 0 ≤ x ≤ lx, 0 ≤ y ≤ ly, 0 ≤ z ≤ lz.

    Parameters
    ----------
    lx, ly, lz : float
        The box: spheres are created inside it; a periodic direction wraps at its
        faces; a bounded, non-periodic one stops a run whose sphere leaves it.
    periodic : bool or (bool, bool, bool)
        Periodic directions (minimum image); each periodic length must exceed
        2 (2 r_max + skin).  Periodic in all three: the model has a periodic cell
        (:mod:`balldem.spheres.cell`), at rest the fixed box, deformed under
        :meth:`set_cell_control`.
    threads : int, optional
        Force chunks and the most numba threads used (default 2; one thread below
        ``PARALLEL_MIN_SPHERES`` spheres).  Results are bit-identical for the same
        ``threads`` on the same machine; another value changes the order of summation.
    skin : float, optional
        Verlet skin (default a quarter of the smallest radius at the first cycle).
    overlap_limit : float
        A run stops when an overlap exceeds this fraction of the smaller radius.
    bounded : bool
        Whether the non-periodic faces of the box bound the centres while cycling.
    energy_margin : float or None
        The energy guard's margin (:mod:`balldem.spheres.guard`, the disc model's
        design): a run stops with :class:`~balldem.errors.EnergyGrowthError` when the
        kinetic plus strain energy exceeds the energy at the last check plus the work
        put in since by more than this fraction of their magnitudes (default 1); None
        switches the guard off.
    timestep_rule : {"translational", "rotational"}
        The critical step's rule (:mod:`balldem.spheres.timestep`): "translational"
        (default, BALL's, thesis 6.3: 2√(m/k_max)) or "rotational" (PFC3D's: also
        the rotational mode 2√(I/(k_s r²)), √0.4 of it for k_n = k_s).

    Notes
    -----
    Methods that change the state outside the cycle make the energy guard take a new
    reference; writers attached with :meth:`attach` run between chunks of cycles, which
    does not change the results.
    """

    DEFAULT_THREADS = 2
    PARALLEL_MIN_SPHERES = 2_000

    def __init__(self, lx, ly, lz, periodic=False, threads=None, *, skin=None, overlap_limit=0.5, bounded=True,
                 energy_margin=1.0, timestep_rule=DEFAULT_RULE):
        self.lx = real("lx", lx, positive=True)
        self.ly = real("ly", ly, positive=True)
        self.lz = real("lz", lz, positive=True)
        if isinstance(periodic, (bool, np.bool_)):
            periodic = (bool(periodic),) * 3
        try:
            flags = tuple(periodic)
        except TypeError:
            flags = ()
        if len(flags) != 3 or not all(isinstance(f, (bool, np.bool_)) for f in flags):
            raise InputError(argument="periodic", reason=f"must be True, False or three of them, got {periodic!r}")
        self.periodic = tuple(bool(f) for f in flags)
        self.threads = self.DEFAULT_THREADS if threads is None else integer("threads", threads, minimum=1)
        self.skin = None if skin is None else real("skin", skin, positive=True)
        self.overlap_limit = real("overlap_limit", overlap_limit, positive=True)
        if not isinstance(bounded, (bool, np.bool_)):
            raise InputError(argument="bounded", reason=f"must be True or False, got {bounded!r}")
        self.bounded = bool(bounded)
        self._guard = SphereEnergyGuard()
        self.energy_margin = energy_margin
        self._timestep_rule = check_rule(timestep_rule)
        self.writers = Writers()
        self.state = SphereArrays()
        self.contacts_state = ContactState()
        self.walls_table = PlaneWalls()
        self.types = SphereTypeTable()
        self._stepper = Stepper(self)
        self._fraction = 0.1
        self._damping = RayleighDamping()
        self._local_damping = 0.0
        self._gravity = (0.0, 0.0, 0.0)
        self.cycles = 0
        self._time_base = 0.0
        self._cycles_at_base = 0
        self._dt_base = None
        self._track_energy = False
        self._energy = np.zeros((self.threads, L.NENERGY))
        self._info = np.zeros(2)
        self._shift = shift_table(self.periodic_lengths)
        self.cell = SphereCell(self.lx, self.ly, self.lz, active=all(self.periodic))
        self.boundary = None  # stress-controlled boundary spheres (:mod:`balldem.spheres.boundary`)

    # ------------------------------------------------------------------ geometry
    @property
    def n(self):
        return self.state.n

    @property
    def periodic_lengths(self):
        """(3,) the periodic lengths, 0 in a direction that is not periodic."""
        return np.array([L_ if p else 0.0 for L_, p in zip((self.lx, self.ly, self.lz), self.periodic)])

    @property
    def shift(self):
        """(27, 3) the image shifts of the codes (h·k in the periodic cell)."""
        return self.cell.shift if self.cell.active else self._shift

    @property
    def volume(self):
        """The box's lx·ly·lz, or the periodic cell's det h."""
        if self.cell.active:
            return self.cell.volume
        return self.lx * self.ly * self.lz

    # ------------------------------------------------------------------ the periodic cell
    def set_cell_control(self, stress=None, strain_rate=None, gain=0.5, max_strain_rate=None, tolerance=1e-3,
                         window=100, stress_scale=None, *, control_every=None, integral_gain=None, integral=None):
        """The mixed stress/strain-rate control of the periodic cell, component by
        component (:meth:`balldem.spheres.cell.SphereCell.set_control`): ``stress`` and
        ``strain_rate`` map "xx", "yy", "zz", "xy", "xz", "yz" to targets (compression
        positive); a component in neither has strain rate 0.  ``control_every`` (M, cycles
        between the controller's steps, default 4), ``integral_gain`` (default 0.1; 0:
        proportional control) and ``integral`` (when the integral term acts: "driven", the
        default, while some strain rate is prescribed non-zero; "always", under stress alone
        too) change the controller's settings when given (docs/spheres.md, "The periodic
        cell"; :mod:`balldem.spheres.cell`).  (The energy guard keeps its
        reference: the control changes no state, and the cell's work is counted step by
        step, :mod:`balldem.spheres.guard`.)"""
        if self.cell.active:
            if len(self.walls_table):
                raise InputError(argument="walls", reason="a deforming periodic cell has no walls (the cell is the "
                                 "boundary); make the model without them")
            if any(self._gravity):
                raise InputError(argument="gravity", reason="a deforming periodic cell has no gravity (nothing "
                                 "would hold the spheres up); set it to (0, 0, 0)")
        if integral_gain is not None:
            integral_gain = real("integral_gain", integral_gain, nonnegative=True)
        if integral is not None:
            check_integral(integral)  # (before any setting changes: a refused call changes nothing)
        if control_every is not None:
            self.cell.control_every = control_every  # (checked there)
        if integral is not None:
            self.cell.integral = integral
        if integral_gain is not None:
            self.cell.integral_gain = integral_gain
        self.cell.set_control(stress=stress, strain_rate=strain_rate, gain=gain, max_strain_rate=max_strain_rate,
                              tolerance=tolerance, window=window, stress_scale=stress_scale)

    @property
    def cell_reached(self):
        """Every held component of the cell within tolerance for ``window`` cycles."""
        return self.cell.reached

    @property
    def cell_matrix(self):
        """(3, 3) a copy of the cell matrix h (columns the cell vectors)."""
        return self.cell.h.copy()

    def cell_strain(self):
        """The cell's engineering strains since the reference (compression positive)."""
        return self.cell.strain()

    def reset_cell_strain(self):
        """Make the present cell the strain reference."""
        self.cell.reset_strain()

    def _cell_moved(self):
        c = self.cell
        return c.active and (not c.at_rest or not np.array_equal(c.h, np.diag([self.lx, self.ly, self.lz])))

    @property
    def bounds(self):
        """(lo, hi): the box the centres must stay in while cycling (±1e300: none)."""
        lo = np.full(3, -1e300)
        hi = np.full(3, 1e300)
        if self.bounded:
            for a, (length, p) in enumerate(zip((self.lx, self.ly, self.lz), self.periodic)):
                if not p:
                    lo[a], hi[a] = 0.0, length
        return lo, hi

    def check_periodic_room(self, during_run=False):
        """The periodic lengths (cell widths) exceed twice the neighbour reach: InputError
        when they were given so, BoundaryCollapsedError when the cell's own deformation
        (``during_run``, or the cell as the last run left it) narrowed it."""
        lengths = self.periodic_lengths
        if not lengths.any():
            return
        reach = 2.0 * float(self.state.row(L.RADIUS).max()) + self.skin_length()
        if self.cell.active:
            # the cell: the widths between opposite faces (the box's lengths while it is a box)
            left = self.cell.h_after_run
            moved = during_run or (left is not None and np.array_equal(left, self.cell.h))
            for name, width in zip("xyz", self.cell.widths()):
                if not width > 2.0 * reach:
                    k = "xyz".index(name) + 1
                    if moved:
                        # the cell's own deformation narrowed it: the sample collapsed, not bad input
                        raise BoundaryCollapsedError(
                            f"the periodic cell has narrowed to a width of {width:.6g} between the faces of cell "
                            f"vector {k} by cycle {self.cycles}, below twice the reach 2 r_max + skin = {reach:.6g} "
                            "of the neighbour search: the packing collapsed under its control (a mechanism that "
                            "cannot carry the held stresses)")
                    raise InputError(argument=f"l{name}", reason=f"(periodic) must exceed twice the reach 2 r_max + "
                                     f"skin = {reach:.6g} of the neighbour search, got a cell width of {width:.6g} "
                                     f"between the faces of cell vector {k}")
            return
        for name, length in zip("xyz", lengths):
            if length > 0.0 and not length > 2.0 * reach:
                raise InputError(argument=f"l{name}", reason=f"(periodic) must exceed twice the reach 2 r_max + "
                                 f"skin = {reach:.6g} of the neighbour search, got {length}")

    # ------------------------------------------------------------------ materials
    @edits
    def set_type(self, type, radius=None, density=None, normal_stiffness=None, shear_stiffness=None,
                 friction=None, cohesion=None):
        """Define or change a sphere/wall type (BALL's RADIUS, DENSITY (mass per unit
        volume here), NORMALSTIFFNESS, SHEARSTIFFNESS, FRICTION, COHESION)."""
        type, values = self.types.check(type, radius=radius, density=density, normal_stiffness=normal_stiffness,
                                        shear_stiffness=shear_stiffness, friction=friction, cohesion=cohesion)
        self.types.set(type, **values)
        s = self.state
        if s.n:
            mask = s.type_number[:s.n] == type
            if mask.any():
                if "radius" in values:
                    s.D[L.RADIUS, :s.n][mask] = values["radius"]
                    self.contacts_state.stale = True
                self._refresh_mass(mask)

    def _refresh_mass(self, mask):
        s = self.state
        numbers = s.type_number[:s.n]
        for number in np.unique(numbers[mask]):
            t = self.types.get(number)
            if t.density is None or t.radius is None:
                continue
            m, inertia = self.types.mass_and_inertia(number)
            sel = mask & (numbers == number)
            s.D[L.INV_MASS, :s.n][sel] = 1.0 / m
            s.D[L.INV_INERTIA, :s.n][sel] = 1.0 / inertia

    # ------------------------------------------------------------------ spheres
    @edits
    def create_spheres(self, x, y, z, type):
        """Create spheres of one type at the given centres (inside the box); returns
        their numbers (1-based, stable)."""
        try:
            x, y, z = (np.atleast_1d(np.asarray(a, float)) for a in (x, y, z))
        except (TypeError, ValueError):
            raise InputError(f"x, y and z must be sequences of real numbers, got {x!r}, {y!r}, {z!r}"[:300]) \
                from None
        if not (x.shape == y.shape == z.shape) or x.ndim != 1:
            raise InputError(f"x, y and z must be equal-length sequences, got shapes {x.shape}, {y.shape}, "
                             f"{z.shape}")
        r = self.types.require(type, "radius", what="sphere").radius
        if self._cell_moved():
            sf = np.linalg.solve(self.cell.h, np.vstack([x, y, z]))
            bad = ~np.isfinite(sf).all(axis=0) | (sf < 0).any(axis=0) | (sf > 1).any(axis=0)
            if bad.any():
                k = int(np.argmax(bad))
                raise InputError(argument="x", reason=f"of sphere {k} (of those given) must lie in the periodic cell "
                                 f"(fractional coordinates in [0, 1]), got ({x[k]!r}, {y[k]!r}, {z[k]!r})")
        for name, a, length in (() if self._cell_moved() else
                                (("x", x, self.lx), ("y", y, self.ly), ("z", z, self.lz))):
            bad = ~np.isfinite(a) | (a < 0) | (a > length)
            if bad.any():
                k = int(np.argmax(bad))
                raise InputError(argument=name, reason=f"of sphere {k} (of those given) must lie in the box "
                                 f"0 ≤ {name} ≤ {length}, got {float(a[k])!r}")
        s = self.state
        sl = s.append(x, y, z, r, int(type))
        mask = np.zeros(s.n, bool)
        mask[sl] = True
        self._refresh_mass(mask)
        self.contacts_state.stale = True
        return np.arange(sl.start + 1, sl.stop + 1)

    def _all_or(self, spheres):
        if spheres is None:
            return self.state.slot[:self.n]
        return self.state.slots_of(spheres)

    @edits
    def set_velocities(self, velocity=None, spin=None, spheres=None):
        """Set the velocity and/or spin (3-vectors, one for all or one per sphere) of
        ``spheres`` (numbers; default all, in number order).  Velocities are those of
        the half step (central differences)."""
        slots = self._all_or(spheres)
        v = None if velocity is None else _xyz("velocity", velocity, slots.size)
        w = None if spin is None else _xyz("spin", spin, slots.size)
        D = self.state.D
        if v is not None:
            D[L.VX, slots], D[L.VY, slots], D[L.VZ, slots] = v.T
        if w is not None:
            D[L.WX, slots], D[L.WY, slots], D[L.WZ, slots] = w.T

    @edits
    def apply_force(self, spheres, force):
        """A constant external force on each of ``spheres``, every cycle until changed."""
        slots = self.state.slots_of(spheres)
        f = _xyz("force", force, slots.size)
        D = self.state.D
        D[L.AFX, slots], D[L.AFY, slots], D[L.AFZ, slots] = f.T

    @edits
    def fix(self, spheres, x=False, y=False, z=False, spin=False):
        """Hold the given velocity components and/or the spin of ``spheres`` at zero."""
        slots = self.state.slots_of(spheres)
        bits = (L.FIX_X if x else 0) | (L.FIX_Y if y else 0) | (L.FIX_Z if z else 0) | (L.FIX_SPIN if spin else 0)
        self.state.fix[slots] |= bits

    @edits
    def free(self, spheres, x=True, y=True, z=True, spin=True):
        slots = self.state.slots_of(spheres)
        bits = (L.FIX_X if x else 0) | (L.FIX_Y if y else 0) | (L.FIX_Z if z else 0) | (L.FIX_SPIN if spin else 0)
        self.state.fix[slots] &= ~bits

    # ------------------------------------------------------------------ walls
    @edits
    def define_wall(self, name, point, normal, velocity=(0.0, 0.0, 0.0), type=1):
        """A plane wall through ``point`` with unit ``normal`` towards the spheres,
        translating with ``velocity``, its contacts using ``type``'s stiffnesses and
        friction (:mod:`balldem.spheres.walls`).  Returns its index."""
        if self._cell_moved():
            raise InputError(argument="name", reason=f"(wall {name!r}): a deforming periodic cell has no walls")
        k = self.walls_table.define(name, point, normal, velocity, type)
        self.contacts_state.stale = True
        return k

    @edits
    def set_wall_velocity(self, name, velocity):
        self.walls_table.set_velocity(name, velocity)

    # ------------------------------------------------------------------ stress-controlled boundary
    @edits
    def set_boundary(self, spheres, stress, axis="z", sides=4, angle=0.0, platens=None, tolerance=None,
                     shares="equal"):
        """Stress-controlled boundary spheres on the lateral surface of a prismatic
        sample along ``axis`` (BALL's constrained discs, thesis 7.3.2, in 3-D): the
        faces of a ``sides``-gon at ``angle`` carry the lateral stress ``stress`` (σ3,
        compression positive) over the centre-line area w_k·H, shared among each face's
        spheres by ``shares`` ("equal", as BALL, or "tributary"); ``platens`` = (bottom,
        top) wall names define H
        (:mod:`balldem.spheres.boundary`).  Replaces any boundary before."""
        from balldem.spheres.boundary import SphereBoundary

        self.boundary = SphereBoundary.build(self, spheres, stress, axis=axis, sides=sides, angle=angle,
                                             platens=platens, tolerance=tolerance, shares=shares)

    @edits
    def set_boundary_stress(self, stress):
        """Change the lateral stress σ3 of the boundary (compression positive)."""
        if self.boundary is None:
            raise InputError(argument="stress", reason="(boundary) cannot be set: there is no boundary; use "
                             "set_boundary first")
        self.boundary.stress = real("stress", stress, nonnegative=True)

    @edits
    def clear_boundary(self):
        """Remove the stress-controlled boundary (its spheres become free spheres)."""
        self.boundary = None

    def boundary_dimensions(self):
        """The boundary's height, cross-section area, volume A·H, face distances,
        widths and forces now (:meth:`balldem.spheres.boundary.SphereBoundary.dimensions`)."""
        if self.boundary is None:
            raise InputError(argument="boundary", reason="is not set; use set_boundary first")
        return self.boundary.dimensions(self)

    # ------------------------------------------------------------------ controls
    @property
    def fraction(self):
        """BALL's FRACTION: the time step as a fraction of the critical step."""
        return self._fraction

    @fraction.setter
    def fraction(self, value):
        value = real("fraction", value, positive=True)
        if value > 1.0:
            raise InputError(argument="fraction", reason=f"must not exceed 1 (a fraction of the critical step), "
                                                         f"got {value}")
        self._fraction = value
        self._guard.invalidate()

    @property
    def energy_margin(self):
        """The energy guard's margin (:mod:`balldem.spheres.guard`), None: the guard is off."""
        return self._energy_margin

    @energy_margin.setter
    def energy_margin(self, value):
        self._energy_margin = None if value is None else real("energy_margin", value, positive=True)
        self._guard.invalidate()

    @property
    def timestep_rule(self):
        """The critical step's rule, "translational" (BALL's, the default) or
        "rotational" (PFC3D's, the rotational mode included):
        :mod:`balldem.spheres.timestep`."""
        return self._timestep_rule

    @timestep_rule.setter
    def timestep_rule(self, value):
        self._timestep_rule = check_rule(value)
        self._guard.invalidate()

    @property
    def track_energy(self):
        """Whether the compiled loop sums the work and dissipation accounts
        (:attr:`energy_accumulators`; :func:`balldem.spheres.measure.start_energy_tracking`).
        Setting it makes the energy guard take a new reference (with tracking on it also
        checks runs with moving walls and a deforming cell)."""
        return self._track_energy

    @track_energy.setter
    def track_energy(self, value):
        if not isinstance(value, (bool, np.bool_)):
            raise InputError(argument="track_energy", reason=f"must be True or False, got {value!r}")
        self._track_energy = bool(value)
        self._guard.invalidate()

    @property
    def gravity(self):
        return self._gravity

    @gravity.setter
    def gravity(self, value):
        try:
            gx, gy, gz = value
        except (TypeError, ValueError):
            raise InputError(argument="gravity", reason=f"must be three numbers (gx, gy, gz), got {value!r}") \
                from None
        g = (real("gx", gx), real("gy", gy), real("gz", gz))
        if any(g) and self._cell_moved():
            raise InputError(argument="gravity", reason="a deforming periodic cell has no gravity")
        self._gravity = g
        self._guard.invalidate()

    def set_gravity(self, gx=None, gy=None, gz=None):
        g = self._gravity
        self.gravity = (g[0] if gx is None else gx, g[1] if gy is None else gy, g[2] if gz is None else gz)

    @edits
    def set_damping(self, lmin, fmin, im=0, ik=0):
        """BALL's DAMPING LMIN FMIN IM IK: Rayleigh damping (:mod:`balldem.model.damping`)."""
        self._damping = RayleighDamping.from_ball(lmin, fmin, im, ik)

    @edits
    def set_rayleigh(self, alpha=0.0, beta=0.0):
        """Rayleigh damping given directly by α (1/time, mass-proportional) and β (time,
        stiffness-proportional): λ_min = √(αβ), ω_min = √(α/β) in BALL's terms; either 0
        switches its part off (IM or IK = 1)."""
        alpha = real("alpha", alpha, nonnegative=True)
        beta = real("beta", beta, nonnegative=True)
        import math

        if alpha > 0 and beta > 0:
            lmin, omega = math.sqrt(alpha * beta), math.sqrt(alpha / beta)
            d = RayleighDamping(lmin, omega / (2 * math.pi), 0, 0)
        elif alpha > 0:  # λ_min ω_min = α with IK = 1
            d = RayleighDamping(alpha / (2 * math.pi), 1.0, 0, 1)
        elif beta > 0:  # λ_min / ω_min = β with IM = 1
            d = RayleighDamping(beta * 2 * math.pi, 1.0, 1, 0)
        else:
            d = RayleighDamping()
        self._damping = d

    @property
    def damping(self):
        return self._damping

    @property
    def local_damping(self):
        return self._local_damping

    @edits
    def set_local_damping(self, coefficient):
        """Local non-viscous damping (Cundall 1987): each force and moment component is
        reduced by coefficient·abs(F) against the velocity."""
        c = real("coefficient", coefficient, nonnegative=True)
        if c >= 1.0:
            raise InputError(argument="coefficient", reason=f"(local damping) must be below 1, got {c}")
        self._local_damping = c

    # ------------------------------------------------------------------ time step
    @property
    def critical_timestep(self):
        """The critical step of :attr:`timestep_rule` over the sphere types in use,
        reduced for the damping (:func:`balldem.spheres.timestep.critical_step`): by
        default min of 2√(m/k_max) (:func:`balldem.model.damping.critical_step`,
        Cundall & Strack 1979, BALL's rule)."""
        used = np.unique(self.state.type_number[:self.n]).tolist()
        if not used:
            raise InputError("there are no spheres, so there is no time step")
        return critical_step(self.types, used, self._damping, self._timestep_rule)

    @property
    def timestep(self):
        """The step used: FRACTION × the critical step."""
        return self._fraction * self.critical_timestep

    @property
    def time(self):
        if self._dt_base is None:
            return self._time_base
        return self._time_base + (self.cycles - self._cycles_at_base) * self._dt_base

    def skin_length(self):
        if self.skin is None:
            self.skin = 0.25 * float(self.state.row(L.RADIUS).min())
        return self.skin

    @property
    def energy_accumulators(self):
        """(threads, NENERGY) friction, contact damping, global damping, wall work, cell work."""
        if self._energy.shape[0] != self.threads:
            self._energy = np.zeros((self.threads, L.NENERGY))
        return self._energy

    @property
    def rebuilds(self):
        return self.contacts_state.rebuilds

    @property
    def nbytes(self):
        """Bytes of the arrays that grow with the packing (spheres, lists, buffers)."""
        s, c = self.state, self.contacts_state
        arrays = [s.D, s.type_number, s.type_index, s.fix, s.order, s.slot, c.start, c.pj, c.img, c.P]
        if self._stepper.F is not None:
            arrays.append(self._stepper.F)
        return int(sum(a.nbytes for a in arrays))

    # ------------------------------------------------------------------ cycling
    def cycle(self, n, progress=None):
        """Run ``n`` calculation cycles (BALL's CYCLE N).

        ``progress``: True to show a progress bar (cycles done, rate, time left) on
        stderr, False never; None (default) shows it only where a person is watching
        (a terminal or a Jupyter kernel) and only for runs longer than a second
        (:mod:`balldem.model.progress`).  Writers attached with :meth:`attach` run when
        their triggers fire; the energy guard checks on its schedule
        (:mod:`balldem.spheres.guard`).  The compiled loop runs in chunks that end where
        a writer is due, the guard checks or the bar is updated: the results do not
        depend on the chunks.
        """
        n = integer("n", n, minimum=0)
        if n > MAX_CYCLES:
            raise InputError(argument="n", reason=f"must be at most {MAX_CYCLES} (2**62) cycles, got {n}")
        if progress is not None and not isinstance(progress, (bool, np.bool_)):
            raise InputError(argument="progress", reason=f"must be True, False or None, got {progress!r}")
        if n == 0:
            return
        self.prepare()
        dt = self.timestep
        if dt != self._dt_base:
            self._time_base = self.time
            self._cycles_at_base = self.cycles
            self._dt_base = dt
        numba.set_num_threads(self._threads_to_use())
        guard = self._guard
        reporter = Progress(n, self.n, enabled=progress, unit="sphere")
        try:
            done = 0
            while done < n:
                guard.begin(self)
                chunk = min(n - done, self.writers.cycles_to_next(self.cycles), reporter.chunk)
                due = guard.cycles_to_next(self)
                if due is not None:
                    chunk = min(chunk, due)
                done += self._stepper.run(chunk, dt)
                guard.after(self)
                reporter.update(done)
                self.writers.run_due(self)
        finally:
            reporter.finish()

    # ------------------------------------------------------------------ writers
    def attach(self, writer, trigger):
        """Run a writer while cycling (HOOMD-blue's writers on triggers, as
        :meth:`balldem.Model.attach`).

        Parameters
        ----------
        writer : callable
            Called as ``writer(model)`` with this model, after the cycle at which the
            trigger fires (its return value is ignored; an exception stops the run).
            For spheres: :class:`balldem.spheres.vtk.SphereVtkSeries` (a ParaView
            series), :class:`balldem.spheres.record.SphereRecord` (a record of the
            measurements), or any function of the model.
        trigger : int or balldem.model.triggers.Trigger
            N: every N cycles from now; or ``Periodic(N, phase)``, ``After(c1, c2, …)``
            or a Trigger of your own.

        Returns
        -------
        int
            A handle for :meth:`detach`.
        """
        if getattr(writer, "compiled", False):
            raise InputError(argument="writer", reason=f"is a compiled writer of the disc engine "
                             f"({type(writer).__name__}), which the sphere cycle does not run; attach a callable "
                             f"writer(model), e.g. balldem.spheres.record.SphereRecord")
        return self.writers.attach(writer, as_trigger(trigger, self.cycles))

    def detach(self, handle):
        """Remove a writer attached with :meth:`attach` (its handle)."""
        if isinstance(handle, bool) or not isinstance(handle, (int, np.integer)) or int(handle) not in self.writers:
            raise InputError(argument="handle", reason=f"must be a handle that attach returned and that is still "
                             f"attached, got {handle!r}")
        self.writers.detach(int(handle))

    @property
    def energy_guard(self):
        """The energy guard (:class:`balldem.spheres.guard.SphereEnergyGuard`):
        ``checks`` done, ``last`` check, ``blind(model)`` why it cannot check now."""
        return self._guard

    def prepare(self):
        self._stepper.prepare()

    def _threads_to_use(self):
        if self.n < self.PARALLEL_MIN_SPHERES:
            return 1
        return max(1, min(self.threads, numba.config.NUMBA_NUM_THREADS))

    # ------------------------------------------------------------------ views
    @property
    def spheres(self):
        """Snapshot of the spheres in number order (fields: number, type, x, y, z, vx,
        vy, vz, wx, wy, wz (spin), fx, fy, fz, mx, my, mz (out-of-balance force and
        moment of the last cycle), radius, mass, fix_x, fix_y, fix_z, fix_spin)."""
        s = self.state
        slots = s.slot[:s.n]
        out = np.zeros(s.n, SPHERE_DTYPE)
        out["number"] = np.arange(1, s.n + 1)
        out["type"] = s.type_number[slots]
        for name, row in _ROWS:
            out[name] = s.D[row, slots]
        inv = s.D[L.INV_MASS, slots]
        out["mass"] = np.where(inv > 0, 1.0 / np.where(inv > 0, inv, 1.0), 0.0)
        for name, bit in _FIX:
            out[name] = (s.fix[slots] & bit) != 0
        return out

    def _ensure_lists(self):
        if self.n and not self.contacts_state.current_for(self.n):
            self.prepare()

    def contact_count(self):
        """(sphere–sphere, sphere–wall) contacts: those whose stored normal force (of
        the last cycle) is positive."""
        self._ensure_lists()
        c = self.contacts_state
        return int(np.count_nonzero(c.P[L.P_FN] > 0)), int(np.count_nonzero(c.wall_P[L.P_FN] > 0))

    def _sliding(self, P, ti, tj):
        _, _, MU, COH = self.types.pair_tables()
        fs = np.sqrt((P[:, :3] ** 2).sum(axis=1))
        return fs >= MU[ti, tj] * P[:, L.P_FN] + COH[ti, tj] - 1e-12 * np.maximum(fs, 1.0)

    @property
    def contacts(self):
        """Snapshot of the sphere–sphere contacts carrying force (fields: sphere1,
        sphere2, x, y, z (contact point), dx, dy, dz (branch vector from sphere1's centre
        to sphere2's, nearest image), nx, ny, nz (unit normal from sphere1 to sphere2),
        overlap, fn (elastic normal force), fsx, fsy, fsz (shear force on sphere2),
        sliding)."""
        self._ensure_lists()
        s, c = self.state, self.contacts_state
        live = np.nonzero(c.P[L.P_FN] > 0)[0]
        i = np.repeat(np.arange(s.n), np.diff(c.start))[live]
        j = c.pj[live].astype(np.int64)
        D = s.D
        d = np.stack([D[L.X + a, j] + self.shift[c.img[live], a] - D[L.X + a, i] for a in range(3)], axis=1)
        dist = np.sqrt((d ** 2).sum(axis=1))
        nrm = d / dist[:, None]
        u = D[L.RADIUS, i] + D[L.RADIUS, j] - dist
        ai = D[L.RADIUS, i] - 0.5 * u
        a_, b_ = s.order[i] + 1, s.order[j] + 1
        flip = a_ > b_  # reported with sphere1 < sphere2: the force on the other one
        sign = np.where(flip, -1.0, 1.0)
        P = c.P[:, live].T
        out = np.zeros(live.size, CONTACT_DTYPE)
        out["sphere1"] = np.minimum(a_, b_)
        out["sphere2"] = np.maximum(a_, b_)
        cp = np.stack([D[L.X + a, i] for a in range(3)], axis=1) + ai[:, None] * nrm
        for a, ax in enumerate("xyz"):
            out[ax] = cp[:, a]
            out["d" + ax] = sign * d[:, a]
            out["n" + ax] = sign * nrm[:, a]
            out["fs" + ax] = sign * P[:, a]
        out["overlap"] = u
        out["fn"] = P[:, L.P_FN]
        ti, tj = s.type_index[i], s.type_index[j]
        out["sliding"] = self._sliding(P, ti, tj)
        return out[np.lexsort((out["sphere2"], out["sphere1"]))]

    @property
    def wall_contacts(self):
        """Snapshot of the sphere–wall contacts carrying force (fields: sphere, wall, x,
        y, z (contact point), nx, ny, nz (the wall's normal), overlap, fn, fsx, fsy, fsz
        (shear force on the sphere), sliding)."""
        self._ensure_lists()
        s, c, W = self.state, self.contacts_state, self.walls_table.data
        live = np.nonzero(c.wall_P[L.P_FN] > 0)[0]
        i = c.wall_sphere[live].astype(np.int64)
        w = c.wall_index[live].astype(np.int64)
        out = np.zeros(live.size, WALL_CONTACT_DTYPE)
        out["sphere"] = s.order[i] + 1
        out["wall"] = np.array(self.walls_table.names, dtype="U16")[w] if live.size else []
        nrm = np.stack([W[L.W_NX + a, w] for a in range(3)], axis=1)
        h = sum((s.D[L.X + a, i] - W[L.W_PX + a, w]) * nrm[:, a] for a in range(3))
        u = s.D[L.RADIUS, i] - h
        P = c.wall_P[:, live].T
        for a, ax in enumerate("xyz"):
            out[ax] = s.D[L.X + a, i] - (s.D[L.RADIUS, i] - 0.5 * u) * nrm[:, a]
            out["n" + ax] = nrm[:, a]
            out["fs" + ax] = P[:, a]
        out["overlap"] = u
        out["fn"] = P[:, L.P_FN]
        wt = self._stepper.wall_types[w] if self._stepper.wall_types.size else w.astype(np.int32)
        out["sliding"] = self._sliding(P, s.type_index[i], wt)
        return out

    @property
    def walls(self):
        """Snapshot of the walls (name, point, normal, velocity, type, force on it)."""
        return self.walls_table.records()

    # ------------------------------------------------------------------ output and state
    def write_vtk(self, path, **options):
        """Spheres, contacts and walls for ParaView (:func:`balldem.spheres.vtk.write_sphere_vtk`)."""
        from balldem.spheres.vtk import write_sphere_vtk

        return write_sphere_vtk(self, path, **options)

    def save(self, path):
        """Write an exact checkpoint, atomically (:mod:`balldem.spheres.checkpoint`)."""
        from balldem.spheres.checkpoint import save_checkpoint

        save_checkpoint(self, path)

    @classmethod
    def load(cls, path):
        """A model continuing bit-identically from the checkpoint ``path``."""
        from balldem.spheres.checkpoint import load_checkpoint

        return load_checkpoint(path, cls)

    def __repr__(self):
        return (f"spheres.Model({self.lx} x {self.ly} x {self.lz}, periodic={self.periodic}, {self.n} spheres, "
                f"{len(self.walls_table)} walls, cycle {self.cycles})")
