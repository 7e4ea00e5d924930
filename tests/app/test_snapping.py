"""Snapping: the Qt-free targets (vertices, walls, edges, right angles, the grid) and a
dragged room snapping to a wall on the canvas, which Ctrl or Alt turns off."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from floored.app.snapping import Snapper, vertex_right_angles
from floored.model import Document, FloorMap, Room, Wall

SQUARE = np.array([[5.0, 1.0], [9.0, 1.0], [9.0, 4.0], [5.0, 4.0]])


def plan() -> FloorMap:
    return FloorMap(
        walls=[Wall("W1", (0.0, 0.0), (20.0, 0.0))],
        rooms=[Room("R1", SQUARE.copy(), shape="rectangle"), Room("R2", SQUARE + (6.0, 0.0))],
        source="optimized",
    )


def test_a_point_snaps_by_priority_vertex_before_wall_before_grid():
    s = Snapper(plan(), grid=0.1)
    t = s.snap_point(11.1, 1.05, radius=0.25)  # near R2's corner (11, 1)
    assert (t.kind, t.ident, t.x, t.y) == ("vertex", "R2", 11.0, 1.0)
    t = s.snap_point(3.03, 0.12, radius=0.25)  # near the wall only
    assert (t.kind, t.ident) == ("wall", "W1") and t.y == pytest.approx(0.0)
    t = s.snap_point(3.03, 7.04, radius=0.25)  # nothing near: the grid
    assert t.kind == "grid" and (t.x, t.y) == pytest.approx((3.0, 7.0))
    assert s.snap_point(3.03, 7.04, radius=0.01) is None


def test_a_vertex_snaps_square_to_both_neighbouring_edges():
    ring = SQUARE.copy()
    ring[2] = (9.13, 4.11)  # the corner opposite the first, dragged a little off
    s = Snapper(FloorMap(), grid=0)
    t = s.snap_point(9.13, 4.11, radius=0.3, right_angles=vertex_right_angles(ring, 2))
    assert t.kind == "right angle"
    assert (t.x, t.y) == pytest.approx((9.0, 4.0))  # a rectangle again


def test_a_dragged_room_snaps_its_edge_onto_a_wall():
    s = Snapper(plan(), grid=0.1, skip_room="R1")
    dx, dy, t = s.snap_offset(SQUARE, 0.02, -0.9, radius=0.25)  # bottom at y = 0.1
    assert t.kind == "wall" and (dx, dy) == pytest.approx((0.02, -1.0))


# ---------------------------------------------------------------- on the canvas


def send_move(viewport, pixel: QPoint, modifiers) -> None:
    event = QMouseEvent(
        QEvent.Type.MouseMove,
        QPointF(pixel),
        QPointF(viewport.mapToGlobal(pixel)),
        Qt.MouseButton.NoButton,
        Qt.MouseButton.LeftButton,
        modifiers,
    )
    QApplication.sendEvent(viewport, event)


def drag_room(window, by: QPoint, modifiers=Qt.KeyboardModifier.NoModifier) -> None:
    canvas = window.canvas
    viewport = canvas.viewport()
    start = canvas.mapFromScene(QPointF(7.0, 2.5))
    QTest.mousePress(viewport, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, start)
    for i in range(1, 7):
        send_move(viewport, start + by * (i / 6), modifiers)
    return start


@pytest.fixture
def snap_window(make_window):
    doc = Document(map=plan())
    window = make_window(doc)
    window.set_snapping(True)
    window.canvas.set_scale(40.0)  # the 10 px radius is 0.25 m
    window.canvas.centerOn(QPointF(7.0, 2.0))
    return window


def bottom(window) -> float:
    r = next(r for r in window.session.current_map().rooms if r.id == "R1")
    return float(r.polygon[:, 1].min())


def test_a_room_dragged_near_a_wall_snaps_onto_it_and_shows_the_target(snap_window):
    window = snap_window
    by = QPoint(0, 36)  # 0.9 m down: the bottom edge 0.1 m above the wall
    start = drag_room(window, by)
    target = window.snapping.target
    assert target is not None and (target.kind, target.ident) == ("wall", "W1")
    assert window.snapping.root.childItems()  # the marker is drawn
    QTest.mouseRelease(
        window.canvas.viewport(),
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
        start + by,
    )
    assert bottom(window) == pytest.approx(0.0, abs=1e-9)
    assert not window.snapping.root.childItems()  # gone with the drag
    window.act_undo.trigger()
    assert bottom(window) == pytest.approx(1.0)


@pytest.mark.parametrize("held", [Qt.KeyboardModifier.AltModifier, "ctrl", "off"])
def test_ctrl_alt_or_the_menu_turn_snapping_off(snap_window, held):
    window = snap_window
    modifiers = Qt.KeyboardModifier.NoModifier
    if held == "off":
        window.act_snap.trigger()  # Edit > Snap while dragging
        assert not window.snapping.enabled
        assert window.settings.choice("snap", "on") == "off"
    elif held == "ctrl":
        modifiers = Qt.KeyboardModifier.ControlModifier
    else:
        modifiers = held
    by = QPoint(0, 36)
    start = drag_room(window, by, modifiers)
    assert window.snapping.target is None
    QTest.mouseRelease(window.canvas.viewport(), Qt.MouseButton.LeftButton, modifiers, start + by)
    assert bottom(window) == pytest.approx(0.1, abs=1e-9)
