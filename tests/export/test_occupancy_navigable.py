"""The occupancy map can be navigated: every room is reachable from the hallway through
its door, on every simulated building.

Reachability is a flood fill of the free cells with 4-connectivity (the stricter one:
a path never slips diagonally between two wall pixels) from a cell of the main hallway.
Each building is simulated (seed 1, 100 particles) and optimised once per module. The
optimised plans are the ones a user exports, so they are tested as they are; a room
whose outline the plan puts farther than DOOR_REACH from every hallway (one on the grid
at seed 1) has wrong topology, and the map then draws what the plan says: the room
stays closed. The truth plans, whose topology is right, must have every room open.
"""

from __future__ import annotations

import io
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml
from PIL import Image
from shapely.geometry.base import BaseGeometry
from shapely.ops import polylabel

from floored.cli import main
from floored.export import export_document
from floored.export.drawing import build_scene
from floored.export.frame import Frame
from floored.export.occupancy import (
    DOOR_REACH,
    FREE,
    OCCUPIED,
    UNKNOWN,
    render_occupancy,
    room_doors,
)
from floored.geometry import polygon_parts, ring_polygon, union
from floored.io.native import parse_document, save_document
from floored.model import Document, FloorMap, Hallway, LandmarkEstimate, Room
from floored.sim.buildings import BUILDINGS

RES = 0.05


@pytest.fixture(scope="module")
def optimised() -> dict[str, Document]:
    """Every simulated building, optimised by the built-in cues (about 8 s in all)."""
    from floored.pipeline import optimize
    from floored.registry import Registry
    from floored.sim.simulate import simulate

    registry = Registry.discover()
    docs = {}
    for name, make in BUILDINGS.items():
        doc = parse_document(simulate(make(), seed=1, n_particles=100))
        optimize(doc, registry)
        docs[name] = doc
    return docs


def truth_plan(doc: Document) -> Document:
    """``doc`` with its truth as the plan: hallways, rooms with their doors, landmarks."""
    t = doc.truth
    assert t is not None
    fmap = FloorMap(
        hallways=[Hallway(h.id, h.polygon) for h in t.hallways],
        rooms=[Room(r.id, r.polygon, shape=r.shape or "polygon", door=r.door) for r in t.rooms],
        landmarks=[LandmarkEstimate(lm.id, lm.x, lm.y, lm.phi) for lm in t.landmarks],
        source="optimized",
    )
    return replace(doc, map=fmap)


def png_pixels(data: bytes) -> np.ndarray:
    """The PNG read back by Pillow (not the OpenCV that wrote it), as a grey array."""
    with Image.open(io.BytesIO(data)) as im:
        assert im.mode == "L"
        return np.asarray(im)


def _inner(geom: BaseGeometry):
    """A point deep inside ``geom``'s largest part (its pole of inaccessibility)."""
    return polylabel(polygon_parts(geom)[0], tolerance=0.02)


def _cell(frame: Frame, p) -> tuple[int, int]:
    col, row = frame.to_pixel(p.x, p.y)
    return int(row), int(col)


def reachability(doc: Document, img: np.ndarray, frame: Frame) -> tuple[dict, dict]:
    """Hallway id -> and room id -> whether its inside is reached from the main hallway."""
    _, label = cv2.connectedComponents((img == FREE).astype(np.uint8), connectivity=4)
    halls = {h.id: ring_polygon(h.polygon, h.holes) for h in doc.map.hallways}
    hall_area = union(halls.values())
    main_hall = max(halls.values(), key=lambda g: g.area)
    seed = label[_cell(frame, _inner(main_hall))]
    assert seed != 0, "the main hallway's inside is not free"
    hallways = {k: bool(label[_cell(frame, _inner(g))] == seed) for k, g in halls.items()}
    rooms = {}
    for r in doc.map.rooms:
        inside = ring_polygon(r.polygon).difference(hall_area.buffer(0.2))
        rooms[r.id] = bool(label[_cell(frame, _inner(inside))] == seed)
    return hallways, rooms


def occupancy(doc: Document, **kw: float) -> tuple[np.ndarray, Frame]:
    files = render_occupancy(build_scene(doc), "occ.png", RES, 2.0, doors_of=room_doors(doc), **kw)
    return png_pixels(files.png), files.frame


def topology_right(doc: Document) -> set[str]:
    """The rooms whose outline comes within DOOR_REACH of a hallway in the plan."""
    hall = union(ring_polygon(h.polygon, h.holes) for h in doc.map.hallways)
    return {r.id for r in doc.map.rooms if ring_polygon(r.polygon).distance(hall) <= DOOR_REACH}


@pytest.mark.parametrize("building", list(BUILDINGS))
def test_every_room_is_reachable_through_its_door_on_the_optimised_plan(optimised, building):
    doc = optimised[building]
    img, frame = occupancy(doc)
    assert set(np.unique(img)) <= {FREE, OCCUPIED, UNKNOWN}
    hallways, rooms = reachability(doc, img, frame)
    assert all(hallways.values()), f"hallways cut off: {[k for k, v in hallways.items() if not v]}"
    right = topology_right(doc)
    assert len(right) >= len(rooms) - 1  # at most one room of a floor is placed off
    assert {k for k, v in rooms.items() if v} == right


@pytest.mark.parametrize("building", list(BUILDINGS))
def test_every_room_is_reachable_on_the_truth_plan(optimised, building):
    doc = truth_plan(optimised[building])
    img, frame = occupancy(doc)
    hallways, rooms = reachability(doc, img, frame)
    assert all(hallways.values())
    assert all(rooms.values()), f"closed: {[k for k, v in rooms.items() if not v]}"


def test_a_planted_closed_door_is_found(optimised):
    doc = optimised["lab"]
    room = doc.map.rooms[0]
    closed = replace(
        doc,
        map=replace(doc.map, landmarks=[e for e in doc.map.landmarks if e.id != room.door]),
    )
    img, frame = occupancy(closed)
    _, rooms = reachability(closed, img, frame)
    assert not rooms[room.id]
    assert all(v for k, v in rooms.items() if k != room.id)


def test_a_door_estimate_off_the_room_still_opens_it(optimised):
    """The door is moved 2 m along the hallway, away from its room's edge: the opening
    goes where the room's boundary is nearest, and the room stays reachable."""
    doc = truth_plan(optimised["lab"])
    room = doc.map.rooms[0]
    moved = [
        replace(e, x=e.x + 2.0 * np.cos(e.phi), y=e.y + 2.0 * np.sin(e.phi) + 0.3)
        if e.id == room.door
        else e
        for e in doc.map.landmarks
    ]
    doc = replace(doc, map=replace(doc.map, landmarks=moved))
    img, frame = occupancy(doc)
    _, rooms = reachability(doc, img, frame)
    assert all(rooms.values())


def test_the_robot_radius_inflates_the_walls(optimised):
    doc = truth_plan(optimised["lab"])
    img, frame = occupancy(doc)
    small, _ = occupancy(doc, robot_radius=0.2)
    wide, _ = occupancy(doc, robot_radius=0.5)
    assert np.all(small[img == OCCUPIED] == OCCUPIED)
    assert np.all(small[img == UNKNOWN] == UNKNOWN)  # unknown is never inflated
    assert (small == OCCUPIED).sum() > 2 * (img == OCCUPIED).sum()
    hallways, rooms = reachability(doc, small, frame)
    assert all(hallways.values()) and all(rooms.values())  # 0.9 m doors pass a 0.4 m robot
    _, rooms = reachability(doc, wide, frame)
    assert not any(rooms.values())  # a 1 m robot passes no 0.9 m door


def test_the_cli_writes_a_nav2_map_with_the_robot_radius(optimised, tmp_path: Path):
    doc_path = tmp_path / "lab.floored.json"
    save_document(optimised["lab"], doc_path)
    out = tmp_path / "lab.png"
    argv = ["export", str(doc_path), "--to", "png", "--style", "occupancy", "-o", str(out)]
    assert main([*argv, "--robot-radius", "0.2"]) == 0
    meta = yaml.safe_load((tmp_path / "lab.yaml").read_text())
    assert set(meta) == {
        "image",
        "resolution",
        "origin",
        "negate",
        "occupied_thresh",
        "free_thresh",
        "mode",
    }
    assert meta["image"] == "lab.png" and meta["mode"] == "trinary" and meta["negate"] == 0
    assert meta["resolution"] == RES and len(meta["origin"]) == 3
    assert 0 < meta["free_thresh"] < meta["occupied_thresh"] < 1
    img = png_pixels(out.read_bytes())
    assert (tmp_path / "lab.pgw").read_text().split()[0] == f"{RES:g}"
    want = export_document(
        optimised["lab"], "png", tmp_path / "api.png", style="occupancy", robot_radius=0.2
    )
    assert np.array_equal(img, png_pixels(want[0].read_bytes()))


@pytest.mark.parametrize("radius", ["-1", "nan"])
def test_a_bad_robot_radius_is_exit_2_and_writes_nothing(optimised, tmp_path, radius, capsys):
    doc_path = tmp_path / "lab.floored.json"
    save_document(optimised["lab"], doc_path)
    out = tmp_path / "lab.png"
    argv = ["export", str(doc_path), "--to", "png", "--style", "occupancy", "-o", str(out)]
    assert main([*argv, "--robot-radius", radius]) == 2
    assert "robot_radius" in capsys.readouterr().err
    assert not out.exists() and not (tmp_path / "lab.yaml").exists()


def test_the_robot_radius_is_for_the_occupancy_map_only(floor, tmp_path):
    from floored.errors import InputError

    with pytest.raises(InputError, match="occupancy"):
        export_document(floor, "png", tmp_path / "plan.png", robot_radius=0.3)
