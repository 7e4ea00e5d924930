"""Two walked bands closer than a room's depth plus a hallway width are one hallway: the
floor's room walks say how deep its rooms are (``shallow_room_depth``)."""

from __future__ import annotations

import numpy as np
import pytest
from adjust_floors import landmark, walked_floor
from golden_floors import room_walk

from floored.adjust.assign import assign_landmarks, band_offsets, hallway_evidence
from floored.adjust.network import (
    NetworkParams,
    build_network,
    bundle_limit,
    shallow_room_depth,
)
from floored.io.native import parse_document
from floored.structure.lines import angle_diff_pi


def _room(data: dict, k: int, x: float, depth: float) -> None:
    """A 4 m wide room ``depth`` deep south of the hallways (its door at (x, -10)),
    walked from its door; only its depth matters here."""
    ring = np.array(
        [[x, -10.0], [x - 2, -10.0], [x - 2, -10 - depth], [x + 2, -10 - depth], [x + 2, -10.0]]
    )
    data["landmarks"].append(landmark(f"D{k}", x, -10.0, room=f"R{k}", n=20, sd=0.0))
    walk = room_walk(ring + np.array([0.0, -0.4]), seed=k)
    data["traces"].append(
        {"id": f"TR{k}", "kind": "room", "room": f"R{k}", "door": f"D{k}", "points": walk.tolist()}
    )


def _bands(offset: float, depth: float | None) -> dict:
    """A 60 m corridor walked down its middle and again by a walk placed ``offset``
    metres to its side; with ``depth``, three rooms that deep."""
    data = walked_floor([((0, 0), (60, 0))], landmarks=False)
    s = np.arange(0.0, 50.0, 0.7)
    pts = np.column_stack([s, s * 0 + offset])
    data["traces"].append({"id": "T9", "kind": "hallway", "points": pts.tolist()})
    if depth is not None:
        for k, x in enumerate((10.0, 30.0, 50.0)):
            _room(data, k, x, depth)
    return data


def _doc(data: dict):  # noqa: ANN202
    return parse_document(data)


def test_the_shallower_rooms_depth_is_read_off_the_room_walks():
    doc = _doc(_bands(4.5, 6.0))
    depth = shallow_room_depth(doc, 0.1)
    assert 3.7 < depth < 4.2  # the rooms' smaller side: 4 m wide, 6 m deep
    assert shallow_room_depth(_doc(_bands(4.5, None)), 0.1) == 0.0
    params = NetworkParams()
    assert bundle_limit(params, 2.0, 0.0) == pytest.approx(params.bundle_widths * 2.0)
    assert bundle_limit(params, 2.0, 4.0) == pytest.approx(6.0)
    assert bundle_limit(NetworkParams(bundle_widths=0.0), 2.0, 6.0) == 0.0


def test_bands_closer_than_a_room_plus_a_width_are_one_hallway():
    # 4.5 m apart: more than 1.6 widths, but no 4 x 6 m room fits between them.
    net = build_network(_doc(_bands(4.5, 6.0)))
    assert len(net.segments) == 1
    (seg,) = net.segments
    assert len(seg.bundles) == 1
    # Without room walks the widths alone decide: two hallways.
    assert len(build_network(_doc(_bands(4.5, None))).segments) == 2


def test_bands_a_room_apart_stay_two_hallways():
    # 12 m apart: a 4 x 6 m room fits between them.
    assert len(build_network(_doc(_bands(12.0, 6.0))).segments) == 2


def test_a_bundles_landmarks_take_their_side_from_the_band_that_saw_them():
    # The walk placed 4.5 m north saw posters on both walls of the corridor (y = +-1.25)
    # and placed them beside itself: at 4.5 + 1.25 and 4.5 - 1.25.
    data = _bands(4.5, 6.0)
    for k, x in enumerate((5.0, 15.0, 25.0, 35.0, 45.0)):
        data["landmarks"].append(landmark(f"N{k}", x + 1.0, 4.5 + 1.25, n=40, seed=2 * k))
        data["landmarks"].append(landmark(f"S{k}", x + 2.0, 4.5 - 1.25, n=40, seed=2 * k + 1))
    doc = _doc(data)
    net = build_network(doc)
    (seg,) = net.segments
    assert len(seg.bundles) == 1
    north = 1 if seg.offset(np.array([[30.0, 5.0]]))[0] > 0 else -1
    assigned = assign_landmarks(doc, net)
    for k in range(5):
        assert assigned[f"N{k}"] == (seg.id, north)
        assert assigned[f"S{k}"] == (seg.id, -north)
    # Their samples vote with the corridor's own walls: parallel to the walks, 2.5 m.
    (ev,) = hallway_evidence(doc, net, assigned)
    assert ev.source == "walls" and ev.width == pytest.approx(2.5, abs=0.3)
    for w in ev.walls:
        assert abs(float(angle_diff_pi(w.vote.line.phi, seg.phi))) < np.radians(1.0)
    offs = band_offsets(seg, np.array([[30.0, 5.75], [30.0, 3.25], [30.0, 1.25]]))
    assert offs[0] * north == pytest.approx(1.25, abs=0.2)
    assert offs[1] * north == pytest.approx(-1.25, abs=0.2)
    assert offs[2] * north == pytest.approx(1.25, abs=0.2)  # the corridor's own band


def _fan(degrees: float) -> dict:
    """A 60 m corridor along y = 0 walked down its middle, and a second walk from its
    start that the input turned ``degrees`` away (a bad turn into the corridor)."""
    data = walked_floor([((0, 0), (60, 0))], landmarks=False)
    s = np.arange(0.0, 55.0, 0.7)
    a = np.radians(degrees)
    pts = np.column_stack([s * np.cos(a), s * np.sin(a)])
    data["traces"].append({"id": "T9", "kind": "hallway", "points": pts.tolist()})
    return data


def _turn_deg(seg) -> float:  # noqa: ANN001
    return float(np.degrees(angle_diff_pi(seg.phi, 0.0)))


def test_a_walk_fanned_out_of_a_corridor_at_a_shallow_angle_is_its_bundle():
    net = build_network(_doc(_fan(10.0)))
    (seg,) = net.segments  # 9.6 m apart at its far end: no plain bundle
    assert len(seg.bundles) == 1
    # Its axis runs along the mean of its two walks, not along the longer one.
    assert 2.0 < _turn_deg(seg) < 6.0
    assert seg.length > 58.0


def _walk(data: dict, start: tuple[float, float], degrees: float, length: float) -> None:
    """A hallway walk from ``start`` at ``degrees``, ``length`` metres long."""
    s = np.arange(0.0, length, 0.7)
    a = np.radians(degrees)
    pts = np.asarray(start) + np.column_stack([s * np.cos(a), s * np.sin(a)])
    data["traces"].append(
        {"id": f"T{len(data['traces']) + 1}", "kind": "hallway", "points": pts.tolist()}
    )


def test_walks_crossing_a_corridor_at_a_shallow_angle_are_its_bundle():
    # A corridor along y = 0 walked twice, and a walk the input turned 14 degrees that
    # crosses it in the middle: 7 m off at either end, an X that no end shares.
    data = walked_floor([((0, 0), (60, 0))], landmarks=False)
    _walk(data, (30.0, 0.0), 0.0, 30.0)
    a = np.radians(14.0)
    _walk(data, (30.0 - 28 * np.cos(a), -28 * np.sin(a)), 14.0, 56.0)
    net = build_network(_doc(data))
    (seg,) = net.segments
    assert len(seg.bundles) == 1
    assert 0.5 < _turn_deg(seg) < 7.0  # between the walks, nearer the two along y = 0
    assert not net.junctions


def test_a_walk_leaving_the_end_of_a_bundle_joins_its_hallway():
    # The corridor (60 m along y = 0), its bundle (a walk placed 4.5 m north, 50 m), and
    # a 55 m walk the input turned 8 degrees from that bundle's east end: it meets the
    # bundle, not the corridor's own walks (4.5 m off at its nearest).
    data = _bands(4.5, 6.0)
    _walk(data, (49.6, 4.5), 172.0, 55.0)
    net = build_network(_doc(data))
    (seg,) = net.segments
    assert len(seg.bundles) == 2


def test_parallel_hallways_converging_beyond_their_ends_stay_two():
    # 13 degrees apart, but 8.7 m apart where they come nearest: two hallways.
    data = walked_floor([((0, 0), (60, 0))], landmarks=False)
    _walk(data, (0.0, 20.0), -13.0, 50.0)
    assert len(build_network(_doc(data)).segments) == 2


def test_hallways_meeting_at_a_junction_angle_are_not_a_fan():
    net = build_network(_doc(_fan(30.0)))
    assert len(net.segments) == 2
    assert all(not s.bundles for s in net.segments)


def test_landmarks_seen_from_a_turned_band_vote_turned_back_with_it():
    # The fanned walk (10 degrees) saw posters on both walls and placed them, and their
    # orientations, turned with it; the corridor's own walk saw others. Each turned with
    # its band onto the hallway's axis (the mean of the two walks), all vote for walls
    # along that axis, 2.5 m apart.
    data = _fan(10.0)
    a = np.radians(10.0)
    u, n = np.array([np.cos(a), np.sin(a)]), np.array([-np.sin(a), np.cos(a)])
    for k, st in enumerate((20.0, 30.0, 40.0, 50.0)):
        for side in (-1, 1):
            p = st * u + side * 1.25 * n
            data["landmarks"].append(landmark(f"F{k}{side}", *p, a, n=40, seed=k))
    for k, x in enumerate((5.0, 15.0)):
        for side in (-1, 1):
            data["landmarks"].append(landmark(f"C{k}{side}", x, side * 1.25, n=40, seed=9 + k))
    doc = _doc(data)
    net = build_network(doc)
    (seg,) = net.segments
    assigned = assign_landmarks(doc, net)
    assert {key for key in assigned.values()} == {(seg.id, -1), (seg.id, 1)}
    (ev,) = hallway_evidence(doc, net, assigned)
    assert ev.source == "walls" and ev.width == pytest.approx(2.5, abs=0.3)
    for w in ev.walls:
        assert abs(float(np.degrees(angle_diff_pi(w.vote.line.phi, seg.phi)))) < 1.0
