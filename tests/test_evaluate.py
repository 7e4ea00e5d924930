"""The paper's metrics on floors whose answers are known by hand."""

from __future__ import annotations

import numpy as np
import pytest
from shapely import affinity
from shapely.geometry import box

from floored.alignment import best_rigid_alignment
from floored.evaluate import AreaScore, angle_difference_deg, evaluate_map
from floored.io.native import parse_document
from floored.model import FloorMap, Hallway, LandmarkEstimate, Room


def rect(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def test_area_score_of_half_overlapping_squares():
    s = AreaScore.of(box(0, 0, 2, 2), box(1, 0, 3, 2))
    assert (s.precision, s.recall, s.f_score) == pytest.approx((0.5, 0.5, 0.5))
    s = AreaScore.of(box(0, 0, 1, 2), box(0, 0, 2, 2))
    assert (s.precision, s.recall) == pytest.approx((1.0, 0.5))
    assert s.f_score == pytest.approx(2 / 3)


def test_orientation_difference_wraps_at_180_degrees():
    assert angle_difference_deg(np.radians(179), np.radians(1)) == pytest.approx(2.0)
    assert angle_difference_deg(0.0, np.pi / 2) == pytest.approx(90.0)


def test_alignment_recovers_a_known_rotation_and_shift():
    truth = box(0, 0, 40, 3).union(box(0, 0, 3, 20)).union(box(10, 3, 18, 9))
    moved = affinity.translate(affinity.rotate(truth, -2.0, origin="centroid"), 1.3, -0.7)
    a = best_rigid_alignment(moved, truth)
    aligned = affinity.translate(
        affinity.rotate(moved, a["rotation_deg"], origin=(a["cx"], a["cy"])), a["dx"], a["dy"]
    )
    assert a["rotation_deg"] == pytest.approx(2.0, abs=0.15)
    assert aligned.symmetric_difference(truth).area / truth.area < 0.03


def test_evaluate_a_perfect_and_a_shifted_map(doc_dict):
    truth = parse_document(doc_dict).truth
    perfect = FloorMap(
        hallways=[Hallway("H1", rect(0, -1.2, 20, 1.2))],
        rooms=[Room("R1", rect(3, 1.2, 9, 6), shape="rectangle", door="L1")],
        landmarks=[LandmarkEstimate("L1", 5.0, 1.2, 0.0), LandmarkEstimate("L2", 12, -1.2, 0.0)],
    )
    ev = evaluate_map(perfect, truth)
    assert ev.hallway.f_score == pytest.approx(1.0)
    assert ev.whole_map.f_score == pytest.approx(1.0, abs=1e-6)
    assert ev.location_error_m.max == pytest.approx(0.0)
    assert ev.room_iou == {"R1": pytest.approx(1.0)}
    assert ev.room_shape_accuracy == 1.0

    shifted = FloorMap(
        hallways=[Hallway("H1", rect(0, -0.2, 20, 2.2))],  # 1 m up: P = R = 1.4/2.4
        rooms=[Room("R1", rect(3, 2.2, 9, 7), shape="polygon", door="L1")],
        landmarks=[
            LandmarkEstimate("L1", 5.0, 2.2, np.radians(3)),
            LandmarkEstimate("L2", 12, -0.2, 0.0),
        ],
    )
    ev = evaluate_map(shifted, truth)
    assert ev.hallway.precision == pytest.approx(1.4 / 2.4)
    assert ev.location_error_m.p50 == pytest.approx(1.0)
    assert ev.orientation_error_deg.max == pytest.approx(3.0)
    assert ev.whole_map.f_score > 0.98  # the alignment takes the shift out
    assert ev.alignment["dy"] == pytest.approx(-1.0, abs=0.1)
    assert ev.room_shape_accuracy == 0.0
    assert ev.to_dict()["hallway"]["precision"] == pytest.approx(1.4 / 2.4)


def test_landmarks_missing_from_the_map_are_listed(doc_dict):
    truth = parse_document(doc_dict).truth
    ev = evaluate_map(FloorMap(landmarks=[LandmarkEstimate("L1", 5, 1.2, 0)]), truth)
    assert ev.missing_landmarks == ["L2"]
    assert ev.location_error_m.n == 1


def test_an_aligned_map_stays_valid_when_turning_makes_its_parts_overlap():
    # Two parts of an optimised office plan (seed 2) that nearly share an edge: turned by
    # the alignment, they overlap by a rounding error and the whole-map recall came out
    # at 101%.
    from shapely.geometry import MultiPolygon, Polygon

    from floored.evaluate import aligned_geometry

    a = Polygon(
        [
            (36.4679337461088, 43.857411585859836),
            (36.4679337461088, 45.91133711129868),
            (40.4679337461088, 45.91133711129868),
            (40.4679337461088, 43.96526263673757),
        ]
    )
    b = Polygon(
        [
            (38.4679337461088, 43.9113371112987),
            (38.521859523478106, 41.91133711129868),
            (36.4679337461088, 41.91133711129868),
            (36.4679337461088, 43.857411585859836),
        ]
    )
    built = MultiPolygon([a, b])
    assert built.is_valid
    align = {
        "rotation_deg": -1.875,
        "cx": 45.42286459379419,
        "cy": 26.672759113582114,
        "dx": 0.0,
        "dy": 0.0,
    }
    moved = aligned_geometry(built, align)
    assert moved.is_valid
    assert moved.intersection(moved.envelope).area <= moved.area + 1e-9


def test_an_aligned_map_keeps_its_area_when_turning_makes_a_hole_graze_its_outline():
    # The hallway loop of an optimised office plan (seed 3) and a room beside it: turned
    # by the alignment, one of the loop's holes touches its outline, and the default
    # (linework) repair turned the room inside out, measuring the plan 670 m2 short.
    from pathlib import Path

    import shapely

    from floored.evaluate import aligned_geometry

    built = shapely.from_wkt(
        (Path(__file__).parent / "data" / "office-plan-hole-graze.wkt").read_text()
    )
    assert built.is_valid
    align = {
        "rotation_deg": -0.6125000000000002,
        "cx": 44.45059558259802,
        "cy": 25.355669559016537,
        "dx": 0.465625,
        "dy": -0.603125,
    }
    moved = aligned_geometry(built, align)
    assert moved.is_valid
    assert moved.area == pytest.approx(built.area, rel=1e-6)
