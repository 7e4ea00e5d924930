"""A room left apart from the hallways by its door estimate moves onto them, door and
all, unless that would take another room's place (then it stays, and is reported)."""

from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import Point, box

from floored.adjust.plan import ROOM_GAP_M, _rooms_onto_hallways
from floored.geometry import room_polygon
from floored.model import LandmarkEstimate, Room

HALL = box(0.0, 10.0, 40.0, 12.5)  # a corridor along x, its south wall at y = 10


def _room(rid: str, x0: float, y0: float, x1: float, y1: float) -> Room:
    ring = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    return Room(rid, ring, "rectangle", f"D{rid}")


def _door(rid: str, x: float, y: float) -> LandmarkEstimate:
    return LandmarkEstimate(f"D{rid}", x, y, 0.0)


@pytest.mark.parametrize("gap", [0.8, 1.5, 3.0])  # 0.6 m and less: reachable as it is
def test_a_room_off_the_hallway_moves_onto_it_with_its_door(gap):
    room = _room("R1", 5.0, 4.0 - gap, 11.0, 10.0 - gap)  # door side facing the corridor
    door = _door("R1", 8.0, 10.0 - gap)
    (moved,) = _rooms_onto_hallways([door], [room], HALL)
    poly = room_polygon(moved)
    assert poly.area == pytest.approx(36.0)
    assert poly.distance(HALL) < 1e-6 and poly.intersection(HALL).area < 1e-6
    assert (door.x, door.y) == pytest.approx((8.0, 10.0))  # opens onto the corridor
    assert Point(door.x, door.y).distance(poly) < 1e-6


def test_a_room_too_far_or_already_reachable_stays():
    far = _room("R1", 5.0, 4.0 - ROOM_GAP_M - 1, 11.0, 10.0 - ROOM_GAP_M - 1)
    near = _room("R2", 20.0, 4.0, 26.0, 10.0)  # meets the corridor at its door
    doors = [_door("R1", 8.0, 10.0 - ROOM_GAP_M - 1), _door("R2", 23.0, 10.0)]
    rooms = [far, near]
    assert _rooms_onto_hallways(doors, rooms, HALL) == rooms
    assert (doors[0].x, doors[0].y) == (8.0, 10.0 - ROOM_GAP_M - 1)


def test_a_room_does_not_take_its_neighbours_place():
    lost = _room("R1", 5.0, 2.0, 11.0, 8.0)  # 2 m off the corridor...
    neighbour = _room("R2", 4.0, 8.0, 12.0, 10.0)  # ...and a room fills the gap
    doors = [_door("R1", 8.0, 8.0), _door("R2", 8.0, 10.0)]
    out = _rooms_onto_hallways(doors, [lost, neighbour], HALL)
    assert out[0] is lost and (doors[0].x, doors[0].y) == (8.0, 8.0)


def test_a_small_overlap_is_cut_off_so_rooms_never_overlap():
    room = _room("R1", 5.0, 3.0, 11.0, 9.0)  # 1 m off
    corner = _room("R2", 10.5, 9.5, 14.0, 10.0)  # takes 0.25 m2 of where it goes
    doors = [_door("R1", 7.0, 9.0), _door("R2", 12.0, 10.0)]
    out = _rooms_onto_hallways(doors, [room, corner], HALL)
    a, b = room_polygon(out[0]), room_polygon(out[1])
    assert a.intersection(b).area < 1e-9
    assert a.area == pytest.approx(36.0 - 0.25)
    assert a.distance(HALL) < 1e-6


def test_a_room_that_stops_short_of_its_door_moves_to_it():
    room = _room("R1", 5.0, 2.0, 11.0, 9.2)  # 0.8 m short of the corridor
    door = _door("R1", 8.0, 10.0)  # on the corridor's wall: it stays
    (moved,) = _rooms_onto_hallways([door], [room], HALL)
    poly = room_polygon(moved)
    assert poly.bounds[3] == pytest.approx(10.0)
    assert poly.area == pytest.approx(6.0 * 7.2)
    assert (door.x, door.y) == (8.0, 10.0)
