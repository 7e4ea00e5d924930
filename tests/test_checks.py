"""Checks without a truth: planted problems in small plans built in code are found."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Point

import floored.checks as checks_module
from floored.checks import Checks, Problem, check_plan, compare_table
from floored.io.native import load_document
from floored.mapping import build_uncorrected_map
from floored.model import (
    Document,
    FloorMap,
    Hallway,
    Landmark,
    LandmarkEstimate,
    Room,
    Samples,
    Trace,
)

ROOT = Path(__file__).resolve().parent.parent


def rect(x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def landmark(lid: str, x: np.ndarray, y: np.ndarray, weight: np.ndarray | None = None) -> Landmark:
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n = len(x)
    w = np.ones(n) if weight is None else np.asarray(weight, dtype=float)
    samples = Samples.create(x, y, np.zeros(n), np.ones(n), np.ones(n), w)
    return Landmark(id=lid, kind="door", samples=samples)


def hallway_trace(tid: str, points: list[tuple[float, float]]) -> Trace:
    return Trace(id=tid, kind="hallway", points=np.asarray(points, dtype=float))


def corridor_plan(rooms: list[Room], estimates: list[LandmarkEstimate]) -> FloorMap:
    """One 20 x 2.4 m hallway along y = 0..2.4, rooms above it."""
    return FloorMap(
        hallways=[Hallway(id="H1", polygon=rect(0, 0, 20, 2.4))],
        rooms=rooms,
        landmarks=estimates,
    )


def codes(checks: Checks, code: str) -> list[Problem]:
    return [p for p in checks.problems if p.code == code]


def test_a_clean_plan_has_no_problems():
    rooms = [
        Room(id="R1", polygon=rect(2, 2.4, 6, 6), door="D1"),
        Room(id="R2", polygon=rect(6, 2.4, 10, 6), door="D2"),  # shares a wall with R1
    ]
    est = [LandmarkEstimate("D1", 4, 2.4, 0), LandmarkEstimate("D2", 8, 2.4, 0)]
    doc = Document(traces=[hallway_trace("T1", [(x, 1.2) for x in range(21)])])
    checks = check_plan(doc, corridor_plan(rooms, est))
    assert checks.problems == []
    assert (checks.room_overlaps, checks.rooms_into_hallways) == (0, 0)
    assert (checks.hallway_components, checks.unreachable_rooms) == (1, 0)
    assert checks.trace_coverage == 1.0


def test_a_planted_room_overlap_is_found_and_touching_rooms_are_not():
    rooms = [
        Room(id="R1", polygon=rect(2, 2.4, 6, 6), door="D1"),
        Room(id="R2", polygon=rect(5, 2.4, 9, 6), door="D2"),  # 1 x 3.6 m into R1
        Room(id="R3", polygon=rect(9, 2.4, 12, 6), door="D3"),  # touches R2 only
    ]
    est = [
        LandmarkEstimate("D1", 3, 2.4, 0),
        LandmarkEstimate("D2", 7, 2.4, 0),
        LandmarkEstimate("D3", 10, 2.4, 0),
    ]
    checks = check_plan(Document(), corridor_plan(rooms, est))
    assert checks.room_overlaps == 1
    (problem,) = codes(checks, "room-overlap")
    assert problem.objects == ("R1", "R2") and problem.severity == "error"
    assert problem.geometry.area == pytest.approx(3.6)
    assert problem.message == "Rooms R1 and R2 overlap by 3.6 m²"


def test_a_small_overlap_is_drawing_noise():
    rooms = [
        Room(id="R1", polygon=rect(2, 2.4, 6, 6), door="D1"),
        Room(id="R2", polygon=rect(5.9, 2.4, 9, 6), door="D2"),  # 0.36 m²
    ]
    est = [LandmarkEstimate("D1", 3, 2.4, 0), LandmarkEstimate("D2", 7, 2.4, 0)]
    assert check_plan(Document(), corridor_plan(rooms, est)).room_overlaps == 0


def test_a_room_pushing_into_the_hallway_is_found():
    rooms = [
        Room(id="R1", polygon=rect(2, 1.4, 6, 6), door="D1"),  # 4 x 1 m inside H1
        Room(id="R2", polygon=rect(8, 2.2, 12, 6), door="D2"),  # 0.8 m², under the limit
    ]
    est = [LandmarkEstimate("D1", 4, 2.4, 0), LandmarkEstimate("D2", 10, 2.4, 0)]
    checks = check_plan(Document(), corridor_plan(rooms, est))
    assert checks.rooms_into_hallways == 1
    (problem,) = codes(checks, "room-in-hallway")
    assert problem.objects == ("R1",)
    assert problem.geometry.area == pytest.approx(4.0)
    assert "R1" in problem.message and "4.0 m²" in problem.message


@pytest.mark.parametrize(("gap", "parts"), [(0.5, 2), (0.0, 1)])
def test_a_cut_junction_makes_two_hallway_parts(gap, parts):
    plan = FloorMap(
        hallways=[
            Hallway(id="H1", polygon=rect(0, 0, 20, 2.4)),
            Hallway(id="H2", polygon=rect(20 + gap, -5, 22.4 + gap, 10)),
        ]
    )
    checks = check_plan(Document(), plan)
    assert checks.hallway_components == parts
    found = codes(checks, "hallway-disconnected")
    assert len(found) == parts - 1
    if found:
        # H1 (48 m²) is the main area, so H2 (36 m²) is the part cut off from it.
        assert found[0].objects == ("H2",)
        assert found[0].geometry.area == pytest.approx(36, rel=0.06)


def test_a_cut_off_part_names_every_hallway_in_it():
    plan = FloorMap(
        hallways=[
            Hallway(id="H1", polygon=rect(0, 0, 30, 2.4)),
            Hallway(id="H2", polygon=rect(0, 10, 10, 12.4)),
            Hallway(id="H3", polygon=rect(10, 8, 12.4, 20)),  # overlaps H2
            Hallway(id="H4", polygon=rect(30.04, 0, 32, 2.4)),  # 4 cm from H1: joined
        ]
    )
    checks = check_plan(Document(), plan)
    assert checks.hallway_components == 2
    (problem,) = codes(checks, "hallway-disconnected")
    assert problem.objects == ("H2", "H3")
    assert problem.message.startswith("Hallways H2 and H3 (")


@pytest.mark.parametrize("seed", range(6))
def test_components_are_scipys_connected_components(seed):
    """The checks' own connected components, numbered as scipy numbers them, on random
    graphs: chains (many rounds of propagation), self-loops, isolated nodes, no edges."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    from floored.checks import components

    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 300))
    m = int(rng.integers(0, 2 * n))
    i, j = rng.integers(0, n, m), rng.integers(0, n, m)
    if seed % 2:  # a long chain through a random order of the nodes, plus the rest
        order = rng.permutation(n)
        i, j = np.concatenate([i, order[:-1]]), np.concatenate([j, order[1:]])
    i, j = np.concatenate([i, np.arange(n)]), np.concatenate([j, np.arange(n)])  # as STRtree
    expected = connected_components(coo_matrix((np.ones(len(i)), (i, j)), shape=(n, n)))
    count, label = components(n, i, j)
    assert count == expected[0]
    assert label.tolist() == expected[1].tolist()
    none = np.array([], dtype=int)
    assert components(4, none, none)[1].tolist() == [0, 1, 2, 3]


def test_importing_the_checks_imports_no_scipy():
    code = "import sys, floored.checks; assert not [m for m in sys.modules if 'scipy' in m]"
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0


def test_no_hallways_is_zero_parts():
    checks = check_plan(Document(), FloorMap())
    assert checks.hallway_components == 0
    assert checks.trace_coverage == 1.0 and checks.problems == []


def test_a_room_whose_door_is_far_from_the_hallway_is_unreachable():
    rooms = [
        Room(id="R1", polygon=rect(2, 5, 6, 9), door="D1"),  # 2.6 m above the hallway
        Room(id="R2", polygon=rect(8, 2.4, 12, 6), door="D2"),
        Room(id="R3", polygon=rect(13, 2.4, 16, 6), door=None),
        Room(id="R4", polygon=rect(16, 2.4, 19, 6), door="D9"),  # no estimate
    ]
    est = [LandmarkEstimate("D1", 4, 5, 0), LandmarkEstimate("D2", 10, 2.5, 0)]
    checks = check_plan(Document(), corridor_plan(rooms, est))
    assert checks.unreachable_rooms == 3
    found = {p.objects[0]: p for p in codes(checks, "room-unreachable")}
    assert set(found) == {"R1", "R3", "R4"}
    assert found["R1"].objects == ("R1", "D1")
    assert found["R1"].geometry.coords[0] == (4, 5)
    assert "2.6 m from the hallways" in found["R1"].message
    assert "no door" in found["R3"].message
    assert "D9" in found["R4"].message


def test_a_door_far_from_its_own_room_is_unreachable():
    rooms = [Room(id="R1", polygon=rect(2, 2.4, 6, 6), door="D1")]
    est = [LandmarkEstimate("D1", 10, 2.4, 0)]  # on the hallway, 4 m from the room
    checks = check_plan(Document(), corridor_plan(rooms, est))
    assert checks.unreachable_rooms == 1
    assert "4.0 m from the room" in codes(checks, "room-unreachable")[0].message


def test_trace_coverage_counts_points_inside_the_hallways():
    inside = [(x, 1.2) for x in range(1, 11)]
    outside = [(x, 10.0) for x in range(1, 11)]
    doc = Document(
        traces=[
            hallway_trace("T1", inside + outside),
            # Room traces are not hallway evidence.
            Trace(id="T2", kind="room", points=np.array(outside, dtype=float)),
        ]
    )
    checks = check_plan(doc, corridor_plan([], []))
    assert checks.trace_coverage == pytest.approx(0.5)
    (problem,) = codes(checks, "trace-uncovered")
    assert problem.severity == "warning"
    assert len(problem.geometry.geoms) == 10
    assert "T1" in problem.message


@pytest.mark.parametrize("near_test_max", [5000, 0])  # distance tests, or the grown area
def test_trace_coverage_has_a_tolerance_and_respects_holes(monkeypatch, near_test_max):
    monkeypatch.setattr(checks_module, "NEAR_TEST_MAX", near_test_max)
    ring = rect(0, 0, 10, 10)
    plan = FloorMap(hallways=[Hallway(id="H1", polygon=ring, holes=[rect(3, 3, 7, 7)])])
    points = [(10.03, 5.0), (5.0, 5.0), (10.2, 5.0), (1.0, 1.0)]
    doc = Document(traces=[hallway_trace("T1", points)])
    # The edge point 3 cm out counts; the hole's middle and 20 cm out do not.
    assert check_plan(doc, plan).trace_coverage == pytest.approx(0.5)


def test_landmark_moves_are_measured_in_sample_spreads():
    # Four equal samples at distance 1 from (5, 5): mean (5, 5), RMS spread 1 m.
    lm1 = landmark("L1", [4, 6, 5, 5], [5, 5, 4, 6])
    # A tight cloud: spread 0, floored at 0.1 m.
    lm2 = landmark("L2", [0, 0, 0], [0, 0, 0])
    # Weighted mean: weights 3 and 1 at x = 0 and 4 -> mean 1; spread sqrt(0.75*1+0.25*9) = sqrt(3).
    lm3 = landmark("L3", [0, 4], [20, 20], weight=[3, 1])
    doc = Document(landmarks=[lm1, lm2, lm3, landmark("L4", [1], [1])])
    est = [
        LandmarkEstimate("L1", 8, 5, 0),  # 3 m = 3 spreads
        LandmarkEstimate("L2", 0.4, 0, 0),  # 0.4 m = 4 spreads
        LandmarkEstimate("L3", 1 + 2 * np.sqrt(3), 20, 0),  # 2 spreads
    ]  # L4 has no estimate: skipped
    checks = check_plan(doc, FloorMap(landmarks=est))
    moves = np.array([3.0, 4.0, 2.0])
    assert checks.landmark_move_max == pytest.approx(4.0)
    assert checks.landmark_move_p90 == pytest.approx(np.percentile(moves, 90))
    assert codes(checks, "landmark-moved") == []

    est[1] = LandmarkEstimate("L2", 0.9, 1.2, 0)  # 1.5 m = 15 spreads
    checks = check_plan(doc, FloorMap(landmarks=est))
    (problem,) = codes(checks, "landmark-moved")
    assert problem.objects == ("L2",) and problem.severity == "warning"
    assert problem.geometry.length == pytest.approx(1.5)
    assert "15.0 times" in problem.message


def test_checks_never_read_the_truth():
    class Forbidden:
        def __getattr__(self, name: str) -> None:
            raise AssertionError(f"checks read truth.{name}")

    doc = Document(truth=Forbidden())  # type: ignore[arg-type]
    check_plan(doc, corridor_plan([], []))


def base_checks(**changes: object) -> Checks:
    checks = Checks(
        trace_coverage=0.97,
        landmark_move_p90=1.5,
        landmark_move_max=2.0,
        room_overlaps=1,
        rooms_into_hallways=0,
        hallway_components=1,
        unreachable_rooms=0,
        problems=[],
    )
    return dataclasses.replace(checks, **changes)


def test_worse_than_is_none_for_equal_or_slightly_changed_checks():
    before = base_checks()
    assert base_checks().worse_than(before) is None
    assert base_checks(trace_coverage=0.955, landmark_move_p90=2.9).worse_than(before) is None
    assert base_checks(room_overlaps=0).worse_than(before) is None  # better is not worse


@pytest.mark.parametrize(
    ("changes", "words"),
    [
        ({"trace_coverage": 0.9}, "hallway trace coverage fell from 97.0% to 90.0%"),
        ({"room_overlaps": 2}, "overlapping room pairs rose from 1 to 2"),
        ({"rooms_into_hallways": 1}, "rooms into hallways"),
        ({"hallway_components": 2}, "hallway parts rose from 1 to 2"),
        ({"unreachable_rooms": 3}, "unreachable rooms rose from 0 to 3"),
        ({"rooms_left_out": 1}, "rooms walked but not drawn rose from 0 to 1"),
    ],
)
def test_worse_than_names_the_check_that_got_worse(changes, words):
    sentence = base_checks(**changes).worse_than(base_checks())
    assert sentence is not None and words in sentence and sentence.endswith(".")


def test_landmark_moves_are_reported_but_never_make_a_plan_worse():
    before = base_checks(landmark_move_p90=1.0)
    assert base_checks(landmark_move_p90=50.0).worse_than(before) is None
    rows = dict(base_checks(landmark_move_p90=50.0).table_rows())
    assert rows["landmark moves p90 (spreads)"] == "50.00"


def test_table_rows_and_compare_table():
    before, after = base_checks(), base_checks(trace_coverage=0.5, unreachable_rooms=2)
    rows = dict(before.table_rows())
    assert rows["hallway traces covered"] == "97.0%"
    assert rows["landmark moves p90 (spreads)"] == "1.50"
    assert rows["overlapping room pairs"] == "1"
    table = compare_table(before, after).splitlines()
    assert table[0].split() == ["check", "before", "after"]
    assert len(table) == 1 + len(rows)
    assert table[1].split()[-2:] == ["97.0%", "50.0%"]
    assert any(line.split()[-2:] == ["0", "2"] and "unreachable" in line for line in table)


def test_the_bundled_lab_fits_its_own_traces():
    doc = load_document(ROOT / "resources" / "lab.floored.json")
    plan = build_uncorrected_map(doc)
    checks = check_plan(doc, plan)
    assert checks.trace_coverage > 0.9
    assert checks.hallway_components >= 1
    assert all(isinstance(p, Problem) and p.message for p in checks.problems)
    assert checks.worse_than(checks) is None


def test_a_room_the_plan_left_out_is_counted_and_framed_at_its_door(monkeypatch):
    """The plan's builder records the walked rooms it could not place without overlap
    (``rooms_left_out`` in the plan's extra, with why); the checks count those that are
    still not drawn, and a room a person deleted is not one of them."""
    import floored.adjust.plan as plan_module
    from floored.pipeline import optimize
    from floored.registry import Registry
    from floored.structure.room_set import ArrangedRooms, RoomIssue

    real = plan_module._arranged_rooms
    gone: list[str] = []

    def leaving_one_out(*args):  # noqa: ANN002, ANN202 - the builder's arrangement
        arranged, moved = real(*args)
        room = next(r for r in arranged.rooms if r.door is not None)
        gone[:] = [room.id]
        issue = RoomIssue(room.id, f"{room.id} would overlap its neighbour; left out")
        rooms = [r for r in arranged.rooms if r.id != room.id]
        return ArrangedRooms(rooms, [*arranged.issues, issue], arranged.shared_walls), moved

    monkeypatch.setattr(plan_module, "_arranged_rooms", leaving_one_out)
    doc = load_document(ROOT / "resources" / "lab.floored.json")
    optimize(doc, Registry.discover())
    (rid,) = gone
    assert doc.map.extra["rooms_left_out"] == {rid: f"{rid} would overlap its neighbour; left out"}
    checks = check_plan(doc, doc.map)
    assert checks.rooms_left_out == 1
    (problem,) = codes(checks, "room-left-out")
    walk = next(t for t in doc.traces if t.kind == "room" and t.room == rid)
    assert problem.objects == (rid, walk.door)
    assert "left out" in problem.message
    door = next(e for e in doc.map.landmarks if e.id == walk.door)
    assert problem.geometry.contains(Point(door.x, door.y))
    fewer = dataclasses.replace(checks, rooms_left_out=0)
    assert "rooms walked but not drawn rose from 0 to 1" in checks.worse_than(fewer)
    # A room deleted by hand is not left out; one drawn again no longer is.
    plan = build_uncorrected_map(doc)
    plan.rooms = [r for r in plan.rooms if r.id != rid]
    assert check_plan(doc, plan).rooms_left_out == 0
    doc.map.rooms.append(next(r for r in build_uncorrected_map(doc).rooms if r.id == rid))
    assert check_plan(doc, doc.map).rooms_left_out == 0


def test_rooms_left_out_count_against_room_proposals_only():
    """Walls and corners are judged on the hallways (rooms drawn as walked follow their
    doors into overlaps until the room proposals place them); a room proposal that
    leaves a walked room out is worse."""
    from floored.pipeline import _judged

    before, after = base_checks(), base_checks(rooms_left_out=2)
    assert _judged(after, before, rooms=False) is None
    assert "rooms walked but not drawn rose from 0 to 2" in _judged(after, before, rooms=True)
