"""Hallways from walks and the walls along them: runs merged into one hallway, lone walls
(one side of a hallway, or along no walk at all) and hallways of traces alone."""

from __future__ import annotations

import numpy as np
import pytest
from adjust_floors import walked_floor

from floored.adjust.assign import (
    MAX_WIDTH_M,
    MIN_WIDTH_M,
    WIDTH_SD_TYPICAL_M,
    WIDTH_SD_WALL_M,
    assign_landmarks,
    free_walls,
    hallway_evidence,
)
from floored.adjust.network import NetworkParams, Segment, _merge_duplicates, build_network
from floored.builtin_cues.walls import HALLWAY_CONFIDENCE, CollinearWalls, WallOptions
from floored.cues import Feedback
from floored.io.native import parse_document
from floored.model import Document


def _walk(data: dict, tid: str, x0: float, x1: float, y: float) -> None:
    """Add a hallway walk along y from x0 to x1 (0.7 m steps)."""
    s = np.arange(x0, x1, 0.7)
    pts = np.column_stack([s, np.full(len(s), y)])
    data["traces"].append({"id": tid, "kind": "hallway", "points": pts.tolist()})


def _without(data: dict, suffix: str) -> dict:
    """The document without the landmarks whose id ends in ``suffix`` (``a``: the
    right-hand walls of walked_floor's hallways, ``b``: the left-hand ones)."""
    data["landmarks"] = [lm for lm in data["landmarks"] if not lm["id"].endswith(suffix)]
    truth = data["truth"]
    truth["landmarks"] = [lm for lm in truth["landmarks"] if not lm["id"].endswith(suffix)]
    return data


def _evidence(doc: Document):
    net = build_network(doc)
    assigned = assign_landmarks(doc, net)
    return net, assigned, hallway_evidence(doc, net, assigned)


# -- merging


def test_walks_of_one_hallway_placed_a_little_apart_merge_into_one_segment():
    data = walked_floor([((0, 0), (60, 0))], landmarks=False)
    _walk(data, "T9", 5.0, 55.0, 1.0)  # within merge_offset_m of the first walk
    net = build_network(parse_document(data))
    (seg,) = net.segments
    assert sorted(r[0] for r in seg.runs) == [0, 1], "both walks are runs of the one hallway"
    assert seg.bundles == []  # close enough to be the same walk, not a bundle beside it
    assert abs(np.degrees(seg.phi) % 180 - 0) < 1 or abs(np.degrees(seg.phi) - 180) < 1
    assert seg.length == pytest.approx(60.0, abs=1.0)


def test_walks_along_one_line_merge_across_a_short_gap_but_not_a_long_one():
    gap = NetworkParams().merge_gap_m
    data = walked_floor([((0, 0), (30, 0))], landmarks=False)
    _walk(data, "T9", 30.0 + gap - 1.0, 60.0, 0.0)
    assert len(build_network(parse_document(data)).segments) == 1
    data["traces"].pop()
    _walk(data, "T9", 30.0 + gap + 3.0, 60.0, 0.0)
    assert len(build_network(parse_document(data)).segments) == 2


def _segment(sid: str, x0: float, x1: float, y: float, run: int) -> Segment:
    s = np.arange(x0, x1 + 1e-9, 0.5)
    return Segment.of(np.column_stack([s, np.full(len(s), y)]), [(run, 0, len(s) - 1)], sid)


def test_duplicate_segments_merge_until_none_is_left_each_merge_fitted_again():
    params = NetworkParams()
    # A and C are too far apart along the line to merge; B joins A, and A + B then
    # reaches C: merging goes on until no pair is left.
    a = _segment("A", 0.0, 20.0, 0.0, 0)
    b = _segment("B", 22.0, 40.0, 0.5, 1)
    c = _segment("C", 44.0, 60.0, 0.0, 2)
    far = _segment("D", 0.0, 60.0, 15.0, 3)
    assert a.overlap_of(c) < -params.merge_gap_m
    merged = _merge_duplicates([a, far, c, b], params)
    assert [s.id for s in merged] == ["A", "D"]
    one = merged[0]
    assert sorted(r[0] for r in one.runs) == [0, 1, 2]
    assert sorted(one.ends()[:, 0]) == pytest.approx([0.0, 60.0], abs=0.1)  # refitted
    assert len(one.points) == len(a.points) + len(b.points) + len(c.points)


# -- lone walls


def test_a_wall_on_one_side_only_gives_the_width_from_the_walked_centreline():
    doc = parse_document(_without(walked_floor([((0, 0), (60, 0))], half=1.5), "b"))
    net, assigned, (ev,) = _evidence(doc)
    assert set(side for _, side in assigned.values()) == {-1}
    assert ev.source == "wall+traces"
    (wall,) = ev.walls
    assert wall.side == -1 and len(wall.landmarks) == len(doc.landmarks)
    assert ev.width == pytest.approx(3.0, abs=0.3)  # twice the wall's 1.5 m from the walk
    assert ev.width_sd == WIDTH_SD_WALL_M


def test_landmarks_along_no_walk_make_free_walls_and_a_single_one_makes_none():
    data = walked_floor([((0, 0), (60, 0))], landmarks=False)
    rng = np.random.default_rng(3)
    n = 40
    spots = [(10.0, 30.0), (20.0, 30.2), (32.0, 29.9), (40.0, 60.0)]  # three on y = 30
    for k, (x, y) in enumerate(spots):
        data["landmarks"].append(
            {
                "id": f"F{k}",
                "kind": "poster",
                "samples": {
                    "x": (x + rng.normal(0, 0.1, n)).tolist(),
                    "y": (y + rng.normal(0, 0.1, n)).tolist(),
                    "phi": rng.normal(0, np.radians(1.0), n).tolist(),
                    "wl": [2.0] * n,
                    "wr": [2.0] * n,
                    "weight": [1.0] * n,
                },
            }
        )
    doc = parse_document(data)
    net, assigned, _ = _evidence(doc)
    assert assigned == {}, "no walk passes them"
    (wall,) = free_walls(doc, assigned)
    assert wall.landmarks == ["F0", "F1", "F2"] and wall.segment is None
    assert wall.vote.line.project(np.array([[25.0, 0.0]]))[0] == pytest.approx(
        [25.0, 30.0], abs=0.3
    )
    proposals = CollinearWalls().run(doc, WallOptions(), Feedback())
    walls = [p for p in proposals if p.code == "wall"]
    assert [p.objects for p in walls] == [("F0", "F1", "F2")]
    (x0, _), (x1, _) = np.asarray(walls[0].geometry.coords)
    assert min(x0, x1) < 10.0 and max(x0, x1) > 32.0, "drawn past its outermost landmarks"


# -- hallways of traces alone


def test_a_hallway_of_traces_alone_takes_the_width_voted_on_the_other_hallways():
    # The second hallway has no landmarks: it is walked, and nothing else.
    data = walked_floor([((0, 0), (60, 0)), ((0, 20), (60, 20))], half=1.5)
    data["landmarks"] = [lm for lm in data["landmarks"] if lm["id"].startswith("L0.")]
    data["truth"]["landmarks"] = [
        lm for lm in data["truth"]["landmarks"] if lm["id"].startswith("L0.")
    ]
    doc = parse_document(data)
    net, _, evidence = _evidence(doc)
    by_source = {e.source: e for e in evidence}
    assert set(by_source) == {"walls", "traces"}
    walled, walked = by_source["walls"], by_source["traces"]
    assert walled.width == pytest.approx(3.0, abs=0.3)
    assert walked.walls == []
    assert walked.width == walled.width and walked.width_sd == WIDTH_SD_TYPICAL_M
    proposals = CollinearWalls().run(doc, WallOptions(), Feedback())
    hallway = next(p for p in proposals if p.objects == (walked.segment.id,))
    assert hallway.evidence["source"] == "traces"
    assert hallway.confidence == pytest.approx(HALLWAY_CONFIDENCE["traces"])


def test_with_no_walls_anywhere_a_hallway_of_traces_gets_the_floors_walked_width():
    doc = parse_document(walked_floor([((0, 0), (60, 0))], landmarks=False))
    net, _, (ev,) = _evidence(doc)
    assert ev.source == "traces"
    assert ev.width == pytest.approx(float(np.clip(net.width, MIN_WIDTH_M, MAX_WIDTH_M)))
