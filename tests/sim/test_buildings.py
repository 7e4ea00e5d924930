"""The built-in truth floors: counts, shapes, and consistency with the bundled files."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from floored.sim import lab_truth, office_truth
from floored.sim.floor import read_floor

RESOURCES = Path(__file__).parents[2] / "resources"
BUILDINGS = {"office": office_truth, "lab": lab_truth}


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


@pytest.mark.parametrize("name", ["office", "lab"])
def test_landmarks_sit_on_hallway_walls_and_doors_on_their_rooms(name: str) -> None:
    doc = BUILDINGS[name]()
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


@pytest.mark.parametrize("name", ["office", "lab"])
def test_bundled_truth_files_match(name: str) -> None:
    path = RESOURCES / f"{name}.truth.floored.json"
    assert json.loads(path.read_text(encoding="utf-8")) == BUILDINGS[name]()
