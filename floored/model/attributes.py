"""A surveyor's attributes of rooms and doors: what they are called and what they are for.

They are plain keys on the element's JSON object, so a document stays within FORMAT.md
(unknown keys are kept by every reader) and older floored versions keep them too:

- a room in ``map.rooms``: ``name``, ``number`` and ``use`` (strings);
- a door landmark in ``landmarks``: ``door_width`` (metres) and ``door_type``.

Rooms are rebuilt by every solve of the plan, so :func:`carry_room_attributes` copies
them from the old plan's room of the same id to the new one; door landmarks are evidence
and are never rebuilt.
"""

from __future__ import annotations

import math
from typing import Any

from floored.model.elements import FloorMap, Landmark, Room

ROOM_ATTRIBUTES = ("name", "number", "use")
"""The room keys a person edits; each a string, absent when not set."""

DOOR_WIDTH_KEY = "door_width"
DOOR_TYPE_KEY = "door_type"
DEFAULT_DOOR_WIDTH = 0.9
"""Metres: a standard single door leaf, used where a door has no ``door_width``."""
MIN_DOOR_WIDTH = 0.4
MAX_DOOR_WIDTH = 5.0

DOOR_TYPES = ("swinging", "sliding", "revolving", "open", "movablepartition", "shutter")
"""IMDF 1.0's door types (the ones an indoor survey meets), so that an IMDF export needs
no mapping."""

ROOM_USES = (
    "room",
    "office",
    "conferenceroom",
    "classroom",
    "laboratory",
    "kitchen",
    "restroom",
    "storage",
    "serverroom",
    "lobby",
    "lounge",
    "library",
    "mailroom",
    "stairs",
    "elevator",
    "nonpublic",
)
"""Suggested uses, spelt as IMDF 1.0's unit categories. ``use`` is free text: a use not in
this list is kept as written, and IMDF exports it as ``room``."""


def room_attributes(room: Room) -> dict[str, str]:
    """The room's set attributes, by key (only those that are set)."""
    return {k: str(room.extra[k]) for k in ROOM_ATTRIBUTES if room.extra.get(k) not in (None, "")}


def set_room_attribute(room: Room, key: str, value: str | None) -> None:
    """Set (or with None or "" clear) one of :data:`ROOM_ATTRIBUTES`."""
    if key not in ROOM_ATTRIBUTES:
        raise ValueError(f"unknown room attribute {key!r}: expected one of {ROOM_ATTRIBUTES}")
    if value is None or value == "":
        room.extra.pop(key, None)
    else:
        room.extra[key] = str(value)


def door_width(landmark: Landmark | None) -> float:
    """The door's width in metres: its ``door_width`` when valid, else the default."""
    if landmark is None:
        return DEFAULT_DOOR_WIDTH
    value: Any = landmark.extra.get(DOOR_WIDTH_KEY)
    try:
        width = float(value)
    except (TypeError, ValueError):
        return DEFAULT_DOOR_WIDTH
    if not math.isfinite(width) or not MIN_DOOR_WIDTH <= width <= MAX_DOOR_WIDTH:
        return DEFAULT_DOOR_WIDTH
    return width


def door_type(landmark: Landmark | None) -> str | None:
    """The door's type (one of :data:`DOOR_TYPES`), or None when not set or unknown."""
    if landmark is None:
        return None
    value = landmark.extra.get(DOOR_TYPE_KEY)
    return value if value in DOOR_TYPES else None


def set_door_attributes(
    landmark: Landmark, *, width: float | None = None, kind: str | None = None
) -> None:
    """Set a door's width (metres, within the limits) and type; None clears each."""
    if width is None:
        landmark.extra.pop(DOOR_WIDTH_KEY, None)
    else:
        if not (math.isfinite(width) and MIN_DOOR_WIDTH <= width <= MAX_DOOR_WIDTH):
            raise ValueError(
                f"door width {width} m: expected {MIN_DOOR_WIDTH} to {MAX_DOOR_WIDTH} m"
            )
        landmark.extra[DOOR_WIDTH_KEY] = float(width)
    if kind is None:
        landmark.extra.pop(DOOR_TYPE_KEY, None)
    else:
        if kind not in DOOR_TYPES:
            raise ValueError(f"door type {kind!r}: expected one of {', '.join(DOOR_TYPES)}")
        landmark.extra[DOOR_TYPE_KEY] = kind


def carry_room_attributes(old: FloorMap | None, new: FloorMap) -> None:
    """Copy the room attributes of ``old``'s rooms onto ``new``'s rooms of the same id."""
    if old is None:
        return
    by_id = {r.id: r for r in old.rooms}
    for room in new.rooms:
        before = by_id.get(room.id)
        if before is None:
            continue
        for key in ROOM_ATTRIBUTES:
            if key in before.extra and key not in room.extra:
                room.extra[key] = before.extra[key]
