"""Arranging placed rooms as a set: no overlaps, shared walls, rooms left out."""

from __future__ import annotations

import random
import re
import time

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry import Polygon, box

from floored.geometry import circle_ring
from floored.model import Circle, Room
from floored.structure.room_set import ArrangedRooms, arrange_rooms

HALL = box(-5, -3, 30, 0)  # a hallway along y < 0; rooms stand on its north side


def rect(rid: str, x0: float, y0: float, x1: float, y1: float, door: str | None = None) -> Room:
    ring = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)
    return Room(rid, ring, "rectangle", door)


def circle_room(rid: str, cx: float, cy: float, r: float) -> Room:
    return Room(rid, circle_ring(cx, cy, r), "circle", None, Circle(cx, cy, r))


def polys(out: ArrangedRooms) -> dict[str, Polygon]:
    return {r.id: Polygon(r.polygon) for r in out.rooms}


def max_overlap(geoms: list[Polygon]) -> float:
    """The largest pairwise overlap (pairs from an STRtree)."""
    a, b = shapely.STRtree(geoms).query(geoms, predicate="intersects")
    keep = a < b
    if not keep.any():
        return 0.0
    arr = np.array(geoms, dtype=object)
    return float(shapely.area(shapely.intersection(arr[a[keep]], arr[b[keep]])).max())


def assert_ring_convention(room: Room) -> None:
    ring = room.polygon
    assert ring.ndim == 2 and ring.shape[1] == 2 and len(ring) >= 3
    assert not np.array_equal(ring[0], ring[-1])  # not closed
    poly = Polygon(ring)
    assert poly.is_valid
    assert poly.exterior.is_ccw


def test_side_by_side_rectangles_end_up_sharing_a_wall():
    out = arrange_rooms([rect("A", 0, 0, 5, 4), rect("B", 4, 0, 9, 4)], HALL)
    p = polys(out)
    wall = p["A"].boundary.intersection(p["B"].boundary)
    assert wall.geom_type in ("LineString", "MultiLineString")
    assert wall.length > 3
    assert p["A"].intersection(p["B"]).area < 1e-6
    for r in out.rooms:
        assert len(r.polygon) == 4
        assert r.shape == "rectangle"
        assert_ring_convention(r)
        assert abs(Polygon(r.polygon).area - 18.0) < 1e-9  # each keeps its half of O
    assert p["A"].bounds == (0.0, 0.0, 4.5, 4.0)
    assert out.shared_walls == [("A", "B")]
    assert out.issues == []


def test_neighbours_not_quite_aligned_stay_rectangles():
    # B sits 5 cm higher: cutting only the overlap would leave A and B thin caps.
    out = arrange_rooms([rect("A", 0, 0, 5, 4), rect("B", 4.8, 0.05, 9.8, 4.05)], Polygon())
    p = polys(out)
    assert [len(r.polygon) for r in out.rooms] == [4, 4]
    assert p["A"].bounds == (0.0, 0.0, 4.9, 4.0)
    assert p["B"].bounds == (4.9, 0.05, 9.8, 4.05)
    assert p["A"].boundary.intersection(p["B"].boundary).length > 3.9
    assert out.shared_walls == [("A", "B")]


def test_four_rooms_meeting_at_a_corner_stay_rectangles():
    rooms = [
        rect(f"R{i}{j}", 4.8 * i, 3.8 * j, 4.8 * i + 5, 3.8 * j + 4)
        for i in range(2)
        for j in range(2)
    ]
    out = arrange_rooms(rooms, Polygon())
    assert [len(r.polygon) for r in out.rooms] == [4, 4, 4, 4]
    assert max_overlap(list(polys(out).values())) < 1e-9
    assert out.shared_walls == [("R00", "R01"), ("R00", "R10"), ("R01", "R11"), ("R10", "R11")]


def test_rotated_rectangles_stay_rectangles_and_share_a_wall():
    rooms = [rect("A", 0, 0, 5, 4), rect("B", 4.6, 0, 9.6, 4), rect("C", 9.3, 0, 14, 4)]
    for r in rooms:
        r.polygon = np.asarray(
            affinity.rotate(Polygon(r.polygon), 30, origin=(0, 0)).exterior.coords
        )[:-1]
    hall = affinity.rotate(HALL, 30, origin=(0, 0))
    out = arrange_rooms(rooms, hall)
    p = list(polys(out).values())
    assert max_overlap(p) < 1e-6
    assert all(g.intersection(hall).area < 1e-6 for g in p)
    for r, g in zip(out.rooms, p, strict=True):
        assert len(r.polygon) == 4
        assert abs(g.area - g.minimum_rotated_rectangle.area) < 1e-6
    assert out.shared_walls == [("A", "B"), ("B", "C")]


def test_room_pushing_into_the_hallway_is_trimmed_to_its_wall():
    out = arrange_rooms([rect("A", 0, -2, 5, 4)], HALL)
    (room,) = out.rooms
    g = Polygon(room.polygon)
    assert len(room.polygon) == 4
    assert g.bounds == (0.0, 0.0, 5.0, 4.0)
    assert g.intersection(HALL).area < 1e-9
    (issue,) = out.issues  # lost a third: kept, with a warning
    assert issue.room == "A"
    assert issue.message == "A lost 33% of its area to the hallway; kept"


def test_room_almost_inside_another_is_reported_and_left_out():
    big = rect("A", 0, 0, 10, 8)
    inner = rect("B", 2, 2, 5, 8.3)  # 95% inside A
    out = arrange_rooms([big, inner], HALL)
    assert [r.id for r in out.rooms] == ["A"]
    assert np.array_equal(out.rooms[0].polygon, big.polygon)  # A untouched
    (issue,) = out.issues
    assert issue.room == "B"
    assert re.fullmatch(r"B lost \d+% of its area to A; left out", issue.message)


def test_a_left_out_room_gives_its_area_back():
    big = rect("A", 0, 0, 10, 10)
    inner = rect("B", 8, 2, 10.5, 6)  # 80% inside A
    side = rect("C", 10.2, 0, 15, 10)  # overlaps B, not A
    out = arrange_rooms([big, inner, side], Polygon())
    p = polys(out)
    assert sorted(p) == ["A", "C"]
    assert np.array_equal(out.rooms[1].polygon, side.polygon)  # C lost nothing to B
    assert [i.room for i in out.issues] == ["B"]
    assert out.shared_walls == []  # A and C are 0.2 m apart


def test_circle_room_clipped_by_the_hallway_loses_its_circle():
    clipped = circle_room("C1", 3, 1.5, 2)  # 0.5 m into the hallway
    grazing = circle_room("C2", 10, 1.98, 2)  # 2 cm into it: < 1% of its area
    free = circle_room("C3", 20, 5, 2)
    out = arrange_rooms([clipped, grazing, free], HALL)
    by_id = {r.id: r for r in out.rooms}
    assert by_id["C1"].circle is None
    assert by_id["C1"].shape == "circle"
    assert Polygon(by_id["C1"].polygon).intersection(HALL).area < 1e-9
    assert by_id["C1"].polygon[:, 1].min() > -1e-9
    assert by_id["C2"].circle == grazing.circle
    assert Polygon(by_id["C2"].polygon).intersection(HALL).area < 1e-9
    assert by_id["C3"].circle == free.circle
    assert np.array_equal(by_id["C3"].polygon, free.polygon)
    assert out.issues == []  # C1 lost 7%: no warning


def test_a_door_stays_on_its_room():
    # A's door lies in the overlap, on B's side of the centre line: A keeps the overlap.
    rooms = [rect("A", 0, 0, 5, 4, door="dA"), rect("B", 4, 0, 9, 4, door="dB")]
    doors = {"dA": (4.8, 0.0), "dB": (7.0, 0.0)}
    out = arrange_rooms(rooms, HALL, doors=doors)
    p = polys(out)
    assert p["A"].bounds == (0.0, 0.0, 5.0, 4.0)
    assert p["B"].bounds == (5.0, 0.0, 9.0, 4.0)
    assert p["A"].distance(shapely.Point(doors["dA"])) < 1e-9
    assert p["B"].distance(shapely.Point(doors["dB"])) < 1e-9
    assert p["A"].intersection(p["B"]).area < 1e-6
    assert out.shared_walls == [("A", "B")]


def test_a_room_falling_apart_keeps_the_piece_at_its_door():
    crossing = rect("A", 0, -4, 5, 4, door="d")  # across the hallway: 20 m2 north, 5 south
    north = arrange_rooms([crossing], HALL, min_keep=0.1)
    assert Polygon(north.rooms[0].polygon).bounds == (0.0, 0.0, 5.0, 4.0)
    south = arrange_rooms([crossing], HALL, doors={"d": (2.5, -3.2)}, min_keep=0.1)
    assert Polygon(south.rooms[0].polygon).bounds == (0.0, -4.0, 5.0, -3.0)
    assert south.issues[0].message == "A lost 88% of its area to the hallway; kept"


def scattered_rooms(seed: int) -> list[Room]:
    """Thirty overlapping rooms of all three shapes along both sides of a hallway."""
    rng = np.random.default_rng(seed)
    rooms = []
    for k in range(30):
        x = 4.5 * (k % 15) + rng.uniform(-0.4, 0.4)
        north = k < 15
        y0 = rng.uniform(-0.5, 0.3) if north else -3 - rng.uniform(-0.3, 0.5) - 4
        w, h = rng.uniform(3.5, 5.5), 4.0
        rid = f"R{k:02d}"
        if k % 7 == 3:
            rooms.append(circle_room(rid, x + 2, y0 + 2, 2.1))
        elif k % 7 == 5:
            ring = np.array([[x, y0], [x + w, y0], [x + w, y0 + h], [x + 1, y0 + h], [x, y0 + 2]])
            rooms.append(Room(rid, ring, "polygon", f"d{k}"))
        else:
            rooms.append(rect(rid, x, y0, x + w, y0 + h, door=f"d{k}"))
    return rooms


def test_shuffled_input_gives_identical_output():
    rooms = scattered_rooms(1)
    doors = {
        r.door: (float(r.polygon[0, 0]) + 1.0, float(r.polygon[0, 1])) for r in rooms if r.door
    }
    first = arrange_rooms(rooms, HALL, doors=doors)
    p = list(polys(first).values())
    assert max_overlap(p) < 1e-6
    assert all(g.intersection(HALL).area < 1e-6 for g in p)
    for seed in range(5):
        shuffled = rooms[:]
        random.Random(seed).shuffle(shuffled)
        again = arrange_rooms(shuffled, HALL, doors=doors)
        assert [r.id for r in again.rooms] == [r.id for r in first.rooms]
        for a, b in zip(again.rooms, first.rooms, strict=True):
            assert np.array_equal(a.polygon, b.polygon)
            assert (a.shape, a.door, a.circle) == (b.shape, b.door, b.circle)
        assert again.issues == first.issues
        assert again.shared_walls == first.shared_walls


def test_five_hundred_rooms_on_a_grid():
    rng = np.random.default_rng(7)
    rooms, placed = [], {}
    for i in range(25):
        for j in range(20):
            x0 = 4.8 * i + rng.uniform(-0.05, 0.05)  # 5 x 4 m rooms overlapping by ~0.2 m
            y0 = 3.8 * j + rng.uniform(-0.05, 0.05)
            r = rect(f"R{i:02d}{j:02d}", x0, y0, x0 + 5, y0 + 4)
            rooms.append(r)
            placed[r.id] = Polygon(r.polygon)
    hall = box(-1, 38.0, 121, 39.5)  # across the grid, into rows 9 and 10
    start = time.perf_counter()
    out = arrange_rooms(rooms, hall)
    elapsed = time.perf_counter() - start
    print(f"\narranged 500 rooms in {elapsed * 1000:.0f} ms")
    assert len(out.rooms) == 500
    p = polys(out)
    assert max_overlap(list(p.values())) < 1e-6
    for rid, g in p.items():
        assert g.is_valid and g.area > 0
        assert g.intersection(hall).area < 1e-6
        assert g.difference(placed[rid]).area < 1e-9  # only ever loses area
    for r in out.rooms:
        assert_ring_convention(r)
    # Rooms side by side share walls, except across the hallway.
    expected = 24 * 20 + 25 * 19 - 25
    assert len(out.shared_walls) == expected
    # Row 10 loses 1.5 m of 4 m to the hallway: warned about, kept.
    assert {i.room for i in out.issues} == {f"R{i:02d}10" for i in range(25)}
