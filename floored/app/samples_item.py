"""Particle samples as one item that paints a cached raster, not one item per sample.

At 10^5-10^6 samples, QGraphicsItems per point or even QPainter.drawPoints are too slow.
The item splats the samples into an image with numpy (a histogram per pixel, turned into
translucent dots), at the view's current scale, for the visible area plus a margin. A
pan inside that margin only blits the cached image; a zoom renders once at the new scale.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF
from PySide6.QtGui import QColor, QImage, QPainter, QTransform
from PySide6.QtWidgets import QGraphicsItem, QStyleOptionGraphicsItem, QWidget

MAX_SIDE = 6000
"""Pixels; the cached raster never exceeds this on either side."""
MARGIN = 0.5
"""The raster covers the visible area plus this fraction of it on every side."""
LUT_SIZE = 48
"""Counts above this many samples per pixel look the same."""


class SamplesItem(QGraphicsItem):
    """All particle samples of a document, drawn as small translucent dots."""

    def __init__(
        self, x: np.ndarray, y: np.ndarray, colour: QColor, alpha: float = 0.35, dot: int = 2
    ):
        super().__init__()
        self._x = np.ascontiguousarray(x, dtype=np.float64)
        self._y = np.ascontiguousarray(y, dtype=np.float64)
        self._colour = colour
        self._alpha = alpha
        self._dot = dot
        if len(self._x):
            x0, x1 = float(self._x.min()), float(self._x.max())
            y0, y1 = float(self._y.min()), float(self._y.max())
            pad = 0.5
            self._bounds = QRectF(x0 - pad, y0 - pad, x1 - x0 + 2 * pad, y1 - y0 + 2 * pad)
        else:
            self._bounds = QRectF()
        self._cache: QImage | None = None
        self._cache_key: tuple[float, float, float, float] | None = None  # sx, sy, ox, oy
        self._cache_area = QRectF()
        self.renders = 0
        """How many rasters were made (for tests and the benchmark)."""
        self.setAcceptedMouseButtons(self.acceptedMouseButtons().NoButton)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemUsesExtendedStyleOption)

    def __len__(self) -> int:
        return len(self._x)

    def boundingRect(self) -> QRectF:
        return self._bounds

    def paint(
        self, painter: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        if not len(self._x):
            return
        t = painter.worldTransform()
        inverse, ok = t.inverted()
        if not ok:
            return
        device = QRectF(widget.rect()) if widget is not None else t.mapRect(self._bounds)
        visible = inverse.mapRect(device).intersected(self._bounds)
        if visible.isEmpty():
            return
        if not self._cache_valid(t, visible):
            self._render(t, visible)
        assert self._cache is not None
        # Draw in device pixels: the raster was made at exactly this scale.
        corner = t.map(self._cache_origin())
        painter.save()
        painter.resetTransform()
        painter.drawImage(QPointF(round(corner.x()), round(corner.y())), self._cache)
        painter.restore()

    # -- the raster

    def _cache_origin(self) -> QPointF:
        """The model point at the raster's top-left pixel corner."""
        assert self._cache_key is not None
        sx, sy = self._cache_key[0], self._cache_key[1]
        a = self._cache_area
        return QPointF(a.left() if sx > 0 else a.right(), a.bottom() if sy < 0 else a.top())

    def _cache_valid(self, t: QTransform, visible: QRectF) -> bool:
        if self._cache is None or self._cache_key is None:
            return False
        sx, sy = self._cache_key[0], self._cache_key[1]
        same_scale = abs(t.m11() - sx) <= 1e-9 * abs(sx) and abs(t.m22() - sy) <= 1e-9 * abs(sy)
        return same_scale and self._cache_area.contains(visible)

    def _render(self, t: QTransform, visible: QRectF) -> None:
        sx, sy = t.m11(), t.m22()
        mx, my = visible.width() * MARGIN, visible.height() * MARGIN
        area = visible.adjusted(-mx, -my, mx, my).intersected(self._bounds)
        if max(area.width() * abs(sx), area.height() * abs(sy)) > MAX_SIDE:
            area = visible  # no margin rather than a huge raster
        w = min(MAX_SIDE, max(1, int(np.ceil(area.width() * abs(sx))) + 1))
        h = min(MAX_SIDE, max(1, int(np.ceil(area.height() * abs(sy))) + 1))
        self._cache_area = area
        self._cache_key = (sx, sy, 0.0, 0.0)
        origin = self._cache_origin()
        col = np.floor((self._x - origin.x()) * sx).astype(np.int64)
        row = np.floor((self._y - origin.y()) * sy).astype(np.int64)
        inside = (col >= 0) & (col < w) & (row >= 0) & (row < h)
        counts = np.bincount(row[inside] * w + col[inside], minlength=w * h).reshape(h, w)
        if self._dot > 1:  # grow each splat into a dot of dot x dot pixels
            grown = counts.copy()
            for d in range(1, self._dot):
                grown[d:, :] += counts[:-d, :]
                grown[:, d:] += counts[:, :-d]
                grown[d:, d:] += counts[:-d, :-d]
            counts = grown
        self._cache = self._colourise(counts)
        self.renders += 1

    def _colourise(self, counts: np.ndarray) -> QImage:
        """Counts per pixel as premultiplied ARGB: opacity 1 - (1 - alpha)^count."""
        h, w = counts.shape
        argb = np.ascontiguousarray(self._lut()[np.minimum(counts, LUT_SIZE - 1)])
        image = QImage(argb.data, w, h, 4 * w, QImage.Format.Format_ARGB32_Premultiplied)
        return image.copy()  # detach from the numpy buffer

    def _lut(self) -> np.ndarray:
        """Premultiplied ARGB per count, 0 .. LUT_SIZE - 1."""
        n = np.arange(LUT_SIZE, dtype=np.float64)
        a = (np.minimum(1.0 - (1.0 - self._alpha) ** n, 0.9) * 255.0).astype(np.uint32)
        r = a * self._colour.red() // 255
        g = a * self._colour.green() // 255
        b = a * self._colour.blue() // 255
        return (a << 24) | (r << 16) | (g << 8) | b

    def invalidate(self) -> None:
        """Drop the cached raster (e.g. after the colour changed)."""
        self._cache = None
        self.update()
