"""Occupancy map backend (OpenCV): a trinary grid a ROS map_server / Nav2 loads as it is.

Free (255, white) is the plan's free space: the union of its hallways and rooms.
Occupied (0, black) is drawn only on that free space's boundary: round the hallway
network (hallways that meet or touch are one area, so no line crosses a junction) and
round each room, which the hallway and its neighbours are walled off from but for an
opening at each of its doors. Unknown (205, grey) is everything else, never walked.
These are the values ROS's map_saver writes. The plan's wall lines are not drawn: they
are hallway sides that run on across junctions, and the hallway boundary already holds
them.

A door opens where its room's boundary lies on (or within :data:`DOOR_REACH` of) the
hallways, at the point of that stretch nearest the door's estimate, :data:`DOOR_WIDTH`
wide, so a door estimate off the room's edge still opens its room onto the hallway
beside it. A room whose boundary comes nowhere near a hallway stays closed: that plan's
topology is wrong, and the map draws what the plan says. A door of no room (an
entrance) is cut through whatever wall lies at its estimate.

``robot_radius`` inflates the occupied cells into the free ones by that many metres, as
a costmap's inflation does, so a planner may treat the robot as a point. Beside the PNG
go an ESRI world file (.pgw) and a map_server YAML whose ``origin`` is the lower left
corner of the lower left pixel.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np
import shapely
from shapely.geometry import LineString
from shapely.geometry import Point as ShapelyPoint
from shapely.geometry.base import BaseGeometry

from floored.checks import DOOR_REACH, HALLWAY_JOIN
from floored.errors import InputError
from floored.export.backend import Backend
from floored.export.drawing import DOOR_WIDTH, Scene, door_shape, render
from floored.export.frame import Frame, make_frame
from floored.export.layers import HALL, ROOM
from floored.export.primitives import Circle, Door, Line, Polygon
from floored.geometry import polygon_parts, ring_polygon, union
from floored.mapping.uncorrected import current_map
from floored.model import Document

FREE, OCCUPIED, UNKNOWN = 255, 0, 205
WALL_THICKNESS = 0.10
"""Metres drawn as occupied along every boundary; at least two pixels, so that the
pixel holding the true boundary is occupied however it meets the grid."""
SHIFT = 4
"""Fixed-point fraction bits for OpenCV drawing: 1/16 pixel precision."""
OCCUPIED_THRESH, FREE_THRESH = 0.65, 0.196
"""map_server's trinary thresholds on p = (255 - value) / 255 (negate: 0)."""
JOIN = 2 * HALLWAY_JOIN
"""Metres: hallways closer than this are one area (a morphological closing), the
tolerance :mod:`floored.checks` counts hallway parts with; a spur that stops a few
centimetres short of the hallway it meets is still open onto it."""
STEP = 0.05
"""Metres between the points of a room's boundary tried as a door's centre."""

__all__ = [
    "DOOR_REACH",
    "DOOR_WIDTH",
    "FREE",
    "OCCUPIED",
    "UNKNOWN",
    "WALL_THICKNESS",
    "FreeSpace",
    "OccupancyBackend",
    "OccupancyFiles",
    "Opening",
    "free_space",
    "render_occupancy",
    "room_doors",
    "ros_yaml",
]


@dataclass(frozen=True)
class OccupancyFiles:
    """The encoded occupancy map and its two sidecar files."""

    png: bytes
    pgw: bytes
    yaml: bytes
    frame: Frame


@dataclass(frozen=True)
class Opening:
    """A doorway: ``line`` runs along the room's boundary, ``depth`` metres are freed to
    each side of it (across the wall and any gap to the hallway)."""

    room: str
    door: str
    line: LineString
    depth: float


@dataclass
class FreeSpace:
    """The free space in world metres: the hallway network as one area, each room
    without the hallways, the doorways, and the rooms whose doors could not open."""

    hallways: BaseGeometry
    rooms: dict[str, BaseGeometry] = field(default_factory=dict)
    openings: list[Opening] = field(default_factory=list)
    closed: list[str] = field(default_factory=list)


def room_doors(doc: Document) -> dict[str, list[str]]:
    """Room id -> the door landmarks that open into it, by the drawing walk's rule: a
    landmark's own ``room`` first, else the room that names it as its ``door``."""
    m = current_map(doc)
    door_room = {r.door: r.id for r in m.rooms if r.door}
    door_room.update({lm.id: lm.room for lm in doc.landmarks if lm.room})
    kinds = {lm.id: lm.kind for lm in doc.landmarks}
    out: dict[str, list[str]] = {}
    for door, room in door_room.items():
        if kinds.get(door) == "door":
            out.setdefault(room, []).append(door)
    return out


def free_space(
    hallways: Sequence[BaseGeometry],
    rooms: Mapping[str, BaseGeometry],
    doors: Mapping[str, tuple[float, float, float]],
    doors_of: Mapping[str, Sequence[str]],
    wall: float = WALL_THICKNESS,
) -> FreeSpace:
    """Lay out the free space and cut a doorway for each room's doors.

    ``doors`` maps a door id to (x, y, width) in metres, ``doors_of`` a room id to its
    door ids; ``wall`` is the drawn wall thickness, which each doorway clears.
    """
    hall = union(hallways)
    if not hall.is_empty:
        hall = hall.buffer(JOIN / 2, join_style="mitre").buffer(-JOIN / 2, join_style="mitre")
    space = FreeSpace(hall)
    # A room outline of no area has nothing to free or wall.
    items = [(rid, geom) for rid, geom in rooms.items() if not geom.is_empty]
    if not items:
        return space
    # The overlays run over all rooms at once (shapely's array functions), which halves
    # the layout of a 500-room floor; the results are the per-room ones.
    geoms = np.array([geom for _, geom in items], dtype=object)
    nears = np.array([_near(hall, g) if not hall.is_empty else hall for g in geoms], dtype=object)
    empty = shapely.is_empty(nears)
    cells = geoms.copy()
    cells[~empty] = shapely.difference(geoms[~empty], nears[~empty])
    # Slivers and spikes (a room outline that runs out along a wall and back) have
    # no room in them for a door or a robot: an opening by HALLWAY_JOIN drops them.
    opened = _opened(cells)
    for (rid, _geom), cell, near, open_cell in zip(items, cells, nears, opened, strict=True):
        parts = polygon_parts(open_cell) or polygon_parts(cell)
        if not parts:
            continue
        space.rooms[rid] = parts[0] if len(parts) == 1 else union(parts)
        for did in doors_of.get(rid, ()):
            if did not in doors:
                continue
            opening = _opening(rid, did, parts[0], near, doors[did], wall)
            if opening is None:
                space.closed.append(rid)
            else:
                space.openings.append(opening)
    return space


def _near(hall: BaseGeometry, geom: BaseGeometry) -> BaseGeometry:
    """The hallways within a metre of ``geom``'s box: all that a difference with
    ``geom`` and a distance up to DOOR_REACH from its outline need, far cheaper to
    overlay than a whole floor's network."""
    xmin, ymin, xmax, ymax = geom.bounds
    part = shapely.clip_by_rect(hall, xmin - 1, ymin - 1, xmax + 1, ymax + 1)
    return part if part.is_valid else shapely.make_valid(part)


def _opened(geoms: np.ndarray) -> np.ndarray:
    """Each of ``geoms`` without its parts narrower than twice HALLWAY_JOIN."""
    kw = {"quad_segs": 16, "join_style": "mitre"}
    return shapely.buffer(shapely.buffer(geoms, -HALLWAY_JOIN, **kw), HALLWAY_JOIN, **kw)


def _opening(
    rid: str,
    did: str,
    cell: BaseGeometry,
    hall: BaseGeometry,
    door: tuple[float, float, float],
    wall: float,
) -> Opening | None:
    """The doorway of door ``did`` on ``cell``'s outline, None when no part of the outline
    lies within DOOR_REACH of ``hall`` (the hallways near the room, :func:`_near`)."""
    if hall.is_empty:
        return None
    ring = np.asarray(cell.exterior.coords)
    along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(ring, axis=0).T))])
    length = float(along[-1])
    n = max(8, math.ceil(length / STEP))
    s = np.arange(n) * (length / n)
    xy = np.column_stack([np.interp(s, along, ring[:, 0]), np.interp(s, along, ring[:, 1])])
    # Only the points within DOOR_REACH of the hallways' box can be within reach of them
    # (most of a room's outline is not): GEOS tests just those, exactly.
    xmin, ymin, xmax, ymax = hall.bounds
    gap = np.hypot(
        np.maximum(np.maximum(xmin - xy[:, 0], xy[:, 0] - xmax), 0.0),
        np.maximum(np.maximum(ymin - xy[:, 1], xy[:, 1] - ymax), 0.0),
    )
    near = np.zeros(n, dtype=bool)
    maybe = np.flatnonzero(gap <= DOOR_REACH * (1 + 1e-9))
    near[maybe] = shapely.dwithin(hall, shapely.points(xy[maybe]), DOOR_REACH)
    if not near.any():
        return None
    x, y, width = door
    half = min(max(1, round(width / 2 / (length / n))), (n - 1) // 2)
    # Centres whose whole opening lies along the hallway, when there are any; else any
    # point of the outline within reach (a narrow contact opens as far as it goes).
    window = np.ones(2 * half + 1, dtype=int)
    padded = np.concatenate([near[-half:], near, near[:half]]).astype(int)
    whole = np.convolve(padded, window, "valid")
    ok = whole == window.size if (whole == window.size).any() else near
    d2 = (xy[:, 0] - x) ** 2 + (xy[:, 1] - y) ** 2
    centre = int(np.flatnonzero(ok)[np.argmin(d2[ok])])
    run = [centre]
    for step in (-1, 1):
        k = centre
        for _ in range(half):
            k = (k + step) % n
            if not near[k]:
                break
            run.append(k)
    idx = sorted(run, key=lambda k: (k - centre + n // 2) % n)
    line_xy = xy[idx]
    if len(line_xy) < 2:  # a single point of contact: a short stub across it
        line_xy = np.array([xy[(centre - 1) % n], xy[(centre + 1) % n]])
    depth = float(shapely.distance(hall, shapely.points(xy[idx])).max()) + wall
    return Opening(rid, did, LineString(line_xy), depth)


class OccupancyBackend(Backend):
    """Collects hallways, rooms and doors, and rasterises their free space on
    :meth:`finish`: free areas, then their outlines as occupied, then the doorways
    carved free again, then the inflation by ``robot_radius``.

    ``doors_of`` maps a room id to its door landmark ids (:func:`room_doors`); doors of
    no room in it are cut at their estimate.
    """

    def __init__(
        self,
        frame: Frame,
        doors_of: Mapping[str, Sequence[str]] | None = None,
        robot_radius: float = 0.0,
    ) -> None:
        self.frame = frame
        self.doors_of = dict(doors_of or {})
        self.robot_radius = robot_radius
        self.image = np.full((frame.height, frame.width), UNKNOWN, dtype=np.uint8)
        self.thickness = max(2, round(WALL_THICKNESS / frame.res))
        self.hallways: list[BaseGeometry] = []
        self.rooms: dict[str, BaseGeometry] = {}
        self.doors: list[Door] = []
        self.space: FreeSpace | None = None

    def _px(self, xy: np.ndarray) -> np.ndarray:
        """World metres to OpenCV fixed-point pixels (integer coordinates are pixel centres)."""
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        f = self.frame
        cols = (xy[:, 0] - f.x0) / f.res - 0.5
        rows = (f.ytop - xy[:, 1]) / f.res - 0.5
        return np.round(np.column_stack([cols, rows]) * (1 << SHIFT)).astype(np.int32)

    def _rings(self, geom: BaseGeometry) -> list[list[np.ndarray]]:
        """Per polygon part: its exterior and holes in fixed-point pixels."""
        out = []
        for poly in polygon_parts(geom):
            rings = [poly.exterior, *poly.interiors]
            out.append([self._px(np.asarray(r.coords)[:-1]) for r in rings if len(r.coords) > 3])
        return [r for r in out if r]

    def draw_polygon(self, item: Polygon) -> None:
        if item.layer == HALL:
            self.hallways.append(ring_polygon(item.exterior, item.holes))
        elif item.layer == ROOM:
            self._add_room(item.source, ring_polygon(item.exterior, item.holes))

    def draw_circle(self, item: Circle) -> None:
        # Chord error below a quarter pixel.
        segs = max(16, math.ceil(math.pi / 4 * math.sqrt(2 * item.radius / self.frame.res)))
        self._add_room(item.source, ShapelyPoint(item.center).buffer(item.radius, segs))

    def _add_room(self, rid: str, geom: BaseGeometry) -> None:
        old = self.rooms.get(rid)
        self.rooms[rid] = geom if old is None else union([old, geom])

    def draw_line(self, item: Line) -> None:
        """Not drawn: walls are the free space's boundary (see the module's docstring)."""

    def draw_door(self, item: Door) -> None:
        self.doors.append(item)

    def finish(self) -> None:
        img, t = self.image, self.thickness
        wall = (t + 1) * self.frame.res
        of_room = {d for ds in self.doors_of.values() for d in ds}
        doors = {d.source: (d.at[0], d.at[1], d.width) for d in self.doors}
        space = free_space(self.hallways, self.rooms, doors, self.doors_of, wall)
        self.space = space
        areas = self._rings(space.hallways)
        for geom in space.rooms.values():
            areas.extend(self._rings(geom))
        for rings in areas:
            cv2.fillPoly(img, rings, FREE, cv2.LINE_8, SHIFT)
        for rings in areas:
            cv2.polylines(img, rings, True, OCCUPIED, t, cv2.LINE_8, SHIFT)
        for o in space.openings:
            strip = o.line.buffer(o.depth, cap_style="flat")
            for rings in self._rings(strip):
                cv2.fillPoly(img, rings, FREE, cv2.LINE_8, SHIFT)
        for d in self.doors:
            if d.source not in of_room:
                self._carve(d)
        if self.robot_radius > 0:
            inflate(img, self.robot_radius / self.frame.res)

    def _carve(self, d: Door) -> None:
        """Free a door of no room at its estimate: the opening's length, a wall thickness
        and a pixel to each side."""
        shape = door_shape(d)
        a, b = shape.opening
        u = (b - a) / max(np.linalg.norm(b - a), 1e-12)
        n = np.array([-u[1], u[0]]) * (self.thickness + 1) * self.frame.res
        quad = np.array([a - n, b - n, b + n, a + n])
        cv2.fillPoly(self.image, [self._px(quad)], FREE, cv2.LINE_8, SHIFT)


def inflate(img: np.ndarray, radius_px: float) -> None:
    """Mark as occupied every free cell whose centre lies within ``radius_px`` pixels of
    an occupied cell's centre (a disk; unknown cells stay unknown), in place."""
    r = int(math.floor(radius_px))
    if r < 1:
        return
    yy, xx = np.mgrid[-r : r + 1, -r : r + 1]
    disk = ((xx * xx + yy * yy) <= radius_px * radius_px).astype(np.uint8)
    grown = cv2.dilate((img == OCCUPIED).astype(np.uint8), disk) > 0
    img[grown & (img == FREE)] = OCCUPIED


def render_occupancy(
    scene: Scene,
    image_name: str,
    resolution: float,
    margin: float,
    *,
    doors_of: Mapping[str, Sequence[str]] | None = None,
    robot_radius: float = 0.0,
) -> OccupancyFiles:
    """Rasterise ``scene`` as an occupancy map; ``image_name`` is what the YAML points to,
    ``doors_of`` each room's doors (:func:`room_doors`), ``robot_radius`` the inflation
    in metres (0: none)."""
    frame = make_frame(scene.bounds, resolution, margin)
    backend = OccupancyBackend(frame, doors_of, robot_radius)
    render(scene, backend, visible_only=True)
    ok, png = cv2.imencode(".png", backend.image)
    if not ok:  # pragma: no cover - OpenCV fails only on memory exhaustion
        raise InputError("could not encode the occupancy map as PNG")
    return OccupancyFiles(
        png.tobytes(), frame.world_file().encode(), ros_yaml(frame, image_name).encode(), frame
    )


def ros_yaml(frame: Frame, image_name: str) -> str:
    """A ROS map_server map description for the PNG beside it."""
    return (
        f"image: {json.dumps(image_name)}\n"
        "mode: trinary\n"
        f"resolution: {frame.res:.10g}\n"
        f"origin: [{frame.x0:.10g}, {frame.ybottom:.10g}, 0.0]\n"
        "negate: 0\n"
        f"occupied_thresh: {OCCUPIED_THRESH}\n"
        f"free_thresh: {FREE_THRESH}\n"
    )
