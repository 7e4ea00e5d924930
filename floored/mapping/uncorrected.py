"""The uncorrected map: what the crowdsourced data implies before any structure cue.

It is drawn the way prior systems (Jigsaw's occupancy grid from traces) drew it, and is
both what a surveyor sees on opening a raw file and the "Input" row of every comparison:

- landmark estimates and walls from each landmark's highest-weight sample;
- hallway area: the hallway traces buffered by half a hallway width, where the width is
  estimated from how far the landmarks' walls lie from the traces that pass them;
- rooms: the outline of each room's trace, moved so that it starts at its door's best
  sample (a room trace starts at its door, FORMAT.md section 1).
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import LineString, MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from floored.geometry import checked_union, exterior_ring, polygon_parts, ring_polygon
from floored.model import (
    Document,
    FloorMap,
    Hallway,
    LandmarkEstimate,
    Room,
    Trace,
    Wall,
)

DEFAULT_HALLWAY_WIDTH = 2.4
"""Metres; used when no landmark lies near a hallway trace to measure the width from."""
MIN_HALLWAY_WIDTH = 1.0
MAX_HALLWAY_WIDTH = 6.0
NEAR_TRACE = 4.0
"""A landmark farther than this from every hallway trace says nothing about its width."""
RINGS_ALONE = 1000
"""Rings of an area from which :func:`simplified` simplifies them one by one."""
TRACE_PIECE = 32
"""Points of a walk per piece in the width estimate's STRtree (see
:func:`estimate_hallway_width`)."""
SIMPLIFY = 0.05
"""Metres of outline simplification: below what a surveyor can see, keeps files small."""


def current_map(doc: Document) -> FloorMap:
    """The document's plan, or the uncorrected map when it has none yet (a raw input)."""
    return doc.map if doc.map is not None else build_uncorrected_map(doc)


def best_estimates(doc: Document) -> list[LandmarkEstimate]:
    """Each landmark's highest-weight sample: the input's estimate of it."""
    out = []
    for lm in doc.landmarks:
        x, y, phi, _, _ = lm.samples.best()
        out.append(LandmarkEstimate(id=lm.id, x=x, y=y, phi=phi))
    return out


def build_uncorrected_map(doc: Document) -> FloorMap:
    """Build the uncorrected map of ``doc`` from its landmarks and traces."""
    estimates, walls = [], []
    for lm in doc.landmarks:
        x, y, phi, wl, wr = lm.samples.best()
        estimates.append(LandmarkEstimate(id=lm.id, x=x, y=y, phi=phi))
        u = np.array([np.cos(phi), np.sin(phi)])
        p = np.array([x, y])
        a, b = p - wl * u, p + wr * u
        walls.append(
            Wall(
                id=f"W{lm.id}",
                a=(float(a[0]), float(a[1])),
                b=(float(b[0]), float(b[1])),
                landmarks=[lm.id],
            )
        )
    hallway_traces = [t for t in doc.traces if t.kind == "hallway"]
    width = estimate_hallway_width(hallway_traces, estimates)
    return FloorMap(
        walls=walls,
        hallways=trace_hallways(hallway_traces, width),
        rooms=trace_rooms(doc, estimates),
        landmarks=estimates,
        source="uncorrected",
        extra={"hallway_width": round(width, 3)},
    )


def estimate_hallway_width(traces: list[Trace], estimates: list[LandmarkEstimate]) -> float:
    """Twice the median distance from a landmark to the nearest hallway trace.

    People walk near a hallway's middle and landmarks sit on its walls, so that distance
    is about half the width. Clamped to a plausible range; a default without evidence.
    """
    if not traces or not estimates:
        return DEFAULT_HALLWAY_WIDTH
    # Each landmark's nearest trace through an STRtree: the distance to the union of
    # all traces cost n^2 on large floors (38 of 48 s of a 5,000-landmark export). The
    # tree holds pieces of TRACE_PIECE points of each trace, so a query measures the
    # pieces near it, not whole walks (a 4 km walk is near every landmark along it:
    # 260 of 430 s of the 20,000-landmark grid's network). A distance to a walk is the
    # least to its pieces; one per landmark and walk, as with whole walks.
    pieces, owner = [], []
    for k, t in enumerate(traces):
        pts = np.asarray(t.points, dtype=np.float64)
        for start in range(0, max(len(pts) - 1, 1), TRACE_PIECE - 1):
            pieces.append(LineString(pts[start : start + TRACE_PIECE]))
            owner.append(k)
    tree = shapely.STRtree(pieces)
    points = shapely.points([(e.x, e.y) for e in estimates])
    (which, piece), d = tree.query_nearest(points, max_distance=NEAR_TRACE, return_distance=True)
    walk = np.asarray(owner, dtype=np.int64)[piece]
    _, first = np.unique(np.column_stack([which, walk]), axis=0, return_index=True)
    d = d[np.sort(first)]
    d = d[d < NEAR_TRACE]
    if len(d) == 0:
        return DEFAULT_HALLWAY_WIDTH
    return float(np.clip(2.0 * np.median(d), MIN_HALLWAY_WIDTH, MAX_HALLWAY_WIDTH))


def trace_hallways(traces: list[Trace], width: float) -> list[Hallway]:
    """Hallway areas: the union of the traces buffered by half the width, one per part."""
    if not traces:
        return []
    area = checked_union(LineString(t.points).buffer(width / 2, cap_style="flat") for t in traces)
    hallways = []
    for i, part in enumerate(polygon_parts(simplified(area, SIMPLIFY)), start=1):
        holes = [np.asarray(r.coords)[:-1] for r in part.interiors]
        hallways.append(Hallway(id=f"H{i}", polygon=exterior_ring(part), holes=holes))
    return hallways


def simplified(area: BaseGeometry, tolerance: float) -> BaseGeometry:
    """``area.simplify(tolerance)`` (topology preserved), ring by ring when no two of
    its rings come within twice ``tolerance`` of each other.

    GEOS checks every simplified ring against the others, which grew much faster than
    the area (the 20,000-landmark grid's hallways, one part with 40,000 holes: 5 s for
    1,500 holes, 178 s for 6,200). A simplified section stays within ``tolerance`` of
    the ring it comes from, so rings farther apart than twice that cannot meet and are
    simplified alone to the very same rings; otherwise the whole area is simplified as
    before."""
    if not isinstance(area, Polygon | MultiPolygon) or area.is_empty:
        return area.simplify(tolerance)
    parts = list(area.geoms) if isinstance(area, MultiPolygon) else [area]
    rings = [[p.exterior, *p.interiors] for p in parts]
    flat = [r for rs in rings for r in rs]
    # Few rings: GEOS is quicker than the check of the rings' distances (same result).
    if len(flat) <= RINGS_ALONE or _rings_near(flat, 2.0 * tolerance):
        return area.simplify(tolerance)
    alone = shapely.simplify(shapely.polygons(flat), tolerance, preserve_topology=True)
    out, k = [], 0
    for rs in rings:
        own = [np.asarray(g.exterior.coords) for g in alone[k : k + len(rs)]]
        out.append(Polygon(own[0], own[1:]))
        k += len(rs)
    return out[0] if isinstance(area, Polygon) else MultiPolygon(out)


def _rings_near(rings: list, distance: float) -> bool:
    """Whether two of ``rings`` come within ``distance`` of each other (by their
    segments in an STRtree, so a ring around many others costs no more than they)."""
    coords, which = shapely.get_coordinates(rings, return_index=True)
    same = which[:-1] == which[1:]
    segments = shapely.linestrings(np.stack([coords[:-1][same], coords[1:][same]], axis=1))
    owner = which[:-1][same]
    left, right = shapely.STRtree(segments).query(segments, predicate="dwithin", distance=distance)
    return bool(np.any(owner[left] != owner[right]))


def room_walks(doc: Document) -> dict[str, Trace]:
    """Each room's longest walk (the one that best shows its outline), by room id."""
    by_room: dict[str, Trace] = {}
    for t in doc.traces:
        if t.kind == "room" and t.room is not None:
            if t.room not in by_room or len(t.points) > len(by_room[t.room].points):
                by_room[t.room] = t
    return by_room


def trace_rooms(doc: Document, estimates: list[LandmarkEstimate]) -> list[Room]:
    """One room per room id: the outline of its longest trace, started at its door."""
    best = {e.id: (e.x, e.y) for e in estimates}
    rooms = []
    for room_id, t in room_walks(doc).items():
        points = t.points
        if t.door in best:
            points = points - points[0] + np.asarray(best[t.door])
        parts = polygon_parts(ring_polygon(points).simplify(SIMPLIFY))
        if not parts:
            continue
        outline: Polygon = parts[0]
        rooms.append(Room(id=room_id, polygon=exterior_ring(outline), shape="polygon", door=t.door))
    return rooms
