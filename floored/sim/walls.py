"""Hallway walls of a truth floor, and the wall lengths ``wl``/``wr`` beside each landmark.

A hallway wall is a side of its hallway's rectangle, broken where another hallway opens
into it. A landmark's ``wl``/``wr`` (paper, eq. 1) are the lengths of that broken wall
piece on either side of it, measured along u = (cos phi, sin phi).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from floored.sim.geometry import Rect, clip_segment_to_rect, wrap_half_pi

#: Walls are found for landmarks within this distance of a hallway side line.
WALL_SNAP_M = 0.5
#: Fallback ``wl``/``wr`` for a landmark that sits on no hallway wall.
DEFAULT_HALF_WALL_M = 2.0


@dataclass(frozen=True)
class WallPiece:
    """An unbroken piece of hallway wall from ``a`` to ``b``, on hallway ``hallway``."""

    a: np.ndarray
    b: np.ndarray
    hallway: int


def wall_pieces(rects: list[Rect], opening_shrink: float = 0.01) -> list[WallPiece]:
    """Every hallway side minus the stretches where another hallway opens into it."""
    pieces: list[WallPiece] = []
    for i, r in enumerate(rects):
        for a, b in r.sides():
            cuts: list[tuple[float, float]] = []
            for j, other in enumerate(rects):
                if j == i:
                    continue
                iv = clip_segment_to_rect(a, b, other.grown(-opening_shrink))
                if iv is not None:
                    cuts.append(iv)
            for t0, t1 in _complement(cuts):
                if (t1 - t0) * np.linalg.norm(b - a) > 1e-6:
                    pieces.append(WallPiece(a + t0 * (b - a), a + t1 * (b - a), i))
    return pieces


def _complement(cuts: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Sub-intervals of [0, 1] not covered by ``cuts``."""
    out, t = [], 0.0
    for c0, c1 in sorted(cuts):
        if c0 > t:
            out.append((t, c0))
        t = max(t, c1)
    if t < 1.0:
        out.append((t, 1.0))
    return out


def landmark_wall(
    pieces: list[WallPiece], x: float, y: float, phi: float
) -> tuple[float, float, int | None]:
    """``(wl, wr, hallway)`` of a landmark at (x, y) with wall orientation ``phi``.

    Picks the nearest parallel wall piece that the landmark lies on; without one the
    landmark gets a short default wall and hallway None.
    """
    p = np.array([x, y], dtype=float)
    u = np.array([np.cos(phi), np.sin(phi)])
    best: tuple[float, float, float, int] | None = None
    for w in pieces:
        e = w.b - w.a
        length = float(np.linalg.norm(e))
        if length < 1e-9:
            continue
        ang = np.arctan2(e[1], e[0])
        if abs(wrap_half_pi(ang - phi)) > np.radians(10):
            continue
        d = p - w.a
        along = float(d @ e) / length
        off = abs(float(e[0] * d[1] - e[1] * d[0])) / length
        if off > WALL_SNAP_M or along < -1e-6 or along > length + 1e-6:
            continue
        sa, sb = float((w.a - p) @ u), float((w.b - p) @ u)
        wl, wr = max(0.0, -min(sa, sb)), max(0.0, max(sa, sb))
        if best is None or off < best[0]:
            best = (off, wl, wr, w.hallway)
    if best is None:
        return DEFAULT_HALF_WALL_M, DEFAULT_HALF_WALL_M, None
    return best[1], best[2], best[3]
