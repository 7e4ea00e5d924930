"""The room-row constraint: rooms along one side of a hallway placed between its wall
and one common back wall (and, with a width, at one module width), after the rooms are
arranged; a function of the accepted set, taken back exactly, never overlapping."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from golden_floors import row_floor

from floored.adjust.constraints import RoomRow, from_json, to_json
from floored.adjust.engine import ConstraintCommand, accepted_constraints, solve_document
from floored.adjust.room_rows import along_extent, apply_room_rows, tiled
from floored.adjust.solver import HallwayFit
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.rooms import RoomShapes
from floored.builtin_cues.walls import CollinearWalls
from floored.checks import check_plan
from floored.commands import History
from floored.geometry import map_hallway_area, room_polygon
from floored.io.native import parse_document
from floored.model import Document, Room
from floored.pipeline import optimize
from floored.registry import Registry

WALKED = [(5.0, 13.0, 5.4), (13.0, 21.0, 6.0), (21.0, 29.0, 6.6)]
"""Three 8 m rooms north of the corridor, walked 5.4, 6 and 6.6 m deep."""


def _registry() -> Registry:
    reg = Registry()
    for c in (CollinearWalls, RightAngleCorners, RoomShapes):
        assert reg.add(c, "test").loaded
    return reg


def _optimized(rooms: list[tuple[float, float, float]] = WALKED, side: int = 1) -> Document:
    doc = parse_document(row_floor(rooms, side=side))
    assert optimize(doc, _registry()).ok
    return doc


def _side(doc: Document, room_id: str) -> int:
    """The side of the plan's one straight hallway (of its axis) a room lies on."""
    (h,) = [h for h in doc.map.hallways if h.axis is not None]
    a, b = np.asarray(h.axis[0]), np.asarray(h.axis[1])
    u = (b - a) / np.hypot(*(b - a))
    c = np.asarray(room_polygon(_room(doc, room_id)).centroid.coords[0])
    return 1 if float((c - a) @ np.array([-u[1], u[0]])) > 0 else -1


def _room(doc: Document, room_id: str) -> Room:
    (r,) = [r for r in doc.map.rooms if r.id == room_id]
    return r


def _row(doc: Document, depth: float, width: float | None = None, key: str = "t:row") -> RoomRow:
    ids = tuple(r.id for r in doc.map.rooms)
    return RoomRow(key, ids, "S1", _side(doc, ids[0]), depth, width)


def _back_walls(doc: Document) -> list[float]:
    return [float(room_polygon(r).bounds[3]) for r in sorted(doc.map.rooms, key=lambda r: r.id)]


def _rings(doc: Document) -> dict[str, np.ndarray]:
    return {r.id: np.asarray(r.polygon) for r in doc.map.rooms}


def test_rooms_walked_to_different_depths_end_on_one_back_wall() -> None:
    doc = _optimized()
    before = _back_walls(doc)
    assert max(before) - min(before) > 1.0  # three back walls, as walked
    (h,) = [h for h in doc.map.hallways if h.axis is not None]
    wall = max(p[1] for p in h.axis) + 0.5 * h.width
    History(doc).push(ConstraintCommand("row", [_row(doc, 6.4)]))
    after = _back_walls(doc)
    assert max(after) - min(after) < 0.05, after  # one back wall
    assert np.mean(after) == pytest.approx(wall + 6.4, abs=0.1)
    assert all(r.shape == "rectangle" for r in doc.map.rooms)
    # Neighbours still share their walls: no overlap, no gap opened between them.
    polys = [room_polygon(r) for r in sorted(doc.map.rooms, key=lambda r: r.id)]
    for a, b in zip(polys, polys[1:], strict=False):
        assert a.intersection(b).area < 1e-6
        assert a.distance(b) < 0.05


def test_no_room_overlaps_a_room_or_a_hallway_because_of_a_row() -> None:
    doc = _optimized()
    # A back wall far too deep for the middle room's neighbours, and a corridor behind
    # would be crossed: still no overlap, every room reachable through its door.
    History(doc).push(ConstraintCommand("row", [_row(doc, 9.0)]))
    hall = map_hallway_area(doc.map)
    polys = [room_polygon(r) for r in doc.map.rooms]
    assert len(polys) == 3
    for i, a in enumerate(polys):
        assert a.intersection(hall).area < 1e-6
        for b in polys[i + 1 :]:
            assert a.intersection(b).area < 1e-6
    checks = check_plan(doc, doc.map)
    assert checks.unreachable_rooms == 0 and checks.room_overlaps == 0


def test_rejecting_the_row_restores_the_plan_exactly() -> None:
    doc = _optimized()
    history = History(doc)
    earlier, rings = doc.map, _rings(doc)
    row = _row(doc, 6.4)
    history.push(ConstraintCommand("row", [row]))
    assert not all(np.array_equal(rings[k], v) for k, v in _rings(doc).items())
    history.push(ConstraintCommand("take back", [row], remove=True))
    assert row.key not in {c.key for c in accepted_constraints(doc)}
    again = _rings(doc)
    assert again.keys() == rings.keys()
    assert all(np.array_equal(rings[k], again[k]) for k in rings)  # solved again: the same
    history.undo()
    history.undo()
    assert doc.map is earlier


def test_the_plan_is_a_function_of_the_accepted_set() -> None:
    doc = _optimized()
    base = accepted_constraints(doc)
    rows = [_row(doc, 6.4, key="t:row:a"), _row(doc, 5.0, key="t:row:b")]
    one = solve_document(doc, [*base, *rows]).plan
    other = solve_document(doc, [rows[1], *reversed(base), rows[0]]).plan
    assert [r.id for r in one.rooms] == [r.id for r in other.rooms]
    for a, b in zip(one.rooms, other.rooms, strict=True):
        assert np.array_equal(a.polygon, b.polygon)
    # Of two rows naming a room, the first by key places it.
    tops = [room_polygon(r).bounds[3] for r in one.rooms]
    assert max(tops) - min(tops) < 0.05


def test_equal_widths_tile_the_row_at_the_module_width() -> None:
    doc = _optimized([(5.0, 12.5, 6.0), (12.5, 21.0, 6.0), (21.0, 29.0, 6.0)])
    History(doc).push(ConstraintCommand("row", [_row(doc, 6.4, width=8.0)]))
    spans = sorted(room_polygon(r).bounds[::2] for r in doc.map.rooms)
    assert [x1 - x0 for x0, x1 in spans] == pytest.approx([8.0, 8.0, 8.0], abs=0.1)
    for (_, end), (start, _) in zip(spans, spans[1:], strict=False):
        assert start == pytest.approx(end, abs=0.05)  # tiled: each wall shared
    assert np.mean([x0 + x1 for x0, x1 in spans]) / 2 == pytest.approx(17.0, abs=0.5)


def test_a_row_on_the_south_side() -> None:
    doc = _optimized(WALKED, side=-1)
    History(doc).push(ConstraintCommand("row", [_row(doc, 6.4)]))
    lows = [room_polygon(r).bounds[1] for r in doc.map.rooms]
    assert max(lows) - min(lows) < 0.05 and np.mean(lows) < -7.0


def test_the_constraint_round_trips_through_json() -> None:
    for row in (RoomRow("k", ("R1", "R2"), "S1", -1, 6.0), RoomRow("k", ("R1",), "S2", 1, 5, 7.5)):
        assert from_json(to_json(row)) == row
    with pytest.raises(ValueError):
        from_json({"kind": "room_row", "key": "k"})


# -- the placement rules on their own, in a hallway along x (walls at y = +-1.25)

HALL = HallwayFit("S1", 0.0, np.array([0.0, 0.0]), 0.0, 2.5, 0.0)
HALL_AREA = shapely.box(-1, -1.25, 60, 1.25)


def _box_room(rid: str, x0: float, x1: float, depth: float, shape: str = "rectangle") -> Room:
    ring = np.array([[x0, 1.25], [x1, 1.25], [x1, 1.25 + depth], [x0, 1.25 + depth]])
    return Room(rid, ring, shape, f"D{rid}")


def test_a_room_that_tiling_would_take_off_its_door_keeps_its_extent() -> None:
    rooms = [_box_room("R1", 0, 8, 5), _box_room("R2", 8, 16, 6), _box_room("R3", 16, 30, 7)]
    doors = {"DR1": (4.0, 1.25), "DR2": (12.0, 1.25), "DR3": (28.0, 1.25)}
    row = RoomRow("k", ("R1", "R2", "R3"), "S1", 1, 6.0, 8.0)
    out = {
        r.id: room_polygon(r) for r in apply_room_rows(rooms, [row], {"S1": HALL}, HALL_AREA, doors)
    }
    assert [out[k].bounds[3] for k in ("R1", "R2", "R3")] == pytest.approx([7.25] * 3)
    assert out["R1"].bounds[0] == pytest.approx(tiled([4, 12, 23], 8.0)[0][0])
    assert out["R3"].bounds[::2] == pytest.approx((16.0, 30.0))  # its tile misses its door


def test_circles_the_far_side_and_unknown_hallways_are_left_alone() -> None:
    circle = _box_room("R2", 8, 16, 6, shape="circle")
    rooms = [_box_room("R1", 0, 8, 5), circle, _box_room("R3", 16, 24, 7)]
    doors = {"DR1": (4.0, 1.25), "DR2": (12.0, 1.25), "DR3": (20.0, 1.25)}
    ids = ("R1", "R2", "R3")
    out = apply_room_rows(rooms, [RoomRow("k", ids, "S1", 1, 6.0)], {"S1": HALL}, HALL_AREA, doors)
    assert out[1] is circle and room_polygon(out[0]).bounds[3] == pytest.approx(7.25)
    for row in (RoomRow("k", ids, "S1", -1, 6.0), RoomRow("k", ids, "S9", 1, 6.0)):
        assert apply_room_rows(rooms, [row], {"S1": HALL}, HALL_AREA, doors) == rooms


def test_the_extent_along_the_hallway_is_not_widened_by_a_small_turn() -> None:
    turned = shapely.affinity.rotate(shapely.box(0, 1.25, 8, 11.25), 3.0, origin=(4, 1.25))
    st = np.asarray(turned.exterior.coords)[:-1]
    s0, s1 = along_extent(st)
    assert s1 - s0 == pytest.approx(8.0, abs=0.05)
    assert st[:, 0].max() - st[:, 0].min() > 8.4  # its projection is


def test_plans_from_the_remembered_arrangement_equal_fresh_ones() -> None:
    from floored.io.native import map_to_dict

    doc = _optimized()
    base = accepted_constraints(doc)
    rows = [_row(doc, 6.4), _row(doc, 5.0, key="t:row2")]
    # Room rows reuse the solve, and with it the arranged rooms (kept on the solution).
    remembered = [map_to_dict(solve_document(doc, base + [r]).plan) for r in rows]
    again = map_to_dict(solve_document(doc, base + [rows[0]]).plan)
    fresh = []
    for r in rows:
        doc.__dict__.pop("_solutions", None)  # nothing remembered: solved and placed anew
        fresh.append(map_to_dict(solve_document(doc, base + [r]).plan))
    assert remembered == fresh
    assert again == remembered[0]
    assert remembered[0] != remembered[1]
