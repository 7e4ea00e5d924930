"""Presentation plan backend (QPainter): the PNG plan and, with the same code, the SVG.

The only module of floored.export that imports PySide6; the package imports it lazily,
when a PNG plan or an SVG is asked for. One painter code path draws on a QImage (PNG)
or a QSvgGenerator (SVG), so both files show the same drawing: filled hallways and
rooms, walls, doors with their swing, landmarks, room labels, and a legend strip under
the map with a scale bar, the north arrow (turned by the document's georef) and a title.

The map is drawn in world metres through one QTransform (y up); text, the scale bar and
the north arrow are drawn in pixels, so they stay legible at any resolution.
"""

from __future__ import annotations

import math
import os
import re

import numpy as np
from PySide6.QtCore import QBuffer, QByteArray, QIODevice, QPointF, QRectF, QSize, Qt
from PySide6.QtGui import (
    QBrush,
    QColor,
    QFont,
    QFontMetricsF,
    QGuiApplication,
    QImage,
    QPaintDevice,
    QPainter,
    QPainterPath,
    QPen,
    QPolygonF,
    QTransform,
)
from PySide6.QtSvg import QSvgGenerator

from floored.errors import InputError
from floored.export.backend import Backend
from floored.export.drawing import Scene, door_shape, render
from floored.export.frame import Frame, check_size, make_frame
from floored.export.layers import RGB, STYLES, WALL, Style
from floored.export.primitives import Circle, Door, Line, Point, Polygon, Polyline, Text

FONT_FAMILY = "DejaVu Sans"
MIN_LABEL_PX = 11.0
"""Room labels are never drawn smaller than this many pixels, whatever the resolution."""
LABEL_SCALE = 1.6
"""A presentation plan is viewed whole, not plotted at 1:100: its labels are drawn this
much taller than the CAD annotation height (0.25 m becomes 0.4 m)."""
LEGEND_PX = 72
"""Height of the legend strip below the map, in pixels (before the size factor)."""
MIN_WIDTH_PX = 420
"""The frame is widened to at least this, so the legend always fits."""
MARKER = 0.15
"""Radius of a landmark marker, metres (at least 3 pixels)."""
BACKGROUND = (255, 255, 255)

_app: QGuiApplication | None = None


def ensure_app() -> None:
    """Make sure a QGuiApplication exists (fonts need one); headless when there is no display."""
    global _app
    if QGuiApplication.instance() is not None:
        return
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    _app = QGuiApplication([])


def _color(rgb: RGB) -> QColor:
    return QColor(*rgb)


def _poly(points: np.ndarray) -> QPolygonF:
    return QPolygonF([QPointF(float(x), float(y)) for x, y in points])


class QtPlanBackend(Backend):
    """Paints a scene on any QPaintDevice of the frame's size plus the legend strip."""

    def __init__(self, device: QPaintDevice, frame: Frame, legend_px: int) -> None:
        self.device, self.frame, self.legend_px = device, frame, legend_px
        self.painter = QPainter()

    # -- set-up -----------------------------------------------------------------------
    def begin(self, scene: Scene) -> None:
        self.scene = scene
        p = self.painter
        if not p.begin(self.device):
            raise InputError("could not start painting the plan")
        p.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        p.setRenderHint(QPainter.RenderHint.TextAntialiasing, True)
        f = self.frame
        total_h = f.height + self.legend_px
        p.fillRect(QRectF(0, 0, f.width, total_h), _color(BACKGROUND))
        self.world = QTransform(1 / f.res, 0, 0, -1 / f.res, -f.x0 / f.res, f.ytop / f.res)
        p.setClipRect(QRectF(0, 0, f.width, f.height))
        p.setTransform(self.world)

    def _pen(self, style: Style) -> QPen:
        if style.stroke is None:
            return QPen(Qt.PenStyle.NoPen)
        pen = QPen(_color(style.stroke), max(style.width, self.frame.res))
        pen.setCapStyle(Qt.PenCapStyle.FlatCap)
        pen.setJoinStyle(Qt.PenJoinStyle.MiterJoin)
        if style.dash:
            width = pen.widthF()
            pen.setDashPattern([max(v / width, 0.5) for v in style.dash])
        return pen

    def _brush(self, style: Style) -> QBrush:
        return QBrush(_color(style.fill)) if style.fill else QBrush(Qt.BrushStyle.NoBrush)

    # -- primitives ---------------------------------------------------------------------
    def draw_polygon(self, item: Polygon) -> None:
        path = QPainterPath()
        path.setFillRule(Qt.FillRule.OddEvenFill)
        for ring in (item.exterior, *item.holes):
            if len(ring) >= 3:
                path.addPolygon(_poly(ring))
                path.closeSubpath()
        self.painter.setPen(self._pen(item.style))
        self.painter.setBrush(self._brush(item.style))
        self.painter.drawPath(path)

    def draw_polyline(self, item: Polyline) -> None:
        self.painter.setPen(self._pen(item.style))
        self.painter.setBrush(Qt.BrushStyle.NoBrush)
        poly = _poly(item.points)
        if item.closed:
            self.painter.drawPolygon(poly)
        else:
            self.painter.drawPolyline(poly)

    def draw_line(self, item: Line) -> None:
        pen = self._pen(item.style)
        pen.setCapStyle(Qt.PenCapStyle.SquareCap)
        self.painter.setPen(pen)
        self.painter.drawLine(QPointF(*item.a), QPointF(*item.b))

    def draw_circle(self, item: Circle) -> None:
        self.painter.setPen(self._pen(item.style))
        self.painter.setBrush(self._brush(item.style))
        self.painter.drawEllipse(QPointF(*item.center), item.radius, item.radius)

    def draw_door(self, item: Door) -> None:
        shape, p = door_shape(item), self.painter
        # The doorway is a gap in the wall: paint it in the background colour first.
        gap = QPen(_color(BACKGROUND), 1.2 * STYLES[WALL].width)
        gap.setCapStyle(Qt.PenCapStyle.FlatCap)
        p.setPen(gap)
        p.drawLine(QPointF(*shape.opening[0]), QPointF(*shape.opening[1]))
        pen = self._pen(item.style)
        p.setPen(pen)
        p.setBrush(Qt.BrushStyle.NoBrush)
        p.drawLine(QPointF(*shape.leaf[0]), QPointF(*shape.leaf[1]))
        thin = QPen(pen)
        thin.setWidthF(max(pen.widthF() / 2, self.frame.res))
        p.setPen(thin)
        p.drawPolyline(_poly(shape.swing))

    def draw_point(self, item: Point) -> None:
        r = max(MARKER, 3 * self.frame.res)
        self.painter.setPen(self._pen(item.style))
        fill = item.style.fill if item.kind == "poster" else BACKGROUND
        self.painter.setBrush(QBrush(_color(fill or BACKGROUND)))
        self.painter.drawEllipse(QPointF(*item.at), r, r)

    def draw_text(self, item: Text) -> None:
        p = self.painter
        px = max(MIN_LABEL_PX, LABEL_SCALE * item.height / self.frame.res)
        font = QFont(FONT_FAMILY)
        font.setPixelSize(max(1, round(px)))
        metrics = QFontMetricsF(font)
        at = self.world.map(QPointF(*item.at))
        line_h = metrics.height()
        width = max(metrics.horizontalAdvance(s) for s in item.lines) + 4
        box = QRectF(
            at.x() - width / 2,
            at.y() - line_h * len(item.lines) / 2,
            width,
            line_h * len(item.lines),
        )
        p.save()
        p.resetTransform()
        p.setFont(font)
        p.setPen(_color(item.style.stroke or (0, 0, 0)))
        p.drawText(box, int(Qt.AlignmentFlag.AlignCenter), "\n".join(item.lines))
        p.restore()

    # -- legend -------------------------------------------------------------------------
    def finish(self) -> None:
        p = self.painter
        p.resetTransform()
        p.setClipping(False)
        draw_legend(p, self.frame, self.legend_px, self.scene)
        p.end()


def nice_length(max_m: float) -> float:
    """The longest 1, 2 or 5 times a power of ten that is at most ``max_m`` metres."""
    if max_m <= 0:
        return 1.0
    k = 10 ** math.floor(math.log10(max_m))
    return max(m * k for m in (1, 2, 5) if m * k <= max_m)


def draw_legend(p: QPainter, frame: Frame, height: int, scene: Scene) -> None:
    """The strip below the map: scale bar (left), title (middle), north arrow (right)."""
    top, w, k = frame.height, frame.width, height / LEGEND_PX
    p.fillRect(QRectF(0, top, w, height), _color(BACKGROUND))
    p.setPen(QPen(_color((160, 160, 160)), 1))
    p.drawLine(QPointF(0, top + 0.5), QPointF(w, top + 0.5))
    font = QFont(FONT_FAMILY)
    font.setPixelSize(round(12 * k))
    p.setFont(font)
    metrics = QFontMetricsF(font)
    # Scale bar: four alternating segments, at most a third of the width.
    pad = 12 * k
    length = nice_length((w / 3 - 2 * pad) * frame.res)
    bar_px = length / frame.res
    y_bar, bar_h = top + height * 0.55, 6 * k
    x = pad
    for i in range(4):
        seg = QRectF(x + i * bar_px / 4, y_bar, bar_px / 4, bar_h)
        p.setPen(QPen(_color((0, 0, 0)), 1))
        p.setBrush(_color((0, 0, 0)) if i % 2 == 0 else _color(BACKGROUND))
        p.drawRect(seg)
    for value, at in ((0.0, x), (length / 2, x + bar_px / 2), (length, x + bar_px)):
        label = f"{value:g} m" if value == length else f"{value:g}"
        tw = metrics.horizontalAdvance(label)
        p.drawText(QPointF(at - tw / 2, y_bar - 4 * k), label)
    # Title and resolution in the middle.
    title = scene.name or "floor plan"
    sub = f"1 px = {frame.res:g} m"
    p.drawText(
        QRectF(w / 3, top, w / 3, height), int(Qt.AlignmentFlag.AlignCenter), f"{title}\n{sub}"
    )
    draw_north_arrow(
        p, QPointF(w - pad - height * 0.4, top + height / 2), height * 0.24, scene.north, k
    )


def draw_north_arrow(p: QPainter, c: QPointF, r: float, north: float, k: float) -> None:
    """A half-filled arrow of length 2r centred at ``c`` pointing to ``north`` (radians
    CCW from +x in the map), with an N beyond its tip."""
    dx, dy = math.cos(north), -math.sin(north)  # screen y is down
    nx, ny = -dy, dx

    def at(along: float, across: float) -> QPointF:
        return QPointF(c.x() + dx * along + nx * across, c.y() + dy * along + ny * across)

    tip = at(r, 0)
    p.setPen(QPen(_color((0, 0, 0)), 1.2 * k))
    p.setBrush(_color((0, 0, 0)))
    p.drawPolygon(QPolygonF([tip, at(-r, r * 0.6), at(-r * 0.55, 0)]))
    p.setBrush(_color(BACKGROUND))
    p.drawPolygon(QPolygonF([tip, at(-r * 0.55, 0), at(-r, -r * 0.6)]))
    n_at = at(r + 9 * k, 0)
    p.drawText(
        QRectF(n_at.x() - 8 * k, n_at.y() - 8 * k, 16 * k, 16 * k),
        int(Qt.AlignmentFlag.AlignCenter),
        "N",
    )


def plan_frame(scene: Scene, resolution: float, margin: float) -> tuple[Frame, int]:
    """The plan's map frame (widened to fit the legend) and the legend strip's height."""
    frame = make_frame(scene.bounds, resolution, margin, min_width_px=MIN_WIDTH_PX)
    legend = round(LEGEND_PX * min(3.0, max(1.0, frame.width / 1500)))
    check_size(frame.width, frame.height + legend, resolution)
    return frame, legend


def render_plan_png(scene: Scene, resolution: float, margin: float) -> bytes:
    """The presentation plan as PNG bytes (pixels per metre set to print at 1:100)."""
    ensure_app()
    frame, legend = plan_frame(scene, resolution, margin)
    image = QImage(frame.width, frame.height + legend, QImage.Format.Format_RGB32)
    if image.isNull():
        raise InputError(
            f"not enough memory for a {frame.width} x {frame.height} image; raise --resolution"
        )
    dpm = round(100 / resolution)  # 1:100: a pixel of `resolution` m is resolution/100 m
    image.setDotsPerMeterX(dpm)
    image.setDotsPerMeterY(dpm)
    image.setText("Title", scene.name or "floor plan")
    image.setText("Software", "floored")
    render(scene, QtPlanBackend(image, frame, legend), visible_only=True)
    return _encode(image, "PNG")


def render_plan_svg(scene: Scene, resolution: float, margin: float) -> bytes:
    """The same plan as SVG bytes: a pixel unit is ``resolution`` m, sized for 1:100."""
    ensure_app()
    frame, legend = plan_frame(scene, resolution, margin)
    data = QByteArray()
    buffer = QBuffer(data)
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    gen = QSvgGenerator()
    gen.setOutputDevice(buffer)
    gen.setSize(QSize(frame.width, frame.height + legend))
    gen.setViewBox(QRectF(0, 0, frame.width, frame.height + legend))
    gen.setResolution(max(1, round(25.4 / (resolution * 10))))  # 1 px = res*10 mm: 1:100
    gen.setTitle(scene.name or "floor plan")
    gen.setDescription(f"floored floor plan; 1 unit = {resolution:g} m")
    render(scene, QtPlanBackend(gen, frame, legend), visible_only=True)
    buffer.close()
    return _exact_size(
        bytes(data.data()), frame.width * resolution * 10, (frame.height + legend) * resolution * 10
    )


def _exact_size(svg: bytes, width_mm: float, height_mm: float) -> bytes:
    """Set the SVG's width and height in mm exactly (QSvgGenerator rounds to whole dpi)."""
    head, sep, rest = svg.partition(b"viewBox")
    head = re.sub(rb'width="[^"]*"', f'width="{width_mm:.3f}mm"'.encode(), head, count=1)
    head = re.sub(rb'height="[^"]*"', f'height="{height_mm:.3f}mm"'.encode(), head, count=1)
    return head + sep + rest


def _encode(image: QImage, fmt: str) -> bytes:
    data = QByteArray()
    buffer = QBuffer(data)
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    if not image.save(buffer, fmt):
        raise InputError(f"could not encode the plan as {fmt}")
    buffer.close()
    return bytes(data.data())
