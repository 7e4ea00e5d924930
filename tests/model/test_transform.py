"""The one rigid motion of plan elements (floored.model.transform)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floored.cues import toolkit
from floored.model import (
    Circle,
    Corner,
    FloorMap,
    Hallway,
    LandmarkEstimate,
    Room,
    Wall,
    transform_map,
    turn_points,
)
from floored.structure.lines import angle_diff_pi


def _plan() -> FloorMap:
    ring = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 3.0], [0.0, 3.0]])
    disc = np.column_stack(
        [20 + 2 * np.cos(np.arange(64) * np.pi / 32), 5 + 2 * np.sin(np.arange(64) * np.pi / 32)]
    )
    return FloorMap(
        walls=[Wall("W1", (0.0, 0.0), (10.0, 0.0)), Wall("W2", (0.0, 3.0), (10.0, 3.0))],
        hallways=[
            Hallway(
                "H1",
                ring.copy(),
                ["W1", "W2"],
                holes=[np.array([[4.0, 1.0], [6.0, 1.0], [6.0, 2.0]])],
                axis=((0.0, 1.5), (10.0, 1.5)),
                width=3.0,
            )
        ],
        rooms=[
            Room("R1", ring + (0.0, 3.0), "rectangle"),
            Room("R2", disc, "circle", circle=Circle(20.0, 5.0, 2.0)),
        ],
        landmarks=[LandmarkEstimate("L1", 2.0, 0.0, 0.0), LandmarkEstimate("L2", 8.0, 3.0, 3.1)],
        corners=[Corner("C1", 10.0, 1.5, 90.0)],
    )


def _coords(m: FloorMap) -> np.ndarray:
    """Every coordinate of the plan, in one array."""
    parts = [np.array([w.a, w.b]) for w in m.walls]
    for h in m.hallways:
        parts += [h.polygon, *h.holes, np.array(h.axis)]
    for r in m.rooms:
        parts.append(r.polygon)
        if r.circle is not None:
            parts.append(np.array([[r.circle.cx, r.circle.cy]]))
    parts += [np.array([[e.x, e.y]]) for e in m.landmarks]
    parts += [np.array([[c.x, c.y]]) for c in m.corners]
    return np.vstack(parts)


@pytest.mark.parametrize("angle", [0.3, -1.2, math.pi / 2, 2.9])
def test_turning_a_plan_by_a_and_back_by_minus_a_restores_it(angle):
    plan, before = _plan(), _plan()
    about = (3.0, -7.0)
    transform_map(plan, angle=angle, about=about, shift=(1.5, -2.0))
    assert not np.allclose(_coords(plan), _coords(before))
    transform_map(plan, shift=(-1.5, 2.0))
    transform_map(plan, angle=-angle, about=about)
    assert _coords(plan) == pytest.approx(_coords(before), abs=1e-9)
    for e, e0 in zip(plan.landmarks, before.landmarks, strict=True):
        assert 0.0 <= e.phi < math.pi
        assert abs(float(angle_diff_pi(e.phi, e0.phi))) < 1e-9
    assert [r.circle.r for r in plan.rooms if r.circle] == [2.0]
    assert plan.hallways[0].width == 3.0


def test_turning_about_a_point_keeps_that_point_and_every_distance_to_it():
    plan = _plan()
    about = (10.0, 1.5)  # the corner C1, on the hallway's axis
    before = _coords(plan)
    transform_map(plan, angle=0.7, about=about)
    assert (plan.corners[0].x, plan.corners[0].y) == pytest.approx(about, abs=1e-12)
    assert plan.hallways[0].axis[1] == pytest.approx(about, abs=1e-12)
    d0 = np.hypot(*(before - about).T)
    assert np.hypot(*(_coords(plan) - about).T) == pytest.approx(d0, abs=1e-9)
    # A landmark's wall turns with it.
    assert plan.landmarks[0].phi == pytest.approx(0.7)


def test_a_turn_is_counter_clockwise_and_the_shift_comes_after_it():
    plan = _plan()
    transform_map(plan, angle=math.pi / 2, shift=(1.0, 0.0))
    assert plan.walls[0].b == pytest.approx((1.0, 10.0))
    assert isinstance(plan.walls[0].b[0], float)


def test_only_the_chosen_elements_move_and_a_circle_moves_with_its_room():
    plan = _plan()
    transform_map(plan, angle=0.5, about=(0.0, 0.0), shift=(2.0, 1.0), only={("room", "R2")})
    untouched = _plan()
    assert plan.walls == untouched.walls
    assert plan.rooms[0].polygon == pytest.approx(untouched.rooms[0].polygon)
    r2 = plan.rooms[1]
    centre = turn_points(np.array([20.0, 5.0]), 0.5) + (2.0, 1.0)
    assert (r2.circle.cx, r2.circle.cy) == pytest.approx(tuple(centre))
    assert r2.polygon.mean(axis=0) == pytest.approx(centre, abs=1e-9)


def test_the_toolkits_rotate_is_the_same_turn_in_degrees():
    pts = np.array([[1.0, 2.0], [-3.0, 0.5]])
    assert toolkit.rotate(pts, 30.0, (1.0, 1.0)) == pytest.approx(
        turn_points(pts, math.radians(30.0), (1.0, 1.0))
    )
    assert toolkit.rotate(np.array([2.0, 1.0]), 90.0, (1.0, 1.0)) == pytest.approx([1.0, 2.0])
