"""Walls with thickness: the outline of each wall run, for the CAD plan.

The walls are where the occupancy map puts them (:func:`floored.export.occupancy.free_space`,
shared, not written twice): on the boundary of the free space, the hallway network as
one area and each room without the hallways, with an opening at each door. Each
boundary becomes a band ``thickness`` wide centred on it (a shared room/hallway edge is
one wall between them), the doorways are cut out of it, and every polygon of what is
left is one wall run: an outline with holes, which DXF draws as closed polylines and a
solid hatch.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import shapely
from shapely.geometry import Polygon as ShapelyPolygon
from shapely.geometry.base import BaseGeometry

from floored.errors import InputError
from floored.geometry import polygon_parts

DEFAULT_THICKNESS = 0.15
"""Metres: a light partition wall (100 mm stud and boards), the common interior wall."""
MAX_THICKNESS = 2.0
"""Metres: thicker than any wall a floor plan shows; beyond it a typo is more likely."""
MITRE_LIMIT = 2.0


def check_thickness(value: object) -> float:
    """``value`` as a wall thickness in metres; InputError unless 0 < value <= 2."""
    ok = isinstance(value, int | float) and not isinstance(value, bool)
    if not (ok and math.isfinite(value) and 0 < value <= MAX_THICKNESS):  # type: ignore[operator]
        raise InputError(
            f"wall thickness must be a number of metres above 0 and at most {MAX_THICKNESS:g}, "
            f"not {value!r}"
        )
    return float(value)  # type: ignore[arg-type]


def wall_runs(
    hallways: Sequence[BaseGeometry],
    rooms: Mapping[str, BaseGeometry],
    doors: Mapping[str, tuple[float, float, float, float]],
    doors_of: Mapping[str, Sequence[str]],
    thickness: float = DEFAULT_THICKNESS,
) -> list[ShapelyPolygon]:
    """The wall runs round the free space of ``hallways`` and ``rooms`` (by id).

    ``doors`` maps a door id to (x, y, width, angle) in metres and radians, ``doors_of``
    a room id to its door ids. A door of no room (an entrance) is cut through whatever
    wall lies at its estimate, along its angle.
    """
    from floored.export.occupancy import free_space  # shares the occupancy map's layout

    at = {d: (x, y, w) for d, (x, y, w, _a) in doors.items()}
    space = free_space(hallways, rooms, at, doors_of, wall=thickness)
    rings = [*_rings(space.hallways)]
    for geom in space.rooms.values():
        rings.extend(_rings(geom))
    if not rings:
        return []
    bands = _bands(rings, thickness / 2)
    lines = [o.line for o in space.openings]
    depths = [o.depth for o in space.openings]
    cuts = list(shapely.buffer(lines, depths, quad_segs=16, cap_style="flat")) if lines else []
    of_room = {d for ds in doors_of.values() for d in ds}
    for did, (x, y, width, angle) in doors.items():
        if did not in of_room:
            cuts.append(_entrance(x, y, width, angle, thickness))
    if cuts:
        bands = _cut(bands, cuts)
    return [p for band in bands for p in polygon_parts(band) if p.area > 1e-9]


def _bands(rings: list[np.ndarray], half: float) -> list[BaseGeometry]:
    """The band ``2 * half`` wide round every ring, as the union of the bands that
    touch (each group of touching bands one geometry, the others alone).

    Each ring is buffered alone and only touching bands are joined: the union is that
    of buffering all rings as one MultiLineString, but GEOS builds that one's polygons
    by testing every hole against every shell, so a floor of 40,000 blocks took 70 s,
    quadratic in the rings, where this takes a second."""
    lines = np.array([shapely.LineString(r) for r in rings], dtype=object)
    bands = shapely.buffer(
        lines, half, cap_style="flat", join_style="mitre", mitre_limit=MITRE_LIMIT
    )
    return [shapely.union_all(bands[g]) if len(g) > 1 else bands[g[0]] for g in _touching(bands)]


def _touching(geoms: np.ndarray) -> list[np.ndarray]:
    """Indices of ``geoms`` grouped by touch (connected components of intersection)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(geoms)
    i, j = shapely.STRtree(geoms).query(geoms, predicate="intersects")
    graph = coo_matrix((np.ones(len(i)), (i, j)), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    order = np.argsort(label, kind="stable")
    return np.split(order, np.flatnonzero(np.diff(label[order])) + 1)


def _cut(bands: list[BaseGeometry], cuts: list[BaseGeometry]) -> list[BaseGeometry]:
    """Each band without the cuts (doorways) that reach it."""
    out = list(bands)
    cut_i, band_i = shapely.STRtree(bands).query(cuts, predicate="intersects")
    for b in np.unique(band_i):
        mine = [cuts[k] for k in cut_i[band_i == b]]
        out[b] = out[b].difference(shapely.union_all(mine))
    return out


def _rings(geom: BaseGeometry) -> list[np.ndarray]:
    out = []
    for poly in polygon_parts(geom):
        out.extend(np.asarray(r.coords) for r in (poly.exterior, *poly.interiors))
    return out


def _entrance(x: float, y: float, width: float, angle: float, thickness: float) -> BaseGeometry:
    """The doorway of a door of no room: its width along ``angle``, through the wall."""
    u = np.array([math.cos(angle), math.sin(angle)]) * width / 2
    n = np.array([-math.sin(angle), math.cos(angle)]) * thickness
    c = np.array([x, y])
    return ShapelyPolygon([c - u - n, c + u - n, c + u + n, c - u + n])
