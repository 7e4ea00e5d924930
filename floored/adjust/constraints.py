"""The constraints that accepted proposals become (the structure cues propose them).

Each is a small frozen record with a stable ``key`` (the proposal's key) and a JSON form,
so that the accepted set is saved with the document and the plan can be solved again
from it. The plan is a function of the evidence and the *set* of accepted constraints,
never of the order they were accepted in.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

HALLWAY_SIDES = ((-1, "R"), (1, "L"))
"""A straight hallway's two walls: side (-1 right, +1 left of its direction) and tag."""


def hallway_wall_id(segment: str, tag: str) -> str:
    """The plan's id of a straight hallway's wall (``tag`` from ``HALLWAY_SIDES``)."""
    return f"W{segment}{tag}"


@dataclass(frozen=True)
class HallwayStraight:
    """A hallway segment is straight, of width ``width`` (prior, with ``width_sd``)."""

    key: str
    segment: str
    width: float
    width_sd: float
    kind: str = field(default="hallway", init=False)


@dataclass(frozen=True)
class WallLine:
    """Landmarks lie on one straight wall: the voted line (``phi``, ``d``) in the input
    frame, on side ``side`` (-1 right, +1 left) of hallway ``segment``, or a free wall
    of its own when ``segment`` is None."""

    key: str
    landmarks: tuple[str, ...]
    phi: float
    d: float
    segment: str | None = None
    side: int = 0
    kind: str = field(default="wall", init=False)


@dataclass(frozen=True)
class Angle:
    """Two hallway segments meet at ``angle_deg`` (90 for a right angle; 45 or 135 for a
    diagonal): the orientation of ``b`` minus that of ``a`` is ``turn_deg`` modulo 180."""

    key: str
    a: str
    b: str
    angle_deg: float
    turn_deg: float
    point: tuple[float, float] = (0.0, 0.0)
    kind: str = field(default="angle", init=False)


@dataclass(frozen=True)
class Through:
    """Two straight hallway segments are one corridor through ``point``, where they meet:
    parallel, on one centreline (:mod:`floored.adjust.through`)."""

    key: str
    a: str
    b: str
    point: tuple[float, float] = (0.0, 0.0)
    kind: str = field(default="through", init=False)


@dataclass(frozen=True)
class RoomShape:
    """A room takes a fitted shape at its door: ``ring`` is the fitted outline of its walk
    in the input frame (grown by ``inset`` when placed: people walk inside the walls),
    ``door_point`` where the walk left the door; circles also carry ``center`` and
    ``radius``, rectangles their orientation ``angle_deg``."""

    key: str
    room: str
    door: str
    shape: str
    ring: tuple[tuple[float, float], ...]
    door_point: tuple[float, float]
    inset: float = 0.0
    angle_deg: float = 0.0
    center: tuple[float, float] | None = None
    radius: float | None = None
    kind: str = field(default="room", init=False)


@dataclass(frozen=True)
class RoomRow:
    """Rooms whose doors open, one after the other, onto one side of a straight hallway
    share a back wall: each is placed between the hallway's wall on ``side`` (+1 left,
    -1 right of hallway ``segment``'s solved direction) and a common back wall ``depth``
    metres behind it; with ``width``, the rooms also share one module width, tiled along
    the hallway. Placed on the solved plan (:mod:`floored.adjust.room_rows`), it does
    not enter the solve."""

    key: str
    rooms: tuple[str, ...]
    segment: str
    side: int
    depth: float
    width: float | None = None
    kind: str = field(default="room_row", init=False)


Constraint = HallwayStraight | WallLine | Angle | Through | RoomShape | RoomRow

PLACED_ON_PLAN = (RoomShape, RoomRow)
"""The constraints placed on the solved plan, which do not enter the solve."""

_KINDS: dict[str, type] = {
    "hallway": HallwayStraight,
    "wall": WallLine,
    "angle": Angle,
    "through": Through,
    "room": RoomShape,
    "room_row": RoomRow,
}


def to_json(c: Constraint) -> dict[str, Any]:
    """The JSON form of a constraint (tuples become lists). Written out rather than
    ``dataclasses.asdict``, which deep-copies every value: the review record is stored
    after each accept, and on a 5,000-landmark floor asdict took 7 s of an optimise."""
    return {f.name: _plain(getattr(c, f.name)) for f in fields(c)}


def _plain(value: Any) -> Any:
    """``value`` with its tuples (nested ones too) as lists."""
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value


def from_json(data: dict[str, Any]) -> Constraint:
    """A constraint from its JSON form (ValueError for an unknown kind or bad fields)."""
    kind = data.get("kind")
    cls = _KINDS.get(kind) if isinstance(kind, str) else None
    if cls is None:
        raise ValueError(f"unknown constraint kind {kind!r}")
    fields = {k: v for k, v in data.items() if k != "kind"}
    if cls is WallLine:
        fields["landmarks"] = tuple(fields.get("landmarks", ()))
    if cls is RoomShape:
        fields["ring"] = tuple(tuple(p) for p in fields.get("ring", ()))
        fields["door_point"] = tuple(fields["door_point"])
        if fields.get("center") is not None:
            fields["center"] = tuple(fields["center"])
    if cls is RoomRow:
        fields["rooms"] = tuple(fields.get("rooms", ()))
    if cls in (Angle, Through) and "point" in fields:
        fields["point"] = tuple(fields["point"])
    try:
        return cls(**fields)
    except TypeError as exc:
        raise ValueError(f"bad {kind} constraint: {exc}") from None
