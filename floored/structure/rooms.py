"""Room arrangement (paper section IV-C-3): a reshaped room placed at its door.

A room trace starts at the room's door (FORMAT.md), so the trace's first point is the
door's place on the room's outline. The fitted outline is first grown by
``inset``: people walk a few decimetres inside the walls, so a trace's outline is
smaller than its room (the paper notes the false negatives this causes; growing it back
is a choice beyond the paper, 0 turns it off). The outline is then turned and moved so that
its door point lies on the door landmark's current estimate (see :func:`place_room`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from shapely import affinity
from shapely.geometry import Point, Polygon
from shapely.geometry.base import BaseGeometry

from floored.geometry import exterior_ring, overlay_difference, overlay_intersection, polygon_parts
from floored.model import Circle, Room
from floored.structure.shapes import ShapeFit

FLIP_OVERLAP = 0.25
"""Share of a placed room lying in hallways above which other turns are tried."""
DOOR_REACH_M = 0.6
"""A room is entered through its door when the part of it left outside the hallways
comes this close to the door point (as :mod:`floored.checks` and the room arrangement
count it)."""
REACHABLE_KEEP = 0.5
"""...and that part holds at least this share of the room: the arrangement keeps only
the piece at the door, so a room whose door side the hallways cut off to a sliver is
as good as unreachable."""


@dataclass
class Placement:
    """A room outline placed at its door."""

    room: Room
    rotation_deg: float
    overlap_m2: float


def grown_outline(fit: ShapeFit, inset: float) -> Polygon:
    """The fitted outline grown by ``inset`` metres (mitred, so corners stay square)."""
    if fit.shape == "circle" and fit.center is not None and fit.radius is not None:
        return Point(fit.center).buffer(fit.radius + inset, quad_segs=18)
    poly = Polygon(fit.ring)
    if not poly.is_valid:
        poly = poly.buffer(0)
    if inset > 0:
        poly = poly.buffer(inset, join_style="mitre", mitre_limit=3.0)
    parts = polygon_parts(poly)  # a self-crossing turning-point polygon may fall apart
    return parts[0] if parts else Point(fit.ring.mean(axis=0)).buffer(0.5)


def place_room(
    room_id: str,
    door_id: str | None,
    fit: ShapeFit,
    door_point: np.ndarray,
    door_xy: np.ndarray,
    door_turn: float,
    door_phi: float,
    hallways: BaseGeometry,
    rooms: BaseGeometry,
    inset: float,
    need_entry: bool = False,
) -> Placement:
    """Move and turn a fitted room onto its door.

    ``door_turn`` is how far the cues before turned the door's wall (its corrected
    orientation minus the orientation of its best sample, in which frame the trace was
    walked): the room turns with its wall, about the door. A rectangle or polygon is
    then squared to the wall: turned by the least angle that makes its main axes (those
    of its minimum-area rectangle) parallel or perpendicular to the door's wall. That
    stands unless it puts more than ``FLIP_OVERLAP`` of the room into a hallway (a
    room walk is good evidence of which way the room lies from its door, and a big room
    may rightly reach close to a hallway it does not open onto); then, of it and the
    three quarter turns from it, the one with the least overlap with the hallways, then
    with the other rooms, wins (the paper's rule), ties going to the smaller turn.

    Beyond the paper, with ``need_entry`` (the second try for a room that the first left
    with no way in), a turn that leaves the room no way in (:func:`entered`: the hallway
    area cuts the door's side off, so the room lies across a hallway from its door)
    loses to every turn that keeps one, and the least overlap with hallways and rooms
    together decides among them: a wrongly turned room flips to its door's side instead
    of being trimmed to its far half, away from its door.
    """
    outline = grown_outline(fit, inset)
    on_outline = outline.exterior.interpolate(outline.exterior.project(Point(door_point)))
    anchor = np.array([on_outline.x, on_outline.y])
    base = door_turn
    if fit.shape != "circle":
        axis = np.radians(fit.angle_deg) if fit.shape == "rectangle" else _main_axis(outline)
        quarter = np.pi / 2
        base += float(np.mod(door_phi - (axis + door_turn) + quarter / 2, quarter) - quarter / 2)
    turns = [base] if fit.shape == "circle" else [base + k * np.pi / 2 for k in range(4)]

    def candidate(angle: float) -> tuple[tuple, float, float, Polygon]:
        moved = affinity.translate(
            affinity.rotate(outline, angle, origin=(anchor[0], anchor[1]), use_radians=True),
            door_xy[0] - anchor[0],
            door_xy[1] - anchor[1],
        )
        in_hall = _overlap_area(moved, hallways)
        turn = abs(float(np.angle(np.exp(1j * (angle - base)))))
        if need_entry:
            in_rooms = _overlap_area(moved, rooms)
            blocked = not entered(moved, hallways, door_xy, in_hall)
            key: tuple = (blocked, round(in_hall + in_rooms, 3), turn)
        else:  # the rooms' overlap only decides between turns: measured when it does
            key = (round(in_hall, 3), turn)
        return key, in_hall, angle, moved

    # The walked orientation stands unless it puts much of the room into a hallway; the
    # other turns are only measured when it does not.
    first = candidate(turns[0])
    if not need_entry and first[1] <= FLIP_OVERLAP * first[3].area:
        _, in_hall, angle, moved = first
    else:
        candidates = [first] + [candidate(a) for a in turns[1:]]
        if not need_entry:
            candidates = [
                ((k[0], round(_overlap_area(m, rooms), 3), k[1]), h, a, m)
                for k, h, a, m in candidates
            ]
        _, in_hall, angle, moved = min(candidates, key=lambda c: c[0])
    circle = None
    if fit.shape == "circle" and fit.radius is not None:
        c = moved.centroid
        circle = Circle(float(c.x), float(c.y), float(fit.radius + inset))
    room = Room(
        id=room_id, polygon=exterior_ring(moved), shape=fit.shape, door=door_id, circle=circle
    )
    return Placement(room=room, rotation_deg=float(np.degrees(angle)), overlap_m2=in_hall)


def _overlap_area(moved: Polygon, area: BaseGeometry) -> float:
    """The area of ``moved`` inside ``area`` (0 without measuring when they do not meet:
    ``area`` is usually prepared, which makes that test cheap)."""
    if area.is_empty or not area.intersects(moved):
        return 0.0
    return float(overlay_intersection(moved, area).area)


def entered(
    room: Polygon, hallways: BaseGeometry, door_xy: np.ndarray, in_hall: float | None = None
) -> bool:
    """Whether a placed room keeps a way in at its door once the hallway area is cut
    from it (``DOOR_REACH_M``, ``REACHABLE_KEEP``). ``in_hall``: its overlap with the
    hallways, when known (no overlap: nothing to cut)."""
    door = Point(float(door_xy[0]), float(door_xy[1]))
    if hallways.is_empty or in_hall == 0.0:
        return room.distance(door) <= DOOR_REACH_M
    rest = overlay_difference(room, hallways)
    if rest.is_empty or room.area <= 0:
        return False
    kept = sum(p.area for p in polygon_parts(rest) if p.distance(door) <= DOOR_REACH_M)
    return kept >= REACHABLE_KEEP * room.area


def _main_axis(poly: Polygon) -> float:
    """Orientation of the first edge of a polygon's minimum-area rotated rectangle."""
    ring = np.asarray(poly.minimum_rotated_rectangle.exterior.coords)
    edge = ring[1] - ring[0]
    return float(np.arctan2(edge[1], edge[0]))
