"""Sphere and wall types: the 2-D engine's type table (BALL's RADIUS, DENSITY,
NORMALSTIFFNESS, SHEARSTIFFNESS, FRICTION, COHESION; thesis appendix B, and the pair
rule of thesis 6.3.2 step 8: stiffnesses in series, the smaller μ and cohesion) with
the mass of a sphere instead of a disc."""

from __future__ import annotations

import math

from balldem.model.materials import TypeTable


class SphereTypeTable(TypeTable):
    """:class:`balldem.model.materials.TypeTable` for spheres: ``density`` is mass per
    unit volume."""

    def mass_and_inertia(self, type_number):
        """Mass m = ρ·(4/3)π r³ and moment of inertia I = (2/5) m r² of a solid sphere."""
        t = self.require(type_number, "radius", "density", what="sphere")
        mass = t.density * 4.0 / 3.0 * math.pi * t.radius ** 3
        return mass, 0.4 * mass * t.radius ** 2
