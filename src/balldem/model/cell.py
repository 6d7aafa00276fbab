"""The periodic cell and its mixed stress/strain-rate controller (issue 12, point 1),
a component of a model made with ``Model(width, height, periodic=True)``.

The cell is the parallelogram of the columns of the cell matrix h, first the
rectangle ``width`` × ``height`` at the origin; a disc leaving it through one side
enters through the other, and contacts act across its sides (the minimum image).
The formulation (fluctuating velocities about the mean field L·x, ḣ = L·h, images
per pair) is described in :mod:`balldem.kernels.cell2d` and docs/periodic.md.

**Control, component by component** (as YADE's PeriTriaxController/Peri3dController):
each of xx, yy and xy either has its strain rate prescribed or holds a stress.

* strain rates are **compression positive** (ε̇ = −L, tensorial for xy; L is kept
  symmetric, so the cell does not spin); the default of every component is a
  strain rate of 0 (the cell holds its shape);
* stresses are the Love–Weber average over the cell area det h, compression
  positive (thesis eq. 4.13; :func:`balldem.measure.stress_tensor` with
  ``area="cell"``); σ_xy is the symmetric part;
* a held component moves at L_c = g·(σ_c − σ*_c)/(K_c Δt), ``abs(L_c)`` at most the cap,
  K_c the affine stiffness of the contacts for that component
  (:func:`balldem.kernels.cell2d.cell_control` derives it); the gain g (``gain``,
  default 0.5) is below 1 and the stress answers an affine step at once, so the
  control is stable for any packing without tuning;
* the cap (``max_strain_rate``, 1/time): by default the rate at which opposite sides
  of the cell approach by :data:`CAP_PER_STEP` of the smallest radius per step, or
  :data:`RATE_CAP_FACTOR` times the largest prescribed strain rate if that is more
  (a held side must be able to follow the dilatancy of a prescribed one);
* **reached**: every held component within ``tolerance`` × the largest target
  magnitude (or ``tolerance`` × ``stress_scale`` when given) for ``window``
  consecutive cycles (defaults 10⁻³ and 100).

Strains are measured from a reference cell h₀ (the first cell, or the cell when
:meth:`PeriodicCell.reset_strain` was last called): F = h·h₀⁻¹, engineering strains
ε_xx = 1 − F_xx, ε_yy = 1 − F_yy (compression positive), ε_xy = −(F_xy + F_yx)/2,
volumetric 1 − det F.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from balldem.errors import InputError
from balldem.model.cellcontrol import check_control
from balldem.kernels.cell2d import (
    C_IXX, C_IXY, C_IYY, C_KXX, C_KXY, C_KYY, C_SXX, C_SXY, C_SYX, C_SYY, C_WITHIN, NSTATUS, NSUMS, STRAIN_RATE, STRESS,
    cell_bins,
)

#: the controlled components, in the kernel's order
COMPONENTS = ("xx", "yy", "xy")
#: the default cap: opposite sides approach by this fraction of the smallest radius per step
CAP_PER_STEP = 1e-3
#: ... or this many times the largest prescribed strain rate, whichever is more
RATE_CAP_FACTOR = 10.0
#: the fewest grid bins across the cell (each at least 2·r_max + skin wide): with
#: three, a pair has one image at a time (the minimum image)
MIN_BINS = 3


class CellKernel(NamedTuple):
    active: bool
    h: np.ndarray  # (2, 2) cell matrix, columns the cell vectors (updated in the cycle)
    vel: np.ndarray  # (2, 2) the velocity gradient L of the last step
    vel_next: np.ndarray  # (2, 2) L of the next step, set by the controller
    h_ref: np.ndarray  # (2, 2) h at the last neighbour build
    mode: np.ndarray  # (3,) int64 STRAIN_RATE or STRESS per component xx, yy, xy
    target: np.ndarray  # (3,) the strain rate (compression positive) or stress target
    gain: float
    max_rate: float  # cap on abs(L_c), 1/time (0: the default cap, from the two below)
    cap_speed: float  # the default cap: this speed of one side towards the other over the cell size ...
    rate_floor: float  # ... or at least this rate
    tolerance: float
    scale: float  # the stress the tolerance is a fraction of
    reach: float  # 2·r_max + skin at the last build
    step0: int  # the model's step count before the first cycle of this call (the stiffness schedule)
    sums: np.ndarray  # (threads, NSUMS) written by the contact pass
    status: np.ndarray  # (NSTATUS,) counter of cycles within tolerance, last stress and stiffnesses


class PeriodicCell:
    """The periodic cell of a model (see the module docstring)."""

    name = "periodic_cell"

    def __init__(self, width=1.0, height=1.0, active=False):
        self.active = bool(active)
        self.h = np.diag([float(width), float(height)]) if active else np.zeros((2, 2))
        self.h0 = self.h.copy()
        self.h_ref = self.h.copy()
        self.vel = np.zeros((2, 2))
        self.vel_next = np.zeros((2, 2))
        self.mode = np.zeros(3, np.int64)
        self.target = np.zeros(3)
        self.gain = 0.5
        self.max_strain_rate = None
        self.tolerance = 1e-3
        self.window = 100
        self.stress_scale = None
        self.reach = 0.0
        self.status = np.zeros(NSTATUS)
        self._sums = None

    # ------------------------------------------------------------- control
    def set_control(self, stress=None, strain_rate=None, gain=0.5, max_strain_rate=None, tolerance=1e-3,
                    window=100, stress_scale=None):
        """Set the mixed control (see the module docstring): ``stress`` and
        ``strain_rate`` map components ("xx", "yy", "xy") to targets; a component in
        neither has strain rate 0.  Checks everything before it changes anything."""
        if not self.active:
            raise InputError("the model has no periodic cell: make it with Model(width, height, periodic=True)")
        ctl = check_control(COMPONENTS, stress, strain_rate, gain, max_strain_rate, tolerance, window, stress_scale)
        mode = np.where(ctl.held, STRESS, STRAIN_RATE).astype(np.int64)
        target, gain, cap = ctl.target, ctl.gain, ctl.max_strain_rate
        tol, window, scale = ctl.tolerance, ctl.window, ctl.stress_scale
        self.mode, self.target, self.gain, self.max_strain_rate = mode, target, gain, cap
        self.tolerance, self.window, self.stress_scale = tol, int(window), scale
        self.status[C_WITHIN] = 0.0
        self.status[[C_IXX, C_IYY, C_IXY]] = 0.0  # the integral terms start again
        # the prescribed rates act from the next step; a held stress's rate from the next cycle's stress
        for c, (a, b) in enumerate(((0, 0), (1, 1), (0, 1))):
            rate = -target[c] if mode[c] == STRAIN_RATE else 0.0
            self.vel_next[a, b] = self.vel_next[b, a] = rate

    def control(self):
        """The control as a dict: components with their mode and target, and the settings."""
        return {
            "stress": {c: float(self.target[k]) for k, c in enumerate(COMPONENTS) if self.mode[k] == STRESS},
            "strain_rate": {c: float(self.target[k]) for k, c in enumerate(COMPONENTS) if self.mode[k] == STRAIN_RATE},
            "gain": self.gain, "max_strain_rate": self.max_strain_rate, "tolerance": self.tolerance,
            "window": self.window, "stress_scale": self.stress_scale,
        }

    @property
    def reached(self):
        """Every held component within tolerance for ``window`` consecutive cycles
        (True when no component is held)."""
        return not (self.mode == STRESS).any() or self.status[C_WITHIN] >= self.window

    # ------------------------------------------------------------- measurements
    @property
    def area(self):
        return float(abs(np.linalg.det(self.h)))

    def measured_stress(self):
        """The cell stress of the last cycle's forces (2×2, compression positive), as
        the controller read it; NaN before the first cycle, and while the cell is at rest (no
        component held or moving: the contact pass does not sum it then; :func:`balldem.measure.stress_tensor`
        measures it at any time)."""
        s = self.status
        if not s[C_SXX] and not s[C_SYY] and not s[C_SXY] and not s[C_SYX] and not s[C_KXX] and not s[C_KYY]:
            return np.full((2, 2), np.nan)
        return np.array([[s[C_SXX], s[C_SXY]], [s[C_SYX], s[C_SYY]]])

    def stiffness(self):
        """The affine stiffnesses K_xx, K_yy, K_xy the controller used last."""
        return self.status[[C_KXX, C_KYY, C_KXY]].copy()

    def deformation(self):
        """F = h·h₀⁻¹, the deformation since the strain reference."""
        return self.h @ np.linalg.inv(self.h0)

    def strain(self):
        """Engineering strains since the reference (compression positive): a dict with
        xx, yy, xy and volumetric (1 − det F)."""
        f = self.deformation()
        return {"xx": 1.0 - f[0, 0], "yy": 1.0 - f[1, 1], "xy": -0.5 * (f[0, 1] + f[1, 0]),
                "volumetric": 1.0 - float(np.linalg.det(f))}

    def reset_strain(self):
        self.h0 = self.h.copy()

    # ------------------------------------------------------------- the cycle
    def bins(self, D, n, skin):
        """Grid bins across the cell for the neighbour build (at least :data:`MIN_BINS`)."""
        from balldem.kernels.layout import RADIUS

        rmax = float(D[RADIUS, :n].max())
        size = 2.0 * rmax + skin
        n1, n2 = cell_bins(self.h, size)
        if n1 < MIN_BINS or n2 < MIN_BINS:
            raise InputError(
                f"the periodic cell is too small for its discs: it must be at least {MIN_BINS} × (2·r_max + skin) "
                f"= {MIN_BINS * size:.6g} across in both directions (the widths between its sides are "
                f"{n1 * size:.6g}+ and {n2 * size:.6g}+ bins of {size:.6g}); use a larger cell or smaller discs")
        # cap the grid near 4N bins (a cell far larger than its discs)
        while n1 * n2 > 4 * n + 16 and min(n1, n2) > MIN_BINS:
            size *= 1.5
            n1, n2 = cell_bins(self.h, size)
            n1, n2 = max(n1, MIN_BINS), max(n2, MIN_BINS)
        return n1, n2

    def built(self, D, n, skin):
        from balldem.kernels.layout import RADIUS

        self.h_ref = self.h.copy()
        self.reach = 2.0 * float(D[RADIUS, :n].max()) + skin

    def kernel(self, threads, dt=None, rmin=None, step0=0) -> CellKernel:
        if self._sums is None or self._sums.shape[0] != threads:
            self._sums = np.zeros((threads, NSUMS))
        if not self.active:
            return CellKernel(False, self.h, self.vel, self.vel_next, self.h_ref, self.mode, self.target, 0.5, 0.0, 0.0, 0.0, 1.0,
                              1.0, 0.0, 0, self._sums, self.status)
        cap = 0.0 if self.max_strain_rate is None else self.max_strain_rate
        speed = CAP_PER_STEP * rmin / dt if dt and rmin else 0.0
        rates = np.abs(self.target[self.mode == STRAIN_RATE])
        floor = RATE_CAP_FACTOR * float(rates.max()) if rates.size else 0.0
        held = self.mode == STRESS
        scale = self.stress_scale if self.stress_scale is not None else (
            float(np.abs(self.target[held]).max()) if held.any() else 1.0)
        return CellKernel(True, self.h, self.vel, self.vel_next, self.h_ref, self.mode, self.target, self.gain, cap, speed, floor,
                          self.tolerance, scale, self.reach, int(step0), self._sums, self.status)

    # ------------------------------------------------------------- state
    def state_arrays(self):
        return {"cell_h": self.h.copy(), "cell_h0": self.h0.copy(), "cell_h_ref": self.h_ref.copy(),
                "cell_vel": self.vel.copy(), "cell_vel_next": self.vel_next.copy(), "cell_mode": self.mode.copy(), "cell_target": self.target.copy(),
                "cell_status": self.status.copy()}

    def state_meta(self):
        return {"active": self.active, "gain": self.gain, "max_strain_rate": self.max_strain_rate,
                "tolerance": self.tolerance, "window": self.window, "stress_scale": self.stress_scale,
                "reach": self.reach}

    @staticmethod
    def check_state(arrays, meta):
        from balldem.model import statecheck as sc

        sc.mapping(meta, "cell")
        active = sc.boolean(sc.get(meta, "active", "cell"), "cell.active")
        for key in ("cell_h", "cell_h0", "cell_h_ref", "cell_vel", "cell_vel_next"):
            sc.array(arrays, key, np.float64, (2, 2))
        mode = sc.array(arrays, "cell_mode", np.int64, (3,))
        sc.in_range(mode, "cell_mode", 0, 2)
        sc.array(arrays, "cell_target", np.float64, (3,))
        sc.array(arrays, "cell_status", np.float64, (NSTATUS,))
        if active:
            for key in ("cell_h", "cell_h0", "cell_h_ref"):
                if not abs(np.linalg.det(arrays[key])) > 0:
                    sc.fail(key, "must be a cell matrix with a positive area")
        gain = sc.real(sc.get(meta, "gain", "cell"), "cell.gain", positive=True)
        if not gain < 1:
            sc.fail("cell.gain", f"must be below 1, got {gain!r}")
        sc.real(sc.get(meta, "max_strain_rate", "cell"), "cell.max_strain_rate", positive=True, optional=True)
        sc.real(sc.get(meta, "tolerance", "cell"), "cell.tolerance", positive=True)
        sc.integer(sc.get(meta, "window", "cell"), "cell.window", minimum=1)
        sc.real(sc.get(meta, "stress_scale", "cell"), "cell.stress_scale", positive=True, optional=True)
        sc.real(sc.get(meta, "reach", "cell"), "cell.reach", nonnegative=True)

    @classmethod
    def from_state(cls, arrays, meta):
        c = cls()
        if meta is None:  # restart files from before the periodic cell: none
            return c
        c.active = bool(meta["active"])
        c.h, c.h0, c.h_ref = (np.array(arrays[k], float) for k in ("cell_h", "cell_h0", "cell_h_ref"))
        c.vel = np.array(arrays["cell_vel"], float)
        c.vel_next = np.array(arrays["cell_vel_next"], float)
        c.mode = np.array(arrays["cell_mode"], np.int64)
        c.target = np.array(arrays["cell_target"], float)
        c.status = np.array(arrays["cell_status"], float)
        c.gain, c.max_strain_rate = float(meta["gain"]), meta["max_strain_rate"]
        c.tolerance, c.window, c.stress_scale = float(meta["tolerance"]), int(meta["window"]), meta["stress_scale"]
        c.reach = float(meta["reach"])
        return c
