"""The typed primitives that the drawing walk emits and every backend draws.

All coordinates are metres in the document frame (x right, y up); angles are radians
counter-clockwise from +x. A primitive says what to draw, on which CAD layer, in which
plan style, and which map element it came from (``source``), so that tests can check
a backend against the map element by element.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from floored.export.layers import Style


@dataclass(frozen=True, eq=False)
class Polygon:
    """A closed area: exterior ring and interior rings (holes), neither closed."""

    layer: str
    source: str
    exterior: np.ndarray
    holes: tuple[np.ndarray, ...] = ()
    style: Style = field(default=Style())


@dataclass(frozen=True, eq=False)
class Polyline:
    """An open (or ``closed``) chain of points, e.g. a walking trace."""

    layer: str
    source: str
    points: np.ndarray
    closed: bool = False
    style: Style = field(default=Style())


@dataclass(frozen=True)
class Line:
    """A straight segment from ``a`` to ``b``."""

    layer: str
    source: str
    a: tuple[float, float]
    b: tuple[float, float]
    style: Style = field(default=Style())


@dataclass(frozen=True)
class Circle:
    """A circle (a circular room), filled like a polygon in the plan."""

    layer: str
    source: str
    center: tuple[float, float]
    radius: float
    style: Style = field(default=Style())


@dataclass(frozen=True)
class Door:
    """A door symbol of ``width`` centred at ``at``; ``angle`` turns its local +x.

    In the symbol's own frame the opening runs along x from -width/2 to +width/2, the
    hinge is at (-width/2, 0) and the leaf swings into +y, which the walk turns towards
    the room the door opens into.
    """

    layer: str
    source: str
    at: tuple[float, float]
    angle: float
    width: float
    style: Style = field(default=Style())


@dataclass(frozen=True)
class Point:
    """A point feature such as a poster; ``kind`` is the landmark kind."""

    layer: str
    source: str
    at: tuple[float, float]
    kind: str = "other"
    style: Style = field(default=Style())


@dataclass(frozen=True)
class Text:
    """Lines of text centred at ``at``, ``height`` metres tall per line.

    ``fields`` are (tag, value) pairs a CAD backend keeps as the label's attributes (a
    room tag's NUMBER, NAME, USE and AREA); the raster backends draw only ``lines``.
    """

    layer: str
    source: str
    at: tuple[float, float]
    lines: tuple[str, ...]
    height: float
    style: Style = field(default=Style())
    fields: tuple[tuple[str, str], ...] = ()


Primitive = Polygon | Polyline | Line | Circle | Door | Point | Text
