"""Walls as infinite lines in normal form, and segments along them.

Convention (the paper's eq. 2 with theta the normal angle): a wall of orientation phi
(radians in [0, pi), direction u = (cos phi, sin phi)) is the line of points p with
``offset(p) = n . p = d``, where n = (-sin phi, cos phi) is its normal. Positions along
the wall are ``s = u . p``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from floored.model.samples import normalise_phi


def direction(phi: float) -> np.ndarray:
    """Unit vector along a wall of orientation ``phi``."""
    return np.array([np.cos(phi), np.sin(phi)])


def normal(phi: float) -> np.ndarray:
    """Unit normal of a wall of orientation ``phi`` (the direction turned left)."""
    return np.array([-np.sin(phi), np.cos(phi)])


def offsets(x: np.ndarray, y: np.ndarray, phi: float | np.ndarray) -> np.ndarray:
    """Signed perpendicular offsets d = n . p of points for orientation(s) ``phi``."""
    return -np.asarray(x) * np.sin(phi) + np.asarray(y) * np.cos(phi)


def along(x: np.ndarray, y: np.ndarray, phi: float) -> np.ndarray:
    """Positions s = u . p of points along a wall of orientation ``phi``."""
    return np.asarray(x) * np.cos(phi) + np.asarray(y) * np.sin(phi)


def circular_mean_pi(phi: np.ndarray, weights: np.ndarray | None = None) -> float:
    """Mean of orientations modulo pi (doubling the angle makes 179 and 1 degree close)."""
    phi = np.asarray(phi, dtype=np.float64)
    w = np.ones_like(phi) if weights is None else np.asarray(weights, dtype=np.float64)
    angle = 0.5 * np.arctan2(np.sum(w * np.sin(2 * phi)), np.sum(w * np.cos(2 * phi)))
    return float(normalise_phi(angle))  # np.mod alone can round a mean just below 0 to pi


def angle_diff_pi(a: float | np.ndarray, b: float | np.ndarray) -> np.ndarray:
    """Signed difference a - b of orientations modulo pi, in [-pi/2, pi/2)."""
    return np.mod(np.asarray(a) - np.asarray(b) + np.pi / 2, np.pi) - np.pi / 2


@dataclass
class Line:
    """A wall line: orientation ``phi`` and offset ``d`` (see the module docstring)."""

    phi: float
    d: float

    def point(self, s: float) -> np.ndarray:
        """The point at position ``s`` along the line."""
        return s * direction(self.phi) + self.d * normal(self.phi)

    def project(self, xy: np.ndarray) -> np.ndarray:
        """Feet of the perpendiculars from points (N, 2) onto the line."""
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        s = along(xy[:, 0], xy[:, 1], self.phi)
        return s[:, None] * direction(self.phi) + self.d * normal(self.phi)

    def intersect(self, other: Line) -> np.ndarray | None:
        """Where two lines cross (None when parallel within 1e-9)."""
        # Solve n1 . p = d1, n2 . p = d2 (Cramer's rule; a 2 x 2 is not worth LAPACK).
        (a, b), (c, e) = normal(self.phi), normal(other.phi)
        det = a * e - b * c
        if abs(det) < 1e-9:
            return None
        return np.array([(self.d * e - b * other.d) / det, (a * other.d - c * self.d) / det])
