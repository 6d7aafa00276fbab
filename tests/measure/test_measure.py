"""balldem.measure: each measurement against an independent route or an exact value."""

import math

import numpy as np
import pytest

from balldem import measure
from balldem.errors import InputError
from balldem.measure import Region
from tests.validation.hexagonal import SIGMA, consolidated


@pytest.fixture(scope="module")
def packing():
    return consolidated(9, 11, cycles=3000)


def test_region_over_everything_equals_the_whole_sum(packing):
    m = packing
    d = m.discs
    box = Region(x=float(d["x"].mean()), y=float(d["y"].mean()), width=1e4, height=1e4)
    # the same Love–Weber sum by the public views (Python) and by the compiled kernel
    np.testing.assert_allclose(measure.stress_tensor(m, region=box) * box.area, measure.stress_sum(m),
                               rtol=1e-12, atol=1e-9)


def test_region_in_an_affinely_strained_lattice_gives_8_21():
    """Discs held on a uniformly strained hexagonal lattice carry a uniform stress,
    8.21 (thesis 8.1.2).  A rectangle of whole lattice periods (2P·D wide, P·2√3r
    high), its edges a quarter period away from every contact point, holds exactly
    12P² contacts, and its stress is 8.21 whatever P."""
    from balldem import Model
    from balldem.theory import hexagonal_discs as hexa
    from tests.validation.hexagonal import K

    m = Model(100, 100, threads=1)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=K, shear_stiffness=K, friction=0.0)
    m.form_packing(15, 15, 1, x0=20, y0=20)
    eps_y, eps_x = 2e-4, 5e-5
    d = m.discs
    xc, yc = d["x"].mean(), d["y"].mean()
    discs = m.state.discs
    discs.x[:] = xc + (d["x"] - xc) * (1 - eps_x)
    discs.y[:] = yc + (d["y"] - yc) * (1 - eps_y)
    m.fix(np.arange(1, m.n + 1), x=True, y=True, spin=True)
    m.cycle(1)
    d = m.discs
    k = int(np.argmin((d["x"] - xc) ** 2 + (d["y"] - yc) ** 2))
    s1, s2 = hexa.elastic_stresses(eps_y, eps_x, K)
    c = m.contacts
    for periods in (1, 2, 3):
        box = Region(x=d["x"][k] + 0.25, y=d["y"][k] + math.sqrt(3) / 4, width=4.0 * periods,
                     height=2 * math.sqrt(3) * periods)
        assert int(box.contains(c["x"], c["y"]).sum()) == 12 * periods ** 2
        s = measure.stress_tensor(m, region=box)
        # the region is drawn on the unstrained lattice: O(ε) ≈ 2e-4 relative
        assert s[1, 1] == pytest.approx(s1, rel=1e-3) and s[0, 0] == pytest.approx(s2, rel=1e-3)
        assert abs(s[0, 1]) < 1e-6 * s1


def test_stress_area_conventions(packing):
    m = packing
    w, h = measure.packing_dimensions(m)
    s = measure.stress_sum(m)
    np.testing.assert_array_equal(measure.stress_tensor(m), s / (w * h))
    np.testing.assert_array_equal(measure.stress_tensor(m, area="boundary"), s / (w * h))
    np.testing.assert_array_equal(measure.stress_tensor(m, area=2.0), s / 2.0)
    assert measure.stress_tensor(m, area="bounding_box")[0, 0] < measure.stress_tensor(m)[0, 0]
    with pytest.raises(InputError, match="area must be a number or one of auto, boundary, bounding_box"):
        measure.stress_tensor(m, area="box")
    with pytest.raises(InputError, match="area must be positive"):
        measure.stress_tensor(m, area=-1)


def test_bad_regions():
    with pytest.raises(InputError, match="circle .* or a rectangle"):
        Region(0, 0)
    with pytest.raises(InputError, match="radius must be a positive number"):
        Region(0, 0, radius=-1)
    with pytest.raises(InputError, match="needs both width and height"):
        Region(0, 0, width=1)


def test_fabric_of_the_hexagonal_packing_is_isotropic(packing):
    f = measure.fabric_tensor(packing)
    # contact normals at 0° and ±60° in equal numbers (fig 7.1): φ = ½ I exactly in the
    # interior; the boundary rows lose a few, so a is small but not zero
    assert np.trace(f.tensor) == pytest.approx(1.0)
    assert f.anisotropy < 0.05 and f.contacts > 100
    np.testing.assert_allclose(f.tensor, 0.5 * np.eye(2), atol=0.03)


def test_fabric_of_a_chain_along_a_direction():
    from balldem import Model

    m = Model(100, 100, threads=1)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6)
    t = math.radians(30.0)
    k = np.arange(6)
    m.create_discs(50 + 1.99 * k * math.cos(t), 50 + 1.99 * k * math.sin(t), 1)
    m.cycle(1)
    f = measure.fabric_tensor(m)
    assert f.contacts == 5
    assert f.anisotropy == pytest.approx(2.0)  # every normal along one direction: a = 2(1 − 0)
    assert f.direction_deg == pytest.approx(30.0)


def test_coordination_and_contact_counts(packing):
    m = packing
    ndd, ndw = measure.contact_count(m)
    assert ndw == 0 and ndd > 0
    assert measure.coordination_number(m) == pytest.approx(2 * ndd / m.n)
    c = m.contacts
    assert len(c) == ndd  # one definition of a contact (docs/measurements.md)
    assert 0.0 <= measure.sliding_fraction(m) <= 1.0
    # a FORM packing: 3·(rows·(ncols−1)) + ... exactly the lattice's bonds
    assert 5.0 < measure.coordination_number(m) < 6.0


def test_strains_engineering_and_natural():
    ax, lat, vol = measure.strains_from(99.0, 98.0, 100.0, 100.0)
    assert (ax, lat) == pytest.approx((2.0, 1.0)) and vol == pytest.approx(100 * (1 - 0.99 * 0.98))
    ax, lat, vol = measure.strains_from(99.0, 98.0, 100.0, 100.0, kind="natural")
    assert ax == pytest.approx(100 * math.log(100 / 98)) and vol == pytest.approx(ax + lat)
    with pytest.raises(InputError, match="strain kind must be one of engineering, natural"):
        measure.strains_from(1, 1, 1, 1, kind="true")


def test_platen_width_conventions():
    from tests.validation.hexagonal import K

    m = consolidated(9, 11, cycles=2000)
    from balldem.model.packing import boundary_discs

    _, _, corners = boundary_discs(m, np.arange(1, m.n + 1))
    m.set_type(2, normal_stiffness=K, shear_stiffness=K, friction=0.0)
    m.introduce_platens(SIGMA, corners, 2)
    m.cycle(300)
    w, _ = measure.packing_dimensions(m)
    p = measure.platen_force(m)
    assert p > 0
    assert measure.platen_stress(m) == p / (w + 2.0)  # W + D̄, radius 1
    assert measure.platen_stress(m, "W") == p / w
    assert measure.platen_stress(m, 18.0) == p / 18.0
    for bad in ("W+2D", -1.0, "x"):
        with pytest.raises(InputError, match="platen width"):
            measure.platen_stress(m, bad)
    row = measure.sample_row(m, measure.sample_dimensions(m))
    assert row["sigma_y"] == measure.platen_stress(m) and row["axial_strain_pct"] == 0.0
    assert row["contacts"] == sum(measure.contact_count(m))


def test_energy_and_momentum_of_a_free_disc():
    from balldem import Model

    m = Model(10, 10, threads=1)
    m.set_type(1, radius=1.0, density=2.0, normal_stiffness=1e6, shear_stiffness=1e6)
    m.create_disc(5, 5, 1)
    m.set_velocity(1, vx=3.0, vy=-1.0, spin=2.0)
    mass, inertia = 2.0 * math.pi, 0.5 * 2.0 * math.pi
    assert measure.kinetic_energy(m) == pytest.approx(0.5 * mass * 10 + 0.5 * inertia * 4)
    px, py, lz = measure.momentum(m)
    assert (px, py) == pytest.approx((3 * mass, -mass))
    assert lz == pytest.approx(mass * (5 * -1.0 - 5 * 3.0) + inertia * 2.0)


def test_porosity_of_whole_lattice_periods_is_the_lattice_value():
    """A rectangle of whole periods of a hexagonal packing holds exactly its share of
    disc area, wherever it is put: porosity 1 − π/(2√3) (every disc touching six)."""
    from balldem import Model

    m = Model(100, 100, threads=1)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6)
    m.form_packing(21, 21, 1, x0=20, y0=20)
    exact = 1 - math.pi / (2 * math.sqrt(3))
    d = m.discs
    xc, yc = float(d["x"].mean()), float(d["y"].mean())
    for dx, dy, p in ((0.0, 0.0, 2), (0.37, 0.11, 3), (-0.9, 0.5, 4)):
        box = Region(x=xc + dx, y=yc + dy, width=2.0 * p, height=2 * math.sqrt(3) * p)
        assert measure.porosity(m, box) == pytest.approx(exact, abs=1e-12)
    # a circle sees the lattice's discreteness but converges to the same value
    assert measure.porosity(m, Region(x=xc, y=yc, radius=12.0)) == pytest.approx(exact, abs=0.02)
    # outside the packing: all void
    assert measure.porosity(m, Region(x=5.0, y=5.0, radius=3.0)) == 1.0


def test_coordination_in_a_region_of_the_consolidated_packing(packing):
    d = packing.discs
    inner = Region(x=float(d["x"].mean()), y=float(d["y"].mean()), width=8.0, height=8.0)
    assert measure.region_coordination(packing, inner) == pytest.approx(6.0)  # interior discs: all six
    assert math.isnan(measure.region_coordination(packing, Region(x=1, y=1, radius=0.5)))


def test_wall_stress_of_a_loaded_floor():
    from balldem import Model

    m = Model(40, 40, threads=1)
    m.set_type(1, radius=1.0, density=2.0, normal_stiffness=1e6, shear_stiffness=1e6, friction=0.5)
    m.set_type(2, normal_stiffness=1e6, shear_stiffness=1e6, friction=0.5)
    m.define_wall("FLOOR", 20, 10, 0, 5, 5, type=2)
    m.create_discs([17.0, 20.0, 23.0], [11.0, 11.0, 11.0], 1)
    m.gravity = (0.0, -10.0)
    m.set_local_damping(0.7)
    m.cycle(5000)
    weight = 3 * 2.0 * math.pi * 10.0
    sn, tau = measure.wall_stress(m, "FLOOR")
    assert sn == pytest.approx(weight / 10.0, rel=1e-6) and abs(tau) < 1e-6 * sn
    assert measure.wall_stress(m, "FLOOR", length=6.0)[0] == pytest.approx(weight / 6.0, rel=1e-6)
    with pytest.raises(InputError, match="length must be 'wall' or a positive length"):
        measure.wall_stress(m, "FLOOR", length=0)


def test_disc_area_in_a_rectangle_against_quadrature():
    """The closed-form clipped disc area against adaptive quadrature of the chord,
    split where the rectangle's edges cross the circle, on random configurations."""
    from scipy.integrate import quad

    rng = np.random.default_rng(2)
    worst = 0.0
    for _ in range(300):
        xc, yc = rng.uniform(-1, 1, 2)
        r = rng.uniform(0.3, 1.5)
        x0, x1 = sorted(rng.uniform(-1.5, 1.5, 2))
        y0, y1 = sorted(rng.uniform(-1.5, 1.5, 2))
        box = Region(x=0.5 * (x0 + x1), y=0.5 * (y0 + y1), width=x1 - x0, height=y1 - y0)

        def chord(x):
            s = math.sqrt(max(0.0, r * r - (x - xc) ** 2))
            return max(0.0, min(y1, yc + s) - max(y0, yc - s))

        a, b = max(x0, xc - r), min(x1, xc + r)
        cuts = [c for h in (y0, y1) if abs(h - yc) < r for c in (xc - math.sqrt(r * r - (h - yc) ** 2),
                                                                xc + math.sqrt(r * r - (h - yc) ** 2)) if a < c < b]
        edges = sorted([a, b] + cuts) if a < b else []
        ref = sum(quad(chord, p, q, epsabs=1e-14, limit=200)[0] for p, q in zip(edges[:-1], edges[1:]))
        worst = max(worst, abs(box.disc_area_inside(xc, yc, r) - ref))
    assert worst < 1e-8
    # and the lens of two circles: equal radii one radius apart
    circle = Region(x=0.0, y=0.0, radius=1.0)
    assert circle.disc_area_inside(1.0, 0.0, 1.0) == pytest.approx(2 * math.pi / 3 - math.sqrt(3) / 2, rel=1e-14)


def test_stress_ratios_of_an_affinely_strained_lattice():
    """On a uniformly strained lattice every route gives 8.21's σ1/σ2: the contact
    ratio over all discs and over the interior ones (issue 10's stress ratios)."""
    from balldem import Model
    from balldem.measure import ratios
    from balldem.model.packing import boundary_discs
    from balldem.theory import hexagonal_discs as hexa
    from tests.validation.hexagonal import K

    m = Model(100, 100, threads=1)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=K, shear_stiffness=K, friction=0.0)
    nums = m.form_packing(15, 15, 1, x0=20, y0=20)
    sides, top_bottom, _ = boundary_discs(m, nums)
    m.constrain_horizontally(sides)  # the lists define the sample's sides; no stress applied
    m.constrain_vertically(top_bottom)
    eps_y, eps_x = 2e-4, 5e-5
    d = m.discs
    xc, yc = d["x"].mean(), d["y"].mean()
    m.state.discs.x[:] = xc + (d["x"] - xc) * (1 - eps_x)
    m.state.discs.y[:] = yc + (d["y"] - yc) * (1 - eps_y)
    m.fix(np.arange(1, m.n + 1), x=True, y=True, spin=True)
    m.cycle(1)
    s1, s2 = hexa.elastic_stresses(eps_y, eps_x, K)
    inner = ratios.interior_discs(m)
    assert 50 < inner.sum() < m.n - 50
    assert ratios.stress_ratio_interior(m) == pytest.approx(s1 / s2, rel=1e-3)
    # the whole sample: its boundary rows have fewer contacts of some orientations
    assert ratios.stress_ratio_contacts(m) == pytest.approx(s1 / s2, rel=0.02)  # measured 1.4 % low
    with pytest.raises(InputError, match="applied cell stress"):
        ratios.stress_ratio_applied(m)
