"""The energy guard: a run whose kinetic plus strain energy grows beyond the work put
into it stops with :class:`~balldem.errors.EnergyGrowthError` (an
:class:`~balldem.errors.InstabilityError`) naming the cycles.

What it compares.  At a *check*, one pass over the discs and the listed contacts
(:func:`balldem.kernels.guard2d.energy_state`) gives the energy
E = E_k + E_s (kinetic energy with the half-step velocities; strain energy ½k_nU²
from the present overlaps plus F_s²/2k_s of the shear forces carried) and two sums
over positions.  Between two checks the work put in is

* gravity: g·Δ(Σ m x), exact (the positions advance by v Δt);
* the applied forces and moments (constant between checks): Δ(Σ F·x + M·θ), exact;
* the walls: Σ over cycles of −(F·v + M·ω)Δt from the reactions on them, summed in
  the compiled loop (one product per wall and cycle);
* the stress-controlled boundary: −σ_x H̄ ΔW − σ_y W̄ ΔH from its dimensions at the two
  checks (trapezoidal: it misses the work of oscillations of the boundary within the
  interval, which is of second order).

Dissipation (damping, friction) only takes energy out, so in a sound integration
E_now ≤ E_last + W.  The check fails when ::

    E_now − (E_last + W) > margin · (E_last + |W_gravity| + |W_applied| + |W_walls| + |W_boundary|) + floor

``margin`` being :attr:`balldem.Model.energy_margin` (default 1: the energy may
not more than double what was there and what was put in), and ``floor`` a round-off
allowance, 10⁻¹² · N · ½ k_max r_max² (the energy of an overlap of 10⁻⁶ radii per disc).

When.  A first pass (the reference) at the first cycle after anything was changed
through the API (every :class:`~balldem.Model` method that changes the state outside
the cycle drops the reference), then a check at the first return of the compiled
loop (a neighbour rebuild, a writer due, the end of a ``cycle`` call) at least
``interval`` cycles after the last one, interval = min(100, max(1, (N + pairs) // 10)):
every return for a few discs (where a pass costs less than the Python work around
each return of the compiled loop), every 100 cycles or more from about 1000 discs and
pairs on.  A pass costs about 0.4 of a cycle (measured at 10⁵ discs, one thread), so
the guard costs at most 0.4 % there.

What it can catch: energy created by the integration — a step too large for the
stiffest contact (FRACTION close to 1 with the stiffness of a pair in series, discs
with several contacts), a contact unstable at any step, energy injected outside the
model's accounts — once it exceeds the margin, at most ``interval`` cycles and one
return of the compiled loop late.  What it cannot: an excess below the margin (the
leapfrog scheme's own overshoot, up to 1/(1 − (ωΔt/2)²) times the energy of the
fastest mode, is allowed for ωΔt below about 1.4); growth that takes many checks to
double (each check compares with the last, so slow growth, by less than the margin
per check, passes); a model that goes unstable in fewer cycles than one interval
and is stopped by the overlap, skin or finiteness tests first (those raise their own
:class:`~balldem.errors.InstabilityError`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from balldem.errors import EnergyGrowthError
from balldem.kernels.boundary2d import boundary_dimensions
from balldem.kernels.guard2d import energy_state
from balldem.kernels.measure2d import rolling_energy


@dataclass
class _Point:
    steps: int
    energy: float
    mx: float
    my: float
    applied: float
    width: float
    height: float


class EnergyGuard:
    """The energy guard of a model (see the module docstring)."""

    MAX_INTERVAL = 100
    COST_PER_CYCLE = 10  # discs + pairs per cycle of interval below MAX_INTERVAL

    def __init__(self):
        self.last = None  # _Point of the last check, None: take a reference first
        self.wall_work = np.zeros(1)  # the compiled loop's work.guard
        self.checks = 0

    def invalidate(self):
        """The state was changed outside the cycle: take a new reference."""
        self.last = None

    @classmethod
    def interval(cls, n, pairs):
        return min(cls.MAX_INTERVAL, max(1, (n + pairs) // cls.COST_PER_CYCLE))

    # ------------------------------------------------------------- passes
    def _point(self, model, tables, wall_types):
        s = model.state
        d, c = s.discs, s.contacts
        kn, ks = tables.kn, tables.ks
        ke, se, mx, my, applied = energy_state(d.n, d.D, d.type_index, c.start, c.pj, c.image, model.cell.h, c.pfs,
                                               s.walls.data,
                                               c.wall_disc, c.wall_index, c.wall_fs, wall_types, kn, ks)
        if c.pmr.shape[0] or c.wall_mr.shape[0]:  # the rolling springs store energy too (rolling resistance)
            se += rolling_energy(d.n, d.D, d.type_index, c.start, c.pj, c.pmr, c.wall_disc, c.wall_index, wall_types,
                                 c.wall_mr, tables.kr, ks)
        width = height = 0.0
        b = model.boundary
        if b.active and b._arrays is not None and b._arrays[0].shape[0]:
            k = b.kernel()
            width, height = boundary_dimensions(d.D, k.sides, k.side_start, k.side_axis, k.shares, s.walls.data,
                                                k.platens, k.platen_inset)
        return _Point(model._steps, ke + se, mx, my, applied, float(width), float(height))

    def begin(self, model, tables, wall_types):
        """Before cycling: take the reference if there is none."""
        if self.last is None and model.energy_margin is not None:
            self.last = self._point(model, tables, wall_types)
            self.wall_work[0] = 0.0

    def after(self, model, tables, wall_types):
        """After a return of the compiled loop: check when the interval has passed."""
        last = self.last
        if last is None or model.energy_margin is None:
            return
        s = model.state
        if model._steps - last.steps < self.interval(s.discs.n, s.contacts.pj.shape[0]):
            return
        now = self._point(model, tables, wall_types)
        self.checks += 1
        gx, gy = model.gravity
        w_gravity = gx * (now.mx - last.mx) + gy * (now.my - last.my)
        w_applied = now.applied - last.applied
        w_walls = float(self.wall_work[0])
        w_boundary = 0.0
        b = model.boundary
        if b.active and b._arrays is not None:
            start = b._arrays[1]
            sx, sy = float(b.stress[0]), float(b.stress[1])
            eh, ew = (float(v) for v in b.kernel().outer)
            if start[2] > start[0]:
                w_boundary -= sx * (0.5 * (last.height + now.height) + eh) * (now.width - last.width)
            if start[4] > start[2]:
                w_boundary -= sy * (0.5 * (last.width + now.width) + ew) * (now.height - last.height)
        work = w_gravity + w_applied + w_walls + w_boundary
        scale = last.energy + abs(w_gravity) + abs(w_applied) + abs(w_walls) + abs(w_boundary)
        bound = last.energy + work + model.energy_margin * scale + self.floor(model, tables)
        self.last = now
        self.wall_work[0] = 0.0
        if not now.energy <= bound:
            first = model.cycles - (now.steps - last.steps)
            raise EnergyGrowthError(
                f"the run went unstable between cycles {first} and {model.cycles}: the kinetic plus strain "
                f"energy grew from {last.energy:.6g} to {now.energy:.6g}, while the work put in ({work:.6g}) "
                f"allows at most {bound:.6g} (energy margin {model.energy_margin}); the integration created "
                f"energy: reduce FRACTION (now {model.fraction}) or the stiffness",
                cycle=model.cycles, since=first, energy=now.energy, bound=bound)

    @staticmethod
    def floor(model, tables):
        d = model.state.discs
        r = float(d.radius.max()) if d.n else 0.0
        return 1e-12 * max(d.n, 1) * 0.5 * float(np.max(tables.kn)) * r * r
