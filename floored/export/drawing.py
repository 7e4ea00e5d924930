"""The drawing walk: a Document and its FloorMap turned into typed primitives.

This is the frontend of every export (ARCHITECTURE.md point 7): it decides *what* is
drawn (which element, on which layer, in which order and style) once, and the DXF,
Qt (PNG/SVG plan) and OpenCV (occupancy) backends decide only *how*. Drawing order is
back to front: hallways, rooms, walls, doors, landmarks, labels, traces.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
from shapely.geometry import Polygon as ShapelyPolygon
from shapely.ops import polylabel

from floored.export import layers as L
from floored.export.backend import Backend, send
from floored.export.primitives import Circle, Door, Line, Point, Polygon, Polyline, Primitive, Text
from floored.export.text import display_text
from floored.geometry import polygon_parts, ring_polygon
from floored.mapping.uncorrected import current_map
from floored.model import Document, FloorMap, LandmarkEstimate, Room

DOOR_WIDTH = 0.9
"""Metres; the documents carry no door widths, and 0.9 m is the common clear opening."""
LABEL_HEIGHT = 0.25
"""Metres per text line: 2.5 mm on paper at 1:100, the usual annotation height."""

Bounds = tuple[float, float, float, float]


@dataclass
class Scene:
    """Everything a backend draws: the primitives and what frames them.

    ``bounds`` (xmin, ymin, xmax, ymax) covers the primitives on layers that are on;
    ``north`` is the direction of geographic north in the local frame (radians CCW
    from +x), pi/2 unless the document's georef turns the frame.
    """

    primitives: list[Primitive] = field(default_factory=list)
    bounds: Bounds | None = None
    north: float = math.pi / 2
    name: str | None = None


def walk(doc: Document, backend: Backend, fmap: FloorMap | None = None) -> Scene:
    """Draw ``doc``'s map (``fmap``, or :func:`current_map`) on ``backend``."""
    scene = build_scene(doc, fmap)
    render(scene, backend)
    return scene


def render(scene: Scene, backend: Backend, visible_only: bool = False) -> None:
    """Send a scene to a backend: begin, every primitive in order, finish.

    With ``visible_only`` primitives on layers that are off (the traces) are skipped,
    as a printed plan would; DXF gets them all, on a layer the user can turn on.
    """
    backend.begin(scene)
    for item in scene.primitives:
        if not visible_only or L.LAYERS[item.layer].on:
            send(item, backend)
    backend.finish()


def build_scene(doc: Document, fmap: FloorMap | None = None) -> Scene:
    """The primitives of ``doc``'s map, back to front, with their bounds and north."""
    m = fmap if fmap is not None else current_map(doc)
    label_at = {r.id: label_point(r) for r in m.rooms}
    prims = [
        *_areas(m),
        *(Line(L.WALL, w.id, _xy(w.a), _xy(w.b), style=L.STYLES[L.WALL]) for w in m.walls),
        *_landmarks(doc, m, label_at),
        *_labels(m, label_at),
        *_traces(doc),
    ]
    visible = [p for p in prims if L.LAYERS[p.layer].on]
    name = display_text(doc.name) if doc.name is not None else None
    return Scene(prims, primitive_bounds(visible), north_direction(doc), name)


def _areas(m: FloorMap) -> Iterator[Primitive]:
    """Hallways (with their holes), then rooms: circles for round rooms."""
    for h in m.hallways:
        holes = tuple(_ring(x) for x in h.holes)
        yield Polygon(L.HALL, h.id, _ring(h.polygon), holes, style=L.STYLES[L.HALL])
    for r in m.rooms:
        if r.circle is not None:
            c = r.circle
            center = (float(c.cx), float(c.cy))
            yield Circle(L.ROOM, r.id, center, float(c.r), style=L.STYLES[L.ROOM])
        elif len(r.polygon) >= 3:  # a room without an outline has nothing to draw
            yield Polygon(L.ROOM, r.id, _ring(r.polygon), style=L.STYLES[L.ROOM])


def _landmarks(
    doc: Document, m: FloorMap, label_at: dict[str, tuple[float, float]]
) -> Iterator[Primitive]:
    """A door symbol for each door, a point for every other landmark estimate."""
    kinds = {lm.id: lm.kind for lm in doc.landmarks}
    door_room = _door_rooms(doc, m)
    for e in m.landmarks:
        at = (float(e.x), float(e.y))
        kind = kinds.get(e.id, "other")
        if kind == "door":
            angle = door_angle(e, label_at.get(door_room.get(e.id, "")))
            yield Door(L.DOOR, e.id, at, angle, DOOR_WIDTH, style=L.STYLES[L.DOOR])
        else:
            yield Point(L.LANDMARK, e.id, at, kind, style=L.STYLES[L.LANDMARK])


def _labels(m: FloorMap, label_at: dict[str, tuple[float, float]]) -> Iterator[Primitive]:
    """Each room's id (as :func:`display_text` shows it) and area in m²."""
    for r in m.rooms:
        lines = (display_text(r.id), f"{room_area(r):.1f} m²")
        yield Text(L.TEXT, r.id, label_at[r.id], lines, LABEL_HEIGHT, style=L.STYLES[L.TEXT])


def _traces(doc: Document) -> Iterator[Primitive]:
    """The walking traces (room traces are closed loops)."""
    for t in doc.traces:
        closed = t.kind == "room"
        yield Polyline(L.TRACE, t.id, _ring(t.points), closed, style=L.STYLES[L.TRACE])


def _ring(points: np.ndarray) -> np.ndarray:
    return np.asarray(points, dtype=np.float64).reshape(-1, 2)


def _xy(p: tuple[float, float]) -> tuple[float, float]:
    return (float(p[0]), float(p[1]))


def _door_rooms(doc: Document, m: FloorMap) -> dict[str, str]:
    """Door landmark id -> the room it opens into (the document's word first)."""
    rooms = {r.door: r.id for r in m.rooms if r.door}
    rooms.update({lm.id: lm.room for lm in doc.landmarks if lm.room})
    return rooms


def door_angle(e: LandmarkEstimate, room_at: tuple[float, float] | None) -> float:
    """The door symbol's angle: the wall's phi, turned by pi when the room lies right of it.

    The symbol swings into its local +y (left of the wall direction), so this makes the
    leaf open into the room. Without a known room it keeps phi.
    """
    if room_at is None:
        return e.phi
    cross = math.cos(e.phi) * (room_at[1] - e.y) - math.sin(e.phi) * (room_at[0] - e.x)
    return e.phi + math.pi if cross < 0 else e.phi


def room_area(r: Room) -> float:
    """A room's area in m²: pi r² for a circle, the polygon's area otherwise."""
    if r.circle is not None:
        return math.pi * r.circle.r**2
    return float(ring_polygon(r.polygon).area)


def label_point(r: Room) -> tuple[float, float]:
    """Where a room's label goes: the circle's centre, else the polygon's centroid when it
    lies well inside, else its pole of inaccessibility (the inside point farthest from
    the edges), so that a label never sits outside an L- or U-shaped room."""
    if r.circle is not None:
        return (float(r.circle.cx), float(r.circle.cy))
    parts = [p for p in polygon_parts(ring_polygon(r.polygon)) if not p.is_empty]
    if not parts:  # no area (a trace that backtracks onto itself): the vertices' mean
        ring = _ring(r.polygon)
        return (float(ring[:, 0].mean()), float(ring[:, 1].mean())) if len(ring) else (0.0, 0.0)
    poly: ShapelyPolygon = parts[0]
    xmin, ymin, xmax, ymax = poly.bounds
    pole = polylabel(poly, tolerance=max(0.01, min(xmax - xmin, ymax - ymin) / 50))
    centroid = poly.centroid
    # The centroid reads best (a rectangle's pole may lie anywhere on its middle line);
    # keep it unless it is outside or much closer to a wall than the pole.
    if poly.contains(centroid) and (
        poly.exterior.distance(centroid) >= 0.5 * poly.exterior.distance(pole)
    ):
        pole = centroid
    return (float(pole.x), float(pole.y))


def north_direction(doc: Document) -> float:
    """Geographic north in the local frame, radians CCW from +x.

    FORMAT.md: ``georef.rotation_deg`` is how far local +y is turned clockwise from
    north, so north is local +y turned counter-clockwise by that angle.
    """
    rot = (doc.georef or {}).get("rotation_deg", 0.0) or 0.0
    return math.pi / 2 + math.radians(float(rot))


def primitive_bounds(items: list[Primitive]) -> Bounds | None:
    """(xmin, ymin, xmax, ymax) over the primitives' geometry, None when there is none."""
    xs: list[np.ndarray] = []
    for p in items:
        if isinstance(p, Polygon):
            xs.append(p.exterior)
        elif isinstance(p, Polyline):
            xs.append(p.points)
        elif isinstance(p, Line):
            xs.append(np.array([p.a, p.b]))
        elif isinstance(p, Circle | Door):
            c, r = (p.center, p.radius) if isinstance(p, Circle) else (p.at, p.width)
            xs.append(np.array([[c[0] - r, c[1] - r], [c[0] + r, c[1] + r]]))
        else:
            xs.append(np.array([p.at]))
    pts = [a for a in xs if len(a)]
    if not pts:
        return None
    allp = np.concatenate(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


@dataclass(frozen=True)
class DoorShape:
    """A door symbol in world metres: the opening, the open leaf and its swing arc."""

    opening: np.ndarray  # (2, 2): from the hinge across the doorway
    leaf: np.ndarray  # (2, 2): from the hinge to the open leaf's end
    swing: np.ndarray  # (N, 2): quarter circle from the closed to the open leaf end


def door_shape(d: Door, n_arc: int = 16) -> DoorShape:
    """The world geometry of a door symbol (the DXF block DOOR, placed like its INSERT)."""
    h = d.width / 2
    a = np.linspace(0.0, math.pi / 2, n_arc + 1)
    local = {
        "opening": np.array([[-h, 0.0], [h, 0.0]]),
        "leaf": np.array([[-h, 0.0], [-h, d.width]]),
        "swing": np.column_stack([-h + d.width * np.cos(a), d.width * np.sin(a)]),
    }
    c, s = math.cos(d.angle), math.sin(d.angle)
    rot = np.array([[c, s], [-s, c]])  # row vectors: p @ rot turns p by +angle
    return DoorShape(**{k: v @ rot + np.asarray(d.at) for k, v in local.items()})
