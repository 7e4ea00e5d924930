"""The heap-based Visvalingam-Whyatt thinning keeps exactly the points of the plain one
(recompute every triangle, drop the smallest, lowest index on ties), in n log n."""

from __future__ import annotations

import numpy as np

from floored.structure.shapes import visvalingam


def _plain(p: np.ndarray, k: int) -> list[int]:
    keep = list(range(len(p)))
    while len(keep) > k:
        q = p[keep]
        prev, nxt = np.roll(q, 1, axis=0), np.roll(q, -1, axis=0)
        area = 0.5 * np.abs(
            (prev[:, 0] - q[:, 0]) * (nxt[:, 1] - q[:, 1])
            - (nxt[:, 0] - q[:, 0]) * (prev[:, 1] - q[:, 1])
        )
        del keep[int(np.argmin(area))]
    return keep


def test_heap_thinning_keeps_what_the_plain_thinning_keeps():
    rng = np.random.default_rng(0)
    for trial in range(200):
        n = int(rng.integers(5, 150))
        angle = np.sort(rng.uniform(0, 2 * np.pi, n))
        radius = rng.uniform(3, 6, n)
        p = np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])
        if trial % 3 == 0:
            p = np.round(p)  # equal triangles: ties go to the lowest index
        k = int(rng.integers(3, 9))
        assert visvalingam(p, k) == _plain(p, k), trial
