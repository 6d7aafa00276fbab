"""Polydisperse assemblies (issue 12, point 4; ``docs/generate.md``).

* radius distributions: :class:`UniformRadius`, :class:`UniformArea`,
  :class:`LogNormal`, :class:`Grading` (:mod:`balldem.generate.distributions`);
* random placement without overlap, largest first, seeded:
  :func:`random_placement` (:mod:`balldem.generate.placement`);
* compaction to a target solid fraction or mean stress, with low friction during
  compaction as an option: by radius expansion (:func:`expand_radii`), by a box of
  walls (servo walls for a stress) or by the periodic cell (:func:`compress`), all
  through one loop, :func:`compact`, with a method :class:`RadiusExpansion`,
  :class:`WallCompression` or :class:`CellCompression`; :func:`box_walls`
  (:mod:`balldem.generate.compaction`).

A layer above :mod:`balldem.model` (it builds on the public Model API and
:mod:`balldem.measure`).  BALL's AUTO stays :meth:`balldem.Model.auto_discs`.
"""

from balldem.generate.compaction import (  # noqa: F401
    CellCompression, CompactionResult, MeanStressTarget, RadiusExpansion, SolidFractionTarget, WallCompression,
    box_walls, compact, compress, expand_radii, mean_stress, solid_fraction, unbalanced_force_ratio,
)
from balldem.generate.distributions import (  # noqa: F401
    Grading, LogNormal, RadiusDistribution, UniformArea, UniformRadius, area_passing,
)
from balldem.generate.placement import (  # noqa: F401
    Placement, PlacementShortfall, PlacementShortfallWarning, check_no_overlap, random_placement, set_radii,
)
