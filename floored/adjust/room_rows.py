"""Room rows on the solved plan: rooms along one side of a hallway share a back wall.

An accepted :class:`~floored.adjust.constraints.RoomRow` names rooms whose doors open,
one after the other, onto one side of a straight hallway. Once the rooms are placed at
their doors and arranged as a set (:mod:`floored.structure.room_set`: no overlaps,
neighbours share the cut between them as a wall), :func:`with_room_rows` places each
room of a row again (:func:`apply_room_rows`) as the rectangle, in the frame of its
hallway's *solved* centreline, that runs

- across the hallway: from the hallway's wall on the row's side to the row's common
  back wall, ``depth`` behind that wall;
- along the hallway: over the room's extent as arranged (measured across the room
  at a quarter, half and three quarters of its depth, :func:`along_extent`, so the
  walls it shares with its neighbours stay about where they were);
  with a common ``width``, the row's rooms are instead tiled at that module width, in
  the order of their places along the hallway, the whole row shifted to the place that
  moves their centres least (least squares);

and arranges the rooms again, so that a back wall that now reaches into a hallway or
a room behind loses that area there: no room overlaps another or a hallway because of
a row, and the arrangement's reachability rule (a room keeps the piece at its door)
holds as before.

Rules that keep the plan sound (per room; a room that fails one keeps its place):

- a circle stays a circle, and a room the plan no longer has, or whose outline lies on
  the other side of the hallway, is left alone;
- a room whose new outline would leave its door (``entered``: the part outside the
  hallways within ``DOOR_REACH_M`` of the door holds half the room) keeps its own
  extent along the hallway (tiling would move it off its door) and, failing that too,
  its arranged outline;
- a row whose rooms mostly lie on the other side than the one it was accepted for
  (the hallway turned by a later constraint) is not applied at all.

Rows apply in key order and a room takes the first row that names it, so the plan is a
function of the accepted set, whatever the order of acceptance; without rows the plan
is exactly the one arranged once, so taking the last row back restores it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.polygon import orient

from floored.adjust.constraints import Constraint, RoomRow
from floored.adjust.solver import HallwayFit
from floored.geometry import exterior_ring, overlay_intersection, room_polygon
from floored.model import Room
from floored.structure.room_set import ArrangedRooms, arrange_rooms
from floored.structure.rooms import entered


def _frame(h: HallwayFit, poly: Polygon) -> np.ndarray:
    """A polygon's vertices in the hallway's frame: (along, across) its centreline."""
    xy = np.asarray(poly.exterior.coords)[:-1] - h.origin()
    return np.column_stack([xy @ h.direction(), xy @ h.normal()])


EXTENT_AT = (0.25, 0.5, 0.75)
"""A room's extent along its hallway is measured across its outline at these shares of
its depth, and the medians of the ends taken: not its projection, which a room turned a
little against its hallway widens by its depth times the angle (a cut wall shared with a
neighbour then counts on both sides of it)."""


def along_extent(st: np.ndarray) -> tuple[float, float]:
    """Where a room (its outline's vertices in its hallway's frame, see :func:`_frame`)
    starts and ends along the hallway (``EXTENT_AT``)."""
    ring = Polygon(st)
    ring = ring if ring.is_valid else ring.buffer(0)
    lo_t, hi_t = float(st[:, 1].min()), float(st[:, 1].max())
    s_lo, s_hi = float(st[:, 0].min()) - 1.0, float(st[:, 0].max()) + 1.0
    starts, ends = [], []
    for f in EXTENT_AT:
        t = lo_t + f * (hi_t - lo_t)
        cut = overlay_intersection(ring, shapely.LineString([(s_lo, t), (s_hi, t)]))
        if not cut.is_empty:
            x0, _, x1, _ = cut.bounds
            starts.append(x0)
            ends.append(x1)
    if not starts:
        return float(st[:, 0].min()), float(st[:, 0].max())
    return float(np.median(starts)), float(np.median(ends))


def row_rectangle(h: HallwayFit, side: int, depth: float, s0: float, s1: float) -> Polygon:
    """The room of a row from ``s0`` to ``s1`` along hallway ``h``'s centreline, between
    its wall on ``side`` and the back wall ``depth`` behind it (counter-clockwise)."""
    near = side * 0.5 * h.width
    back = side * (0.5 * h.width + depth)
    o, u, n = h.origin(), h.direction(), h.normal()
    ring = [o + s * u + t * n for s, t in ((s0, near), (s1, near), (s1, back), (s0, back))]
    return orient(Polygon(ring))


def tiled(centres: list[float], width: float) -> list[tuple[float, float]]:
    """Extents along the hallway of rooms at ``centres`` (in order along it) tiled at
    ``width``: room k at a + k * width, a the least-squares fit of the centres."""
    k = np.arange(len(centres))
    a = float(np.mean(np.asarray(centres) - (k + 0.5) * width))
    return [(a + i * width, a + (i + 1) * width) for i in range(len(centres))]


def apply_room_rows(
    rooms: list[Room],
    constraints: list[Constraint],
    hallways: dict[str, HallwayFit],
    hall_area: shapely.Geometry,
    doors: dict[str, tuple[float, float]],
) -> list[Room]:
    """``rooms`` (as arranged) with every accepted row of ``constraints`` applied (see
    the module's docstring); rooms in no row are returned as they are (the same
    objects). ``hallways``: the solved straight hallways by segment id; ``doors``: the
    doors' places in the plan."""
    rows = sorted((c for c in constraints if isinstance(c, RoomRow)), key=lambda c: c.key)
    if not rows:
        return rooms
    out = list(rooms)
    index = {r.id: k for k, r in enumerate(out)}
    done: set[str] = set()
    for row in rows:
        h = hallways.get(row.segment)
        if h is None or row.depth <= 0:
            continue
        members, candidates = [], 0  # members: (index, extent along the hallway)
        for room_id in row.rooms:
            k = index.get(room_id)
            if k is None or room_id in done or out[k].shape == "circle":
                continue
            poly = room_polygon(out[k])
            if not isinstance(poly, Polygon) or poly.is_empty:
                continue
            candidates += 1
            st = _frame(h, poly)
            across = (np.asarray(poly.centroid.coords[0]) - h.origin()) @ h.normal()
            if np.sign(across) == row.side:
                members.append((k, along_extent(st)))
        if 2 * len(members) <= candidates:
            continue  # the row's rooms mostly lie elsewhere now: not this row any more
        members.sort(key=lambda m: m[1][0] + m[1][1])
        extents = [m[1] for m in members]
        if row.width is not None and row.width > 0 and len(members) >= 2:
            tiles = tiled([0.5 * (s0 + s1) for s0, s1 in extents], row.width)
        else:
            tiles = extents
        for (k, own), tile in zip(members, tiles, strict=True):
            room = out[k]
            door = doors.get(room.door or "")
            for s0, s1 in dict.fromkeys([tile, own]):  # the tile, else its own extent
                poly = row_rectangle(h, row.side, row.depth, s0, s1)
                if door is None or entered(poly, hall_area, np.asarray(door)):
                    out[k] = replace(
                        room, polygon=exterior_ring(poly), shape="rectangle", circle=None
                    )
                    break
            done.add(room.id)
    return out


def with_room_rows(
    arranged: ArrangedRooms,
    constraints: list[Constraint],
    hallways: dict[str, HallwayFit],
    hall_area: shapely.Geometry,
    doors: dict[str, tuple[float, float]],
) -> ArrangedRooms:
    """The arranged rooms with the accepted rows applied and arranged again (see the
    module's docstring); ``arranged`` itself when no row changes a room. The issues are
    the second arrangement's, and the first's about rooms no row changed (those it
    left out among them)."""
    rooms = apply_room_rows(arranged.rooms, constraints, hallways, hall_area, doors)
    changed = {a.id for a, b in zip(arranged.rooms, rooms, strict=True) if a is not b}
    if not changed:
        return arranged
    again = arrange_rooms(rooms, hall_area, doors=doors)
    issues = [i for i in arranged.issues if i.room not in changed] + again.issues
    return ArrangedRooms(again.rooms, sorted(issues, key=lambda i: i.room), again.shared_walls)
