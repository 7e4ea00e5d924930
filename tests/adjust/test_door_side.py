"""A door is in the wall between its hallway and its room: when its estimate lies on the
other side of the walked centreline, its room walk says which wall it is on."""

from __future__ import annotations

import numpy as np
import shapely
from adjust_floors import landmark, walked_floor
from golden_floors import room_walk

from floored.adjust.assign import (
    ROOM_SIDE_MIN_M,
    assign_landmarks,
    hallway_evidence,
    on_its_side,
)
from floored.adjust.network import build_network
from floored.builtin_cues.rooms import RoomShapes
from floored.builtin_cues.walls import CollinearWalls
from floored.checks import check_plan
from floored.geometry import map_hallway_area, room_polygon
from floored.io.native import parse_document
from floored.pipeline import optimize
from floored.registry import Registry

ROOM = np.array([[20.0, 1.25], [23.0, 1.25], [23.0, 5.25], [17.0, 5.25], [17.0, 1.25]])
"""A 6 x 4 m room north of a corridor along y = 0 (walls at y = +-1.25), its door at
(20, 1.25)."""


def _registry(*cues):
    reg = Registry()
    for c in cues:
        assert reg.add(c, "test").loaded
    return reg


def _floor(door_y: float | None, *, room_dy: float = 4.0) -> dict:
    """The corridor, and (unless ``door_y`` is None) the room's door estimated at
    (20, ``door_y``), its wall orientation right, its room walk started there and
    reaching ``room_dy`` metres north."""
    data = walked_floor([((0, 0), (40, 0))])
    if door_y is None:
        return data
    data["landmarks"].append(landmark("D1", 20.0, door_y, room="R1", seed=5))
    ring = ROOM.copy()
    ring[2:4, 1] = 1.25 + room_dy
    walk = room_walk(ring - np.array([0.0, 1.25 - door_y]), seed=4)
    data["traces"].append(
        {"id": "TR1", "kind": "room", "room": "R1", "door": "D1", "points": walk.tolist()}
    )
    data["truth"]["landmarks"].append({"id": "D1", "x": 20.0, "y": 1.25, "phi": 0.0})
    data["truth"]["rooms"] = [{"id": "R1", "polygon": ring[[4, 1, 2, 3]].tolist(), "door": "D1"}]
    return data


def test_a_door_estimated_across_the_centreline_takes_its_rooms_side():
    doc = parse_document(_floor(-0.6))
    net = build_network(doc)
    (seg,) = net.segments
    assert seg.offset(np.array([[20.0, -0.6]]))[0] * seg.offset(np.array([[20.0, 3.0]]))[0] < 0
    _, side = assign_landmarks(doc, net)["D1"]
    room_side = 1 if seg.offset(np.array([[20.0, 3.0]]))[0] > 0 else -1
    assert side == room_side
    # The door does not vote for its wall: its samples lie beyond the other one.
    (ev,) = hallway_evidence(doc, net, assign_landmarks(doc, net))
    (north,) = [w for w in ev.walls if w.side == room_side]
    assert "D1" in north.landmarks
    assert abs(ev.width - 2.5) < 0.15


def test_a_room_walk_that_barely_leaves_the_centreline_does_not_decide():
    # A room walk whose middle lies less than ROOM_SIDE_MIN_M across from its start
    # says nothing: the door keeps the side of its own estimate.
    doc = parse_document(_floor(-0.6, room_dy=1.2 * ROOM_SIDE_MIN_M))
    net = build_network(doc)
    (seg,) = net.segments
    _, side = assign_landmarks(doc, net)["D1"]
    assert side == (1 if seg.offset(np.array([[20.0, -0.6]]))[0] > 0 else -1)


def test_the_door_is_drawn_on_its_rooms_wall_and_its_room_beyond_it():
    doc = parse_document(_floor(-0.6))
    optimize(doc, _registry(CollinearWalls, RoomShapes))
    (door,) = [e for e in doc.map.landmarks if e.id == "D1"]
    assert abs(door.y - 1.25) < 0.3 and abs(door.x - 20.0) < 0.3
    (room,) = doc.map.rooms
    poly = room_polygon(room)
    assert poly.centroid.y > 2.0
    assert poly.intersection(map_hallway_area(doc.map)).area < 1.0
    assert poly.intersection(shapely.Polygon(ROOM[[4, 1, 2, 3]])).area > 0.7 * 24.0
    checks = check_plan(doc, doc.map)
    assert checks.unreachable_rooms == 0, [p.message for p in checks.problems]


def test_the_door_across_its_hallway_does_not_pull_the_hallway():
    plans = []
    for door_y in (None, -0.6):
        doc = parse_document(_floor(door_y))
        optimize(doc, _registry(CollinearWalls))
        plans.append(map_hallway_area(doc.map))
    without, with_door = plans
    assert without.symmetric_difference(with_door).area < 0.02 * without.area
    assert abs(with_door.bounds[3] - without.bounds[3]) < 0.02
    assert abs(with_door.bounds[1] - without.bounds[1]) < 0.02


def test_a_wall_with_only_turned_over_doors_is_the_mirror_of_the_other():
    # No poster on the north wall: its only landmark is the door its room put there,
    # estimated across the centreline. The north wall is the south one's mirror.
    data = _floor(-0.6)
    data["landmarks"] = [lm for lm in data["landmarks"] if not lm["id"].endswith("b")]
    doc = parse_document(data)
    net = build_network(doc)
    (ev,) = hallway_evidence(doc, net, assign_landmarks(doc, net))
    (seg,) = net.segments
    north_side = 1 if seg.offset(np.array([[20.0, 3.0]]))[0] > 0 else -1
    (north,) = [w for w in ev.walls if w.side == north_side]
    (south,) = [w for w in ev.walls if w.side == -north_side]
    assert north.landmarks == ["D1"] and north.vote.samples == 0
    assert abs(float(north.vote.line.point(0.0) @ [0, 1]) - 1.25) < 0.2
    assert abs(float(south.vote.line.point(0.0) @ [0, 1]) + 1.25) < 0.2
    assert abs(ev.width - 2.5) < 0.3
    optimize(doc, _registry(CollinearWalls, RoomShapes))
    (door,) = [e for e in doc.map.landmarks if e.id == "D1"]
    assert abs(door.y - 1.25) < 0.3
    (room,) = doc.map.rooms
    assert room_polygon(room).centroid.y > 2.0


def _turned_door(phi_deg: float, room_dy: float = 4.0) -> dict:
    """The corridor and room of ``_floor``, the door estimate on its wall but its wall
    orientation turned ``phi_deg`` (the sightings' orientation errors)."""
    data = _floor(1.25, room_dy=room_dy)
    door = next(lm for lm in data["landmarks"] if lm["id"] == "D1")
    door["samples"]["phi"] = [float(np.radians(phi_deg))] * len(door["samples"]["phi"])
    return data


def _hallway_and_room_side(doc, room_y: float):  # noqa: ANN001, ANN202
    """The floor's one segment, and the side of it that a point of the room at
    (20, ``room_y``) is on."""
    (seg,) = build_network(doc).segments
    return seg, 1 if seg.offset(np.array([[20.0, room_y]]))[0] > 0 else -1


def test_a_door_turned_past_the_angle_gate_belongs_to_the_hallway_its_room_is_across():
    doc = parse_document(_turned_door(60.0))
    seg, room_side = _hallway_and_room_side(doc, 3.0)
    assert assign_landmarks(doc, build_network(doc))["D1"] == (seg.id, room_side)


def test_a_turned_door_at_the_corner_of_a_wide_room_belongs_to_its_hallway():
    # A 10 m wide, 5 m deep room north of the corridor, its door 0.5 m from its west
    # corner: the way in (door to the walk's middle) is 61 degrees off the corridor's
    # normal, which a gate of 45 degrees took for a room beside another hallway
    # (grid seed 1's R47, left unreachable so).
    data = _turned_door(60.0)
    ring = np.array([[17.5, 1.25], [27.0, 1.25], [27.0, 6.25], [17.0, 6.25], [17.0, 1.25]])
    door = next(lm for lm in data["landmarks"] if lm["id"] == "D1")
    door["samples"]["x"] = (np.asarray(door["samples"]["x"]) - 2.5).tolist()
    walk = next(t for t in data["traces"] if t["id"] == "TR1")
    walk["points"] = room_walk(ring, seed=4).tolist()
    doc = parse_document(data)
    seg, room_side = _hallway_and_room_side(doc, 3.0)
    assert assign_landmarks(doc, build_network(doc))["D1"] == (seg.id, room_side)


def test_a_turned_door_whose_room_walk_runs_along_the_hallway_is_not_its():
    # The room walk goes along the corridor (east), not across it: a room beside
    # another hallway, so the turned door is left out as before.
    data = _turned_door(60.0)
    walk = next(t for t in data["traces"] if t["id"] == "TR1")
    pts = np.asarray(walk["points"])
    start = pts[0]
    walk["points"] = (start + (pts - start)[:, ::-1] * np.array([1.0, 0.1])).tolist()
    doc = parse_document(data)
    assert "D1" not in assign_landmarks(doc, build_network(doc))


def test_a_door_estimated_deep_inside_its_room_is_still_its_hallways():
    # 5.5 m from the centreline, beyond the 4 m reach of a landmark, its room walk
    # leading on away from the corridor: the door estimate was put into its own room.
    doc = parse_document(_floor(5.5))
    seg, room_side = _hallway_and_room_side(doc, 8.0)
    assert assign_landmarks(doc, build_network(doc))["D1"] == (seg.id, room_side)
    # It has no say in where its wall is.
    assert on_its_side(doc, seg, ["D1"], room_side) == []
    plan_doc = parse_document(_floor(5.5))
    optimize(plan_doc, _registry(CollinearWalls, RoomShapes))
    assert check_plan(plan_doc, plan_doc.map).unreachable_rooms == 0


def test_a_far_door_whose_room_walk_leads_back_towards_the_hallway_is_not_its():
    # The same door, its room walk leading south, towards this corridor: a room of
    # some other hallway beyond it.
    data = _floor(5.5)
    walk = next(t for t in data["traces"] if t["id"] == "TR1")
    pts = np.asarray(walk["points"])
    walk["points"] = np.column_stack([pts[:, 0], 2 * 5.5 - pts[:, 1]]).tolist()
    doc = parse_document(data)
    assert "D1" not in assign_landmarks(doc, build_network(doc))
