"""Shapely conversions shared by the map builders, the evaluation and the exporters."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import shapely
import shapely.errors
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from floored.model import FloorMap, Hallway, Room, Truth


def ring_polygon(ring: np.ndarray, holes: Iterable[np.ndarray] = ()) -> BaseGeometry:
    """A valid shapely polygon for a ring (self-intersections resolved by make_valid)."""
    poly = Polygon(np.asarray(ring), [np.asarray(h) for h in holes])
    if poly.is_valid:
        return poly
    parts = _polygons(shapely.make_valid(poly))
    return shapely.union_all(parts) if parts else Polygon()


def _polygons(geom: BaseGeometry) -> list[Polygon]:
    """The polygonal parts of any geometry (lines and points dropped)."""
    if isinstance(geom, Polygon):
        return [geom]
    if isinstance(geom, MultiPolygon):
        return list(geom.geoms)
    if hasattr(geom, "geoms"):
        return [p for g in geom.geoms for p in _polygons(g)]
    return []


def polygon_parts(geom: BaseGeometry) -> list[Polygon]:
    """The non-empty polygons of a geometry, largest first (an empty part, as a walk
    that backtracks onto itself makes, would give a ring of no points)."""
    return sorted((p for p in _polygons(geom) if not p.is_empty), key=lambda p: -p.area)


def hallway_polygon(h: Hallway) -> BaseGeometry:
    """A hallway's area."""
    return ring_polygon(h.polygon, h.holes)


def room_polygon(r: Room) -> BaseGeometry:
    """A room's area (a circle's polygon stands for the circle)."""
    return ring_polygon(r.polygon)


UNION_GRID_M = 1e-6
"""Unions are computed on a micrometre grid (GEOS snap-rounding). Its floating overlay
can drop a polygon whose edges nearly coincide with others': on the optimised lab,
with room rows, the union of its rooms and hallways lost a whole 136 m² room (and
the IMDF level built from it then left that room outside), while the gridded union
keeps it. A micrometre is far below anything a floor plan measures."""


def union(geoms: Iterable[BaseGeometry]) -> BaseGeometry:
    """The union of geometries (an empty polygon for none), on ``UNION_GRID_M``."""
    items = [g for g in geoms if not g.is_empty]
    return shapely.union_all(items, grid_size=UNION_GRID_M) if items else Polygon()


def checked_union(geoms: Iterable[BaseGeometry]) -> BaseGeometry:
    """The union of many curved areas (buffered walks), some three times as fast as
    :func:`union`: GEOS's floating overlay, taken only when it keeps a point of every
    input (the way it failed, a polygon dropped whole, is then seen), else
    :func:`union`. For the uncorrected map's trace areas; the plan's straight-edged
    rooms and hallways, whose edges nearly coincide, stay on the grid."""
    items = [g for g in geoms if not g.is_empty]
    if not items:
        return Polygon()
    try:
        area = shapely.union_all(items)
    except shapely.errors.GEOSException:
        return union(items)
    inner = shapely.point_on_surface(np.asarray(items, dtype=object))
    shapely.prepare(area)
    if area.is_empty or not shapely.intersects(area, inner).all():
        return union(items)
    return area


def map_hallway_area(m: FloorMap) -> BaseGeometry:
    """Union of a plan's hallways."""
    return union(hallway_polygon(h) for h in m.hallways)


def map_area(m: FloorMap) -> BaseGeometry:
    """Union of a plan's hallways and rooms: the whole mapped floor."""
    return union([map_hallway_area(m), *(room_polygon(r) for r in m.rooms)])


def truth_hallway_area(t: Truth) -> BaseGeometry:
    """Union of the true hallways."""
    return union(ring_polygon(h.polygon) for h in t.hallways)


def truth_area(t: Truth) -> BaseGeometry:
    """Union of the true hallways and rooms."""
    return union([truth_hallway_area(t), *(ring_polygon(r.polygon) for r in t.rooms)])


def exterior_ring(poly: Polygon) -> np.ndarray:
    """A polygon's exterior as an (N, 2) array without the closing vertex."""
    return np.asarray(poly.exterior.coords)[:-1]


def circle_ring(cx: float, cy: float, r: float, n: int = 72) -> np.ndarray:
    """A circle as an n-gon ring (FORMAT.md: a circular room has >= 64 vertices)."""
    a = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)])


Geometries = BaseGeometry | np.ndarray
"""One geometry, or a numpy array of them (shapely's vectorised operations)."""


def repaired(geoms: Geometries) -> Geometries:
    """Geometries made valid, polygons as polygons: GEOS's "structure" repair with the
    collapsed parts dropped (its default "linework" repair can turn a polygon into a
    collection of polygons and lines, which no overlay takes)."""
    return shapely.make_valid(geoms, method="structure", keep_collapsed=False)


def _overlay(op, a: Geometries, b: Geometries) -> Geometries:  # noqa: ANN001
    """``op`` (a shapely set operation) of a and b, elementwise for arrays; on a GEOS
    topology error, of both repaired, and then on ``UNION_GRID_M`` (snap-rounding, which
    nodes every intersection). GEOS's own buffers are not always valid (a mitre buffer
    of a room with a spike crossed itself, on a simulated grid), and one failed pair
    failed the whole solve of a cue."""
    try:
        return op(a, b)
    except shapely.errors.GEOSException:
        a, b = repaired(a), repaired(b)
    try:
        return op(a, b)
    except shapely.errors.GEOSException:
        return op(a, b, grid_size=UNION_GRID_M)


def overlay_intersection(a: Geometries, b: Geometries) -> Geometries:
    """a & b, elementwise for arrays, robust to invalid or nearly coincident outlines."""
    return _overlay(shapely.intersection, a, b)


def overlay_difference(a: Geometries, b: Geometries) -> Geometries:
    """a - b, elementwise for arrays, robust as :func:`overlay_intersection`."""
    return _overlay(shapely.difference, a, b)


def intersection_area(a: BaseGeometry, b: BaseGeometry) -> float:
    """Area of a & b (see :func:`overlay_intersection`)."""
    return float(overlay_intersection(a, b).area)
