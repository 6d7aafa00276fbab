"""The deforming periodic cell of the sphere engine (issue 13, point 1): images through
any cell shape, the mixed control of the six components, the cell's work in the energy
balance, translation invariance, exact reruns and restarts, bad input named."""

import numpy as np
import pytest

from balldem.errors import InputError
from balldem.spheres import Model, measure
from balldem.spheres import layout as L
from balldem.spheres.arrays import fcc_lattice
from tests.spheres.scenes import gas

R = 0.5
KN = 1.5e6


def lattice(cells=3, spacing=0.999, friction=0.3, shift=(0.0, 0.0, 0.0), threads=1):
    """A face-centred cubic lattice filling the periodic cell, slightly overlapping."""
    x, y, z, box = fcc_lattice(cells, cells, cells, spacing)
    m = Model(*box, periodic=True, threads=threads)
    m.set_type(1, radius=R, density=1.0, normal_stiffness=KN, shear_stiffness=KN, friction=friction)
    m.create_spheres(np.mod(x + shift[0], box[0]), np.mod(y + shift[1], box[1]), np.mod(z + shift[2], box[2]), 1)
    m.fraction = 0.1  # the default: at 0.2 the rotational mode of a dense lattice (ω dt ≈ 1.8) is near the limit
    return m


def dense_gas(threads=1, friction=0.3, n=300, seed=4):
    """A random gas at a solid fraction of about 0.3 (no overlaps), to be compacted by the cell."""
    m = gas(n=n, box=8.0, friction=friction, seed=seed, threads=threads, speed=0.2)
    m.fraction = 0.1  # the default: at 0.2 the rotational mode of a dense lattice (ω dt ≈ 1.8) is near the limit
    m.set_local_damping(0.3)
    return m


def test_every_sphere_of_the_lattice_has_twelve_contacts_across_the_faces():
    m = lattice()
    m.cycle(1)
    assert m.contact_count() == (6 * m.n, 0)
    c = m.contacts
    assert np.allclose(np.sqrt(c["dx"] ** 2 + c["dy"] ** 2 + c["dz"] ** 2), 0.999, rtol=1e-12)


def test_isotropic_consolidation_reaches_the_target_and_says_so():
    m = lattice(friction=0.3)
    m.set_local_damping(0.7)
    m.set_cell_control(stress={"xx": 2000.0, "yy": 2000.0, "zz": 2000.0}, tolerance=1e-3, window=100)
    assert not m.cell_reached
    m.cycle(2000)
    assert m.cell_reached
    s = measure.stress_tensor(m)
    np.testing.assert_allclose(np.diag(s), 2000.0, rtol=2e-3)
    np.testing.assert_allclose(m.cell.measured_stress(), s, rtol=1e-3, atol=1e-6 * 2000)
    # the cubic lattice deforms affinely and isotropically; its contact forces give the stress:
    # σ = (N/V)·6·f·D/2 for 12 contacts of force f and branch D (thesis 4.13 for the lattice)
    st = m.cell_strain()
    assert st["xx"] == pytest.approx(st["yy"], rel=1e-6) and st["xx"] == pytest.approx(st["zz"], rel=1e-6)
    c = m.contacts
    D = np.sqrt(c["dx"] ** 2 + c["dy"] ** 2 + c["dz"] ** 2)
    lattice_sum = m.n * 6 * np.mean(c["fn"] * D) / 3.0 / m.volume
    assert np.trace(s) / 3 == pytest.approx(lattice_sum, rel=1e-9)


def test_a_random_gas_is_compacted_to_a_held_stress_in_all_six_components():
    m = dense_gas()
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0, "zz": 100.0, "xy": 0.0, "xz": 0.0, "yz": 0.0})
    for _ in range(30):
        m.cycle(2000)
        if m.cell_reached:
            break
    assert m.cell_reached
    s = measure.stress_tensor(m)
    np.testing.assert_allclose(0.5 * (s + s.T), 100.0 * np.eye(3), atol=0.3)
    assert m.contact_count()[0] > 1.5 * m.n


def test_cell_work_closes_the_energy_balance_under_mixed_control():
    """The lattice compressed along z at a prescribed rate, σxx = σyy held: the work the cell
    does, −V σ:L Δt a step, is what the springs store plus what friction and damping take."""
    m = lattice(friction=0.3)
    m.set_rayleigh(alpha=0.05 / m.timestep)
    m.set_cell_control(stress={"xx": 2000.0, "yy": 2000.0, "zz": 2000.0})
    m.cycle(1500)
    measure.start_energy_tracking(m)
    m.set_cell_control(stress={"xx": 2000.0, "yy": 2000.0}, strain_rate={"zz": 2e-6 / m.timestep})
    m.cycle(4000)
    e = measure.energy_balance(m)
    assert e["cell_work"] > 0 and e["friction"] > 0.05 * e["cell_work"]  # the lattice slid
    assert abs(e["relative_residual"]) < 1e-3


def test_a_sheared_cell_keeps_the_balance_and_its_contacts_through_slanted_images():
    m = dense_gas()
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0, "zz": 100.0})
    m.cycle(20000)
    m.set_rayleigh(alpha=0.02 / m.timestep)
    m.set_local_damping(0.0)
    measure.start_energy_tracking(m)
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0, "zz": 100.0}, strain_rate={"xz": 2e-5 / m.timestep})
    m.cycle(12000)
    h = m.cell_matrix
    assert abs(h[0, 2]) > 0.15 * h[2, 2]  # the cell is slanted
    e = measure.energy_balance(m)
    assert e["cell_work"] > 0 and e["friction"] > 0
    assert abs(e["relative_residual"]) < 2e-3
    c = m.contacts
    sp = m.spheres
    d = np.sqrt(c["dx"] ** 2 + c["dy"] ** 2 + c["dz"] ** 2)
    r = sp["radius"]
    # the forces are the last contact pass's and the branches the positions after its motion: a
    # pair may have parted since by at most one step's relative displacement (about 2 v Δt)
    step = 2.0 * max(np.abs(sp[v]).max() for v in ("vx", "vy", "vz")) * m.timestep * np.sqrt(3.0)
    assert np.all(d <= r[c["sphere1"] - 1] + r[c["sphere2"] - 1] + step)
    direct = np.sqrt(sum((sp[a][c["sphere2"] - 1] - sp[a][c["sphere1"] - 1]) ** 2 for a in "xyz"))
    assert np.sum(direct > d + 1.0) > 10  # contacts across the faces, slanted ones among them
    # the images of those across the slanted faces carry the shear of h: their branch differs
    # from the direct difference by h·k with k along z
    img = m.contacts_state.img[m.contacts_state.P[L.P_FN] > 0]
    assert np.any((img % 3) != 1)


def test_translation_through_the_cell_changes_nothing_but_round_off():
    # friction 10: the lattice stays elastic.  At 0.3 the prescribed shear makes 83 % of the
    # contacts slide and the lattice fail, which amplifies round-off exponentially: the two
    # runs' stresses then differ by 1e-3 to 5e-2 from cycle 200 on, with this controller and
    # with the one before it (whose difference happened to be 1e-4 at cycle 800, 9e-3 at 400)
    a, b = lattice(friction=10.0), lattice(friction=10.0, shift=(0.37, 1.21, 2.9))
    for m in (a, b):
        m.set_local_damping(0.7)
        m.set_cell_control(stress={"xx": 2000.0, "yy": 1500.0, "zz": 1000.0}, strain_rate={"xy": 1e-6 / m.timestep})
        m.cycle(800)
    np.testing.assert_allclose(measure.stress_tensor(a), measure.stress_tensor(b), rtol=1e-7, atol=1e-7 * 2000.0)
    assert a.contact_count() == b.contact_count()
    np.testing.assert_allclose(a.cell_matrix, b.cell_matrix, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("threads", [1, 2])
def test_reruns_are_bit_identical_and_restart_continues_exactly(tmp_path, threads):
    def start():
        m = dense_gas(threads=threads)
        m.PARALLEL_MIN_SPHERES = 0
        m.track_energy = True
        m.set_cell_control(stress={"xx": 100.0, "yy": 100.0}, strain_rate={"zz": 1e-5 / m.timestep, "xy": 1e-6})
        return m

    whole = start()
    whole.cycle(3000)
    half = start()
    half.cycle(1500)
    half.save(tmp_path / "cell.npz")
    resumed = Model.load(tmp_path / "cell.npz")
    resumed.PARALLEL_MIN_SPHERES = 0
    assert resumed.cell.control() == half.cell.control()
    resumed.cycle(1500)
    again = start()
    again.cycle(3000)
    assert whole.rebuilds > 2
    for other in (resumed, again):
        np.testing.assert_array_equal(other.state.D[:, :other.n], whole.state.D[:, :whole.n])
        np.testing.assert_array_equal(other.cell_matrix, whole.cell_matrix)
        np.testing.assert_array_equal(other.contacts_state.img, whole.contacts_state.img)
        np.testing.assert_array_equal(other.cell.status, whole.cell.status)
        np.testing.assert_array_equal(other.energy_accumulators, whole.energy_accumulators)


def test_spheres_wrap_into_the_cell_at_rebuilds():
    m = dense_gas()
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0, "zz": 100.0}, strain_rate={"xy": 2e-5 / m.timestep})
    m.cycle(6000)
    assert m.rebuilds > 2
    D = m.state.D
    s = np.linalg.solve(m.cell_matrix, np.vstack([D[L.X_REF, :m.n], D[L.Y_REF, :m.n], D[L.Z_REF, :m.n]]))
    assert np.all(s > -0.1) and np.all(s < 1.1)  # near the cell (wrapped at the last build)


def test_the_cell_at_rest_is_the_fixed_box():
    m = lattice()
    m.cycle(200)
    np.testing.assert_array_equal(m.cell_matrix, np.diag([m.lx, m.ly, m.lz]))
    assert m.volume == pytest.approx(m.lx * m.ly * m.lz, rel=1e-15)
    assert np.isnan(m.cell.measured_stress()).all()  # not summed at rest


def test_bad_input_is_refused_by_name():
    m = lattice()
    with pytest.raises(InputError, match="component"):
        m.set_cell_control(stress={"zx": 1.0})
    with pytest.raises(InputError, match="both"):
        m.set_cell_control(stress={"xx": 1.0}, strain_rate={"xx": 1.0})
    with pytest.raises(InputError, match="gain"):
        m.set_cell_control(stress={"xx": 1.0}, gain=1.5)
    with pytest.raises(InputError, match="window"):
        m.set_cell_control(stress={"xx": 1.0}, window=0)
    with pytest.raises(InputError, match="stress_scale"):
        m.set_cell_control(stress={"xy": 0.0})
    with pytest.raises(InputError, match="strain_rate"):
        m.set_cell_control(strain_rate="fast")
    m.set_cell_control(strain_rate={"zz": 1e-3})
    with pytest.raises(InputError, match="walls"):
        m.define_wall("W", (0, 0, 0), (0, 0, 1))
    with pytest.raises(InputError, match="gravity"):
        m.set_gravity(gz=-9.81)
    box = Model(10, 10, 10, periodic=(True, True, False))
    with pytest.raises(InputError, match="periodic cell"):
        box.set_cell_control(stress={"xx": 1.0})
    walled = lattice()
    walled.define_wall("W", (0, 0, 0), (0, 0, 1))
    with pytest.raises(InputError, match="walls"):
        walled.set_cell_control(stress={"xx": 1.0})
    sheared = lattice(cells=3)
    sheared.cycle(1)
    sheared.cell.h[0, 2] = 2.0 * sheared.cell.h[2, 2]  # the faces of cell vector 1 now 1.9 apart: under two reaches
    with pytest.raises(InputError, match="twice the reach"):
        sheared.cycle(1)


def test_a_cell_that_narrows_below_the_neighbour_reach_is_a_collapse_not_bad_input():
    """A periodic cell created too narrow is bad input (InputError naming the length); one
    that its own deformation narrows below twice the reach has collapsed
    (BoundaryCollapsedError, an InstabilityError, naming the cycle)."""
    from balldem.errors import BoundaryCollapsedError, InstabilityError

    with pytest.raises(InputError, match="lx"):
        m = Model(1.0, 5.0, 5.0, periodic=True)
        m.set_type(1, radius=0.5, density=1.0, normal_stiffness=KN, shear_stiffness=KN, friction=0.3)
        m.create_spheres([0.5], [2.5], [2.5], 1)
        m.cycle(1)
    m = dense_gas(n=5)  # a sparse gas: nothing jams as the x faces approach
    m.set_cell_control(strain_rate={"xx": 1e-3 / m.timestep})
    with pytest.raises(BoundaryCollapsedError, match="narrowed") as err:
        m.cycle(20000)
    assert isinstance(err.value, InstabilityError) and "by cycle" in str(err.value)
