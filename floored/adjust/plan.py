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
  traces can be drawn and checked in the plan's frame (:func:`plan_traces`), and the
  standard errors of the hallways, walls and landmarks
  (:func:`floored.adjust.uncertainty.standard_errors`).
"""

from __future__ import annotations

import functools

import numpy as np
import shapely
import shapely.affinity
from shapely.geometry import LineString, Point, Polygon
from shapely.ops import nearest_points

from floored.adjust.constraints import HALLWAY_SIDES, Angle, Constraint, RoomShape, hallway_wall_id
from floored.adjust.deformation import Binding, bind_along_chain, bind_nearest, stack, warp_points
from floored.adjust.nearby import NearbyArea
from floored.adjust.network import HallwayNetwork
from floored.adjust.room_rows import with_room_rows
from floored.adjust.solver import HallwayFit, LandmarkEvidence, Solution
from floored.adjust.uncertainty import standard_errors
from floored.geometry import (
    exterior_ring,
    overlay_difference,
    overlay_intersection,
    polygon_parts,
    ring_polygon,
    room_polygon,
    union,
)
from floored.mapping.uncorrected import SIMPLIFY, best_estimates, room_walks
from floored.model import (
    Circle,
    Corner,
    Document,
    FloorMap,
    Hallway,
    LandmarkEstimate,
    Room,
    Wall,
)
from floored.model.samples import normalise_phi
from floored.structure.lines import angle_diff_pi
from floored.structure.room_set import ArrangedRooms, arrange_rooms
from floored.structure.rooms import DOOR_REACH_M, entered, place_room
from floored.structure.shapes import ShapeFit

SPILL_M = 1.0
"""Walked points at most this far outside the straight hallways are a spill over their
edge, not a hallway of their own."""
SPILL_RADIUS_M = 0.3
"""... and are kept as this much area around the steps (covered, not widened)."""
DEAD_END_M = 0.3
"""A walk turns back this short of a dead end's wall."""
WALK_MARGIN_M = 0.3
"""A walk's run along a straight hallway that lies outside the hallway at its first or
last step (by the line fitted to its steps) is moved across it there, just far enough to
bring it this far inside its wall (see :func:`walk_shifts`)."""
DOOR_SNAP_M = 3.0
"""A door whose estimate lies this deep or less inside the plan's hallway area is moved,
across its wall towards its room, to the hallway's edge (see :func:`door_on_edge`)."""
DOOR_SNAP_STEP_M = 0.05
"""... found to this step ..."""
DOOR_RAY_DEG = 60.0
"""... in a direction at most this far from the way into its room."""
DOOR_TO_ROOM_M = 4.0
"""A door left this far or less from its trimmed room moves onto the room's side that
meets the hallways (see :func:`_doors_onto_rooms`): about the door estimates' own error
on the roughest simulated floors (grid: up to 3.6 m)."""
ENTRY_OVERLAP = 0.1
"""A room placed again to give it a way in may overlap the other rooms by this share of
its area at most (the arrangement then cuts the overlap between them)."""
ROOM_GAP_M = DOOR_TO_ROOM_M
"""A room with no way in moves this far at most onto the hallways (see
:func:`_rooms_onto_hallways`): the door estimates' own error on the roughest simulated
floors, as for the doors."""
UNHELD_WALL_M = 1.5
"""A landmark that no solved wall holds (its wall proposal pending, rejected or never
made) is drawn on a stub of its own wall, at most this long each side: its sampled wall
lengths at its own orientation, 10 m and more, would cross the solved rooms and
hallways as lines that read as mistakes (the input map, the Before view, keeps them
whole)."""
DOOR_MEET_M = 0.05
"""Where a room's outline comes this close to the hallway area, the two meet."""
WALK_OUTLINES_KEPT = 16384
"""Room walk outlines remembered (:func:`walk_outline`): more rooms than a floor of
5,000 landmarks has, a few tens of MB at most."""


def landmark_evidence(doc: Document) -> dict[str, LandmarkEvidence]:
    """Every landmark's best sample: the paper's input estimate."""
    return {e.id: LandmarkEvidence(np.array([e.x, e.y]), e.phi) for e in best_estimates(doc)}


def walk_binding(doc: Document, nodes: np.ndarray, points: np.ndarray) -> Binding:
    """The binding of the document's walk points to the graph's nodes, remembered on
    the document: every plan of an optimise warps the same walks through the same
    nodes (only the node transforms change), and binding a million points took a
    third of a second each time. Keyed by the bytes of both, so an edited walk or
    another graph binds again."""
    nodes = np.ascontiguousarray(nodes, dtype=np.float64)
    points = np.ascontiguousarray(points, dtype=np.float64)
    key = (nodes.shape, points.shape, hash(nodes.tobytes()), hash(points.tobytes()))
    cache: dict = doc.__dict__.setdefault("_walk_bindings", {})
    if key not in cache:
        if len(cache) >= 4:  # hallway walks, all walks, and an edit or two
            cache.pop(next(iter(cache)))
        cache[key] = bind_nearest(nodes, points)
    return cache[key]


def warped_walks(doc: Document, net: HallwayNetwork, sol: Solution) -> dict[int, np.ndarray]:
    """Every hallway walk (by its index in the document's traces) through the warp, all
    in one binding (one k-d tree of the nodes, not one per walk: that was quadratic on
    large floors)."""
    keys = [k for k, t in enumerate(doc.traces) if t.kind == "hallway" and len(t.points) >= 2]
    if not keys:
        return {}
    pts = [np.asarray(doc.traces[k].points, dtype=np.float64) for k in keys]
    allpts = np.vstack(pts)
    if len(net.nodes) == 0:
        moved = allpts
    else:
        binding = walk_binding(doc, net.nodes, allpts)
        if net.released:
            firsts = np.concatenate([[0], np.cumsum([len(p) for p in pts])[:-1]])
            starts = {doc.traces[k].id: int(f) for k, f in zip(keys, firsts, strict=True)}
            binding = _along_released(binding, starts, allpts, released_runs(doc, net))
        moved = warp_points(binding, allpts, net.nodes, sol.rotation, sol.translation)[0]
    cuts = np.cumsum([len(p) for p in pts])[:-1]
    return dict(zip(keys, np.split(moved, cuts), strict=True))


def walk_starts(doc: Document, net: HallwayNetwork, sol: Solution) -> tuple[np.ndarray, np.ndarray]:
    """Every hallway walk's first point in the input and in the plan of ``sol``: warped,
    then moved onto its hallway as :func:`walk_shifts` moves it (both move with the
    floor as a whole, so the shift of :func:`floored.adjust.anchor.anchored` leaves
    their difference as it is). The warped walks and shifts are remembered on ``sol``,
    for :func:`carry_walks` to hand to the anchored solution."""
    warped = warped_walks(doc, net, sol)
    walks = walk_shifts(doc, net, sol, warped)
    sol.__dict__["_walks"] = (warped, walks)
    keys = sorted(warped)
    if not keys:
        return np.zeros((0, 2)), np.zeros((0, 2))
    inp = np.array([doc.traces[k].points[0] for k in keys], dtype=np.float64)
    out = np.array(
        [shifted(warped[k][:1], walks.get(doc.traces[k].id))[0] for k in keys],
        dtype=np.float64,
    )
    return inp, out


def carry_walks(sol: Solution, placed: Solution) -> Solution:
    """``placed`` (``sol`` shifted as a whole) with the warped walks and walk shifts that
    :func:`walk_starts` remembered on ``sol``, the walks moved by the same shift (the
    shifts stay: they do not change with the floor's place), so that
    :func:`_solved_parts` need not warp and shift every walk again."""
    known = sol.__dict__.get("_walks")
    if known is not None and len(sol.translation):
        warped, walks = known
        shift = placed.translation[0] - sol.translation[0]
        placed.__dict__["_walks"] = ({k: w + shift for k, w in warped.items()}, walks)
    return placed


def released_runs(doc: Document, net: HallwayNetwork) -> list[dict]:
    """The walk runs warped along their segment instead of with a node the segment no
    longer holds (``HallwayNetwork.released``), in the plan's adjustment record, so
    that :func:`plan_traces` warps the walks as the plan was drawn from them."""
    out = []
    for arm, node in net.released:
        seg = net.segment(arm)
        for ti, i, j in seg.runs:
            out.append(
                {
                    "trace": doc.traces[ti].id,
                    "first": int(i),
                    "last": int(j),
                    "node": int(node),
                    "nodes": [int(n) for n in seg.nodes],
                    "stations": [round(float(v), 4) for v in seg.stations],
                    "phi": round(float(seg.phi), 8),
                    "centre": [round(float(v), 4) for v in seg.centre],
                }
            )
    return out


def _along_released(
    binding: Binding, starts: dict[str, int], allpts: np.ndarray, runs: list[dict]
) -> Binding:
    """``binding`` with the points of each released run (:func:`released_runs`) that
    were bound to its released node bound along its segment's chain instead;
    ``starts``: each walk's first row in ``allpts`` by trace id."""
    nodes, weights = binding.nodes.copy(), binding.weights.copy()
    for run in runs:
        first = starts.get(run["trace"])
        if first is None:
            continue
        r = np.arange(first + run["first"], first + run["last"] + 1)
        r = r[(r < len(allpts))]
        r = r[(nodes[r] == run["node"]).any(axis=1)]
        if not len(r):
            continue
        u = np.array([np.cos(run["phi"]), np.sin(run["phi"])])
        s = (allpts[r] - np.asarray(run["centre"], dtype=np.float64)) @ u
        along = bind_along_chain(run["nodes"], run["stations"], s)
        k = along.nodes.shape[1]
        if k > nodes.shape[1]:
            nodes = np.pad(nodes, ((0, 0), (0, k - nodes.shape[1])))
            weights = np.pad(weights, ((0, 0), (0, k - weights.shape[1])))
        nodes[r] = 0
        weights[r] = 0.0
        nodes[r, :k] = along.nodes
        weights[r, :k] = along.weights
    return Binding(nodes, weights)


def walk_shifts(
    doc: Document, net: HallwayNetwork, sol: Solution, warped: dict[int, np.ndarray]
) -> dict[str, list[tuple[int, float, float]]]:
    """How each walk is moved across the straight hallways it walks, after the warp.

    The warp moves the floor smoothly, so walks that the input placed a few metres
    beside the others (a walk matched to the map with an error) stay beside the hallway
    they walked, and a walk that entered a hallway a degree or two off its heading
    drifts across it. Each run of a walk along a hallway held straight is therefore
    moved across it, at its first and at its last step, by the least that brings it
    ``WALK_MARGIN_M`` inside the hallway's walls (:func:`run_offsets`): a per-walk
    correction of place and heading, as pose-graph SLAM makes per pose. Keys per trace
    id: (point index, dx, dy) at each run's first and last point (zero for ends that
    stay; ``SEAM`` inside them), and where its middle bows out (:func:`_bulges`);
    between them and beyond, the shift is interpolated in point index
    (:func:`shifted`), so the walk stays one line. ``warped``: :func:`warped_walks`.

    Measured over the 30 simulated floors (seeds 1-5): moving runs by their median step
    alone left 55 m of a corridor walk that entered 1.5 degrees off outside the hallway,
    drawn as a walked strip beside it (corridor seed 2, hallway F 71.1%; 76.2% now);
    the mean map F went from 93.3 to 93.6% and the room IoU from 0.674 to 0.681."""
    keys: dict[int, list[tuple[int, float, float]]] = {}
    moved_any: set[int] = set()
    for seg in net.segments:
        h = sol.hallways.get(seg.id)
        for ti, i, j in seg.runs:
            di = dj = np.zeros(2)
            inner: list[tuple[int, float, float]] = []
            if h is not None:
                run = warped[ti][i : j + 1]
                ends = run_offsets(run, h)
                room = max(0.5 * h.width - WALK_MARGIN_M, 0.0)
                di, dj = (-(off - np.clip(off, -room, room)) * h.normal() for off in ends)
                inner = _bulges(run, h, room, ends, i)
                if np.any(di) or np.any(dj) or inner:
                    moved_any.add(ti)
            # A run's keys sit a quarter step inside its ends: two runs of one walk share
            # the point where it turns, and keys of both at that one index made the
            # interpolation take one run's shift for the other's points (whichever
            # sorted first), so a run could be moved by its neighbour's correction.
            keys.setdefault(ti, []).extend(
                [
                    (i + SEAM, float(di[0]), float(di[1])),
                    *inner,
                    (j - SEAM, float(dj[0]), float(dj[1])),
                ]
            )
    return {doc.traces[ti].id: sorted(keys[ti]) for ti in sorted(moved_any)}


SEAM = 0.25
"""Where a run's first and last shift keys sit, in steps inside its ends (see
:func:`walk_shifts`): the point two runs share gets the mean of their shifts."""
BULGE_STEPS = 12
"""Steps (about 8 m) of a run over which one bulge of it is measured (its median
offset), for :func:`_bulges`."""


def _bulges(
    run: np.ndarray, h: HallwayFit, room: float, ends: tuple[float, float], first: int
) -> list[tuple[int, float, float]]:
    """Keys (point index, dx, dy) that also bring the middle of a run inside its
    hallway where the run bows out of it between its ends (a walk whose heading
    wandered mid-run: moved at its ends alone, its middle stayed outside, drawn as a
    walked strip beside the hallway that cut the rooms there out; lshape seed 100 at
    100 particles lost four rooms so). Each stretch of ``BULGE_STEPS`` steps that,
    after the ends' shift interpolated, still lies more than ``room`` off the
    centreline by its median gets a key at its middle; none otherwise."""
    n = len(run)
    if n < 3 * BULGE_STEPS:
        return []
    rel = run - h.origin()
    off = rel @ h.normal()
    t = np.linspace(0.0, 1.0, n)
    fixed = [o - np.clip(o, -room, room) for o in ends]
    off = off - ((1 - t) * fixed[0] + t * fixed[1])  # after the ends' shift
    keys = []
    for lo in range(BULGE_STEPS, n - BULGE_STEPS, BULGE_STEPS):
        m = float(np.median(off[lo - BULGE_STEPS // 2 : lo + BULGE_STEPS // 2]))
        excess = m - float(np.clip(m, -room, room))
        if excess:
            base = (1 - t[lo]) * fixed[0] + t[lo] * fixed[1]
            d = -(base + excess) * h.normal()
            keys.append((first + lo, float(d[0]), float(d[1])))
    return keys


def run_offsets(points: np.ndarray, h: HallwayFit) -> tuple[float, float]:
    """Where a walk's run lies across a straight hallway at its first and at its last
    step: a line fitted by least squares to the steps' offsets against their stations,
    so that a walk whose heading was off by a degree or two (its offset growing along
    the run) is measured at both ends, not only at its middle; the hand swing averages
    out."""
    rel = points - h.origin()
    s, off = rel @ h.direction(), rel @ h.normal()
    if len(s) < 3 or float(np.ptp(s)) < 1e-6:
        m = float(np.median(off))
        return m, m
    slope, icept = np.polyfit(s, off, 1)
    return float(icept + slope * s[0]), float(icept + slope * s[-1])


def shifted(points: np.ndarray, keys: list[tuple[int, float, float]] | None) -> np.ndarray:
    """``points`` moved by a walk's shift keys (see :func:`walk_shifts`)."""
    if not keys:
        return points
    k = np.asarray(keys, dtype=np.float64).reshape(-1, 3)
    idx = np.arange(len(points), dtype=np.float64)
    return points + np.column_stack(
        [np.interp(idx, k[:, 0], k[:, 1]), np.interp(idx, k[:, 0], k[:, 2])]
    )


def plan_traces(doc: Document, plan: FloorMap, kind: str | None = None) -> list[np.ndarray]:
    """The document's traces in the plan's frame (warped by its adjustment, and each walk
    moved onto the hallways it walks, if any); with ``kind``, only the traces of that
    kind, in document order."""
    adj = plan.extra.get("adjustment") if plan is not None else None
    chosen = [t for t in doc.traces if kind is None or t.kind == kind]
    traces = [np.asarray(t.points, dtype=np.float64).reshape(-1, 2) for t in chosen]
    if not isinstance(adj, dict) or not adj.get("nodes"):
        return traces
    nodes = np.asarray(adj["nodes"], dtype=np.float64).reshape(-1, 2)
    rot = np.asarray(adj["rotation"], dtype=np.float64)
    tr = np.asarray(adj["translation"], dtype=np.float64).reshape(-1, 2)
    if len(nodes) == 0 or len(nodes) != len(rot) or len(nodes) != len(tr) or not traces:
        return traces
    allpts = np.vstack(traces)
    binding = walk_binding(doc, nodes, allpts)
    runs = adj.get("released_runs")
    if isinstance(runs, list) and runs:
        firsts = np.concatenate([[0], np.cumsum([len(t) for t in traces])[:-1]])
        starts = {t.id: int(f) for t, f in zip(chosen, firsts, strict=True)}
        try:
            binding = _along_released(binding, starts, allpts, runs)
        except (KeyError, TypeError, ValueError, IndexError):  # a hand-edited record
            pass
    moved = warp_points(binding, allpts, nodes, rot, tr)[0]
    walks = adj.get("walk_shifts")
    walks = walks if isinstance(walks, dict) else {}
    out, k = [], 0
    for t, trace in zip(traces, chosen, strict=True):
        keys = walks.get(trace.id)
        try:
            out.append(shifted(moved[k : k + len(t)], keys if isinstance(keys, list) else None))
        except (TypeError, ValueError):  # a hand-edited key list: the warp alone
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
        xy, phi = moved[k], float(normalise_phi(sol.evidence[lid].phi + turn[k]))
        wall = sol.walls.get(sol.wall_of.get(lid, ""))
        if wall is not None:
            n = np.array([-np.sin(wall.theta), np.cos(wall.theta)])
            xy = xy - ((xy - wall.origin) @ n) * n
            phi = float(normalise_phi(wall.theta))
        out.append(LandmarkEstimate(lid, float(xy[0]), float(xy[1]), phi))
    return out


def _landmarks(doc: Document, net: HallwayNetwork, sol: Solution) -> list[LandmarkEstimate]:
    return solved_landmarks(net, sol, [lm.id for lm in doc.landmarks])


def _extent(net: HallwayNetwork, sol: Solution, h: HallwayFit) -> tuple[float, float]:
    """Where a straight hallway starts and ends along its solved centreline."""
    seg = net.segment(h.segment)
    ids = seg.nodes + [n for chain in seg.chains for n in chain]  # bundles reach too
    moved = net.nodes[ids] + sol.translation[ids]
    s = (moved - h.origin()) @ h.direction()

    def reach(k: int) -> float:
        """How far past its end node a hallway goes: to the far wall of the hallway it
        meets there, or just past the last step at a dead end."""
        others = [o for o in net.segments_at(ids[k]) if o != seg.id]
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
    doc: Document,
    net: HallwayNetwork,
    sol: Solution,
    walks: dict[str, list[tuple[int, float, float]]],
    warped: dict[int, np.ndarray],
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
        for side, tag in HALLWAY_SIDES:
            base = o + 0.5 * side * h.width * h.normal()
            a, b = base + s0 * u, base + s1 * u
            wid = hallway_wall_id(seg_id, tag)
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
    hallways += _walked_rest(doc, net, sol, union(rects), walks, warped)
    return hallways, walls


def _walked_rest(
    doc: Document,
    net: HallwayNetwork,
    sol: Solution,
    covered: shapely.Geometry,
    walks: dict[str, list[tuple[int, float, float]]],
    warped: dict[int, np.ndarray],
) -> list[Hallway]:
    """Walked hallway area outside every straight hallway, kept as walked (``warped``,
    and moved by ``walks``)."""
    pieces = []
    half = 0.5 * net.width
    prepared = covered.buffer(0.05) if not covered.is_empty else covered
    if not prepared.is_empty:
        shapely.prepare(prepared)
    for k, warped_points in sorted(warped.items()):
        t = doc.traces[k]
        p = shifted(warped_points, walks.get(t.id))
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
        rest = overlay_difference(rest, covered)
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
        if c.angle_deg % 180.0 == 0.0:  # two hallways held parallel (a jog) meet at none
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


def door_on_edge(
    door_xy: np.ndarray, room_way: np.ndarray, hallways: shapely.Geometry
) -> np.ndarray:
    """Where a room's door may go: a door is in the wall between its room and a hallway,
    so a door estimate that the hallway area covers (a door placed across its wall, or a
    hallway drawn a little wide) moves to the nearest edge of that area on its room's
    side (within ``DOOR_RAY_DEG`` of ``room_way``, the way from the door into its room);
    at most ``DOOR_SNAP_M``, else it stays. The door's own orientation is not used: a
    door whose wall orientation is off is just the door that no wall holds. Without
    this the room arrangement trims the room's door side off with the hallway area and
    the room is left with no way in. :func:`_rooms` takes it only where it leaves the
    room more of its area (a door at an inside corner, covered by the other hallway's
    area, says little of which way its room lies)."""
    if hallways.is_empty or not shapely.contains_xy(hallways, *door_xy):
        return door_xy
    way = float(np.arctan2(room_way[1], room_way[0]))
    rays = way + np.radians(np.arange(-DOOR_RAY_DEG, DOOR_RAY_DEG + 1e-9, 5.0))
    u = np.column_stack([np.cos(rays), np.sin(rays)])  # (r, 2)
    steps = np.arange(1, int(DOOR_SNAP_M / DOOR_SNAP_STEP_M) + 1) * DOOR_SNAP_STEP_M
    pts = door_xy + steps[None, :, None] * u[:, None, :]  # (r, s, 2)
    inside = shapely.contains_xy(hallways, pts[..., 0], pts[..., 1])
    exits = np.where((~inside).any(axis=1), np.argmax(~inside, axis=1), len(steps))
    # The shortest way out; of equal ones, the ray nearest the room's way.
    best = min(range(len(rays)), key=lambda r: (exits[r], abs(rays[r] - way)))
    return pts[best, exits[best]] if exits[best] < len(steps) else door_xy


def door_to_hallway(door_xy: np.ndarray, hallways: shapely.Geometry) -> np.ndarray:
    """A door estimate outside the hallways, farther than ``DOOR_REACH_M`` from them but
    at most ``DOOR_TO_ROOM_M``, moves to the nearest point of their edge: a door that no
    hallway wall holds (its landmark bound to no solved wall) would leave its room
    placed off the hallways with no way in. :func:`_rooms` takes it only where the room
    placed there keeps a way in."""
    if hallways.is_empty:
        return door_xy
    here = Point(float(door_xy[0]), float(door_xy[1]))
    gap = hallways.distance(here)
    if gap <= DOOR_REACH_M or gap > DOOR_TO_ROOM_M:
        return door_xy
    _, to = nearest_points(here, hallways.boundary)
    return np.array([to.x, to.y])


def _rotated(v: np.ndarray, angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def _kept_area(room: Room | None, hallways: shapely.Geometry) -> float:
    """The area of a placed room outside the hallways (what the arrangement leaves it)."""
    if room is None:
        return -1.0
    poly = room_polygon(room)
    return float(
        poly.area - (overlay_intersection(poly, hallways).area if not hallways.is_empty else 0)
    )


def _placed(
    room_id: str,
    c: RoomShape | None,
    pts: np.ndarray,
    door: LandmarkEstimate,
    turn: float,
    door_xy: np.ndarray,
    hallways: shapely.Geometry,
    others: shapely.Geometry | None = None,
) -> Room | None:
    """A room at a door place: its accepted shape ``c``, or else its walk ``pts`` as
    walked, turned with its door's wall by ``turn``. With ``others`` (the other rooms'
    area), the second try for a room that the first left with no way in."""
    if c is not None:
        fit = ShapeFit(c.shape, np.asarray(c.ring), 0.0, 0.0, c.center, c.radius, c.angle_deg)
        return place_room(
            room_id,
            c.door,
            fit,
            np.asarray(c.door_point),
            door_xy,
            turn,
            door.phi,
            hallways,
            Polygon() if others is None else others,
            c.inset,
            need_entry=others is not None,
        ).room
    # A walked outline as walked, turned with its wall. On the second try (``others``
    # given: the other rooms' area) the quarter turn about the door that keeps it a way
    # in, with the least overlap of hallways and rooms, as place_room does.
    outline = walk_outline(np.ascontiguousarray(pts - pts[0], dtype=np.float64).tobytes())
    if outline is None:
        return None
    best: tuple | None = None
    for k in range(4 if others is not None else 1):
        angle = turn + k * np.pi / 2
        ca, sa = float(np.cos(angle)), float(np.sin(angle))
        poly = shapely.affinity.affine_transform(
            outline, [ca, -sa, sa, ca, float(door_xy[0]), float(door_xy[1])]
        )
        if others is None:
            return Room(room_id, exterior_ring(poly), "polygon", door.id)
        in_hall = overlay_intersection(poly, hallways).area if not hallways.is_empty else 0.0
        in_rooms = overlay_intersection(poly, others).area if not others.is_empty else 0.0
        key = (not entered(poly, hallways, door_xy, in_hall), round(in_hall + in_rooms, 3), k)
        if best is None or key < best[0]:
            best = (key, poly)
    assert best is not None
    return Room(room_id, exterior_ring(best[1]), "polygon", door.id)


@functools.lru_cache(maxsize=WALK_OUTLINES_KEPT)
def walk_outline(relative: bytes) -> Polygon | None:
    """The outline of a room walk (its points relative to its first, as float64 bytes:
    the cache key): made valid, simplified, its largest part; None when nothing is
    left. A walk does not change between solves, only where its door puts it, so each
    plan turns and moves this instead of making the walk valid again (on a floor of
    900 walked rooms that was a second of every solve)."""
    rel = np.frombuffer(relative, dtype=np.float64).reshape(-1, 2)
    parts = polygon_parts(ring_polygon(rel).simplify(SIMPLIFY))
    return parts[0] if parts else None


def _rooms(
    doc: Document,
    net: HallwayNetwork,
    sol: Solution,
    landmarks: list[LandmarkEstimate],
    constraints: list[Constraint],
    hallways: shapely.Geometry,
) -> tuple[list[Room], dict[str, np.ndarray]]:
    """Every room with a walk: its accepted shape, or its walked outline, at its door;
    and the doors moved onto the hallways' edge (:func:`door_on_edge`)."""
    est = {e.id: e for e in landmarks}
    shapes = {c.room: c for c in constraints if isinstance(c, RoomShape)}
    walks = room_walks(doc)
    rooms = []
    tries: list[tuple] = []
    moved_doors: dict[str, np.ndarray] = {}
    shapely.prepare(hallways)
    nearby = NearbyArea(hallways)
    for room_id in sorted(walks):
        t = walks[room_id]
        door = est.get(t.door or "")
        if door is None:
            continue
        raw_phi = doc.landmark(door.id).samples.best()[2]
        turn = float(angle_diff_pi(door.phi, raw_phi))
        c = shapes.get(room_id)
        pts = np.asarray(t.points, dtype=np.float64)

        if c is not None:
            way = np.asarray(c.ring, dtype=np.float64).mean(axis=0) - np.asarray(c.door_point)
        else:
            way = pts.mean(axis=0) - pts[0]
        here = np.array([door.x, door.y])
        # Only the hallways this room can reach (the same results, without measuring
        # every room against the whole floor's hallways).
        near = nearby.around(here, _room_reach(c, pts))
        shapely.prepare(near)
        room = _placed(room_id, c, pts, door, turn, here, near)
        edge = door_on_edge(here, _rotated(way, turn), near)
        if edge is not here:
            at_edge = _placed(room_id, c, pts, door, turn, edge, near)
            if _kept_area(at_edge, near) >= _kept_area(room, near):
                room = at_edge
                moved_doors[door.id] = edge
        if room is not None:
            rooms.append(room)
            tries.append((room_id, c, pts, door, turn, moved_doors.get(door.id, here)))
    return _entries(rooms, tries, hallways, moved_doors), moved_doors


def _room_reach(c: RoomShape | None, pts: np.ndarray) -> float:
    """How far from its door's estimate any place of a room can reach: its outline
    (grown, turned about any point of it) at its door, moved to a hallway's edge
    (``DOOR_SNAP_M``) and then towards a hallway (``DOOR_TO_ROOM_M``), with a metre
    to spare."""
    if c is not None:
        ring = np.asarray(c.ring, dtype=np.float64).reshape(-1, 2)
        origin = np.asarray(c.door_point, dtype=np.float64)
        far = float(np.hypot(*(ring - origin).T).max(initial=0.0)) + max(3.0 * c.inset, 0.5)
        if c.center is not None and c.radius is not None:
            gap = float(np.hypot(*(np.asarray(c.center, dtype=np.float64) - origin)))
            far = max(far, gap + c.radius + c.inset)
        far *= 2.0  # the outline turns about its point nearest the door, anywhere on it
    else:
        far = float(np.hypot(*(pts - pts[0]).T).max(initial=0.0))
    return far + DOOR_SNAP_M + DOOR_TO_ROOM_M + 1.0


def _entries(
    rooms: list[Room], tries: list[tuple], hallways: shapely.Geometry, moved_doors: dict
) -> list[Room]:
    """The second try for every room placed with no way in (it lies across a hallway
    from its door, or its door is off the hallways: :func:`door_to_hallway`): placed
    again against the hallways *and the other rooms*, it takes the new place only where
    that gives it a way in and overlaps the other rooms by at most ``ENTRY_OVERLAP`` of
    its area, so that a room made reachable never takes its neighbours' area (measured
    on the 30 bench floors: flipping without looking at the neighbours left 8 more rooms
    out and cost 0.7 points of whole-map F)."""
    polys = [room_polygon(r) for r in rooms]
    tree = shapely.STRtree(polys)
    nearby = NearbyArea(hallways)
    for k, (room_id, c, pts, door, turn, here) in enumerate(tries):
        # The hallways this room can reach (see _rooms).
        halls = nearby.around(np.array([door.x, door.y]), _room_reach(c, pts))
        if entered(polys[k], halls, here):
            continue
        # The rooms it may reach, turned about its door (or moved to a hallway's edge).
        reach = float(np.hypot(*(np.asarray(polys[k].exterior.coords) - here).T).max())
        near = tree.query(Point(here).buffer(reach + DOOR_TO_ROOM_M))
        others = union(polys[j] for j in near if j != k)
        place = door_to_hallway(here, halls)
        again = _placed(room_id, c, pts, door, turn, place, halls, others)
        if again is None:
            continue
        poly = room_polygon(again)
        if not entered(poly, halls, place):
            continue
        if (
            not others.is_empty
            and overlay_intersection(poly, others).area > ENTRY_OVERLAP * poly.area
        ):
            continue
        rooms[k], polys[k] = again, poly
        if place is not here:
            moved_doors[door.id] = place
    return rooms


def _rooms_onto_hallways(
    landmarks: list[LandmarkEstimate], rooms: list[Room], hallways: shapely.Geometry
) -> list[Room]:
    """Every room left with no way in moves straight onto the hallways, its door with
    it, by at most ``ROOM_GAP_M``: to its door, where the door opens onto a hallway
    and the room stops short of it; else by the way from its door to the nearest
    hallway edge (the door then opens onto it); else across the gap between the room
    and the hallways (its door then moves onto the meeting, :func:`_doors_onto_rooms`).
    A move is taken only where it costs the room at most ``ENTRY_OVERLAP`` of its area to
    the hallways and the other rooms (cut off, so rooms still never overlap).

    A door is in the wall between its room and a hallway, so a room a metre or two
    off the hallways is a room placed at a door estimate that far off (the particle
    filter's doors are off by up to 3.6 m on the roughest simulated floors), and the
    gap between them a wall that thick, which no building has. The room keeps its shape
    and size; only where it lies changes. Measured on the 30 bench floors: 12 rooms were
    left unreachable before this step."""
    if hallways.is_empty or not rooms:
        return rooms
    est = {e.id: e for e in landmarks}
    polys = [room_polygon(r) for r in rooms]
    tree = shapely.STRtree(polys)
    shapely.prepare(hallways)  # the reach test of every room, against one big area
    out = list(rooms)
    moved_ones: list[int] = []  # moved already: the tree has their old places
    for k, room in enumerate(rooms):
        door = est.get(room.door or "")
        poly = polys[k]
        if door is None or poly.is_empty:
            continue
        here = Point(door.x, door.y)
        if shapely.dwithin(poly, here, DOOR_REACH_M) and shapely.dwithin(
            hallways, here, DOOR_REACH_M
        ):
            continue  # reachable
        shifts = []
        to_hall = hallways.distance(here)
        if to_hall <= DOOR_REACH_M and poly.distance(here) <= ROOM_GAP_M:
            # The door opens onto the hallway but its room stops short of it.
            a, _ = nearest_points(poly, here)
            shifts.append((here.x - a.x, here.y - a.y, False))
        elif to_hall <= ROOM_GAP_M:
            _, to = nearest_points(here, hallways)
            shifts.append((to.x - here.x, to.y - here.y, True))
        gap = poly.distance(hallways)
        if DOOR_MEET_M < gap <= ROOM_GAP_M:
            a, b = nearest_points(poly, hallways)
            shifts.append((b.x - a.x, b.y - a.y, False))
        for dx, dy, with_door in shifts:
            moved = shapely.affinity.translate(poly, dx, dy)
            near = [polys[j] for j in {*tree.query(moved).tolist(), *moved_ones} if j != k]
            parts = polygon_parts(overlay_difference(moved, union([*near, hallways])))
            if not parts or moved.area - parts[0].area > ENTRY_OVERLAP * moved.area:
                continue
            if parts[0].distance(hallways) > DOOR_MEET_M:
                continue
            door_at = Point(door.x + dx, door.y + dy) if with_door else here
            if to_hall <= DOOR_REACH_M or with_door:
                if parts[0].distance(door_at) > DOOR_REACH_M:
                    continue
            cut = moved.area - parts[0].area > 1e-6
            circle = room.circle
            if circle is not None:
                circle = None if cut else Circle(circle.cx + dx, circle.cy + dy, circle.r)
            ring = exterior_ring(shapely.geometry.polygon.orient(parts[0], 1.0))
            out[k] = Room(room.id, ring, room.shape, room.door, circle, dict(room.extra))
            polys[k] = parts[0]
            moved_ones.append(k)
            if with_door:
                door.x, door.y = door.x + dx, door.y + dy
            break
    return out


def _doors_onto_rooms(
    landmarks: list[LandmarkEstimate], rooms: list[Room], hallways: shapely.Geometry
) -> None:
    """A door whose room the arrangement trimmed away from it (the hallway area cut the
    room's door side off) moves to the nearest place where its room meets the hallways,
    at most ``DOOR_TO_ROOM_M`` away: a door is in the wall between its room and a
    hallway, and a room with no way in is the worse error. Doors already within reach
    of both, and rooms that meet no hallway, are left as they are (the validator reports
    those)."""
    if hallways.is_empty:
        return
    est = {e.id: e for e in landmarks}
    grown = None
    for room in rooms:
        door = est.get(room.door or "")
        if door is None:
            continue
        poly = room_polygon(room)
        here = Point(door.x, door.y)
        if poly.distance(here) <= DOOR_REACH_M and hallways.distance(here) <= DOOR_REACH_M:
            continue
        grown = hallways.buffer(DOOR_MEET_M) if grown is None else grown
        meet = overlay_intersection(poly.boundary, grown)
        if meet.is_empty:
            continue
        _, to = nearest_points(here, meet)
        if here.distance(to) <= DOOR_TO_ROOM_M:
            door.x, door.y = float(to.x), float(to.y)


def _solved_parts(
    doc: Document, net: HallwayNetwork, sol: Solution
) -> tuple[list[LandmarkEstimate], dict, list[Hallway], list[Wall]]:
    """The parts of the plan that depend on the solve alone: landmarks, walk shifts,
    hallways and walls, as new objects the caller may change. They are remembered on
    the solution: accepting room shapes and rows reuses the solve (they are placed on
    the plan, not solved), and so these too (a second of every such plan on a floor of
    5,000 landmarks). A solution is only ever used with the document it was solved for
    and its snapshots, which have the same traces and landmarks."""
    cached = sol.__dict__.get("_solved_parts")
    if cached is None:
        landmarks = _landmarks(doc, net, sol)
        known = sol.__dict__.get("_walks")  # from the walk starts that placed it (carry_walks)
        if known is not None:
            warped, walks = known
        else:
            warped = warped_walks(doc, net, sol)  # once: the shifts and the walked rest use them
            walks = walk_shifts(doc, net, sol, warped)
        hallways, walls = _hallways(doc, net, sol, walks, warped)
        cached = FloorMap(walls=walls, hallways=hallways, landmarks=landmarks), walks
        sol.__dict__["_solved_parts"] = cached
    parts, walks = cached
    fresh = parts.clone()
    return fresh.landmarks, walks, fresh.hallways, fresh.walls


def _hallway_area(sol: Solution, hallways: list[Hallway]) -> shapely.Geometry:
    """The union of the solved hallways (remembered with the solution, like the
    hallways themselves; shapely geometries are immutable, so it is shared)."""
    area = sol.__dict__.get("_hallway_area")
    if area is None:
        area = union(ring_polygon(h.polygon, h.holes) for h in hallways)
        sol.__dict__["_hallway_area"] = area
    return area


def _arranged_rooms(
    doc: Document,
    net: HallwayNetwork,
    sol: Solution,
    landmarks: list[LandmarkEstimate],
    constraints: list[Constraint],
    hall_area: shapely.Geometry,
) -> tuple[ArrangedRooms, dict[str, np.ndarray]]:
    """The rooms placed at their doors and arranged as a set (before any room rows), and
    the doors moved onto the hallways' edge. They depend on the solve and the accepted
    room shapes alone, so they are remembered with the solution for the last set of
    shapes: accepting room rows (placed on the plan) reuses the solve, and so these
    (four seconds of every plan on a floor of 5,000 landmarks, where the guarded accept
    of the rows made four plans). Returned as copies the caller may change."""
    key = frozenset(c for c in constraints if isinstance(c, RoomShape))
    cached = sol.__dict__.get("_arranged_rooms")
    if cached is None or cached[0] != key:
        rooms, moved_doors = _rooms(doc, net, sol, landmarks, constraints, hall_area)
        doors = {e.id: (e.x, e.y) for e in landmarks}
        doors.update({k: (float(v[0]), float(v[1])) for k, v in moved_doors.items()})
        cached = (key, arrange_rooms(rooms, hall_area, doors=doors), moved_doors)
        sol.__dict__["_arranged_rooms"] = cached
    _, arranged, moved_doors = cached
    rooms = FloorMap(rooms=arranged.rooms).clone().rooms
    copy = ArrangedRooms(rooms, list(arranged.issues), list(arranged.shared_walls))
    return copy, {k: v.copy() for k, v in moved_doors.items()}


def build_plan(
    doc: Document,
    net: HallwayNetwork,
    sol: Solution,
    constraints: list[Constraint],
) -> tuple[FloorMap, list[str]]:
    """The plan of a solved adjustment, and sentences about rooms left out or trimmed."""
    landmarks, walks, hallways, walls = _solved_parts(doc, net, sol)
    held = {lid for w in walls for lid in w.landmarks}
    for e in landmarks:  # a landmark on no solved wall keeps a stub of its own wall
        if e.id in held:
            continue
        _, _, _, wl, wr = doc.landmark(e.id).samples.best()
        wl, wr = min(wl, UNHELD_WALL_M), min(wr, UNHELD_WALL_M)
        u = np.array([np.cos(e.phi), np.sin(e.phi)])
        a, b = np.array([e.x, e.y]) - wl * u, np.array([e.x, e.y]) + wr * u
        walls.append(
            Wall(f"W{e.id}", (float(a[0]), float(a[1])), (float(b[0]), float(b[1])), [e.id])
        )
    hall_area = _hallway_area(sol, hallways)
    arranged, moved_doors = _arranged_rooms(doc, net, sol, landmarks, constraints, hall_area)
    for e in landmarks:
        if e.id in moved_doors:
            e.x, e.y = float(moved_doors[e.id][0]), float(moved_doors[e.id][1])
    doors = {e.id: (e.x, e.y) for e in landmarks}
    arranged = with_room_rows(arranged, constraints, sol.hallways, hall_area, doors)
    rooms = _rooms_onto_hallways(landmarks, arranged.rooms, hall_area)
    _doors_onto_rooms(landmarks, rooms, hall_area)
    drawn = {r.id for r in rooms}
    left_out = {i.room: i.message for i in arranged.issues if i.room not in drawn}
    plan = FloorMap(
        walls=walls,
        hallways=hallways,
        rooms=rooms,
        landmarks=landmarks,
        corners=_corners(constraints, sol),
        source="optimized" if constraints else "uncorrected",
        extra={
            "hallway_width": round(net.width, 3),
            **({"rooms_left_out": left_out} if left_out else {}),
            "adjustment": {
                "nodes": np.round(net.nodes, 4).tolist(),
                "rotation": np.round(sol.rotation, 8).tolist(),
                "translation": np.round(sol.translation, 4).tolist(),
                "walk_shifts": {
                    tid: [[round(float(k), 2), round(dx, 4), round(dy, 4)] for k, dx, dy in keys]
                    for tid, keys in walks.items()
                },
                "standard_errors": standard_errors(sol, landmarks, doc),
                **({"released_runs": released_runs(doc, net)} if net.released else {}),
            },
        },
    )
    return plan, [i.message for i in arranged.issues]
