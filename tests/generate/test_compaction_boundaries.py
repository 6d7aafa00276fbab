"""Compaction by the boundary (issue 12, point 4): between servo walls to a target
mean stress, by walls moving affinely to a target solid fraction, and in the
periodic cell by its stress control or its strain rates; friction low during the
compaction and restored after; the boundary left at rest; errors named before
anything changes."""

import math

import numpy as np
import pytest

import balldem
from balldem import measure
from balldem.errors import InputError
from balldem.generate import (CellCompression, MeanStressTarget, SolidFractionTarget, UniformArea, WallCompression,
                              box_walls, compact, compress, random_placement, solid_fraction)

BOX = (3.0, 3.0, 27.0, 27.0)


def in_a_box(seed=3, friction=0.5):
    m = balldem.Model(30.0, 30.0, threads=1)
    m.set_type(1, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6, friction=friction)
    m.set_type(2, normal_stiffness=1e6, shear_stiffness=1e6, friction=0.0)
    random_placement(m, UniformArea(0.3, 0.6), solid_fraction=0.45, seed=seed, type=1, box=BOX)
    box_walls(m, *BOX, type=2)
    m.fraction = 0.2
    return m


def in_a_cell(seed=3, friction=0.5):
    m = balldem.Model(20.0, 20.0, periodic=True, threads=1)
    m.set_type(1, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6, friction=friction)
    random_placement(m, UniformArea(0.3, 0.6), solid_fraction=0.45, seed=seed, type=1)
    m.fraction = 0.2
    return m


def box_area(m):
    w = {str(n).strip(): row for n, row in zip(m.walls["name"], m.walls)}
    return (w["RIGHT"]["xc"] - w["LEFT"]["xc"]) * (w["TOP"]["yc"] - w["BOTTOM"]["yc"])


@pytest.fixture(scope="module")
def walls_to_stress():
    m = in_a_box()
    m.r0 = m.discs["radius"].copy()
    return m, compress(m, target_stress=1000.0, compaction_friction=0.0, relax_cycles=50, settle_cycles=5000)


def test_servo_walls_reach_the_stress_with_friction_restored(walls_to_stress):
    m, res = walls_to_stress
    assert res.reached, res.message
    area = box_area(m)
    p = 0.5 * np.trace(measure.stress_tensor(m, area=area))
    assert abs(p - 1000.0) <= 0.02 * 1000.0 and res.mean_stress == pytest.approx(p, rel=1e-12)
    assert res.solid_fraction == pytest.approx(solid_fraction(m, area), rel=1e-12)
    assert 0.80 < res.solid_fraction < 0.86  # frictionless compaction: near random close packing
    assert res.factor == 1.0 and np.array_equal(m.discs["radius"], m.r0)  # the radii are not changed
    assert m.types.get(1).friction == 0.5 and m.types.get(2).friction == 0.0 and m.local_damping == 0.0
    # the walls are at rest, the servo released (hold=False)
    assert not m.servo.active and not m.walls["vx"].any() and not m.walls["vy"].any()


def test_low_friction_during_compaction_gives_a_denser_state(walls_to_stress):
    _, lubricated = walls_to_stress
    m = in_a_box()
    frictional = compress(m, target_stress=1000.0, relax_cycles=50, settle_cycles=5000)
    assert frictional.reached, frictional.message
    assert frictional.solid_fraction < lubricated.solid_fraction - 0.01


def test_walls_reach_a_solid_fraction_affinely():
    m = in_a_box()
    w0 = m.walls.copy()
    res = compact(m, SolidFractionTarget(0.75), WallCompression(), relax_cycles=50, compaction_friction=0.0)
    assert res.reached, res.message
    area = box_area(m)
    assert abs(math.pi * np.sum(m.discs["radius"] ** 2) / area - 0.75) <= 1e-4
    w = m.walls
    # both sides shrank by the same factor, about the box's centre
    f = (w["xc"][1] - w["xc"][3]) / (w0["xc"][1] - w0["xc"][3])
    assert (w["yc"][2] - w["yc"][0]) / (w0["yc"][2] - w0["yc"][0]) == pytest.approx(f, rel=1e-9)
    assert 0.5 * (w["xc"][1] + w["xc"][3]) == pytest.approx(15.0, abs=1e-9)
    assert f == pytest.approx(math.sqrt(0.45 / 0.75), rel=2e-3)
    assert not w["vx"].any() and not w["vy"].any()
    assert m.types.get(1).friction == 0.5


def test_servo_hold_keeps_the_stress_on():
    m = in_a_box(seed=4)
    res = compact(m, MeanStressTarget(500.0), WallCompression(hold=True), relax_cycles=50, settle_cycles=5000)
    assert res.reached and m.servo.active
    assert all(abs(s - 500.0) < 0.02 * 500.0 for s in m.servo_stress().values())


@pytest.fixture(scope="module")
def cell_to_stress():
    m = in_a_cell()
    return m, compress(m, target_stress=1000.0, compaction_friction=0.0, relax_cycles=50, settle_cycles=5000)


def test_the_cell_reaches_the_stress_with_friction_restored(cell_to_stress):
    m, res = cell_to_stress
    assert res.reached, res.message
    s = measure.stress_tensor(m)  # over the cell's area det h
    assert abs(0.5 * np.trace(s) - 1000.0) <= 0.02 * 1000.0
    assert abs(s[0, 0] - s[1, 1]) < 0.02 * 1000.0  # isotropic
    assert res.solid_fraction == pytest.approx(math.pi * np.sum(m.discs["radius"] ** 2) / m.cell.area, rel=1e-12)
    assert 0.82 < res.solid_fraction < 0.87  # no walls: denser than in the box of walls
    assert m.types.get(1).friction == 0.5
    assert m.cell.control()["stress"] == {} and not any(m.cell.control()["strain_rate"].values())


def test_the_cell_is_denser_than_the_box_of_walls(cell_to_stress, walls_to_stress):
    assert cell_to_stress[1].solid_fraction > walls_to_stress[1].solid_fraction


def test_the_cell_reaches_a_solid_fraction_isotropically_and_deterministically():
    def run():
        m = in_a_cell()
        rows = []
        res = compress(m, target_solid_fraction=0.75, compaction_friction=0.1, relax_cycles=50, progress=rows.append)
        return m, res, rows

    m, res, rows = run()
    assert res.reached, res.message
    h = m.cell_matrix
    assert abs(math.pi * np.sum(m.discs["radius"] ** 2) / abs(np.linalg.det(h)) - 0.75) <= 1e-4
    assert h[0, 0] == pytest.approx(h[1, 1], rel=1e-12) and h[0, 1] == 0.0 and h[1, 0] == 0.0
    assert h[0, 0] == pytest.approx(20.0 * math.sqrt(0.45 / 0.75), rel=2e-3)
    assert rows and {r["phase"] for r in rows} <= {"compaction", "friction restored"}
    assert not any(m.cell.control()["strain_rate"].values())
    m2, res2, _ = run()
    assert m2.discs.tobytes() == m.discs.tobytes() and res2.cycles == res.cycles


@pytest.mark.parametrize("make, call, argument", [
    (in_a_box, lambda m: compact(m, MeanStressTarget(100.0), CellCompression()), "method"),
    (in_a_cell, lambda m: compact(m, MeanStressTarget(100.0), WallCompression()), "method"),
    (in_a_cell, lambda m: compress(m, target_stress=100.0, walls=("A", "B", "C", "D")), "walls"),
    (in_a_box, lambda m: compress(m, target_stress=100.0, walls=("LEFT", "RIGHT", "BOTTOM", "NONE")), "walls"),
    (in_a_box, lambda m: compress(m, target_stress=100.0, gain=1.5), "gain"),
    (in_a_box, lambda m: compress(m, target_solid_fraction=0.7, max_strain=0.5), "max_strain"),
    (in_a_box, lambda m: compress(m), "target_solid_fraction"),
    (in_a_box, lambda m: compress(m, target_stress=100.0, compaction_friction=-1.0), "compaction_friction"),
])
def test_bad_input_is_named_and_changes_nothing(make, call, argument):
    m = make(seed=1)
    before, walls = m.discs.tobytes(), m.walls.tobytes()
    with pytest.raises(InputError) as err:
        call(m)
    assert err.value.argument == argument
    assert m.discs.tobytes() == before and m.walls.tobytes() == walls
    assert m.types.get(1).friction == 0.5 and m.local_damping == 0.0 and not m.servo.active
