"""Room shapes from room traces (paper section IV-C-1 and 2), with OpenCV and shapely.

- Rectangle: OpenCV's minimum-area rotated rectangle; r_rec = trace area / rectangle
  area; a rectangle when r_rec > threshold (0.9).
- Circle: OpenCV's smallest enclosing circle (Welzl); r_cir likewise.
- Polygon: the floor(4 / r_rec) strongest turning points of the walk (at least 3),
  joined in walk order; see :func:`turning_point_polygon` for what "strongest" means.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import cv2
import numpy as np
import shapely
from shapely.geometry import Polygon

from floored.geometry import circle_ring


@dataclass
class ShapeFit:
    """A fitted room outline and the evidence for it."""

    shape: str  # "rectangle", "circle" or "polygon"
    ring: np.ndarray  # (N, 2), not closed
    r_rec: float
    r_cir: float
    center: tuple[float, float] | None = None
    radius: float | None = None
    angle_deg: float = 0.0  # the rectangle's orientation (its first edge), degrees


def trace_polygon(points: np.ndarray) -> Polygon:
    """The area a closed room walk encloses (self-crossings resolved, largest part)."""
    poly = Polygon(points)
    if not poly.is_valid:
        poly = shapely.make_valid(poly)
        parts = [g for g in getattr(poly, "geoms", [poly]) if isinstance(g, Polygon)]
        poly = max(parts, key=lambda p: p.area) if parts else Polygon()
    return poly


def local_float32(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Points as float32 relative to their first point, and that point (float64).

    OpenCV's geometry takes float32, whose resolution at a site grid's coordinates is
    coarse (0.5 m at a UTM northing of 5,400 km): in local coordinates it is below a
    micrometre for any room."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    origin = p[0].copy()
    return (p - origin).astype(np.float32), origin


def min_area_rect(points: np.ndarray) -> tuple[np.ndarray, float]:
    """The minimum-area rotated rectangle around points: corners (4, 2) and area."""
    local, origin = local_float32(points)
    rect = cv2.minAreaRect(local)
    (w, h) = rect[1]
    corners = cv2.boxPoints(rect).astype(np.float64) + origin
    return corners, float(w * h)


def trim_door_steps(points: np.ndarray, length: float) -> np.ndarray:
    """A room walk without its first and last ``length`` metres: the steps from the door
    on the wall to the path inside the room and back are not the room's outline, and
    left in they stick out of it (lowering r_rec of a rectangular room below 0.9)."""
    if length <= 0 or len(points) < 8:
        return points
    seg = np.hypot(*np.diff(points, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    length = min(length, 0.03 * s[-1])  # a small room's walk loses no corner to it
    keep = (s >= length) & (s <= s[-1] - length)
    return points[keep] if keep.sum() >= 6 else points


def fit_room_shape(
    points: np.ndarray,
    threshold: float = 0.9,
    *,
    step: float = 0.25,
    door_steps: float = 1.0,
    circle_vertices: int = 72,
) -> ShapeFit:
    """Classify and reshape one room walk."""
    pts = trim_door_steps(np.asarray(points, dtype=np.float64), door_steps)
    area = trace_polygon(pts).area
    corners, rect_area = min_area_rect(pts)
    r_rec = area / rect_area if rect_area > 0 else 0.0
    local, origin = local_float32(pts)
    (cx, cy), radius = cv2.minEnclosingCircle(local)
    cx, cy, radius = float(cx) + origin[0], float(cy) + origin[1], float(radius)
    r_cir = area / (math.pi * radius**2) if radius > 0 else 0.0
    edge = corners[1] - corners[0]
    angle = math.degrees(math.atan2(edge[1], edge[0]))
    if r_rec > threshold:
        return ShapeFit("rectangle", corners, r_rec, r_cir, angle_deg=angle)
    if r_cir > threshold:
        return ShapeFit(
            "circle",
            circle_ring(cx, cy, radius, circle_vertices),
            r_rec,
            r_cir,
            center=(cx, cy),
            radius=radius,
        )
    k = max(3, math.floor(4 / r_rec)) if r_rec > 0 else 3
    ring = turning_point_polygon(pts, k, step=step)
    return ShapeFit("polygon", ring, r_rec, r_cir)


def resample_closed(points: np.ndarray, step: float) -> np.ndarray:
    """A closed walk resampled every ``step`` metres along its length."""
    closed = np.vstack([points, points[:1]])
    seg = np.hypot(*np.diff(closed, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    n = max(8, int(s[-1] / step))
    t = np.linspace(0.0, s[-1], n, endpoint=False)
    return np.column_stack([np.interp(t, s, closed[:, 0]), np.interp(t, s, closed[:, 1])])


def turning_point_polygon(points: np.ndarray, k: int, *, step: float = 0.25) -> np.ndarray:
    """The ``k`` strongest turning points of a closed walk, joined in walk order, each
    edge then refitted to the walk between its two turning points.

    Where the paper is vague ("peaks of the derivative of the walking orientation"), a
    turn's strength is how much area it encloses with its neighbours: the walk is
    thinned Visvalingam-Whyatt fashion, always dropping the point whose triangle with
    its two neighbours is smallest, until ``k`` remain. A turn of the walk's direction
    scores by its angle and by the length of the walked stretches it joins, so the
    corners of a room win over sharp but short wiggles round furniture or at the door,
    which a purely local derivative ranks highest. Then each corner is moved to where
    the robust lines fitted to the stretches of walk on either side cross, so edges
    run straight along the walked walls.
    """
    p = resample_closed(points, step)
    return _refit_corners(p, visvalingam(p, max(k, 3)))


def _triangle(x: list[float], y: list[float], a: int, i: int, b: int) -> float:
    """Area of the triangle of point ``i`` and its neighbours ``a`` and ``b`` (plain
    floats: numpy's scalar indexing made this most of a room fit's time)."""
    return 0.5 * abs((x[a] - x[i]) * (y[b] - y[i]) - (x[b] - x[i]) * (y[a] - y[i]))


def visvalingam(p: np.ndarray, k: int) -> list[int]:
    """Indices of the ``k`` points of a closed ring that Visvalingam-Whyatt thinning
    keeps: the point whose triangle with its two neighbours is smallest goes first (ties:
    the lowest index), its neighbours' triangles are then measured anew. A heap with
    stale entries skipped and a linked ring make it n log n."""
    n = len(p)
    if n <= k:
        return list(range(n))
    x, y = (
        np.asarray(p, dtype=np.float64)[:, 0].tolist(),
        np.asarray(p, dtype=np.float64)[:, 1].tolist(),
    )
    prev = [(i - 1) % n for i in range(n)]
    nxt = [(i + 1) % n for i in range(n)]
    area = [_triangle(x, y, prev[i], i, nxt[i]) for i in range(n)]
    heap = [(area[i], i) for i in range(n)]
    heapq.heapify(heap)
    alive = [True] * n
    left = n
    while left > k:
        a, i = heapq.heappop(heap)
        if not alive[i] or a != area[i]:
            continue  # stale: this point's triangle has been measured anew since
        alive[i] = False
        left -= 1
        before, after = prev[i], nxt[i]
        nxt[before], prev[after] = after, before
        for j in (before, after):
            area[j] = _triangle(x, y, prev[j], j, nxt[j])
            heapq.heappush(heap, (area[j], j))
    return [i for i in range(n) if alive[i]]


def _robust_line(seg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A robust line (centre, direction) through a stretch of walk: OpenCV's fitLine with
    the Welsch M-estimator, refitted to the points within 0.25 m of it, so a detour round
    furniture does not tilt the wall it runs along as a least-squares fit would."""
    local, origin = local_float32(seg)
    pts = local
    for _ in range(3):  # then refit to the points that lie on the wall found
        vx, vy, x0, y0 = (
            float(v) for v in cv2.fitLine(pts, cv2.DIST_WELSCH, 0, 0.01, 0.01).ravel()
        )
        resid = np.abs((local[:, 0] - x0) * vy - (local[:, 1] - y0) * vx)
        inliers = local[resid <= 0.25]
        if len(inliers) < 3 or len(inliers) == len(pts):
            break
        pts = inliers
    return np.array([x0, y0]) + origin, np.array([vx, vy], dtype=np.float64)


def _refit_corners(p: np.ndarray, corners: list[int]) -> np.ndarray:
    """Corners where the lines fitted to consecutive stretches of walk cross."""
    n, k = len(p), len(corners)
    if k < 3:
        return p[corners]
    lines = []
    for a, b in zip(corners, corners[1:] + [corners[0] + n], strict=True):
        idx = np.arange(a, b + 1) % n
        inner = idx[len(idx) // 6 : len(idx) - len(idx) // 6] if len(idx) > 6 else idx
        lines.append(_robust_line(p[inner]))
    out = []
    for i in range(k):
        (c1, d1), (c2, d2) = lines[i - 1], lines[i]
        m = np.array([d1, -d2]).T
        if abs(np.linalg.det(m)) < 1e-6:
            out.append(p[corners[i]])
            continue
        t = np.linalg.solve(m, c2 - c1)
        x = c1 + t[0] * d1
        # Keep a refitted corner near its turning point (no far-flung crossings).
        out.append(x if np.hypot(*(x - p[corners[i]])) < 3.0 else p[corners[i]])
    return np.array(out)
