"""Geometry helpers the simulator relies on."""

from __future__ import annotations

import math

import numpy as np

from floored.sim.geometry import inset_ring, min_rotated_rect, ring, signed_area
from floored.sim.hallway_graph import build_graph


def test_min_rotated_rect_recovers_a_rotated_rectangle() -> None:
    a = math.radians(25)
    u, v = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
    pts = np.array([3 * u * sx + v * sy for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
    r = min_rotated_rect(pts + [5, 7])
    assert np.allclose(r.center, [5, 7])
    assert math.isclose(r.half_len, 3) and math.isclose(r.half_wid, 1)
    assert abs(abs(float(r.u @ u)) - 1) < 1e-9


def test_ring_is_ccw_and_open() -> None:
    p = ring([[0, 0], [0, 1], [1, 1], [1, 0], [0, 0]])
    assert len(p) == 4 and signed_area(p) > 0


def test_inset_of_a_square_and_an_l_shape() -> None:
    sq = inset_ring(ring([[0, 0], [4, 0], [4, 4], [0, 4]]), 0.5)
    assert np.isclose(signed_area(sq), 9.0)
    ell = inset_ring(ring([[0, 0], [4, 0], [4, 2], [2, 2], [2, 4], [0, 4]]), 0.5)
    assert np.isclose(signed_area(ell), 3.0 * 1.0 + 1.0 * 2.0)


def test_hallway_graph_of_an_l_corner_is_one_path() -> None:
    rects = [
        min_rotated_rect(np.array([[0, 0], [20, 0], [20, 2], [0, 2]], float)),
        min_rotated_rect(np.array([[0, 0], [2, 0], [2, 15], [0, 15]], float)),
    ]
    g = build_graph(rects)
    degrees = sorted(len(a) for a in g.adjacency() if a)
    assert degrees == [1, 1, 2]
