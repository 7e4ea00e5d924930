"""How sure a voted hallway width and a wall's landmarks are: a width voted from one
landmark a side is weighed against the floor's typical width, and the landmarks of one
wall, whose errors are partly shared, do not pull it as if each were independent."""

from __future__ import annotations

import numpy as np
import pytest
from adjust_floors import LOOP, walked_floor

from floored.adjust.assign import FLOOR_WIDTH_SD_M, shrunk_width, width_sd
from floored.adjust.solver import SIGMA, wall_landmark_sd
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.walls import CollinearWalls
from floored.io.native import parse_document
from floored.pipeline import optimize
from floored.registry import Registry


def test_a_width_is_as_sure_as_the_landmarks_on_both_walls():
    one = width_sd([["a"], ["b"]])
    many = width_sd([[f"a{k}" for k in range(13)], [f"b{k}" for k in range(10)]])
    assert 0.9 < one < 1.2
    assert 0.3 < many < 0.5
    # The shared bias stays: a thousand landmarks a side do not make a width exact.
    assert width_sd([list(range(1000)), list(range(1000))]) > 0.25


def test_a_weakly_voted_width_moves_most_of_the_way_to_the_floors_typical_width():
    weak, weak_sd = shrunk_width(3.93, width_sd([["a"], ["b"]]), 2.6)
    strong, strong_sd = shrunk_width(3.0, 0.2, 2.6)
    assert abs(weak - 2.6) < 0.3
    assert strong == pytest.approx(3.0 - (3.0 - 2.6) * 0.2**2 / (0.2**2 + FLOOR_WIDTH_SD_M**2))
    assert weak_sd < FLOOR_WIDTH_SD_M and strong_sd < 0.2
    assert shrunk_width(2.6, 0.5, 2.6)[0] == pytest.approx(2.6)


def test_a_wall_of_many_landmarks_pulls_at_most_as_hard_as_its_shared_bias_allows():
    n = np.array([1, 4, 13, 100, 10_000], dtype=float)
    sd = wall_landmark_sd(n)
    assert sd[0] == pytest.approx(np.hypot(SIGMA["wall_m"], SIGMA["wall_bias_m"]))
    information = n / sd**2
    assert np.all(np.diff(information) > 0)
    assert information[-1] < 1.0 / SIGMA["wall_bias_m"] ** 2


def test_a_hallway_voted_from_one_landmark_a_side_is_not_drawn_at_that_width():
    data = walked_floor(LOOP)
    # Hallway 0 (y = 0): keep one poster a side and put each 0.75 m outside its wall,
    # so its own vote says 4 m where the other three say 2.5 m.
    kept = []
    for lm in data["landmarks"]:
        if not lm["id"].startswith("L0."):
            kept.append(lm)
        elif lm["id"] in ("L0.2a", "L0.2b"):
            dy = -0.75 if lm["id"].endswith("a") else 0.75
            lm["samples"]["y"] = [y + dy for y in lm["samples"]["y"]]
            kept.append(lm)
    data["landmarks"] = kept
    doc = parse_document(data)
    reg = Registry()
    for cue in (CollinearWalls, RightAngleCorners):
        reg.add(cue, "test")
    optimize(doc, reg)
    widths = {h.id: h.width for h in doc.map.hallways if h.straight}
    bottom = min(
        (h for h in doc.map.hallways if h.straight),
        key=lambda h: max(h.axis[0][1], h.axis[1][1]),
    )
    assert len(widths) == 4
    assert bottom.width < 3.2, widths


def test_a_wide_hallway_keeps_its_width_among_narrow_ones():
    """A 5.4 m main corridor joined to 2.5 m ones: its walls' vote is a hallway's width,
    not a bad vote to replace by the floor's typical 2.5 m."""
    narrow = walked_floor([((0, 0), (60, 0)), ((0, 0), (0, 40))])
    wide = walked_floor([((0, 40), (60, 40))], half=2.7, seed=1)
    for t in wide["traces"]:
        t["id"] = "W" + t["id"]
    for lm in wide["landmarks"]:
        lm["id"] = "W" + lm["id"]
    data = {**narrow, "landmarks": narrow["landmarks"] + wide["landmarks"]}
    data["traces"] = narrow["traces"] + wide["traces"]
    data.pop("truth")
    doc = parse_document(data)
    reg = Registry()
    for cue in (CollinearWalls, RightAngleCorners):
        reg.add(cue, "test")
    optimize(doc, reg)
    widths = sorted(h.width for h in doc.map.hallways if h.straight)
    assert len(widths) == 3
    assert widths[0] == pytest.approx(2.5, abs=0.2) and widths[1] == pytest.approx(2.5, abs=0.2)
    assert widths[2] == pytest.approx(5.4, abs=0.3)


def test_a_six_metre_concourse_is_drawn_six_metres_wide():
    data = walked_floor([((0, 0), (80, 0))], half=3.1)
    data.pop("truth")
    doc = parse_document(data)
    reg = Registry()
    reg.add(CollinearWalls, "test")
    optimize(doc, reg)
    (hallway,) = [h for h in doc.map.hallways if h.straight]
    assert hallway.width == pytest.approx(6.2, abs=0.3)
