"""Walks placed beside their hallway are moved onto it, and a door estimate inside a
hallway still opens its room onto it."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from adjust_floors import landmark, walked_floor
from golden_floors import room_walk

from floored.adjust.engine import _solution, accepted_constraints, network_of
from floored.adjust.network import build_network
from floored.adjust.plan import (
    DOOR_TO_ROOM_M,
    _bulges,
    _doors_onto_rooms,
    _entries,
    door_on_edge,
    door_to_hallway,
    plan_traces,
    run_offsets,
    shifted,
    walk_shifts,
    warped_walks,
)
from floored.adjust.solver import HallwayFit
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.rooms import RoomShapes
from floored.builtin_cues.walls import CollinearWalls
from floored.checks import check_plan
from floored.geometry import map_hallway_area, room_polygon
from floored.io.native import parse_document
from floored.mapping import build_uncorrected_map
from floored.model import LandmarkEstimate, Room
from floored.pipeline import optimize
from floored.registry import Registry
from floored.structure.rooms import entered, place_room
from floored.structure.shapes import ShapeFit


def _registry(*cues):
    reg = Registry()
    for c in cues:
        assert reg.add(c, "test").loaded
    return reg


def _beside(offset: float, seed: int = 0) -> dict:
    """A 60 m corridor along y = 0 walked down its middle, and walked again by a walk
    that the input placed ``offset`` metres to its side."""
    data = walked_floor([((0, 0), (60, 0))], seed=seed)
    rng = np.random.default_rng(seed + 1)
    s = np.arange(2.0, 58.0, 0.7)
    pts = np.column_stack([s, offset + rng.normal(0, 0.05, len(s))])
    data["traces"].append({"id": "T9", "kind": "hallway", "points": pts.tolist()})
    return data


def _across_plan(doc, walk: np.ndarray) -> np.ndarray:
    """Where a walk's points lie across the plan's one straight hallway, from its axis
    (the floor as a whole is placed by its walks' starts, so not at y = 0 here, where
    one of the two walks was put beside the corridor: checked relative to it)."""
    (h,) = [h for h in doc.map.hallways if h.straight]
    a, b = np.asarray(h.axis, dtype=float)
    u = (b - a) / np.hypot(*(b - a))
    return (walk - a) @ np.array([-u[1], u[0]])


def test_a_walk_placed_beside_its_corridor_is_moved_onto_it():
    doc = parse_document(_beside(3.0))
    before = map_hallway_area(build_uncorrected_map(doc))
    assert before.bounds[3] - before.bounds[1] > 4.0  # the input draws two bands
    optimize(doc, _registry(CollinearWalls, RightAngleCorners))
    area = map_hallway_area(doc.map)
    _, y0, _, y1 = area.bounds
    assert y1 - y0 < 3.0, "one corridor, not two side by side"
    walk = plan_traces(doc, doc.map)[[t.id for t in doc.traces].index("T9")]
    (corridor,) = doc.map.hallways
    assert corridor.straight and corridor.width is not None
    assert np.abs(np.median(_across_plan(doc, walk))) < 0.5 * corridor.width  # inside its walls
    assert check_plan(doc, doc.map).trace_coverage > 0.99


def test_a_walk_of_the_hallway_but_outside_its_walls_is_moved_inside():
    # Within the 2 m that makes it a run of the same hallway, but 1.9 m off its middle,
    # where the walls (held by the landmarks) are 1.25 m off it.
    doc = parse_document(_beside(1.9))
    optimize(doc, _registry(CollinearWalls, RightAngleCorners))
    walk = plan_traces(doc, doc.map)[[t.id for t in doc.traces].index("T9")]
    assert np.abs(np.median(_across_plan(doc, walk))) < 1.0
    rest = [h for h in doc.map.hallways if not h.straight]
    assert sum(shapely.Polygon(h.polygon).area for h in rest) < 1.0, "no band beside it"
    assert check_plan(doc, doc.map).trace_coverage > 0.99


def test_a_walk_that_entered_its_corridor_skewed_is_brought_inside_along_its_length():
    # The 60 m corridor walked twice down its middle, and once by a walk whose heading
    # was 4 degrees off: on the middle line at its middle, 1.9 m off it at either end.
    data = _beside(0.0)
    rng = np.random.default_rng(3)
    s = np.arange(2.0, 58.0, 0.7)
    skew = np.tan(np.radians(4.0)) * (s - 30.0)
    data["traces"].append(
        {
            "id": "T8",
            "kind": "hallway",
            "points": np.column_stack([s, skew + rng.normal(0, 0.05, len(s))]).tolist(),
        }
    )
    doc = parse_document(data)
    optimize(doc, _registry(CollinearWalls, RightAngleCorners))
    (hall,) = [h for h in doc.map.hallways if h.straight]
    (x0, y0), (x1, y1) = hall.axis
    u = np.array([x1 - x0, y1 - y0]) / np.hypot(x1 - x0, y1 - y0)
    walk = plan_traces(doc, doc.map)[[t.id for t in doc.traces].index("T8")]
    off = (walk - np.array([x0, y0])) @ np.array([-u[1], u[0]])
    assert np.abs(off).max() < 0.5 * hall.width, "inside the walls at both ends"
    assert np.abs(off[[0, -1]]).min() > 0.4, "moved no more than it had to"
    rest = [h for h in doc.map.hallways if not h.straight]
    assert sum(shapely.Polygon(h.polygon).area for h in rest) < 1.0, "no strip beside it"
    assert check_plan(doc, doc.map).trace_coverage > 0.99


def test_a_runs_offsets_are_measured_at_both_ends_by_a_fitted_line():
    h = HallwayFit("S1", 0.0, np.zeros(2), 0.0, 2.5, 0.0)
    s = np.linspace(0.0, 40.0, 60)
    swing = 0.3 * np.sin(s)  # the hand swing averages out
    first, last = run_offsets(np.column_stack([s, 0.5 + 0.05 * s + swing]), h)
    assert first == pytest.approx(0.5, abs=0.1) and last == pytest.approx(2.5, abs=0.1)
    assert run_offsets(np.array([[0.0, 0.7], [0.0, 0.7]]), h) == (0.7, 0.7)


def test_parallel_walks_a_few_metres_apart_are_one_hallway_with_a_bundle():
    data = walked_floor([((0, 0), (60, 0))], landmarks=False)
    s = np.arange(0.0, 50.0, 0.7)
    data["traces"].append(
        {"id": "T9", "kind": "hallway", "points": np.column_stack([s, s * 0 + 3.2]).tolist()}
    )
    net = build_network(parse_document(data))
    assert len(net.segments) == 1
    (seg,) = net.segments
    assert len(seg.bundles) == 1 and len(seg.chains) == 1
    assert all(abs(net.nodes[n][1] - 3.2) < 0.2 for n in seg.chains[0])
    # Farther apart than the hallway widths allow: two hallways.
    data["traces"][-1]["points"] = np.column_stack([s, s * 0 + 12.0]).tolist()
    assert len(build_network(parse_document(data)).segments) == 2


def test_a_door_inside_a_hallway_moves_across_its_wall_to_the_edge_on_its_rooms_side():
    hall = shapely.box(0, -1.25, 20, 1.25)
    moved = door_on_edge(np.array([10.0, 0.8]), np.array([1.0, 4.0]), hall)
    assert abs(moved[0] - 10.0) < 0.2 and 1.25 <= moved[1] <= 1.31
    moved = door_on_edge(np.array([10.0, 0.8]), np.array([0.5, -4.0]), hall)
    assert -1.31 <= moved[1] <= -1.25
    outside = np.array([10.0, 1.6])
    assert door_on_edge(outside, np.array([0.0, 4.0]), hall) is outside
    # Deeper than DOOR_SNAP_M: it stays.
    deep = np.array([10.0, 0.0])
    assert door_on_edge(deep, np.array([0.0, 1.0]), shapely.box(0, -5, 20, 5)) is deep


def test_a_room_whose_door_estimate_lies_inside_the_hallway_stays_reachable():
    data = walked_floor([((0, 0), (40, 0))])
    # The door of a 6 x 4 m room on the corridor's north wall (y = 1.25), mapped 0.9 m
    # inside the corridor with its wall's orientation a quarter turn off, so that no
    # wall holds it; its room walk starts at the door.
    data["landmarks"].append(landmark("D1", 20.0, 0.35, np.pi / 2, room="R1", seed=3))
    ring = np.array([[20.0, 1.25], [23.0, 1.25], [23.0, 5.25], [17.0, 5.25], [17.0, 1.25]])
    walk = room_walk(ring - np.array([0.0, 0.9]), seed=4)
    data["traces"].append(
        {"id": "TR1", "kind": "room", "room": "R1", "door": "D1", "points": walk.tolist()}
    )
    data["truth"]["rooms"] = [{"id": "R1", "polygon": ring[[4, 1, 2, 3]].tolist()}]
    doc = parse_document(data)
    optimize(doc, _registry(CollinearWalls, RightAngleCorners, RoomShapes))
    checks = check_plan(doc, doc.map)
    assert checks.unreachable_rooms == 0, [p.message for p in checks.problems]
    assert [r.id for r in doc.map.rooms] == ["R1"]


def test_the_solvers_analytic_jacobian_is_the_derivative_of_its_residuals(monkeypatch):
    """Against central differences, on a squared loop (a loop-closing angle stays a
    residual) with a walk bundle beside one side and wall landmarks on every hallway."""
    from adjust_floors import LOOP
    from jacobian_check import assert_jacobian_matches, spy_on_solves

    data = walked_floor(LOOP)
    s = np.arange(2.0, 38.0, 0.7)
    data["traces"].append(
        {"id": "T9", "kind": "hallway", "points": np.column_stack([s, s * 0 + 3.0]).tolist()}
    )
    doc = parse_document(data)
    seen = spy_on_solves(monkeypatch)
    optimize(doc, _registry(CollinearWalls, RightAngleCorners))
    assert any(seg.chains for seg in build_network(doc).segments)
    assert_jacobian_matches(seen, seed=1)


def test_a_room_is_entered_only_where_the_hallway_leaves_it_its_door_side():
    hall = shapely.box(0, -1.25, 20, 1.25)
    door = np.array([10.0, 1.25])
    beside = shapely.box(8, 1.25, 12, 5.25)
    assert entered(beside, hall, door)
    # The same room walked the wrong way from its door: it lies across the hallway.
    across = shapely.box(8, -6.0, 12, 1.25)
    assert not entered(across, hall, door)
    # Its far half past the hallway is most of it, but not at the door.
    assert not entered(shapely.box(8, -6.0, 12, 1.6), hall, door)


def test_a_room_walked_across_the_hallway_from_its_door_is_turned_to_its_door_side():
    hall = shapely.box(0, -1.25, 20, 1.25)
    ring = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 12.0], [0.0, 12.0]])
    fit = ShapeFit("rectangle", ring, 0.0, 0.0, None, None, 0.0)
    door = np.array([10.0, 1.25])

    def place(need_entry):
        # Door point (2, 12) on the outline's top edge: placed as walked at the hallway's
        # north wall, the 4 x 12 m room hangs down across the 2.5 m hallway (a fifth of
        # it, under FLIP_OVERLAP), and the hallway trim would leave only its far part,
        # away from the door.
        args = ("R1", "D1", fit, np.array([2.0, 12.0]), door, 0.0, 0.0, hall, shapely.Polygon())
        return room_polygon(place_room(*args, 0.0, need_entry=need_entry).room)

    assert not entered(place(False), hall, door)  # the paper's rule: under FLIP_OVERLAP
    flipped = place(True)
    assert flipped.bounds[1] == pytest.approx(1.25, abs=1e-6)
    assert entered(flipped, hall, door)


def _across(door_xy, neighbour=None):
    """A 4 x 3 m room walked from a door on the hallway's north wall down across it."""
    hall = shapely.box(0, -1.25, 20, 1.25)
    walk = np.array([[10.0, 1.25], [12.0, 1.25], [12.0, -1.75], [8.0, -1.75], [8.0, 1.25]])
    est = LandmarkEstimate("D1", float(door_xy[0]), float(door_xy[1]), 0.0)
    rooms = [Room("R1", walk.copy(), "polygon", "D1")]
    tries = [("R1", None, walk, est, 0.0, np.asarray(door_xy, float))]
    if neighbour is not None:
        rooms.append(Room("R2", neighbour, "polygon", None))
        tries.append(("R2", None, neighbour, est, 0.0, np.asarray(door_xy, float)))
    moved: dict = {}
    return _entries(rooms, tries, hall, moved), hall


def test_a_room_with_no_way_in_is_placed_again_on_its_doors_side():
    rooms, hall = _across((10.0, 1.25))
    assert entered(room_polygon(rooms[0]), hall, np.array([10.0, 1.25]))
    assert room_polygon(rooms[0]).bounds[1] == pytest.approx(1.25, abs=1e-6)


def test_a_room_is_not_made_reachable_over_its_neighbours_area():
    taken = np.array([[7.0, 1.25], [13.0, 1.25], [13.0, 6.0], [7.0, 6.0]])
    rooms, hall = _across((10.0, 1.25), neighbour=taken)
    assert not entered(room_polygon(rooms[0]), hall, np.array([10.0, 1.25]))
    assert rooms[0].polygon[:, 1].min() < -1.0  # kept where it was: reported, not drawn over


def test_a_door_that_no_hallway_wall_holds_moves_to_the_nearest_hallway_edge():
    hall = shapely.box(0, -1.25, 20, 1.25)
    moved = door_to_hallway(np.array([10.0, 3.5]), hall)
    assert moved == pytest.approx([10.0, 1.25], abs=1e-6)
    near = np.array([10.0, 1.5])  # within reach: already a way in
    assert door_to_hallway(near, hall) is near
    far = np.array([10.0, 1.25 + DOOR_TO_ROOM_M + 0.5])  # too far to be this hallway's
    assert door_to_hallway(far, hall) is far


def test_a_door_left_off_its_trimmed_room_moves_to_where_the_room_meets_the_hallway():
    hall = shapely.box(0, -1.25, 20, 1.25)
    est = LandmarkEstimate("D1", 10.0, -1.25, 0.0)  # on the south wall; its room north
    room = Room("R1", np.array([[8, 1.25], [12, 1.25], [12, 5.25], [8, 5.25]], float), door="D1")
    _doors_onto_rooms([est], [room], hall)
    assert (est.x, est.y) == pytest.approx((10.0, 1.25), abs=1e-6)
    checks_before = shapely.Point(est.x, est.y).distance(room_polygon(room))
    assert checks_before <= 1e-6


def test_a_walk_round_a_corner_is_moved_inside_both_hallways_each_by_its_own_run():
    # An L of two corridors, each walked three times down its middle, and one more walk
    # round the corner that the input placed 1.8 m outside both (south of the first,
    # east of the second). Each of its runs is moved inside its own hallway.
    data = walked_floor([((0, 0), (40, 0)), ((40, 0), (40, 30))] * 3, landmarks=False)
    xs, ys = np.arange(2.0, 41.8, 0.7), np.arange(0.0, 26.6, 0.7)
    a = np.column_stack([xs, np.full(len(xs), -1.8)])
    b = np.column_stack([np.full(len(ys), 41.8), ys])
    data["traces"].append({"id": "T9", "kind": "hallway", "points": np.vstack([a, b]).tolist()})
    doc = parse_document(data)
    optimize(doc, _registry(CollinearWalls, RightAngleCorners))
    area = map_hallway_area(doc.map)
    (walk,) = [p for p, t in zip(plan_traces(doc, doc.map), doc.traces) if t.id == "T9"]
    assert shapely.contains_xy(area.buffer(0.05), walk[:, 0], walk[:, 1]).all()
    # Where two runs share the point the walk turns at, each run keeps its own shift:
    # keys of both at that one index let one run take the other's (whichever sorted
    # first), and the first run stayed 1.8 m outside.
    net = network_of(doc)
    sol = _solution(doc, net, accepted_constraints(doc))
    k = next(i for i, t in enumerate(doc.traces) if t.id == "T9")
    turn = len(xs) - 1
    for seg in net.segments:
        seg.runs = [r for r in seg.runs if r[0] != k]
    first, second = sorted(net.segments, key=lambda s: abs(np.cos(s.phi)))[::-1]
    first.runs.append((k, 0, turn))
    second.runs.append((k, turn, len(xs) + len(ys) - 1))
    warped = warped_walks(doc, net, sol)
    moved = shifted(warped[k], walk_shifts(doc, net, sol, warped)["T9"])
    assert np.all(moved[: turn - 1, 1] > -1.25) and np.all(moved[turn + 1 :, 0] < 41.25)


def test_a_run_that_bows_out_of_its_hallway_mid_way_is_brought_back_there():
    h = HallwayFit("S1", 0.0, np.array([30.0, 0.0]), 0.0, 2.5, 0.0)
    x = np.arange(0.0, 60.0, 0.7)
    y = np.where((x > 20) & (x < 40), -2.6, 0.0)  # its middle 2.6 m south, ends inside
    run = np.column_stack([x, y])
    room = 0.5 * h.width - 0.3
    keys = [(0, 0.0, 0.0), *_bulges(run, h, room, run_offsets(run, h), 0), (len(x) - 1, 0.0, 0.0)]
    assert len(keys) > 2 and all(dy > 0 for _, _, dy in keys[1:-1])
    moved = shifted(run, keys)
    middle = (x > 24) & (x < 36)
    assert np.all(np.abs(moved[middle, 1]) <= 1.25)
    # A run inside its hallway gets no key.
    assert _bulges(np.column_stack([x, 0.3 * np.sin(x)]), h, room, (0.0, 0.0), 0) == []
