"""balldem.spheres: the three-dimensional distinct element method (issue 13).

``Model(lx, ly, lz, periodic=False, threads=None)`` holds spheres and plane walls
(:mod:`balldem.spheres.model`); the contact law is :mod:`balldem.spheres.contact`,
the cycle :mod:`balldem.spheres.cycle`, the neighbour search
:mod:`balldem.spheres.neighbours`, measurements :mod:`balldem.spheres.measure`.
"""

from balldem.spheres.model import Model

__all__ = ["Model"]
