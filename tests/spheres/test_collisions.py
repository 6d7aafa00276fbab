"""Binary collisions against the linear spring–dashpot solution (Cundall & Strack 1979;
the damped oscillator): contact duration t_c = π/ω_d, ω_d = ω₀√(1 − ξ²), ω₀ = √(k/m_eff),
normal restitution e = exp(−ξπ/√(1 − ξ²)), ξ = c/(2√(k m_eff)), with the dashpot
c = β k (Rayleigh stiffness-proportional damping, thesis 8.1.1) and k the two bodies'
stiffnesses in series (thesis 6.3.2 step 8)."""

import math

import numpy as np
import pytest

from balldem.spheres import Model

R = 0.5
RHO = 2.0
KN = 2e5
MASS = RHO * 4 / 3 * math.pi * R ** 3


def _pair(beta, friction=0.0):
    m = Model(10, 10, 10)
    m.set_type(1, radius=R, density=RHO, normal_stiffness=KN, shear_stiffness=KN, friction=friction)
    m.set_rayleigh(beta=beta)
    m.fraction = 0.005
    return m


def _run_contact(m, max_cycles=200_000):
    """Cycles until a contact forms and ends; returns the contact's duration."""
    for _ in range(max_cycles):
        m.cycle(1)
        if sum(m.contact_count()):
            break
    steps = 0
    while sum(m.contact_count()):
        m.cycle(1)
        steps += 1
        assert steps < max_cycles
    return steps * m.timestep


@pytest.mark.parametrize("xi", [0.0, 0.1, 0.3])
def test_head_on_duration_and_restitution(xi):
    k = KN / 2  # the two springs in series
    meff = MASS / 2
    beta = 2 * xi * math.sqrt(meff / k) if xi else 0.0
    m = _pair(beta)
    m.create_spheres([4.0, 5.1], [5.0, 5.0], [5.0, 5.0], 1)
    m.set_velocities(velocity=[[1.0, 0, 0], [-1.0, 0, 0]])
    tc = _run_contact(m)
    w0 = math.sqrt(k / meff)
    assert tc == pytest.approx(math.pi / (w0 * math.sqrt(1 - xi ** 2)), rel=5e-3)
    s = m.spheres
    e = (s["vx"][1] - s["vx"][0]) / 2.0
    assert e == pytest.approx(math.exp(-xi * math.pi / math.sqrt(1 - xi ** 2)), rel=5e-3)
    # momentum: equal and opposite forces
    assert abs(s["vx"].sum()) < 1e-12
    assert np.all(np.abs(np.concatenate([s["vy"], s["vz"], s["wx"], s["wy"], s["wz"]])) < 1e-12)


def test_oblique_impact_on_a_wall_sliding_throughout():
    """Gross sliding during the whole impact (tangential speed large against μ v_n):
    the tangential impulse is μ × the elastic normal impulse 2 m v_n (e = 1 without
    damping), so v_t' = v_t − 2μ v_n and the spin ω' = 5 μ v_n / r (I = 2/5 m r²); the
    wall's normal does not turn, so the duration is π √(m/k) exactly as head-on."""
    mu, vn, vt = 0.1, 1.0, 2.0
    m = _pair(0.0, friction=mu)
    m.define_wall("floor", (0, 0, 0), (0, 0, 1), type=1)
    m.create_spheres([5.0], [5.0], [R + 0.05], 1)
    m.set_velocities(velocity=[[vt, 0.0, -vn]])
    tc = _run_contact(m)
    k = KN / 2
    assert tc == pytest.approx(math.pi * math.sqrt(MASS / k), rel=5e-3)
    s = m.spheres[0]
    assert s["vz"] == pytest.approx(vn, rel=5e-3)
    assert s["vx"] == pytest.approx(vt - 2 * mu * vn, rel=5e-3)
    assert s["wy"] == pytest.approx(5 * mu * vn / R, rel=5e-3)  # rolling forward about +y
    assert abs(s["vy"]) < 1e-12 and abs(s["wx"]) < 1e-12 and abs(s["wz"]) < 1e-12


def _stressed_pair():
    """Two spheres pressed together along x with a shear force, built by sliding sphere 2
    along y (high friction), then at rest relative to each other."""
    m = _pair(0.0, friction=10.0)
    m.fraction = 0.1
    m.create_spheres([5.0 - 0.499, 5.0 + 0.499], [5.0, 5.0], [5.0, 5.0], 1)
    m.set_velocities(velocity=[[0, -1e-2, 0], [0, 1e-2, 0]])
    m.cycle(5)
    return m


def _state(m):
    c = m.contacts[0]
    return np.array([c["nx"], c["ny"], c["nz"]]), np.array([c["fsx"], c["fsy"], c["fsz"]])


def _hold(m, velocity, spin, centripetal=0.0):
    """Impose the rigid motion for the next cycle: the velocities and spins, and applied
    forces cancelling the contact force of the last cycle, so the pair moves as one body.
    In a rotation ``centripetal`` is m Ω²/2: the velocity is re-imposed each step, so the
    force only has to undo a straight step's outward drift ½Ω²r Δt² (r the centre's radius)."""
    c = m.contacts[0]
    f = c["fn"] * np.array([c["nx"], c["ny"], c["nz"]]) + np.array([c["fsx"], c["fsy"], c["fsz"]])
    d = np.array([c["dx"], c["dy"], c["dz"]])
    pull = centripetal * d / 2  # towards the centre of the pair: on sphere 2 along −d, on 1 along +d
    m.apply_force([int(c["sphere1"]), int(c["sphere2"])], np.stack([f + pull, -f - pull]))
    m.set_velocities(velocity=velocity, spin=spin)


def test_shear_force_turns_with_a_rigid_rotation_of_the_pair():
    """A rigid rotation of the pair about z (each centre moving as Ω × (x − c), each spin
    Ω): no relative motion at the contact, so the shear force must turn with the pair
    and keep its size (the n_old × n correction of Šmilauer et al.)."""
    m = _stressed_pair()
    n0, f0 = _state(m)
    assert np.linalg.norm(f0) > 0
    omega = math.sqrt(KN / MASS) / 50
    steps = int(round((math.pi / 2) / (omega * m.timestep)))
    for _ in range(steps):
        s = m.spheres
        cx, cy = s["x"].mean(), s["y"].mean()
        v = np.stack([-omega * (s["y"] - cy), omega * (s["x"] - cx), 0 * s["x"]], axis=1)
        _hold(m, v, [0.0, 0.0, omega], centripetal=MASS * omega ** 2 / 2)
        m.cycle(1)
    n1, f1 = _state(m)
    ang = math.atan2(n1[1], n1[0]) - math.atan2(n0[1], n0[0])
    assert ang == pytest.approx(steps * omega * m.timestep, rel=1e-2)
    rot = np.array([[math.cos(ang), -math.sin(ang), 0], [math.sin(ang), math.cos(ang), 0], [0, 0, 1]])
    assert np.linalg.norm(f1 - rot @ f0) < 1e-2 * np.linalg.norm(f0)
    assert np.linalg.norm(f1) == pytest.approx(np.linalg.norm(f0), rel=1e-3)
    # in the contact plane (of the normal the force was computed with: the view's normal is
    # that of the positions after the step, turned by Ω Δt)
    assert abs(f1 @ n1) < 1.01 * omega * m.timestep * np.linalg.norm(f1)


def test_shear_force_twists_with_the_mean_spin_about_the_normal():
    """Both spheres spinning at ω about the normal n (nearly x) and not moving: the contact
    twists rigidly, so the shear force must turn about n at ω and keep its size (the twist
    term).  (About x exactly the contact points would slip past each other at 2aω × n.)"""
    m = _stressed_pair()
    n0, f0 = _state(m)
    omega = math.sqrt(KN / MASS) / 50
    steps = int(round((math.pi / 3) / (omega * m.timestep)))
    for _ in range(steps):
        # about the current normal: the one-step lag of _hold lets the pair drift a little
        _hold(m, [0.0, 0.0, 0.0], omega * _state(m)[0])
        m.cycle(1)
    n1, f1 = _state(m)
    ang = steps * omega * m.timestep
    k = np.array([[0, -n0[2], n0[1]], [n0[2], 0, -n0[0]], [-n0[1], n0[0], 0]])
    rot = np.eye(3) + math.sin(ang) * k + (1 - math.cos(ang)) * k @ k  # Rodrigues, about n0
    assert np.allclose(n1, n0, atol=1e-6)  # (the pair stays put but for the one-step lag of _hold)
    assert np.linalg.norm(f1 - rot @ f0) < 1e-2 * np.linalg.norm(f0)
    assert np.linalg.norm(f1) == pytest.approx(np.linalg.norm(f0), rel=1e-3)
