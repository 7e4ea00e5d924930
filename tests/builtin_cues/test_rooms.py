"""Golden cases for cue 3: shapes are classified as the paper says and placed at doors."""

from __future__ import annotations

import numpy as np
import pytest
from golden_floors import room_walk
from shapely.geometry import Polygon

from floored.builtin_cues.rooms import RoomShapes
from floored.io.native import parse_document
from floored.pipeline import propose
from floored.structure.shapes import fit_room_shape


def test_a_circular_walk_is_a_circle():
    a = np.linspace(0, 2 * np.pi, 90, endpoint=False)
    walk = np.column_stack([6 + 4 * np.cos(a), 3 + 4 * np.sin(a)])
    fit = fit_room_shape(walk + np.random.default_rng(1).normal(0, 0.05, walk.shape))
    assert fit.shape == "circle"
    assert fit.radius == pytest.approx(4.0, abs=0.15)
    assert fit.center == pytest.approx((6.0, 3.0), abs=0.1)
    assert len(fit.ring) >= 64


def test_a_rectangular_walk_is_a_rectangle():
    fit = fit_room_shape(room_walk(np.array([[0, 0], [8, 0], [8, 5], [0, 5]], float)))
    assert fit.shape == "rectangle" and fit.r_rec > 0.9
    assert Polygon(fit.ring).area == pytest.approx(40, rel=0.05)


def test_an_l_shaped_room_stays_a_polygon_with_6_corners():
    # 10 x 10 with a 6 x 6 bite: r_rec = 64 / 100, floor(4 / 0.64) = 6 turning points.
    ring = np.array([[0, 0], [10, 0], [10, 4], [4, 4], [4, 10], [0, 10]], float)
    fit = fit_room_shape(room_walk(ring, seed=3))
    assert fit.shape == "polygon"
    assert len(fit.ring) == 6
    for corner in ring:  # every true corner has a fitted corner within 0.3 m
        assert np.min(np.hypot(*(fit.ring - corner).T)) < 0.3


def test_furniture_detours_do_not_become_corners():
    ring = np.array([[0, 0], [10, 0], [10, 4], [4, 4], [4, 10], [0, 10]], float)
    walk = room_walk(ring, step=0.25, seed=4)
    # A 0.8 m detour round a desk along the bottom wall.
    desk = (walk[:, 1] < 0.3) & (walk[:, 0] > 5) & (walk[:, 0] < 7)
    walk[desk, 1] += 0.8
    fit = fit_room_shape(walk)
    assert len(fit.ring) == 6
    for corner in ring:
        assert np.min(np.hypot(*(fit.ring - corner).T)) < 0.4


def _room_doc(turn_deg: float) -> dict:
    """A hallway along y in [-1.25, 1.25] and a 6 x 4 m room above it, its door at
    (3, 1.25); the walk inside the room is inset 0.4 m and turned by ``turn_deg``."""
    inset = 0.4
    ring = np.array([[0, 1.25], [6, 1.25], [6, 5.25], [0, 5.25]]) + [
        [inset, inset],
        [-inset, inset],
        [-inset, -inset],
        [inset, -inset],
    ]
    walk = room_walk(ring, seed=2)
    walk = np.vstack(
        [
            [3.0, 1.25],
            walk[np.argmin(np.hypot(*(walk - [3, 1.65]).T)) :],
            walk[: np.argmin(np.hypot(*(walk - [3, 1.65]).T))],
        ]
    )
    a = np.radians(turn_deg)
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    walk = (walk - [3.0, 1.25]) @ rot.T + [3.0, 1.25]
    n = 50
    rng = np.random.default_rng(0)
    door = {
        "x": (3 + rng.normal(0, 0.02, n)).tolist(),
        "y": (1.25 + rng.normal(0, 0.02, n)).tolist(),
        "phi": np.full(n, a % np.pi).tolist(),
        "wl": [1.0] * n,
        "wr": [1.0] * n,
        "weight": [1.0] * n,
    }
    return {
        "format": "floored",
        "version": 1,
        "units": "m",
        "landmarks": [{"id": "L1", "kind": "door", "room": "R1", "samples": door}],
        "traces": [
            {"id": "T1", "kind": "hallway", "points": [[-5, 0], [15, 0]]},
            {"id": "T2", "kind": "room", "room": "R1", "door": "L1", "points": walk.tolist()},
        ],
        "map": {
            "hallways": [
                {
                    "id": "H1",
                    "polygon": [[-5, -1.25], [15, -1.25], [15, 1.25], [-5, 1.25]],
                    "axis": [[-5, 0], [15, 0]],
                    "width": 2.5,
                }
            ],
            "landmarks": [{"id": "L1", "x": 3.0, "y": 1.25, "phi": 0.0}],
        },
    }


@pytest.mark.parametrize("turn_deg", [0.0, 4.0])
def test_a_room_is_placed_at_its_door_grown_and_squared_to_the_wall(turn_deg):
    doc = parse_document(_room_doc(turn_deg))
    (proposal,) = propose(doc, RoomShapes).proposals
    assert proposal.kind == "room" and proposal.objects == ("R1",)
    from floored.commands import History

    History(doc).push(proposal.fix())
    (room,) = doc.map.rooms
    truth = Polygon([[0, 1.25], [6, 1.25], [6, 5.25], [0, 5.25]])
    placed = Polygon(room.polygon)
    assert room.shape == "rectangle" and room.door == "L1"
    assert placed.intersection(truth).area / placed.union(truth).area > 0.85
    assert placed.intersection(Polygon(doc.map.hallways[0].polygon)).area < 0.5
