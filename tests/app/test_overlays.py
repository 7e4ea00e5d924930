"""Overlays stay pinned to the viewport while the map scrolls under them (issue 9, bug 4)."""

from __future__ import annotations

from PySide6.QtCore import QPoint, QRect
from PySide6.QtGui import QImage


def painted(window) -> QImage:
    """What the window's backing store holds now: what is on the screen, including
    pixels a scroll moved instead of painting again (``grab()`` would repaint all)."""
    return window.screen().grabWindow(window.winId()).toImage()


def bar_region(window) -> QRect:
    """The bottom-left corner of the canvas, where the scale bar sits, in window pixels."""
    vp = window.canvas.viewport()
    top_left = vp.mapTo(window, QPoint(0, vp.height() - 60))
    return QRect(top_left, QPoint(top_left.x() + 260, top_left.y() + 59))


def dark_pixels(image: QImage, rect: QRect) -> set[tuple[int, int]]:
    out = set()
    for x in range(rect.left(), rect.right()):
        for y in range(rect.top(), rect.bottom()):
            c = image.pixelColor(x, y)
            if c.red() + c.green() + c.blue() < 200:
                out.add((x - rect.left(), y - rect.top()))
    return out


def test_the_scale_bar_stays_put_while_the_map_pans(qtbot, qapp, window):
    for key in ("samples", "traces", "hallways", "rooms", "walls", "landmarks", "labels"):
        window.scene.set_layer_visible(key, False)  # nothing dark but the bar itself
    qapp.processEvents()
    region = bar_region(window)
    before = dark_pixels(painted(window), region)
    assert len(before) > 40  # the bar's filled half and its labels
    for dx, dy in ((90, -40), (-30, 25), (55, 10)):
        window.canvas.pan_by(dx, dy)
        qapp.processEvents()
        assert dark_pixels(painted(window), region) == before
    window.canvas.centerOn(window.scene.content_rect().center() + QPoint(7, 3))  # as on A
    qapp.processEvents()
    assert dark_pixels(painted(window), region) == before
