"""Turning and moving plan elements: one rigid motion for every kind of element.

A motion turns by ``angle`` (radians, counter-clockwise) about ``about`` and then moves by
``shift``, as one affine transform (shapely's ``affinity`` does the same for shapes). The
editor's moves and turns, and the cue toolkit's :func:`~floored.cues.toolkit.rotate`,
all go through :func:`turn_points` and :func:`transform_map`, so that a room, a wall, a
hallway, a landmark estimate and a corner all move the same way.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from typing import Any

import numpy as np

from floored.model.elements import Circle, FloorMap
from floored.model.samples import normalise_phi

Point = tuple[float, float]

ELEMENT_KINDS = ("wall", "hallway", "room", "landmark", "corner")
"""The kinds of plan element :func:`transform_map` moves, as the editor names them."""


def turn_points(xy: Any, angle: float, about: Point = (0.0, 0.0)) -> np.ndarray:
    """Points ``xy`` (shape (2,) or (N, 2)) turned by ``angle`` radians counter-clockwise
    about ``about``."""
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s], [s, c]])
    o = np.asarray(about, dtype=np.float64)
    return (np.asarray(xy, dtype=np.float64) - o) @ rot.T + o


def moved_points(xy: Any, angle: float, about: Point, shift: Point) -> np.ndarray:
    """Points turned by ``angle`` about ``about`` (no turn when it is 0), then moved by
    ``shift``."""
    out = np.asarray(xy, dtype=np.float64)
    if angle != 0.0:
        out = turn_points(out, angle, about)
    if shift[0] != 0.0 or shift[1] != 0.0:
        out = out + np.array([shift[0], shift[1]], dtype=np.float64)
    return out


def _pair(xy: Any, angle: float, about: Point, shift: Point) -> Point:
    """One point as a tuple of floats (as walls, axes and corners keep them)."""
    ((x, y),) = moved_points(np.array([[xy[0], xy[1]]], dtype=np.float64), angle, about, shift)
    return float(x), float(y)


def transform_map(
    plan: FloorMap,
    *,
    angle: float = 0.0,
    about: Point = (0.0, 0.0),
    shift: Point = (0.0, 0.0),
    only: Collection[tuple[str, str]] | None = None,
) -> None:
    """Turn the plan's elements by ``angle`` radians counter-clockwise about ``about``,
    then move them by ``shift`` metres, in place.

    ``only``: the (kind, id) pairs to move (kinds of :data:`ELEMENT_KINDS`, as the
    editor's selection names them); all elements when None. Landmark estimates turn
    their wall orientation with them (kept in [0, pi)); radii and widths stay.
    """

    def chosen(kind: str, ident: str) -> bool:
        return only is None or (kind, ident) in only

    def move(xy: Any) -> np.ndarray:
        return moved_points(xy, angle, about, shift)

    def pair(xy: Any) -> Point:
        return _pair(xy, angle, about, shift)

    for w in plan.walls:
        if chosen("wall", w.id):
            w.a, w.b = pair(w.a), pair(w.b)
    for h in plan.hallways:
        if chosen("hallway", h.id):
            h.polygon = move(h.polygon)
            h.holes = [move(r) for r in h.holes]
            if h.axis is not None:
                h.axis = (pair(h.axis[0]), pair(h.axis[1]))
    for r in plan.rooms:
        if chosen("room", r.id):
            r.polygon = move(r.polygon)
            if r.circle is not None:
                cx, cy = pair((r.circle.cx, r.circle.cy))
                r.circle = Circle(cx, cy, r.circle.r)
    for e in plan.landmarks:
        if chosen("landmark", e.id):
            e.x, e.y = pair((e.x, e.y))
            e.phi = float(normalise_phi(e.phi + angle)) if angle != 0.0 else e.phi
    for c in plan.corners:
        if chosen("corner", c.id):
            c.x, c.y = pair((c.x, c.y))
