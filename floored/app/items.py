"""Small canvas items that keep a constant size on screen: layer roots, labels, markers.

Labels and markers ignore the view's transformations, so they stay upright (the view
flips y) and legible at every zoom; their position is still a point in model metres.
"""

from __future__ import annotations

import math

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QFont, QFontMetricsF, QPainter, QPainterPath, QPen
from PySide6.QtWidgets import QGraphicsItem, QStyleOptionGraphicsItem, QWidget

from floored.app import style

IGNORE_TRANSFORMS = QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations


class LayerRoot(QGraphicsItem):
    """The invisible parent of one layer's items: hiding it hides the layer."""

    def __init__(self, key: str, z: float):
        super().__init__()
        self.key = key
        self.setZValue(z)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemHasNoContents)

    def boundingRect(self) -> QRectF:
        return QRectF()

    def paint(
        self, painter: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        pass

    def clear(self) -> None:
        """Remove every child item."""
        scene = self.scene()
        for child in self.childItems():
            if scene is not None:
                scene.removeItem(child)
            else:
                child.setParentItem(None)


class LabelItem(QGraphicsItem):
    """Text centred on a model point, with a white halo so it reads over any fill."""

    def __init__(
        self,
        text: str,
        point: tuple[float, float],
        size: float = 9.0,
        bold: bool = False,
        colour: QColor = style.TEXT,
        offset: tuple[float, float] = (0.0, 0.0),
    ):
        super().__init__()
        self.text = text
        self.setFlag(IGNORE_TRANSFORMS)
        self.setPos(QPointF(*point))
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        font = QFont()
        font.setPointSizeF(size)
        font.setBold(bold)
        metrics = QFontMetricsF(font)
        width = metrics.horizontalAdvance(text)
        x = offset[0] - width / 2 if offset[0] == 0 else offset[0]
        y = offset[1] + (metrics.ascent() - metrics.descent()) / 2
        self._path = QPainterPath()
        self._path.addText(QPointF(x, y), font, text)
        self._colour = colour
        self._rect = self._path.boundingRect().adjusted(-3, -3, 3, 3)

    def boundingRect(self) -> QRectF:
        return self._rect

    def paint(
        self, painter: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        halo = QPen(style.HALO, 3.0)
        halo.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
        painter.strokePath(self._path, halo)
        painter.fillPath(self._path, QBrush(self._colour))


class MarkerItem(QGraphicsItem):
    """A point symbol of constant pixel size, optionally with an orientation tick.

    ``symbol``: square, diamond, circle, ring, cross or plus; ``phi`` (radians, model
    frame, y up) draws a tick along a wall orientation through the point.
    """

    def __init__(
        self,
        point: tuple[float, float],
        symbol: str,
        fill: QColor | None,
        stroke: QColor,
        size: float = 8.0,
        phi: float | None = None,
        width: float = 1.2,
        tick: float = 9.0,
    ):
        super().__init__()
        self.setFlag(IGNORE_TRANSFORMS)
        self.setPos(QPointF(*point))
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.symbol, self.size, self.phi = symbol, size, phi
        self._fill, self._stroke, self._width, self._tick = fill, stroke, width, tick
        r = max(size / 2, tick if phi is not None else 0) + width + 1
        self._rect = QRectF(-r, -r, 2 * r, 2 * r)

    def boundingRect(self) -> QRectF:
        return self._rect

    def shape(self) -> QPainterPath:
        path = QPainterPath()
        path.addEllipse(QPointF(0, 0), self.size / 2 + 2, self.size / 2 + 2)
        return path

    def paint(
        self, painter: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        pen = QPen(self._stroke, self._width)
        if self.phi is not None:  # local frame is screen-aligned: y down
            dx, dy = math.cos(self.phi) * self._tick, -math.sin(self.phi) * self._tick
            painter.setPen(QPen(self._stroke, 1.6))
            painter.drawLine(QPointF(-dx, -dy), QPointF(dx, dy))
        painter.setPen(pen)
        painter.setBrush(QBrush(self._fill) if self._fill is not None else Qt.BrushStyle.NoBrush)
        s = self.size / 2
        if self.symbol == "square":
            painter.drawRect(QRectF(-s, -s, 2 * s, 2 * s))
        elif self.symbol == "diamond":
            path = QPainterPath(QPointF(0, -s * 1.2))
            for x, y in ((s * 1.2, 0), (0, s * 1.2), (-s * 1.2, 0)):
                path.lineTo(x, y)
            path.closeSubpath()
            painter.drawPath(path)
        elif self.symbol in ("circle", "ring"):
            if self.symbol == "ring":
                painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawEllipse(QPointF(0, 0), s, s)
        elif self.symbol == "cross":
            painter.drawLine(QPointF(-s, -s), QPointF(s, s))
            painter.drawLine(QPointF(-s, s), QPointF(s, -s))
        elif self.symbol == "plus":
            painter.drawLine(QPointF(-s, 0), QPointF(s, 0))
            painter.drawLine(QPointF(0, -s), QPointF(0, s))
