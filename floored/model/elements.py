"""The elements of a floor: landmarks, traces, and the plan's walls, hallways, rooms, corners.

Every element keeps the keys it was loaded with but does not understand in ``extra``,
so that loading and saving a document never drops data (FORMAT.md section 1).
"""

from __future__ import annotations

import copy
import pickle
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from floored.model.samples import Samples

LANDMARK_KINDS = ("door", "poster", "other")
TRACE_KINDS = ("hallway", "room")
ROOM_SHAPES = ("rectangle", "circle", "polygon")
CORNER_STATUSES = ("proposed", "accepted", "rejected")

Extra = dict[str, Any]


@dataclass
class Landmark:
    """A door, poster or other feature on a wall, as a cloud of particle samples."""

    id: str
    kind: str
    samples: Samples
    room: str | None = None
    extra: Extra = field(default_factory=dict)


@dataclass
class Trace:
    """A walk reconstructed from inertial data; room traces are closed loops from a door."""

    id: str
    kind: str
    points: np.ndarray  # (N, 2) float64
    room: str | None = None
    door: str | None = None
    t: np.ndarray | None = None
    extra: Extra = field(default_factory=dict)


@dataclass
class Wall:
    """A straight wall segment from ``a`` to ``b``, with the landmarks merged into it."""

    id: str
    a: tuple[float, float]
    b: tuple[float, float]
    landmarks: list[str] = field(default_factory=list)
    extra: Extra = field(default_factory=dict)


@dataclass
class Hallway:
    """An accessible corridor area, optionally bounded by two named walls."""

    id: str
    polygon: np.ndarray  # (N, 2) exterior ring, not closed
    walls: list[str] = field(default_factory=list)
    holes: list[np.ndarray] = field(default_factory=list)  # interior rings (a loop corridor)
    axis: tuple[tuple[float, float], tuple[float, float]] | None = None
    """Centreline end points of a straight hallway fitted by the cues (None for areas
    that come from traces alone, as in the uncorrected map)."""
    width: float | None = None
    extra: Extra = field(default_factory=dict)

    @property
    def straight(self) -> bool:
        """Whether this is a fitted straight hallway with an axis and a width."""
        return self.axis is not None and self.width is not None


@dataclass
class Circle:
    """A circle, kept beside a circular room's polygon so CAD can draw a true CIRCLE."""

    cx: float
    cy: float
    r: float


@dataclass
class Room:
    """A room area entered through ``door``; ``circle`` is set for circular rooms."""

    id: str
    polygon: np.ndarray  # (N, 2) exterior ring, not closed
    shape: str = "polygon"
    door: str | None = None
    circle: Circle | None = None
    extra: Extra = field(default_factory=dict)


@dataclass
class LandmarkEstimate:
    """The plan's single best position and wall orientation for one landmark."""

    id: str
    x: float
    y: float
    phi: float
    extra: Extra = field(default_factory=dict)


@dataclass
class Corner:
    """Where hallways meet, with the angle between them and its review status."""

    id: str
    x: float
    y: float
    angle_deg: float
    status: str = "proposed"
    hallways: list[str] = field(default_factory=list)
    extra: Extra = field(default_factory=dict)


@dataclass
class FloorMap:
    """The current floor plan: what floored draws, edits, evaluates and exports.

    ``source`` says how it was made: ``"uncorrected"`` (built from the data as it is)
    or ``"optimized"`` (after structure cues).
    """

    walls: list[Wall] = field(default_factory=list)
    hallways: list[Hallway] = field(default_factory=list)
    rooms: list[Room] = field(default_factory=list)
    landmarks: list[LandmarkEstimate] = field(default_factory=list)
    corners: list[Corner] = field(default_factory=list)
    source: str = "uncorrected"
    extra: Extra = field(default_factory=dict)

    def clone(self) -> FloorMap:
        """A deep copy, element by element: the undo history copies the plan at every
        step, and ``copy.deepcopy`` of many small dataclasses is ten times slower."""
        dc = copy.deepcopy
        return FloorMap(
            walls=[
                Wall(w.id, w.a, w.b, list(w.landmarks), dc(w.extra) if w.extra else {})
                for w in self.walls
            ],
            hallways=[
                Hallway(
                    h.id,
                    h.polygon.copy(),
                    list(h.walls),
                    [r.copy() for r in h.holes],
                    h.axis,
                    h.width,
                    dc(h.extra) if h.extra else {},
                )
                for h in self.hallways
            ],
            rooms=[
                Room(
                    r.id,
                    r.polygon.copy(),
                    r.shape,
                    r.door,
                    Circle(r.circle.cx, r.circle.cy, r.circle.r) if r.circle else None,
                    dc(r.extra) if r.extra else {},
                )
                for r in self.rooms
            ],
            landmarks=[
                LandmarkEstimate(e.id, e.x, e.y, e.phi, dc(e.extra) if e.extra else {})
                for e in self.landmarks
            ],
            corners=[
                Corner(
                    c.id,
                    c.x,
                    c.y,
                    c.angle_deg,
                    c.status,
                    list(c.hallways),
                    dc(c.extra) if c.extra else {},
                )
                for c in self.corners
            ],
            source=self.source,
            extra=tree_copy(self.extra) if self.extra else {},
        )


def tree_copy(value: Any) -> Any:
    """A deep copy of a JSON-like tree (an ``extra``: dicts and lists of numbers and
    strings), through pickle, which copies such trees in C some four times faster than
    ``copy.deepcopy`` walks them (a large floor's plan carries its adjustment's nodes and
    walk shifts there: tens of thousands of small lists). Anything pickle refuses is
    copied by ``copy.deepcopy``."""
    try:
        return pickle.loads(pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL))
    except Exception:  # noqa: BLE001 - whatever a plugin left in an extra
        return copy.deepcopy(value)


@dataclass
class TruthLandmark:
    """A landmark's true location and wall orientation."""

    id: str
    x: float
    y: float
    phi: float
    extra: Extra = field(default_factory=dict)


@dataclass
class TruthArea:
    """A true hallway or room outline; rooms also carry their door and shape label."""

    id: str
    polygon: np.ndarray
    door: str | None = None
    shape: str | None = None
    extra: Extra = field(default_factory=dict)


@dataclass
class Truth:
    """Ground truth for evaluation. No structure cue may read it."""

    landmarks: list[TruthLandmark] = field(default_factory=list)
    hallways: list[TruthArea] = field(default_factory=list)
    rooms: list[TruthArea] = field(default_factory=list)
    extra: Extra = field(default_factory=dict)
