"""The periodic cell (issue 12, point 1): images, the mixed control, energy, restart."""

import math

import numpy as np
import pytest

import balldem
from balldem import measure
from balldem.errors import InputError
from balldem.kernels import layout as L
from balldem.measure.energy import energy_balance, start_energy_tracking


def lattice(ncols=10, nrows=12, friction=0.3, threads=1, squeeze=0.999, shift=(0.0, 0.0)):
    """A hexagonal lattice filling a periodic cell, slightly compressed (overlapping)."""
    w, h = 2.0 * ncols * squeeze, math.sqrt(3.0) * nrows * squeeze
    m = balldem.Model(w, h, periodic=True, threads=threads)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=1.5e6, shear_stiffness=1.5e6, friction=friction)
    r, c = np.meshgrid(np.arange(nrows), np.arange(ncols), indexing="ij")
    x = (1.0 + 2.0 * c + r % 2) * squeeze + shift[0]
    y = (0.5 + math.sqrt(3.0) * r) * squeeze + shift[1]
    m.create_discs(np.mod(x.ravel(), w), np.mod(y.ravel(), h), 1)
    m.fraction = 0.2
    return m


def random_assembly(n=150, seed=3, friction=0.5, threads=1):
    rng = np.random.default_rng(seed)
    side = 30.0
    m = balldem.Model(side, side, periodic=True, threads=threads)
    m.set_type(1, radius=0.8, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5, friction=friction)
    x, y = [], []
    while len(x) < n:  # a loose random gas, no overlap (images included: a margin at the sides)
        px, py = rng.uniform(1.0, side - 1.0, 2)
        if all((px - a) ** 2 + (py - b) ** 2 > 1.7 ** 2 for a, b in zip(x, y)):
            x.append(px)
            y.append(py)
    m.create_discs(np.array(x), np.array(y), 1)
    for k in range(1, n + 1):
        m.set_velocity(k, *rng.normal(0.0, 1.0, 2), spin=rng.normal())
    m.fraction = 0.2
    return m


def test_every_disc_of_the_lattice_has_six_contacts_across_the_sides():
    m = lattice()
    m.cycle(1)
    assert m.contact_count() == (360, 0)
    c = m.contacts
    assert np.allclose(np.hypot(c["lx"], c["ly"]), 2.0 * 0.999, rtol=1e-6)
    assert np.all(measure.contacts_per_disc(m) == 6)


def test_isotropic_control_reaches_the_target_and_says_so():
    m = lattice()
    m.set_cell_control(stress={"xx": 4000.0, "yy": 4000.0}, tolerance=1e-3, window=100)
    assert not m.cell_reached
    m.cycle(3000)
    assert m.cell_reached
    s = measure.stress_tensor(m)  # the measurement of the record, over the cell area
    assert s[0, 0] == pytest.approx(4000.0, rel=2e-3) and s[1, 1] == pytest.approx(4000.0, rel=2e-3)
    np.testing.assert_allclose(m.cell.measured_stress(), s, rtol=1e-3, atol=1.0)
    # the frictionless-or-not lattice deforms affinely: both strains equal
    st = m.cell_strain()
    assert st["xx"] == pytest.approx(st["yy"], rel=1e-3)


@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_lattice_peak_is_835_at_the_deformed_angle(mu):
    """§8.1.2 with no boundary: the peak within 1 % of tan θ (tan θ + μ)/(1 − μ tan θ),
    θ the deformed contact angle; the raw 3.0 / 7.33 is missed by the finite strain."""
    from balldem.experiments.periodic import biaxial

    r = biaxial(packing="hexagonal", friction=mu, max_axial_strain=2.0 if mu == 0 else 3.0)
    th = r.theory
    assert abs(th["difference_from_corrected"]) < 0.01
    assert th["corrected"] == pytest.approx(th["corrected_from_branches"], rel=1e-6)
    raw = 3.0 if mu == 0 else 7.33
    assert th["undeformed"] == pytest.approx(raw, abs=0.005)
    assert r.peak_stress_ratio < raw  # the finite-strain correction lowers it
    f = r.failure  # the mechanism: gaps at the horizontal contacts, slip at the inclined ones
    assert f["horizontal_contacts_before"] == 120 and f["horizontal_contacts_after_peak"] == 0
    if mu > 0:
        assert f["inclined_sliding_after_peak"] == 1.0


def test_cell_work_closes_the_energy_balance_under_mixed_control():
    m = lattice(friction=0.3)
    m.set_cell_control(stress={"xx": 4000.0, "yy": 4000.0})
    m.cycle(500)
    start_energy_tracking(m)
    m.set_cell_control(stress={"xx": 4000.0}, strain_rate={"yy": 2e-6 / m.timestep})
    m.cycle(6000)
    e = energy_balance(m)
    assert e["cell_work"] > 0 and e["friction"] > 0
    assert abs(e["relative_residual"]) < 1e-3


def test_shear_of_the_cell_keeps_the_balance_and_images():
    """A sheared (non-rectangular) cell: contacts through the images of a slanted side."""
    m = random_assembly(friction=0.3)
    m.set_local_damping(0.5)
    m.set_cell_control(stress={"xx": 200.0, "yy": 200.0})
    m.cycle(20000)
    start_energy_tracking(m)
    m.set_cell_control(stress={"xx": 200.0, "yy": 200.0}, strain_rate={"xy": 2e-5 / m.timestep})
    m.cycle(20000)
    h = m.cell_matrix
    assert abs(h[0, 1]) > 0.01 * h[1, 1]  # the cell is slanted
    e = energy_balance(m)
    assert abs(e["relative_residual"]) < 2e-3
    c = m.contacts
    d = m.discs
    # every contact's branch reaches a disc touching: |l| ≤ r1 + r2
    r = d["radius"]
    assert np.all(np.hypot(c["lx"], c["ly"]) <= (r[c["disc1"] - 1] + r[c["disc2"] - 1]) * (1 + 1e-12))
    assert np.any(np.hypot(c["lx"], c["ly"]) < np.hypot(d["x"][c["disc2"] - 1] - d["x"][c["disc1"] - 1],
                                                        d["y"][c["disc2"] - 1] - d["y"][c["disc1"] - 1]) - 1.0)


def test_translation_through_the_cell_changes_nothing_but_round_off():
    a, b = lattice(), lattice(shift=(7.3, 4.1))
    for m in (a, b):
        m.set_cell_control(stress={"xx": 4000.0, "yy": 3000.0})
        m.cycle(800)
    np.testing.assert_allclose(measure.stress_tensor(a), measure.stress_tensor(b), rtol=1e-6, atol=1e-6)
    assert a.contact_count() == b.contact_count()
    np.testing.assert_allclose(a.cell_matrix, b.cell_matrix, rtol=1e-9)


@pytest.mark.parametrize("threads", [1, 2])
def test_reruns_are_bit_identical_and_restart_continues_exactly(tmp_path, threads):
    def start():
        m = random_assembly(threads=threads)
        m.PARALLEL_MIN_DISCS = 0
        m.set_cell_control(stress={"xx": 100.0, "yy": 100.0})
        return m

    whole = start()
    whole.cycle(4000)
    half = start()
    half.cycle(2000)
    half.save(tmp_path / "cell.npz")
    resumed = balldem.Model.load(tmp_path / "cell.npz")
    assert resumed.periodic and resumed.cell.control() == half.cell.control()
    resumed.cycle(2000)
    again = start()
    again.cycle(4000)
    for other in (resumed, again):
        np.testing.assert_array_equal(other.state.discs.D[:, :other.n], whole.state.discs.D[:, :whole.n])
        np.testing.assert_array_equal(other.cell_matrix, whole.cell_matrix)
        np.testing.assert_array_equal(other.state.contacts.image, whole.state.contacts.image)


def test_discs_wrap_into_the_cell_at_rebuilds():
    m = random_assembly()
    m.cycle(3000)
    assert m.rebuilds > 1
    s = np.linalg.solve(m.cell_matrix, np.vstack([m.state.discs.D[L.X_REF, :m.n], m.state.discs.D[L.Y_REF, :m.n]]))
    assert np.all(s > -0.2) and np.all(s < 1.2)  # near the cell (wrapped at the last build)


def test_bad_input_is_refused_by_name():
    m = lattice()
    with pytest.raises(InputError, match="walls"):
        m.define_wall("W", 1, 1, 0, 1, 1)
    with pytest.raises(InputError, match="gravity"):
        m.gravity = (0.0, -9.81)
    with pytest.raises(InputError, match="applied forces"):
        m.apply_force(1, fx=1.0)
    m.apply_force(1, moment=1.0)  # a moment does no work through the wrapping
    with pytest.raises(InputError, match="component"):
        m.set_cell_control(stress={"zz": 1.0})
    with pytest.raises(InputError, match="both"):
        m.set_cell_control(stress={"xx": 1.0}, strain_rate={"xx": 1.0})
    with pytest.raises(InputError, match="gain"):
        m.set_cell_control(stress={"xx": 1.0}, gain=1.5)
    box = balldem.Model(10, 10)
    with pytest.raises(InputError, match="periodic"):
        box.set_cell_control(stress={"xx": 1.0})
    with pytest.raises(InputError, match="periodic"):
        balldem.Model(10, 10, periodic="yes")
    small = balldem.Model(4.0, 4.0, periodic=True)
    small.set_type(1, radius=0.6, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5)
    small.create_discs(np.array([1.0, 3.0]), np.array([1.0, 3.0]), 1)
    with pytest.raises(InputError, match="too small"):
        small.cycle(1)


def test_stress_sums_by_the_discs_equal_the_pair_sums():
    """Σ_c d ⊗ f = Σ_i x_i ⊗ F_i + Σ_c (h·k) ⊗ f (the forces on i and j opposite): the
    contact pass's two ways of summing the cell's stress (pair by pair, bit 1, and by the
    discs plus the image pairs, bit 4, used without contact dashpots) agree, on a sheared
    cell with pairs across every side."""
    from balldem.kernels.cell2d import NSUMS, S_XX, S_YY, cell_pairs_range, refresh_total_velocities, split_image_pairs

    m = random_assembly(friction=0.3)
    m.set_cell_control(stress={"xx": 200.0, "yy": 200.0}, strain_rate={"xy": 2e-5 / m.timestep})
    m.cycle(3000)
    d, c = m.state.discs, m.state.contacts
    D = d.D.copy()
    n = d.n
    T = m._stepper._tables
    grad = np.array([[1e-4, 3e-5], [3e-5, -2e-4]])  # a velocity gradient of the cell
    h = m.cell_matrix
    D[L.VX_TOTAL] = np.nan  # every disc's total velocity refilled for this gradient
    assert refresh_total_velocities(n, D, grad) == n
    plain, entries, rows = split_image_pairs(n, c.start, c.pj, c.image)
    across = np.any(c.image != 0, axis=0)
    assert 0 < entries.size < c.pj.size and np.all(np.diff(entries) > 0)  # some pairs, in order
    np.testing.assert_array_equal(entries, np.flatnonzero(across))
    np.testing.assert_array_equal(rows, np.searchsorted(c.start, entries, side="right") - 1)
    np.testing.assert_array_equal(plain, np.where(across, -1, c.pj))
    assert abs(h[0, 1]) > 0.01 * h[1, 1]  # the cell is slanted
    out = {}
    for bits in (1, 4):
        F = np.zeros((3, D.shape[1]))
        csum = np.zeros(NSUMS)
        cell_pairs_range(0, n, D, d.type_index, c.start, c.pj, c.image, plain, entries, rows, c.pfs.copy(), c.pfn.copy(), T.kn, T.ks,
                         T.mu, T.cohesion, m.timestep, 0.0, F, np.zeros(L.NENERGY), False, 0.5, np.zeros(1, np.int64),
                         h, grad, csum, bits)
        out[bits] = (F, csum)
    F4, s4 = out[4]
    x, y = D[0, :n], D[1, :n]
    by_discs = s4[S_XX:S_YY + 1] + np.array([x @ F4[0, :n], x @ F4[1, :n], y @ F4[0, :n], y @ F4[1, :n]])
    np.testing.assert_array_equal(out[1][0], F4)  # the forces do not depend on what is summed
    np.testing.assert_allclose(by_discs, out[1][1][S_XX:S_YY + 1], rtol=1e-9, atol=1e-9 * np.abs(by_discs).max())


def test_a_checkpoint_without_the_total_velocity_rows_continues_to_round_off(tmp_path):
    """Files written before the rows VX_TOTAL, VY_TOTAL (17 rows of disc data) still load and
    continue: the total velocities are refilled from the fluctuations, w = u + L·x, which the
    motion then reads back as u to round-off of |L·x| (since the motion's state in the cell is
    w, only a file with the rows continues bit for bit: test_reruns_are_bit_identical_and_restart_continues_exactly)."""
    def start():
        m = random_assembly()
        m.set_cell_control(stress={"xx": 100.0, "yy": 100.0}, strain_rate={"xy": 1e-5 / m.timestep})
        return m

    whole = start()
    whole.cycle(1501)
    half = start()
    half.cycle(1500)
    half.save(tmp_path / "new.npz")
    with np.load(tmp_path / "new.npz") as f:
        payload = {k: f[k] for k in f.files}
    assert payload["a_discs_D"].shape[0] == L.NFIELDS
    payload["a_discs_D"] = payload["a_discs_D"][:L.NFIELDS_V1]
    np.savez(tmp_path / "old.npz", **payload)
    resumed = balldem.Model.load(tmp_path / "old.npz")
    resumed.cycle(1)
    a, b = resumed.state.discs.D[:, :resumed.n], whole.state.discs.D[:, :whole.n]
    lx = np.abs(whole.cell.vel).max() * np.abs(b[[L.X, L.Y]]).max()  # the mean field's largest velocity
    for row, scale in ((L.X, np.abs(b[L.X]).max()), (L.Y, np.abs(b[L.Y]).max()), (L.VX, lx), (L.VY, lx)):
        np.testing.assert_allclose(a[row], b[row], rtol=0, atol=1e-13 * scale)
    np.testing.assert_array_equal(resumed.cell_matrix, whole.cell_matrix)

def test_a_velocity_set_between_calls_is_the_next_steps_fluctuation(tmp_path):
    """In the cell the motion's state is the total velocity w; a fluctuation u set between
    calls refills w = u + L·x for that disc alone (the others continue bit for bit), and the
    next step moves a free disc by (u + L·x)Δt."""
    m = random_assembly(n=20, friction=0.0)
    m.set_cell_control(strain_rate={"xx": 2e-3, "yy": -1e-3, "xy": 5e-4})
    for k in range(1, m.n + 1):
        m.set_velocity(k, 0.0, 0.0, spin=0.0)
    m.cycle(10)  # the cell deforms; the gas has no contacts
    assert m.contact_count()[0] == 0
    m.save(tmp_path / "gas.npz")
    twin = balldem.Model.load(tmp_path / "gas.npz")
    k = 7
    m.set_velocity(k, 0.25, -0.5)
    slot = m.state.discs.slot_of(k)
    D = m.state.discs.D
    x0, y0 = D[L.X, slot], D[L.Y, slot]
    grad = m.cell.vel_next.copy()  # the next step's L (the controller's, a prescribed rate)
    from balldem.kernels.cell2d import refresh_total_velocities
    assert refresh_total_velocities(m.n, D.copy(), m.cell.vel) == 1  # that disc alone
    assert refresh_total_velocities(twin.n, twin.state.discs.D.copy(), twin.cell.vel) == 0
    m.cycle(1)
    twin.cycle(1)
    dt = m.timestep
    assert D[L.X, slot] == pytest.approx(x0 + (0.25 + grad[0, 0] * x0 + grad[0, 1] * y0) * dt, rel=1e-13)
    assert D[L.Y, slot] == pytest.approx(y0 + (-0.5 + grad[1, 0] * x0 + grad[1, 1] * y0) * dt, rel=1e-13)
    assert (D[L.VX, slot], D[L.VY, slot]) == pytest.approx((0.25, -0.5), rel=1e-12)
    others = np.arange(m.n) != slot
    np.testing.assert_array_equal(D[:, :m.n][:, others], twin.state.discs.D[:, :twin.n][:, others])


def test_the_compiled_history_reads_the_fluctuations_and_changes_nothing():
    """The compiled history reads u in the cycle (the motion stores it for the history only):
    its kinetic energy is the model's after each step, and a run with the history is the
    same, bit for bit, as one without."""
    a, b = random_assembly(), random_assembly()
    for m in (a, b):
        m.set_cell_control(stress={"xx": 50.0, "yy": 50.0}, strain_rate={"xy": 1e-5 / m.timestep})
        m.cycle(200)
    a.start_history()
    a.cycle(40)
    energies = []
    for _ in range(40):
        b.cycle(1)
        energies.append(measure.kinetic_energy(b))
    np.testing.assert_allclose(a.history()["kinetic_energy"], energies, rtol=1e-12)
    np.testing.assert_array_equal(a.state.discs.D[:, :a.n], b.state.discs.D[:, :b.n])


def test_a_run_split_into_calls_with_fixed_discs_goes_on_bit_for_bit():
    """Split into 60 calls (and 35 rebuilds that wrap discs into the cell), a straining cell with
    fixed discs is the same, bit for bit, as one call; the fixed discs' fluctuations read 0."""
    def start():
        m = random_assembly()
        m.fix([3, 7, 11], x=True, y=True)
        m.set_cell_control(stress={"xx": 50.0}, strain_rate={"yy": 2e-5 / m.timestep, "xy": 1e-5 / m.timestep})
        return m

    whole, split = start(), start()
    whole.cycle(600)
    for _ in range(60):
        split.cycle(10)
    assert whole.rebuilds > 10
    np.testing.assert_array_equal(split.state.discs.D[:, :split.n], whole.state.discs.D[:, :whole.n])
    np.testing.assert_array_equal(whole.discs["vx"][[2, 6, 10]], 0.0)
    np.testing.assert_array_equal(whole.discs["vy"][[2, 6, 10]], 0.0)
