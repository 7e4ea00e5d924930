"""The Measure tool driven with the real mouse path (QTest on the viewport), and typed
move and rotate of the selection through the undo stack."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtTest import QTest
from shapely.geometry import Polygon

from floored.app import dialogs
from floored.app.measure import MeasureLabel, Measurement
from floored.io.native import dumps_document

LEFT, NONE = Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier


def room(window, room_id):
    return next(r for r in window.session.current_map().rooms if r.id == room_id)


def click(window, pixel: QPoint) -> None:
    QTest.mouseMove(window.canvas.viewport(), pixel)
    QTest.mouseClick(window.canvas.viewport(), LEFT, NONE, pixel)


@pytest.fixture
def measuring(qtbot, window):
    """The window at 20 px/m over room R3, with the Measure tool on (key M)."""
    window.flush()
    window.activateWindow()
    window.canvas.setFocus()
    qtbot.waitUntil(lambda: window.canvas.hasFocus())
    window.canvas.set_scale(20.0)
    window.canvas.centerOn(QPointF(*room(window, "R3").polygon.mean(axis=0)))
    QTest.keyClick(window.canvas, Qt.Key.Key_M)
    assert window.act_measure.isChecked() and window.canvas.measure.active
    return window


def test_measurement_numbers():
    m = Measurement(1.0, 2.0, 4.0, 6.0)
    assert m.distance == pytest.approx(5.0)
    assert m.angle == pytest.approx(math.degrees(math.atan2(4, 3)))
    assert m.bearing == pytest.approx(90 - 53.130102354)
    assert Measurement(0, 0, -2, 0).angle == 180.0
    assert Measurement(0, 0, 0, -1).bearing == pytest.approx(180.0)
    assert m.label() == "5.00 m · 53.1°"


def test_click_click_measures_3_4_5_and_clicks_select_nothing(measuring):
    window = measuring
    canvas = window.canvas
    a = canvas.viewport().rect().center()
    b = a + QPoint(60, -80)  # 3 m right, 4 m up at 20 px/m (the view flips y)
    pa, pb = canvas.mapToScene(a), canvas.mapToScene(b)
    assert (pb.x() - pa.x(), pb.y() - pa.y()) == pytest.approx((3.0, 4.0))
    click(window, a)
    QTest.mouseMove(canvas.viewport(), b)  # the end follows the cursor
    assert canvas.measure.placing
    click(window, b)
    m = canvas.measure.measurement()
    assert not canvas.measure.placing
    assert (m.ax, m.ay, m.bx, m.by) == pytest.approx((pa.x(), pa.y(), pb.x(), pb.y()))
    assert m.distance == pytest.approx(5.0, abs=1e-9)
    assert m.angle == pytest.approx(53.130102354, abs=1e-6)
    message = window.statusBar().currentMessage()
    assert "5.00 m" in message and "53.13°" in message
    labels = [i for i in canvas.measure.root.childItems() if isinstance(i, MeasureLabel)]
    assert [label.text for label in labels] == ["5.00 m · 53.1°"]
    # measuring over room R3 neither selected nor moved it
    assert window.scene.selectedItems() == []
    assert window.session.stack.count() == 0
    # a third click starts a new measurement
    click(window, a + QPoint(10, 0))
    assert canvas.measure.placing
    assert canvas.measure.measurement().distance == pytest.approx(0.0)


def test_drag_measures_from_press_to_release(measuring):
    window = measuring
    canvas, viewport = window.canvas, window.canvas.viewport()
    a = viewport.rect().center()
    b = a + QPoint(-100, 0)  # 5 m west
    QTest.mousePress(viewport, LEFT, NONE, a)
    for i in range(1, 6):
        QTest.mouseMove(viewport, a + (b - a) * (i / 5))
    QTest.mouseRelease(viewport, LEFT, NONE, b)
    m = canvas.measure.measurement()
    assert not canvas.measure.placing
    assert m.distance == pytest.approx(5.0, abs=1e-9)
    assert m.angle == pytest.approx(180.0)
    assert window.session.stack.count() == 0


def test_esc_leaves_the_tool_and_clicks_select_again(measuring):
    window = measuring
    canvas = window.canvas
    click(window, canvas.viewport().rect().center())
    QTest.keyClick(canvas, Qt.Key.Key_Escape)
    assert not canvas.measure.active and not window.act_measure.isChecked()
    assert canvas.measure.root.childItems() == []
    assert canvas.viewport().cursor().shape() == Qt.CursorShape.ArrowCursor
    # the tool is off: the same kind of click on R3 selects it
    pixel = canvas.mapFromScene(QPointF(*room(window, "R3").polygon.mean(axis=0)))
    for dx in range(0, 200, 10):  # a pixel where R3 is the top item
        top = [i for i in canvas.items(pixel + QPoint(dx, 0)) if i.acceptedMouseButtons()]
        if top and getattr(top[0], "room_id", None) == "R3":
            click(window, pixel + QPoint(dx, 0))
            break
    assert window.scene.selected_element() == ("room", "R3")
    # Esc with the tool off selects nothing
    QTest.keyClick(canvas, Qt.Key.Key_Escape)
    assert window.scene.selected_element() is None


def test_typed_move_moves_the_room_exactly_and_undo_restores(window, dialog):
    window.flush()
    assert not window.act_move_selection.isEnabled()
    assert window.scene.select_element("room", "R3")
    assert window.act_move_selection.isEnabled() and window.act_rotate_selection.isEnabled()
    before = room(window, "R3").polygon.copy()
    original = dumps_document(window.session.doc)
    dialog.move_answer = (1.25, -0.5)
    window.act_move_selection.trigger()
    assert dialog.asked == ["move"]
    np.testing.assert_array_equal(room(window, "R3").polygon, before + np.array([1.25, -0.5]))
    assert window.session.stack.count() == 1
    assert window.session.stack.text(0).startswith("Move room R3 by (+1.25, -0.50) m")
    window.act_undo.trigger()
    np.testing.assert_array_equal(room(window, "R3").polygon, before)
    assert dumps_document(window.session.doc) == original


def test_typed_move_canceled_or_without_selection_changes_nothing(window, dialog):
    window.flush()
    dialog.move_answer = (1.0, 1.0)
    assert not window.move_selection()  # nothing selected: no dialog
    assert dialog.asked == []
    window.scene.select_element("room", "R3")
    dialog.move_answer = None
    assert not window.move_selection()
    assert window.session.stack.count() == 0


def test_typed_move_of_a_room_and_a_wall_is_one_undo_step(window, dialog):
    window.flush()
    w = window.session.current_map().walls[0]
    assert window.scene.select_elements(["R5", w.id]) == 2
    dialog.move_answer = (0.0, 2.0)
    assert window.move_selection()
    moved = next(x for x in window.session.current_map().walls if x.id == w.id)
    assert moved.a == pytest.approx((w.a[0], w.a[1] + 2.0))
    assert window.session.stack.count() == 1
    window.act_undo.trigger()
    assert window.session.doc.map is None  # a raw input again, exactly


def test_typed_rotation_by_90_degrees_turns_the_axis_by_90(window, dialog):
    window.flush()
    assert window.scene.select_element("room", "R4")
    before = room(window, "R4").polygon.copy()
    c = Polygon(before).centroid
    dialog.rotate_answer = 90.0
    window.act_rotate_selection.trigger()
    after = room(window, "R4").polygon
    # every vertex turned a quarter counter-clockwise about the room's centroid
    expected = np.column_stack([c.x - (before[:, 1] - c.y), c.y + (before[:, 0] - c.x)])
    np.testing.assert_allclose(after, expected, atol=1e-9)
    assert Polygon(after).centroid.coords[0] == pytest.approx((c.x, c.y), abs=1e-9)

    def axis(poly: np.ndarray) -> float:
        """Degrees of the long side of the minimum rotated rectangle, in [0, 180)."""
        ring = np.asarray(Polygon(poly).minimum_rotated_rectangle.exterior.coords)
        sides = np.diff(ring[:3], axis=0)
        long = max(sides, key=lambda v: float(np.hypot(*v)))
        return math.degrees(math.atan2(long[1], long[0])) % 180.0

    turned = (axis(after) - axis(before)) % 180.0
    assert turned == pytest.approx(90.0, abs=1e-6)
    assert "Rotate room R4 by +90.0°" in window.session.stack.text(0)
    window.act_undo.trigger()
    np.testing.assert_array_equal(room(window, "R4").polygon, before)


def test_typed_rotation_of_a_wall_turns_it_about_its_middle(window, dialog):
    window.flush()
    w = window.session.current_map().walls[0]
    assert window.scene.select_element("wall", w.id)
    dialog.rotate_answer = 90.0
    assert window.rotate_selection()
    turned = next(x for x in window.session.current_map().walls if x.id == w.id)
    mx, my = (w.a[0] + w.b[0]) / 2, (w.a[1] + w.b[1]) / 2
    assert turned.a == pytest.approx((mx - (w.a[1] - my), my + (w.a[0] - mx)), abs=1e-9)
    assert window.session.stack.count() == 1
    window.act_undo.trigger()
    assert window.session.doc.map is None


def test_the_dialogs_return_what_was_typed(qtbot):
    move = dialogs.MoveDialog()
    qtbot.addWidget(move)
    move.dx.setValue(2.5)
    move.dy.setValue(-1.125)
    assert move.values() == (2.5, -1.125)
    assert move.dx.suffix() == " m"
    rotate = dialogs.RotateDialog()
    qtbot.addWidget(rotate)
    rotate.angle.setValue(-45.0)
    assert rotate.value() == -45.0
    assert rotate.angle.maximum() == 360.0
