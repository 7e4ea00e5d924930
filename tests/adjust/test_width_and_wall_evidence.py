"""How sure a voted hallway width and a wall's landmarks are: a width voted from one
landmark a side is weighed against the floor's typical width, and the landmarks of one
wall, whose errors are partly shared, do not pull it as if each were independent."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from adjust_floors import LOOP, walked_floor

from floored.adjust.assign import FLOOR_WIDTH_SD_M, shrunk_width, width_sd
from floored.adjust.solver import SIGMA, wall_landmark_sd
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.walls import CollinearWalls, WallOptions
from floored.cues import Feedback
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


def _arched(height: float, length: float) -> Callable[[np.ndarray], np.ndarray]:
    """y += a parabola rising ``height`` at the middle of x in [0, ``length``]: a long
    hallway whose walks drifted in heading, as the input bends one."""

    def warp(p: np.ndarray) -> np.ndarray:
        p = np.asarray(p, dtype=float).reshape(-1, 2)
        t = p[:, 0] / length
        return p + np.column_stack([np.zeros(len(p)), 4.0 * height * t * (1.0 - t)])

    return warp


def test_a_bent_hallways_width_is_voted_from_its_walks_not_from_a_straight_line():
    """A 150 m corridor the input arched 4 m, walked both ways, with its left wall's
    landmarks in the middle third and its right wall's in the outer thirds (grid seed
    2's S5 arched 5 m: its walls were voted 6.1 m apart, the truth 2.5 m): measured
    from one straight axis its walls are too far apart; from its walks, 2.5 m. The solve
    straightens it, and its landmarks land on both walls of a 2.5 m corridor (the floor
    as a whole may shift: the gauge keeps the arch's mean place)."""
    length = 150.0
    data = walked_floor([((0, 0), (length, 0))], _arched(4.0, length), spacing=5.0)
    back = walked_floor([((0, 0), (length, 0))], _arched(4.0, length), landmarks=False, seed=1)
    back["traces"][0]["points"] = back["traces"][0]["points"][::-1]
    data["traces"].append({**back["traces"][0], "id": "back"})
    truth = {t["id"]: t for t in data["truth"]["landmarks"]}
    data["landmarks"] = [
        lm
        for lm in data["landmarks"]
        if (length / 3 < truth[lm["id"]]["x"] < 2 * length / 3) == lm["id"].endswith("b")
    ]
    doc = parse_document(data)
    (said,) = [
        p for p in CollinearWalls().run(doc, WallOptions(), Feedback()) if p.kind == "hallway"
    ]
    assert said.evidence["walks_bow_m"] == pytest.approx(4.0, abs=0.4)
    assert said.evidence["width_m"] == pytest.approx(2.5, abs=0.15)  # 3.3 from one axis
    assert f"its walks bow {said.evidence['walks_bow_m']:.1f} m across, and are" in said.message
    reg = Registry()
    reg.add(CollinearWalls, "test")
    optimize(doc, reg)
    (hallway,) = [h for h in doc.map.hallways if h.straight]
    assert hallway.width == pytest.approx(2.5, abs=0.15)
    err = np.array([(e.x - truth[e.id]["x"], e.y - truth[e.id]["y"]) for e in doc.map.landmarks])
    shape = np.hypot(*(err - err.mean(axis=0)).T)
    assert len(err) == 29 and np.percentile(shape, 90) < 0.25


def test_a_straight_walked_hallway_says_nothing_of_a_bow():
    doc = parse_document(walked_floor([((0, 0), (150.0, 0))], spacing=5.0))
    (said,) = [
        p for p in CollinearWalls().run(doc, WallOptions(), Feedback()) if p.kind == "hallway"
    ]
    assert said.evidence["walks_bow_m"] == 0.0
    assert "bow" not in said.message
