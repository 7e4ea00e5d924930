"""Model and shapely geometry as QPainterPaths, in model metres (the view flips y)."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QPainterPath, QPolygonF
from shapely.geometry import LineString, Point
from shapely.geometry.base import BaseGeometry
from shapely.ops import unary_union

from floored.geometry import ring_polygon
from floored.model import FloorMap


def polygon_f(points: np.ndarray, close: bool = True) -> QPolygonF:
    """An (N, 2) array as a QPolygonF (closed when ``close``)."""
    pts = [QPointF(float(x), float(y)) for x, y in np.asarray(points, dtype=np.float64)]
    if close and pts and pts[0] != pts[-1]:
        pts.append(pts[0])
    return QPolygonF(pts)


def ring_path(ring: np.ndarray, holes: Iterable[np.ndarray] = ()) -> QPainterPath:
    """A filled area with holes (odd-even fill)."""
    path = QPainterPath()
    path.setFillRule(Qt.FillRule.OddEvenFill)
    path.addPolygon(polygon_f(ring))
    path.closeSubpath()
    for hole in holes:
        path.addPolygon(polygon_f(hole))
        path.closeSubpath()
    return path


def polyline_path(points: np.ndarray) -> QPainterPath:
    """An open line through ``points``."""
    path = QPainterPath()
    path.addPolygon(polygon_f(points, close=False))
    return path


def geometry_path(geom: BaseGeometry | None) -> QPainterPath:
    """Any shapely geometry's lines and areas as one path (points are left out: they
    are drawn as markers of constant size, see :func:`geometry_points`)."""
    path = QPainterPath()
    path.setFillRule(Qt.FillRule.OddEvenFill)
    if geom is None or geom.is_empty:
        return path
    kind = geom.geom_type
    if kind == "Polygon":
        path.addPath(
            ring_path(
                np.asarray(geom.exterior.coords)[:-1],
                [np.asarray(r.coords)[:-1] for r in geom.interiors],
            )
        )
    elif kind in ("LineString", "LinearRing"):
        path.addPath(polyline_path(np.asarray(geom.coords)))
    elif hasattr(geom, "geoms"):
        for part in geom.geoms:
            path.addPath(geometry_path(part))
    return path


def geometry_points(geom: BaseGeometry | None) -> list[tuple[float, float]]:
    """The point parts of a shapely geometry."""
    if geom is None or geom.is_empty:
        return []
    if geom.geom_type == "Point":
        return [(float(geom.x), float(geom.y))]
    if hasattr(geom, "geoms"):
        return [p for part in geom.geoms for p in geometry_points(part)]
    return []


def geometry_rect(geom: BaseGeometry | None) -> QRectF | None:
    """The bounds of a geometry as a QRectF in metres (None when empty)."""
    if geom is None or geom.is_empty:
        return None
    x0, y0, x1, y1 = geom.bounds
    return QRectF(x0, y0, x1 - x0, y1 - y0)


def objects_geometry(fmap: FloorMap, ids: tuple[str, ...]) -> BaseGeometry | None:
    """Where a proposal without geometry points: the plan elements it names."""
    wanted = set(ids)
    parts: list[BaseGeometry] = []
    parts += [ring_polygon(r.polygon) for r in fmap.rooms if r.id in wanted]
    parts += [ring_polygon(h.polygon, h.holes) for h in fmap.hallways if h.id in wanted]
    parts += [LineString([w.a, w.b]) for w in fmap.walls if w.id in wanted]
    parts += [Point(e.x, e.y) for e in fmap.landmarks if e.id in wanted]
    parts += [Point(c.x, c.y) for c in fmap.corners if c.id in wanted]
    return unary_union(parts) if parts else None
