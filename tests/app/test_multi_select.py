"""Rubber-band multi-select of proposals on the canvas, and batch reject (issue 9)."""

from __future__ import annotations

from app_helpers import run_all
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtTest import QTest
from shapely.geometry import box


def band(window, start: QPoint, end: QPoint, modifier=Qt.KeyboardModifier.NoModifier) -> None:
    vp = window.canvas.viewport()
    QTest.mousePress(vp, Qt.MouseButton.LeftButton, modifier, start)
    for i in range(1, 7):
        QTest.mouseMove(vp, start + (end - start) * (i / 6))
    QTest.mouseRelease(vp, Qt.MouseButton.LeftButton, modifier, end)


def test_rubber_band_selects_proposals_and_r_rejects_them_as_one_step(qtbot, window):
    run_all(qtbot, window)
    panel, canvas = window.proposals_panel, window.canvas
    window.fit()
    floor = window.scene.content_rect()
    start = QPoint(4, canvas.viewport().height() - 4)  # outside the floor: empty canvas
    assert not [i for i in canvas.items(start) if i.acceptedMouseButtons()]
    end = canvas.mapFromScene(QPointF(floor.center().x(), floor.center().y()))
    band(window, start, end)

    corner_a, corner_b = canvas.mapToScene(start), canvas.mapToScene(end)
    area = box(
        min(corner_a.x(), corner_b.x()),
        min(corner_a.y(), corner_b.y()),
        max(corner_a.x(), corner_b.x()),
        max(corner_a.y(), corner_b.y()),
    )
    expected = [p for p in panel.proposals() if p.geometry.intersects(area)]
    chosen = panel.selected_proposals()
    assert len(chosen) >= 2 and {p.key for p in chosen} == {p.key for p in expected}
    assert len(chosen) < len(panel.proposals())
    assert f"{len(chosen)} proposals selected" in panel.details.text()
    assert panel.reject_button.text() == f"Reject {len(chosen)}"
    assert window.scene.highlight.childItems()

    steps = window.session.stack.count()
    window.act_reject.trigger()  # R
    assert window.session.stack.count() == steps + 1  # one undo step
    assert all(panel.state(p) == "rejected" for p in chosen)
    others = [p for p in panel.proposals() if p not in chosen]
    assert all(panel.state(p) == "pending" for p in others)
    rejected = set(window.session.doc.extra["review"]["rejected"])
    assert {p.key for p in chosen} <= rejected
    window.act_undo.trigger()
    assert all(panel.state(p) == "pending" for p in panel.proposals())


def test_shift_band_adds_and_a_click_on_empty_canvas_is_no_band(qtbot, window):
    run_all(qtbot, window)
    panel, canvas = window.proposals_panel, window.canvas
    window.fit()
    floor = window.scene.content_rect()
    vp = canvas.viewport()
    centre = canvas.mapFromScene(floor.center())
    band(window, QPoint(4, vp.height() - 4), centre)  # the bottom left quarter
    first = {p.key for p in panel.selected_proposals()}
    right_bottom = QPoint(vp.width() - 4, vp.height() - 4)
    band(window, right_bottom, centre, Qt.KeyboardModifier.ShiftModifier)
    both = {p.key for p in panel.selected_proposals()}
    assert first and first < both
    selected = len(both)
    QTest.mouseClick(vp, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(4, 4))
    assert len(panel.selected_proposals()) == selected  # a click is not a band
