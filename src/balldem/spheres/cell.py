"""The deforming periodic cell of a sphere model and its mixed stress/strain-rate
controller (issue 13, point 1): the 3-D sibling of :mod:`balldem.model.cell`, the same
design with a 3 × 3 cell matrix (the formulation: :mod:`balldem.spheres.cellkernels`;
docs/spheres.md, "The periodic cell").

A model periodic in all three directions (``Model(lx, ly, lz, periodic=True)``) has a
cell: the parallelepiped of the columns of the cell matrix h, first the box
``lx`` × ``ly`` × ``lz`` at the origin.  At rest (the default) it is the fixed periodic
box; under a control it deforms.

**Control, component by component** (as YADE's PeriTriaxController/Peri3dController):
each of xx, yy, zz, xy, xz, yz either has its strain rate prescribed or holds a stress.

* strain rates are **compression positive** (ε̇ = −L, tensorial for the shears; L is
  kept symmetric, so the cell does not spin); the default of every component is a
  strain rate of 0;
* stresses are the Love–Weber average over the cell volume det h, compression
  positive (thesis eq. 4.13; :func:`balldem.spheres.measure.stress_tensor`); the
  shears are the symmetric part;
* a held component is set on the controller's steps, every
  :data:`~balldem.spheres.cellkernels.CONTROL_EVERY` = M = 4 steps, to
  L_c = g·(σ_c − σ*_c)/(K_c M Δt) + i_c, abs(L_c) at most the cap, K_c the affine
  stiffness of the contacts for that component, i_c an integral term
  (:attr:`SphereCell.integral_gain`, default 0.1, of the proportional term added up per
  control step, bounded by the cap; by default, :attr:`SphereCell.integral` = "driven",
  only while some component's strain rate is prescribed non-zero, see below), and acts
  until the next
  (:func:`balldem.spheres.cellkernels.cell_control`, which gives the stability
  argument); the gain g (``gain``, default 0.5) is below 1;
* the cap (``max_strain_rate``, 1/time): by default the rate at which opposite faces
  approach by :data:`CAP_PER_STEP` of the smallest radius per step over the longest
  cell vector, or :data:`RATE_CAP_FACTOR` times the largest prescribed strain rate if
  that is more (a held face must follow the dilatancy of a prescribed one);
* **reached**: every held component within ``tolerance`` × the largest target
  magnitude (or × ``stress_scale`` when given) for ``window`` consecutive cycles
  (defaults 10⁻³ and 100), judged on the control steps.

**When the integral term acts** (:attr:`SphereCell.integral`): under a driven loading,
some strain rate prescribed non-zero, the held faces must move at a steady rate (following
the dilatancy of the prescribed one), which proportional control makes only with a steady
error; the integral term makes it without. Under stress alone (every prescribed rate 0, an
isotropic consolidation) the target is a state of rest, which needs no steady rate, and the
default ("driven") controls proportionally: where the array has a mechanism whose stress
ratio its geometry fixes (the body-centred tetragonal D′ = 1.5 at μ = 0), the error cannot
fall, and an integral term would wind up until the cell runs at its cap in a limit cycle.
"always" keeps the integral term under stress alone too (a packing that creeps under a held
stress).

The integral terms are kept when :meth:`SphereCell.set_control` is called again for a
component held before and after (an experiment that moves its targets every few cycles
keeps the rate its loading needs); a component that changes mode starts its term again.

Strains are measured from a reference cell h₀ (the first cell, or the cell when
:meth:`SphereCell.reset_strain` was last called): F = h·h₀⁻¹, engineering strains
ε_aa = 1 − F_aa (compression positive), ε_ab = −(F_ab + F_ba)/2, volumetric 1 − det F.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from balldem.errors import InputError
from balldem.model.cellcontrol import check_control
from balldem.spheres.cellkernels import (
    C_I0, C_K0, C_S0, C_WITHIN, C_WORK_ESTIMATE, COMPONENTS, CONTROL_EVERY, INTEGRAL_GAIN, NCOMP, NSTATUS, NSTATUS_V1,
    NSUMS,
    STRAIN_RATE, STRESS, face_widths, update_shift,
)

#: when the integral term acts (:attr:`SphereCell.integral`)
INTEGRAL_MODES = ("driven", "always")


def check_integral(value):
    """``value`` if it is one of :data:`INTEGRAL_MODES`, else an InputError naming it."""
    if value not in INTEGRAL_MODES:
        raise InputError(argument="integral", reason=f"must be \"driven\" or \"always\", got {value!r}")
    return value


#: the default cap: opposite faces approach by this fraction of the smallest radius per step
CAP_PER_STEP = 1e-3
#: ... or this many times the largest prescribed strain rate, whichever is more
RATE_CAP_FACTOR = 10.0


class CellKernel(NamedTuple):
    active: bool
    h: np.ndarray  # (3, 3) cell matrix, columns the cell vectors (updated in the cycle)
    vel: np.ndarray  # (3, 3) the velocity gradient L of the last step
    h_ref: np.ndarray  # (3, 3) h at the last neighbour build
    mode: np.ndarray  # (6,) int64 STRAIN_RATE or STRESS per component
    target: np.ndarray  # (6,) the strain rate (compression positive) or the stress
    gain: float
    integral_gain: float  # the integral term's gain, a fraction of the proportional term per control step
    control_every: int  # M: the controller acts every M steps (counted from the model's first step)
    max_rate: float  # the cap on abs(L_c), 1/time (0: the default cap, from the two below)
    cap_speed: float
    rate_floor: float
    tolerance: float
    scale: float
    reach: float  # 2·r_max + skin at the last build
    step0: int  # the model's cycle count at the start of this kernel call
    sums: np.ndarray  # (threads, NSUMS)
    status: np.ndarray  # (NSTATUS,)
    shift: np.ndarray  # (27, 3) the image table h·k


class SphereCell:
    """The periodic cell of a sphere model (see the module docstring)."""

    def __init__(self, lx=1.0, ly=1.0, lz=1.0, active=False):
        self.active = bool(active)
        self.h = np.diag([float(lx), float(ly), float(lz)])
        self.h0 = self.h.copy()
        self.h_ref = self.h.copy()
        self.vel = np.zeros((3, 3))
        self.mode = np.zeros(NCOMP, np.int64)
        self.target = np.zeros(NCOMP)
        self.gain = 0.5
        #: the integral term of the held components, this fraction of the proportional
        #: term added up per control step (0: proportional control alone)
        self.integral_gain = INTEGRAL_GAIN
        #: when the integral term acts: "driven" (while some strain rate is prescribed non-zero) or "always"
        self._integral = "driven"
        #: M, the controller's steps: every M cycles (from the model's first), its gain g/(K M Δt);
        #: the default CONTROL_EVERY = 4 sums the stress a quarter as often, 1 follows a sudden
        #: change of stiffness sooner (a lattice's yield at a held mean stress)
        self._control_every = CONTROL_EVERY
        self.max_strain_rate = None
        self.tolerance = 1e-3
        self.window = 100
        self.stress_scale = None
        self.reach = 0.0
        self.status = np.zeros(NSTATUS)
        self.shift = np.zeros((27, 3))
        update_shift(self.h, self.shift)
        self._sums = None
        #: h as the last run left it (the stepper sets it): a cell narrower than the neighbour
        #: reach that is still this one narrowed in the run (a collapse), else it was given so
        self.h_after_run = None

    # ------------------------------------------------------------- control
    def set_control(self, stress=None, strain_rate=None, gain=0.5, max_strain_rate=None, tolerance=1e-3,
                    window=100, stress_scale=None):
        """Set the mixed control: ``stress`` and ``strain_rate`` map components
        ("xx", "yy", "zz", "xy", "xz", "yz") to targets; a component in neither has
        strain rate 0.  Checks everything before it changes anything."""
        if not self.active:
            raise InputError("the model has no periodic cell: make it with Model(lx, ly, lz, periodic=True)")
        ctl = check_control(COMPONENTS, stress, strain_rate, gain, max_strain_rate, tolerance, window, stress_scale)
        mode = np.where(ctl.held, STRESS, STRAIN_RATE).astype(np.int64)
        target, gain, cap = ctl.target, ctl.gain, ctl.max_strain_rate
        tol, window, scale = ctl.tolerance, ctl.window, ctl.stress_scale
        # the integral terms of the components held before and after go on; the others start again
        restart = ~((mode == STRESS) & (self.mode == STRESS))
        self.status[C_I0:C_I0 + NCOMP][restart] = 0.0
        self.mode, self.target, self.gain, self.max_strain_rate = mode, target, gain, cap
        self.tolerance, self.window, self.stress_scale = tol, int(window), scale
        self.status[C_WITHIN] = 0.0

    def control(self):
        """The control as a dict: components with their mode and target, and the settings."""
        return {
            "stress": {c: float(self.target[k]) for k, c in enumerate(COMPONENTS) if self.mode[k] == STRESS},
            "strain_rate": {c: float(self.target[k]) for k, c in enumerate(COMPONENTS)
                            if self.mode[k] == STRAIN_RATE},
            "gain": self.gain, "max_strain_rate": self.max_strain_rate, "tolerance": self.tolerance,
            "window": self.window, "stress_scale": self.stress_scale,
        }

    @property
    def at_rest(self):
        """No component held or moving: the cell keeps its shape."""
        return not (self.mode == STRESS).any() and not (self.target != 0.0).any()

    @property
    def reached(self):
        """Every held component within tolerance for ``window`` consecutive cycles (True
        when no component is held)."""
        return not (self.mode == STRESS).any() or self.status[C_WITHIN] >= self.window

    # ------------------------------------------------------------- measurements
    @property
    def volume(self):
        return float(abs(np.linalg.det(self.h)))

    def widths(self):
        """(3,) the distances between opposite faces."""
        return face_widths(self.h)

    def measured_stress(self):
        """The cell stress of the elastic forces at the controller's last step (3 × 3,
        Σ d_a f_b / det h, compression positive; a control step every
        :data:`~balldem.spheres.cellkernels.CONTROL_EVERY` cycles), as the controller read
        it; NaN before a control step of a moving cell (the contact pass does not sum it at
        rest: :func:`balldem.spheres.measure.stress_tensor` measures it at any time)."""
        s = self.status[C_S0:C_S0 + 9]
        if not s.any():
            return np.full((3, 3), np.nan)
        return s.reshape(3, 3).copy()

    def stiffness(self):
        """The affine stiffnesses K_c (xx, yy, zz, xy, xz, yz) the controller used last."""
        return self.status[C_K0:C_K0 + NCOMP].copy()

    def integral_rates(self):
        """The integral terms of the held components' rates (xx, yy, zz, xy, xz, yz; 1/time,
        L's sign: positive extends), the rate each held component's steady loading needs."""
        return self.status[C_I0:C_I0 + NCOMP].copy()

    @property
    def work_estimate(self):
        """The cell's work on the spheres while the energy was not tracked, estimated from
        the control steps' stresses, −M Δt V σ:L each (the estimate of the 2-D energy
        guard); with the energy tracked the exact work goes to the ``cell_work`` account
        of :func:`balldem.spheres.measure.energy_balance` instead."""
        return float(self.status[C_WORK_ESTIMATE])

    def deformation(self):
        """F = h·h₀⁻¹, the deformation since the strain reference."""
        return self.h @ np.linalg.inv(self.h0)

    def strain(self):
        """Engineering strains since the reference (compression positive): a dict with
        xx, yy, zz, xy, xz, yz and volumetric (1 − det F)."""
        f = self.deformation()
        out = {}
        for c, (a, b) in zip(COMPONENTS, ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))):
            out[c] = 1.0 - f[a, a] if a == b else -0.5 * (f[a, b] + f[b, a])
        out["volumetric"] = 1.0 - float(np.linalg.det(f))
        return out

    def reset_strain(self):
        self.h0 = self.h.copy()

    # ------------------------------------------------------------- the cycle
    @property
    def control_every(self):
        """M: the controller's steps come every M cycles, counted from the model's first
        (default :data:`~balldem.spheres.cellkernels.CONTROL_EVERY`)."""
        return self._control_every

    @control_every.setter
    def control_every(self, value):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise InputError(argument="control_every", reason=f"must be a whole number of cycles ≥ 1, got {value!r}")
        self._control_every = int(value)

    @property
    def integral(self):
        """When the integral term acts: "driven" (default; while some component's strain rate
        is prescribed non-zero) or "always" (under stress alone too)."""
        return self._integral

    @integral.setter
    def integral(self, value):
        self._integral = check_integral(value)

    def built(self, reach):
        self.h_ref = self.h.copy()
        self.reach = float(reach)

    def kernel(self, threads, dt=None, rmin=None, step0=0) -> CellKernel:
        if self._sums is None or self._sums.shape[0] != threads:
            self._sums = np.zeros((threads, NSUMS))
        if not self.active:
            return CellKernel(False, self.h, self.vel, self.h_ref, self.mode, self.target, 0.5, 0.0, CONTROL_EVERY,
                              0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0, self._sums, self.status, self.shift)
        cap = 0.0 if self.max_strain_rate is None else self.max_strain_rate
        speed = CAP_PER_STEP * rmin / dt if dt and rmin else 0.0
        rates = np.abs(self.target[self.mode == STRAIN_RATE])
        floor = RATE_CAP_FACTOR * float(rates.max()) if rates.size else 0.0
        held = self.mode == STRESS
        scale = self.stress_scale if self.stress_scale is not None else (
            float(np.abs(self.target[held]).max()) if held.any() else 1.0)
        driven = floor > 0.0  # some strain rate prescribed non-zero
        integral_gain = float(self.integral_gain) if driven or self.integral == "always" else 0.0
        return CellKernel(True, self.h, self.vel, self.h_ref, self.mode, self.target, self.gain,
                          integral_gain, int(self.control_every), cap, speed, floor, self.tolerance, scale,
                          self.reach, int(step0),
                          self._sums, self.status, self.shift)

    # ------------------------------------------------------------- state
    def state_arrays(self):
        return {"cell_h": self.h.copy(), "cell_h0": self.h0.copy(), "cell_h_ref": self.h_ref.copy(),
                "cell_vel": self.vel.copy(), "cell_mode": self.mode.copy(), "cell_target": self.target.copy(),
                "cell_status": self.status.copy()}

    def state_meta(self):
        return {"active": self.active, "gain": self.gain, "integral_gain": self.integral_gain, "integral": self.integral,
                "control_every": self.control_every,
                "max_strain_rate": self.max_strain_rate,
                "tolerance": self.tolerance, "window": self.window, "stress_scale": self.stress_scale,
                "reach": self.reach}

    @classmethod
    def from_state(cls, arrays, meta):
        c = cls()
        c.active = bool(meta["active"])
        c.h, c.h0, c.h_ref = (np.array(arrays[k], float) for k in ("cell_h", "cell_h0", "cell_h_ref"))
        for key, value in (("cell_h", c.h), ("cell_h0", c.h0), ("cell_h_ref", c.h_ref)):
            if value.shape != (3, 3) or not np.isfinite(value).all() or (c.active and not np.linalg.det(value) > 0):
                raise ValueError(f"{key} must be a 3 × 3 cell matrix with a positive volume")
        c.vel = np.array(arrays["cell_vel"], float).reshape(3, 3)
        c.mode = np.array(arrays["cell_mode"], np.int64).reshape(NCOMP)
        if not np.isin(c.mode, (STRAIN_RATE, STRESS)).all():
            raise ValueError("cell_mode must hold the modes 0 (strain rate) or 1 (stress)")
        c.target = np.array(arrays["cell_target"], float).reshape(NCOMP)
        status = np.array(arrays["cell_status"], float).ravel()
        if status.size == NSTATUS_V1:
            # written before the controller's integral terms: they start at 0, as after set_control
            status = np.concatenate([status, np.zeros(NSTATUS - NSTATUS_V1)])
        c.status = status.reshape(NSTATUS)
        c.gain, c.max_strain_rate = float(meta["gain"]), meta["max_strain_rate"]
        c.integral_gain = float(meta.get("integral_gain", INTEGRAL_GAIN))
        # (a file written before the setting: the integral term acted always)
        integral = meta.get("integral", "always")
        if integral not in INTEGRAL_MODES:
            raise ValueError(f"integral must be one of {INTEGRAL_MODES}, got {integral!r}")
        c.integral = integral
        c.control_every = int(meta.get("control_every", CONTROL_EVERY))
        c.tolerance, c.window, c.stress_scale = float(meta["tolerance"]), int(meta["window"]), meta["stress_scale"]
        c.reach = float(meta["reach"])
        update_shift(c.h, c.shift)
        return c
