"""Snapping for direct edits: where a dragged point or room should land (no Qt).

As in QGIS and JOSM, a dragged point snaps to the nearest target within a radius (set in
screen pixels by the canvas and given here in metres), in order of priority: a vertex
or wall end first, then the nearest point of a wall or room edge, then a right angle to
the adjacent edge, then the grid. A dragged room snaps by the shortest correction that
puts one of its vertices on a target. The caller decides whether snapping is on.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from floored.model import FloorMap

Pair = tuple[tuple[float, float], tuple[float, float]]
"""(corner, other): a right angle at ``corner`` to the edge from it to ``other``."""

PRIORITY = {"vertex": 0, "wall end": 0, "wall": 1, "edge": 1, "right angle": 2, "grid": 3}
"""Lower wins: a target of a lower rank within the radius beats a nearer one."""


@dataclass(frozen=True)
class SnapTarget:
    """Where a point snapped: the point, what it snapped to, and the element's id."""

    x: float
    y: float
    kind: str
    """vertex, wall end, wall, edge, right angle or grid."""
    ident: str = ""
    distance: float = 0.0

    def describe(self) -> str:
        """A short phrase for the status bar: "wall W3", "a right angle", "the grid"."""
        if self.kind == "grid":
            return "the grid"
        if self.kind == "right angle":
            return "a right angle"
        if self.kind == "wall":
            return f"wall {self.ident}"
        if self.kind == "wall end":
            return f"an end of wall {self.ident}"
        return f"a {self.kind} of room {self.ident}"


class Snapper:
    """The snap targets of one plan, leaving out what is being dragged."""

    def __init__(
        self,
        fmap: FloorMap,
        grid: float = 0.1,
        skip_room: str | None = None,
        skip_wall: str | None = None,
    ):
        self.grid = grid
        points: list[tuple[float, float]] = []
        point_tags: list[tuple[str, str]] = []
        seg_a: list[tuple[float, float]] = []
        seg_b: list[tuple[float, float]] = []
        seg_tags: list[tuple[str, str]] = []
        for room in fmap.rooms:
            if room.id == skip_room:
                continue
            ring = np.asarray(room.polygon, dtype=np.float64).reshape(-1, 2)
            for k, (x, y) in enumerate(ring):
                points.append((float(x), float(y)))
                point_tags.append(("vertex", room.id))
                nx, ny = ring[(k + 1) % len(ring)]
                seg_a.append((float(x), float(y)))
                seg_b.append((float(nx), float(ny)))
                seg_tags.append(("edge", room.id))
        for wall in fmap.walls:
            if wall.id == skip_wall:
                continue
            for end in (wall.a, wall.b):
                points.append((float(end[0]), float(end[1])))
                point_tags.append(("wall end", wall.id))
            seg_a.append((float(wall.a[0]), float(wall.a[1])))
            seg_b.append((float(wall.b[0]), float(wall.b[1])))
            seg_tags.append(("wall", wall.id))
        self.points = np.array(points, dtype=np.float64).reshape(-1, 2)
        self.point_tags = point_tags
        self.seg_a = np.array(seg_a, dtype=np.float64).reshape(-1, 2)
        self.seg_b = np.array(seg_b, dtype=np.float64).reshape(-1, 2)
        self.seg_tags = seg_tags

    # -- one point

    def candidates(
        self,
        x: float,
        y: float,
        radius: float,
        right_angles: Sequence[Pair] = (),
    ) -> list[SnapTarget]:
        """Every target within ``radius`` metres of (x, y). ``right_angles`` holds
        (corner, other) pairs: the point may sit where its edge to ``corner`` is at a
        right angle to the edge from ``corner`` to ``other``."""
        out: list[SnapTarget] = []
        p = np.array([x, y])
        if len(self.points):
            d = np.hypot(*(self.points - p).T)
            for i in np.flatnonzero(d <= radius):
                kind, ident = self.point_tags[i]
                px, py = self.points[i]
                out.append(SnapTarget(float(px), float(py), kind, ident, float(d[i])))
        if len(self.seg_a):
            ab = self.seg_b - self.seg_a
            length2 = np.maximum((ab**2).sum(axis=1), 1e-18)
            t = np.clip(((p - self.seg_a) * ab).sum(axis=1) / length2, 0.0, 1.0)
            foot = self.seg_a + ab * t[:, None]
            d = np.hypot(*(foot - p).T)
            for i in np.flatnonzero(d <= radius):
                kind, ident = self.seg_tags[i]
                out.append(
                    SnapTarget(float(foot[i, 0]), float(foot[i, 1]), kind, ident, float(d[i]))
                )
        lines = [_perpendicular(corner, other) for corner, other in right_angles]
        lines = [line for line in lines if line is not None]
        feet = [(_project(p, line), line) for line in lines]
        near = [(f, line) for f, line in feet if math.dist(f, p) <= radius]
        if len(near) == 2:  # both edges square: the corner of a rectangle
            hit = _intersect(near[0][1], near[1][1])
            if hit is not None and math.dist(hit, p) <= radius:
                out.append(SnapTarget(hit[0], hit[1], "right angle", "", math.dist(hit, p) * 0.5))
        for f, _line in near:
            out.append(SnapTarget(f[0], f[1], "right angle", "", math.dist(f, p)))
        if self.grid > 0:
            gx, gy = round(x / self.grid) * self.grid, round(y / self.grid) * self.grid
            d = math.hypot(gx - x, gy - y)
            if d <= radius:
                out.append(SnapTarget(gx, gy, "grid", "", d))
        return out

    def snap_point(
        self,
        x: float,
        y: float,
        radius: float,
        right_angles: Sequence[Pair] = (),
    ) -> SnapTarget | None:
        """The best target for a dragged point (a vertex or a wall end), or None."""
        found = self.candidates(x, y, radius, right_angles)
        return min(found, key=lambda t: (PRIORITY[t.kind], t.distance)) if found else None

    # -- a whole room

    def snap_offset(
        self, polygon: np.ndarray, dx: float, dy: float, radius: float, anchor: int = 0
    ) -> tuple[float, float, SnapTarget | None]:
        """Snap a room dragged by (dx, dy): the offset that puts one of its vertices on
        a vertex, wall or edge (the best rank, then the shortest correction), else
        vertex ``anchor`` on the grid. Returns the offset and the target, if any."""
        moved = np.asarray(polygon, dtype=np.float64).reshape(-1, 2) + (dx, dy)
        best: tuple[tuple[int, float], float, float, SnapTarget] | None = None
        for vx, vy in moved:
            for t in self.candidates(float(vx), float(vy), radius):
                if t.kind == "grid":
                    continue
                rank = (PRIORITY[t.kind], t.distance)
                if best is None or rank < best[0]:
                    best = (rank, t.x - vx, t.y - vy, t)
        if best is not None:
            return dx + best[1], dy + best[2], best[3]
        if self.grid > 0 and len(moved):
            ax, ay = moved[min(max(anchor, 0), len(moved) - 1)]
            gx, gy = round(ax / self.grid) * self.grid, round(ay / self.grid) * self.grid
            if math.hypot(gx - ax, gy - ay) <= radius:
                target = SnapTarget(float(gx), float(gy), "grid", "", math.hypot(gx - ax, gy - ay))
                return dx + gx - ax, dy + gy - ay, target
        return dx, dy, None


def nearest_vertex(polygon: np.ndarray, x: float, y: float) -> int:
    """The index of the vertex of ``polygon`` nearest (x, y) (a room drag's anchor)."""
    ring = np.asarray(polygon, dtype=np.float64).reshape(-1, 2)
    return int(np.argmin(np.hypot(ring[:, 0] - x, ring[:, 1] - y))) if len(ring) else 0


def vertex_right_angles(polygon: np.ndarray, index: int) -> list[Pair]:
    """(corner, other) pairs for a dragged vertex of a ring: each neighbour as the
    corner, with the neighbour's other neighbour, so both edges can come out square."""
    ring = np.asarray(polygon, dtype=np.float64).reshape(-1, 2)
    n = len(ring)
    if n < 4:
        return []
    pairs = []
    for step in (-1, 1):
        corner = ring[(index + step) % n]
        other = ring[(index + 2 * step) % n]
        pairs.append(((float(corner[0]), float(corner[1])), (float(other[0]), float(other[1]))))
    return pairs


def wall_right_angles(
    fmap: FloorMap, wall_id: str, fixed: tuple[float, float], reach: float = 0.3
) -> list[Pair]:
    """(corner, other) pairs for a dragged wall end: the wall's fixed end as the corner,
    with the far end of every other wall that meets it there (within ``reach`` m)."""
    pairs = []
    for wall in fmap.walls:
        if wall.id == wall_id:
            continue
        for near, far in ((wall.a, wall.b), (wall.b, wall.a)):
            if math.dist(near, fixed) <= reach:
                pairs.append(((float(fixed[0]), float(fixed[1])), (float(far[0]), float(far[1]))))
    return pairs[:2]


def _perpendicular(
    corner: tuple[float, float], other: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray] | None:
    """The line through ``corner`` at a right angle to the edge from ``corner`` to
    ``other``, as (point, unit direction); None for a degenerate edge."""
    e = np.subtract(other, corner)
    n = float(np.hypot(*e))
    if n < 1e-9:
        return None
    return np.asarray(corner, dtype=np.float64), np.array([-e[1], e[0]]) / n


def _project(p: np.ndarray, line: tuple[np.ndarray, np.ndarray]) -> tuple[float, float]:
    origin, direction = line
    t = float(np.dot(p - origin, direction))
    q = origin + t * direction
    return float(q[0]), float(q[1])


def _intersect(
    l1: tuple[np.ndarray, np.ndarray], l2: tuple[np.ndarray, np.ndarray]
) -> tuple[float, float] | None:
    (p, d), (q, e) = l1, l2
    den = d[0] * e[1] - d[1] * e[0]
    if abs(den) < 1e-9:
        return None
    t = ((q[0] - p[0]) * e[1] - (q[1] - p[1]) * e[0]) / den
    r = p + t * d
    return float(r[0]), float(r[1])
