"""Regression pins of the sphere engine: small scenes run a few hundred cycles and their
final states compared bit for bit with states saved in ``tests/spheres/pins/``.

The pins guard the speed work on the kernels (:mod:`balldem.spheres.contact`,
``cycle``, ``neighbours``, ``cellkernels``): a change that keeps every operation and
its order keeps every bit of these states.  A change that cannot (a different order of
summation) must regenerate the pins in its own commit and say why::

    .venv/bin/python -m tests.spheres.test_pinned_states [scene …]   # rewrites tests/spheres/pins/*.npz

The scenes, between them, take every path of the contact pass:

* ``box_lattice``: a frictional FCC lattice of two materials (per-pair tables, not the
  one-material constants) in a box of six walls, compressed by the lid, energy tracked;
* ``cell_mixed``: the deforming periodic cell under mixed control (σxx, σyy held, ε̇zz and
  ε̇xy prescribed) compacting a frictional gas, energy tracked (the cell's pair kernel);
* ``gas``: a dense frictional gas under gravity, periodic in x and y, a floor and a moving
  lid, local and Rayleigh damping: collisions, sliding, rebuilds and the spatial
  re-sorting (1 and 2 threads; energy tracked with 2);
* ``lattice_at_rest``: the benchmark's scene (periodic FCC lattice, the periodic cell at
  rest), small, 1 and 2 threads;
* ``cell_two_materials``: the deforming cell with two materials (the per-pair tables in the
  cell's kernel, the stiffness sums of a held shear stress).

Everything is compared in sphere-number order, so a pin also holds across re-sortings
that keep the order of every sum.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from balldem.spheres import Model
from balldem.spheres.arrays import fcc_lattice
from tests.spheres.scenes import gas

PINS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "pins")


def _box_lattice(threads):
    x, y, z, box = fcc_lattice(5, 5, 5, 1.0001)
    lx, ly, lz = box
    m = Model(lx + 0.4, ly + 0.4, lz + 0.4, threads=threads)
    m.PARALLEL_MIN_SPHERES = 0
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1.5e6, shear_stiffness=1.2e6, friction=0.3)
    m.set_type(2, radius=0.5, density=1.2, normal_stiffness=1.0e6, shear_stiffness=0.8e6, friction=0.5)
    types = np.where((np.arange(x.size) % 3) == 0, 2, 1)
    x, y, z = x + 0.35, y + 0.35, z + 0.35
    for t in (1, 2):
        s = types == t
        m.create_spheres(x[s], y[s], z[s], t)
    for name, p, nrm in (("x0", (0, 0, 0), (1, 0, 0)), ("x1", (lx + 0.4, 0, 0), (-1, 0, 0)),
                         ("y0", (0, 0, 0), (0, 1, 0)), ("y1", (0, ly + 0.4, 0), (0, -1, 0)),
                         ("floor", (0, 0, 0), (0, 0, 1))):
        m.define_wall(name, p, nrm)
    top = float(z.max()) + 0.5 + 0.01
    m.define_wall("lid", (0, 0, top), (0, 0, -1), velocity=(0, 0, -1.0))
    m.set_gravity(gz=-1.0)
    m.set_rayleigh(beta=1e-4)
    m.set_local_damping(0.7)
    rng = np.random.default_rng(3)
    m.set_velocities(velocity=1e-2 * rng.standard_normal((m.n, 3)), spin=1e-2 * rng.standard_normal((m.n, 3)))
    m.track_energy = True
    return m, 600


def _cell_mixed(threads):
    m = gas(n=300, box=8.0, friction=0.3, seed=4, threads=threads, speed=0.2)
    m.PARALLEL_MIN_SPHERES = 0
    m.fraction = 0.1
    m.set_local_damping(0.3)
    m.track_energy = True
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0},
                       strain_rate={"zz": -1e-5 / m.timestep, "xy": 1e-6 / m.timestep})
    return m, 1500


def _cell_two_materials(threads):
    g = gas(n=300, box=8.0, friction=0.3, seed=4, threads=threads, speed=0.2)
    sp = g.spheres
    m = Model(8.0, 8.0, 8.0, periodic=True, threads=threads)
    m.PARALLEL_MIN_SPHERES = 0
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e5, shear_stiffness=8e4, friction=0.3)
    m.set_type(2, radius=0.45, density=1.3, normal_stiffness=7e4, shear_stiffness=5e4, friction=0.45)
    two = (np.arange(sp.size) % 3) == 0
    order = np.concatenate([np.nonzero(~two)[0], np.nonzero(two)[0]])
    m.create_spheres(sp["x"][~two], sp["y"][~two], sp["z"][~two], 1)
    m.create_spheres(sp["x"][two], sp["y"][two], sp["z"][two], 2)
    m.set_velocities(velocity=np.stack([sp[a][order] for a in ("vx", "vy", "vz")], axis=1),
                     spin=np.stack([sp[a][order] for a in ("wx", "wy", "wz")], axis=1))
    m.fraction = 0.1
    m.set_local_damping(0.3)
    m.track_energy = True
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0, "xz": 0.0},
                       strain_rate={"zz": -2e-4 / m.timestep, "xy": 1e-5 / m.timestep})
    return m, 1500


def _gas(threads):
    m = gas(n=1500, box=15.0, friction=0.4, periodic=(True, True, False), threads=threads, seed=11)
    m.PARALLEL_MIN_SPHERES = 0
    m.define_wall("floor", (0, 0, 0), (0, 0, 1))
    m.define_wall("lid", (0, 0, 15.0), (0, 0, -1), velocity=(0, 0, -0.5))
    m.set_gravity(gz=-2.0)
    m.set_rayleigh(beta=1e-4)
    m.set_local_damping(0.05)
    m.track_energy = threads == 2
    return m, 400


def _lattice_at_rest(threads):
    x, y, z, box = fcc_lattice(7, 7, 7, 0.999)
    m = Model(*box, periodic=True, threads=threads)
    m.PARALLEL_MIN_SPHERES = 0
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1.5e6, shear_stiffness=1.5e6, friction=0.3)
    m.create_spheres(x, y, z, 1)
    m.set_damping(0.5, 0.5, 0, 1)
    m.fraction = 0.1
    rng = np.random.default_rng(1)
    m.set_velocities(velocity=0.5 * rng.standard_normal((m.n, 3)))
    return m, 300


SCENES = {"box_lattice": _box_lattice, "cell_mixed": _cell_mixed, "gas": _gas, "lattice_at_rest": _lattice_at_rest,
          "cell_two_materials": _cell_two_materials}
CASES = [("box_lattice", 1), ("box_lattice", 2), ("cell_mixed", 1), ("cell_mixed", 2), ("gas", 1), ("gas", 2),
         ("lattice_at_rest", 1), ("lattice_at_rest", 2), ("cell_two_materials", 1), ("cell_two_materials", 2)]

SPHERE_FIELDS = ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz", "mx", "my", "mz")
CONTACT_FIELDS = ("sphere1", "sphere2", "fn", "fsx", "fsy", "fsz")


def run_state(scene, threads):
    """The scene run its cycles; the state to pin (arrays by name)."""
    m, cycles = SCENES[scene](threads)
    m.cycle(cycles)
    out = {"cycles": np.array(m.cycles), "rebuilds": np.array(m.rebuilds)}
    sp = m.spheres
    for name in SPHERE_FIELDS:
        out["s_" + name] = sp[name]
    c = m.contacts
    for name in CONTACT_FIELDS:
        out["c_" + name] = c[name]
    wc = m.wall_contacts
    for name in ("sphere", "fn", "fsx", "fsy", "fsz"):
        out["w_" + name] = wc[name]
    out["walls"] = np.array(m.walls_table.data)
    out["energy"] = np.array(m.energy_accumulators)
    if m.cell.active:
        out["cell_h"] = np.array(m.cell_matrix)
    return out


def _path(scene, threads):
    return os.path.join(PINS, f"{scene}_{threads}thr.npz")


@pytest.mark.parametrize("scene,threads", CASES)
def test_state_is_bit_identical_to_its_pin(scene, threads):
    pin = np.load(_path(scene, threads))
    now = run_state(scene, threads)
    assert sorted(pin.files) == sorted(now), "the pinned quantities changed"
    assert int(now["rebuilds"]) >= 1
    for name in pin.files:
        a, b = pin[name], now[name]
        assert a.shape == b.shape, name
        # bit for bit (NaN-free states; array_equal on the raw bytes also tells -0.0 from 0.0)
        assert a.tobytes() == b.tobytes(), f"{scene}, {threads} thread(s): {name} differs " \
            f"(largest difference {np.max(np.abs(a.astype(float) - b.astype(float))) if a.size else 0:.3g})"


def write_pins(scenes=None):
    os.makedirs(PINS, exist_ok=True)
    for scene, threads in CASES:
        if scenes and scene not in scenes:
            continue
        state = run_state(scene, threads)
        np.savez_compressed(_path(scene, threads), **state)
        print(f"{scene} {threads} thr: {state['s_x'].size} spheres, {state['c_fn'].size} contacts, "
              f"{state['w_fn'].size} wall contacts, {int(state['rebuilds'])} rebuilds")


if __name__ == "__main__":
    import sys

    write_pins(sys.argv[1:])  # the scenes named, or all
