"""Read a FORMAT.md ``truth`` section into the arrays the simulator works on."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from floored.sim.geometry import Rect, min_rotated_rect, ring
from floored.sim.sightings import TruthLandmarks
from floored.sim.walls import landmark_wall, wall_pieces

KINDS = ("door", "poster", "other")


@dataclass(frozen=True)
class Room:
    """A truth room: id, counter-clockwise ring and the index of its door landmark."""

    id: str
    ring: np.ndarray
    door: int


@dataclass(frozen=True)
class Floor:
    """A truth floor: landmark ids/kinds/attributes, hallway rectangles and rooms."""

    ids: list[str]
    kinds: list[str]
    door_room: dict[int, str]
    landmarks: TruthLandmarks
    hallways: list[Rect]
    rooms: list[Room]


def read_floor(truth: dict) -> Floor:
    """Parse a truth section; a landmark without ``kind`` is a door if some room names it.

    Hallways may be any polygon: each is walked along its minimum rotated rectangle.
    """
    lms = truth.get("landmarks", [])
    ids = [str(lm["id"]) for lm in lms]
    index = {lid: i for i, lid in enumerate(ids)}
    rooms, door_room = [], {}
    for r in truth.get("rooms", []):
        door = index.get(str(r.get("door")))
        if door is None:
            continue
        rooms.append(Room(str(r["id"]), ring(r["polygon"]), door))
        door_room.setdefault(door, str(r["id"]))
    kinds = []
    for i, lm in enumerate(lms):
        kind = lm.get("kind")
        kinds.append(kind if kind in KINDS else ("door" if i in door_room else "poster"))
    hallways = [min_rotated_rect(ring(h["polygon"])) for h in truth.get("hallways", [])]
    xy = np.array([[float(lm["x"]), float(lm["y"])] for lm in lms], dtype=float).reshape(-1, 2)
    phi = np.array([float(lm.get("phi", 0.0)) for lm in lms]) % np.pi
    pieces = wall_pieces(hallways)
    walls = [landmark_wall(pieces, x, y, p) for (x, y), p in zip(xy, phi)]
    wl = np.array([w[0] for w in walls])
    wr = np.array([w[1] for w in walls])
    return Floor(ids, kinds, door_room, TruthLandmarks(xy, phi, wl, wr), hallways, rooms)
