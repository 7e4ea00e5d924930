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
from floored.export.sheet import TAG_MM, Sheet, place_sheet
from floored.export.text import display_text
from floored.geometry import circle_ring, polygon_parts, ring_polygon
from floored.mapping.uncorrected import current_map
from floored.model import Document, FloorMap, LandmarkEstimate, Room
from floored.model.attributes import DEFAULT_DOOR_WIDTH, door_width, room_attributes

DOOR_WIDTH = DEFAULT_DOOR_WIDTH
"""Metres: a door's width when its landmark has no ``door_width`` (0.9 m, the common
clear opening); :func:`floored.model.attributes.door_width` gives each door's own."""
LABEL_HEIGHT = 0.25
"""Metres per text line of the raster plan: 2.5 mm on paper at 1:100. A CAD drawing
sizes its labels from its plot scale instead (:class:`CadOptions`)."""
WALL_RUN = "wall-run-{}"
"""The ``source`` of the k-th wall run: runs are derived, no map element has them."""


@dataclass(frozen=True)
class CadOptions:
    """What a CAD drawing adds to the walk: walls ``wall_thickness`` metres thick drawn
    as outlines of wall runs (the plan's wall lines go to the unplotted A-WALL-CNTR), a
    sheet at 1:``scale`` (None: the finest standard scale that fits) and text sized on
    that sheet (room tags 2.5 mm on paper)."""

    wall_thickness: float = 0.15
    scale: int | None = None


Bounds = tuple[float, float, float, float]


@dataclass
class Scene:
    """Everything a backend draws: the primitives and what frames them.

    ``bounds`` (xmin, ymin, xmax, ymax) covers the primitives on layers that are on;
    ``north`` is the direction of geographic north in the local frame (radians CCW
    from +x), pi/2 unless the document's georef turns the frame; ``sheet`` is the
    printed sheet of a CAD drawing (None for the raster plan, which frames itself).
    """

    primitives: list[Primitive] = field(default_factory=list)
    bounds: Bounds | None = None
    north: float = math.pi / 2
    name: str | None = None
    sheet: Sheet | None = None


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


def build_scene(
    doc: Document, fmap: FloorMap | None = None, cad: CadOptions | None = None
) -> Scene:
    """The primitives of ``doc``'s map, back to front, with their bounds and north;
    with ``cad``, walls with thickness, a sheet and text sized for it."""
    m = fmap if fmap is not None else current_map(doc)
    label_at = {r.id: label_point(r) for r in m.rooms}
    areas = list(_areas(m))
    doors = list(_landmarks(doc, m, label_at))
    if cad is None:
        walls: list[Primitive] = [
            Line(L.WALL, w.id, _xy(w.a), _xy(w.b), style=L.STYLES[L.WALL]) for w in m.walls
        ]
    else:
        walls = [
            *_wall_runs(_doors_of(doc, m), areas, doors, cad.wall_thickness),
            *(Line(L.WALL_CNTR, w.id, _xy(w.a), _xy(w.b), style=L.STYLES[L.WALL]) for w in m.walls),
        ]
    traces = list(_traces(doc))
    visible = [p for p in (*areas, *walls, *doors, *traces) if L.LAYERS[p.layer].on]
    bounds = primitive_bounds(visible)
    sheet = place_sheet(bounds, cad.scale) if cad is not None else None
    height = TAG_MM * sheet.m_per_mm if sheet is not None else LABEL_HEIGHT
    prims = [*areas, *walls, *doors, *_labels(m, label_at, height), *traces]
    name = display_text(doc.name) if doc.name is not None else None
    return Scene(prims, bounds, north_direction(doc), name, sheet)


def _doors_of(doc: Document, m: FloorMap) -> dict[str, list[str]]:
    """Room id -> its door landmarks, by :func:`_door_rooms` (the rule the occupancy map's
    ``room_doors`` also follows), for the map being drawn."""
    kinds = {lm.id: lm.kind for lm in doc.landmarks}
    out: dict[str, list[str]] = {}
    for door, room in _door_rooms(doc, m).items():
        if kinds.get(door) == "door":
            out.setdefault(room, []).append(door)
    return out


def _wall_runs(
    doors_of: dict[str, list[str]],
    areas: list[Primitive],
    doors: list[Primitive],
    thickness: float,
) -> Iterator[Primitive]:
    """The wall runs round the free space (:mod:`floored.export.walls`), as polygons."""
    from floored.export.walls import wall_runs

    halls, rooms = [], {}
    for p in areas:
        if isinstance(p, Polygon) and p.layer == L.HALL:
            halls.append(ring_polygon(p.exterior, p.holes))
        elif isinstance(p, Polygon) and p.layer == L.ROOM:
            rooms[p.source] = ring_polygon(p.exterior, p.holes)
        elif isinstance(p, Circle):
            rooms[p.source] = ring_polygon(_ring(circle_ring(*p.center, p.radius)))
    at = {d.source: (*d.at, d.width, d.angle) for d in doors if isinstance(d, Door)}
    style = L.STYLES[L.WALL]
    for k, run in enumerate(wall_runs(halls, rooms, at, doors_of, thickness)):
        holes = tuple(np.asarray(h.coords)[:-1] for h in run.interiors)
        yield Polygon(
            L.WALL, WALL_RUN.format(k + 1), np.asarray(run.exterior.coords)[:-1], holes, style
        )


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
    by_id = {lm.id: lm for lm in doc.landmarks}
    door_room = _door_rooms(doc, m)
    for e in m.landmarks:
        at = (float(e.x), float(e.y))
        lm = by_id.get(e.id)
        kind = lm.kind if lm is not None else "other"
        if kind == "door":
            angle = door_angle(e, label_at.get(door_room.get(e.id, "")))
            yield Door(L.DOOR, e.id, at, angle, door_width(lm), style=L.STYLES[L.DOOR])
        else:
            yield Point(L.LANDMARK, e.id, at, kind, style=L.STYLES[L.LANDMARK])


def _labels(
    m: FloorMap, label_at: dict[str, tuple[float, float]], height: float
) -> Iterator[Primitive]:
    """Each room's tag: its number (the id when it has none), its name when set, and its
    area in m², shown as :func:`display_text` shows text; ``fields`` carry the room
    schedule's NUMBER, NAME, USE and AREA (m², one decimal) for CAD."""
    for r in m.rooms:
        attrs = room_attributes(r)
        number = display_text(attrs.get("number", r.id))
        name = display_text(attrs["name"]) if "name" in attrs else None
        area = f"{room_area(r):.1f}"
        lines = (number, *([name] if name else []), f"{area} m²")
        fields = (
            ("NUMBER", number),
            ("NAME", name or ""),
            ("USE", display_text(attrs.get("use", ""))),
            ("AREA", area),
        )
        style = L.STYLES[L.TEXT]
        yield Text(L.TEXT, r.id, label_at[r.id], lines, height, style=style, fields=fields)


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
