"""Yield loci of regular sphere arrays on the deviatoric plane by stress probing, and the
flow direction at each locus point (issue 13, point 4, second and third bullets;
docs/experiments/chapter4.md).

**The protocol** (a true-triaxial probe at constant mean stress and constant Lode angle,
the periodic-cell form of Thornton's (2000) DEM tests, Géotechnique 50(1) 43–53, which
held p′ and b = (σ2 − σ3)/(σ1 − σ3) constant while one axis was strained):

* the array is built and consolidated isotropically to σ₀ by
  :func:`balldem.experiments.sphere_arrays.build` (same array, contacts, damping);
* a probe direction ω on the deviatoric plane is chosen, measured from the projected
  z axis towards the projected y axis, the coordinates of :mod:`balldem.theory`
  (``X = √(3/2)(σy − σx)/I₁``, ``Y = (2σz − σy − σx)/(√2 I₁)``, §4.3.1), so the stress
  path is ``σ = σ₀(1, 1, 1) + q d(ω)`` with ``d = cos ω U_Y + sin ω U_X`` in (z, y, x);
* the minor axis k of ``d`` (its smallest component) is **extended** at the constant true
  strain rate of the inertial number I (as :func:`~balldem.experiments.sphere_arrays.strength`);
  the other two normal stresses are held (the cell's stress control) at
  ``σ₀ + q d_j`` with ``q = (σ_k − σ₀)/d_k`` from the measured σ_k, the targets refreshed
  every ``update`` cycles: the mean stress stays σ₀ and the Lode angle ω.  The minor
  axis, not the major: every mechanism met here extends the minor axis, while the
  major one may be rigid (the fcc's lateral contacts: on its segments the mechanism has
  dε_yy = 0, and a strain-controlled y would only load the y contacts elastically);
* the three shear stresses are held at 0 (a flexible boundary): the principal stress
  axes stay on the cell's axes, while the cell may shear (a non-coaxial strain
  increment would show, ``noncoaxiality``);
* failure is the peak of the stress obliquity ``r = hypot(X, Y) = τ_oct/σ_oct`` of the
  measured stress (the rigid-sphere loci are cones: the normalised point does not
  depend on the mean stress, 4.25); the probe runs until the extension of the minor axis is
  ``post_peak_strain`` (of the minor axis's extension) past the running peak, or to
  ``max_strain``, or until a held target would fall to 0 (the path has left the
  compressive stresses without failure: the fcc's tension cut-off);
* **the DEM locus point** is the measured (X, Y) at the peak; **the theory's point** is
  where the ray from the origin through it meets the theory's locus (so a servo lag in
  ω does not count as a difference); the difference is ``r_DEM/r_theory − 1``;
* **the flow** is the cell's strain increment from the peak over the next
  ``flow_strain`` of the minor axis's extension, ``dε = −sym(h₂ h₁⁻¹ − I)`` (compression positive),
  drawn on the deviatoric plane as ``(U_X·e, U_Y·e)`` with ``e = (dε_zz, dε_yy, dε_xx)``
  (the projection along (1, 1, 1) that fig 4.9(a) of :mod:`balldem.theory.figures_ch4`
  draws); its angle to the outward normal of the theory's locus at the theory's point is
  tabulated, beside the theory's own flow there (4.10: the strain increment of the
  mechanism θ of that point).

**The theory's loci.**  For body-centred orthorhombic arrays with open gaps T, U, V
(``bcc``, ``bct`` with 2/3 < D′ < 2) the locus is 4.25 for every mechanism θ
(:func:`balldem.theory.orthorhombic.yield_locus_xy`; an ellipse, a circle of radius μ for
bcc).  The face-centred cubic array is D′ = 2 with the gaps T, U **closed**: its lateral
contacts (along x and y) can carry any compression, so a mechanism may not shorten x or y
(a ≤ 0, b ≤ 0 in 4.10, i.e. θ in [−30°, 30°]).  The raw ellipse of 4.25 (figs 4.4–4.6)
applies on that arc only; beyond it the array yields with the end mechanism (θ = +30°:
b = 0, y rigid; θ = −30°: a = 0, x rigid) and the lateral contacts adding any σ_yy (or
σ_xx): the segments from the arc's ends towards the uniaxial points σ/I₁ = e_y and e_x,
derived here from 4.25 and the lateral contacts' normal forces (4.13), and closed by the
tension cut-off σz = 0 (no mechanism of the family shortens x or y, so the array has
no finite strength there: z extension).  ``fcc_completed`` is that curve; on its
segments the flow (the end mechanism) is *not* normal: ``e·(e_y − σ/I₁) = −μF ≠ 0``
(4.19, 4.25), so the 4.10 flow is normal on the arc and not on the segments (at μ = 0
it is normal there too, and the arc shrinks to the vertex (0, 1/√8): a triangle).

**The D′ = 2/3 limit** (4.26, printed "0.6" in the thesis; spec README) is the other
closed-gap case: l = 1/2, the gap V closed, the z neighbours touch and carry any σ_zz.
A mechanism may not shorten z (c ≤ 0 in 4.10: θ in [90°, 270°]); the 4.25 arc holds
there, and from its ends (θ = ±90°, z rigid) segments run to the uniaxial point
σ/I₁ = e_z, the vertex where σx = σy = 0 (the same construction as the fcc's; on ω = 0
the path reaches σx = 0 at r = √2 without failing).  :func:`closed_gaps` names the
case, :func:`theory_curve` draws it.

**The coverage and what it found** (the chapter-4 series, ``balldem reproduce chapter4``,
docs/experiments/chapter4.md: figs 4.4 (D′ = 2, 1, 2/3), 4.5 (fcc at μ = 0, 0.1, 0.3,
0.5; bcc at 0.1, 0.3, 0.5), 4.6 (D′ = 2, 1.5, 1.2, 1, 0.8, 2/3), 4.9 and 4.10):

* every peak lies within 0.61 % of the theory on its ray except on the closed-gap
  segments at fcc μ = 0.5 (ω = 50–70°: +1.6 … +2.1 %) and D′ = 2/3 (ω = 40°: +1.18 %).
  There the peak is a transient: when the inclined contacts start sliding (for fcc, as
  the x contacts open), their friction forces still point where the elastic path set
  them, not along the slip (4.25 assumes the latter); as they slide the forces turn to
  the slip and r settles on the theory (−0.065 % at ω = 60°, −0.28 % for D′ = 2/3 at
  40°, 0.05 % later).  The overshoot is the same at half the rate and at ten times the
  stiffness, where it decays ten times faster (a slip of the order of the elastic
  tangential displacement).  ``point["steady_r"]`` and ``theory["steady_difference"]``
  hold the value where the probe stopped (``post_peak_strain`` past the peak);
* on the axisymmetric rays (ω = 0, the two minor stresses tied) some arrays leave the
  theory's irrotational mechanism soon after the peak: the spins grow from round-off
  (ωD/ε̇ from 10⁻¹² to 10⁻²) and a weaker rolling mechanism takes over (bct D′ = 0.8:
  −19.6 % 0.05 % past the peak; bcc at μ = 0.5: the cell then collapses, which ends the
  probe); the peak itself is on the theory (−0.07 %, −0.03 %);
* the deviatoric flow is normal on every 4.25 arc (all μ, all D′) and follows the end
  mechanism's non-normal flow on the segments (fcc: +9.96° at μ = 0.3, +16° at 0.5; D′ =
  2/3: −11.3°); the 3-D increment is perpendicular to the cone axis (4.10: e·L = a + b
  + c = 0) and off the cone's normal by the theory's angle (14–27°): the meridional
  non-normality of fig 4.10 (``flow["to_cone_axis_deg"]``, ``flow["to_cone_normal_deg"]``);
  viewed along the cone axis (fig 4.9(b), ``flow["axis_view_angle_to_normal_deg"]``) the
  fcc's arc flow is normal too.

**cph** (hexad axis along z): the thesis and :mod:`balldem.theory` give no deviatoric
locus, only Dantu's axisymmetric point (3.30) on ω = 0 (:func:`cph_theory_at_ray`); the
probe runs and the DEM locus is drawn without a theory curve (−0.018 % from Dantu on
ω = 0 at μ = 0.3; rolling takes part off it).

**Measured** (the full series, ``balldem reproduce chapter4 --workers 2 --out DIR``, 186
runs, 194 s on two loaded cores): the differences per locus, min … max, at the peak: fcc
μ = 0: −0.064 … +0.001 %, 0.1: −0.116 … +0.015 %, 0.3: −0.170 … +0.603 %, 0.5: −0.390 …
+2.111 %; bcc μ = 0.1, 0.3, 0.5: −0.047 … −0.020 %; bct D′ = 1.5: −0.473 … −0.014 %, 1.2:
−0.048 … −0.020 %, 0.8: −0.067 … −0.018 %, 2/3: −0.362 … +1.180 %; half the rate changes r
by at most 0.21 % (13 probes).

**μ = 0**: the fcc probe is meaningful (the triangle above); the bcc's locus is the point
r = 0 (4.25: σ/I₁ = L = (1, 1, 1)/3), it has no deviatoric strength to probe, and the
frictionless bcc array does not survive the probe (its cell collapses), so it is not run.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from balldem.errors import BoundaryCollapsedError, InputError
from balldem.experiments import sphere_arrays as sa

#: the unit vectors of the deviatoric plane in (z, y, x), as balldem.theory.orthorhombic.locus
U_Y = np.array([2.0, -1.0, -1.0]) / math.sqrt(6.0)
U_X = np.array([0.0, 1.0, -1.0]) / math.sqrt(2.0)
LOCUS_PACKINGS = ("fcc", "bcc", "bct", "cph")
#: the record's columns
COLUMNS = {
    "cycle": "cycles since the start of the probe",
    "minor_extension_pct": "extension of the strain-controlled (minor) axis since the isotropic point (%)",
    "szz": "σ_zz, Love–Weber over the cell volume, compression positive",
    "syy": "σ_yy",
    "sxx": "σ_xx",
    "max_shear": "the largest abs of the shear stresses (held at 0)",
    "X": "√(3/2)(σy − σx)/I₁ (§4.3.1)",
    "Y": "(2σz − σy − σx)/(√2 I₁)",
    "r": "hypot(X, Y) = τ_oct/σ_oct",
    "omega_deg": "the polar angle of (X, Y) from +Y towards +X (degrees)",
    "mean_over_s0": "I₁/(3σ₀)",
    "sliding_fraction": "fraction of the inclined contacts at the Coulomb limit",
    "lateral_contacts": "contacts whose normal is within 30° of the xy-plane",
    "spin": "the largest abs of a sphere's spin component",
}
RECORD_DTYPE = np.dtype([(n, "i8" if n in ("cycle", "lateral_contacts") else "f8") for n in COLUMNS])


@dataclass
class ProbeParameters:
    """Parameters of :func:`probe` (module docstring); the array's are those of
    :class:`balldem.experiments.sphere_arrays.ArrayParameters`."""

    packing: str = "fcc"
    friction: float = 0.3
    omega_deg: float = 0.0
    dprime: float | None = None
    fix_spin: bool = False
    inertial_number: float = 1e-4
    strain_rate: float | None = None
    max_strain: float = 1.0  # per cent extension of the minor axis
    post_peak_strain: float = 0.05  # per cent past the running peak before stopping
    flow_strain: float = 0.02  # per cent of the minor axis's extension over which the flow is measured
    update: int = 5  # cycles between refreshes of the held stresses
    record_every: int = 100
    cell_stress: float = 100.0
    stiffness_ratio: float = 1e4
    threads: int = 1
    cells: tuple | None = None  # unit cells along (x, y, z); None: the fewest the neighbour search allows

    def resolved(self):
        p = self
        if p.packing not in LOCUS_PACKINGS:
            raise InputError(argument="packing", reason=f"must be one of {', '.join(LOCUS_PACKINGS)} for the loci, "
                             f"got {p.packing!r}")
        for name in ("omega_deg", "max_strain", "post_peak_strain", "flow_strain", "inertial_number"):
            v = getattr(p, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InputError(argument=name, reason=f"must be a finite number, got {v!r}")
        for name in ("max_strain", "post_peak_strain", "flow_strain", "inertial_number"):
            if not getattr(p, name) > 0:
                raise InputError(argument=name, reason=f"must be positive, got {getattr(p, name)!r}")
        if not p.flow_strain <= p.post_peak_strain:
            raise InputError(argument="flow_strain", reason=f"must not exceed post_peak_strain = "
                             f"{p.post_peak_strain!r}, got {p.flow_strain!r}")
        for name in ("update", "record_every"):
            v = getattr(p, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise InputError(argument=name, reason=f"must be a positive whole number of cycles, got {v!r}")
        if p.strain_rate is not None and not p.strain_rate > 0:
            raise InputError(argument="strain_rate", reason=f"must be positive, got {p.strain_rate!r}")
        self.array_parameters()  # friction, dprime, cell_stress …: named by ArrayParameters
        return p

    def array_parameters(self):
        return sa.ArrayParameters(packing=self.packing, friction=self.friction, dprime=self.dprime,
                                  fix_spin=self.fix_spin, inertial_number=self.inertial_number,
                                  cell_stress=self.cell_stress, stiffness_ratio=self.stiffness_ratio,
                                  threads=self.threads, cells=self.cells).resolved()


@dataclass
class ProbeResult:
    """One probe: the record (:data:`RECORD_DTYPE`), the DEM locus point, the theory's
    point on the same ray, the flow and its angles (degrees, signed, positive
    anticlockwise in (X, Y) from the normal to the flow)."""

    parameters: dict
    record: np.ndarray
    point: dict  # X, Y, r, omega_deg of the DEM peak, and its stresses
    theory: dict  # r and (X, Y) on the same ray, the normal, the theory's flow, the curve used
    flow: dict  # e (z, y, x), its deviatoric projection, angle to the normal, non-coaxiality
    peaked: bool
    strain_rate: float
    seconds: float
    rate_check: dict = field(default_factory=dict)

    def summary(self):
        return {k: v for k, v in asdict(self).items() if k != "record"}


# ---------------------------------------------------------------- the theory's curves
def _cosines(packing, dprime):
    from balldem.theory.orthorhombic import bct_cosines

    return tuple(float(v) for v in bct_cosines({"fcc": 2.0, "bcc": 1.0}.get(packing, dprime)))


def closed_gaps(packing, dprime=None):
    """The axes (0 z, 1 y, 2 x) whose neighbours touch, the gaps of fig 4.1 closed (4.26):
    fcc (D′ = 2): T and U, the lateral y and x contacts; D′ = 2/3: V, the z contacts;
    none for 2/3 < D′ < 2 (bcc included)."""
    if packing == "fcc":
        return (1, 2)
    if packing == "bct" and dprime is not None and abs(dprime - 2.0 / 3.0) < 1e-9:
        return (0,)
    return ()


#: the uniaxial points σ/I₁ = e_z, e_y, e_x on the deviatoric plane (X, Y)
E_POINTS = ((0.0, math.sqrt(2.0)), (math.sqrt(1.5), -1.0 / math.sqrt(2.0)), (-math.sqrt(1.5), -1.0 / math.sqrt(2.0)))


def theory_curve(packing, mu, dprime=None, num=4001, completed=True):
    """The theory's yield locus on the deviatoric plane as a closed polyline:
    ``(X, Y, theta, kind)``: the vertices, the mechanism angle θ of 4.10 whose flow
    applies at each (nan on the tension cut-off) and the part: 0 the 4.25 ellipse, 1 a
    segment along which closed-gap contacts carry load (fcc, D′ = 2/3), 2 the tension
    cut-off σz = 0 (fcc).

    ``completed=False`` (or 2/3 < D′ < 2): the whole 4.25 ellipse (figs 4.4–4.6,
    :func:`balldem.theory.orthorhombic.yield_locus_xy`); fcc with ``completed=True``: the
    4.25 arc θ ∈ [−30°, 30°] and the lateral-contact segments (module docstring);
    D′ = 2/3 with ``completed=True``: the 4.25 arc θ ∈ [90°, 270°] (c ≤ 0 in 4.10: the
    touching z neighbours forbid z shortening) and the segments from its ends
    (θ = ±90°, z rigid) to the uniaxial point σ/I₁ = e_z, along which the z contacts
    carry any σ_zz (the same construction as the fcc's, module docstring)."""
    from balldem.theory.orthorhombic import yield_locus_xy

    l, m, n = _cosines(packing, dprime)
    gaps = closed_gaps(packing, dprime)
    if not gaps or not completed:
        th = np.linspace(0.0, 2.0 * np.pi, num)
        x, y = yield_locus_xy(l, m, n, mu, theta=th)
        return np.asarray(x), np.asarray(y), th, np.zeros(num, int)
    t = np.linspace(0.0, 1.0, 201)[1:]

    def seg(p, q):
        return p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])

    if mu == 0:  # the arc shrinks to the cone axis's trace: a vertex (every allowed θ applies there)
        num = 1
    if gaps == (0,):  # D′ = 2/3: arc θ = 90° … 270°, then θ = 270° end → e_z → θ = 90° end
        th = np.linspace(np.pi / 2, 3 * np.pi / 2, num) if num > 1 else np.array([np.pi])
        ax, ay = (np.asarray(v) for v in yield_locus_xy(l, m, n, mu, theta=th))
        ez = E_POINTS[0]
        s1, s2 = seg((ax[-1], ay[-1]), ez), seg(ez, (ax[0], ay[0]))
        x = np.concatenate([ax, s1[0], s2[0]])
        y = np.concatenate([ay, s1[1], s2[1]])
        theta = np.concatenate([th, np.full(t.size, 3 * np.pi / 2), np.full(t.size, np.pi / 2)])
        kind = np.concatenate([np.zeros(num, int), np.ones(2 * t.size, int)])
        return x, y, theta, kind
    th = np.linspace(-np.pi / 6, np.pi / 6, num) if num > 1 else np.array([0.0])
    ax, ay = (np.asarray(v) for v in yield_locus_xy(l, m, n, mu, theta=th))
    ey, ex = E_POINTS[1], E_POINTS[2]
    # θ = +30° (b = 0, y rigid) to e_y; e_y to e_x (σz = 0); e_x back to θ = −30° (a = 0, x rigid)
    (sy_x, sy_y), (cut_x, cut_y), (sx_x, sx_y) = seg((ax[-1], ay[-1]), ey), seg(ey, ex), seg(ex, (ax[0], ay[0]))
    x = np.concatenate([ax, sy_x, cut_x, sx_x])
    y = np.concatenate([ay, sy_y, cut_y, sx_y])
    theta = np.concatenate([th, np.full(t.size, np.pi / 6), np.full(t.size, np.nan), np.full(t.size, -np.pi / 6)])
    kind = np.concatenate([np.zeros(num, int), np.ones(t.size, int), np.full(t.size, 2), np.ones(t.size, int)])
    return x, y, theta, kind


def ray_hit(x, y, omega, far=False):
    """Where the ray from the origin at ω (radians from +Y towards +X) meets the closed
    polyline (x, y): ``(r, i, s)``, the distance, the segment i and its fraction s (the
    first crossing, the origin inside; ``far``: the last, for the raw fcc ellipse, which
    leaves the origin outside at μ below about 0.33)."""
    u = np.array([math.sin(omega), math.cos(omega)])
    px, py = x[:-1], y[:-1]
    dx, dy = x[1:] - px, y[1:] - py
    # origin + r u = p + s d  →  r u − s d = p
    det = u[0] * (-dy) - u[1] * (-dx)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = (px * (-dy) - py * (-dx)) / det
        s = (u[0] * py - u[1] * px) / det
    ok = (det != 0) & (r > 0) & (s >= -1e-12) & (s <= 1 + 1e-12)
    if not ok.any():
        return math.inf, -1, math.nan
    i = int(np.flatnonzero(ok)[np.argmax(r[ok]) if far else np.argmin(r[ok])])
    return float(r[i]), i, float(s[i])


_PART = {(1, 2): "lateral contacts carry σ (segment)", (0,): "z contacts carry σ (segment)"}


def _unit(v):
    v = np.asarray(v, float)
    h = float(np.linalg.norm(v))
    return v / h if h > 0 else v * math.nan


def _plane_point(X, Y):
    """σ/I₁ (z, y, x) of the deviatoric-plane point (X, Y) (§4.3.1: the plane Σσ/I₁ = 1)."""
    return np.ones(3) / 3.0 + (X * U_X + Y * U_Y) / math.sqrt(3.0)


def cone_normal(X, Y, nx, ny):
    """The outward unit normal in principal stress space (z, y, x) of the yield cone
    ``{I₁ p}`` (4.25: the apex at the origin) at the locus point p = (X, Y) whose in-plane
    outward normal is (nx, ny): ``N = n₃ − (n₃·p)(1, 1, 1)`` with ``n₃ = nx U_X + ny U_Y``
    is normal to the generator p (Σp = 1) and to the locus's tangent."""
    n3 = nx * U_X + ny * U_Y
    return _unit(n3 - float(n3 @ _plane_point(X, Y)) * np.ones(3))


def angle_deg(a, b):
    """Unsigned angle (degrees) between two vectors of any dimension."""
    a, b = _unit(a), _unit(b)
    return math.degrees(math.acos(max(-1.0, min(1.0, float(a @ b)))))


def cph_theory_at_ray(mu, omega):
    """The close-packed hexagonal array (hexad axis along z) has no deviatoric locus in the
    thesis or in :mod:`balldem.theory`: only Dantu's axisymmetric compression along the
    hexad axis (3.30, R = σz/σx = 4(√2 + μ)/(√2 − 2μ)), the point r = √2 (R − 1)/(R + 2)
    on ω = 0 (within 0.5° of it); elsewhere r = nan."""
    from balldem.theory.classical import dantu_cph

    if abs(math.degrees(omega)) < 0.5:
        R = float(dantu_cph(mu))
        r = math.sqrt(2.0) * (R - 1.0) / (R + 2.0)
        return {"r": r, "X": 0.0, "Y": r, "part": "Dantu 3.30 (axisymmetric, σ1 along the hexad axis): the only cph point"}
    return {"r": math.nan, "part": "no theory: the thesis gives no cph locus"}


def theory_at_ray(packing, mu, omega, dprime=None, completed=True, num=4001):
    """The theory's locus point on the ray ω: r, X, Y, the outward normal, the theory's
    flow there (4.10 of the mechanism θ of the point, projected on the deviatoric plane)
    and its angle to the normal (degrees); r = inf on the fcc's tension cut-off.

    Also, for the comparisons with figs 4.9 and 4.10: the cone's axis L = (l², m², n²)
    (4.25 at μ → 0) and its outward 3-D normal N (:func:`cone_normal`), the angles of the
    theory's 4.10 increment to both (90° to L exactly: e·L = a + b + c = 0, 4.10), and the
    view along the cone axis of fig 4.9 (:func:`balldem.theory.orthorhombic.axis_view_coordinates`):
    the locus's normal there and the theory's flow's angle to it.  Where the ray meets a
    vertex of the completed locus (fcc at μ = 0 on ω = 0) the normal is a cone of
    directions: ``vertex_normals`` holds its two edges."""
    from balldem.theory.orthorhombic import axis_view_coordinates, cone_axis, strain_increment_vector

    if packing == "cph":
        return cph_theory_at_ray(mu, omega)
    x, y, theta, kind = theory_curve(packing, mu, dprime, num=num, completed=completed)
    r, i, s = ray_hit(x, y, omega, far=not completed)
    if i < 0 or kind[i] == 2 or kind[i + 1] == 2 and s > 0.5:
        return {"r": math.inf, "part": "tension cut-off σz = 0: no mechanism of the family"}
    px, py = r * math.sin(omega), r * math.cos(omega)

    def seg_normal(j):
        nx, ny = y[j + 1] - y[j], -(x[j + 1] - x[j])
        # outward: away from the inside (the origin is inside)
        if nx * px + ny * py < 0:
            nx, ny = -nx, -ny
        h = math.hypot(nx, ny)
        return (nx / h, ny / h) if h > 0 else None

    def neighbour(j, step):  # the nearest segment of non-zero length
        for _ in range(len(x)):
            j = (j + step) % (len(x) - 1)
            if seg_normal(j) is not None:
                return j
        return j

    nx, ny = seg_normal(i) or seg_normal(neighbour(i, 1))
    vertex = None
    seglen = math.hypot(x[i + 1] - x[i], y[i + 1] - y[i])
    if min(s, 1 - s) * seglen < 1e-4 * r:  # at a vertex of the polyline: is the direction broken there?
        j = neighbour(i, -1) if s < 0.5 else neighbour(i, 1)
        other = seg_normal(j)
        if other is not None and abs(signed_angle((nx, ny), other)) > 1.0:
            vertex = ((nx, ny), other)
            nx, ny = _unit(np.add((nx, ny), other))
    th = theta[i] + s * (theta[i + 1] - theta[i]) if kind[i] == 0 else theta[i]
    if vertex is not None and mu == 0 and closed_gaps(packing, dprime):
        th = theta[i] if kind[i] == 0 else theta[i + 1] if s > 0.5 and kind[i + 1] == 0 else theta[i - 1]
    l, m, n = _cosines(packing, dprime)
    e = np.asarray(strain_increment_vector(l, m, n, th), float)
    fx, fy = float(e @ U_X), float(e @ U_Y)
    normal3 = cone_normal(px, py, nx, ny)
    axis = np.asarray(cone_axis(l, m, n), float)
    # fig 4.9(b): the locus and the increments viewed along the cone axis
    j2 = i if seg_normal(i) is not None else neighbour(i, 1)
    q0, q1 = (np.array(axis_view_coordinates(l, m, n, _plane_point(x[k], y[k]))) for k in (j2, j2 + 1))
    n_ax = _unit([(q1 - q0)[1], -(q1 - q0)[0]])
    # outward: the side of the in-plane outward normal (the view's origin, the cone axis, may lie on the
    # locus: fcc at μ = 0)
    if n_ax @ np.array(axis_view_coordinates(l, m, n, nx * U_X + ny * U_Y)) < 0:
        n_ax = -n_ax
    f_ax = np.array(axis_view_coordinates(l, m, n, e))
    out = {"r": r, "X": px, "Y": py, "normal": (nx, ny), "theta_deg": math.degrees(th),
           "part": "4.25 ellipse" if kind[i] == 0 else _PART[closed_gaps(packing, dprime)],
           "flow_theory": (fx, fy), "flow_theory_angle_deg": signed_angle((nx, ny), (fx, fy)),
           "e_theory_zyx": [float(v) for v in e], "cone_axis_zyx": [float(v) for v in axis],
           "cone_normal_zyx": [float(v) for v in normal3],
           "flow_theory_to_cone_axis_deg": angle_deg(e, axis),
           "flow_theory_to_cone_normal_deg": angle_deg(e, normal3),
           "axis_view_normal": tuple(float(v) for v in n_ax),
           "axis_view_flow_theory_angle_deg": signed_angle(n_ax, f_ax)}
    if vertex is not None:  # the normal is a cone of directions: no single axis-view normal
        out["vertex_normals"] = vertex
        out["part"] = ("vertex (μ = 0: the 4.25 arc shrunk to the cone axis's trace)" if mu == 0
                       else out["part"] + ", at a corner")
        out["axis_view_normal"] = (math.nan, math.nan)
        out["axis_view_flow_theory_angle_deg"] = math.nan
    return out


def flow_to_normal(th, fx, fy):
    """The angle (degrees, signed) of the deviatoric flow (fx, fy) to the theory's normal at
    th (:func:`theory_at_ray`); at a vertex 0 inside its cone of normals, else the angle to
    the nearer edge."""
    ang = signed_angle(th["normal"], (fx, fy))
    if "vertex_normals" in th:
        a1, a2 = (signed_angle(v, (fx, fy)) for v in th["vertex_normals"])
        if a1 * a2 <= 0 and abs(a1) + abs(a2) < 180:
            return 0.0
        return a1 if abs(a1) < abs(a2) else a2
    return ang


def signed_angle(a, b):
    """Signed angle (degrees) from vector a to vector b in the plane, anticlockwise positive."""
    return math.degrees(math.atan2(a[0] * b[1] - a[1] * b[0], a[0] * b[0] + a[1] * b[1]))


def direction(omega):
    """The unit stress-path direction d(ω) in (z, y, x)."""
    return math.cos(omega) * U_Y + math.sin(omega) * U_X


def deviatoric(sig_zyx):
    s = np.asarray(sig_zyx, float)
    s = s / s.sum()
    return float(math.sqrt(3.0) * s @ U_X), float(math.sqrt(3.0) * s @ U_Y)


# ---------------------------------------------------------------- the probe
_AXES = ("zz", "yy", "xx")  # (z, y, x) order of the theory


def _stress_zyx(m):
    from balldem.spheres import measure

    s = measure.stress_tensor(m)
    s = 0.5 * (s + s.T)
    return np.array([s[2, 2], s[1, 1], s[0, 0]]), float(max(abs(s[0, 1]), abs(s[0, 2]), abs(s[1, 2])))


def probe(packing="fcc", friction=0.3, omega_deg=0.0, dprime=None, *, rate_check=False, **kwargs) -> ProbeResult:
    """One stress probe at constant mean stress along the deviatoric direction
    ``omega_deg`` (module docstring).  Keywords: the fields of :class:`ProbeParameters`.
    ``rate_check``: run again at half the strain rate and compare r at the peak."""
    for key in kwargs:
        if key not in ProbeParameters.__dataclass_fields__:
            raise InputError(argument=key, reason="is not a parameter of the stress probe; expected one of "
                             + ", ".join(ProbeParameters.__dataclass_fields__))
    p = ProbeParameters(packing=packing, friction=friction, omega_deg=omega_deg, dprime=dprime, **kwargs).resolved()
    res = _probe(p)
    if rate_check:
        half = _probe(replace(p, strain_rate=0.5 * res.strain_rate))
        ch = half.point["r"] / res.point["r"] - 1.0
        res.rate_check = {"half_rate_r": half.point["r"], "relative_change": ch,
                          "converged": abs(ch) < sa.RATE_TOLERANCE, "tolerance": sa.RATE_TOLERANCE,
                          "half_rate_flow_angle_deg": half.flow["angle_to_normal_deg"]}
    return res


def _probe(p):
    t0 = time.perf_counter()
    ap = p.array_parameters()
    m, _, _ = sa.build(ap)
    s0 = p.cell_stress
    rate = p.strain_rate if p.strain_rate is not None else p.inertial_number / (ap.diameter * math.sqrt(ap.density / s0))
    om = math.radians(p.omega_deg)
    d = direction(om)
    k = int(np.argmin(d))
    others = [j for j in range(3) if j != k]
    m.reset_cell_strain()
    h0 = m.cell_matrix
    shear0 = {"xy": 0.0, "xz": 0.0, "yz": 0.0}

    def control(sig):
        q = (sig[k] - s0) / d[k]
        held = {_AXES[j]: max(s0 + q * d[j], 1e-6 * s0) for j in others}
        # control_every=1: the held components follow the control every step (the cell's default,
        # every 4th, lets the mean stress stray by 0.4 % at a lattice's yield, where the stiffness
        # changes at once)
        m.set_cell_control(stress={**held, **shear0}, strain_rate={_AXES[k]: -rate}, tolerance=1e-3, window=100,
                           stress_scale=s0, control_every=1)
        return min(min(s0 + q * d[j] for j in others), sig[k]) > 1e-3 * s0

    def minor_extension():
        f = m.cell_matrix @ np.linalg.inv(h0)
        return 100.0 * (f[2 - k, 2 - k] - 1.0)  # (z, y, x) index k → matrix index 2 − k

    mu = ap.friction
    rows, mats = [], []

    def row(cycle):
        sig, shear = _stress_zyx(m)
        X, Y = deviatoric(sig)
        c = m.contacts
        inclined = np.abs(c["nz"]) > 0.3
        sl = sa._sliding(m, c)
        rows.append((cycle, minor_extension(), sig[0], sig[1], sig[2], shear, X, Y, math.hypot(X, Y),
                     math.degrees(math.atan2(X, Y)), sig.sum() / (3 * s0),
                     float(sl[inclined].mean()) if inclined.any() and mu > 0 else float("nan"),
                     int((np.abs(c["nz"]) < 0.5).sum()),
                     float(max(np.abs(m.spheres[a]).max() for a in ("wx", "wy", "wz")))))
        mats.append(m.cell_matrix)

    sig, _ = _stress_zyx(m)
    control(sig)
    row(0)
    done, best, best_strain, compressive = 0, -1.0, 0.0, True
    cap = 3 * int(math.ceil(math.log(1.0 + p.max_strain / 100.0) / (rate * m.timestep)))
    collapsed = False
    while compressive and done < cap and not collapsed:
        for _ in range(p.record_every // p.update):
            try:
                m.cycle(p.update)
            except BoundaryCollapsedError:  # the cell became too thin for the neighbour search: a collapse
                collapsed = True
                break
            done += p.update
            sig, _ = _stress_zyx(m)
            compressive = control(sig)
            if not compressive:  # the path reached σ = 0 on an axis: no failure in compression
                break
        if collapsed and len(rows) > 1:  # the state at the failure is not recorded
            break
        row(done)
        e = rows[-1][1]
        if rows[-1][8] > best:
            best, best_strain = rows[-1][8], e
        if e - best_strain > p.post_peak_strain or e > p.max_strain:
            break
    rec = np.array(rows, RECORD_DTYPE)
    kp = int(np.argmax(rec["r"]))
    # a peak: post_peak_strain past it, or a collapse of the cell after r had fallen 0.5 % from it
    peaked = bool(compressive and (rec["minor_extension_pct"][-1] - rec["minor_extension_pct"][kp] >= p.post_peak_strain
                                   or collapsed and rec["r"][-1] < 0.995 * rec["r"][kp]))
    ke = int(np.searchsorted(rec["minor_extension_pct"], rec["minor_extension_pct"][kp] + p.flow_strain))
    ke = min(max(ke, kp + 1), len(rec) - 1)
    de = -(mats[ke] @ np.linalg.inv(mats[kp]) - np.eye(3))
    de = 0.5 * (de + de.T)
    e = np.array([de[2, 2], de[1, 1], de[0, 0]])
    off = float(max(abs(de[0, 1]), abs(de[0, 2]), abs(de[1, 2])) / np.linalg.norm(de))
    fx, fy = float(e @ U_X), float(e @ U_Y)
    pt = {"X": float(rec["X"][kp]), "Y": float(rec["Y"][kp]), "r": float(rec["r"][kp]),
          "omega_deg": float(rec["omega_deg"][kp]), "minor_extension_pct": float(rec["minor_extension_pct"][kp]),
          "stress_zyx": [float(rec[a][kp]) for a in ("szz", "syy", "sxx")],
          "mean_over_s0": float(rec["mean_over_s0"][kp]), "max_shear_over_s0": float(rec["max_shear"].max() / s0),
          "sliding_fraction": float(rec["sliding_fraction"][kp]),
          "spin_times_d_over_rate": float(rec["spin"][kp] * ap.diameter / rate)}
    pt["end"] = ("peak, then the cell collapsed (too thin for the neighbour search)" if peaked and collapsed
                 else "peak" if peaked else "the cell collapsed (too thin for the neighbour search)" if collapsed else "the path reached σ = 0 on an axis (no failure in compression)"
                 if not compressive else f"no peak to {p.max_strain:g} %")
    th = theory_at_ray(p.packing, mu, math.radians(pt["omega_deg"]), p.dprime)

    def increment(k0, k1):
        d = -(mats[k1] @ np.linalg.inv(mats[k0]) - np.eye(3))
        d = 0.5 * (d + d.T)
        return np.array([d[2, 2], d[1, 1], d[0, 0]])

    # the early flow: the first quarter of flow_strain past the peak (before a rolling mode grows)
    k4 = int(np.searchsorted(rec["minor_extension_pct"], rec["minor_extension_pct"][kp] + 0.25 * p.flow_strain))
    k4 = min(max(k4, kp + 1), len(rec) - 1)
    e_early = increment(kp, k4)
    # the steady flow: the last flow_strain of the record (post_peak_strain past the peak)
    ks = int(np.searchsorted(rec["minor_extension_pct"], rec["minor_extension_pct"][-1] - p.flow_strain))
    ks = min(max(ks, kp), len(rec) - 2)
    e_st = increment(ks, len(rec) - 1)
    pt["steady_r"] = float(rec["r"][-1])
    pt["steady_omega_deg"] = float(rec["omega_deg"][-1])
    pt["steady_spin_times_d_over_rate"] = float(rec["spin"][-1] * ap.diameter / rate)
    pt["steady_sliding_fraction"] = float(rec["sliding_fraction"][-1])
    flow = {"e_zyx": [float(v) for v in e], "dX": fx, "dY": fy, "noncoaxiality": off,
            "volumetric_over_norm": float(e.sum() / np.linalg.norm(e)),
            "over_minor_extension_pct": float(rec["minor_extension_pct"][ke] - rec["minor_extension_pct"][kp]),
            "steady_e_zyx": [float(v) for v in e_st], "early_e_zyx": [float(v) for v in e_early],
            "early_over_minor_extension_pct": float(rec["minor_extension_pct"][k4] - rec["minor_extension_pct"][kp]),
            "spin_at_end_times_d_over_rate": float(rec["spin"][ke] * ap.diameter / rate)}
    if p.packing == "cph" and math.isfinite(th["r"]) and peaked:  # the one theory point: no normal, no flow
        th["difference"] = pt["r"] / th["r"] - 1.0
        th_st = theory_at_ray(p.packing, mu, math.radians(pt["steady_omega_deg"]))
        th["steady_difference"] = pt["steady_r"] / th_st["r"] - 1.0
    if p.packing == "cph":
        th.setdefault("difference", math.nan)
        th.setdefault("steady_difference", math.nan)
        for k in ("angle_to_normal_deg", "angle_to_theory_flow_deg", "steady_angle_to_normal_deg",
                  "early_angle_to_normal_deg", "to_cone_axis_deg", "to_cone_normal_deg",
                  "axis_view_angle_to_normal_deg"):
            flow[k] = float("nan")
    elif math.isfinite(th["r"]) and peaked:
        from balldem.theory.orthorhombic import axis_view_coordinates

        th["difference"] = pt["r"] / th["r"] - 1.0
        th["raw_ellipse_r"] = theory_at_ray(p.packing, mu, math.radians(pt["omega_deg"]), p.dprime,
                                            completed=False)["r"]
        th_st = theory_at_ray(p.packing, mu, math.radians(pt["steady_omega_deg"]), p.dprime)
        th["steady_r"] = th_st["r"]
        th["steady_difference"] = pt["steady_r"] / th_st["r"] - 1.0 if math.isfinite(th_st["r"]) else math.nan
        flow["angle_to_normal_deg"] = flow_to_normal(th, fx, fy)
        flow["angle_to_theory_flow_deg"] = signed_angle(th["flow_theory"], (fx, fy))
        flow["early_angle_to_normal_deg"] = flow_to_normal(th, float(e_early @ U_X), float(e_early @ U_Y))
        flow["steady_angle_to_normal_deg"] = (flow_to_normal(th_st, float(e_st @ U_X), float(e_st @ U_Y))
                                              if "normal" in th_st else math.nan)
        # fig 4.10: the 3-D increment against the cone's axis and its normal
        flow["to_cone_axis_deg"] = angle_deg(e, th["cone_axis_zyx"])
        flow["to_cone_normal_deg"] = angle_deg(e, th["cone_normal_zyx"])
        # fig 4.9(b): viewed along the cone axis
        l_, m_, n_ = _cosines(p.packing, p.dprime)
        flow["axis_view_angle_to_normal_deg"] = signed_angle(th["axis_view_normal"],
                                                             tuple(axis_view_coordinates(l_, m_, n_, e)))
    else:
        th["difference"] = th["steady_difference"] = float("nan")
        for k in ("angle_to_normal_deg", "angle_to_theory_flow_deg", "steady_angle_to_normal_deg",
                  "early_angle_to_normal_deg",
                  "to_cone_axis_deg", "to_cone_normal_deg", "axis_view_angle_to_normal_deg"):
            flow[k] = float("nan")
    return ProbeResult(parameters=asdict(p), record=rec, point=pt, theory=th, flow=flow, peaked=peaked,
                       strain_rate=rate, seconds=time.perf_counter() - t0)


def default_angles(packing, quick=False):
    """The probe directions (degrees): the sector the array's symmetry needs, 0–60° for
    the cubic bcc, 0–180° for the tetragonal fcc (in this orientation) and bct, the whole
    circle for cph (hexad axis along z: no symmetry of the layer swaps x and y); for fcc
    beyond 120° the ray meets the tension cut-off, one probe (150°) shows it."""
    if packing == "bcc":
        return (0.0, 20.0, 40.0, 60.0) if quick else tuple(np.arange(0.0, 61.0, 10.0))
    if packing == "cph":  # no mirror swaps x and y in the hexagonal layer: the whole circle
        return (0.0, 90.0, 270.0) if quick else tuple(np.arange(0.0, 331.0, 30.0))
    if packing == "fcc":
        # beyond 120° the ray meets the tension cut-off (σz → 0 before any failure): one probe shows it
        return (0.0, 15.0, 30.0, 60.0, 90.0) if quick else tuple(np.arange(0.0, 111.0, 10.0)) + (150.0,)
    return (0.0, 60.0, 120.0, 180.0) if quick else tuple(np.arange(0.0, 181.0, 20.0))


def locus(packing="fcc", friction=0.3, angles=None, dprime=None, **kwargs):
    """Probe every direction of ``angles`` (degrees; default :func:`default_angles`) in
    this process: a list of :class:`ProbeResult`."""
    angles = default_angles(packing) if angles is None else angles
    return [probe(packing, friction, float(a), dprime, **kwargs) for a in angles]
