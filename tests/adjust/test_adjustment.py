"""Golden floors of the global structure adjustment: loops close, a skewed longest
hallway does not turn the floor, a walked corridor is never cut, the plan depends on
the accepted set and not on the order, and taking a constraint back restores the plan."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import shapely
from adjust_floors import LOOP, rotate_about, shear, skewed_spine, walked_floor

from floored.adjust.engine import ConstraintCommand, accepted_keys_of, network_of
from floored.builtin_cues.corners import RightAngleCorners
from floored.builtin_cues.walls import CollinearWalls
from floored.checks import check_plan
from floored.commands import History
from floored.geometry import map_hallway_area, polygon_parts
from floored.io.native import parse_document
from floored.mapping import build_uncorrected_map
from floored.pipeline import optimize, propose
from floored.registry import Registry


def registry(*cues):
    reg = Registry()
    for c in cues:
        assert reg.add(c, "test").loaded
    return reg


def axis_deg(h) -> float:
    """A straight hallway's orientation in degrees, in [-45, 135)."""
    (x0, y0), (x1, y1) = h.axis
    return (np.degrees(np.arctan2(y1 - y0, x1 - x0)) + 45) % 180 - 45


def straight(doc):
    return {h.id: h for h in doc.map.hallways if h.straight}


def test_a_squared_loop_closes_with_no_gap_at_its_junctions():
    doc = parse_document(walked_floor(LOOP, shear(0.05)))  # every corner 87 degrees
    report = optimize(doc, registry(CollinearWalls, RightAngleCorners))
    assert report.runs[1].accepted == 4 and not report.runs[1].declined
    halls = straight(doc)
    assert len(halls) == 4 and len(doc.map.corners) == 4
    for c in doc.map.corners:
        a, b = (halls[i] for i in c.hallways)
        turn = abs((axis_deg(a) - axis_deg(b)) % 180 - 90)
        assert turn < 0.05, c
        gap = shapely.Polygon(a.polygon).distance(shapely.Polygon(b.polygon))
        assert gap < 0.05, c
        # The corner is inside both hallways: the loop is joined there.
        p = shapely.Point(c.x, c.y)
        assert shapely.Polygon(a.polygon).buffer(0.05).covers(p)
        assert shapely.Polygon(b.polygon).buffer(0.05).covers(p)
    area = polygon_parts(map_hallway_area(doc.map))
    assert len(area) == 1 and len(area[0].interiors) == 1  # one walkable loop


def test_a_skewed_longest_hallway_does_not_turn_the_floor():
    spurs = [((x, 0), (x, 30)) for x in (0, 20, 40, 60)]
    long = [((0, 0), (60, 0))]
    # Only the 60 m hallway is skewed, by 3 degrees; the spurs are carried with it
    # (placed by its landmarks) but not turned.
    warp = skewed_spine(3.0, 1.3)
    doc = parse_document(walked_floor(long + spurs, warp))
    optimize(doc, registry(CollinearWalls, RightAngleCorners))
    net = network_of(doc)
    longest = max(net.segments, key=lambda s: s.length)
    assert longest.length > 55
    angles = {k: axis_deg(h) for k, h in straight(doc).items()}
    assert angles[longest.id] == pytest.approx(0.0, abs=0.3)
    for k, a in angles.items():
        if k != longest.id:
            assert a == pytest.approx(90.0, abs=0.3), k


def test_a_long_corridor_with_two_landmarks_keeps_its_whole_length():
    data = walked_floor([((0, 0), (120, 0))], rotate_about((0, 0), 1.0), landmarks=False)
    n = 60
    for k, x in enumerate((30.0, 33.0)):
        data["landmarks"].append(
            {
                "id": f"D{k}",
                "kind": "door",
                "samples": {
                    "x": [x] * n,
                    "y": list(np.linspace(1.1, 1.4, n)),
                    "phi": [0.0] * n,
                    "wl": [1.0] * n,
                    "wr": [1.0] * n,
                    "weight": [1.0] * n,
                },
            }
        )
    doc = parse_document(data)
    before = check_plan(doc, build_uncorrected_map(doc))
    optimize(doc, registry(CollinearWalls, RightAngleCorners))
    area = map_hallway_area(doc.map)
    xmin, _, xmax, _ = area.bounds
    assert xmax - xmin > 119.0
    after = check_plan(doc, doc.map)
    assert after.trace_coverage >= before.trace_coverage - 1e-9
    assert after.hallway_components == 1


def _proposals(doc, cue):
    return {p.key: p for p in propose(doc, cue).proposals}


def _u_floor():
    u = [((0, 0), (40, 0)), ((40, 0), (40, 30)), ((40, 30), (0, 30)), ((0, 30), (0, 12))]
    return parse_document(walked_floor(u, shear(0.04)))


def _plan_arrays(doc):
    lms = np.array([(e.x, e.y, e.phi) for e in sorted(doc.map.landmarks, key=lambda e: e.id)])
    halls = [h.polygon for h in sorted(doc.map.hallways, key=lambda h: h.id)]
    return lms, halls


def test_three_corners_in_any_order_give_the_same_plan_within_a_millimetre():
    plans = []
    base = _u_floor()
    walls = list(_proposals(base, CollinearWalls).values())
    corners = list(_proposals(base, RightAngleCorners).values())
    assert len(corners) == 3
    for order in itertools.permutations(range(3)):
        doc = _u_floor()
        history = History(doc)
        history.push(ConstraintCommand("walls", [k for p in walls for k in p.fix().constraints]))
        for i in order:
            history.push(corners[i].fix())
        plans.append(_plan_arrays(doc))
    ref_lms, ref_halls = plans[0]
    for lms, halls in plans[1:]:
        assert np.abs(lms[:, :2] - ref_lms[:, :2]).max() < 1e-3
        assert len(halls) == len(ref_halls)
        for a, b in zip(halls, ref_halls, strict=True):
            assert a.shape == b.shape and np.abs(a - b).max() < 1e-3


def test_rejecting_an_accepted_corner_restores_the_earlier_plan_exactly():
    doc = _u_floor()
    history = History(doc)
    walls = list(_proposals(doc, CollinearWalls).values())
    history.push(ConstraintCommand("walls", [k for p in walls for k in p.fix().constraints]))
    before = _plan_arrays(doc)
    corner = next(iter(_proposals(doc, RightAngleCorners).values()))
    command = corner.fix()
    history.push(command)
    assert corner.key in accepted_keys_of(doc)
    assert not np.array_equal(_plan_arrays(doc)[0], before[0])
    # Taken back by a new step (a reject): solved again without it, bit for bit.
    history.push(ConstraintCommand("take back", command.constraints, remove=True))
    assert corner.key not in accepted_keys_of(doc)
    lms, halls = _plan_arrays(doc)
    assert np.array_equal(lms, before[0])
    assert all(np.array_equal(a, b) for a, b in zip(halls, before[1], strict=True))
    # And undo of the accept (after undoing the take-back) restores it exactly too.
    history.undo()
    history.undo()
    lms, _ = _plan_arrays(doc)
    assert np.array_equal(lms, before[0])


def test_a_corner_waits_for_its_hallways():
    doc = _u_floor()
    corner = next(iter(_proposals(doc, RightAngleCorners).values()))
    command = corner.fix()
    History(doc).push(command)
    assert command.solved is not None and corner.key in command.solved.solution.ignored


def test_the_bundled_lab_is_not_made_worse_on_its_own_checks(sample_document):
    doc = sample_document
    before = check_plan(doc, build_uncorrected_map(doc))
    report = optimize(doc, Registry.discover())
    after = check_plan(doc, doc.map)
    assert report.ok
    assert after.worse_than(before) is None
    assert after.room_overlaps == 0 and after.rooms_into_hallways == 0
    assert doc.map.source == "optimized"


def test_the_floors_shift_is_robust_to_points_moved_far():
    from floored.adjust.anchor import robust_shift

    rng = np.random.default_rng(0)
    p = rng.uniform(0, 50, (40, 2))
    q = p + [0.4, -0.2] + rng.normal(0, 0.05, p.shape)
    q[:8] += [5.0, 3.0]  # walks that the input placed far from the others
    shift = robust_shift(p, q)
    # Huber bounds each far point's pull to 1 m of weight: 8 of 40 pull 0.25 m at
    # most, where the plain mean is dragged 1.2 m.
    assert np.hypot(*(shift - [0.4, -0.2])) < 0.3
    assert np.hypot(*(np.mean(q - p, axis=0) - [0.4, -0.2])) > 1.0
