"""Bit-identical reruns (for the same ``threads``), exact restarts from a checkpoint, and
the spatial re-sorting changing nothing but the order of summation."""

import numpy as np
import pytest

from balldem.errors import RestartError
from balldem.spheres import Model
from tests.spheres.scenes import gas


def _scene(threads, n=1500):
    """A dense frictional gas under gravity in a box with a floor and a moving lid:
    contacts, sliding, walls, rebuilds and the re-sorting (n ≥ 1000) all take part."""
    m = gas(n=n, box=15.0, friction=0.4, periodic=(True, True, False), threads=threads, seed=11)
    m.PARALLEL_MIN_SPHERES = 0  # run the threads asked for
    m.define_wall("floor", (0, 0, 0), (0, 0, 1))
    m.define_wall("lid", (0, 0, 15.0), (0, 0, -1), velocity=(0, 0, -0.5))
    m.set_gravity(gz=-2.0)
    m.set_rayleigh(beta=1e-4)
    m.set_local_damping(0.05)
    return m


def _same(a, b):
    assert a.cycles == b.cycles
    sa, sb = a.spheres, b.spheres
    for name in sa.dtype.names:
        assert np.array_equal(sa[name], sb[name]), name
    ca, cb = a.contacts, b.contacts
    assert len(ca) == len(cb)
    for name in ca.dtype.names:
        assert np.array_equal(ca[name], cb[name]), name
    assert np.array_equal(a.walls_table.data, b.walls_table.data)


@pytest.mark.parametrize("threads", [1, 2])
def test_two_runs_are_bit_identical(threads):
    a, b = _scene(threads), _scene(threads)
    a.cycle(400)
    b.cycle(400)
    assert a.rebuilds > 2 and a.contact_count()[0] > 20 and a.contact_count()[1] > 0
    _same(a, b)


def test_restart_continues_bit_identically(tmp_path):
    a = _scene(2)
    a.track_energy = True
    a.cycle(400)
    b = _scene(2)
    b.track_energy = True
    b.cycle(200)
    b.save(tmp_path / "run.npz")
    c = Model.load(tmp_path / "run.npz")
    c.PARALLEL_MIN_SPHERES = 0
    c.cycle(200)
    assert a.rebuilds > 2 and c.rebuilds == a.rebuilds
    _same(a, c)
    assert np.array_equal(a.energy_accumulators, c.energy_accumulators)
    assert c.time == a.time


def test_resorting_changes_only_the_order_of_summation():
    a = _scene(1)
    b = _scene(1)
    b._stepper.REORDER_MIN_SPHERES = 10 ** 9  # never re-sorted
    a.cycle(300)
    b.cycle(300)
    assert not np.array_equal(a.state.order[:a.n], np.arange(a.n))  # a was re-sorted
    sa, sb = a.spheres, b.spheres
    for name in ("x", "y", "z", "vx", "wz"):
        assert np.allclose(sa[name], sb[name], rtol=0, atol=1e-8), name
    assert a.contact_count() == b.contact_count()


def test_a_damaged_checkpoint_is_refused_naming_the_file(tmp_path):
    p = tmp_path / "bad.npz"
    p.write_bytes(b"not a checkpoint")
    with pytest.raises(RestartError, match="bad.npz"):
        Model.load(p)
    with pytest.raises(RestartError, match="no such restart file"):
        Model.load(tmp_path / "missing.npz")
