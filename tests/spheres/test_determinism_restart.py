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


def test_the_outputs_after_a_call_are_its_last_cycles_however_the_cycles_are_split():
    # the pairs' normal forces and the spheres' force sums are written on a call's last cycle only
    # (spheres/cycle.py): one call of 300 cycles and 300 calls of one cycle must read the same
    a, b = _scene(1), _scene(1)
    a.cycle(300)
    for _ in range(300):
        b.cycle(1)
    assert a.rebuilds > 2 and a.contact_count()[0] > 20
    assert np.any(a.spheres["fx"] != 0.0) and np.any(a.contacts["fn"] > 0.0)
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


# ----------------------------------------------------------------- the deforming periodic cell
def _cell_scene(threads, track):
    """A frictional gas compacted by the periodic cell under mixed control: σxx, σyy and σxz
    held, ε̇zz and ε̇xy prescribed (the controller's steps, its stiffness sums, the integral
    terms and rebuilds all take part)."""
    m = gas(n=300, box=8.0, friction=0.3, seed=4, threads=threads, speed=0.2)
    m.PARALLEL_MIN_SPHERES = 0
    m.fraction = 0.1
    m.set_local_damping(0.3)
    m.track_energy = track
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0, "xz": 0.0},
                       strain_rate={"zz": 1e-5 / m.timestep, "xy": 1e-6 / m.timestep})
    return m


def _same_cell(a, b):
    _same(a, b)
    for name in ("h", "h0", "h_ref", "vel", "status", "shift"):
        assert np.array_equal(getattr(a.cell, name), getattr(b.cell, name)), name
    assert np.array_equal(a.contacts_state.img, b.contacts_state.img)
    assert np.array_equal(a.energy_accumulators, b.energy_accumulators)


@pytest.mark.parametrize("threads,track", [(1, True), (1, False), (2, True), (2, False)])
def test_the_cell_split_into_calls_and_restarted_continues_bit_for_bit(tmp_path, threads, track):
    """The controller acts every CONTROL_EVERY steps and sums its stiffnesses every
    STIFFNESS_EVERY, counted from the model's first step: calls of lengths that are no
    multiple of either (the control steps fall inside calls, at their starts and ends),
    and a checkpoint written at cycle 1501, continue as one uninterrupted run."""
    whole = _cell_scene(threads, track)
    whole.cycle(3000)
    split = _cell_scene(threads, track)
    for k in (1, 2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97):
        split.cycle(k)
    split.cycle(3000 - split.cycles)
    half = _cell_scene(threads, track)
    half.cycle(1501)
    half.save(tmp_path / "cell.npz")
    resumed = Model.load(tmp_path / "cell.npz")
    resumed.PARALLEL_MIN_SPHERES = 0
    resumed.cycle(499)
    resumed.cycle(1000)
    assert whole.rebuilds > 2 and np.any(whole.cell.integral_rates() != 0.0)
    if not track:
        assert whole.cell.work_estimate != 0.0
    for other in (split, resumed):
        _same_cell(whole, other)


def test_a_cell_checkpoint_without_the_integral_terms_loads_with_them_at_zero(tmp_path):
    """Checkpoints written before the integral terms (a status vector of 16) load, the
    terms starting at 0 as after a new control, the rest of the status kept."""
    import json

    from balldem.spheres.cellkernels import C_I0, NSTATUS, NSTATUS_V1

    m = _cell_scene(1, False)
    m.cycle(400)
    m.save(tmp_path / "new.npz")
    with np.load(tmp_path / "new.npz") as z:
        files = {k: z[k] for k in z.files}
    files["a_cell_status"] = files["a_cell_status"][:NSTATUS_V1]
    header = json.loads(files["header"].tobytes().decode())
    del header["model"]["cell"]["integral_gain"]
    del header["model"]["cell"]["integral"]
    files["header"] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    np.savez(tmp_path / "old.npz", **files)
    old = Model.load(tmp_path / "old.npz")
    assert old.cell.status.shape == (NSTATUS,)
    np.testing.assert_array_equal(old.cell.status[:NSTATUS_V1], m.cell.status[:NSTATUS_V1])
    assert not old.cell.status[C_I0:].any() and old.cell.integral_gain == m.cell.integral_gain
    assert m.cell.integral == "driven" and old.cell.integral == "always"  # as such files were written
    assert Model.load(tmp_path / "new.npz").cell.integral == "driven"
    old.cycle(100)  # and runs
