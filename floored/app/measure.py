"""The Measure tool: distance and angle between two points on the canvas.

Click a start and an end (or drag from one to the other); a third click starts a new
measurement. The line and its label are drawn in the scene (model metres, y up), so
they pan and zoom with the map; while the tool is on, clicks never select or move
anything.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from PySide6.QtCore import QObject, QPoint, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QFont, QFontMetricsF, QPainter, QPen
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsLineItem,
    QGraphicsScene,
    QStyleOptionGraphicsItem,
    QWidget,
)

from floored.app.items import IGNORE_TRANSFORMS, LayerRoot, MarkerItem

Z_MEASURE = 96
"""Above everything else on the canvas, grips included."""
COLOUR = QColor(196, 22, 110)
DRAG_PIXELS = 4
"""A press and release further apart than this (viewport pixels) measure the drag."""


@dataclass(frozen=True)
class Measurement:
    """From (ax, ay) to (bx, by), in model metres (y up)."""

    ax: float
    ay: float
    bx: float
    by: float

    @property
    def dx(self) -> float:
        return self.bx - self.ax

    @property
    def dy(self) -> float:
        return self.by - self.ay

    @property
    def distance(self) -> float:
        """Metres from start to end."""
        return math.hypot(self.dx, self.dy)

    @property
    def angle(self) -> float:
        """Degrees counter-clockwise from the +x axis, in (-180, 180]."""
        if self.distance == 0:
            return 0.0
        a = math.degrees(math.atan2(self.dy, self.dx))
        return 180.0 if a == -180.0 else a

    @property
    def bearing(self) -> float:
        """Degrees clockwise from the +y axis (plan north), in [0, 360)."""
        return (90.0 - self.angle) % 360.0

    def label(self) -> str:
        """The short text drawn beside the line."""
        return f"{self.distance:.2f} m · {self.angle:.1f}°"

    def text(self) -> str:
        """The status bar's sentence."""
        return (
            f"Measured {self.distance:.2f} m at {self.angle:.2f}° from the x axis "
            f"(bearing {self.bearing:.2f}° from plan north) · "
            f"Δx {self.dx:+.2f} m, Δy {self.dy:+.2f} m"
        )


class MeasureLabel(QGraphicsItem):
    """The measurement's text in a small white box, upright and of constant size,
    just above the middle of the line and turned with it."""

    def __init__(self, text: str, point: QPointF, angle: float = 0.0):
        super().__init__()
        self.setFlag(IGNORE_TRANSFORMS)
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.setPos(point)
        self.text = text
        self._font = QFont()
        self._font.setPointSizeF(9.5)
        self._font.setBold(True)
        fm = QFontMetricsF(self._font)
        w, h = fm.horizontalAdvance(text) + 14, fm.height() + 6
        # along the line, as CAD dimensions are, and never upside down: the view flips
        # y, so a line at ``angle`` degrees is turned -angle on screen
        readable = (angle + 90.0) % 180.0 - 90.0
        self.setRotation(-readable)
        self._box = QRectF(-w / 2, -h - 4, w, h)

    def boundingRect(self) -> QRectF:
        return self._box.adjusted(-1, -1, 1, 1)

    def paint(
        self, painter: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        painter.setPen(QPen(COLOUR, 1.2))
        painter.setBrush(QBrush(QColor(255, 255, 255)))
        painter.drawRoundedRect(self._box, 4, 4)
        painter.setFont(self._font)
        painter.setPen(QColor(40, 40, 44))
        painter.drawText(self._box, Qt.AlignmentFlag.AlignCenter, self.text)


class MeasureTool(QObject):
    """The tool's state and its drawing; the canvas feeds it the left button."""

    measured = Signal(str)
    """The status text of the measurement shown (while placing the end, and done)."""
    activeChanged = Signal(bool)

    def __init__(self, scene: QGraphicsScene, parent: QObject | None = None):
        super().__init__(parent)
        self.root = LayerRoot("measure", Z_MEASURE)
        scene.addItem(self.root)
        self.active = False
        self.start: QPointF | None = None
        self.end: QPointF | None = None
        self.placing = False
        """Whether the end follows the cursor (the start is set, the end is not)."""
        self._pressed_at: QPoint | None = None

    def set_active(self, on: bool) -> None:
        """Turn the tool on or off; off clears the measurement."""
        if on == self.active:
            return
        self.active = on
        self.clear()
        self.activeChanged.emit(on)

    def clear(self) -> None:
        """Forget and stop drawing the measurement."""
        self.start = self.end = None
        self.placing = False
        self._pressed_at = None
        self.root.clear()

    def measurement(self) -> Measurement | None:
        """The measurement shown, if any (while placing, to the cursor)."""
        if self.start is None or self.end is None:
            return None
        return Measurement(self.start.x(), self.start.y(), self.end.x(), self.end.y())

    # -- input (scene points in model metres, view points in viewport pixels)

    def press(self, point: QPointF, pixel: QPoint) -> None:
        """A left press: the end of the measurement being placed, or a new start."""
        if self.placing:
            self.end = QPointF(point)
            self.placing = False
            self._pressed_at = None
        else:
            self.start = QPointF(point)
            self.end = QPointF(point)
            self.placing = True
            self._pressed_at = QPoint(pixel)
        self._show()

    def move(self, point: QPointF) -> None:
        """The cursor moved: the end follows it while placing."""
        if self.placing:
            self.end = QPointF(point)
            self._show()

    def release(self, point: QPointF, pixel: QPoint) -> None:
        """A left release: ends a drag from the press; a click leaves the end placing."""
        start = self._pressed_at
        self._pressed_at = None
        if self.placing and start is not None:
            d = pixel - start
            if abs(d.x()) + abs(d.y()) > DRAG_PIXELS:
                self.end = QPointF(point)
                self.placing = False
                self._show()

    # -- drawing

    def _show(self) -> None:
        self.root.clear()
        m = self.measurement()
        if m is None:
            return
        pen = QPen(COLOUR, 2.0)
        pen.setCosmetic(True)
        if self.placing:
            pen.setStyle(Qt.PenStyle.DashLine)
        halo = QPen(QColor(255, 255, 255, 220), 4.5)  # reads over fills, walls and text
        halo.setCosmetic(True)
        for p in (halo, pen):
            line = QGraphicsLineItem(m.ax, m.ay, m.bx, m.by, self.root)
            line.setPen(p)
            line.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        for x, y in ((m.ax, m.ay), (m.bx, m.by)):
            marker = MarkerItem((x, y), "circle", QColor(255, 255, 255), COLOUR, size=7, width=1.6)
            marker.setParentItem(self.root)
        if m.distance > 0:
            middle = QPointF((m.ax + m.bx) / 2, (m.ay + m.by) / 2)
            MeasureLabel(m.label(), middle, m.angle).setParentItem(self.root)
        self.measured.emit(m.text())
