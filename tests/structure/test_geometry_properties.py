"""Property tests (hypothesis) of the cues' geometry."""

from __future__ import annotations

import numpy as np
from golden_floors import room_walk
from hypothesis import example, given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from floored.structure.lines import Line, angle_diff_pi, circular_mean_pi, offsets
from floored.structure.shapes import fit_room_shape
from floored.structure.voting import vote_line

angles = st.floats(0, np.pi, exclude_max=True)


@given(st.lists(angles, min_size=1, max_size=20), st.integers(-3, 3))
@example([0.0, 0.0, 3.1415926535897927], 0)  # a mean a hair below 0 came out as pi
def test_circular_mean_ignores_turns_by_pi(phis, k):
    a = circular_mean_pi(np.array(phis))
    b = circular_mean_pi(np.array(phis) + k * np.pi)
    assert abs(angle_diff_pi(a, b)) < 1e-9
    assert 0 <= a < np.pi


@given(st.floats(-20, 20), st.floats(-20, 20))
def test_angle_difference_is_a_half_turn_wide(a, b):
    d = float(angle_diff_pi(a, b))
    assert -np.pi / 2 - 1e-12 <= d < np.pi / 2 + 1e-12
    assert abs(np.sin(a - b - d)) < 1e-9  # a - b - d is a multiple of pi


@given(angles, angles, st.floats(-50, 50), st.floats(-50, 50))
def test_crossing_lies_on_both_lines(p1, p2, d1, d2):
    if abs(np.sin(p1 - p2)) < 0.05:
        return
    x = Line(p1, d1).intersect(Line(p2, d2))
    assert x is not None
    assert abs(offsets(x[0], x[1], p1) - d1) < 1e-6
    assert abs(offsets(x[0], x[1], p2) - d2) < 1e-6


@settings(max_examples=40, deadline=None)
@given(angles, st.floats(-30, 30), st.integers(0, 1000))
def test_vote_recovers_a_wall_from_noisy_samples(phi, d, seed):
    rng = np.random.default_rng(seed)
    line = Line(phi, d)
    centres = [line.point(s) for s in (-12.0, 0.0, 9.0)]
    x, y, ph, w = [], [], [], []
    for c in centres:
        n = 200
        pts = c + rng.normal(0, 0.15, (n, 2))
        x.append(pts[:, 0])
        y.append(pts[:, 1])
        ph.append(phi + rng.normal(0, np.radians(1.5), n))
        w.append(np.full(n, 1 / n))
    x, y, ph, w = (np.concatenate(v) for v in (x, y, ph, w))
    vote = vote_line(x, y, np.mod(ph, np.pi), w, phi0=np.mod(phi + 0.02, np.pi))
    assert np.degrees(abs(angle_diff_pi(vote.line.phi, phi))) < 0.6
    # Compare offsets where the samples are (the sign of d flips with a wrapped phi).
    mid = line.point(0.0)
    assert abs(offsets(mid[0], mid[1], vote.line.phi) - vote.line.d) < 0.15


@settings(max_examples=30, deadline=None)
@given(st.floats(4, 15), st.floats(4, 15), st.floats(0, np.pi), st.integers(0, 100))
def test_rectangular_walks_fit_their_rectangle(w, h, angle, seed):
    # Rooms from 4 m: below that, 0.7 m steps cut the corners by a tenth of the area.

    c, s = np.cos(angle), np.sin(angle)
    # The walk starts where a door would be, in the middle of a wall.
    ring = np.array([[w / 2, 0], [w, 0], [w, h], [0, h], [0, 0]]) @ np.array([[c, s], [-s, c]])
    fit = fit_room_shape(room_walk(ring, seed=seed))
    assert fit.shape == "rectangle"
    truth = Polygon(ring).buffer(0)
    got = Polygon(fit.ring)
    assert got.intersection(truth).area / got.union(truth).area > 0.9
