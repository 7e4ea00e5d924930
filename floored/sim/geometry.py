"""Plane geometry for the simulator: rings, oriented rectangles, clipping and insets.

Only what the simulator needs, in numpy, so that ``floored.sim`` runs without shapely.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

EPS = 1e-9


def ring(points: Sequence[Sequence[float]] | np.ndarray) -> np.ndarray:
    """Return a polygon ring as an (n, 2) array, counter-clockwise, closing vertex dropped.

    FORMAT.md allows either orientation and an optional closing vertex; the simulator
    wants one canonical form so that "left of an edge" always means "inside".
    """
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(p) > 1 and np.allclose(p[0], p[-1]):
        p = p[:-1]
    keep = np.ones(len(p), dtype=bool)
    keep[1:] = np.linalg.norm(np.diff(p, axis=0), axis=1) > EPS
    p = p[keep]
    if signed_area(p) < 0:
        p = p[::-1].copy()
    return p


def signed_area(p: np.ndarray) -> float:
    """Shoelace area of a ring, positive when counter-clockwise."""
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def rot(theta: float | np.ndarray) -> np.ndarray:
    """Unit vector(s) at angle ``theta``: shape (..., 2)."""
    t = np.asarray(theta, dtype=float)
    return np.stack([np.cos(t), np.sin(t)], axis=-1)


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull (Andrew's monotone chain)."""
    pts = sorted({(float(x), float(y)) for x, y in np.asarray(points, dtype=float)})
    if len(pts) < 3:
        return np.asarray(pts, dtype=float)

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for q in seq:
            while len(out) >= 2:
                (ax, ay), (bx, by) = out[-2], out[-1]
                if (bx - ax) * (q[1] - ay) - (by - ay) * (q[0] - ax) > EPS:
                    break
                out.pop()
            out.append(q)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return np.asarray(lower[:-1] + upper[:-1], dtype=float)


@dataclass(frozen=True)
class Rect:
    """An oriented rectangle: centre, unit long axis ``u``, half length and half width."""

    center: np.ndarray
    u: np.ndarray
    half_len: float
    half_wid: float

    @property
    def v(self) -> np.ndarray:
        """Unit short axis, ``u`` turned left by 90 degrees."""
        return np.array([-self.u[1], self.u[0]])

    def corners(self) -> np.ndarray:
        """Counter-clockwise corners."""
        c, a, b = self.center, self.u * self.half_len, self.v * self.half_wid
        return np.array([c - a - b, c + a - b, c + a + b, c - a + b])

    def local(self, p: np.ndarray) -> np.ndarray:
        """Coordinates of point(s) ``p`` along (u, v) relative to the centre."""
        d = np.asarray(p, dtype=float) - self.center
        return np.stack([d @ self.u, d @ self.v], axis=-1)

    def contains(self, p: np.ndarray, margin: float = 0.0) -> np.ndarray | bool:
        """Whether point(s) lie inside the rectangle grown by ``margin``."""
        q = self.local(p)
        inside = (np.abs(q[..., 0]) <= self.half_len + margin) & (
            np.abs(q[..., 1]) <= self.half_wid + margin
        )
        return inside

    def sides(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """The four sides as (start, end) pairs, counter-clockwise."""
        c = self.corners()
        return [(c[i], c[(i + 1) % 4]) for i in range(4)]

    def grown(self, margin: float) -> Rect:
        """The rectangle grown by ``margin`` on every side (negative shrinks)."""
        return Rect(self.center, self.u, self.half_len + margin, self.half_wid + margin)


def min_rotated_rect(points: np.ndarray) -> Rect:
    """Minimum-area rectangle around ``points`` with ``u`` along its longer side.

    A hallway given as any polygon gets its centreline from this rectangle's long axis.
    """
    hull = convex_hull(points)
    if len(hull) < 3:
        raise ValueError("polygon is degenerate")
    best: tuple[float, Rect] | None = None
    for i in range(len(hull)):
        e = hull[(i + 1) % len(hull)] - hull[i]
        n = np.linalg.norm(e)
        if n < EPS:
            continue
        u = e / n
        v = np.array([-u[1], u[0]])
        a, b = hull @ u, hull @ v
        area = (a.max() - a.min()) * (b.max() - b.min())
        if best is None or area < best[0] - 1e-12:
            center = u * (a.max() + a.min()) / 2 + v * (b.max() + b.min()) / 2
            hl, hw = (a.max() - a.min()) / 2, (b.max() - b.min()) / 2
            if hw > hl:
                u, hl, hw = v, hw, hl
            if u[0] < -EPS or (abs(u[0]) <= EPS and u[1] < 0):
                u = -u
            best = (area, Rect(center, u, float(hl), float(hw)))
    assert best is not None
    return best[1]


def clip_segment_to_rect(a: np.ndarray, b: np.ndarray, rect: Rect) -> tuple[float, float] | None:
    """Parameter interval [t0, t1] of segment a->b (t in [0, 1]) inside ``rect``, or None."""
    la, lb = rect.local(a), rect.local(b)
    t0, t1 = 0.0, 1.0
    for axis, half in ((0, rect.half_len), (1, rect.half_wid)):
        p, d = la[axis], lb[axis] - la[axis]
        if abs(d) < EPS:
            if abs(p) > half:
                return None
            continue
        s0, s1 = (-half - p) / d, (half - p) / d
        if s0 > s1:
            s0, s1 = s1, s0
        t0, t1 = max(t0, s0), min(t1, s1)
        if t0 >= t1:
            return None
    return t0, t1


def rects_touch(r1: Rect, r2: Rect, tol: float = 1e-6) -> bool:
    """Separating-axis test: do two rectangles overlap or touch (within ``tol``)?"""
    c1, c2 = r1.corners(), r2.corners()
    for axis in (r1.u, r1.v, r2.u, r2.v):
        p1, p2 = c1 @ axis, c2 @ axis
        if p1.max() < p2.min() - tol or p2.max() < p1.min() - tol:
            return False
    return True


def clip_convex(subject: np.ndarray, clipper: np.ndarray) -> np.ndarray:
    """Sutherland-Hodgman clip of a convex CCW ring by another convex CCW ring."""
    out = subject
    for i in range(len(clipper)):
        if len(out) == 0:
            break
        a, b = clipper[i], clipper[(i + 1) % len(clipper)]
        e = b - a

        def side(p: np.ndarray, a: np.ndarray = a, e: np.ndarray = e) -> float:
            return float(e[0] * (p[1] - a[1]) - e[1] * (p[0] - a[0]))

        new: list[np.ndarray] = []
        for j in range(len(out)):
            p, q = out[j], out[(j + 1) % len(out)]
            sp, sq = side(p), side(q)
            if sp >= 0:
                new.append(p)
            if (sp >= 0) != (sq >= 0):
                new.append(p + (q - p) * (sp / (sp - sq)))
        out = np.asarray(new, dtype=float).reshape(-1, 2)
    return out


def line_intersection(
    p: np.ndarray, d: np.ndarray, q: np.ndarray, e: np.ndarray
) -> np.ndarray | None:
    """Intersection of lines p + s d and q + t e, or None when (nearly) parallel."""
    den = d[0] * e[1] - d[1] * e[0]
    if abs(den) < 1e-9:
        return None
    w = q - p
    s = (w[0] * e[1] - w[1] * e[0]) / den
    return p + s * d


def remove_collinear(p: np.ndarray, tol: float = 1e-7) -> np.ndarray:
    """Drop ring vertices where the boundary goes straight on."""
    keep = []
    n = len(p)
    for i in range(n):
        a, b, c = p[i - 1], p[i], p[(i + 1) % n]
        cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
        if abs(cross) > tol * max(1.0, np.linalg.norm(b - a) * np.linalg.norm(c - b)):
            keep.append(i)
    return p[keep]


def inset_ring(p: np.ndarray, d: float) -> np.ndarray:
    """Move every edge of a CCW ring inward by ``d`` and rejoin neighbours (mitre joints).

    Good for the rooms the simulator walks (rectilinear, mildly irregular, many-sided
    circles); not a general polygon offset.
    """
    p = remove_collinear(p)
    n = len(p)
    out = np.empty_like(p)
    for i in range(n):
        a0, a1 = p[i - 1], p[i]
        b0, b1 = p[i], p[(i + 1) % n]
        da, db = a1 - a0, b1 - b0
        na = np.array([-da[1], da[0]]) / np.linalg.norm(da)
        nb = np.array([-db[1], db[0]]) / np.linalg.norm(db)
        x = line_intersection(a0 + d * na, da, b0 + d * nb, db)
        out[i] = a1 + d * (na + nb) / 2 if x is None else x
    return out


def closest_on_polyline(path: np.ndarray, q: np.ndarray, closed: bool) -> tuple[int, np.ndarray]:
    """Closest point on a polyline to ``q``: (index of the segment's start, the point)."""
    a = path
    b = np.roll(path, -1, axis=0) if closed else path[1:]
    a = a[: len(b)]
    ab = b - a
    den = np.maximum((ab * ab).sum(axis=1), EPS)
    t = np.clip(((q - a) * ab).sum(axis=1) / den, 0.0, 1.0)
    c = a + t[:, None] * ab
    i = int(np.argmin(np.linalg.norm(c - q, axis=1)))
    return i, c[i]


def wrap_pi(a: np.ndarray | float) -> np.ndarray | float:
    """Wrap angle(s) into [-pi, pi)."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def wrap_half_pi(a: np.ndarray | float) -> np.ndarray | float:
    """Wrap an undirected-line angle difference into [-pi/2, pi/2)."""
    return (np.asarray(a) + np.pi / 2) % np.pi - np.pi / 2


def point_in_ring(p: np.ndarray, ring_: np.ndarray) -> bool:
    """Even-odd test: is point ``p`` strictly inside the ring (boundary is unspecified)?"""
    x, y = float(p[0]), float(p[1])
    a, b = ring_, np.roll(ring_, -1, axis=0)
    cond = (a[:, 1] > y) != (b[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return bool(np.count_nonzero(cond & (x < xs)) % 2)


def offset_polyline(path: np.ndarray, offset: float) -> np.ndarray:
    """Shift an open polyline sideways by ``offset`` (positive = right of travel), mitred."""
    d = np.diff(path, axis=0)
    d = d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), EPS)
    n = np.stack([d[:, 1], -d[:, 0]], axis=1)  # right normals
    out = path.astype(float).copy()
    out[0] += offset * n[0]
    out[-1] += offset * n[-1]
    for k in range(1, len(path) - 1):
        n1, n2 = n[k - 1], n[k]
        den = 1.0 + float(n1 @ n2)
        out[k] += offset * (n1 + n2) / den if den > 0.2 else offset * n2
    return out
