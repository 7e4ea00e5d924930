"""Canvas navigation and drawing: zoom about the cursor, pan, fit, y up, the layers."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QColor, QImage
from PySide6.QtTest import QTest

from floored.app.canvas import MapCanvas
from floored.app.layers import MapScene
from floored.app.samples_item import SamplesItem


def wheel(widget, pos: QPoint, delta: int) -> None:
    from PySide6.QtCore import QPointF as P
    from PySide6.QtGui import QWheelEvent
    from PySide6.QtWidgets import QApplication

    event = QWheelEvent(
        P(pos),
        P(widget.mapToGlobal(pos)),
        QPoint(0, 0),
        QPoint(0, delta),
        Qt.MouseButton.NoButton,
        Qt.KeyboardModifier.NoModifier,
        Qt.ScrollPhase.NoScrollPhase,
        False,
    )
    QApplication.sendEvent(widget, event)


def test_a_floor_opened_after_one_far_away_is_framed_alone(window, raw_doc):
    """A survey in site coordinates opened after the lab: Fit frames the new floor only,
    not the old plan still in the scene while the new data is drawn."""
    from floored.io.native import document_to_dict, parse_document
    from floored.sim.rewrite import turned

    far = parse_document(turned(document_to_dict(raw_doc), 17.0, (500_000.0, 5_400_000.0)))
    window.open_document(far, None, "site.floored.json")
    window.fit()
    floor = window.scene.content_rect()
    assert floor.left() > 499_000 and floor.top() > 5_399_000
    assert floor.width() < 500 and floor.height() < 500
    assert window.canvas.visible_rect().contains(floor)
    assert window.canvas.pixels_per_metre > 2.0


def test_fit_frames_the_floor(window):
    canvas = window.canvas
    floor = window.scene.content_rect()
    visible = canvas.visible_rect()
    assert visible.contains(floor)
    assert floor.width() / visible.width() > 0.8 or floor.height() / visible.height() > 0.8
    assert canvas.transform().m22() < 0 < canvas.transform().m11()  # y up


def test_wheel_zooms_about_the_cursor(window):
    canvas = window.canvas
    pos = QPoint(200, 150)
    under = canvas.mapToScene(pos)
    s = canvas.pixels_per_metre
    wheel(canvas.viewport(), pos, 120)
    assert canvas.pixels_per_metre == pytest.approx(s * 1.0015**120)
    after = canvas.mapToScene(pos)
    assert abs(after.x() - under.x()) < 1.5 / canvas.pixels_per_metre
    assert abs(after.y() - under.y()) < 1.5 / canvas.pixels_per_metre
    wheel(canvas.viewport(), pos, -240)
    assert canvas.pixels_per_metre < s


def test_pan_with_middle_and_right_drag_and_space(qtbot, window):
    canvas = window.canvas
    vp = canvas.viewport()
    for button in (Qt.MouseButton.MiddleButton, Qt.MouseButton.RightButton):
        before = canvas.mapToScene(QPoint(300, 300))
        QTest.mousePress(vp, button, Qt.KeyboardModifier.NoModifier, QPoint(300, 300))
        QTest.mouseMove(vp, QPoint(340, 320))
        QTest.mouseRelease(vp, button, Qt.KeyboardModifier.NoModifier, QPoint(340, 320))
        now = canvas.mapToScene(QPoint(340, 320))
        assert now.x() == pytest.approx(before.x(), abs=1e-6)
        assert now.y() == pytest.approx(before.y(), abs=1e-6)
    before = canvas.mapToScene(QPoint(300, 300))
    canvas.setFocus()
    QTest.keyPress(canvas, Qt.Key.Key_Space)
    QTest.mousePress(
        vp, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(300, 300)
    )
    QTest.mouseMove(vp, QPoint(260, 310))
    QTest.mouseRelease(
        vp, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(260, 310)
    )
    QTest.keyRelease(canvas, Qt.Key.Key_Space)
    now = canvas.mapToScene(QPoint(260, 310))
    assert (now.x(), now.y()) == pytest.approx((before.x(), before.y()), abs=1e-6)
    assert window.session.stack.count() == 0  # panning edits nothing


def test_cursor_coordinates_are_metres_with_y_up(window):
    canvas = window.canvas
    vp = canvas.viewport()
    QTest.mouseMove(vp, QPoint(200, 300))
    low = window.coords_label.text()
    QTest.mouseMove(vp, QPoint(200, 200))  # 100 pixels up the screen
    high = window.coords_label.text()
    y_low, y_high = float(low.split("y")[1].split("m")[0]), float(high.split("y")[1].split("m")[0])
    assert y_high - y_low == pytest.approx(100 / canvas.pixels_per_metre, abs=0.02)
    assert "px/m" in window.zoom_label.text()


def test_layers_toggle_and_are_remembered(window):
    from floored.app.settings import Settings

    item = window.layers_panel.items["samples"]
    assert window.scene.roots["samples"].isVisible()
    item.setCheckState(0, Qt.CheckState.Unchecked)
    assert not window.scene.roots["samples"].isVisible()
    assert Settings().layer_visible("samples", True) is False
    counts = {k: window.layers_panel.items[k].text(1) for k in ("samples", "rooms", "walls")}
    assert counts["rooms"] == "14" and counts["samples"] == f"{window.scene.counts['samples']:,}"
    assert window.layers_panel.items["truth"].isDisabled()  # no truth in this document


def test_truth_overlay_when_the_document_has_one(make_window, lab_doc):
    window = make_window(lab_doc)
    assert not window.layers_panel.items["truth"].isDisabled()
    assert len(window.scene.roots["truth"].childItems()) == len(lab_doc.truth.hallways) + len(
        lab_doc.truth.rooms
    ) + len(lab_doc.truth.landmarks)


def test_samples_draw_from_a_cached_raster(qapp):
    rng = np.random.default_rng(0)
    x, y = rng.normal(0, 10, 200_000), rng.normal(0, 5, 200_000)
    scene = MapScene()
    item = SamplesItem(x, y, QColor(90, 70, 190))
    scene.addItem(item)
    canvas = MapCanvas(scene)
    canvas.resize(800, 600)
    canvas.show()
    canvas.fit(item.boundingRect())
    image = QImage(canvas.viewport().size(), QImage.Format.Format_ARGB32)
    canvas.viewport().render(image)
    assert item.renders == 1
    centre = image.pixelColor(400, 300)
    assert centre.blue() > centre.red()  # the dense middle is coloured
    canvas.pan_by(40, 25)  # a small pan reuses the raster
    canvas.viewport().render(image)
    assert item.renders == 1
    canvas.zoom_by(1.5)
    canvas.viewport().render(image)
    assert item.renders == 2
    assert len(item) == 200_000


def test_detail_labels_follow_the_zoom(window):
    window.canvas.set_scale(4.0)
    assert not window.scene.detail.isVisible()
    window.canvas.set_scale(30.0)
    assert window.scene.detail.isVisible()


def test_frame_keeps_a_readable_span(window):
    from PySide6.QtCore import QRectF

    window.canvas.frame(QRectF(10, 10, 0.1, 0.1))
    visible = window.canvas.visible_rect()
    assert visible.contains(QPointF(10.05, 10.05))
    assert min(visible.width(), visible.height()) >= 14.0
