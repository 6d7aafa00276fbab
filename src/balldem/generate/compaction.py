"""Bringing a loose assembly to a target: radius expansion (issue 12, point 4).

The protocol is PFC's *radius expansion* (Itasca, PFC2D manual, "Generating a
packed assembly"; Potyondy & Cundall 2004, Int. J. Rock Mech. Min. Sci. 41, 1329,
§ 3.1, the material-genesis procedure): discs placed loosely at random are grown
in place by a common factor f, r ← f·r, and the assembly is cycled between
growth steps so that the overlaps the growth creates relax, until a target solid
fraction or a target mean stress is reached.  Because the growth is common to
all discs the radius distribution keeps its shape (scaled by f).  Optionally the
friction of every type is set low during the compaction and restored after, the
standard route to dense states (a frictionless assembly compacts to random close
packing; with friction it jams looser: Thornton 2000, Géotechnique 50(1) 43;
Agnolin & Roux 2007, Phys. Rev. E 76, 061302, "lubricated" preparation).

The loop is general: :func:`compact` takes a *target* (what is measured and
when it is reached: :class:`SolidFractionTarget`, :class:`MeanStressTarget`) and a
*method* (what one compaction step does: :class:`RadiusExpansion` today).  A
servo-wall or periodic-cell compaction is another method with the same
``step(model, target, value)``; the targets, the friction protocol, the
relaxation and the result stay as they are.

Measured quantities:

* solid fraction φ = Σπr²/A over all discs (A the box area; overlaps, small
  here, are counted twice, as PFC's porosity does);
* mean stress p = (σ_xx + σ_yy)/2 from :func:`balldem.measure.stress_tensor` over
  the box area (eq. 4.13, compression positive);
* the unbalanced force ratio, the mean magnitude of the out-of-balance force over mean contact
  normal force (PFC's "mechanical ratio", Itasca), to decide equilibrium.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field

import numpy as np

from balldem.errors import InputError
from balldem.generate.placement import _box, set_radii

#: the four walls of :func:`box_walls`
BOX_WALLS = ("BOTTOM", "RIGHT", "TOP", "LEFT")


def box_walls(model, x0, y0, x1, y1, type, names=BOX_WALLS, overhang=None):
    """Four walls along the edges of the box x0 ≤ x ≤ x1, y0 ≤ y ≤ y1 (bottom, right,
    top, left, named ``names``), each reaching ``overhang`` (default a tenth of the
    smaller side) past the corners so that no disc slips out there.  ``type`` gives
    their stiffness and friction.  Returns the names."""
    x0, y0, x1, y1 = _box((x0, y0, x1, y1))
    if len(names) != 4 or len({str(n).upper() for n in names}) != 4:
        raise InputError(argument="names", reason=f"must be four different wall names, got {names!r}")
    model.types.require(type, "normal_stiffness", "shear_stiffness", what="wall")
    h = 0.1 * min(x1 - x0, y1 - y0) if overhang is None else float(overhang)
    if not (math.isfinite(h) and h >= 0):
        raise InputError(argument="overhang", reason=f"must be a non-negative length, got {overhang!r}")
    for nm in names:
        model.state.walls.check_new_name(str(nm).strip().upper())
    hw, hh = 0.5 * (x1 - x0) + h, 0.5 * (y1 - y0) + h
    xc, yc = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    b, r, t, lft = names
    model.define_wall(b, xc, y0, 0.0, hw, hw, type=type)
    model.define_wall(r, x1, yc, 90.0, hh, hh, type=type)
    model.define_wall(t, xc, y1, 0.0, hw, hw, type=type)
    model.define_wall(lft, x0, yc, 90.0, hh, hh, type=type)
    return tuple(str(n).strip().upper() for n in names)


# ---------------------------------------------------------------------- measurements
def solid_fraction(model, area, discs=None):
    """φ = Σπr²/``area`` over the discs (all, or the numbers ``discs``)."""
    d = model.state.discs
    r = d.radius if discs is None else d.radius[d.slots_of(discs)]
    return float(math.pi * np.sum(r * r) / area)


def mean_stress(model, area):
    """p = (σ_xx + σ_yy)/2 of :func:`balldem.measure.stress_tensor` over ``area``."""
    from balldem.measure import stress_tensor

    s = stress_tensor(model, area=area)
    return 0.5 * float(s[0, 0] + s[1, 1])


def unbalanced_force_ratio(model):
    """The mean magnitude of the out-of-balance force of the discs over the mean normal force of the
    disc–disc contacts carrying force (PFC's mechanical ratio); 0 when nothing
    moves, inf when there are no contacts but the discs carry forces, and 0 for an
    assembly without contacts or forces."""
    d = model.state.discs
    from balldem.kernels import layout as L

    f = np.hypot(d.D[L.FX, :d.n], d.D[L.FY, :d.n])
    c = model.state.contacts
    fn = c.pfn[c.pfn > 0]
    if fn.size == 0:
        return 0.0 if not f.any() else math.inf
    return float(f.mean() / fn.mean())


# ---------------------------------------------------------------------- targets
def _area(area):
    """A target's area: a positive number, a callable ``area(model)`` (an area that
    changes, as the box between moving walls), or None (the method's, bound by
    :func:`compact`)."""
    if area is None or callable(area):
        return area
    if isinstance(area, bool) or not isinstance(area, numbers.Real) or not (math.isfinite(area) and area > 0):
        raise InputError(argument="area", reason=f"must be a positive area, a callable area(model) or None, "
                         f"got {area!r}")
    return float(area)


class _Target:
    def area_of(self, model):
        """The area the measurement is over now."""
        a = self.area
        if a is None:
            raise InputError(argument="target", reason="has no area: give one, or pass it to compact(), whose "
                             "method gives it")
        return float(a(model)) if callable(a) else a


class SolidFractionTarget(_Target):
    """Reached when abs(φ − value) ≤ ``tolerance`` (absolute), φ over ``area`` (a
    number, a callable ``area(model)``, or None: the compaction method's area)."""

    name = "solid fraction"

    def __init__(self, value, area=None, tolerance=1e-4):
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not 0.0 < value < 1.0:
            raise InputError(argument="target_solid_fraction", reason=f"must be between 0 and 1, got {value!r}")
        if isinstance(tolerance, bool) or not isinstance(tolerance, numbers.Real) or not 0 < tolerance < 1:
            raise InputError(argument="tolerance", reason=f"must be between 0 and 1 (absolute), got {tolerance!r}")
        self.value = float(value)
        self.area = _area(area)
        self.tolerance = float(tolerance)

    def measure(self, model):
        return solid_fraction(model, self.area_of(model))

    def reached(self, value):
        return abs(value - self.value) <= self.tolerance


class MeanStressTarget(_Target):
    """Reached when abs(p − value) ≤ ``tolerance``·value, p over ``area`` (as
    :class:`SolidFractionTarget`'s).

    The stress of an assembly near jamming changes much within a few cycles, so once
    p ≥ ``settle_above``·value (default 0.25) it is measured after the assembly is
    cycled to an unbalanced force ratio of ``settle_ratio`` (default 0.01), and the
    compaction steps on quasi-static values (:func:`compact`)."""

    name = "mean stress"
    settle_above = 0.25
    settle_ratio = 1e-2

    def __init__(self, value, area=None, tolerance=0.02):
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not (
                math.isfinite(value) and value > 0):
            raise InputError(argument="target_stress", reason=f"must be a positive stress, got {value!r}")
        if isinstance(tolerance, bool) or not isinstance(tolerance, numbers.Real) or not 0 < tolerance < 1:
            raise InputError(argument="tolerance", reason=f"must be between 0 and 1 (relative), got {tolerance!r}")
        self.value = float(value)
        self.area = _area(area)
        self.tolerance = float(tolerance)

    def measure(self, model):
        return mean_stress(model, self.area_of(model))

    def reached(self, value):
        return abs(value - self.value) <= self.tolerance * self.value


# ---------------------------------------------------------------------- methods
class RadiusExpansion:
    """One compaction step multiplies the radii of ``discs`` (default all) by a
    common factor and recomputes their masses (:func:`~balldem.generate.placement.set_radii`);
    a step changes a radius by at most ``max_growth`` (relative).

    Toward a solid fraction the factor is exact: φ ∝ f², so f = √(φ_target/φ),
    limited to 1 ± max_growth per step.  Toward a mean stress the step is a secant
    (Newton) step on ln f, Δ = (p_target − p)/(dp/d ln f), the slope from the last
    two steps (before the assembly carries stress, max_growth), limited as above;
    the radii never shrink below those the compaction started from (the placement
    had no overlaps there)."""

    def __init__(self, max_growth=0.005, discs=None):
        if isinstance(max_growth, bool) or not isinstance(max_growth, numbers.Real) or not 0 < max_growth <= 0.1:
            raise InputError(argument="max_growth", reason=f"must be in (0, 0.1] (relative radius change per step), "
                             f"got {max_growth!r}")
        self.max_growth = float(max_growth)
        self.discs = discs
        self.log_factor = 0.0  # ln of the total factor applied
        self._last = None  # (log_factor, value) of the previous step

    def begin(self, model):
        d = model.state.discs
        self._numbers = (np.arange(1, d.n + 1) if self.discs is None else np.asarray(self.discs, np.int64))
        self._r0 = d.radius[d.slots_of(self._numbers)].copy()
        self.log_factor = 0.0
        self._last = None

    @property
    def factor(self):
        """The total radius factor applied since :meth:`begin`."""
        return math.exp(self.log_factor)

    @staticmethod
    def area(model):
        """The area a target without one is measured over: the working space, or in
        a periodic model the cell's area det h now."""
        return model.cell.area if model.periodic else model.width * model.height

    def step(self, model, target, value):
        """One growth (or shrinkage) step toward ``target`` from the measured ``value``;
        returns the relative change applied (0 when none can help)."""
        g = math.log1p(self.max_growth)
        if isinstance(target, SolidFractionTarget):
            delta = 0.5 * math.log(target.value / value)
        else:
            delta = g
            last = self._last
            if last is not None and value > 0:
                dlf = self.log_factor - last[0]
                slope = (value - last[1]) / dlf if dlf != 0 else 0.0
                if slope > 0:
                    delta = (target.value - value) / slope
            elif value > target.value:
                delta = -g
        delta = max(-g, min(g, delta))
        delta = max(delta, -self.log_factor)  # never below the starting radii
        if delta == 0.0:
            return 0.0
        self._last = (self.log_factor, value)
        self.log_factor += delta
        set_radii(model, self._numbers, self._r0 * math.exp(self.log_factor))
        return math.expm1(delta)


# ---------------------------------------------------------------------- boundary methods
def _step_strain(target, value, area_ratio_cap):
    """ln of the linear factor by which the boundary shrinks the area to bring the
    solid fraction ``value`` to ``target.value`` (φ ∝ 1/A), limited to
    ±``area_ratio_cap``."""
    lin = 0.5 * math.log(value / target.value)  # A* = A·φ/φ*
    return max(-area_ratio_cap, min(area_ratio_cap, lin))


def _real_in(name, value, lo, hi, lo_open=True):
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) or not (
            (value > lo if lo_open else value >= lo) and value <= hi):
        raise InputError(argument=name, reason=f"must be in ({lo:g}, {hi:g}], got {value!r}")
    return float(value)


def _check_control(gain, cap, cap_name, tolerance, window):
    """The boundary controller's settings, checked when the method is made (the
    model checks them again when it is set)."""
    _real_in("gain", gain, 0.0, 1.0)
    if gain >= 1.0:
        raise InputError(argument="gain", reason=f"must be below 1, got {gain!r}")
    if cap is not None:
        _real_in(cap_name, cap, 0.0, math.inf)
    _real_in("tolerance", tolerance, 0.0, 1.0)
    if isinstance(window, bool) or not isinstance(window, numbers.Integral) or window < 1:
        raise InputError(argument="window", reason=f"must be a whole number of cycles ≥ 1, got {window!r}")


class WallCompression:
    """Compaction by moving a box of four walls (the names of :func:`box_walls`, or
    BALL-style LEFT RIGHT BOT TOP): one compaction step

    * toward a mean stress: the walls become servo walls holding the target
      (:meth:`balldem.Model.set_servo`, PFC's servo: docs/servo.md) at the first
      step, and each step lets them act;
    * toward a solid fraction: the box is shrunk (or grown) affinely by the exact
      factor f = √(φ/φ_target) of its sides (φ ∝ 1/A), at most ``max_strain`` per
      step, each wall moving along its inward normal at the constant speed that
      takes it there in the step's ``relax_cycles`` cycles; the walls stop at the
      end of the step.  A servo on the walls is cleared first.

    The measurements are over the box between the walls' centre lines, A = the
    distance between LEFT and RIGHT times that between BOTTOM and TOP (the servo's
    ``length="box"``; the Love–Weber stress over A equals the walls' stress in
    equilibrium).  With ``hold=False`` (default) the walls stop when the compaction
    ends (the servo is cleared); ``hold=True`` leaves the servo holding the stress.
    ``gain``, ``max_velocity``, ``tolerance`` and ``window`` are the servo's."""

    factor = 1.0  # the radii are not changed

    def __init__(self, walls=None, gain=0.5, max_velocity=None, tolerance=0.005, window=100, max_strain=0.005,
                 hold=False):
        self.walls = walls
        _check_control(gain, max_velocity, "max_velocity", tolerance, window)
        self.servo = dict(gain=gain, max_velocity=max_velocity, tolerance=tolerance, window=window)
        self.max_strain = _real_in("max_strain", max_strain, 0.0, 0.1)
        if not isinstance(hold, (bool, np.bool_)):
            raise InputError(argument="hold", reason=f"must be True or False, got {hold!r}")
        self.hold = bool(hold)
        self.relax_cycles = 100  # set by compact()
        self._names = None

    def _resolve(self, model):
        from balldem.model.servo import DEFAULT_WALLS

        names = model.state.walls.names
        if self.walls is None:
            found = next((c for c in DEFAULT_WALLS if all(n in names for n in c)), None)
            if found is None:
                raise InputError(argument="walls", reason="must be given: no walls named LEFT, RIGHT, BOTTOM (or BOT), "
                                 f"TOP exist (walls defined: {', '.join(names) or 'none'})")
            return tuple(found)
        try:
            given = tuple(str(n).strip().upper() for n in self.walls)
        except TypeError:
            given = ()
        if len(given) != 4 or len(set(given)) != 4:
            raise InputError(argument="walls", reason=f"must be four different wall names (left, right, bottom, top), "
                             f"got {self.walls!r}")
        missing = [n for n in given if n not in names]
        if missing:
            raise InputError(argument="walls", reason=f"names no wall {missing[0]!r} (walls defined: "
                             f"{', '.join(names) or 'none'})")
        return given

    def _geometry(self, model):
        """Per wall (left, right, bottom, top): centre and unit inward normal; and the
        two gaps (left–right, bottom–top)."""
        w = model.walls
        rows = {str(nm).strip().upper(): k for k, nm in enumerate(w["name"])}
        c = np.array([[w["xc"][rows[n]], w["yc"][rows[n]]] for n in self._names], float)
        ang = np.radians([w["angle_deg"][rows[n]] for n in self._names])
        nrm = np.column_stack([-np.sin(ang), np.cos(ang)])
        centre = c.mean(axis=0)
        side = np.einsum("ij,ij->i", centre - c, nrm)
        nrm *= np.where(side >= 0, 1.0, -1.0)[:, None]
        gap_x = abs(float((c[1] - c[0]) @ nrm[0]))
        gap_y = abs(float((c[3] - c[2]) @ nrm[2]))
        return c, nrm, gap_x, gap_y

    def area(self, model):
        """The box between the walls' centre lines (its area now)."""
        if self._names is None:
            self._names = self._resolve(model)
        _, _, gx, gy = self._geometry(model)
        return gx * gy

    def check(self, model):
        """Raises InputError when the model cannot be compacted so (before anything changes)."""
        if model.periodic:
            raise InputError(argument="method", reason="WallCompression needs walls; a periodic model is compacted "
                             "by CellCompression (or RadiusExpansion)")
        self._names = self._resolve(model)
        if self.area(model) <= 0:
            raise InputError(argument="walls", reason=f"{self._names} do not enclose a box (a gap is zero)")

    def begin(self, model):
        self.check(model)
        self._servo_set = False
        self._moving = False

    def step(self, model, target, value):
        if isinstance(target, MeanStressTarget):
            if not self._servo_set:
                model.set_servo(walls=list(self._names), stress=target.value, **self.servo)
                self._servo_set = True
            return 1.0  # the servo acts while the loop cycles
        lin = _step_strain(target, value, self.max_strain)
        if lin == 0.0:
            return 0.0
        if model.servo.active and any(n in model.servo.names for n in self._names):
            model.clear_servo()
            self._servo_set = False
        c, nrm, gx, gy = self._geometry(model)
        duration = self.relax_cycles * model.timestep
        shrink = -math.expm1(lin)  # 1 − f: the fraction of each gap closed in this step
        for k, name in enumerate(self._names):
            gap = gx if k < 2 else gy
            speed = 0.5 * shrink * gap / duration  # each of the two walls closes half the gap
            model.alter_wall(name, vx=float(speed * nrm[k, 0]), vy=float(speed * nrm[k, 1]))
        self._moving = True
        return float(math.expm1(lin))

    def end_step(self, model):
        """After the step's cycles: the walls of a solid-fraction step stop."""
        if self._moving:
            for name in self._names:
                model.alter_wall(name, vx=0.0, vy=0.0)
            self._moving = False

    def end(self, model):
        """When the compaction ends: the walls stop (the servo is cleared) unless ``hold``."""
        self.end_step(model)
        if self._servo_set and not self.hold:
            model.clear_servo()


class CellCompression:
    """Compaction of a periodic model by its cell (:meth:`balldem.Model.set_cell_control`,
    docs/periodic.md): one compaction step

    * toward a mean stress: the cell holds the isotropic stress σ_xx = σ_yy = the
      target (σ_xy at strain rate 0) from the first step, and each step lets its
      controller act (gain from the contacts' stiffness, stable for any packing);
    * toward a solid fraction: the cell is shrunk (or grown) isotropically by the
      exact factor f = √(φ/φ_target) of its sides (φ ∝ 1/det h), at most
      ``max_strain`` per step, at the constant true strain rate ε̇ = −ln f / T over
      the step's ``relax_cycles`` cycles T; then the cell holds its shape.

    The measurements are over the cell's area det h now.  With ``hold=False``
    (default) the cell holds its shape when the compaction ends (every strain rate
    0); ``hold=True`` leaves its stress control on.  ``gain``, ``max_strain_rate``,
    ``tolerance`` and ``window`` are the cell control's."""

    factor = 1.0  # the radii are not changed

    def __init__(self, gain=0.5, max_strain_rate=None, tolerance=1e-3, window=100, max_strain=0.005, hold=False):
        _check_control(gain, max_strain_rate, "max_strain_rate", tolerance, window)
        self.control = dict(gain=gain, max_strain_rate=max_strain_rate, tolerance=tolerance, window=window)
        self.max_strain = _real_in("max_strain", max_strain, 0.0, 0.1)
        if not isinstance(hold, (bool, np.bool_)):
            raise InputError(argument="hold", reason=f"must be True or False, got {hold!r}")
        self.hold = bool(hold)
        self.relax_cycles = 100  # set by compact()

    @staticmethod
    def area(model):
        """The cell's area det h now."""
        return model.cell.area

    @staticmethod
    def check(model):
        """Raises InputError when the model has no periodic cell (before anything changes)."""
        if not model.periodic:
            raise InputError(argument="method", reason="CellCompression needs a periodic cell (Model(width, height, "
                             "periodic=True)); walls are moved by WallCompression")

    def begin(self, model):
        self.check(model)
        self._stress_set = False
        self._moving = False

    def step(self, model, target, value):
        if isinstance(target, MeanStressTarget):
            if not self._stress_set:
                model.set_cell_control(stress={"xx": target.value, "yy": target.value}, strain_rate={"xy": 0.0},
                                       **self.control)
                self._stress_set = True
            return 1.0  # the cell's controller acts while the loop cycles
        lin = _step_strain(target, value, self.max_strain)
        if lin == 0.0:
            return 0.0
        rate = -lin / (self.relax_cycles * model.timestep)  # compression positive: h ← h·exp(−ε̇t)
        model.set_cell_control(strain_rate={"xx": rate, "yy": rate, "xy": 0.0})
        self._stress_set = False
        self._moving = True
        return float(math.expm1(lin))

    def end_step(self, model):
        """After the step's cycles: the cell of a solid-fraction step holds its shape."""
        if self._moving:
            model.set_cell_control()
            self._moving = False

    def end(self, model):
        """When the compaction ends: the cell holds its shape unless ``hold``."""
        self.end_step(model)
        if self._stress_set and not self.hold:
            model.set_cell_control()


# ---------------------------------------------------------------------- the loop
@dataclass
class CompactionResult:
    """What :func:`compact` did: whether the target was ``reached``, the final
    ``solid_fraction``, ``mean_stress`` and ``stress`` tensor (over the box), the
    ``cycles`` run, the compaction ``steps``, the total radius ``factor``, the
    final ``unbalanced_ratio``, and ``message`` (why it stopped)."""

    reached: bool
    solid_fraction: float
    mean_stress: float
    stress: np.ndarray
    cycles: int
    steps: int
    factor: float
    unbalanced_ratio: float
    message: str
    history: list = field(default_factory=list, repr=False)


def _settle(model, cycles, chunk, ratio):
    """Cycle in chunks until the unbalanced force ratio is below ``ratio`` (or the
    assembly carries nothing), at most ``cycles``; returns the cycles run."""
    done = 0
    while done < cycles:
        k = min(chunk, cycles - done)
        model.cycle(k, progress=False)
        done += k
        if unbalanced_force_ratio(model) <= ratio:
            break
    return done


def compact(model, target, method=None, *, relax_cycles=100, max_steps=2000, settle_cycles=5_000,
            equilibrium_ratio=1e-3, compaction_friction=None, local_damping=0.7, progress=None):
    """Bring ``model`` to ``target`` by steps of ``method``, relaxing between them.

    Parameters
    ----------
    target : SolidFractionTarget or MeanStressTarget
        What is measured and when it is reached (see the classes).
    method : RadiusExpansion, optional
        What one step does (default ``RadiusExpansion()``); anything with
        ``begin(model)``, ``step(model, target, value)`` (returns the relative change
        made, 0 when it can do nothing) and ``factor``.
    relax_cycles : int
        Cycles after each step.
    max_steps : int
        Steps before giving up (the result says ``reached=False`` and why).
    settle_cycles, equilibrium_ratio : int, float
        When the target is reached: cycle (at most ``settle_cycles``) until the
        unbalanced force ratio is at most ``equilibrium_ratio``, and check again.
    compaction_friction : float, optional
        The friction of every type during the compaction; the types' friction is
        restored after (also when the compaction raises); then the assembly is
        settled again with the compaction's damping and brought back to the
        target if it moved (a second phase of the same loop).  None (default)
        leaves friction alone.
    local_damping : float or None
        Local damping during the compaction (default 0.7, PFC's), restored at the
        very end (after the last settling); None keeps the model's damping.
    progress : callable, optional
        Called as ``progress(row)`` after each step, ``row`` a dict: step, cycle,
        factor, value (the target's measurement before the step), solid_fraction,
        phase ('compaction' or 'friction restored').

    Returns
    -------
    CompactionResult
    """
    method = RadiusExpansion() if method is None else method
    for name, v, lo in (("relax_cycles", relax_cycles, 1), ("max_steps", max_steps, 1),
                        ("settle_cycles", settle_cycles, 0)):
        if isinstance(v, bool) or not isinstance(v, numbers.Integral) or v < lo:
            raise InputError(argument=name, reason=f"must be an integer ≥ {lo}, got {v!r}")
    if compaction_friction is not None and (isinstance(compaction_friction, bool) or not isinstance(
            compaction_friction, numbers.Real) or not compaction_friction >= 0):
        raise InputError(argument="compaction_friction", reason=f"must be a friction coefficient ≥ 0 or None, "
                         f"got {compaction_friction!r}")
    if local_damping is not None and not (isinstance(local_damping, numbers.Real) and 0 <= local_damping < 1):
        raise InputError(argument="local_damping", reason=f"must be in [0, 1) or None, got {local_damping!r}")
    if progress is not None and not callable(progress):
        raise InputError(argument="progress", reason=f"must be callable or None, got {progress!r}")
    if model.n == 0:
        raise InputError(argument="model", reason="has no discs to compact")
    if getattr(target, "area", 0.0) is None:  # the method's area (a box between moving walls, the cell)
        if not callable(getattr(method, "area", None)):
            raise InputError(argument="target", reason="has no area and the method gives none: give the target one")
        target.area = method.area
    if hasattr(method, "relax_cycles"):
        method.relax_cycles = int(relax_cycles)
    model.prepare()  # the materials are complete (raises naming what is missing) before anything changes
    if hasattr(method, "check"):
        method.check(model)
    start = model.cycles
    friction = {t: e.friction for t, e in model.types.types.items()}
    damping = model.local_damping
    history = []
    chunk = max(relax_cycles, 100)
    state = {"steps": 0, "phase": "compaction"}

    def run():
        steps = state["steps"]
        while True:
            value = target.measure(model)
            near = getattr(target, "settle_above", None)
            if near is not None and value >= near * target.value:  # measure it quasi-static
                _settle(model, settle_cycles, chunk, target.settle_ratio)
                value = target.measure(model)
            if target.reached(value):
                _settle(model, settle_cycles, chunk, equilibrium_ratio)
                value = target.measure(model)
                if target.reached(value):
                    state["steps"] = steps
                    return True, f"{target.name} {value:.6g} reached (target {target.value:.6g})"
            if steps >= max_steps:
                state["steps"] = steps
                return False, f"{target.name} {value:.6g} after {steps} steps, target {target.value:.6g} not reached"
            change = method.step(model, target, value)
            if change == 0.0:
                state["steps"] = steps
                return False, (f"{target.name} {value:.6g}, target {target.value:.6g}: the method can change "
                               f"nothing more (radii back at their starting values)")
            steps += 1
            model.cycle(relax_cycles, progress=False)
            if end_step is not None:
                end_step(model)
            row = {"step": steps, "cycle": model.cycles, "factor": method.factor, "value": value,
                   "solid_fraction": solid_fraction(model, target.area_of(model)), "phase": state["phase"]}
            history.append(row)
            if progress is not None:
                progress(row)

    restored = False
    end_step = getattr(method, "end_step", None)
    begun = False
    try:
        if local_damping is not None:
            model.set_local_damping(local_damping)
        if compaction_friction is not None:
            for t in friction:
                model.set_type(t, friction=float(compaction_friction))
        method.begin(model)
        begun = True
        reached, message = run()
        if compaction_friction is not None:
            for t, mu in friction.items():
                model.set_type(t, friction=mu)
            restored = True
            if reached:  # the friction back: settle and bring the target back where it moved
                state["phase"] = "friction restored"
                reached, message = run()
    finally:
        if begun and hasattr(method, "end"):
            method.end(model)
        if compaction_friction is not None and not restored:
            for t, mu in friction.items():
                model.set_type(t, friction=mu)
        if local_damping is not None:
            model.set_local_damping(damping)
    from balldem.measure import stress_tensor

    area = target.area_of(model)
    s = stress_tensor(model, area=area)
    return CompactionResult(reached, solid_fraction(model, area), 0.5 * float(s[0, 0] + s[1, 1]), s,
                            model.cycles - start, state["steps"], method.factor, unbalanced_force_ratio(model),
                            message, history)


def expand_radii(model, target_solid_fraction=None, target_stress=None, *, box=None, tolerance=None,
                 max_growth=0.005, discs=None, **options):
    """Radius expansion (PFC's; module docstring) of ``model`` inside its walls to a
    target solid fraction or a target mean stress (exactly one).

    ``box`` (x0, y0, x1, y1): the region whose area the solid fraction and the
    stress are over (default the working space, or in a periodic model the
    cell's area det h when the compaction begins; with :func:`box_walls` pass the
    same box).  ``tolerance``: absolute for the solid fraction (default 1e-4),
    relative for the stress (default 0.02).  ``max_growth``: the largest relative
    radius change per step (default 0.005).  ``discs``: the discs that grow
    (default all).  Other options are :func:`compact`'s (``relax_cycles``,
    ``compaction_friction``, ``local_damping``, ``progress``, ...).  Returns a
    :class:`CompactionResult`.
    """
    if (target_solid_fraction is None) == (target_stress is None):
        raise InputError(argument="target_solid_fraction", reason=f"or target_stress: give exactly one, got "
                         f"{target_solid_fraction!r} and {target_stress!r}")
    if box is None and getattr(model, "periodic", False):
        area = model.cell.area  # a periodic cell: its area now (det h), whatever its shape
    else:
        x0, y0, x1, y1 = _box((0.0, 0.0, model.width, model.height) if box is None else box)
        area = (x1 - x0) * (y1 - y0)
    if target_solid_fraction is not None:
        target = SolidFractionTarget(target_solid_fraction, area, 1e-4 if tolerance is None else tolerance)
    else:
        target = MeanStressTarget(target_stress, area, 0.02 if tolerance is None else tolerance)
    return compact(model, target, RadiusExpansion(max_growth, discs), **options)


def compress(model, target_solid_fraction=None, target_stress=None, *, tolerance=None, walls=None, max_strain=0.005,
             hold=False, gain=0.5, **options):
    """Compaction by the boundary to a target solid fraction or a target mean stress
    (exactly one): between a box of four walls (:class:`WallCompression`, servo
    walls for a stress) or, in a periodic model, by the cell (:class:`CellCompression`,
    its stress control for a stress).  The measurements are over the box between the
    walls or the cell's area, now.  ``tolerance``: absolute for the solid fraction
    (default 1e-4), relative for the stress (default 0.02).  ``walls``: four wall
    names, left, right, bottom, top (default LEFT RIGHT BOTTOM TOP, or BOT).
    ``max_strain``: the largest linear strain of the boundary per step toward a
    solid fraction (default 0.005).  ``hold``: keep the stress control on at the end.
    ``gain``: the servo's or cell controller's.  Other options are
    :func:`compact`'s (``relax_cycles``, ``compaction_friction``, ``local_damping``,
    ``progress``, ...).  Returns a :class:`CompactionResult` (its ``factor`` is 1:
    the radii are not changed)."""
    if (target_solid_fraction is None) == (target_stress is None):
        raise InputError(argument="target_solid_fraction", reason=f"or target_stress: give exactly one, got "
                         f"{target_solid_fraction!r} and {target_stress!r}")
    if getattr(model, "periodic", False):
        if walls is not None:
            raise InputError(argument="walls", reason="are for a box of walls; a periodic model is compressed by "
                             f"its cell, got walls={walls!r}")
        method = CellCompression(gain=gain, max_strain=max_strain, hold=hold)
    else:
        method = WallCompression(walls, gain=gain, max_strain=max_strain, hold=hold)
    if target_solid_fraction is not None:
        target = SolidFractionTarget(target_solid_fraction, None, 1e-4 if tolerance is None else tolerance)
    else:
        target = MeanStressTarget(target_stress, None, 0.02 if tolerance is None else tolerance)
    return compact(model, target, method, **options)
