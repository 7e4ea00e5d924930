"""A straight strip: the one geometry of a walked run, a hallway segment and a wall.

A strip is an axis of orientation ``phi`` (radians, mod pi; direction u = (cos phi,
sin phi), normal n = (-sin phi, cos phi) as in :mod:`.lines`) through a reference point
``centre``, and an extent [s0, s1] of *stations* along it, s = u . (p - centre).

Stations and offsets are measured from ``centre``, not from the world origin: a strip
fitted to points keeps its centroid there, so positions along it stay small numbers far
from the origin, and a small change of orientation does not swing its offset. The axis in
the normal form of :class:`~.lines.Line` (orientation and offset d) is :attr:`Strip.line`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from shapely.geometry import LineString

from floored.model.samples import normalise_phi
from floored.structure.lines import Line, angle_diff_pi, direction, normal


def principal_axis(points: np.ndarray) -> tuple[float, np.ndarray]:
    """Direction (mod pi) and centroid of points by total least squares."""
    c = points.mean(axis=0)
    q = points - c
    cov = q.T @ q
    w, v = np.linalg.eigh(cov)
    u = v[:, int(np.argmax(w))]
    return float(normalise_phi(np.arctan2(u[1], u[0]))), c


@dataclass
class Strip:
    """A straight strip: axis at ``phi`` through ``centre``, extent [s0, s1] along it."""

    phi: float
    centre: np.ndarray
    s0: float
    s1: float

    @classmethod
    def fit(cls, points: np.ndarray) -> Strip:
        """The strip of points: their total-least-squares axis, through their centroid,
        over the stations they cover."""
        phi, c = principal_axis(points)
        s = (points - c) @ direction(phi)
        return cls(phi, c, float(s.min()), float(s.max()))

    @classmethod
    def on_line(cls, line: Line, xy: np.ndarray) -> Strip:
        """The strip of a wall ``line`` over the feet of points on it (its landmarks),
        measured from the line's point nearest the origin."""
        strip = cls(line.phi, line.point(0.0), 0.0, 0.0)
        strip.s0, strip.s1 = strip.extent_along(xy)
        return strip

    @property
    def length(self) -> float:
        """Length of the extent along the axis."""
        return self.s1 - self.s0

    @property
    def line(self) -> Line:
        """The axis as an infinite line in normal form (orientation and offset)."""
        return Line(self.phi, float(self.centre @ normal(self.phi)))

    def point(self, s: float) -> np.ndarray:
        """The point of the axis at station ``s``."""
        return self.centre + s * direction(self.phi)

    def middle(self) -> np.ndarray:
        """The point of the axis halfway along the extent."""
        return self.point(0.5 * (self.s0 + self.s1))

    def ends(self) -> np.ndarray:
        """The axis' end points at s0 and s1, (2, 2)."""
        return self.centre[None] + np.array([[self.s0], [self.s1]]) * direction(self.phi)

    def centreline(self, beyond: float = 0.0) -> LineString:
        """The axis over the extent, reaching ``beyond`` metres past both ends."""
        return LineString([self.point(self.s0 - beyond), self.point(self.s1 + beyond)])

    def station(self, xy: np.ndarray) -> np.ndarray:
        """Stations of points along the axis."""
        return (np.asarray(xy) - self.centre) @ direction(self.phi)

    def offset(self, xy: np.ndarray) -> np.ndarray:
        """Signed offsets of points from the axis (positive to the left)."""
        return (np.asarray(xy) - self.centre) @ normal(self.phi)

    def extent_along(self, xy: np.ndarray) -> tuple[float, float]:
        """The stations that points (N, 2) cover along this axis: (lowest, highest)."""
        s = self.station(xy)
        return float(s.min()), float(s.max())

    def overlap(self, lo: float, hi: float) -> float:
        """How far [lo, hi] (stations along this axis) overlaps the extent; negative, the
        gap between them."""
        return min(self.s1, hi) - max(self.s0, lo)

    def overlap_of(self, other: Strip) -> float:
        """How far ``other``'s extent, projected on this axis, overlaps this one's
        (negative: the gap along the axis between them)."""
        return self.overlap(*self.extent_along(other.ends()))

    def angle_to(self, other: Strip) -> float:
        """The angle between the two axes, radians in [0, pi/2]."""
        return abs(float(angle_diff_pi(self.phi, other.phi)))
