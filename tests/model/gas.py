import numpy as np

from balldem import Model


def gas_model(n_side=7, walls=True, friction=0.0, threads=1, seed=3, radius_ratio=1.0):
    """Discs with random velocities in a square box, or without walls (then the working
    space is no bound: the discs fly apart freely)."""
    rng = np.random.default_rng(seed)
    L = 4.0 * n_side + 4.0
    m = Model(L + 20, L + 20, threads=threads, bounded=walls)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5, friction=friction)
    m.set_type(2, radius=1.0 / radius_ratio, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5, friction=friction)
    m.set_type(3, normal_stiffness=1e5, shear_stiffness=1e5, friction=friction)
    xs = 12.0 + 4.0 * np.arange(n_side)
    x, y = np.meshgrid(xs, xs)
    x = x.ravel() + rng.uniform(-0.5, 0.5, x.size)
    y = y.ravel() + rng.uniform(-0.5, 0.5, y.size)
    types = rng.integers(1, 3, x.size) if radius_ratio != 1.0 else np.ones(x.size, int)
    for t in (1, 2):
        sel = types == t
        if sel.any():
            m.create_discs(x[sel], y[sel], t)
    for k in range(m.n):
        m.set_velocity(k + 1, vx=rng.normal(0, 5), vy=rng.normal(0, 5), spin=rng.normal(0, 2))
    if walls:
        lo, hi = 9.0, 12.0 + 4.0 * (n_side - 1) + 3.0
        c = 0.5 * (lo + hi)
        h = 0.5 * (hi - lo) + 1.0
        m.define_wall("BOT", c, lo, 0, h, h, type=3)
        m.define_wall("TOP", c, hi, 0, h, h, type=3)
        m.define_wall("LEFT", lo, c, 90, h, h, type=3)
        m.define_wall("RIGH", hi, c, 90, h, h, type=3)
    m.fraction = 0.1
    return m

