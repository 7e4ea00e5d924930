"""The room outline simplification (heap and linked ring) removes exactly the vertices
that the plain one-vertex-at-a-time version removes."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from floored.structure.room_set import SIMPLIFY_AREA_M2, SIMPLIFY_M, _simplify_ring


def _reference(ring: np.ndarray) -> np.ndarray:
    """The definition: drop the smallest removable triangle, measure all again, repeat."""
    p = np.asarray(ring, dtype=np.float64)
    while len(p) > 3:
        prev, nxt = np.roll(p, 1, axis=0), np.roll(p, -1, axis=0)
        d1, d2 = p - prev, nxt - p
        tri = 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
        chord = np.maximum(np.hypot(*(nxt - prev).T), 1e-12)
        ok = (2 * np.abs(tri) / chord < SIMPLIFY_M) & (tri > -1e-12) & (tri < SIMPLIFY_AREA_M2)
        if not ok.any():
            break
        p = np.delete(p, int(np.argmin(np.where(ok, tri, np.inf))), axis=0)
    return p


def _walked_rectangle(seed: int, n: int, wobble: float) -> np.ndarray:
    """A counter-clockwise 6 x 4 m outline walked with ``n`` points and some wobble."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 20, n, endpoint=False)
    x = np.clip(t, 0, 6) - np.clip(t - 10, 0, 6)
    y = np.clip(t - 6, 0, 4) - np.clip(t - 16, 0, 4)
    return np.column_stack([x, y]) + rng.normal(0, wobble, (n, 2))


@settings(max_examples=60, deadline=None)
@given(
    st.integers(0, 10_000),
    st.integers(4, 120),
    st.sampled_from([0.0, 0.002, 0.01, 0.05]),
)
def test_the_heap_removes_what_the_definition_removes(seed: int, n: int, wobble: float) -> None:
    ring = _walked_rectangle(seed, n, wobble)
    assert np.array_equal(_simplify_ring(ring), _reference(ring))


def test_a_straight_run_loses_its_middle_vertices_and_corners_stay() -> None:
    ring = np.array([[0, 0], [2, 0], [4, 0], [6, 0], [6, 4], [3, 4], [0, 4]], dtype=float)
    assert np.array_equal(_simplify_ring(ring), np.array([[0, 0], [6, 0], [6, 4], [0, 4]]))
