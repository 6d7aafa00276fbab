"""Scenes the sphere tests share."""

import numpy as np

from balldem.spheres import Model


def gas(n=200, box=12.0, radius=0.5, periodic=True, friction=0.3, seed=0, threads=1, bounded=True, speed=1.0):
    """``n`` non-overlapping spheres at random in a cubic box (on a jittered grid),
    random velocities and spins, no damping, no gravity."""
    rng = np.random.default_rng(seed)
    per = int(np.ceil(n ** (1 / 3)))
    step = box / per
    if step < 2.2 * radius:
        raise ValueError("box too small for the gas")
    g = (np.arange(per) + 0.5) * step
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    pts = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)[rng.permutation(per ** 3)[:n]]
    pts += rng.uniform(-1, 1, pts.shape) * (0.5 * step - 1.05 * radius)
    m = Model(box, box, box, periodic=periodic, threads=threads, bounded=bounded)
    m.set_type(1, radius=radius, density=1.0, normal_stiffness=1e5, shear_stiffness=8e4, friction=friction)
    m.create_spheres(pts[:, 0], pts[:, 1], pts[:, 2], 1)
    m.set_velocities(velocity=speed * rng.standard_normal((n, 3)), spin=speed / radius * rng.standard_normal((n, 3)))
    return m
