"""The floor plan drawn from a solved adjustment.

- Landmarks: their evidence (voted positions) warped; those held by a wall sit on its
  solved line, at its orientation.
- Hallways: every straight hallway a rectangle on its solved centreline and width, from
  its warped nodes' extent, reaching the far wall of the hallway it meets at a junction;
  every walked stretch that no rectangle covers (a turn, a hallway not held straight)
  is kept as walked: its warped trace buffered by half the typical width. So the plan
  never covers less of the hallway traces than the input did.
- Rooms: a room with an accepted shape takes it at its warped door, turned with its
  door's wall; other rooms keep their walked outline, moved with their door. Then the
  rooms are arranged as a set: none overlaps another or a hallway.
- ``plan.extra["adjustment"]``: the warp (nodes, rotations, translations), so that
  traces can be drawn and checked in the plan's frame (:func:`plan_traces`).
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon

from floored.adjust.constraints import Angle, Constraint, RoomShape
from floored.adjust.deformation import bind_nearest, stack, warp_points
from floored.adjust.network import HallwayNetwork
from floored.adjust.solver import HallwayFit, LandmarkEvidence, Solution
from floored.geometry import exterior_ring, polygon_parts, ring_polygon, union
from floored.mapping.uncorrected import SIMPLIFY, best_estimates, room_walks
from floored.model import Corner, Document, FloorMap, Hallway, LandmarkEstimate, Room, Wall
from floored.structure.lines import angle_diff_pi
from floored.structure.rooms import place_room
from floored.structure.shapes import ShapeFit

SPILL_M = 1.0
"""Walked points at most this far outside the straight hallways are a spill over their
edge, not a hallway of their own."""
SPILL_RADIUS_M = 0.3
"""... and are kept as this much area around the steps (covered, not widened)."""
DEAD_END_M = 0.3
"""A walk turns back this short of a dead end's wall."""


def landmark_evidence(doc: Document) -> dict[str, LandmarkEvidence]:
    """Every landmark's best sample: the paper's input estimate."""
    return {e.id: LandmarkEvidence(np.array([e.x, e.y]), e.phi) for e in best_estimates(doc)}


def warp_free_points(sol: Solution, net: HallwayNetwork, points: np.ndarray) -> np.ndarray:
    """Points bound to their nearest nodes, warped."""
    if len(points) == 0 or len(net.nodes) == 0:
        return np.asarray(points, dtype=np.float64).reshape(-1, 2)
    b = bind_nearest(net.nodes, points)
    return warp_points(b, points, net.nodes, sol.rotation, sol.translation)[0]


def plan_traces(doc: Document, plan: FloorMap) -> list[np.ndarray]:
    """The document's traces in the plan's frame (warped by its adjustment, if any)."""
    adj = plan.extra.get("adjustment") if plan is not None else None
    traces = [np.asarray(t.points, dtype=np.float64) for t in doc.traces]
    if not isinstance(adj, dict) or not adj.get("nodes"):
        return traces
    nodes = np.asarray(adj["nodes"], dtype=np.float64).reshape(-1, 2)
    rot = np.asarray(adj["rotation"], dtype=np.float64)
    tr = np.asarray(adj["translation"], dtype=np.float64).reshape(-1, 2)
    if len(nodes) != len(rot) or len(nodes) != len(tr) or not traces:
        return traces
    allpts = np.vstack(traces) if traces else np.zeros((0, 2))
    moved = warp_points(bind_nearest(nodes, allpts), allpts, nodes, rot, tr)[0]
    out, k = [], 0
    for t in traces:
        out.append(moved[k : k + len(t)])
        k += len(t)
    return out


def solved_landmarks(net: HallwayNetwork, sol: Solution, ids: list[str]) -> list[LandmarkEstimate]:
    """Landmarks in the solved plan: their evidence warped, those held by a wall on its
    solved line at its orientation."""
    if not ids:
        return []
    binding = stack([sol.landmark_binding[i] for i in ids])
    xy_in = np.array([sol.evidence[i].xy for i in ids])
    moved, turn = warp_points(binding, xy_in, net.nodes, sol.rotation, sol.translation)
    out = []
    for k, lid in enumerate(ids):
        xy, phi = moved[k], float(np.mod(sol.evidence[lid].phi + turn[k], np.pi))
        wall = sol.walls.get(sol.wall_of.get(lid, ""))
        if wall is not None:
            n = np.array([-np.sin(wall.theta), np.cos(wall.theta)])
            xy = xy - ((xy - wall.origin) @ n) * n
            phi = float(np.mod(wall.theta, np.pi))
        out.append(LandmarkEstimate(lid, float(xy[0]), float(xy[1]), phi))
    return out


def _landmarks(doc: Document, net: HallwayNetwork, sol: Solution) -> list[LandmarkEstimate]:
    return solved_landmarks(net, sol, [lm.id for lm in doc.landmarks])


def _extent(net: HallwayNetwork, sol: Solution, h: HallwayFit) -> tuple[float, float]:
    """Where a straight hallway starts and ends along its solved centreline."""
    seg = net.segment(h.segment)
    moved = net.nodes[seg.nodes] + sol.translation[seg.nodes]
    s = (moved - h.origin()) @ h.direction()

    def reach(k: int) -> float:
        """How far past its end node a hallway goes: to the far wall of the hallway it
        meets there, or just past the last step at a dead end."""
        others = [o for o in net.segments_at(seg.nodes[k]) if o != seg.id]
        widths = [sol.hallways[o].width for o in others if o in sol.hallways]
        return 0.5 * max(widths) if widths else (0.5 * h.width if others else DEAD_END_M)

    lo, hi = int(np.argmin(s)), int(np.argmax(s))
    return float(s[lo]) - reach(lo), float(s[hi]) + reach(hi)


def _rectangle(h: HallwayFit, s0: float, s1: float) -> np.ndarray:
    o, u, n = h.origin(), h.direction(), h.normal()
    half = 0.5 * h.width
    return np.array(
        [o + s0 * u - half * n, o + s1 * u - half * n, o + s1 * u + half * n, o + s0 * u + half * n]
    )


def _hallways(
    doc: Document, net: HallwayNetwork, sol: Solution
) -> tuple[list[Hallway], list[Wall]]:
    hallways, walls = [], []
    rects = []
    held_by_side: dict[tuple[str, int], list[str]] = {}
    for lid, key in sol.wall_of.items():
        w = sol.walls.get(key)
        if w is not None and w.segment is not None:
            held_by_side.setdefault((w.segment, w.side), []).append(lid)
    for seg_id in sorted(sol.hallways):
        h = sol.hallways[seg_id]
        s0, s1 = _extent(net, sol, h)
        ring = _rectangle(h, s0, s1)
        rects.append(Polygon(ring))
        o, u = h.origin(), h.direction()
        wall_ids = []
        for side, tag in ((-1, "R"), (1, "L")):
            base = o + 0.5 * side * h.width * h.normal()
            a, b = base + s0 * u, base + s1 * u
            wid = f"W{seg_id}{tag}"
            walls.append(
                Wall(
                    wid,
                    (float(a[0]), float(a[1])),
                    (float(b[0]), float(b[1])),
                    sorted(held_by_side.get((seg_id, side), [])),
                )
            )
            wall_ids.append(wid)
        hallways.append(
            Hallway(
                id=seg_id,
                polygon=ring,
                walls=wall_ids,
                axis=(tuple(map(float, o + s0 * u)), tuple(map(float, o + s1 * u))),  # type: ignore[arg-type]
                width=float(h.width),
            )
        )
    hallways += _walked_rest(doc, net, sol, union(rects))
    return hallways, walls


def _walked_rest(
    doc: Document, net: HallwayNetwork, sol: Solution, covered: shapely.Geometry
) -> list[Hallway]:
    """Walked hallway area outside every straight hallway, kept as walked (warped)."""
    pieces = []
    half = 0.5 * net.width
    prepared = covered.buffer(0.05) if not covered.is_empty else covered
    if not prepared.is_empty:
        shapely.prepare(prepared)
    for t in doc.traces:
        if t.kind != "hallway" or len(t.points) < 2:
            continue
        p = warp_free_points(sol, net, t.points)
        out = (
            ~shapely.contains_xy(prepared, p[:, 0], p[:, 1])
            if not prepared.is_empty
            else np.ones(len(p), dtype=bool)
        )
        if not out.any():
            continue
        # Runs of uncovered points, each with one covered neighbour either side so
        # the kept area joins the hallway it leaves.
        idx = np.flatnonzero(out)
        breaks = np.flatnonzero(np.diff(idx) > 1)
        far = (
            shapely.distance(covered, shapely.points(p[idx]))
            if not covered.is_empty
            else np.full(len(idx), np.inf)
        )
        reach = dict(zip(idx.tolist(), far.tolist(), strict=True))
        for run in np.split(idx, breaks + 1):
            lo, hi = max(run[0] - 1, 0), min(run[-1] + 1, len(p) - 1)
            line = p[lo : hi + 1]
            # A walk that only steps past a straight hallway's edge is that hallway
            # drawn a little narrow or off: keep its steps, not a hallway's width.
            spill = max(reach[i] for i in run.tolist()) < SPILL_M
            radius = SPILL_RADIUS_M if spill else half
            if len(line) >= 2:
                pieces.append(LineString(line).buffer(radius, cap_style="flat"))
            else:
                pieces.append(shapely.Point(line[0]).buffer(radius))
    if not pieces:
        return []
    rest = union(pieces)
    if not covered.is_empty:
        rest = rest.difference(covered)
    out = []
    for k, part in enumerate(polygon_parts(rest.simplify(SIMPLIFY)), start=1):
        if part.area < 0.5:
            continue
        holes = [np.asarray(r.coords)[:-1] for r in part.interiors]
        out.append(Hallway(id=f"A{k}", polygon=exterior_ring(part), holes=holes))
    return out


def _corners(constraints: list[Constraint], sol: Solution) -> list[Corner]:
    out = []
    for c in sorted((c for c in constraints if isinstance(c, Angle)), key=lambda c: c.key):
        if c.a not in sol.hallways or c.b not in sol.hallways:
            continue
        ha, hb = sol.hallways[c.a], sol.hallways[c.b]
        m = np.column_stack([ha.direction(), -hb.direction()])
        try:
            ta, _ = np.linalg.solve(m, hb.origin() - ha.origin())
            x = ha.origin() + ta * ha.direction()
        except np.linalg.LinAlgError:
            x = np.asarray(c.point)
        out.append(
            Corner(
                f"C{len(out) + 1}",
                float(x[0]),
                float(x[1]),
                float(c.angle_deg),
                "accepted",
                [c.a, c.b],
            )
        )
    return out


def _rooms(
    doc: Document,
    net: HallwayNetwork,
    sol: Solution,
    landmarks: list[LandmarkEstimate],
    constraints: list[Constraint],
    hallways: shapely.Geometry,
) -> list[Room]:
    """Every room with a walk: its accepted shape, or its walked outline, at its door."""
    est = {e.id: e for e in landmarks}
    shapes = {c.room: c for c in constraints if isinstance(c, RoomShape)}
    walks = room_walks(doc)
    rooms = []
    for room_id in sorted(walks):
        t = walks[room_id]
        door = est.get(t.door or "")
        if door is None:
            continue
        raw_phi = doc.landmark(door.id).samples.best()[2]
        turn = float(angle_diff_pi(door.phi, raw_phi))
        door_xy = np.array([door.x, door.y])
        c = shapes.get(room_id)
        if c is not None:
            fit = ShapeFit(c.shape, np.asarray(c.ring), 0.0, 0.0, c.center, c.radius, c.angle_deg)
            placed = place_room(
                room_id,
                c.door,
                fit,
                np.asarray(c.door_point),
                door_xy,
                turn,
                door.phi,
                hallways,
                Polygon(),
                c.inset,
            )
            rooms.append(placed.room)
            continue
        pts = np.asarray(t.points, dtype=np.float64)
        ca, sa = np.cos(turn), np.sin(turn)
        rel = pts - pts[0]
        moved = np.column_stack([ca * rel[:, 0] - sa * rel[:, 1], sa * rel[:, 0] + ca * rel[:, 1]])
        parts = polygon_parts(ring_polygon(moved + door_xy).simplify(SIMPLIFY))
        if parts:
            rooms.append(Room(room_id, exterior_ring(parts[0]), "polygon", door.id))
    return rooms


def build_plan(
    doc: Document,
    net: HallwayNetwork,
    sol: Solution,
    constraints: list[Constraint],
) -> tuple[FloorMap, list[str]]:
    """The plan of a solved adjustment, and sentences about rooms left out or trimmed."""
    from floored.structure.room_set import arrange_rooms

    landmarks = _landmarks(doc, net, sol)
    hallways, walls = _hallways(doc, net, sol)
    held = {lid for w in walls for lid in w.landmarks}
    for e in landmarks:  # a landmark on no solved wall keeps a wall of its own
        if e.id in held:
            continue
        _, _, _, wl, wr = doc.landmark(e.id).samples.best()
        u = np.array([np.cos(e.phi), np.sin(e.phi)])
        a, b = np.array([e.x, e.y]) - wl * u, np.array([e.x, e.y]) + wr * u
        walls.append(
            Wall(f"W{e.id}", (float(a[0]), float(a[1])), (float(b[0]), float(b[1])), [e.id])
        )
    hall_area = union(ring_polygon(h.polygon, h.holes) for h in hallways)
    rooms = _rooms(doc, net, sol, landmarks, constraints, hall_area)
    doors = {e.id: (e.x, e.y) for e in landmarks}
    arranged = arrange_rooms(rooms, hall_area, doors=doors)
    plan = FloorMap(
        walls=walls,
        hallways=hallways,
        rooms=arranged.rooms,
        landmarks=landmarks,
        corners=_corners(constraints, sol),
        source="optimized" if constraints else "uncorrected",
        extra={
            "hallway_width": round(net.width, 3),
            "adjustment": {
                "nodes": np.round(net.nodes, 4).tolist(),
                "rotation": np.round(sol.rotation, 8).tolist(),
                "translation": np.round(sol.translation, 4).tolist(),
            },
        },
    )
    return plan, [i.message for i in arranged.issues]
