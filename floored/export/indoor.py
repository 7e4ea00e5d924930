"""The plan as the indoor-map exports (IMDF, OSM) see it: rooms, hallways and doors, in
local metres, with every door placed on its room's outline.

Both formats want a door *on* the outline of the space it opens, which a door estimate
(a particle filter's best guess, often a few centimetres inside or outside the room) is
not. So each door is moved to the nearest point of its room's outer ring, and its opening
is the stretch of that ring of the door's width (:func:`floored.model.attributes.
door_width`) centred there. Where a hallway's boundary passes within
:data:`floored.checks.DOOR_REACH` of that point, the door also opens onto that hallway
(OSM shares the node between the room's and the corridor's ways).

Choices where the formats say nothing of a floored plan:

- A room's or hallway's area is :func:`floored.geometry.ring_polygon` of its outline (a
  self-crossing outline resolved by ``make_valid``), a circle as
  :data:`floored.io.geojson.CIRCLE_VERTICES` vertices, as in the GeoJSON export. An area
  of less than :data:`MIN_AREA` is left out: no format can hold it as an area.
- A room made of several parts (a ``make_valid`` result) takes its doors on its largest
  part, and OSM draws only that part.
- Rings are counter-clockwise, holes clockwise (RFC 7946, which IMDF builds on).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
import shapely
from shapely.geometry import LinearRing, MultiPolygon, Point, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

from floored.checks import DOOR_REACH
from floored.errors import InputError
from floored.export.occupancy import room_doors
from floored.geometry import circle_ring, polygon_parts, ring_polygon, union
from floored.io.geojson import CIRCLE_VERTICES, check_georef_reach
from floored.mapping import current_map
from floored.model import Document
from floored.model.attributes import door_type, door_width, room_attributes

MIN_AREA = 1e-6
"""Square metres below which a room or hallway has no area to export."""

GEOREF_HELP = (
    "needs a georef to place the plan on Earth: give --georef LAT,LON,BEARING "
    "or set the document's georef"
)


@dataclass(frozen=True)
class IndoorDoor:
    """A door on its room's outline: the centre, the opening along the outline, and the
    hallway ring it also lies on (hallway id, part, ring: 0 the exterior, k the k-th
    hole), if any."""

    id: str
    room: str
    point: tuple[float, float]
    opening: np.ndarray
    width: float
    type: str | None
    hallway: tuple[str, int, int] | None = None


@dataclass(frozen=True)
class IndoorArea:
    """A room or a hallway: its valid area and, for rooms, the surveyor's attributes."""

    id: str
    shape: Polygon | MultiPolygon
    attributes: dict[str, str] = field(default_factory=dict)

    @cached_property
    def parts(self) -> list[Polygon]:
        """The area's polygons, largest first."""
        return polygon_parts(self.shape)


@dataclass(frozen=True)
class IndoorPlan:
    """Everything an indoor-map export writes, in local metres."""

    name: str | None
    rooms: list[IndoorArea]
    hallways: list[IndoorArea]
    doors: list[IndoorDoor]

    def union_area(self) -> BaseGeometry:
        """The union of every room and hallway (the level's outline)."""
        return union(a.shape for a in [*self.rooms, *self.hallways])


def require_georef(doc: Document, fmt: str) -> dict[str, float]:
    """The document's georef, or InputError (exit 2) saying how to give one."""
    if doc.georef is None:
        raise InputError(f"the {fmt} export {GEOREF_HELP}")
    return doc.georef


def _oriented(geom: BaseGeometry) -> Polygon | MultiPolygon | None:
    parts = [orient(p, sign=1.0) for p in polygon_parts(geom) if p.area >= MIN_AREA]
    if not parts:
        return None
    return parts[0] if len(parts) == 1 else MultiPolygon(parts)


def indoor_plan(doc: Document) -> IndoorPlan:
    """The document's current map as rooms, hallways and doors placed on the outlines;
    InputError when it lies beyond its georef's reach (:func:`check_georef_reach`)."""
    m = current_map(doc)
    check_georef_reach(doc, m)
    rooms: list[IndoorArea] = []
    for r in m.rooms:
        ring = (
            circle_ring(r.circle.cx, r.circle.cy, r.circle.r, CIRCLE_VERTICES)
            if r.circle is not None
            else np.asarray(r.polygon, dtype=np.float64)
        )
        shape = _oriented(ring_polygon(ring)) if len(ring) >= 3 else None
        if shape is not None:
            rooms.append(IndoorArea(r.id, shape, room_attributes(r)))
    hallways = []
    for h in m.hallways:
        shape = _oriented(ring_polygon(h.polygon, h.holes)) if len(h.polygon) >= 3 else None
        if shape is not None:
            hallways.append(IndoorArea(h.id, shape))
    estimates = {e.id: e for e in m.landmarks}
    landmarks = {lm.id: lm for lm in doc.landmarks}
    by_id = {r.id: r for r in rooms}
    doors = []
    for room_id, door_ids in room_doors(doc).items():
        room = by_id.get(room_id)
        for did in door_ids:
            e = estimates.get(did)
            if room is None or e is None:
                continue  # a door of no exported room, or with no estimate: nowhere to put it
            lm = landmarks.get(did)
            doors.append(_place_door(did, room, (e.x, e.y), door_width(lm), door_type(lm)))
    return IndoorPlan(doc.name, rooms, hallways, _touching_hallways(doors, hallways))


def _place_door(
    did: str, room: IndoorArea, at: tuple[float, float], width: float, kind: str | None
) -> IndoorDoor:
    """The door on ``room``'s largest part's outer ring nearest ``at``, with an opening
    of ``width`` metres along that ring (at most half of it)."""
    ring = room.parts[0].exterior
    coords = np.asarray(ring.coords)
    along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(coords, axis=0).T))])
    length = float(along[-1])
    s = ring.project(Point(at))
    half = min(width, length / 2) / 2
    # The ring twice over, so that an opening across the ring's first vertex is one piece.
    twice = np.vstack([coords, coords[1:]])
    twice_along = np.concatenate([along, along[1:] + length])

    def at_length(d: float) -> np.ndarray:
        return np.array([np.interp(d, twice_along, twice[:, k]) for k in (0, 1)])

    lo, hi = s + length - half, s + length + half
    inside = twice[(twice_along > lo) & (twice_along < hi)]
    piece = np.vstack([at_length(lo), inside, at_length(hi)])
    cx, cy = at_length(s + length)
    return IndoorDoor(did, room.id, (float(cx), float(cy)), piece, 2 * half, kind)


def _touching_hallways(doors: list[IndoorDoor], hallways: list[IndoorArea]) -> list[IndoorDoor]:
    """Each door with the nearest hallway ring within DOOR_REACH of its centre."""
    rings: list[tuple[str, int, int, LinearRing]] = []
    for h in hallways:
        for k, part in enumerate(h.parts):
            rings.append((h.id, k, 0, part.exterior))
            rings.extend((h.id, k, j + 1, hole) for j, hole in enumerate(part.interiors))
    if not rings or not doors:
        return doors
    tree = shapely.STRtree([r[3] for r in rings])
    points = shapely.points([d.point for d in doors])
    door_idx, ring_idx = tree.query(points, predicate="dwithin", distance=DOOR_REACH)
    best: dict[int, tuple[float, int]] = {}
    for di, ri in zip(door_idx.tolist(), ring_idx.tolist()):
        dist = float(shapely.distance(points[di], rings[ri][3]))
        if di not in best or dist < best[di][0]:
            best[di] = (dist, ri)
    out = []
    for i, d in enumerate(doors):
        if i in best:
            hid, part, ring, _ = rings[best[i][1]]
            d = replace(d, hallway=(hid, part, ring))
        out.append(d)
    return out
