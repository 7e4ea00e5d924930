"""The editor's direct edits as undoable model commands (no Qt).

Each function returns a :class:`~floored.commands.MapCommand` whose edit finds its
element by id in the plan it is given, so the same command is exact on do, undo and
redo, and works on a raw input's first edit (which starts from the uncorrected map).
"""

from __future__ import annotations

import math

import numpy as np

from floored.commands import MapCommand
from floored.model import FloorMap, Room, Wall, transform_map


def _room(plan: FloorMap, room_id: str) -> Room:
    for r in plan.rooms:
        if r.id == room_id:
            return r
    raise KeyError(f"no room {room_id!r} in the plan")


def _wall(plan: FloorMap, wall_id: str) -> Wall:
    for w in plan.walls:
        if w.id == wall_id:
            return w
    raise KeyError(f"no wall {wall_id!r} in the plan")


def move_room(room_id: str, dx: float, dy: float) -> MapCommand:
    """Translate a room by (dx, dy) metres."""

    def edit(plan: FloorMap) -> None:
        _room(plan, room_id)  # a KeyError when the room is gone
        transform_map(plan, shift=(dx, dy), only={("room", room_id)})

    return MapCommand(f"Move room {room_id} by ({dx:+.2f}, {dy:+.2f}) m", edit)


def rotate_room(room_id: str, angle: float, cx: float, cy: float) -> MapCommand:
    """Turn a room by ``angle`` radians counter-clockwise about (cx, cy)."""

    def edit(plan: FloorMap) -> None:
        _room(plan, room_id)  # a KeyError when the room is gone
        transform_map(plan, angle=angle, about=(cx, cy), only={("room", room_id)})

    return MapCommand(f"Rotate room {room_id} by {math.degrees(angle):+.1f}°", edit)


def move_room_vertex(room_id: str, index: int, x: float, y: float) -> MapCommand:
    """Move one vertex of a room's outline; a circle becomes a polygon."""

    def edit(plan: FloorMap) -> None:
        room = _room(plan, room_id)
        polygon = np.array(room.polygon, dtype=np.float64)
        polygon[index] = (x, y)
        room.polygon = polygon
        if room.circle is not None:
            room.circle = None
            room.shape = "polygon"

    return MapCommand(f"Move vertex {index} of room {room_id}", edit)


def delete_room(room_id: str) -> MapCommand:
    """Remove a room from the plan."""

    def edit(plan: FloorMap) -> None:
        room = _room(plan, room_id)
        plan.rooms.remove(room)

    return MapCommand(f"Delete room {room_id}", edit)


def move_wall_end(wall_id: str, end: str, x: float, y: float) -> MapCommand:
    """Move end ``"a"`` or ``"b"`` of a wall to (x, y)."""
    if end not in ("a", "b"):
        raise ValueError(f"a wall end is 'a' or 'b', not {end!r}")

    def edit(plan: FloorMap) -> None:
        setattr(_wall(plan, wall_id), end, (float(x), float(y)))

    return MapCommand(f"Move end {end} of wall {wall_id}", edit)


def move_wall(wall_id: str, dx: float, dy: float) -> MapCommand:
    """Translate a whole wall by (dx, dy) metres."""

    def edit(plan: FloorMap) -> None:
        _wall(plan, wall_id)  # a KeyError when the wall is gone
        transform_map(plan, shift=(dx, dy), only={("wall", wall_id)})

    return MapCommand(f"Move wall {wall_id} by ({dx:+.2f}, {dy:+.2f}) m", edit)


def delete_wall(wall_id: str) -> MapCommand:
    """Remove a wall from the plan, and from the hallways that name it."""

    def edit(plan: FloorMap) -> None:
        plan.walls.remove(_wall(plan, wall_id))
        for hallway in plan.hallways:
            if wall_id in hallway.walls:
                hallway.walls = [w for w in hallway.walls if w != wall_id]

    return MapCommand(f"Delete wall {wall_id}", edit)
