"""Walls that move, change and go (issue 11): alter_wall with geometry, delete_wall."""

import math

import numpy as np
import pytest

from balldem import Model, measure
from balldem.errors import InputError

G = -10.0


def resting(extra_wall=True):
    m = Model(40, 40, threads=1)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6, friction=0.5)
    m.set_type(2, normal_stiffness=1e6, shear_stiffness=1e6, friction=0.5)
    if extra_wall:
        m.define_wall("FAR", 5, 35, 0, 2, 2, type=2)  # never near a disc
    m.define_wall("FLOOR", 20, 10, 0, 10, 10, type=2)
    m.create_discs([18.0, 22.0], [11.0, 11.0], 1)
    m.gravity = (0.0, G)
    m.set_local_damping(0.7)
    m.cycle(3000)
    return m


def test_delete_a_wall_the_discs_do_not_touch_changes_nothing():
    a, b = resting(True), resting(False)
    a.delete_wall("far")
    a.cycle(500)
    b.cycle(500)
    assert list(a.walls["name"]) == ["FLOOR"]
    np.testing.assert_array_equal(a.discs["y"], b.discs["y"])
    np.testing.assert_array_equal(a.wall_contacts["fn"], b.wall_contacts["fn"])


def test_delete_the_floor_and_the_discs_fall_freely():
    m = resting(False)
    m.set_local_damping(0.0)
    m.zero_velocities()
    y0 = m.discs["y"].copy()
    m.delete_wall("FLOOR")
    assert len(m.walls) == 0 and len(m.wall_contacts) == 0
    n = 200
    m.cycle(n)
    t = n * m.timestep
    # the contact force is gone at once: free fall from rest, y = y0 + g t²/2 (central differences: exact
    # for constant acceleration up to the half-step start, O(Δt))
    np.testing.assert_allclose(m.discs["y"] - y0, 0.5 * G * t * t, rtol=2 / n)


def test_alter_wall_moves_rotates_and_resizes():
    m = resting(False)
    m.alter_wall("FLOOR", yc=9.5, angle=10.0, h1=12, h2=8, vx=0.5, spin=3.0)
    w = m.walls[0]
    assert (w["yc"], w["angle_deg"], w["h1"], w["h2"], w["vx"]) == pytest.approx((9.5, 10.0, 12, 8, 0.5))
    assert w["spin_deg"] == pytest.approx(3.0)
    assert w["x2"] == pytest.approx(20 + 8 * math.cos(math.radians(10)))
    m.cycle(10)  # the lists were rebuilt for the new geometry
    assert measure.contact_count(m)[1] == 0  # moved down by 0.5: the discs lost contact


def test_alter_wall_is_all_or_nothing():
    m = resting(False)
    before = m.walls.copy()
    with pytest.raises(InputError, match="h1"):
        m.alter_wall("FLOOR", xc=3.0, h1=-1)
    with pytest.raises(InputError, match="zero length"):
        m.alter_wall("FLOOR", yc=1.0, h1=0, h2=0)
    with pytest.raises(InputError, match="type"):
        m.alter_wall("FLOOR", vx=1.0, type=0)
    assert m.walls.tobytes() == before.tobytes()


def test_delete_wall_refusals():
    m = resting(False)
    with pytest.raises(InputError, match="no wall named 'NONE'"):
        m.delete_wall("NONE")
    m.start_history()
    with pytest.raises(InputError, match="stop_history"):
        m.delete_wall("FLOOR")
