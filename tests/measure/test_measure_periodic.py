"""Measurements in a periodic cell (issue 12, points 1 and 6): particle stress, force
chains, fabric and regions must use the branch vectors (``lx``, ``ly``) of contacts
across the cell's edge, so that they do not change when the whole assembly is
translated through the cell, and the mean particle stress is the cell stress
(the Love–Weber identity)."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from balldem import Model, measure
from balldem.errors import InputError
from balldem.measure import shear_bands as sb
from balldem.measure.fabric import fabric_tensor, force_anisotropy
from balldem.measure.force_chains import chains_from_stress, force_chains, snapshot_force_chains
from balldem.measure.particle_stress import (
    contact_segments, minimum_image, particle_stress, particle_stress_from_arrays,
)
from balldem.measure.region import Region, porosity, region_coordination

SPACING = 2 * 0.999
ROW = math.sqrt(3) * 0.999
STRESS = 4000.0


def periodic_lattice(shift=(0.0, 0.0), ncols=10, nrows=12, cycles=300, radii=(1.0,), seed=1, axial=0, shear=0):
    """A hexagonal lattice (radius about 1, spacing 2·0.999, rows √3·0.999 apart) in a
    periodic cell of ncols × nrows sites, translated by ``shift`` (wrapped into the
    cell), consolidated to an isotropic cell stress of 4000 for ``cycles`` cycles;
    ``radii``: disc types drawn at random (seeded) over the sites; then ``axial``
    cycles of axial compression at a constant lateral stress, and ``shear`` cycles
    of shear of the cell (a sheared parallelogram)."""
    W, H = ncols * SPACING, nrows * ROW
    m = Model(W, H, periodic=True, threads=1)
    for t, r in enumerate(radii, 1):
        m.set_type(t, radius=r, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6, friction=0.3)
    j, i = np.meshgrid(np.arange(nrows), np.arange(ncols), indexing="ij")
    x = np.mod((i + 0.5 * (j % 2) + 0.25) * SPACING + shift[0], W).ravel()
    y = np.mod((j + 0.5) * ROW + shift[1], H).ravel()
    types = np.random.default_rng(seed).integers(1, len(radii) + 1, x.size)
    for t in range(1, len(radii) + 1):
        m.create_discs(x[types == t], y[types == t], t)
    m.set_cell_control(stress={"xx": STRESS, "yy": STRESS})
    m.cycle(cycles)
    if axial:
        m.set_cell_control(stress={"xx": STRESS}, strain_rate={"yy": 0.02})
        m.cycle(axial)
    if shear:
        m.set_cell_control(stress={"xx": STRESS, "yy": STRESS}, strain_rate={"xy": 0.1})
        m.cycle(shear)
    return m


def crossing(model):
    """(C,) bool: the contacts across the cell's edge (disc1 + l is not disc2's centre)."""
    return contact_segments(model)[2]


def translated_view(model, shift, other_side=True):
    """A read-only view of ``model`` with every centre translated by ``shift`` and
    wrapped into the cell, the contact points translated and wrapped on their own
    (with ``other_side``: moved beside disc2 instead of disc1), branch vectors,
    normals and forces kept: the same assembly, elsewhere in the cell."""
    h = model.cell_matrix
    inv = np.linalg.inv(h)

    def wrap(px, py):
        s = np.c_[px, py] @ inv.T
        s -= np.floor(s)
        p = s @ h.T
        return p[:, 0], p[:, 1]

    d = model.discs.copy()
    d["x"], d["y"] = wrap(d["x"] + shift[0], d["y"] + shift[1])
    c = model.contacts.copy()
    cx, cy = c["x"] + shift[0], c["y"] + shift[1]
    if other_side:  # the contact point seen from disc2: x₂ − (r₂ − u/2) n
        j = c["disc2"] - 1
        r2 = model.discs["radius"][j]
        cx = d["x"][j] - (r2 - 0.5 * c["overlap"]) * c["nx"]
        cy = d["y"][j] - (r2 - 0.5 * c["overlap"]) * c["ny"]
    c["x"], c["y"] = wrap(cx, cy)
    return SimpleNamespace(discs=d, contacts=c, wall_contacts=model.wall_contacts, periodic=True,
                           cell=SimpleNamespace(h=h), n=model.n)


@pytest.fixture(scope="module")
def pair():
    """The lattice and the same lattice translated through the cell."""
    return periodic_lattice(), periodic_lattice(shift=(0.37 * 10 * SPACING, 0.41 * 12 * ROW))


@pytest.fixture(scope="module")
def disordered():
    """Three radii at random over the lattice's sites, compressed axially: force chains."""
    kw = dict(radii=(1.0, 0.996, 1.004), axial=400)
    return periodic_lattice(**kw), periodic_lattice(shift=(7.3, 5.1), **kw)


@pytest.fixture(scope="module")
def sheared():
    return periodic_lattice(shift=(3.3, 2.1), shear=1000)


def mean_particle_stress(model):
    ps = particle_stress(model)
    return (ps.tensor * ps.area[:, None, None]).sum(0) / model.cell.area


def test_the_lattices_have_contacts_across_the_edge_and_differ_in_which(pair):
    a, b = pair
    assert a.contacts.size == b.contacts.size == 3 * a.n  # a full hexagonal lattice: no boundary
    for m in pair:
        assert crossing(m).sum() >= 30
    key = lambda m: set(map(tuple, np.c_[m.contacts["disc1"], m.contacts["disc2"]][crossing(m)].tolist()))  # noqa
    assert key(a) != key(b)
    np.testing.assert_allclose(a.cell_matrix, b.cell_matrix, rtol=1e-12)


@pytest.mark.parametrize("which", ["pair", "disordered", "sheared"])
def test_mean_particle_stress_is_the_cell_stress(which, request):
    models = request.getfixturevalue(which)
    for m in (models if isinstance(models, tuple) else (models,)):
        s = measure.stress_tensor(m)
        np.testing.assert_allclose(mean_particle_stress(m), s, rtol=0, atol=1e-12 * np.abs(s).max())


def test_sheared_cell_is_a_parallelogram(sheared):
    h = sheared.cell_matrix
    assert abs(h[0, 1]) > 0.5 and abs(h[1, 0]) > 0.5
    assert crossing(sheared).sum() >= 20


def test_particle_stress_is_invariant_under_translation(pair, disordered):
    for a, b in (pair, disordered):
        pa, pb = particle_stress(a), particle_stress(b)
        scale = np.abs(pa.tensor).max()
        np.testing.assert_allclose(pb.tensor, pa.tensor, rtol=0, atol=1e-9 * scale)
        np.testing.assert_array_equal(pa.contacts, pb.contacts)
    assert np.all(particle_stress(pair[0]).contacts == 6)
    a = pair[0]
    ps = particle_stress(a)  # an isotropic lattice: every disc at the cell stress, to the lattice's round-off
    np.testing.assert_allclose(ps.major, ps.major.mean(), rtol=1e-6)


@pytest.mark.parametrize("other_side", [False, True])
def test_particle_stress_of_the_translated_view_is_the_same_to_round_off(disordered, sheared, other_side):
    for m in (disordered[0], sheared):
        ps = particle_stress(m)
        for shift in ((5.0, 3.0), (-11.7, 17.2), (0.5 * m.cell_matrix[0, 0], 0.0)):
            v = translated_view(m, shift, other_side)
            np.testing.assert_allclose(particle_stress(v).tensor, ps.tensor, rtol=0,
                                       atol=1e-11 * np.abs(ps.tensor).max())


def test_centre_differences_alone_would_be_wrong(pair):
    m = pair[1]
    d, c = m.discs, m.contacts
    wrong = particle_stress_from_arrays(d["x"], d["y"], d["radius"], np.c_[c["disc1"], c["disc2"]], c["fn"], c["fs"],
                                        contact_points=np.c_[c["x"], c["y"]])
    right = particle_stress(m)
    assert np.abs(wrong.tensor - right.tensor).max() > 0.5 * np.abs(right.tensor).max()


def test_branch_and_cell_arguments_are_checked(pair):
    m = pair[0]
    d, c = m.discs, m.contacts
    args = (d["x"], d["y"], d["radius"], np.c_[c["disc1"], c["disc2"]], c["fn"], c["fs"])
    with pytest.raises(InputError, match="cell needs branch"):
        particle_stress_from_arrays(*args, cell=m.cell_matrix)
    with pytest.raises(InputError, match="branch must be"):
        particle_stress_from_arrays(*args, branch=np.zeros((3, 2)))
    with pytest.raises(InputError, match="cell must be"):
        particle_stress_from_arrays(*args, branch=np.c_[c["lx"], c["ly"]], cell=np.zeros((2, 2)))
    # the default contact point (the middle of the overlap along the branch vector) gives the same stresses
    p = particle_stress_from_arrays(*args, branch=np.c_[c["lx"], c["ly"]], cell=m.cell_matrix)
    np.testing.assert_allclose(p.tensor, particle_stress(m).tensor, rtol=0, atol=1e-9 * np.abs(p.tensor).max())


def test_minimum_image_in_a_sheared_cell():
    h = np.array([[10.0, 4.0], [1.0, 9.0]])
    rng = np.random.default_rng(3)
    v = rng.uniform(-2.0, 2.0, (200, 2))  # shorter than half the cell's widths
    k = rng.integers(-3, 4, (200, 2))
    w = v + k @ h.T
    mx, my = minimum_image(w[:, 0], w[:, 1], h)
    np.testing.assert_allclose(np.c_[mx, my], v, atol=1e-12)


def test_force_chains_are_invariant_under_translation_and_cross_the_edge(disordered):
    a, b = disordered
    fa, fb = force_chains(a), force_chains(b)
    assert len(fa.chains) >= 3
    assert [ch.tolist() for ch in fa.chains] == [ch.tolist() for ch in fb.chains]
    np.testing.assert_array_equal(fa.links, fb.links)
    np.testing.assert_array_equal(fa.chain_id, fb.chain_id)
    # some chain link runs across the cell's edge in one of the two placements
    crossed = 0
    for m, fc in ((a, fa), (b, fb)):
        c = m.contacts
        crossed += int((fc.contact_mask(np.c_[c["disc1"], c["disc2"]]) & crossing(m)).sum())
    assert crossed >= 1
    # and the exact translated views give the same chains
    for shift in ((5.0, 3.0), (-11.7, 17.2)):
        fv = force_chains(translated_view(a, shift))
        np.testing.assert_array_equal(fv.links, fa.links)


def test_force_chains_along_centre_differences_would_differ(disordered):
    a, b = disordered
    for m in (a, b):
        d, c = m.discs, m.contacts
        ps = particle_stress(m)
        pairs = np.c_[c["disc1"], c["disc2"]]
        right = chains_from_stress(d["x"], d["y"], ps, pairs, branch=np.c_[c["lx"], c["ly"]])
        np.testing.assert_array_equal(right.links, force_chains(m).links)
    # the translated view moves links across the edge: the centre differences there point across the cell
    v = translated_view(a, (0.5 * a.cell_matrix[0, 0], 0.5 * a.cell_matrix[1, 1]))
    d, c = v.discs, v.contacts
    wrong = chains_from_stress(d["x"], d["y"], particle_stress(v), np.c_[c["disc1"], c["disc2"]])
    assert not np.array_equal(wrong.links, force_chains(a).links)


def test_fabric_of_the_periodic_lattice_is_isotropic_and_invariant(pair, disordered):
    for m in pair:  # every contact of a lattice with no boundary: normals at 0°, ±60° in equal numbers
        f = fabric_tensor(m)
        np.testing.assert_allclose(f.tensor, 0.5 * np.eye(2), atol=1e-9)
        assert f.anisotropy < 1e-8
        assert f.contacts == 3 * m.n
    for a, b in (pair, disordered):
        for kw in ({}, {"weighted": True}):
            np.testing.assert_allclose(fabric_tensor(b, **kw).tensor, fabric_tensor(a, **kw).tensor, atol=1e-9)
        fa, fb = force_anisotropy(a), force_anisotropy(b)
        assert fb.a_n == pytest.approx(fa.a_n, abs=1e-8)
        assert measure.mechanical_coordination(a) == measure.mechanical_coordination(b)
    assert measure.mechanical_coordination(pair[0]) == 6.0


def test_region_porosity_and_coordination_see_the_images(pair, sheared):
    m = pair[0]
    h = m.cell_matrix
    W, H = h[0, 0], h[1, 1]
    solid = float(np.sum(np.pi * m.discs["radius"] ** 2))
    # a rectangle that is exactly the (rectangular) cell holds every disc once, in pieces across its sides
    cell_box = Region(0.5 * W, 0.5 * H, width=W, height=H)
    assert porosity(m, cell_box) == pytest.approx(1.0 - solid / (W * H), rel=1e-12)
    assert region_coordination(m, cell_box) == 6.0
    # twice the cell each way: every disc four times
    big = Region(0.3 * W, 0.8 * H, width=2 * W, height=2 * H)
    assert porosity(m, big) == pytest.approx(1.0 - solid / (W * H), rel=1e-12)
    np.testing.assert_array_equal(big.count_inside(m.discs["x"], m.discs["y"], h), 4)
    # a circle across the cell's corner measures as the same circle moved with the assembly into the interior
    for model in (m, sheared):
        hh = model.cell_matrix
        for region, shift in ((Region(0.0, 0.0, radius=4.5), (0.5 * hh[0, 0], 0.5 * hh[1, 1])),
                              (Region(hh[0, 0], 0.5 * hh[1, 1], width=6.0, height=5.0), (-7.0, 1.0))):
            moved = Region(region.x + shift[0], region.y + shift[1], radius=region.radius, width=region.width,
                           height=region.height)
            v = translated_view(model, shift)
            assert porosity(v, moved) == pytest.approx(porosity(model, region), rel=1e-11)
            assert region_coordination(v, moved) == pytest.approx(region_coordination(model, region), rel=1e-12)
            assert 0.0 < porosity(model, region) < 0.5


def test_count_inside_without_a_cell_is_contains():
    r = Region(1.0, 1.0, radius=1.0)
    np.testing.assert_array_equal(r.count_inside([1.0, 5.0], [1.0, 1.0]), [1, 0])


@pytest.mark.parametrize("marked", ["periodic", "cell", "model"])
def test_shear_band_analysis_and_snapshot_chains_refuse_periodic_results(pair, marked):
    result = SimpleNamespace(**{"periodic": {"periodic": True}, "cell": {"cell": np.eye(2)},
                                "model": {"model": pair[0]}}[marked])
    with pytest.raises(InputError, match="periodic cell"):
        sb.check_result(result)
    with pytest.raises(InputError, match="periodic cell"):
        snapshot_force_chains(result, None)


def test_region_stress_across_the_edge_is_the_same_as_inside(disordered):
    a, b = disordered
    h = a.cell_matrix
    inside = Region(0.5 * h[0, 0], 0.5 * h[1, 1], radius=6.0)
    across = Region(0.5 * h[0, 0] + 7.3, 0.5 * h[1, 1] + 5.1, radius=6.0)  # the same discs in b, across the edge
    assert across.count_inside(b.contacts["x"], b.contacts["y"]).sum() < \
        across.count_inside(b.contacts["x"], b.contacts["y"], h).sum()
    np.testing.assert_allclose(measure.stress_tensor(b, region=across), measure.stress_tensor(a, region=inside),
                               rtol=1e-9)


def test_pair_gaps_across_the_edge(pair):
    m = pair[1]
    c = m.contacts[crossing(m)]
    gaps = measure.pair_gaps(m, np.c_[c["disc1"], c["disc2"]])
    np.testing.assert_allclose(gaps, -c["overlap"], atol=1e-9)
