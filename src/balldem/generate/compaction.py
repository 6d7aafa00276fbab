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
class SolidFractionTarget:
    """Reached when abs(φ − value) ≤ ``tolerance`` (absolute), φ over ``area``."""

    name = "solid fraction"

    def __init__(self, value, area, tolerance=1e-4):
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not 0.0 < value < 1.0:
            raise InputError(argument="target_solid_fraction", reason=f"must be between 0 and 1, got {value!r}")
        self.value = float(value)
        self.area = float(area)
        self.tolerance = float(tolerance)

    def measure(self, model):
        return solid_fraction(model, self.area)

    def reached(self, value):
        return abs(value - self.value) <= self.tolerance


class MeanStressTarget:
    """Reached when abs(p − value) ≤ ``tolerance``·value, p over ``area``.

    The stress of an assembly near jamming changes much within a few cycles, so once
    p ≥ ``settle_above``·value (default 0.25) it is measured after the assembly is
    cycled to an unbalanced force ratio of ``settle_ratio`` (default 0.01), and the
    compaction steps on quasi-static values (:func:`compact`)."""

    name = "mean stress"
    settle_above = 0.25
    settle_ratio = 1e-2

    def __init__(self, value, area, tolerance=0.02):
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not (
                math.isfinite(value) and value > 0):
            raise InputError(argument="target_stress", reason=f"must be a positive stress, got {value!r}")
        if not 0 < tolerance < 1:
            raise InputError(argument="tolerance", reason=f"must be between 0 and 1 (relative), got {tolerance!r}")
        self.value = float(value)
        self.area = float(area)
        self.tolerance = float(tolerance)

    def measure(self, model):
        return mean_stress(model, self.area)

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
    model.prepare()  # the materials are complete (raises naming what is missing) before anything changes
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
            row = {"step": steps, "cycle": model.cycles, "factor": method.factor, "value": value,
                   "solid_fraction": solid_fraction(model, target.area), "phase": state["phase"]}
            history.append(row)
            if progress is not None:
                progress(row)

    restored = False
    try:
        if local_damping is not None:
            model.set_local_damping(local_damping)
        if compaction_friction is not None:
            for t in friction:
                model.set_type(t, friction=float(compaction_friction))
        method.begin(model)
        reached, message = run()
        if compaction_friction is not None:
            for t, mu in friction.items():
                model.set_type(t, friction=mu)
            restored = True
            if reached:  # the friction back: settle and bring the target back where it moved
                state["phase"] = "friction restored"
                reached, message = run()
    finally:
        if compaction_friction is not None and not restored:
            for t, mu in friction.items():
                model.set_type(t, friction=mu)
        if local_damping is not None:
            model.set_local_damping(damping)
    from balldem.measure import stress_tensor

    s = stress_tensor(model, area=target.area)
    return CompactionResult(reached, solid_fraction(model, target.area), 0.5 * float(s[0, 0] + s[1, 1]), s,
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
