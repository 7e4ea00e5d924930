"""Undoable edits of the surveyor's attributes: room name, number and use; door width
and type (no Qt).

Room attributes live on the plan, so they are :class:`~floored.commands.MapCommand`
edits (made again after a solve, and carried by
:func:`~floored.model.attributes.carry_room_attributes`). Door attributes live on the
door landmark, which is evidence no solve rebuilds, so :class:`SetDoorAttributes` sets
and restores the landmark's keys itself; :class:`SetGeoref` does the same for the
document's ``georef``.
"""

from __future__ import annotations

import copy
from typing import Any

from floored.commands import Command, MapCommand
from floored.model import Document, FloorMap, Landmark, Room
from floored.model.attributes import (
    DOOR_TYPE_KEY,
    DOOR_WIDTH_KEY,
    ROOM_ATTRIBUTES,
    set_door_attributes,
    set_room_attribute,
)

_MISSING = object()


def _room(plan: FloorMap, room_id: str) -> Room:
    for r in plan.rooms:
        if r.id == room_id:
            return r
    raise KeyError(f"no room {room_id!r} in the plan")


def set_room_attributes(room_id: str, values: dict[str, str | None]) -> MapCommand:
    """Set (or, with None or "", clear) some of a room's name, number and use."""
    unknown = set(values) - set(ROOM_ATTRIBUTES)
    if unknown:
        raise ValueError(f"unknown room attributes {sorted(unknown)}")

    def edit(plan: FloorMap) -> None:
        room = _room(plan, room_id)
        for key, value in values.items():
            set_room_attribute(room, key, value)

    said = ", ".join(f"{k} {v!r}" if v else f"no {k}" for k, v in values.items())
    return MapCommand(f"Room {room_id}: {said}", edit)


class SetDoorAttributes(Command):
    """Set a door landmark's width (metres) and type; undo puts back the keys as they
    were (absent keys stay absent, invalid ones come back as written)."""

    def __init__(self, landmark_id: str, width: float | None, kind: str | None):
        self.landmark_id = landmark_id
        self.width = width
        self.kind = kind
        self.text = f"Door {landmark_id}: " + ", ".join(
            [f"{width:.2f} m" if width is not None else "default width", kind or "no type"]
        )
        self._before: dict[str, Any] = {}

    def _landmark(self, doc: Document) -> Landmark:
        for lm in doc.landmarks:
            if lm.id == self.landmark_id:
                return lm
        raise KeyError(f"no landmark {self.landmark_id!r} in the document")

    def do(self, doc: Document) -> None:
        lm = self._landmark(doc)
        self._before = {k: lm.extra.get(k, _MISSING) for k in (DOOR_WIDTH_KEY, DOOR_TYPE_KEY)}
        set_door_attributes(lm, width=self.width, kind=self.kind)

    def undo(self, doc: Document) -> None:
        lm = self._landmark(doc)
        for key, value in self._before.items():
            if value is _MISSING:
                lm.extra.pop(key, None)
            else:
                lm.extra[key] = value


class SetGeoref(Command):
    """Set (or with None remove) the document's ``georef``: where local (0, 0) is on
    Earth and the bearing of local +y (FORMAT.md section 1)."""

    def __init__(self, georef: dict[str, float] | None):
        self.georef = dict(georef) if georef is not None else None
        self.text = (
            "Georeference: "
            f"{georef['origin_lat']:.6f}, {georef['origin_lon']:.6f}, "
            f"bearing {georef.get('rotation_deg', 0.0):.2f}°"
            if georef is not None
            else "Remove the georeference"
        )
        self._before: dict[str, float] | None = None

    def do(self, doc: Document) -> None:
        self._before = copy.deepcopy(doc.georef)
        doc.georef = copy.deepcopy(self.georef)

    def undo(self, doc: Document) -> None:
        doc.georef = copy.deepcopy(self._before)
