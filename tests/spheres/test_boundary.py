"""Stress-controlled boundary spheres (:mod:`balldem.spheres.boundary`): a cluster
under the boundary force against its analytical equilibrium, the applied lateral
stress against the Love–Weber stress of a sample in equilibrium, the boundary's work
in the energy balance, exact restarts (with the spatial re-sorting), bad input named."""

import math

import numpy as np
import pytest

from balldem.errors import InputError
from balldem.experiments.sphere_triaxial import fcc_sample
from balldem.spheres import Model, measure
from balldem.spheres.boundary import row_shares
from balldem.spheres.boundarykernels import polygon

R, KN, S3 = 0.5, 1e4, 10.0


def _square_cluster(gap=0.0):
    """Four spheres in a square (one layer, axis z), each on two faces of the square."""
    m = Model(4, 4, 4)
    m.set_type(1, radius=R, density=1.0, normal_stiffness=KN, shear_stiffness=KN, friction=0.3)
    c, h = 2.0, R + gap
    nums = m.create_spheres([c - h, c + h, c - h, c + h], [c - h, c - h, c + h, c + h], [2.0] * 4, 1)
    m.set_boundary(nums, S3, axis="z")
    return m, nums


def test_square_cluster_reaches_the_analytical_equilibrium():
    """Each sphere gets σ3·(w/2)·H along x and along y (a face of width w = 2a carries
    σ3 w H, shared by its two spheres; H = D without platens, one layer), which its
    contact with the neighbour along x (resp. y) balances: f = σ3 a H with the series
    stiffness k = kn/2 (thesis 6.3.2 step 8), overlap 2r − 2a = f/k, so
    a = r/(1 + σ3 H/(2k))."""
    m, _ = _square_cluster()
    m.set_local_damping(0.7)
    m.cycle(3000)
    sp = m.spheres
    H, k = 2 * R, KN / 2
    a = R / (1.0 + S3 * H / (2 * k))
    # the overlap 2r − 2a = 10⁻³ to 10⁻⁶ of itself (what is left of the damped vibration)
    c = m.contacts
    assert len(c) == 4
    np.testing.assert_allclose(c["overlap"], 2 * R - 2 * a, rtol=1e-6)
    np.testing.assert_allclose(c["fn"], S3 * a * H, rtol=1e-6)
    np.testing.assert_allclose(np.abs(sp["x"] - sp["x"].mean()), a, rtol=1e-8)
    np.testing.assert_allclose(np.abs(sp["y"] - sp["y"].mean()), a, rtol=1e-8)
    dims = m.boundary_dimensions()
    assert dims["height"] == pytest.approx(H, rel=1e-12)
    np.testing.assert_allclose(dims["widths"], 2 * a, rtol=1e-8)
    np.testing.assert_allclose(dims["forces"], S3 * 2 * a * H, rtol=1e-8)
    # the Love–Weber stress over V = A·H is the applied σ3 (lateral), 0 along the axis
    s = measure.stress_tensor(m, volume=dims["volume"])
    np.testing.assert_allclose(np.diag(s), [S3, S3, 0.0], rtol=1e-6, atol=1e-9)


def test_regular_polygon_widths_and_area():
    """The face widths of a regular n-gon of apothem d are 2d tan(π/n), its area n d² tan(π/n)."""
    for n in (3, 4, 6, 8):
        d = np.full(n, 1.7)
        w = np.zeros(n)
        area = polygon(d, w)
        np.testing.assert_allclose(w, 2 * 1.7 * math.tan(math.pi / n), rtol=1e-12)
        assert area == pytest.approx(n * 1.7 ** 2 * math.tan(math.pi / n), rel=1e-12)


def _sample(n=4, layers=5, mu=0.3, sides=4, threads=None, shares="equal"):
    """A square FCC sample (Dantu's orientation) between fixed frictionless platens,
    its outer A-layer spheres the boundary."""
    d = 1.0
    x, y, z, is_a = fcc_sample(n, layers, d * (1 - 1e-5))
    m = Model((n + 2) * d, (n + 2) * d, (layers - 1) * d / math.sqrt(2) + 2 * d, threads=threads, bounded=False)
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=KN, shear_stiffness=KN, friction=mu)
    m.set_type(2, normal_stiffness=KN, shear_stiffness=KN, friction=0.0)
    nums = m.create_spheres(x, y, z, 1)
    m.define_wall("bottom", (0, 0, z.min() - 0.5), (0, 0, 1), type=2)
    m.define_wall("top", (0, 0, z.max() + 0.5), (0, 0, -1), type=2)
    lo, hi = x[is_a].min(), x[is_a].max()
    edge = is_a & ((np.abs(x - lo) < 0.1) | (np.abs(x - hi) < 0.1) | (np.abs(y - lo) < 0.1) | (np.abs(y - hi) < 0.1))
    m.set_boundary(nums[edge], S3, axis="z", sides=sides, platens=("bottom", "top"), tolerance=0.1, shares=shares)
    return m, nums, edge


def test_row_shares():
    """Half the distance to the neighbouring rows over the extent; members of a row alike."""
    np.testing.assert_allclose(row_shares(np.array([0.0, 1.0, 2.0, 3.0, 1.0 + 1e-9]), 0.1),
                               [1 / 6, 1 / 3, 1 / 3, 1 / 6, 1 / 3], rtol=1e-8)
    np.testing.assert_allclose(row_shares(np.array([2.0, 2.0]), 0.1), 1.0)


@pytest.mark.parametrize("shares", ["equal", "tributary"])
def test_face_forces_of_a_lattice_face(shares):
    """A face of the FCC sample's A layers is a grid of n × (layers + 1)/2 spheres, D
    apart along the face, 2h = √2 D apart along the axis.  Tributary shares give each
    interior sphere σ3 on its own area D · 2h (its load in the infinite lattice), an edge
    or end sphere half of it, a corner a quarter; equal shares give each σ3 w H/count."""
    n, layers = 4, 5
    m, _, _ = _sample(n=n, layers=layers, shares=shares)
    dims = m.boundary_dimensions()
    b = m.boundary
    w, H = dims["widths"][0], dims["height"]
    face = slice(b.face_start[0], b.face_start[1])
    force = S3 * w * H * b.shares[face]
    count = n * (layers + 1) // 2
    assert b.face_start[1] - b.face_start[0] == count
    np.testing.assert_allclose(b.shares[face].sum(), 1.0, rtol=1e-12)
    if shares == "equal":
        np.testing.assert_allclose(force, S3 * w * H / count, rtol=1e-12)
    else:
        dd = 1 - 1e-5  # the built lattice's spacing
        area = dd * 2 * dd / math.sqrt(2)  # D · 2h
        assert np.sort(force)[-1] == pytest.approx(S3 * area, rel=1e-9)
        levels = np.unique(np.round(force / (S3 * area), 6))
        np.testing.assert_allclose(levels, [0.25, 0.5, 1.0], rtol=1e-5)


def test_applied_lateral_stress_is_the_love_weber_stress_in_equilibrium():
    """Between fixed platens the sample settles under σ3; the Love–Weber stress over
    V = A·H (centre-line prism) then has σ_xx = σ_yy = σ3 within 10⁻⁶ (the residual
    unbalanced force), and σ_zz V equals −Σ z_c f_z over the platen contacts (the
    boundary form of the same sum, the contact points half an overlap inside the
    platens), which is F·(gap + u) for the platen force F and a platen overlap u."""
    m, _, _ = _sample()
    m.set_local_damping(0.7)
    m.cycle(4000)
    dims = m.boundary_dimensions()
    s = measure.stress_tensor(m, volume=dims["volume"])
    assert s[0, 0] == pytest.approx(S3, rel=1e-6)
    assert s[1, 1] == pytest.approx(S3, rel=1e-6)
    w = m.wall_contacts
    fz = w["fn"] * w["nz"] + w["fsz"]
    assert s[2, 2] == pytest.approx(-(w["z"] * fz).sum() / dims["volume"], rel=1e-6)
    assert abs(s[0, 1]) < 1e-6 * S3


def _triangle(gap=0.0):
    """Three spheres in an equilateral triangle (a rigid cluster), each alone on a face
    of the triangular prism (sides=3, normals towards the vertices)."""
    m = Model(4, 4, 4)
    m.set_type(1, radius=R, density=1.0, normal_stiffness=KN, shear_stiffness=KN, friction=0.3)
    rho = (2 * R + gap) / math.sqrt(3)
    phi = math.pi / 2 + 2 * math.pi * np.arange(3) / 3
    nums = m.create_spheres(2 + rho * np.cos(phi), 2 + rho * np.sin(phi), [2.0] * 3, 1)
    m.set_boundary(nums, S3, axis="z", sides=3, angle=math.pi / 2)
    return m


def test_triangle_reaches_the_analytical_equilibrium():
    """Face k's plane passes through vertex k at the distance ρ from the centroid; the
    faces' widths are 2√3 ρ (:func:`polygon`), so each sphere is pushed to the centroid by
    F = σ3 2√3 ρ H, balanced by its two contacts at 30° to the radius: F = √3 f, so
    f = 2σ3 ρ H with ρ = (2r − f/k)/√3 (k = kn/2): f = (4σ3 H r/√3)/(1 + 2σ3 H/(√3 k))."""
    m = _triangle()
    m.set_local_damping(0.7)
    m.cycle(4000)
    H, k = 2 * R, KN / 2
    f = (4 * S3 * H * R / math.sqrt(3)) / (1 + 2 * S3 * H / (math.sqrt(3) * k))
    np.testing.assert_allclose(m.contacts["fn"], f, rtol=1e-8)
    assert abs(m.boundary_dimensions()["turn"]) < 1e-12


@pytest.mark.parametrize("fraction, residual", [(0.1, 0.02), (0.004, 1e-3)])
def test_boundary_work_is_in_the_energy_balance(fraction, residual):
    """The spheres start apart; the boundary pushes them together and the contact
    dashpots and damping take the work.  The boundary's work is that of its potential
    σ3·A·H (H fixed here: a pressure on the cross-section, ∂A/∂d_k = w_k) to 10⁻⁸, and it
    is in wall_work; the balance's residual falls with the step as that of a collision
    without a boundary (the contact accounts' first-order error at impact: 0.3 % at
    fraction 0.1 for two spheres head-on)."""
    m = _triangle(gap=0.01)
    m.fraction = fraction
    m.set_rayleigh(alpha=0.5, beta=1e-3)
    a0 = m.boundary_dimensions()["area"]
    measure.start_energy_tracking(m)
    m.cycle(int(100 / fraction))
    e = measure.energy_balance(m)
    a1 = m.boundary_dimensions()["area"]
    assert m.boundary.work[0] == pytest.approx(S3 * 2 * R * (a0 - a1), rel=1e-8)
    assert e["wall_work"] == pytest.approx(m.boundary.work[0], rel=1e-12)
    assert abs(e["relative_residual"]) < residual


def test_the_normals_turn_with_the_sample():
    """The triangle turned rigidly by 0.3 rad after the list was given: the normals turn by
    0.3 and the polygon is the same."""
    m = _triangle()
    before = m.boundary_dimensions()
    sp = m.spheres
    c, s = math.cos(0.3), math.sin(0.3)
    x, y = sp["x"] - 2.0, sp["y"] - 2.0
    m.state.D[0, m.state.slot[:3]] = 2.0 + c * x - s * y
    m.state.D[1, m.state.slot[:3]] = 2.0 + s * x + c * y
    after = m.boundary_dimensions()
    assert after["turn"] == pytest.approx(0.3, rel=1e-12)
    assert after["area"] == pytest.approx(before["area"], rel=1e-12)


def test_restart_is_exact_with_the_boundary(tmp_path):
    """Save, load, continue: bit-identical, through the spatial re-sorting (n ≥ 1000),
    which moves the boundary's slots with the spheres."""
    m, nums, edge = _sample(n=8, layers=25, threads=1)
    m.set_local_damping(0.7)
    m.set_wall_velocity("top", (0, 0, -0.01))
    before = [np.sort(f) for f in m.boundary.spheres(m)]
    m.cycle(300)
    after = [np.sort(f) for f in m.boundary.spheres(m)]
    for a, b in zip(before, after):
        assert np.array_equal(a, b)
    assert not np.array_equal(m.state.order[:m.n], np.arange(m.n))  # it was re-sorted
    m.save(tmp_path / "b.npz")
    n2 = Model.load(tmp_path / "b.npz")
    m.cycle(300)
    n2.cycle(300)
    for name in m.spheres.dtype.names:
        assert np.array_equal(m.spheres[name], n2.spheres[name]), name
    assert m.boundary_dimensions()["volume"] == n2.boundary_dimensions()["volume"]
    assert n2.boundary.stress == S3


def test_clear_and_change_the_stress():
    m, nums = _square_cluster()
    m.set_boundary_stress(5.0)
    assert m.boundary.stress == 5.0
    m.clear_boundary()
    assert m.boundary is None
    m.cycle(10)  # free spheres, no force
    assert np.all(m.spheres["fx"] == 0.0)


@pytest.mark.parametrize("kwargs, argument", [
    ({"spheres": [1, 2, 3, 99]}, "spheres"),
    ({"spheres": [1, 1, 2, 3]}, "spheres"),
    ({"spheres": [1, 2, 3]}, "spheres"),  # fewer than the four faces
    ({"stress": -1.0}, "stress"),
    ({"stress": float("nan")}, "stress"),
    ({"axis": "w"}, "axis"),
    ({"sides": 2}, "sides"),
    ({"platens": ("floor",)}, "platens"),
    ({"platens": ("floor", "floor")}, "platens"),
    ({"platens": ("floor", "side")}, "platens"),
    ({"platens": ("floor", "nowall")}, "wall"),
    ({"tolerance": -0.1}, "tolerance"),
    ({"shares": "area"}, "shares"),
])
def test_bad_input_is_named(kwargs, argument):
    m, nums = _square_cluster()
    m.define_wall("floor", (0, 0, 0.5), (0, 0, 1))
    m.define_wall("side", (0, 0, 0), (1, 0, 0))
    args = {"spheres": nums, "stress": 1.0}
    args.update(kwargs)
    with pytest.raises(InputError) as exc:
        m.set_boundary(**args)
    assert str(exc.value).startswith(argument)
    assert m.boundary.stress == S3  # the old boundary is kept


def test_an_interior_sphere_is_refused():
    m = Model(6, 6, 4)
    m.set_type(1, radius=R, density=1.0, normal_stiffness=KN, shear_stiffness=KN)
    g = np.arange(3) + 2.0
    x, y = np.meshgrid(g, g)
    nums = m.create_spheres(x.ravel(), y.ravel(), np.full(9, 2.0), 1)
    with pytest.raises(InputError, match="sphere 5 is more than tolerance"):
        m.set_boundary(nums, 1.0)
    with pytest.raises(InputError, match="^stress"):
        Model(6, 6, 4).set_boundary_stress(1.0)
    p = Model(6, 6, 6, periodic=True)
    p.set_type(1, radius=R, density=1.0, normal_stiffness=KN, shear_stiffness=KN)
    p.create_spheres([1.0], [1.0], [1.0], 1)
    with pytest.raises(InputError, match="^spheres.*periodic cell"):
        p.set_boundary([1], 1.0)
