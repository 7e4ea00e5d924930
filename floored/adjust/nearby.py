"""The part of a large area near a place, for the plan's per-room geometry.

The plan places every room against the whole floor's hallway area: an intersection, a
difference or a distance with that area costs as much as the area has vertices, so a
floor of n rooms and hallways cost n^2 (the 5,016-landmark floor: 2,926 rooms against
the hallways of all 209 tiles, three solves). :class:`NearbyArea` indexes the area's
parts (disjoint polygons) in an STRtree once; :meth:`NearbyArea.around` gives the parts
that reach into a box about a place. Every part left out lies wholly outside the box,
so any geometry inside the box meets the result exactly as it meets the whole area.

A floor whose hallways are all one connected part gains nothing (that part is the
whole area); cutting it into pieces would change the vertices of the results.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Polygon, box
from shapely.geometry.base import BaseGeometry

from floored.geometry import polygon_parts


class NearbyArea:
    """An area's parts in an STRtree, to take the parts near a place."""

    def __init__(self, area: BaseGeometry):
        self.area = area
        self.parts = np.array(polygon_parts(area), dtype=object)
        self.tree = shapely.STRtree(self.parts) if len(self.parts) else None

    def around(self, xy: np.ndarray, radius: float) -> BaseGeometry:
        """The parts of the area that reach into the square of half side ``radius``
        about ``xy`` (the area itself when that is all of them; empty when none)."""
        if self.tree is None:
            return Polygon()
        x, y = float(xy[0]), float(xy[1])
        hits = np.sort(self.tree.query(box(x - radius, y - radius, x + radius, y + radius)))
        if len(hits) == len(self.parts):
            return self.area
        if len(hits) == 0:
            return Polygon()
        if len(hits) == 1:
            return self.parts[hits[0]]
        return shapely.multipolygons(list(self.parts[hits]))
