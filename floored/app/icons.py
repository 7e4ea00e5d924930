"""Toolbar icons drawn with QPainter: one consistent line style, no icon theme needed
(the offscreen platform and many desktops have none)."""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QIcon, QPainter, QPainterPath, QPen, QPixmap, QPolygonF

INK = QColor(55, 60, 70)
ACCENT = QColor(0, 120, 215)
GOOD = QColor(46, 140, 70)
BAD = QColor(190, 50, 40)
SIZE = 24


def _draw_open(p: QPainter) -> None:
    p.drawPolyline(
        QPolygonF(
            [
                QPointF(3, 18),
                QPointF(3, 6),
                QPointF(9, 6),
                QPointF(11, 8),
                QPointF(19, 8),
                QPointF(19, 11),
            ]
        )
    )
    p.drawPolygon(QPolygonF([QPointF(3, 18), QPointF(7, 11), QPointF(21, 11), QPointF(17, 18)]))


def _draw_save(p: QPainter) -> None:
    p.drawRoundedRect(QRectF(4, 4, 16, 16), 2, 2)
    p.drawRect(QRectF(8, 4, 8, 5))
    p.drawRect(QRectF(7, 13, 10, 7))


def _arrow(p: QPainter, mirror: bool) -> None:
    path = QPainterPath(QPointF(6, 10))
    path.cubicTo(QPointF(10, 5), QPointF(19, 6), QPointF(19, 13))
    path.cubicTo(QPointF(19, 17), QPointF(16, 19), QPointF(12, 19))
    if mirror:
        p.translate(SIZE, 0)
        p.scale(-1, 1)
    p.drawPath(path)
    p.drawPolyline(QPolygonF([QPointF(5, 4), QPointF(5, 10.5), QPointF(11.5, 10.5)]))


def _draw_fit(p: QPainter) -> None:
    for x, y, dx, dy in ((4, 4, 1, 1), (20, 4, -1, 1), (4, 20, 1, -1), (20, 20, -1, -1)):
        p.drawPolyline(QPolygonF([QPointF(x, y + 5 * dy), QPointF(x, y), QPointF(x + 5 * dx, y)]))
    p.drawRect(QRectF(9, 9, 6, 6))


def _lens(p: QPainter, plus: bool) -> None:
    p.drawEllipse(QPointF(10, 10), 6, 6)
    p.drawLine(QPointF(14.5, 14.5), QPointF(20, 20))
    p.drawLine(QPointF(7, 10), QPointF(13, 10))
    if plus:
        p.drawLine(QPointF(10, 7), QPointF(10, 13))


def _draw_run(p: QPainter) -> None:
    p.setBrush(QBrush(GOOD))
    p.setPen(QPen(GOOD, 1.6))
    p.drawPolygon(QPolygonF([QPointF(7, 4), QPointF(19, 12), QPointF(7, 20)]))


def _draw_stop(p: QPainter) -> None:
    p.setBrush(QBrush(BAD))
    p.setPen(QPen(BAD, 1.6))
    p.drawRoundedRect(QRectF(6, 6, 12, 12), 2, 2)


def _draw_accept(p: QPainter) -> None:
    p.setPen(QPen(GOOD, 2.6, c=Qt.PenCapStyle.RoundCap, j=Qt.PenJoinStyle.RoundJoin))
    p.drawPolyline(QPolygonF([QPointF(5, 12.5), QPointF(10, 17.5), QPointF(19, 6.5)]))


def _draw_reject(p: QPainter) -> None:
    p.setPen(QPen(BAD, 2.6, c=Qt.PenCapStyle.RoundCap))
    p.drawLine(QPointF(6, 6), QPointF(18, 18))
    p.drawLine(QPointF(18, 6), QPointF(6, 18))


def _draw_before_after(p: QPainter) -> None:
    p.drawRect(QRectF(3, 5, 18, 14))
    p.fillRect(QRectF(3, 5, 9, 14), QColor(55, 60, 70, 60))
    p.drawLine(QPointF(12, 3), QPointF(12, 21))


def _draw_measure(p: QPainter) -> None:
    p.save()
    p.translate(12, 12)
    p.rotate(-35)
    p.drawRoundedRect(QRectF(-10, -3.5, 20, 7), 1, 1)
    for i, x in enumerate(range(-7, 8, 3)):
        p.drawLine(QPointF(x, -3.5), QPointF(x, -0.5 if i % 2 else 0.5))
    p.restore()


DRAWERS: dict[str, Callable[[QPainter], None]] = {
    "open": _draw_open,
    "save": _draw_save,
    "undo": lambda p: _arrow(p, False),
    "redo": lambda p: _arrow(p, True),
    "fit": _draw_fit,
    "zoom-in": lambda p: _lens(p, True),
    "zoom-out": lambda p: _lens(p, False),
    "run": _draw_run,
    "stop": _draw_stop,
    "accept": _draw_accept,
    "reject": _draw_reject,
    "before-after": _draw_before_after,
    "measure": _draw_measure,
}


@cache
def icon(name: str) -> QIcon:
    """A named toolbar icon, drawn at 1x and 2x."""
    result = QIcon()
    for ratio in (1, 2):
        pix = QPixmap(SIZE * ratio, SIZE * ratio)
        pix.setDevicePixelRatio(ratio)
        pix.fill(Qt.GlobalColor.transparent)
        p = QPainter(pix)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        p.setPen(QPen(INK, 1.6, c=Qt.PenCapStyle.RoundCap, j=Qt.PenJoinStyle.RoundJoin))
        p.setBrush(Qt.BrushStyle.NoBrush)
        DRAWERS[name](p)
        p.end()
        result.addPixmap(pix)
    return result
