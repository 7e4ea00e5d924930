"""Room rows: rooms along one side of a hallway share a back wall, and often a width.

Why: the rooms cue fits every room to its own walk, so the rooms of one row end up
with back walls a metre apart, where a building has one wall behind all of them, and
walks that miss a room's corners leave it a polygon of turning points where the room is
a rectangle between the hallway and that wall.

How, from the current plan (:func:`floored.cues.toolkit.current_map`: the rooms placed
at their doors, the straight hallways with their centrelines and widths):

- **A room's place.** Its door is on a straight hallway when the door lies within
  ``DOOR_REACH_M`` of one of the hallway's two walls (and of its length); of several,
  the nearest wall. The room is on the side of the hallway (+1 left, -1 right of the
  centreline's direction) where its outline's centroid lies. In the hallway's frame
  (along, across its centreline) its outline gives its *extent* along the hallway, its
  *depth* (how far its far side lies behind the hallway's wall) and its *fill* (its area
  over that of its bounding rectangle in this frame). Circles, rooms filling less than
  ``min_fill`` (an L-shaped room, a room turned against its hallway), rooms that reach
  no farther than the wall and rooms that reach across the centreline (a room closing
  the hallway's end, entered from its end wall: measured on the wing45 floor, making
  it a row's rectangle on one side took its IoU from 0.85 to 0.42) are in no row.
- **A run.** The rooms of one side of one hallway, in order of their centres along it,
  make one run while each next room starts at most ``max_gap_m`` past the end of the
  one before (a crossing hallway, a room in no row or a stretch without doors ends the
  run) and its depth is within ``depth_tolerance_m`` of the median depth of the run so
  far (a room twice as deep ends it too). Runs of at least ``min_rooms`` rooms are
  proposed.
- **The common depth** is the median of the run's depths (robust to one room walked
  short); its *spread* is the largest distance of a depth from it.
- **Equal widths** are proposed with it only where the evidence supports them: at
  least ``EQUAL_WIDTHS_MIN_ROOMS`` rooms whose widths (extents along the hallway, as
  arranged) all lie within ``width_tolerance_m`` of their mean. The default, 0.6 m, is
  about the widths' own fitting noise: on the golden row of three 8 m rooms the widths
  come out 8.0 to 8.9 m (the end rooms keep their grown outline's 0.4 m, the shared
  walls fall where neighbours' outlines overlap), so a module is proposed for rooms of
  one width and not for rooms 2 m or more apart; rooms that differ by less than the
  noise get one width, which moves their shared walls by less than it. Their common
  width is their mean.
- **Confidence**: :func:`row_confidence`, the one place it is computed.

Accepting one adds a :class:`~floored.cues.toolkit.RoomRow` constraint: floored
places the row's rooms between the hallway's solved wall and the common back wall (and
at the module width), before it arranges the rooms as a set, so no room overlaps
another or a hallway because of it. Rejecting or undoing places them as before.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from floored.cues import Cue, CueOptions, Feedback, Proposal, option
from floored.cues.toolkit import PENDING, RoomRow, current_map
from floored.model import Document, FloorMap, Hallway
from shapely.geometry import Polygon

DOOR_REACH_M = 1.0
"""A door this close to a straight hallway's wall opens onto that hallway."""
EQUAL_WIDTHS_MIN_ROOMS = 3
"""Equal widths need this many rooms: two rooms of similar width are no module."""


@dataclass(frozen=True)
class RoomRowOptions(CueOptions):
    """Options of the room rows cue."""

    depth_tolerance_m: float = option(
        1.5,
        "how far a room's depth may lie from its row's common depth",
        unit="m",
        min=0.1,
        max=10.0,
    )
    max_gap_m: float = option(
        1.5,
        "the widest gap along the hallway between two rooms of one row",
        unit="m",
        min=0.0,
        max=10.0,
    )
    min_rooms: int = option(2, "the fewest rooms a row has", min=2, max=50)
    min_fill: float = option(
        0.75,
        "how much of its rectangle along the hallway a room must fill to be in a row",
        min=0.0,
        max=1.0,
    )
    equal_widths: bool = option(True, "propose equal widths where the rooms' widths agree")
    width_tolerance_m: float = option(
        0.6,
        "how far a room's width may lie from the mean for equal widths",
        unit="m",
        min=0.0,
        max=5.0,
    )


@dataclass(frozen=True)
class PlacedRoom:
    """A room as the plan places it, in the frame of the hallway its door opens onto."""

    room: str
    segment: str
    side: int
    s0: float
    s1: float
    depth: float
    fill: float
    outline: Polygon

    @property
    def width(self) -> float:
        """Its extent along the hallway."""
        return self.s1 - self.s0


def row_confidence(spread_m: float, tolerance_m: float, n_rooms: int) -> float:
    """How sure a row is: 0.4 + 0.6 x agreement x support, where agreement is
    1 - spread / tolerance (1 when every depth is the common one, 0 at the tolerance)
    and support is 1 - 1/n (two rooms 0.5, four 0.75: more rooms on one wall, more
    evidence of it). So two rooms 0.4 to 0.7, five 0.4 to 0.88; the default policy
    (``min_confidence`` 0.5) accepts two rooms whose depths agree within 2/3 of the
    tolerance."""
    agreement = max(0.0, 1.0 - spread_m / max(tolerance_m, 1e-9))
    return 0.4 + 0.6 * agreement * (1.0 - 1.0 / max(n_rooms, 1))


def _frame(h: Hallway) -> tuple[np.ndarray, np.ndarray, np.ndarray, float] | None:
    """A straight hallway's centreline origin, direction, left normal and length."""
    if h.axis is None or h.width is None:
        return None
    a, b = np.asarray(h.axis[0], dtype=float), np.asarray(h.axis[1], dtype=float)
    length = float(np.hypot(*(b - a)))
    if length <= 0:
        return None
    u = (b - a) / length
    return a, u, np.array([-u[1], u[0]]), length


def placed_rooms(plan: FloorMap, min_fill: float) -> list[PlacedRoom]:
    """Every room of the plan whose door opens onto a straight hallway, measured in that
    hallway's frame (see the module's docstring); circles and rooms filling less than
    ``min_fill`` of their rectangle are left out."""
    doors = {e.id: np.array([e.x, e.y]) for e in plan.landmarks}
    frames = [(h, f) for h in plan.hallways if (f := _frame(h)) is not None]
    # The hallways' frames as arrays: each room's door is measured against all of them
    # at once (a loop over rooms x hallways took 45 s on a floor of 2,926 rooms).
    if frames:
        o_all = np.array([f[0] for _, f in frames], dtype=float)
        u_all = np.array([f[1] for _, f in frames], dtype=float)
        n_all = np.array([f[2] for _, f in frames], dtype=float)
        len_all = np.array([f[3] for _, f in frames], dtype=float)
        half_all = np.array([0.5 * float(h.width) for h, _ in frames])  # type: ignore[arg-type]
    out = []
    for room in sorted(plan.rooms, key=lambda r: r.id):
        door = doors.get(room.door or "")
        if door is None or room.shape == "circle" or len(room.polygon) < 3:
            continue
        poly = Polygon(room.polygon)
        poly = poly if poly.is_valid else poly.buffer(0)
        if poly.is_empty or not isinstance(poly, Polygon):
            continue
        if not frames:
            continue
        rel = door - o_all
        s_all, t_all = (rel * u_all).sum(axis=1), (rel * n_all).sum(axis=1)
        off_all = np.abs(np.abs(t_all) - half_all)
        ok = (
            (off_all <= DOOR_REACH_M) & (s_all >= -DOOR_REACH_M) & (s_all <= len_all + DOOR_REACH_M)
        )
        if not ok.any():
            continue
        k = int(np.argmin(np.where(ok, off_all, np.inf)))  # the first nearest, as before
        h, (o, u, n, _) = frames[k]
        xy = np.asarray(poly.exterior.coords)[:-1] - o
        s, t = xy @ u, xy @ n
        side = 1 if float((np.asarray(poly.centroid.coords[0]) - o) @ n) > 0 else -1
        near, far = float((side * t).min()), float((side * t).max())
        depth = far - 0.5 * float(h.width)  # type: ignore[arg-type]
        box = (float(s.max()) - float(s.min())) * (far - near)
        if near <= 0 or depth <= 0 or box <= 0 or poly.area / box < min_fill:
            continue  # across the centreline (a room closing the hallway's end), or thin
        out.append(
            PlacedRoom(
                room.id,
                h.id,
                side,
                float(s.min()),
                float(s.max()),
                depth,
                float(poly.area / box),
                poly,
            )
        )
    return out


def runs_of(rooms: list[PlacedRoom], options: RoomRowOptions) -> list[list[PlacedRoom]]:
    """The runs of rooms (see the module's docstring), each in order along its hallway."""
    sides: dict[tuple[str, int], list[PlacedRoom]] = {}
    for r in rooms:
        sides.setdefault((r.segment, r.side), []).append(r)
    runs = []
    for key in sorted(sides):
        run: list[PlacedRoom] = []
        for r in sorted(sides[key], key=lambda r: (r.s0 + r.s1, r.room)):
            if run and (
                r.s0 - run[-1].s1 > options.max_gap_m
                or abs(r.depth - float(np.median([m.depth for m in run])))
                > options.depth_tolerance_m
            ):
                runs.append(run)
                run = []
            run.append(r)
        runs.append(run)
    return [run for run in runs if len(run) >= options.min_rooms]


def common_width(run: list[PlacedRoom], options: RoomRowOptions) -> float | None:
    """The run's module width where the evidence supports one (see the module's
    docstring), else None."""
    if not options.equal_widths or len(run) < EQUAL_WIDTHS_MIN_ROOMS:
        return None
    widths = np.array([r.width for r in run])
    mean = float(widths.mean())
    return mean if float(np.abs(widths - mean).max()) <= options.width_tolerance_m else None


class RoomRows(Cue):
    """A common back wall (and module width) for the rooms along a hallway's side."""

    id = "room-rows"
    name = "Room rows"
    version = "1.0"
    order = 40  # after the room shapes (30): it reads the rooms they placed
    description = (
        "Finds runs of rooms whose doors open one after the other onto one side of a "
        "straight hallway and proposes one back wall for each run (the median of their "
        "depths), with equal widths where the rooms' widths agree."
    )
    Options = RoomRowOptions

    def run(self, doc: Document, options: RoomRowOptions, feedback: Feedback) -> list[Proposal]:
        runs = runs_of(placed_rooms(current_map(doc), options.min_fill), options)
        proposals = []
        for i, run in enumerate(runs):
            feedback.check()
            feedback.progress(i / len(runs))
            proposals.append(self._proposal(run, options))
        feedback.progress(1.0)
        return proposals

    def _proposal(self, run: list[PlacedRoom], options: RoomRowOptions) -> Proposal:
        depths = np.array([r.depth for r in run])
        depth = float(np.median(depths))
        spread = float(np.abs(depths - depth).max())
        width = common_width(run, options)
        ids = tuple(r.room for r in run)
        segment, side = run[0].segment, run[0].side
        where = "left" if side > 0 else "right"
        widths = f"; equal widths {width:.1f} m" if width is not None else ""
        return self.propose(
            "row",
            ids,
            (
                f"Rooms {', '.join(ids)} along hallway {segment} ({where}): one back wall "
                f"{depth:.1f} m behind its wall (depths {depths.min():.1f}-"
                f"{depths.max():.1f} m){widths}"
            ),
            row_confidence(spread, options.depth_tolerance_m, len(run)),
            RoomRow(PENDING, ids, segment, side, depth, width),
            label=f"one back wall for {len(ids)} rooms along {segment}",
            geometry=shapely.union_all([r.outline for r in run]),
            evidence={
                "hallway": segment,
                "side": side,
                "depths_m": [round(float(d), 3) for d in depths],
                "widths_m": [round(r.width, 3) for r in run],
                "depth_m": round(depth, 3),
                "width_m": None if width is None else round(width, 3),
            },
        )
