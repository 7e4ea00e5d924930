"""Checks without a truth: how well a plan fits its own evidence.

The evaluation (``floored.evaluate``) needs a ground truth, which real surveys lack.
These checks only compare a plan (a :class:`~floored.model.FloorMap`) with the
document's own evidence, the landmarks' particle samples and the walking traces, and
with itself (rooms overlapping each other or the hallways, hallways cut apart, rooms
with no way in). They never read ``doc.truth``, so they run on any input and can say,
after a cue's edit, whether the plan got clearly worse.

Everything is vectorised with shapely 2 (prepared geometries, ``intersects_xy``, an
STRtree for room pairs) so that floors of 2,000 landmarks, 500 rooms and 100,000 trace
points check in a fraction of a second. Nothing is cached on the document. The module
imports numpy and shapely only (the plan's traces come from :mod:`floored.adjust.plan`,
imported when the first check runs), so importing it costs no scipy.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import LineString, Point
from shapely.geometry.base import BaseGeometry

from floored.geometry import (
    hallway_polygon,
    overlay_intersection,
    polygon_parts,
    room_polygon,
    union,
)
from floored.model import Document, FloorMap

ERROR = "error"
WARNING = "warning"

TRACE_TOLERANCE = 0.05
"""Metres: a trace point this close to the hallway area counts as inside it."""
HALLWAY_JOIN = 0.05
"""Metres each hallway is grown by before counting connected parts, so that hallways
that only touch (or miss by floating-point noise) count as connected."""
NEAR_TEST_MAX = 5000
"""Up to this many trace points outside the hallways get a distance test each; more
are tested against the area grown by the tolerance (one buffer costs about as much)."""
MIN_SPREAD = 0.1
"""Metres: the floor on a landmark's sample spread, so that a tight cloud does not turn
a centimetre's move into many spreads."""
MOVED_SPREADS = 10.0
"""A landmark whose estimate lies more than this many spreads from its samples' mean
gets a warning. Particle clouds are tighter than their errors (the filter's samples
share its biases: a 0.5 m cloud 2 m off its true place is common), so the adjustment
rightly moves landmarks several spreads; ten is beyond what a warp of the walks does."""
OVERLAP_AREA = 0.5
"""m²: two rooms overlapping by more than this are a problem (less is drawing noise)."""
ROOM_IN_HALLWAY_AREA = 1.0
"""m²: a room reaching into the hallways by more than this is a problem."""
DOOR_REACH = 0.6
"""Metres: a door counts as on a room's (or the hallways') edge within this distance."""
MIN_COVERAGE = 0.95
"""Below this share of covered hallway-trace points, a warning."""

COVERAGE_DROP = 0.02
"""worse_than: trace coverage falling by more than this is clearly worse. Landmark
moves are reported but never make a plan worse: correcting a warp moves landmarks many
spreads where their clouds are tight (a filter's samples share its biases), so a
threshold would turn away exactly the corrections that matter."""


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a plan, for a person to look at.

    ``code`` is one of ``room-overlap``, ``room-in-hallway``, ``hallway-disconnected``,
    ``room-unreachable``, ``room-left-out``, ``landmark-moved``, ``trace-uncovered``;
    ``objects`` are the ids of the plan objects involved; ``geometry`` is where it is,
    so an editor can frame it.
    """

    code: str
    severity: str
    message: str
    objects: tuple[str, ...]
    geometry: BaseGeometry


@dataclass
class Checks:
    """The plan's fit to its evidence: numbers for a report and the problems behind them."""

    trace_coverage: float
    """Share (0..1) of hallway-trace points inside the hallway area (1.0 with no traces)."""
    landmark_move_p90: float
    """90th percentile of estimate-to-sample-mean distance in sample spreads."""
    landmark_move_max: float
    room_overlaps: int
    rooms_into_hallways: int
    hallway_components: int
    unreachable_rooms: int
    problems: list[Problem] = field(default_factory=list)
    rooms_left_out: int = 0
    """Walked rooms the plan does not draw because they could not be placed without
    overlapping their neighbours (left out and reported, never drawn over them): a plan
    that leaves out more is worse."""

    def table_rows(self) -> list[tuple[str, str]]:
        """(label, formatted value) per check, in report order."""
        return [(label, fmt(getattr(self, name))) for name, label, fmt in _ROWS]

    def worse_than(self, other: Checks) -> str | None:
        """A sentence saying what got clearly worse than ``other`` (the before), or None.

        Only clear changes count (small coverage and spread changes are noise), so that
        a pipeline can stop or warn on it without crying wolf.
        """
        worse = []
        if other.trace_coverage - self.trace_coverage > COVERAGE_DROP:
            worse.append(
                f"hallway trace coverage fell from {_pct(other.trace_coverage)} "
                f"to {_pct(self.trace_coverage)}"
            )
        for name, what in (
            ("room_overlaps", "overlapping room pairs"),
            ("rooms_into_hallways", "rooms into hallways"),
            ("hallway_components", "hallway parts"),
            ("unreachable_rooms", "unreachable rooms"),
            ("rooms_left_out", "rooms walked but not drawn"),
        ):
            before, after = getattr(other, name), getattr(self, name)
            if after > before:
                worse.append(f"{what} rose from {before} to {after}")
        if not worse:
            return None
        text = "; ".join(worse)
        return f"Worse than before: {text}."


def _pct(v: float) -> str:
    return f"{100 * v:.1f}%"


def _float(v: float) -> str:
    return f"{v:.2f}"


def _int(v: int) -> str:
    return f"{v:d}"


_ROWS = (
    ("trace_coverage", "hallway traces covered", _pct),
    ("landmark_move_p90", "landmark moves p90 (spreads)", _float),
    ("landmark_move_max", "landmark moves max (spreads)", _float),
    ("room_overlaps", "overlapping room pairs", _int),
    ("rooms_into_hallways", "rooms into hallways", _int),
    ("hallway_components", "hallway parts", _int),
    ("unreachable_rooms", "unreachable rooms", _int),
    ("rooms_left_out", "rooms walked, not drawn", _int),
)


def compare_table(before: Checks, after: Checks) -> str:
    """The checks before and after side by side, for the terminal (like floored.report)."""
    lines = [f"  {'check':<32}{'before':>12}{'after':>12}"]
    for (label, b), (_, a) in zip(before.table_rows(), after.table_rows()):
        lines.append(f"  {label:<32}{b:>12}{a:>12}")
    return "\n".join(lines)


# ---------------------------------------------------------------- the checks


def check_plan(doc: Document, plan: FloorMap) -> Checks:
    """Measure how well ``plan`` fits ``doc``'s samples and traces (never its truth)."""
    problems: list[Problem] = []
    hall_polys = [hallway_polygon(h) for h in plan.hallways]
    hall_area = union(hall_polys)
    if not hall_area.is_empty:
        shapely.prepare(hall_area)

    coverage = _trace_coverage(doc, plan, hall_area, problems)
    move_p90, move_max = _landmark_moves(doc, plan, problems)
    room_polys = np.asarray([room_polygon(r) for r in plan.rooms], dtype=object)
    room_ids = [r.id for r in plan.rooms]
    overlaps = _room_overlaps(room_polys, room_ids, problems)
    into = _rooms_into_hallways(room_polys, room_ids, hall_area, problems)
    components = _hallway_components(hall_area, hall_polys, [h.id for h in plan.hallways], problems)
    unreachable = _unreachable_rooms(plan, room_polys, hall_area, problems)
    left_out = _rooms_left_out(doc, plan, problems)
    return Checks(
        trace_coverage=coverage,
        landmark_move_p90=move_p90,
        landmark_move_max=move_max,
        room_overlaps=overlaps,
        rooms_into_hallways=into,
        hallway_components=components,
        unreachable_rooms=unreachable,
        problems=problems,
        rooms_left_out=left_out,
    )


def _trace_coverage(
    doc: Document, plan: FloorMap, hall_area: BaseGeometry, problems: list[Problem]
) -> float:
    """Share of hallway-trace points within TRACE_TOLERANCE of the hallway area.

    People walk in hallways, so a point outside the plan's hallways is walking the plan
    says is impossible. Holes are respected. Points are tested inside the area first;
    only the few outside get the (slower) distance test, or, when there are many, a
    test against the area grown by the tolerance.
    """
    from floored.adjust.plan import plan_traces

    walks = [t for t in doc.traces if t.kind == "hallway"]
    in_plan = plan_traces(doc, plan, kind="hallway")
    pairs = [(t, p) for t, p in zip(walks, in_plan, strict=True) if len(p)]
    traces = [t for t, _ in pairs]
    if not traces:
        return 1.0
    pts = np.concatenate([p for _, p in pairs])
    if hall_area.is_empty:
        inside = np.zeros(len(pts), dtype=bool)
    else:
        inside = shapely.intersects_xy(hall_area, pts[:, 0], pts[:, 1])
        out = np.flatnonzero(~inside)
        if 0 < len(out) <= NEAR_TEST_MAX:
            inside[out] = shapely.dwithin(hall_area, shapely.points(pts[out]), TRACE_TOLERANCE)
        elif len(out):
            grown = shapely.buffer(hall_area, TRACE_TOLERANCE)
            shapely.prepare(grown)
            inside[out] = shapely.intersects_xy(grown, pts[out, 0], pts[out, 1])
    coverage = float(inside.mean())
    if coverage < MIN_COVERAGE:
        outside = ~inside
        owner = np.repeat(np.arange(len(traces)), [len(t.points) for t in traces])
        per_trace = np.bincount(owner[outside], minlength=len(traces))
        worst = [traces[i].id for i in np.argsort(-per_trace, kind="stable")[:3] if per_trace[i]]
        problems.append(
            Problem(
                code="trace-uncovered",
                severity=WARNING,
                message=(
                    f"{_pct(1 - coverage)} of the hallway trace points "
                    f"({int(outside.sum()):,} of {len(pts):,}) lie outside the hallways, "
                    f"most on {', '.join(worst)}"
                ),
                objects=(),
                geometry=shapely.multipoints(pts[outside]),
            )
        )
    return coverage


def _landmark_moves(doc: Document, plan: FloorMap, problems: list[Problem]) -> tuple[float, float]:
    """p90 and max over landmarks of the estimate's distance from the samples' weighted
    mean, in units of the samples' weighted RMS spread (floored at MIN_SPREAD).

    A plan may move a landmark as far as its samples allow; moves of many spreads mean
    the plan contradicts the evidence. Landmarks without an estimate are skipped.
    """
    est = {e.id: e for e in plan.landmarks}
    lms = [lm for lm in doc.landmarks if lm.id in est]
    if not lms:
        return 0.0, 0.0
    n = len(lms)
    counts = np.fromiter((len(lm.samples) for lm in lms), dtype=np.int64, count=n)
    owner = np.repeat(np.arange(n), counts)
    x = np.concatenate([lm.samples.x for lm in lms])
    y = np.concatenate([lm.samples.y for lm in lms])
    w = np.concatenate([lm.samples.weight for lm in lms])
    total = np.bincount(owner, w, n)
    mx = np.bincount(owner, w * x, n) / total
    my = np.bincount(owner, w * y, n) / total
    dx, dy = x - mx[owner], y - my[owner]
    spread = np.sqrt(np.bincount(owner, w * (dx * dx + dy * dy), n) / total)
    spread = np.maximum(spread, MIN_SPREAD)
    ex = np.array([est[lm.id].x for lm in lms])
    ey = np.array([est[lm.id].y for lm in lms])
    dist = np.hypot(ex - mx, ey - my)
    moves = dist / spread
    for i in np.flatnonzero(moves > MOVED_SPREADS):
        lid = lms[i].id
        problems.append(
            Problem(
                code="landmark-moved",
                severity=WARNING,
                message=(
                    f"Landmark {lid} sits {dist[i]:.1f} m from its samples' mean, "
                    f"{moves[i]:.1f} times their spread of {spread[i]:.2f} m"
                ),
                objects=(lid,),
                geometry=LineString([(mx[i], my[i]), (ex[i], ey[i])]),
            )
        )
    return float(np.percentile(moves, 90)), float(moves.max())


def _room_overlaps(rooms: np.ndarray, ids: list[str], problems: list[Problem]) -> int:
    """Pairs of rooms sharing more than OVERLAP_AREA: a wall drawn twice or a room
    placed on top of another. Candidate pairs come from an STRtree, not all pairs."""
    if len(rooms) < 2:
        return 0
    tree = shapely.STRtree(rooms)
    i, j = tree.query(rooms, predicate="intersects")
    keep = i < j
    order = np.lexsort((j[keep], i[keep]))  # plan order, so reports are stable
    i, j = i[keep][order], j[keep][order]
    if len(i) == 0:
        return 0
    overlap = overlay_intersection(rooms[i], rooms[j])
    area = shapely.area(overlap)
    count = 0
    for k in np.flatnonzero(area > OVERLAP_AREA):
        a, b = ids[i[k]], ids[j[k]]
        count += 1
        problems.append(
            Problem(
                code="room-overlap",
                severity=ERROR,
                message=f"Rooms {a} and {b} overlap by {area[k]:.1f} m²",
                objects=(a, b),
                geometry=overlap[k],
            )
        )
    return count


def _rooms_into_hallways(
    rooms: np.ndarray, ids: list[str], hall_area: BaseGeometry, problems: list[Problem]
) -> int:
    """Rooms whose area inside the hallways exceeds ROOM_IN_HALLWAY_AREA: a room placed
    across a corridor people walk through."""
    if len(rooms) == 0 or hall_area.is_empty:
        return 0
    hit = np.flatnonzero(shapely.intersects(hall_area, rooms))
    if len(hit) == 0:
        return 0
    inside = overlay_intersection(rooms[hit], hall_area)
    area = shapely.area(inside)
    count = 0
    for k in np.flatnonzero(area > ROOM_IN_HALLWAY_AREA):
        rid = ids[hit[k]]
        count += 1
        problems.append(
            Problem(
                code="room-in-hallway",
                severity=ERROR,
                message=f"Room {rid} reaches {area[k]:.1f} m² into the hallways",
                objects=(rid,),
                geometry=inside[k],
            )
        )
    return count


def _hallway_components(
    hall_area: BaseGeometry,
    hall_polys: list[BaseGeometry],
    ids: list[str],
    problems: list[Problem],
) -> int:
    """Connected parts of the hallway area with every hallway grown by HALLWAY_JOIN: the
    walkable area of one floor is one part, so each extra part is a junction cut
    somewhere.

    Counted without growing the (possibly huge) area: two parts of the hallway union
    join once grown exactly when they lie within twice HALLWAY_JOIN of each other, so
    the parts are nodes, such pairs (from an STRtree) edges, and the components are
    the graph's. Only the extra components are grown, for their problems' geometry.
    """
    parts = np.asarray([p for p in polygon_parts(hall_area) if not p.is_empty], dtype=object)
    if len(parts) <= 1:
        return len(parts)
    i, j = shapely.STRtree(parts).query(parts, predicate="dwithin", distance=2 * HALLWAY_JOIN)
    n, label = components(len(parts), i, j)
    if n > 1:
        area = np.bincount(label, shapely.area(parts), n)
        main = int(np.argmax(area))
        tree = shapely.STRtree(np.asarray(hall_polys, dtype=object))
        for c in sorted(range(n), key=lambda c: -area[c]):
            if c == main:
                continue
            component = shapely.buffer(union(parts[label == c]), HALLWAY_JOIN)
            found = tree.query(component, predicate="intersects")
            members = tuple(ids[k] for k in sorted(found))
            names = _names("Hallway", "Hallways", members)
            verb = "is" if len(members) == 1 else "are"
            problems.append(
                Problem(
                    code="hallway-disconnected",
                    severity=ERROR,
                    message=(
                        f"{names} ({area[c]:.1f} m²) {verb} not connected to the main "
                        f"hallway area ({area[main]:.1f} m²)"
                    ),
                    objects=members,
                    geometry=component,
                )
            )
    return int(n)


def components(n: int, i: np.ndarray, j: np.ndarray) -> tuple[int, np.ndarray]:
    """The connected components of the undirected graph of ``n`` nodes and the edges
    ``(i[k], j[k])``: their number and each node's component, numbered in the order of
    their first nodes (as ``scipy.sparse.csgraph.connected_components`` numbers them).

    Label propagation with pointer jumping, in numpy: a component's label falls to its
    smallest node in a few rounds, and the checks need not import scipy.sparse."""
    label = np.arange(n)
    i, j = np.asarray(i, dtype=np.intp), np.asarray(j, dtype=np.intp)
    while True:
        low = np.minimum(label[i], label[j])
        new = label.copy()
        np.minimum.at(new, i, low)
        np.minimum.at(new, j, low)
        new = new[new]  # each node jumps to its label's label
        if np.array_equal(new, label):
            break
        label = new
    roots, numbered = np.unique(label, return_inverse=True)
    return len(roots), numbered.reshape(-1)


def _names(one: str, many: str, ids: tuple[str, ...]) -> str:
    if len(ids) == 1:
        return f"{one} {ids[0]}"
    if len(ids) <= 4:
        return f"{many} {', '.join(ids[:-1])} and {ids[-1]}"
    return f"{many} {', '.join(ids[:3])} and {len(ids) - 3} more"


def _unreachable_rooms(
    plan: FloorMap, rooms: np.ndarray, hall_area: BaseGeometry, problems: list[Problem]
) -> int:
    """Rooms with no way in from the hallways: the door's estimate must lie within
    DOOR_REACH of both the room and the hallway area. No door, or a door with no
    estimate, is unreachable too."""
    if len(rooms) == 0:
        return 0
    est = {e.id: e for e in plan.landmarks}
    doors = [est.get(r.door) if r.door is not None else None for r in plan.rooms]
    xy = np.array([(d.x, d.y) if d is not None else (np.nan, np.nan) for d in doors])
    has_door = np.array([d is not None for d in doors])
    # None (not an empty geometry, on which GEOS's distance raises) where there is no
    # door or no room area: shapely's predicates are False for None.
    pts = np.full(len(rooms), None, dtype=object)
    pts[has_door] = shapely.points(xy[has_door])
    areas = np.where(shapely.is_empty(rooms), None, rooms)
    near_room = shapely.dwithin(areas, pts, DOOR_REACH)
    if hall_area.is_empty:
        near_hall = np.zeros(len(rooms), dtype=bool)
    else:
        near_hall = shapely.dwithin(hall_area, pts, DOOR_REACH)
    count = 0
    for k in np.flatnonzero(~(near_room & near_hall)):
        room = plan.rooms[k]
        count += 1
        objects: tuple[str, ...] = (room.id,)
        where: BaseGeometry = rooms[k]
        if room.door is None:
            message = f"Room {room.id} has no door"
        elif doors[k] is None:
            message = f"Room {room.id}'s door {room.door} has no estimate in the plan"
        else:
            objects, where = (room.id, room.door), Point(xy[k])
            gaps = []
            if areas[k] is None:
                gaps.append("on a room with no area")
            elif not near_room[k]:
                gaps.append(f"{shapely.distance(rooms[k], where):.1f} m from the room")
            if hall_area.is_empty:
                gaps.append("on a plan with no hallways")
            elif not near_hall[k]:
                gaps.append(f"{shapely.distance(hall_area, where):.1f} m from the hallways")
            message = f"Room {room.id}'s door {room.door} is {' and '.join(gaps)}"
        problems.append(
            Problem(
                code="room-unreachable",
                severity=ERROR,
                message=message,
                objects=objects,
                geometry=where,
            )
        )
    return count


LEFT_OUT_REACH = 2.0
"""Metres around a left-out room's door (or its walk's first point) that its problem
frames."""


def _rooms_left_out(doc: Document, plan: FloorMap, problems: list[Problem]) -> int:
    """The walked rooms that the plan's builder left out (``rooms_left_out`` in the
    plan's ``extra``: each could not be placed without overlapping its neighbours, and
    why) and that are still not drawn, each a problem framed at its door in the plan (or
    where its walk starts when the plan has no estimate of the door). A room a person
    deleted is not left out."""
    recorded = plan.extra.get("rooms_left_out") if isinstance(plan.extra, dict) else None
    if not isinstance(recorded, dict):
        return 0
    drawn = {r.id for r in plan.rooms}
    left = sorted(rid for rid in recorded if rid not in drawn)
    # Each room's first walk (reversed, so that the first one written last wins).
    walks = {t.room: t for t in reversed(doc.traces) if t.kind == "room" and t.room}
    est = {e.id: e for e in plan.landmarks}
    for rid in left:
        t = walks.get(rid)
        door = est.get(t.door) if t is not None and t.door else None
        if door is not None:
            at: tuple[float, float] | None = (door.x, door.y)
        elif t is not None and len(t.points):
            at = (float(t.points[0][0]), float(t.points[0][1]))
        else:
            at = None
        problems.append(
            Problem(
                code="room-left-out",
                severity=WARNING,
                message=str(recorded[rid]),
                objects=(rid,) if door is None else (rid, door.id),
                geometry=Point(at).buffer(LEFT_OUT_REACH) if at else Point(),
            )
        )
    return len(left)


__all__ = ["Checks", "Problem", "check_plan", "compare_table", "components"]
