"""The uncorrected map: best samples, buffered hallway traces, rooms at their doors."""

from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import Polygon

from floored.geometry import map_hallway_area
from floored.io.native import parse_document
from floored.mapping import build_uncorrected_map, current_map


def test_landmarks_and_walls_come_from_the_best_sample(doc_dict):
    doc = parse_document(doc_dict)
    m = build_uncorrected_map(doc)
    lm = doc.landmarks[0]
    i = lm.samples.best_index
    est = m.landmarks[0]
    assert (est.x, est.y, est.phi) == (lm.samples.x[i], lm.samples.y[i], lm.samples.phi[i])
    wall = m.walls[0]
    assert np.hypot(wall.b[0] - wall.a[0], wall.b[1] - wall.a[1]) == pytest.approx(2.5)
    assert wall.landmarks == ["L1"]


def test_hallway_is_the_trace_buffered_by_the_estimated_width(doc_dict):
    # Put both landmarks' samples exactly on the walls: the width is then 2 x 1.2 m.
    for lm, y in zip(doc_dict["landmarks"], (1.2, -1.2), strict=True):
        lm["samples"]["y"] = [y] * len(lm["samples"]["y"])
    doc = parse_document(doc_dict)
    m = build_uncorrected_map(doc)
    assert m.extra["hallway_width"] == pytest.approx(2.4, abs=0.25)
    area = map_hallway_area(m)
    assert area.area == pytest.approx(20 * m.extra["hallway_width"], rel=0.03)
    assert len(m.hallways) == 1


def test_room_outline_starts_at_its_door(doc_dict):
    doc = parse_document(doc_dict)
    m = build_uncorrected_map(doc)
    (room,) = m.rooms
    x, y, *_ = doc.landmarks[0].samples.best()
    trace = doc.traces[1].points
    expected = trace - trace[0] + (x, y)
    assert room.id == "R1" and room.door == "L1" and room.shape == "polygon"
    assert Polygon(room.polygon).symmetric_difference(Polygon(expected)).area < 1e-9


def test_current_map_prefers_the_documents_own(doc_dict):
    doc = parse_document(doc_dict)
    assert current_map(doc).source == "uncorrected"
    doc.map = build_uncorrected_map(doc)
    doc.map.source = "optimized"
    assert current_map(doc) is doc.map
