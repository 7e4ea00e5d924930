"""Direct edits on the canvas with the real mouse path (QTest on the viewport), each one
an undo step that brings the plan back exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtTest import QTest
from shapely.geometry import Polygon

from floored.app.edit_items import RoomItem, WallItem
from floored.io.native import dumps_document


def room(window, room_id):
    return next(r for r in window.session.current_map().rooms if r.id == room_id)


def wall(window, wall_id):
    return next(w for w in window.session.current_map().walls if w.id == wall_id)


def grab_point(window, room_id) -> QPoint:
    """A viewport pixel inside the room where the room itself is the top item."""
    poly = Polygon(room(window, room_id).polygon)
    canvas = window.canvas
    x0, y0, x1, y1 = poly.bounds
    for fx in np.linspace(0.3, 0.7, 5):
        for fy in np.linspace(0.3, 0.7, 5):
            x, y = x0 + fx * (x1 - x0), y0 + fy * (y1 - y0)
            pixel = canvas.mapFromScene(QPointF(x, y))
            top = [i for i in canvas.items(pixel) if i.acceptedMouseButtons()]
            if top and isinstance(top[0], RoomItem) and top[0].room_id == room_id:
                return pixel
    raise AssertionError(f"no free pixel inside {room_id}")


def drag(viewport, start: QPoint, end: QPoint, steps: int = 6) -> None:
    QTest.mousePress(viewport, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, start)
    for i in range(1, steps + 1):
        p = start + (end - start) * (i / steps)
        QTest.mouseMove(viewport, p)
    QTest.mouseRelease(viewport, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, end)


@pytest.fixture(autouse=True)
def exact_drags(window):
    """These tests check the raw mouse path: no snapping (test_snapping.py has it)."""
    window.set_snapping(False)


@pytest.fixture
def zoomed(window):
    """The window zoomed so that rooms are large on screen."""
    window.canvas.set_scale(14.0)
    window.canvas.centerOn(QPointF(*room(window, "R3").polygon.mean(axis=0)))
    return window


def test_drag_a_room_moves_it_by_the_right_metres_and_undo_brings_it_back(zoomed):
    window = zoomed
    before = room(window, "R3").polygon.copy()
    original = dumps_document(window.session.doc)
    canvas = window.canvas
    start = grab_point(window, "R3")
    end = start + QPoint(70, -42)  # right and up on screen
    drag(canvas.viewport(), start, end)
    expected = canvas.mapToScene(end) - canvas.mapToScene(start)
    assert expected.x() == pytest.approx(70 / 14.0, abs=1e-9)
    assert expected.y() == pytest.approx(42 / 14.0, abs=1e-9)  # y up
    after = room(window, "R3").polygon
    np.testing.assert_allclose(
        after - before, np.tile([expected.x(), expected.y()], (len(before), 1)), atol=1e-9
    )
    assert window.session.stack.count() == 1
    assert window.session.stack.text(0).startswith("Move room R3")
    window.flush()
    assert window.scene.selected_element() == ("room", "R3")  # still selected after rebuild
    QTest.keyClick(canvas, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    np.testing.assert_array_equal(room(window, "R3").polygon, before)
    assert dumps_document(window.session.doc) == original


def test_a_click_without_moving_selects_and_changes_nothing(zoomed):
    window = zoomed
    start = grab_point(window, "R3")
    QTest.mouseClick(
        window.canvas.viewport(), Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, start
    )
    assert window.scene.selected_element() == ("room", "R3")
    assert window.session.stack.count() == 0
    assert "Room R3" in window.selection_label.text()


def test_rotate_a_room_with_its_grip(zoomed):
    window = zoomed
    canvas = window.canvas
    QTest.mouseClick(
        canvas.viewport(),
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
        grab_point(window, "R3"),
    )
    item = window.scene.element_item("room", "R3")
    rotator = item._rotator
    c = item.centre()
    start = canvas.mapFromScene(item.mapToScene(rotator.pos()))
    # a quarter turn counter-clockwise about the centre, on screen
    r = rotator.pos() - c
    target_model = QPointF(c.x() - r.y(), c.y() + r.x())
    end = canvas.mapFromScene(target_model)
    before = room(window, "R3").polygon.copy()
    drag(canvas.viewport(), start, end)
    after = room(window, "R3").polygon
    # the exact angle depends on pixel rounding: about 90 degrees counter-clockwise
    v0 = before[0] - (c.x(), c.y())
    v1 = after[0] - (c.x(), c.y())
    turned = math.degrees(math.atan2(v0[0] * v1[1] - v0[1] * v1[0], v0 @ v1))
    assert turned == pytest.approx(90.0, abs=1.5)
    assert Polygon(after).area == pytest.approx(Polygon(before).area, rel=1e-9)
    window.act_undo.trigger()
    np.testing.assert_array_equal(room(window, "R3").polygon, before)


def test_drag_a_room_vertex(zoomed):
    window = zoomed
    canvas = window.canvas
    target = "R4"
    canvas.centerOn(QPointF(*room(window, target).polygon.mean(axis=0)))
    QTest.mouseClick(
        canvas.viewport(),
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
        grab_point(window, target),
    )
    item = window.scene.element_item("room", target)
    handle = item._handles[0]
    start = canvas.mapFromScene(item.mapToScene(handle.pos()))
    end = start + QPoint(28, 14)
    before = room(window, target).polygon.copy()
    drag(canvas.viewport(), start, end)
    after = room(window, target).polygon
    moved = canvas.mapToScene(end)
    assert after[0] == pytest.approx([moved.x(), moved.y()])
    np.testing.assert_array_equal(after[1:], before[1:])
    window.act_undo.trigger()
    np.testing.assert_array_equal(room(window, target).polygon, before)


def test_drag_a_wall_end_and_delete_a_wall(window):
    canvas = window.canvas
    w = wall(window, window.session.current_map().walls[0].id)
    mid = ((w.a[0] + w.b[0]) / 2, (w.a[1] + w.b[1]) / 2)
    canvas.set_scale(20.0)
    canvas.centerOn(QPointF(*mid))
    item = window.scene.element_item("wall", w.id)
    item.setSelected(True)
    end_handle = item._ends[1]
    start = canvas.mapFromScene(QPointF(*w.b))
    assert canvas.items(start)[0] is end_handle
    end = start + QPoint(20, -20)
    drag(canvas.viewport(), start, end)
    moved = wall(window, w.id)
    target = canvas.mapToScene(end)
    assert moved.b == pytest.approx((target.x(), target.y()))
    assert moved.a == w.a
    window.flush()
    assert window.scene.select_element("wall", w.id)
    n = len(window.session.current_map().walls)
    QTest.keyClick(canvas, Qt.Key.Key_Delete)
    assert len(window.session.current_map().walls) == n - 1
    window.act_undo.trigger()
    window.act_undo.trigger()
    assert wall(window, w.id).b == w.b


def test_delete_a_room_from_the_edit_menu_and_undo(window):
    window.flush()
    assert window.scene.select_element("room", "R5")
    window.act_delete.trigger()
    assert "R5" not in {r.id for r in window.session.current_map().rooms}
    window.flush()
    assert window.scene.element_item("room", "R5") is None
    window.act_undo.trigger()
    assert window.session.doc.map is None  # a raw input again, exactly
    window.flush()
    assert window.scene.element_item("room", "R5") is not None


def test_before_is_read_only_and_shows_the_uncorrected_map(window):
    window.flush()
    window.scene.select_element("room", "R5")
    window.act_delete.trigger()
    window.set_before(True)
    rooms = {i.room_id for i in window.scene.roots["rooms"].childItems()}
    assert "R5" in rooms
    assert not any(
        i.flags() & i.GraphicsItemFlag.ItemIsSelectable
        for i in window.scene.roots["rooms"].childItems()
    )
    assert "Before" in window.mode_label.text()
    window.set_before(False)
    rooms = {i.room_id for i in window.scene.roots["rooms"].childItems()}
    assert "R5" not in rooms
    assert all(isinstance(i, WallItem) for i in window.scene.roots["walls"].childItems())
