"""The drawing walk, checked exactly through the recording backend."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from export_floor import make_floor

from floored.export import layers as L
from floored.export.backend import RecordingBackend
from floored.export.drawing import build_scene, door_shape, render, walk
from floored.export.primitives import Circle, Door, Line, Point, Polygon, Polyline, Text

REPO = Path(__file__).resolve().parents[2]


def test_walk_emits_every_element_once_back_to_front(floor):
    rec = RecordingBackend()
    walk(floor, rec)
    assert rec.finished and rec.scene is not None
    assert rec.by_layer() == {
        L.HALL: 2,
        L.ROOM: 3,
        L.WALL: 5,
        L.DOOR: 3,
        L.LANDMARK: 2,
        L.TEXT: 3,
        L.TRACE: 2,
    }
    order = [p.layer for p in rec.items]
    first = {layer: order.index(layer) for layer in set(order)}
    assert first[L.HALL] < first[L.ROOM] < first[L.WALL] < first[L.DOOR] < first[L.TEXT]
    assert [p.source for p in rec.of(Circle)] == ["R3"]
    hall2 = next(p for p in rec.of(Polygon, L.HALL) if p.source == "H2")
    assert len(hall2.holes) == 1
    assert {p.source: p.kind for p in rec.of(Point)} == {"L4": "poster", "L5": "other"}
    assert all(isinstance(p, Polyline) for p in rec.items if p.layer == L.TRACE)


def test_bounds_cover_visible_layers_only(floor):
    scene = build_scene(floor)
    assert scene.bounds == pytest.approx((0.0, -6.0, 44.0, 9.0))


def test_visible_only_skips_the_traces(floor):
    rec = RecordingBackend()
    render(build_scene(floor), rec, visible_only=True)
    assert L.TRACE not in rec.by_layer()


def test_doors_swing_into_their_rooms(floor):
    rec = RecordingBackend()
    walk(floor, rec)
    doors = {d.source: d for d in rec.of(Door)}
    rooms = {"L1": (5.0, 5.5), "L2": (14.0, -2.5), "L3": (24.0, 6.0)}
    for lid, room_at in rooms.items():
        d = doors[lid]
        assert math.degrees(d.angle) % 180 == pytest.approx(0.0, abs=1e-9)
        leaf_end = door_shape(d).leaf[1]
        towards_room = np.subtract(room_at, d.at)
        assert np.dot(leaf_end - np.asarray(d.at), towards_room) > 0, lid
    assert doors["L2"].angle == pytest.approx(math.pi)


def test_labels_name_the_room_and_its_area(floor):
    rec = RecordingBackend()
    walk(floor, rec)
    labels = {t.source: t for t in rec.of(Text)}
    assert labels["R1"].lines == ("R1", "30.0 m²")
    assert labels["R1"].at == pytest.approx((5.0, 5.5))
    assert labels["R3"].lines == ("R3", f"{math.pi * 9:.1f} m²")
    assert labels["R3"].at == pytest.approx((24.0, 6.0))


def test_walls_are_lines_at_true_coordinates(floor):
    rec = RecordingBackend()
    walk(floor, rec)
    lines = {w.source: (w.a, w.b) for w in rec.of(Line)}
    assert lines["W1"] == ((0.0, 0.0), (30.0, 0.0))


@pytest.mark.parametrize(
    ("rotation", "north_deg"), [(None, 90.0), (0.0, 90.0), (30.0, 120.0), (-90.0, 0.0)]
)
def test_north_turns_with_the_georef(rotation, north_deg):
    scene = build_scene(make_floor(rotation))
    assert math.degrees(scene.north) == pytest.approx(north_deg)


def test_raw_document_exports_its_uncorrected_map(floor):
    floor.map = None
    scene = build_scene(floor)
    assert any(p.layer == L.WALL for p in scene.primitives)  # one wall per landmark


def test_dxf_and_occupancy_paths_never_import_qt(tmp_path):
    code = (
        "import sys\n"
        "sys.path.insert(0, 'tests/export')\n"
        "import floored.export, floored.export.dxf_backend, floored.export.occupancy\n"
        "from export_floor import make_floor\n"
        "from floored.export import export_document\n"
        f"export_document(make_floor(), 'dxf', r'{tmp_path / 'a.dxf'}')\n"
        f"export_document(make_floor(), 'png', r'{tmp_path / 'o.png'}', style='occupancy')\n"
        "qt = sorted(m for m in sys.modules if m.startswith(('PySide6', 'shiboken6')))\n"
        "assert not qt, qt\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=REPO)
