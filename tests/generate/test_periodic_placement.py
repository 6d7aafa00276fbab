"""Random placement through the images of a periodic cell (issue 12, point 4): no
overlap by the minimum image (brute force over the 3 × 3 images), discs crossing
the cell's sides, the solid fraction over det h reached, any cell shape, the same
seed the same discs bit for bit, and the model's own contact detection seeing no
overlap."""

import math

import numpy as np
import pytest

import balldem
from balldem.errors import InputError
from balldem.generate import UniformArea, UniformRadius, check_no_overlap, random_placement

SHEARED = np.array([[20.0, 6.0], [1.5, 18.0]])  # columns the cell vectors: a parallelogram
DIST = UniformArea(0.3, 0.6)


def fractional(h, x, y):
    return np.linalg.solve(h, np.vstack([x, y]))


def brute_min_image_gap(h, x, y, r, new=None):
    """The smallest gap over every pair and every image k ∈ {−1, 0, 1}² (no grid);
    with ``new`` (a mask) over the pairs with at least one disc of it."""
    s = fractional(h, x, y)
    keep = np.ones((x.size, x.size), bool) if new is None else (new[:, None] | new[None, :])
    best = np.inf
    for k1 in (-1, 0, 1):
        for k2 in (-1, 0, 1):
            d = s[:, None, :] + np.array([k1, k2], float)[:, None, None] - s[:, :, None]
            dx = h[0, 0] * d[0] + h[0, 1] * d[1]
            dy = h[1, 0] * d[0] + h[1, 1] * d[1]
            g = np.hypot(dx, dy) - r[:, None] - r[None, :]
            if k1 == 0 and k2 == 0:
                np.fill_diagonal(g, np.inf)
            g[~keep] = np.inf
            best = min(best, float(g.min()))
    return best


@pytest.fixture(scope="module")
def sheared():
    return random_placement(SHEARED, DIST, solid_fraction=0.5, seed=3)


def test_no_overlap_through_the_images_of_a_sheared_cell(sheared):
    p = sheared
    assert p.complete and p.cell is not None and p.n > 250
    gap = brute_min_image_gap(SHEARED, p.x, p.y, p.r)
    assert gap >= 0.0
    assert check_no_overlap(p.x, p.y, p.r, cell=SHEARED)[0] == pytest.approx(gap, abs=1e-12)
    # the plain (non-periodic) gap is larger: the images are what the placement avoided
    assert check_no_overlap(p.x, p.y, p.r)[0] >= gap
    s = fractional(SHEARED, p.x, p.y)
    assert (s >= -1e-12).all() and (s < 1 + 1e-12).all()  # centres in the parallelogram


def test_discs_cross_the_sides_and_fill_the_cell(sheared):
    p = sheared
    s = fractional(SHEARED, p.x, p.y)
    # widths between the cell's sides, along s1 and s2
    det = abs(np.linalg.det(SHEARED))
    w1, w2 = det / np.hypot(*SHEARED[:, 1]), det / np.hypot(*SHEARED[:, 0])
    crossing = (s[0] * w1 < p.r) | ((1 - s[0]) * w1 < p.r) | (s[1] * w2 < p.r) | ((1 - s[1]) * w2 < p.r)
    assert crossing.sum() > 10  # no margin along the sides
    assert p.area == pytest.approx(det)
    assert 0.5 <= p.solid_fraction < 0.5 + math.pi * 0.36 / det  # stops at the first disc over the target
    # uniform over the cell: as many centres in each half of it, in both directions
    for k in (0, 1):
        lo = (s[k] < 0.5).sum()
        assert abs(lo - p.n / 2) < 4 * math.sqrt(p.n / 4)


def test_same_seed_same_discs_bit_for_bit(sheared):
    again = random_placement(SHEARED, DIST, solid_fraction=0.5, seed=3)
    for f in ("x", "y", "r"):
        assert getattr(again, f).tobytes() == getattr(sheared, f).tobytes()
    other = random_placement(SHEARED, DIST, solid_fraction=0.5, seed=4)
    assert not np.array_equal(other.x[:10], sheared.x[:10])


def periodic_model(w=20.0, h=16.0):
    m = balldem.Model(w, h, periodic=True, threads=1)
    m.set_type(1, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6, friction=0.3)
    m.set_type(2, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6, friction=0.3)
    m.fraction = 0.2
    return m


def test_in_a_periodic_model_the_cell_is_filled_through_its_sides():
    m = periodic_model()
    p = random_placement(m, DIST, solid_fraction=0.55, seed=11, type=1)
    assert p.cell is not None and np.array_equal(p.cell, np.diag([20.0, 16.0]))
    d = m.discs
    assert np.array_equal(d["x"], p.x) and np.array_equal(d["radius"], p.r)
    assert ((d["x"] - d["radius"] < 0) | (d["x"] + d["radius"] > 20.0)).sum() > 5
    assert ((d["y"] - d["radius"] < 0) | (d["y"] + d["radius"] > 16.0)).sum() > 5
    assert brute_min_image_gap(m.cell_matrix, d["x"], d["y"], d["radius"]) >= 0.0
    assert abs(p.solid_fraction - math.pi * np.sum(p.r ** 2) / 320.0) < 1e-15
    # the model's own periodic contact detection (cell2d) finds no overlap: no force after a cycle
    m.cycle(1)
    c = m.contacts
    assert (c["fn"] == 0).all() and (c["overlap"] <= 0).all()


def test_a_second_placement_avoids_the_images_of_the_first_in_a_deformed_cell():
    m = periodic_model(16.0, 16.0)
    random_placement(m, UniformRadius(0.5, 0.8), solid_fraction=0.3, seed=1, type=1)
    m.set_cell_control(strain_rate={"xx": 2.0, "yy": 1.0, "xy": 1.0})  # shrink and shear the cell
    m.cycle(400)
    m.set_cell_control()
    h = m.cell_matrix
    assert abs(h[0, 1]) > 0.05 and h[0, 0] < 15.9
    n0 = m.n
    p = random_placement(m, UniformRadius(0.2, 0.3), solid_fraction=0.1, seed=2, type=2)
    assert p.complete and np.array_equal(p.cell, h) and m.n == n0 + p.n
    d = m.discs
    new = np.arange(m.n) >= n0
    assert brute_min_image_gap(h, d["x"], d["y"], d["radius"], new) >= 0.0  # nothing new overlaps anything
    assert check_no_overlap(d["x"][n0:], d["y"][n0:], d["radius"][n0:], cell=h)[0] >= 0.0


def test_a_box_in_a_periodic_model_lies_in_the_cell_and_avoids_the_images():
    m = periodic_model()
    m.set_type(3, radius=1.0, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6)
    m.create_discs([0.5, 19.5], [8.0, 0.5], 3)  # both cross a side: their images reach into the box below
    p = random_placement(m, UniformRadius(0.3, 0.4), solid_fraction=0.5, seed=5, type=1, box=(0.0, 0.0, 20.0, 16.0))
    assert p.cell is None
    d = m.discs
    assert ((d["x"][2:] - d["radius"][2:] >= 0) & (d["x"][2:] + d["radius"][2:] <= 20)).all()
    assert brute_min_image_gap(m.cell_matrix, d["x"], d["y"], d["radius"]) >= 0.0
    with pytest.raises(InputError) as err:
        random_placement(m, DIST, n=3, type=2, box=(10.0, 10.0, 21.0, 15.0))
    assert err.value.argument == "box"


def test_bad_cells_are_named():
    with pytest.raises(InputError) as err:
        random_placement(np.array([[1.0, 2.0], [0.5, 1.0]]), DIST, n=3)  # no area
    assert err.value.argument == "target"
    with pytest.raises(InputError) as err:
        random_placement(np.diag([1.0, 10.0]), DIST, n=3)  # narrower than a disc
    assert err.value.argument == "distribution"
    with pytest.raises(InputError) as err:
        check_no_overlap([1.0, 2.0], [1.0, 1.0], [0.4, 0.4], cell=np.zeros((2, 2)))
    assert err.value.argument == "cell"
