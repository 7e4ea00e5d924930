"""The straight strip that runs, hallway segments and walls are made of."""

from __future__ import annotations

import numpy as np
import pytest

from floored.structure.lines import Line
from floored.structure.strip import Strip


def _strip(phi_deg: float = 30.0) -> Strip:
    return Strip(np.radians(phi_deg), np.array([10.0, -4.0]), -5.0, 15.0)


def test_a_strip_measures_stations_and_offsets_from_its_centre():
    s = _strip()
    u = np.array([np.cos(s.phi), np.sin(s.phi)])
    n = np.array([-u[1], u[0]])
    p = s.centre + 3.0 * u - 2.0 * n
    assert s.station(p) == pytest.approx(3.0)
    assert s.offset(p) == pytest.approx(-2.0)
    assert s.point(3.0) == pytest.approx(s.centre + 3.0 * u)
    assert s.length == 20.0
    assert s.middle() == pytest.approx(s.point(5.0))
    assert s.ends() == pytest.approx(np.array([s.point(-5.0), s.point(15.0)]))
    (a, b) = np.asarray(s.centreline(beyond=1.0).coords)
    assert a == pytest.approx(s.point(-6.0)) and b == pytest.approx(s.point(16.0))


def test_a_strip_is_its_line_with_an_extent():
    s = _strip()
    line = s.line
    assert line.phi == s.phi
    # Every point of the strip's axis lies on the line.
    for st in (s.s0, 0.0, s.s1):
        assert line.project(s.point(st))[0] == pytest.approx(s.point(st))


def test_a_strip_fitted_to_points_is_their_axis_over_their_extent():
    rng = np.random.default_rng(0)
    t = np.linspace(0.0, 30.0, 50)
    pts = np.column_stack([t, 2.0 + 0.5 * t]) + rng.normal(0, 0.01, (50, 2))
    s = Strip.fit(pts)
    assert s.phi == pytest.approx(np.arctan(0.5), abs=1e-3)
    assert s.centre == pytest.approx(pts.mean(axis=0))
    assert s.extent_along(pts) == (s.s0, s.s1)
    assert s.length == pytest.approx(30.0 * np.hypot(1.0, 0.5), abs=0.1)


def test_overlap_is_positive_where_extents_overlap_and_minus_the_gap_between():
    s = _strip(0.0)  # along x from x = 5 to x = 25
    assert s.overlap(0.0, 4.0) == pytest.approx(4.0)
    assert s.overlap(-10.0, 100.0) == pytest.approx(20.0)
    assert s.overlap(18.0, 22.0) == pytest.approx(-3.0)  # a 3 m gap past s1
    assert s.overlap(-9.0, -8.0) == pytest.approx(-3.0)  # ... and before s0
    beside = Strip(0.0, np.array([30.0, 1.0]), -2.0, 2.0)  # x from 28 to 32
    assert s.overlap_of(beside) == pytest.approx(-3.0)
    assert beside.overlap_of(s) == pytest.approx(-3.0)


def test_the_angle_between_strips_is_modulo_a_half_turn():
    a, b = _strip(10.0), _strip(175.0)
    assert a.angle_to(b) == pytest.approx(np.radians(15.0))
    assert b.angle_to(a) == pytest.approx(np.radians(15.0))


def test_a_wall_strip_covers_the_feet_of_its_landmarks():
    line = Line(phi=np.radians(90.0), d=-3.0)  # the wall x = 3
    landmarks = np.array([[3.2, 1.0], [2.9, 7.0], [3.0, 4.0]])
    wall = Strip.on_line(line, landmarks)
    a, b = np.asarray(wall.centreline().coords)
    assert a == pytest.approx([3.0, 1.0]) and b == pytest.approx([3.0, 7.0])
    assert wall.line.d == pytest.approx(line.d)
