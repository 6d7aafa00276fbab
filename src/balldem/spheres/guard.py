"""The energy guard of the sphere engine: a run whose kinetic plus strain energy grows
beyond the work put into it stops with :class:`~balldem.errors.EnergyGrowthError` (an
:class:`~balldem.errors.InstabilityError`) naming the cycles.  The design is the disc
engine's (:mod:`balldem.model.guard`); what differs is where the checks sit and where
the work of walls and of the periodic cell comes from.

What it compares.  At a *check*, one pass over the spheres and the listed contacts
(:func:`energy_state`) gives E = E_k + E_s: the kinetic energy Σ ½mv² + ½Iω² with the
half-step velocities (the fluctuations in a periodic cell), and the strain energy
½k_nU² from the present overlaps plus ‖F_s‖²/2k_s of the shear forces carried, over the
sphere pairs and the sphere–wall candidates that overlap now.  Between two checks the
work put in is

* gravity and the applied forces (constant between checks): Σ (m g + F_applied)·Δx over
  the spheres, Δx each sphere's displacement between the checks, followed by number
  through the spatial re-sorting; in a periodic direction, where centres are wrapped at
  rebuilds, Δx is the image of the difference of the centres nearest to the mean
  half-step velocity of the two checks times the time between them (exact unless a
  sphere's mean velocity between two checks misses its displacement by half a periodic
  length);
* walls at rest do no work; moving walls' work, without energy tracking, is summed by the
  compiled loop every cycle from the walls' reactions and velocities, −Σ_w F_w·v_w Δt
  (:attr:`SphereEnergyGuard.wall_work`; the disc guard's design), the same first-order
  work as the tracked account's;
* the walls' and the stress-controlled boundary's work (``E_WALL_WORK``) and the
  deforming cell's (``E_CELL_WORK``) as the compiled loop sums them while
  ``track_energy`` is on (:func:`balldem.spheres.measure.start_energy_tracking`): the
  differences of the model's accumulators between the two checks, exact;
* without energy tracking, the stress-controlled boundary's work is estimated from its
  dimensions at the two checks, −σ3 H̄ ΔA (trapezoidal, as the disc guard does for its
  boundary; :meth:`balldem.spheres.boundary.SphereBoundary.dimensions`), and the
  deforming cell's from the controller's estimate −M Δt V σ:L of its control steps
  (:attr:`balldem.spheres.cell.SphereCell.work_estimate`, the disc guard's estimate).

(Until 2026-12-16 evening the walls' work was summed only while tracking, and the guard did
not check a run with a moving wall without it.)

The check fails when ::

    E_now − (E_last + W) > margin · (E_last + Σ abs(W_term)) + floor

``margin`` being the model's ``energy_margin`` (default 1, as for discs: the energy may
not more than double what was there and what was put in; None switches the guard off)
and ``floor`` a round-off allowance, 10⁻¹² · N · ½ k_max r_max².

When.  A reference pass at the first cycle after anything was changed through the API
(every :class:`~balldem.spheres.Model` method that changes the state outside the cycle
drops the reference, so does switching ``track_energy``), a first check 10 cycles
later (a setup unstable from the start grows fastest there), then a check every
:meth:`SphereEnergyGuard.interval` cycles on a fixed schedule: the
model runs the compiled loop in chunks that end at the checks (as it does for writers;
splitting the cycling does not change the results).  The interval is 10⁶ / (N + pairs)
cycles, at least 100 and at most 1000 (each chunk costs a call of the compiled loop,
about 50–200 µs, besides the pass), so the checks cost about 1 % of the run or less.
The schedule is in the checkpoint: a restarted run checks at the same cycles and stops
at the same one.

What it can catch: energy created by the integration — a step too large for the
stiffest mode (FRACTION close to 1, a sphere's rotational mode under the translational
time-step rule, :mod:`balldem.spheres.timestep`), energy injected outside the model's
accounts — once it exceeds the margin, at most one interval late.  What it cannot:
an excess below the margin; slow growth by less than the margin per interval; a model that
goes unstable faster than one interval and is stopped by the overlap, skin or
finiteness tests first (they raise their own :class:`~balldem.errors.InstabilityError`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from balldem.errors import EnergyGrowthError, RestartError
from balldem.spheres.layout import (
    AFX, AFY, AFZ, E_CELL_WORK, E_WALL_WORK, INV_INERTIA, INV_MASS, P_FSX, P_FSY, P_FSZ, RADIUS, VX, VY, VZ,
    W_NX, W_NY, W_NZ, W_PX, W_PY, W_PZ, WX, WY, WZ, X, Y, Z,
)


@njit(cache=True, boundscheck=False, error_model="numpy")
def energy_state(n, D, type_index, start, pj, img, P, shift, WL, wc_sphere, wc_wall, wc_P, wall_type, KN, KS):
    """(kinetic, strain) energy of the spheres and their contacts (module docstring).

    ``img``/``shift``: each pair's image code and the table of image shifts
    (:mod:`balldem.spheres.neighbours`, h·k in the periodic cell)."""
    ke = 0.0
    for i in range(n):
        im = D[INV_MASS, i]
        if im > 0.0:
            ke += (D[VX, i] * D[VX, i] + D[VY, i] * D[VY, i] + D[VZ, i] * D[VZ, i]) / im
        ii = D[INV_INERTIA, i]
        if ii > 0.0:
            ke += (D[WX, i] * D[WX, i] + D[WY, i] * D[WY, i] + D[WZ, i] * D[WZ, i]) / ii
    se = 0.0
    for i in range(n):
        xi = D[X, i]
        yi = D[Y, i]
        zi = D[Z, i]
        ri = D[RADIUS, i]
        ti = type_index[i]
        for k in range(start[i], start[i + 1]):
            j = pj[k]
            c = img[k]
            dx = D[X, j] + shift[c, 0] - xi
            dy = D[Y, j] + shift[c, 1] - yi
            dz = D[Z, j] + shift[c, 2] - zi
            rs = ri + D[RADIUS, j]
            d2 = dx * dx + dy * dy + dz * dz
            if d2 >= rs * rs:
                continue
            u = rs - np.sqrt(d2)
            tj = type_index[j]
            se += KN[ti, tj] * u * u
            ks = KS[ti, tj]
            if ks > 0.0:
                se += (P[P_FSX, k] * P[P_FSX, k] + P[P_FSY, k] * P[P_FSY, k] + P[P_FSZ, k] * P[P_FSZ, k]) / ks
    for k in range(wc_sphere.shape[0]):
        i = wc_sphere[k]
        w = wc_wall[k]
        h = ((D[X, i] - WL[W_PX, w]) * WL[W_NX, w] + (D[Y, i] - WL[W_PY, w]) * WL[W_NY, w]
             + (D[Z, i] - WL[W_PZ, w]) * WL[W_NZ, w])
        u = D[RADIUS, i] - h
        if u <= 0.0:
            continue
        ti = type_index[i]
        tw = wall_type[w]
        se += KN[ti, tw] * u * u
        ks = KS[ti, tw]
        if ks > 0.0:
            se += (wc_P[P_FSX, k] * wc_P[P_FSX, k] + wc_P[P_FSY, k] * wc_P[P_FSY, k]
                   + wc_P[P_FSZ, k] * wc_P[P_FSZ, k]) / ks
    return 0.5 * ke, 0.5 * se


#: cycles from a reference to the first check
FIRST_INTERVAL = 10


class SphereEnergyGuard:
    """The energy guard of a sphere model (see the module docstring).  ``last``: the
    check before (a dict), None until a reference is taken; ``checks``: how many
    checks have passed or failed."""

    MIN_INTERVAL = 100
    MAX_INTERVAL = 1000
    COST = 1_000_000  # (spheres + pairs) × cycles between two checks

    def __init__(self):
        self.last = None
        self.positions = None  # (6, n) centres and velocities by number − 1 at the last check, when loads work
        self.checks = 0
        #: the work moving walls did on the spheres since the last check or reference, summed by
        #: the compiled loop every cycle (−Σ_w F_w·v_w Δt; :func:`balldem.spheres.cycle.run_cycles`)
        self.wall_work = np.zeros(1)

    def invalidate(self):
        """The state was changed outside the cycle: take a new reference."""
        self.last = None
        self.positions = None

    @classmethod
    def interval(cls, n, pairs):
        return int(min(cls.MAX_INTERVAL, max(cls.MIN_INTERVAL, cls.COST // max(n + pairs, 1))))

    # ------------------------------------------------------------- what it can see
    @staticmethod
    def blind(model):
        """Why the guard cannot check now (a sentence), or None when it can."""
        if model.energy_margin is None:
            return "the guard is off (energy_margin=None)"
        return None

    def cycles_to_next(self, model):
        """Cycles to run before the next check (the chunk of the compiled loop), or None."""
        if self.last is None:
            return None
        return max(1, self.last["cycles"] + self.last["interval"] - model.cycles)

    @staticmethod
    def _first(interval):
        """The first check after a reference comes early (a setup that is unstable from
        the start grows fastest there), then every ``interval`` cycles."""
        return min(interval, FIRST_INTERVAL)

    # ------------------------------------------------------------- passes
    def _point(self, model):
        s, c = model.state, model.contacts_state
        st = model._stepper
        ke, se = energy_state(s.n, s.D, s.type_index, c.start, c.pj, c.img, c.P, model.shift, model.walls_table.data,
                              c.wall_sphere, c.wall_index, c.wall_P, st.wall_types, st.tables.kn, st.tables.ks)
        acc = model.energy_accumulators.sum(axis=0)
        point = {"cycles": int(model.cycles), "time": float(model.time), "energy": float(ke + se),
                 "tracked": bool(model.track_energy),
                 "wall_work": float(acc[E_WALL_WORK]), "cell_work": float(acc[E_CELL_WORK]),
                 "cell_estimate": float(model.cell.work_estimate) if model.cell.active else 0.0,
                 "interval": self.interval(s.n, int(c.pj.shape[0])), "area": 0.0, "height": 0.0}
        if model.boundary is not None and not model.track_energy:  # (tracked: its work is in E_WALL_WORK)
            dims = model.boundary.dimensions(model)
            point["area"], point["height"] = float(dims["area"]), float(dims["height"])
        return point

    def _positions(self, model):
        """(6, n): the centres and the half-step velocities by number − 1."""
        s = model.state
        x = np.empty((6, s.n))
        x[:3, s.order[:s.n]] = s.D[X:Z + 1, :s.n]
        x[3:, s.order[:s.n]] = s.D[VX:VZ + 1, :s.n]
        return x

    @staticmethod
    def _loads_work(model):
        """Whether gravity or an applied force can do work (then the positions are kept)."""
        s = model.state
        return any(model.gravity) or bool(np.any(s.D[AFX:AFZ + 1, :s.n]))

    def begin(self, model):
        """Before cycling: take the reference if there is none and the guard can check."""
        if self.last is None and self.blind(model) is None:
            self.last = self._point(model)
            self.last["interval"] = self._first(self.last["interval"])
            self.wall_work[0] = 0.0
            self.positions = self._positions(model) if self._loads_work(model) else None

    def _displacements(self, model, now, elapsed):
        """Each sphere's displacement since the last check: the difference of its centres,
        in a periodic direction the image nearest to its mean velocity × ``elapsed``."""
        last = self.positions
        d = now[:3] - last[:3]
        if not any(model.periodic):
            return d
        miss = d - 0.5 * (now[3:] + last[3:]) * elapsed
        if model.cell.active:  # images through the cell, h·k
            h = model.cell.h
            d -= h @ np.round(np.linalg.solve(h, miss))
        else:
            for a, length in enumerate(model.periodic_lengths):
                if length > 0.0:
                    d[a] -= length * np.round(miss[a] / length)
        return d

    def after(self, model):
        """After a chunk of cycles: check when the schedule says so."""
        last = self.last
        if last is None or model.cycles < last["cycles"] + last["interval"]:
            return
        if self.blind(model) is not None:  # (a change the API did not see: stop checking until the next edit)
            self.invalidate()
            return
        now = self._point(model)
        self.checks += 1
        terms = {"gravity and applied forces": 0.0, "walls and boundary (tracked)": 0.0, "cell (tracked)": 0.0,
                 "walls (summed)": 0.0, "boundary (estimated)": 0.0, "cell (estimated)": 0.0}
        walls = float(self.wall_work[0])
        self.wall_work[0] = 0.0
        positions = None
        if self.positions is not None:
            s = model.state
            positions = self._positions(model)
            d = self._displacements(model, positions, now["time"] - last["time"])
            inv = s.D[INV_MASS, s.slot[:s.n]]
            mass = np.where(inv > 0.0, 1.0 / np.where(inv > 0.0, inv, 1.0), 0.0)
            load = s.D[AFX:AFZ + 1, s.slot[:s.n]] + mass[None, :] * np.asarray(model.gravity, float)[:, None]
            terms["gravity and applied forces"] = float(np.sum(load * d))
        if last["tracked"] and now["tracked"]:
            terms["walls and boundary (tracked)"] = now["wall_work"] - last["wall_work"]
            terms["cell (tracked)"] = now["cell_work"] - last["cell_work"]
        else:
            terms["walls (summed)"] = walls
            if model.boundary is not None:
                terms["boundary (estimated)"] = (-float(model.boundary.stress) * 0.5
                                                 * (last["height"] + now["height"]) * (now["area"] - last["area"]))
            terms["cell (estimated)"] = now["cell_estimate"] - last.get("cell_estimate", 0.0)
        work = sum(terms.values())
        scale = last["energy"] + sum(abs(v) for v in terms.values())
        bound = last["energy"] + work + model.energy_margin * scale + self.floor(model)
        self.last = now
        self.positions = positions
        if not now["energy"] <= bound:
            first = last["cycles"]
            raise EnergyGrowthError(
                f"the run went unstable between cycles {first} and {model.cycles}: the kinetic plus strain "
                f"energy of the spheres grew from {last['energy']:.6g} to {now['energy']:.6g}, while the work put "
                f"in ({work:.6g}) allows at most {bound:.6g} (energy margin {model.energy_margin}); the "
                f"integration created energy: reduce fraction (now {model.fraction}, time-step rule "
                f"{model.timestep_rule!r}) or the stiffness"
                + ("; timestep_rule='rotational' also bounds the step by the spheres' rotational mode"
                   if model.timestep_rule == "translational" else ""),
                cycle=model.cycles, since=first, energy=now["energy"], bound=bound)

    @staticmethod
    def floor(model):
        s = model.state
        r = float(s.D[RADIUS, :s.n].max()) if s.n else 0.0
        kn = model._stepper.tables.kn
        return 1e-12 * max(s.n, 1) * 0.5 * float(np.max(kn) if kn.size else 0.0) * r * r

    # ------------------------------------------------------------- checkpoints
    def state(self):
        """(arrays, meta) for a checkpoint: the last check and the positions then."""
        arrays = {} if self.positions is None else {"guard_positions": self.positions.copy()}
        return arrays, {"last": None if self.last is None else dict(self.last), "checks": self.checks,
                        "wall_work": float(self.wall_work[0])}

    @classmethod
    def from_state(cls, arrays, meta, n):
        g = cls()
        if meta is None:
            return g
        g.checks = int(meta.get("checks", 0))
        g.wall_work[0] = float(meta.get("wall_work", 0.0))
        last = meta.get("last")
        if last is not None:
            g.last = dict(last)
            if "guard_positions" in arrays:
                p = np.asarray(arrays["guard_positions"], float)
                if p.shape != (6, n):
                    raise RestartError(f"guard_positions of the sphere restart file has shape {p.shape}, not (6, {n})")
                g.positions = p.copy()
        return g
