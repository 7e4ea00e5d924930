"""The map view: zoom about the cursor, pan, fit, a metre grid and a scale bar pinned to
the viewport.

Model coordinates are metres with y up; the view's transform is scale(s, -s), so scene
coordinates are model coordinates and only constant-size items (labels, markers) need
to keep themselves upright.
"""

from __future__ import annotations

import math

from PySide6.QtCore import QPoint, QPointF, QRect, QRectF, Qt, Signal
from PySide6.QtGui import (
    QColor,
    QFont,
    QFontMetrics,
    QKeyEvent,
    QMouseEvent,
    QPainter,
    QPaintEvent,
    QPen,
    QResizeEvent,
    QTransform,
    QWheelEvent,
)
from PySide6.QtWidgets import QFrame, QGraphicsView, QRubberBand, QWidget

from floored.app import style
from floored.app.layers import MapScene
from floored.app.measure import MeasureTool

MIN_SCALE, MAX_SCALE = 0.2, 4000.0
"""Pixels per metre."""
WHEEL_STEP = 1.0015
"""Zoom factor per eighth of a degree of wheel rotation (a notch of 15 degrees: ~1.2x)."""
SCENE_MARGIN = 2000.0
"""Metres of room to pan around the floor."""
GRID_STEPS = (0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0)
SCALE_BAR_STEPS = (0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000)


class MapCanvas(QGraphicsView):
    """A QGraphicsView for a :class:`MapScene`, navigated like a CAD or GIS canvas."""

    cursorMoved = Signal(float, float)
    """Model coordinates (metres, y up) under the mouse."""
    scaleChanged = Signal(float)
    """Pixels per metre."""
    areaSelected = Signal(QRectF, bool)
    """A rubber band was dragged over empty canvas: the model rectangle, and whether
    Shift or Ctrl was held (add to the selection)."""

    def __init__(self, scene: MapScene, parent: QWidget | None = None):
        super().__init__(scene, parent)
        self.map_scene = scene
        self.setRenderHints(QPainter.RenderHint.Antialiasing | QPainter.RenderHint.TextAntialiasing)
        self.setFrameShape(QFrame.Shape.NoFrame)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setTransformationAnchor(QGraphicsView.ViewportAnchor.NoAnchor)
        self.setResizeAnchor(QGraphicsView.ViewportAnchor.AnchorViewCenter)
        self.setViewportUpdateMode(QGraphicsView.ViewportUpdateMode.SmartViewportUpdate)
        self.setDragMode(QGraphicsView.DragMode.NoDrag)
        self.setMouseTracking(True)
        self.viewport().setMouseTracking(True)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setTransform(QTransform.fromScale(10.0, -10.0))
        self._pan_from: QPoint | None = None
        self._band_from: QPoint | None = None
        self._band = QRubberBand(QRubberBand.Shape.Rectangle, self.viewport())
        self._space = False
        self.scale_bar = ScaleBar(self)
        self.north_arrow = NorthArrow(self)
        self.measure = MeasureTool(scene, self)
        """The Measure tool: while it is on, the left button measures (see :mod:`measure`)."""
        self.measure.activeChanged.connect(self._on_measure_active)  # a method: no cycle
        self.update_scene_rect()

    # -- geometry

    @property
    def pixels_per_metre(self) -> float:
        return abs(self.transform().m11())

    def update_scene_rect(self) -> None:
        """Let the view pan well beyond the floor."""
        r = self.map_scene.content_rect()
        m = SCENE_MARGIN + max(r.width(), r.height())
        self.setSceneRect(r.adjusted(-m, -m, m, m))

    def set_scale(self, s: float) -> None:
        """Set pixels per metre, keeping the view centre and the y flip."""
        s = min(MAX_SCALE, max(MIN_SCALE, s))
        centre = self.mapToScene(self.viewport().rect().center())
        self.setTransform(QTransform.fromScale(s, -s))
        self.centerOn(centre)
        self._scale_changed()

    def fit(self, rect: QRectF | None = None, margin: float = 0.06) -> None:
        """Frame ``rect`` (model metres; default the whole floor) in the view."""
        rect = rect if rect is not None else self.map_scene.content_rect()
        vw, vh = max(1, self.viewport().width()), max(1, self.viewport().height())
        w, h = max(rect.width(), 1e-3), max(rect.height(), 1e-3)
        s = min(vw / w, vh / h) * (1 - 2 * margin)
        s = min(MAX_SCALE, max(MIN_SCALE, s))
        self.setTransform(QTransform.fromScale(s, -s))
        self.centerOn(rect.center())
        self._scale_changed()

    def frame(self, rect: QRectF, min_span: float = 14.0) -> None:
        """Bring a proposal or element into view without losing the floor: nothing
        moves when it is in view already; when it fits at this zoom the view pans just
        enough to show it and keeps the zoom; only a selection larger than the view
        zooms out to fit it (never closer than ``min_span`` metres across)."""
        visible = self.visible_rect()
        pad = max(visible.width(), visible.height()) * 0.04
        inner = visible.adjusted(pad, pad, -pad, -pad)
        if all(_shift(*span) == 0.0 for span in _spans(rect, inner)):
            return  # in view already (a point too, which QRectF.contains never holds)
        if rect.width() <= inner.width() and rect.height() <= inner.height():
            dx = _shift(rect.left(), rect.right(), inner.left(), inner.right())
            dy = _shift(rect.top(), rect.bottom(), inner.top(), inner.bottom())
            centre = visible.center()
            self.centerOn(QPointF(centre.x() + dx, centre.y() + dy))
            return
        span = max(rect.width(), rect.height(), min_span)
        target = QRectF(rect.center().x() - span / 2, rect.center().y() - span / 2, span, span)
        self.fit(target.adjusted(-span * 0.15, -span * 0.15, span * 0.15, span * 0.15), margin=0)

    def zoom_to(self, rect: QRectF, margin: float = 0.3, min_span: float = 24.0) -> None:
        """Zoom to ``rect`` (a problem's bounds) with ``margin`` of its size on every
        side, never closer than ``min_span`` metres across (a door is a point)."""
        span = max(rect.width(), rect.height())
        pad = max(span * margin, (min_span - span) / 2, 0.0)
        self.fit(rect.adjusted(-pad, -pad, pad, pad), margin=0)

    def visible_rect(self) -> QRectF:
        """The model rectangle shown in the viewport."""
        return self.mapToScene(self.viewport().rect()).boundingRect()

    def zoom_by(self, factor: float, anchor: QPointF | None = None) -> None:
        """Zoom by ``factor`` about ``anchor`` (viewport pixels; default the centre): the
        model point under the anchor stays under it."""
        vc = QPointF(self.viewport().rect().center())
        anchor = anchor if anchor is not None else vc
        s = min(MAX_SCALE, max(MIN_SCALE, self.pixels_per_metre * factor))
        if abs(s - self.pixels_per_metre) < 1e-12:
            return
        before = self.mapToScene(anchor.toPoint())
        self.setTransform(QTransform.fromScale(s, -s))
        self.centerOn(
            QPointF(before.x() + (vc.x() - anchor.x()) / s, before.y() - (vc.y() - anchor.y()) / s)
        )
        self._scale_changed()

    def pan_by(self, dx: int, dy: int) -> None:
        """Move the view contents by (dx, dy) pixels."""
        h, v = self.horizontalScrollBar(), self.verticalScrollBar()
        h.setValue(h.value() - dx)
        v.setValue(v.value() - dy)

    def _scale_changed(self) -> None:
        self.map_scene.set_scale(self.pixels_per_metre)
        self.scaleChanged.emit(self.pixels_per_metre)
        self.scale_bar.place()
        self.viewport().update()

    # -- input

    def wheelEvent(self, event: QWheelEvent) -> None:
        delta = event.angleDelta().y() or event.pixelDelta().y()
        if delta:
            self.zoom_by(WHEEL_STEP**delta, event.position())
        event.accept()

    def mousePressEvent(self, event: QMouseEvent) -> None:
        pans = event.button() in (Qt.MouseButton.MiddleButton, Qt.MouseButton.RightButton) or (
            event.button() == Qt.MouseButton.LeftButton and self._space
        )
        if pans:
            self._pan_from = event.position().toPoint()
            self.viewport().setCursor(Qt.CursorShape.ClosedHandCursor)
            event.accept()
            return
        if self.measure.active:  # measuring never selects or moves anything
            if event.button() == Qt.MouseButton.LeftButton:
                pixel = event.position().toPoint()
                self.measure.press(self.mapToScene(pixel), pixel)
            event.accept()
            return
        if event.button() == Qt.MouseButton.LeftButton and not self._grabbable(event):
            self._band_from = event.position().toPoint()  # empty canvas: a rubber band
        super().mousePressEvent(event)

    def _grabbable(self, event: QMouseEvent) -> bool:
        """Whether an item under the cursor takes the left button (rooms, walls, grips)."""
        return any(
            item.acceptedMouseButtons() & Qt.MouseButton.LeftButton
            for item in self.items(event.position().toPoint())
        )

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        p = self.mapToScene(event.position().toPoint())
        self.cursorMoved.emit(p.x(), p.y())
        if self._pan_from is not None:
            now = event.position().toPoint()
            d = now - self._pan_from
            self._pan_from = now
            self.pan_by(d.x(), d.y())
            event.accept()
            return
        if self.measure.active:
            self.measure.move(p)
            event.accept()
            return
        if self._band_from is not None:
            band = QRect(self._band_from, event.position().toPoint()).normalized()
            if self._band.isVisible() or band.width() + band.height() >= 6:
                self._band.setGeometry(band)
                self._band.show()
            event.accept()
            return
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:
        if self._band_from is not None:
            self._band_from = None
            if self._band.isVisible():
                self._band.hide()
                rect = self.mapToScene(self._band.geometry()).boundingRect()
                modifiers = event.modifiers() & (
                    Qt.KeyboardModifier.ShiftModifier | Qt.KeyboardModifier.ControlModifier
                )
                self.areaSelected.emit(rect, bool(modifiers))
                event.accept()
                return
        if self._pan_from is not None:
            self._pan_from = None
            self._restore_cursor()
            event.accept()
            return
        if self.measure.active:
            if event.button() == Qt.MouseButton.LeftButton:
                pixel = event.position().toPoint()
                self.measure.release(self.mapToScene(pixel), pixel)
            event.accept()
            return
        super().mouseReleaseEvent(event)

    def _on_measure_active(self, _on: bool) -> None:
        self._restore_cursor()

    def _restore_cursor(self) -> None:
        """The cursor when no button is held: a hand for Space, a cross for measuring."""
        if self._space:
            shape = Qt.CursorShape.OpenHandCursor
        elif self.measure.active:
            shape = Qt.CursorShape.CrossCursor
        else:
            shape = Qt.CursorShape.ArrowCursor
        self.viewport().setCursor(shape)

    def keyPressEvent(self, event: QKeyEvent) -> None:
        if event.key() == Qt.Key.Key_Space and not event.isAutoRepeat():
            self._space = True
            self.viewport().setCursor(Qt.CursorShape.OpenHandCursor)
            event.accept()
            return
        if event.key() == Qt.Key.Key_Space:
            event.accept()
            return
        super().keyPressEvent(event)

    def keyReleaseEvent(self, event: QKeyEvent) -> None:
        if event.key() == Qt.Key.Key_Space and not event.isAutoRepeat():
            self._space = False
            self._restore_cursor()
            event.accept()
            return
        super().keyReleaseEvent(event)

    def contextMenuEvent(self, event) -> None:  # noqa: ANN001 - right drag pans instead
        event.accept()

    # -- background and overlays

    def drawBackground(self, painter: QPainter, rect: QRectF) -> None:
        painter.fillRect(rect, style.BACKGROUND)
        s = self.pixels_per_metre
        step = next((g for g in GRID_STEPS if g * s >= 12), GRID_STEPS[-1])
        major = step * (5 if str(step)[0] in "125" and step * 5 * s < 400 else 2)
        for spacing, colour in ((step, style.GRID_MINOR), (major, style.GRID_MAJOR)):
            if spacing * s < 6:
                continue
            pen = QPen(colour, 1.0)
            pen.setCosmetic(True)
            painter.setPen(pen)
            x0 = math.floor(rect.left() / spacing) * spacing
            y0 = math.floor(rect.top() / spacing) * spacing
            lines_x = int((rect.right() - x0) / spacing) + 1
            lines_y = int((rect.bottom() - y0) / spacing) + 1
            if lines_x + lines_y > 2000:
                continue
            for i in range(lines_x):
                x = x0 + i * spacing
                painter.drawLine(QPointF(x, rect.top()), QPointF(x, rect.bottom()))
            for i in range(lines_y):
                y = y0 + i * spacing
                painter.drawLine(QPointF(rect.left(), y), QPointF(rect.right(), y))

    def grid_step(self) -> float:
        """Metres between minor grid lines at the current zoom."""
        s = self.pixels_per_metre
        return next((g for g in GRID_STEPS if g * s >= 12), GRID_STEPS[-1])

    def resizeEvent(self, event: QResizeEvent) -> None:
        super().resizeEvent(event)
        self.scale_bar.place()
        self.north_arrow.place()


def _spans(rect: QRectF, inner: QRectF) -> tuple[tuple[float, float, float, float], ...]:
    """(lo, hi, inner lo, inner hi) along x and along y, for :func:`_shift`."""
    return (
        (rect.left(), rect.right(), inner.left(), inner.right()),
        (rect.top(), rect.bottom(), inner.top(), inner.bottom()),
    )


def _shift(lo: float, hi: float, inner_lo: float, inner_hi: float) -> float:
    """How far to move a window [inner_lo, inner_hi] so that [lo, hi] (no longer than
    it) lies inside it: the least move, 0 when it is inside already."""
    if lo < inner_lo:
        return lo - inner_lo
    if hi > inner_hi:
        return hi - inner_hi
    return 0.0


class ScaleBar(QWidget):
    """The scale bar and grid step, pinned to the canvas's bottom-left corner.

    A child of the view, above its viewport, not of the viewport: a scroll moves the
    viewport's pixels (and its children) but never this widget, so it neither travels
    with the map nor leaves ghosts, and the map under it repaints by itself."""

    MARGIN = 10

    def __init__(self, canvas: MapCanvas):
        super().__init__(canvas)
        self.canvas = canvas
        self.setObjectName("scale_bar")
        self.setAttribute(Qt.WidgetAttribute.WA_TransparentForMouseEvents)
        self.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self._metres = 1.0
        self._length = 10.0

    def _label_font(self) -> QFont:
        font = QFont(self.font())
        font.setPointSizeF(max(7.5, font.pointSizeF() * 0.85))
        return font

    def place(self) -> None:
        """Size for the current zoom and sit in the viewport's bottom-left corner."""
        s = self.canvas.pixels_per_metre
        self._metres = next(
            (m for m in reversed(SCALE_BAR_STEPS) if m * s <= 160), SCALE_BAR_STEPS[0]
        )
        self._length = self._metres * s
        fm = QFontMetrics(self._label_font())
        label = fm.horizontalAdvance(f"{self._metres:g} m")
        grid = fm.horizontalAdvance(f"grid {self.canvas.grid_step():g} m")
        width = int(math.ceil(self._length + label / 2 + grid + 36))
        height = int(math.ceil(fm.height() + 22))
        vp = self.canvas.viewport().geometry()
        self.setGeometry(
            vp.left() + self.MARGIN, vp.bottom() - self.MARGIN - height + 1, width, height
        )
        self.raise_()
        self.update()

    def paintEvent(self, _event: QPaintEvent) -> None:
        painter = QPainter(self)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        painter.setPen(QPen(QColor(0, 0, 0, 40), 1.0))
        painter.setBrush(QColor(255, 255, 255))
        painter.drawRoundedRect(QRectF(self.rect()).adjusted(0.5, 0.5, -0.5, -0.5), 4, 4)
        font = self._label_font()
        painter.setFont(font)
        fm = painter.fontMetrics()
        dark = QColor(40, 40, 44)
        x, y = 10.0, self.height() - 8.0
        length = self._length
        painter.fillRect(QRectF(x, y - 5, length / 2, 5), dark)
        painter.setPen(QPen(dark, 1.2))
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.drawRect(QRectF(x, y - 5, length, 5))
        label = f"{self._metres:g} m"
        base = y - 9
        painter.drawText(QPointF(x - fm.horizontalAdvance("0") / 2, base), "0")
        painter.drawText(QPointF(x + length - fm.horizontalAdvance(label) / 2, base), label)
        painter.setPen(QColor(90, 90, 96))
        painter.drawText(
            QPointF(x + length + fm.horizontalAdvance(label) / 2 + 14, y),
            f"grid {self.canvas.grid_step():g} m",
        )
        painter.end()


class NorthArrow(QWidget):
    """A north arrow pinned to the canvas's top-right corner, turned by the document's
    georeference (hidden without one: the plan's +y is not north then). Pinned like
    :class:`ScaleBar`, a child of the view above its viewport."""

    MARGIN = 10
    SIZE = 46

    def __init__(self, canvas: MapCanvas):
        super().__init__(canvas)
        self.canvas = canvas
        self.setObjectName("north_arrow")
        self.setAttribute(Qt.WidgetAttribute.WA_TransparentForMouseEvents)
        self.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.bearing: float | None = None
        """Degrees clockwise from north to the plan's +y (``georef.rotation_deg``)."""
        self.setFixedSize(self.SIZE, self.SIZE + 14)
        self.hide()

    def set_bearing(self, bearing: float | None) -> None:
        """Point north for a plan whose +y is at ``bearing``; None hides the arrow."""
        self.bearing = bearing
        self.setVisible(bearing is not None)
        self.setToolTip(
            f"North · the plan's +y is at a bearing of {bearing:.1f}°"
            if bearing is not None
            else ""
        )
        self.place()
        self.update()

    def screen_angle(self) -> float:
        """Degrees clockwise on screen from up to north (0 without a georeference)."""
        return -(self.bearing or 0.0)

    def place(self) -> None:
        vp = self.canvas.viewport().geometry()
        self.move(vp.right() - self.MARGIN - self.width() + 1, vp.top() + self.MARGIN)
        self.raise_()

    def paintEvent(self, _event: QPaintEvent) -> None:
        painter = QPainter(self)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        r = self.SIZE / 2
        painter.setPen(QPen(QColor(0, 0, 0, 40), 1.0))
        painter.setBrush(QColor(255, 255, 255, 230))
        painter.drawEllipse(QPointF(r, r), r - 1, r - 1)
        painter.translate(r, r)
        painter.rotate(self.screen_angle())
        dark = QColor(40, 40, 44)
        tip, half = r - 6, 7.0
        painter.setPen(QPen(dark, 1.2))
        painter.setBrush(dark)
        painter.drawPolygon([QPointF(0, -tip), QPointF(half, tip * 0.55), QPointF(0, tip * 0.25)])
        painter.setBrush(QColor(255, 255, 255))
        painter.drawPolygon([QPointF(0, -tip), QPointF(-half, tip * 0.55), QPointF(0, tip * 0.25)])
        painter.resetTransform()
        font = QFont(self.font())
        font.setBold(True)
        painter.setFont(font)
        painter.setPen(dark)
        painter.drawText(QRectF(0, self.SIZE - 2, self.SIZE, 16), Qt.AlignmentFlag.AlignCenter, "N")
        painter.end()
