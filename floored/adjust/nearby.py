"""The part of a large area near a place, for the plan's per-room geometry.

The plan places every room against the whole floor's hallway area: an intersection, a
difference or a distance with that area costs as much as the area has vertices, so a
floor of n rooms and hallways cost n^2 (the 5,016-landmark floor: 2,926 rooms against
the hallways of all 209 tiles, three solves). :class:`NearbyArea` indexes the area's
parts (disjoint polygons) in an STRtree once; :meth:`NearbyArea.around` gives the parts
that reach into a box about a place. Every part left out lies wholly outside the box,
so any geometry inside the box meets the result exactly as it meets the whole area.

A connected building's hallways are one part, as large as the floor. Where a part that
the box reaches has more than ``BIG_PART_VERTICES`` vertices, the box gets the area
clipped to it (``shapely.clip_by_rect``: a rectangle clipping, linear in the area's
vertices, in C): inside the box the very same edges as the whole area, with the
vertices of a few hallways. A clipping that GEOS does
not make valid falls back to the whole area. (A union of the hallway pieces near the
place, tried first, is the same area only to 1e-4 m2: its snap-rounding noded the
pieces differently, which moved a few rooms of the simulated grids.)
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Polygon, box
from shapely.geometry.base import BaseGeometry

from floored.geometry import polygon_parts

BIG_PART_VERTICES = 256
"""A part with more vertices than this is clipped to the box about each place (the
bundled lab's hallway area has 17; a connected building of 200 hallways thousands)."""


class NearbyArea:
    """An area's parts in an STRtree, to take the parts near a place."""

    def __init__(self, area: BaseGeometry):
        self.area = area
        self.parts = np.array(polygon_parts(area), dtype=object)
        self.tree = shapely.STRtree(self.parts) if len(self.parts) else None
        sizes = shapely.get_num_coordinates(self.parts) if len(self.parts) else np.zeros(0)
        self.big = set(np.flatnonzero(sizes > BIG_PART_VERTICES).tolist())

    def around(self, xy: np.ndarray, radius: float) -> BaseGeometry:
        """The parts of the area that reach into the square of half side ``radius``
        about ``xy`` (the area itself when that is all of them; empty when none), or
        the area clipped to the square when one of those parts is big."""
        if self.tree is None:
            return Polygon()
        x, y = float(xy[0]), float(xy[1])
        square = box(x - radius, y - radius, x + radius, y + radius)
        hits = np.sort(self.tree.query(square))
        if self.big and any(int(h) in self.big for h in hits):
            clipped = shapely.clip_by_rect(self.area, *square.bounds)
            return clipped if clipped.is_valid else self.area
        if len(hits) == len(self.parts):
            return self.area
        if len(hits) == 0:
            return Polygon()
        if len(hits) == 1:
            return self.parts[hits[0]]
        return shapely.multipolygons(list(self.parts[hits]))
