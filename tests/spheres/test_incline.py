"""A sphere on an inclined plane wall under gravity: rolling without slip accelerates
at a = (5/7) g sinθ (I = 2/5 m r²), sliding at a = g (sinθ − μ cosθ) while spinning up at
α = 5 μ g cosθ / (2 r); it slides when tanθ > (7/2) μ."""

import math

import numpy as np
import pytest

from balldem.spheres import Model

G = 9.81
R = 0.5


def _roll(theta_deg, mu):
    th = math.radians(theta_deg)
    n = np.array([-math.sin(th), 0.0, math.cos(th)])
    down = -np.array([math.cos(th), 0.0, math.sin(th)])  # along the plane, downhill
    m = Model(100, 10, 100)
    m.set_type(1, radius=R, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6, friction=mu)
    m.set_damping(0.0, 0.0, 1, 1)
    p = np.array([80.0, 5.0, 50.0])
    m.define_wall("slope", p, n, type=1)
    mass = 4 / 3 * math.pi * R ** 3
    k = 1e6 / 2
    x0 = p + (R - mass * G * math.cos(th) / k) * n  # at the static overlap
    m.create_spheres([x0[0]], [x0[1]], [x0[2]], 1)
    m.set_gravity(gz=-G)
    m.set_rayleigh(beta=0.2 * math.sqrt(mass / k))  # damps the start-up oscillations
    m.fraction = 0.1
    m.cycle(2000)  # the start-up transient
    t, s, spin = [], [], []
    for _ in range(20):
        m.cycle(200)
        sp = m.spheres[0]
        t.append(m.time)
        s.append(np.array([sp["x"], sp["y"], sp["z"]]) @ down)
        spin.append(sp["wy"])
    a = 2 * np.polyfit(t, s, 2)[0]
    alpha = np.polyfit(t, spin, 1)[0]
    assert m.contact_count() == (0, 1)
    return a, alpha, th


def test_rolling_down_an_incline():
    a, alpha, th = _roll(20.0, 0.5)
    assert a == pytest.approx(5 / 7 * G * math.sin(th), rel=2e-3)
    assert alpha == pytest.approx(-a / R, rel=2e-3)  # no slip: ω = v / r (rolling downhill, −x: ω_y < 0)


def test_sliding_down_an_incline():
    mu = 0.1
    a, alpha, th = _roll(30.0, mu)
    assert math.tan(th) > 3.5 * mu
    assert a == pytest.approx(G * (math.sin(th) - mu * math.cos(th)), rel=2e-3)
    assert abs(alpha) == pytest.approx(5 * mu * G * math.cos(th) / (2 * R), rel=2e-3)
