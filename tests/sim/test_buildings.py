"""The built-in truth floors: counts, shapes, and consistency with the bundled files."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from floored.sim import BUILDINGS as ALL
from floored.sim import lab_truth, office_truth
from floored.sim.floor import read_floor

RESOURCES = Path(__file__).parents[2] / "resources"
BUILDINGS = {"office": office_truth, "lab": lab_truth}
NEW = ["grid", "corridor", "wing45", "lshape"]


@pytest.mark.parametrize(("name", "n", "size"), [("office", 16, (90, 50)), ("lab", 24, (80, 50))])
def test_counts_and_footprint(name: str, n: int, size: tuple[int, int]) -> None:
    t = BUILDINGS[name]()["truth"]
    assert len(t["landmarks"]) == n
    pts = np.array([p for part in ("hallways", "rooms") for e in t[part] for p in e["polygon"]])
    assert np.allclose(pts.min(axis=0), (0, 0)) and np.allclose(pts.max(axis=0), size)


def test_lab_has_exactly_one_circle_and_some_polygons() -> None:
    rooms = lab_truth()["truth"]["rooms"]
    circles = [r for r in rooms if r["shape"] == "circle"]
    assert len(circles) == 1 and len(circles[0]["polygon"]) >= 64
    assert sum(r["shape"] == "polygon" for r in rooms) >= 2


def test_office_is_manhattan_with_rectangular_rooms() -> None:
    t = office_truth()["truth"]
    assert all(r["shape"] == "rectangle" for r in t["rooms"])
    for lm in t["landmarks"]:
        assert min(abs(lm["phi"]), abs(lm["phi"] - math.pi / 2)) < 1e-5


@pytest.mark.parametrize("name", ["office", "lab", *NEW])
def test_landmarks_sit_on_hallway_walls_and_doors_on_their_rooms(name: str) -> None:
    doc = ALL[name]()
    floor = read_floor(doc["truth"])
    assert (floor.landmarks.wl + floor.landmarks.wr > 1.0).all()
    for room in floor.rooms:
        assert floor.kinds[room.door] == "door"
        door = floor.landmarks.xy[room.door]
        ring = np.vstack([room.ring, room.ring[:1]])
        a, b = ring[:-1], ring[1:]
        t = np.clip(((door - a) * (b - a)).sum(1) / ((b - a) ** 2).sum(1), 0, 1)
        assert np.min(np.linalg.norm(a + t[:, None] * (b - a) - door, axis=1)) < 1e-3


@pytest.mark.parametrize("name", ["office", "lab"])
def test_rooms_do_not_overlap_and_cover_the_floor(name: str) -> None:
    shapely = pytest.importorskip("shapely")
    from shapely.geometry import Polygon

    t = BUILDINGS[name]()["truth"]
    rooms = [Polygon(r["polygon"]) for r in t["rooms"]]
    halls = [Polygon(h["polygon"]) for h in t["hallways"]]
    for i, r in enumerate(rooms):
        for other in rooms[i + 1 :] + halls:
            assert r.intersection(other).area < 1e-6
    covered = shapely.union_all(rooms + halls).area
    assert covered > 0.9 * shapely.union_all(rooms + halls).envelope.area


@pytest.mark.parametrize("name", ["office", "lab", *NEW])
def test_bundled_truth_files_match(name: str) -> None:
    path = RESOURCES / f"{name}.truth.floored.json"
    assert json.loads(path.read_text(encoding="utf-8")) == ALL[name]()


# ----------------------------------------------------------------- the new floors


def _footprint(t: dict) -> tuple[np.ndarray, np.ndarray]:
    """Lowest and highest corner of every hallway and room."""
    pts = np.array([p for part in ("hallways", "rooms") for e in t[part] for p in e["polygon"]])
    return pts.min(axis=0), pts.max(axis=0)


def _lengths(t: dict) -> list[tuple[float, float, np.ndarray]]:
    """(length, width, unit axis) of every hallway, from its minimum rotated rectangle."""
    return [(2 * r.half_len, 2 * r.half_wid, r.u) for r in read_floor(t).hallways]


def _degrees(t: dict) -> list[int]:
    """Degrees of the hallway graph's nodes (1: dead end, 2: L, 3: T, 4: X)."""
    from floored.sim.hallway_graph import build_graph

    return sorted(len(a) for a in build_graph(read_floor(t).hallways).adjacency() if a)


@pytest.mark.parametrize("name", NEW)
def test_new_buildings_are_registered(name: str) -> None:
    doc = ALL[name]()
    assert doc["name"] == name and doc["format"] == "floored"
    t = doc["truth"]
    kinds = [lm["kind"] for lm in t["landmarks"]]
    assert kinds.count("door") == len(t["rooms"]) and kinds.count("poster") >= 3
    assert all(0 <= lm["phi"] < math.pi for lm in t["landmarks"])


@pytest.mark.parametrize("name", NEW)
def test_rooms_do_not_overlap_and_doors_join_room_and_hallway(name: str) -> None:
    pytest.importorskip("shapely")
    from shapely.geometry import Point, Polygon

    t = ALL[name]()["truth"]
    rooms = [Polygon(r["polygon"]) for r in t["rooms"]]
    halls = [Polygon(h["polygon"]) for h in t["hallways"]]
    assert all(p.is_valid and p.area > 1.0 for p in rooms + halls)
    for i, r in enumerate(rooms):
        for other in rooms[i + 1 :] + halls:
            assert r.intersection(other).area < 0.01, t["rooms"][i]["id"]
    lms = {lm["id"]: lm for lm in t["landmarks"]}
    for r, room in zip(rooms, t["rooms"]):
        door = Point(lms[room["door"]]["x"], lms[room["door"]]["y"])
        assert r.exterior.distance(door) < 0.05, room["id"]
        assert min(h.exterior.distance(door) for h in halls) < 0.05, room["id"]


def test_grid_is_a_3_by_3_block_grid_with_loops() -> None:
    t = ALL["grid"]()["truth"]
    lo, hi = _footprint(t)
    assert hi[0] - lo[0] >= 150 and hi[1] - lo[1] >= 100
    assert len(t["landmarks"]) >= 100
    halls = _lengths(t)
    horizontal = [h for h in halls if abs(h[2][0]) > 0.99]
    vertical = [h for h in halls if abs(h[2][1]) > 0.99]
    assert len(horizontal) >= 4 and len(vertical) >= 4
    assert all(math.isclose(w, 2.5) for _, w, _ in halls)
    degrees = _degrees(t)
    assert {2, 3, 4} <= set(degrees)  # L, T and X junctions
    edges = sum(degrees) // 2
    assert edges - len(degrees) + 1 >= 9  # independent loops: at least one per block
    # Every block holds several rooms.
    from floored.sim.buildings import GRID_XS, GRID_YS

    centres = np.array([np.mean(r["polygon"], axis=0) for r in t["rooms"]])
    for x0, x1 in zip(GRID_XS[:-1], GRID_XS[1:]):
        for y0, y1 in zip(GRID_YS[:-1], GRID_YS[1:]):
            inside = (centres[:, 0] > x0) & (centres[:, 0] < x1)
            inside &= (centres[:, 1] > y0) & (centres[:, 1] < y1)
            assert inside.sum() >= 4


def test_corridor_is_one_long_corridor_with_rooms_both_sides() -> None:
    t = ALL["corridor"]()["truth"]
    ((length, width, u),) = _lengths(t)
    assert length >= 120 and math.isclose(width, 2.5) and abs(u[0]) > 0.999
    axis_y = np.mean([p[1] for p in t["hallways"][0]["polygon"]])
    sides = [np.mean(r["polygon"], axis=0)[1] > axis_y for r in t["rooms"]]
    assert 10 <= sum(sides) <= 12 and 10 <= len(sides) - sum(sides) <= 12
    widths = {round(np.ptp(np.array(r["polygon"])[:, 0]), 3) for r in t["rooms"]}
    assert len(widths) >= 5 and all(r["shape"] == "rectangle" for r in t["rooms"])
    assert sum(lm["kind"] == "poster" for lm in t["landmarks"]) <= 5


def test_wing45_has_a_45_degree_wing_with_45_degree_rooms() -> None:
    t = ALL["wing45"]()["truth"]
    halls = _lengths(t)
    wings = [h for h in halls if abs(abs(math.atan2(h[2][1], h[2][0])) - math.pi / 4) < 1e-6]
    assert len(wings) == 1 and wings[0][0] >= 30
    assert _degrees(t) == [1, 1, 1, 2, 3]  # three dead ends; the wing joins by a short link
    on_45 = 0
    for r in t["rooms"]:
        p = np.array(r["polygon"])
        e = np.diff(np.vstack([p, p[:1]]), axis=0)
        ang = np.degrees(np.arctan2(e[:, 1], e[:, 0])) % 90
        on_45 += bool(np.any(np.abs(ang - 45) < 1e-3))
    assert on_45 >= 10
    assert sum(abs(lm["phi"] - math.pi / 4) < 1e-6 for lm in t["landmarks"]) >= 10


def test_wing45_wall_lengths_are_the_wing_walls_outside_the_main_hallway() -> None:
    """wl/wr of a landmark on a 45-degree wall reach the wall's ends along phi."""
    pytest.importorskip("shapely")
    from shapely.geometry import LineString, Point, Polygon

    t = ALL["wing45"]()["truth"]
    floor = read_floor(t)
    main, wing = (Polygon(h["polygon"]) for h in t["hallways"])
    ring = list(wing.exterior.coords)
    sides = [LineString(ring[k : k + 2]) for k in range(4)]
    long_sides = [s.difference(main) for s in sides if s.length > 10]
    checked = 0
    for j, lm in enumerate(t["landmarks"]):
        if abs(lm["phi"] - math.pi / 4) > 1e-6:
            continue
        p = Point(lm["x"], lm["y"])
        wall = min(long_sides, key=lambda s: s.distance(p))
        assert wall.distance(p) < 0.01
        u = np.array([math.cos(lm["phi"]), math.sin(lm["phi"])])
        along = [float((np.array(c) - [lm["x"], lm["y"]]) @ u) for c in wall.coords]
        assert floor.landmarks.wl[j] == pytest.approx(-min(along), abs=0.02)
        assert floor.landmarks.wr[j] == pytest.approx(max(along), abs=0.02)
        checked += 1
    assert checked >= 10


def test_lshape_is_two_hallways_meeting_at_one_l_corner() -> None:
    t = ALL["lshape"]()["truth"]
    (l1, w1, u1), (l2, w2, u2) = _lengths(t)
    assert sorted([l1, l2]) == pytest.approx([50, 70]) and w1 == w2 == pytest.approx(2.5)
    assert abs(float(u1 @ u2)) < 1e-9
    assert _degrees(t) == [1, 1, 2]
    floor = read_floor(t)
    for r in floor.hallways:
        n = np.array([-r.u[1], r.u[0]])
        side = [float((room.ring.mean(axis=0) - r.center) @ n) for room in floor.rooms]
        along = [abs(float((room.ring.mean(axis=0) - r.center) @ r.u)) for room in floor.rooms]
        near = [s for s, a in zip(side, along) if a < r.half_len and abs(s) < 15]
        assert sum(s > 0 for s in near) >= 4 and sum(s < 0 for s in near) >= 4


@pytest.mark.parametrize("name", NEW)
def test_walks_stay_in_the_hallways_and_see_every_landmark(name: str) -> None:
    """Hallway walks reach every hallway (X junctions, the 45-degree wing included)."""
    pytest.importorskip("shapely")
    import shapely
    from shapely.geometry import Polygon

    from floored.sim.noise import NoiseModel
    from floored.sim.simulate import simulate_walks

    t = ALL[name]()["truth"]
    floor = read_floor(t)
    walks = simulate_walks(floor, np.random.default_rng(1), NoiseModel())
    area = shapely.union_all([Polygon(h["polygon"]) for h in t["hallways"]])
    hallway = [w for w in walks if w.plan.kind == "hallway"]
    seen = {s.landmark for w in hallway for s in w.sightings}
    assert seen == set(range(len(floor.ids)))
    pts = np.vstack([w.steps.pos for w in hallway])
    assert shapely.contains_xy(area.buffer(1e-6), pts[:, 0], pts[:, 1]).all()
    assert sum(w.plan.kind == "room" for w in walks) == len(t["rooms"])


@pytest.mark.parametrize("name", NEW)
def test_new_buildings_simulate_to_loadable_documents(name: str) -> None:
    from floored.io.native import parse_document
    from floored.sim import simulate

    raw = simulate(ALL[name](), 1, n_particles=50)
    doc = parse_document(json.loads(json.dumps(raw)))
    assert len(doc.landmarks) == len(raw["truth"]["landmarks"])
    assert sum(t.kind == "room" for t in doc.traces) == len(raw["truth"]["rooms"])
    assert doc.truth is not None
