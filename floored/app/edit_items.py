"""Rooms and walls on the canvas, with direct editing: drag, rotate, move a vertex or end.

An item only previews a drag (it moves itself); on release it asks its
:class:`EditSink` for the change, which becomes an undoable model command. The map
layers are then rebuilt from the model, so the canvas never drifts from the document.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np
from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QPainterPath, QPainterPathStroker, QPen, QTransform
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsLineItem,
    QGraphicsPathItem,
    QGraphicsRectItem,
    QGraphicsSceneHoverEvent,
    QGraphicsSceneMouseEvent,
    QStyle,
    QStyleOptionGraphicsItem,
)

from floored.app import style
from floored.app.items import IGNORE_TRANSFORMS, MarkerItem
from floored.app.paths import polygon_f
from floored.model import Room, Wall

DRAG_PX = 3
"""A press that moves less than this many pixels is a click, not a drag."""
WALL_PICK_M = 0.6
"""Metres; how close to a wall a click picks it."""
HANDLE_PX = 9


class EditSink(Protocol):
    """Where canvas items send the edits a person made; False: nothing changed (the item
    then drops its preview)."""

    def move_room(self, room_id: str, dx: float, dy: float) -> bool: ...
    def rotate_room(self, room_id: str, angle: float, cx: float, cy: float) -> bool: ...
    def move_room_vertex(self, room_id: str, index: int, x: float, y: float) -> bool: ...
    def move_wall_end(self, wall_id: str, end: str, x: float, y: float) -> bool: ...
    def move_wall(self, wall_id: str, dx: float, dy: float) -> bool: ...


def _snapping(item: QGraphicsItem):  # noqa: ANN202 - a SnapController or None
    """The scene's snap controller (see :mod:`floored.app.snap_overlay`), if any."""
    scene = item.scene()
    return getattr(scene, "snapping", None) if scene is not None else None


def _snap_done(item: QGraphicsItem) -> None:
    snap = _snapping(item)
    if snap is not None:
        snap.done()


def _dragged(event: QGraphicsSceneMouseEvent) -> bool:
    d = event.screenPos() - event.buttonDownScreenPos(Qt.MouseButton.LeftButton)
    return abs(d.x()) + abs(d.y()) >= DRAG_PX


class Handle(QGraphicsRectItem):
    """A small square (or round, for rotation) grip of constant pixel size.

    Grips are top-level items above every layer (a child would stack with its
    owner's layer, under the walls), placed in model coordinates.
    """

    def __init__(self, owner: RoomItem | WallItem, point: QPointF, round_: bool = False):
        r = HANDLE_PX / 2
        super().__init__(QRectF(-r, -r, 2 * r, 2 * r))
        self.owner = owner
        self.round = round_
        self.setFlag(IGNORE_TRANSFORMS)
        self.setPos(point)
        self.setZValue(style.Z_HANDLES)
        pen = QPen(style.SELECTION, 1.4)
        self.setPen(pen)
        self.setBrush(QBrush(style.HANDLE_FILL))
        self.setCursor(Qt.CursorShape.CrossCursor)
        self.start = QPointF(point)

    def paint(self, painter, option, widget=None) -> None:  # noqa: ANN001 - Qt signature
        painter.setPen(self.pen())
        painter.setBrush(self.brush())
        if self.round:
            painter.drawEllipse(self.rect())
        else:
            painter.drawRect(self.rect())

    def mousePressEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            event.accept()
        else:
            event.ignore()

    def mouseMoveEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        point = self.owner.snap_handle(self, event.scenePos(), event.modifiers())
        self.setPos(point)
        self.owner.handle_moved(self, point)

    def mouseReleaseEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        if _dragged(event):
            point = self.owner.snap_handle(self, event.scenePos(), event.modifiers())
            _snap_done(self)
            self.owner.handle_released(self, point)
        else:
            _snap_done(self)


def _without_selection_box(option: QStyleOptionGraphicsItem) -> None:
    """Selection shows as a blue outline and grips, not Qt's dashed bounding box."""
    option.state &= ~QStyle.StateFlag.State_Selected


def _show(owner: QGraphicsItem, handles: list[Handle]) -> None:
    scene = owner.scene()
    for h in handles:
        if scene is not None:
            scene.addItem(h)


def _remove(handles: list[Handle]) -> None:
    for h in handles:
        if h.scene() is not None:
            h.scene().removeItem(h)


class RoomItem(QGraphicsPathItem):
    """A room: pale fill, outline; drag to move, corner grips, a rotation grip."""

    def __init__(self, room: Room, editor: EditSink | None):
        super().__init__()
        self.room_id = room.id
        self.polygon = np.asarray(room.polygon, dtype=np.float64).copy()
        self.is_circle = room.circle is not None
        self.editor = editor
        self.setPath(self._path(self.polygon))
        self.setBrush(style.ROOMS.brush())
        self.setPen(style.ROOMS.pen())
        self.setToolTip(f"Room {room.id} ({room.shape})")
        self._handles: list[Handle] = []
        self._rotator: Handle | None = None
        if editor is not None:
            self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable)
            self.setAcceptHoverEvents(True)
        else:
            self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)

    def paint(self, painter, option, widget=None) -> None:  # noqa: ANN001 - Qt signature
        _without_selection_box(option)
        super().paint(painter, option, widget)

    @staticmethod
    def _path(polygon: np.ndarray) -> QPainterPath:
        path = QPainterPath()
        path.addPolygon(polygon_f(polygon))
        path.closeSubpath()
        return path

    def centre(self) -> QPointF:
        """The point a rotation turns about: the outline's bounding-box centre."""
        lo, hi = self.polygon.min(axis=0), self.polygon.max(axis=0)
        return QPointF(float(lo[0] + hi[0]) / 2, float(lo[1] + hi[1]) / 2)

    def itemChange(self, change: QGraphicsItem.GraphicsItemChange, value: object) -> object:
        if change == QGraphicsItem.GraphicsItemChange.ItemSelectedHasChanged:
            self._show_handles(bool(value))
        elif change == QGraphicsItem.GraphicsItemChange.ItemSceneChange and value is None:
            _remove(self._handles)  # the item leaves the scene: so do its grips
            self._handles, self._rotator = [], None
        return super().itemChange(change, value)

    def _show_handles(self, on: bool) -> None:
        pen = style.ROOMS.pen(2.2) if on else style.ROOMS.pen()
        if on:
            pen.setColor(style.SELECTION)
        self.setPen(pen)
        _remove(self._handles)
        self._handles, self._rotator = [], None
        if not on or self.editor is None:
            return
        if not self.is_circle:
            self._handles = [Handle(self, QPointF(float(x), float(y))) for x, y in self.polygon]
        lo, hi = self.polygon.min(axis=0), self.polygon.max(axis=0)
        top = float(hi[1]) + max(1.0, 0.12 * float(hi[1] - lo[1]))
        self._rotator = Handle(self, QPointF(self.centre().x(), top), round_=True)
        self._rotator.setToolTip("Drag to rotate the room")
        self._handles.append(self._rotator)
        _show(self, self._handles)

    def hoverEnterEvent(self, event: QGraphicsSceneHoverEvent) -> None:
        self.setCursor(Qt.CursorShape.SizeAllCursor)
        super().hoverEnterEvent(event)

    def mousePressEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        if event.button() != Qt.MouseButton.LeftButton or self.editor is None:
            event.ignore()
            return
        super().mousePressEvent(event)  # selection
        event.accept()

    def _offset(self, event: QGraphicsSceneMouseEvent) -> tuple[float, float]:
        """The drag's offset in metres, snapped unless snapping is off."""
        grabbed = event.buttonDownScenePos(Qt.MouseButton.LeftButton)
        d = event.scenePos() - grabbed
        snap = _snapping(self)
        if snap is None:
            return d.x(), d.y()
        return snap.room_offset(
            self.room_id, self.polygon, d.x(), d.y(), grabbed, event.modifiers()
        )

    def mouseMoveEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        if self.editor is None or not _dragged(event):
            return
        for h in self._handles:
            h.hide()
        self.setPos(QPointF(*self._offset(event)))

    def mouseReleaseEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        super().mouseReleaseEvent(event)
        if self.editor is None or event.button() != Qt.MouseButton.LeftButton:
            return
        dragged = _dragged(event)
        dx, dy = self._offset(event) if dragged else (0.0, 0.0)
        _snap_done(self)
        if not (dragged and self.editor.move_room(self.room_id, dx, dy)):
            self.reset_preview()

    def reset_preview(self) -> None:
        """Back to the model's outline (an edit that changed nothing)."""
        self.setPos(0, 0)
        self.setTransform(QTransform())
        self.setPath(self._path(self.polygon))
        for h in self._handles:
            h.show()
            h.setPos(h.start)

    # -- grips

    def snap_handle(
        self, handle: Handle, point: QPointF, modifiers: Qt.KeyboardModifier
    ) -> QPointF:
        """Where a dragged corner grip lands (the rotation grip does not snap)."""
        snap = _snapping(self)
        if snap is None or handle is self._rotator or handle not in self._handles:
            return point
        index = self._handles.index(handle)
        return snap.room_vertex(self.room_id, self.polygon, index, point, modifiers)

    def handle_moved(self, handle: Handle, scene_pos: QPointF) -> None:
        if handle is self._rotator:
            c = self.centre()
            angle = self._angle(handle.start, scene_pos, c)
            for h in self._handles:
                h.setVisible(h is handle)
            self.setTransform(
                QTransform().translate(c.x(), c.y()).rotateRadians(angle).translate(-c.x(), -c.y())
            )
            return
        i = self._handles.index(handle)
        local = self.mapFromScene(scene_pos)
        preview = self.polygon.copy()
        preview[i] = (local.x(), local.y())
        self.setPath(self._path(preview))

    def handle_released(self, handle: Handle, scene_pos: QPointF) -> None:
        if self.editor is None:
            return
        if handle is self._rotator:
            c = self.centre()
            angle = self._angle(handle.start, scene_pos, c)
            done = self.editor.rotate_room(self.room_id, angle, c.x(), c.y())
        else:
            i = self._handles.index(handle)
            done = self.editor.move_room_vertex(self.room_id, i, scene_pos.x(), scene_pos.y())
        if not done:
            self.reset_preview()

    @staticmethod
    def _angle(start: QPointF, now: QPointF, c: QPointF) -> float:
        """Counter-clockwise angle (model frame) from ``start`` to ``now`` about ``c``."""
        a0 = math.atan2(start.y() - c.y(), start.x() - c.x())
        a1 = math.atan2(now.y() - c.y(), now.x() - c.x())
        return (a1 - a0 + math.pi) % (2 * math.pi) - math.pi


class WallItem(QGraphicsLineItem):
    """A wall: a dark line; drag to move, drag an end grip to lengthen or turn it."""

    def __init__(self, wall: Wall, editor: EditSink | None, colour: QColor | None = None):
        super().__init__(wall.a[0], wall.a[1], wall.b[0], wall.b[1])
        self.wall_id = wall.id
        self._a, self._b = tuple(wall.a), tuple(wall.b)
        self.editor = editor
        self._colour = colour or style.WALLS.stroke
        self.setPen(self._pen(False))
        self.setToolTip(
            f"Wall {wall.id}" + (f" ({', '.join(wall.landmarks)})" if wall.landmarks else "")
        )
        self._ends: list[Handle] = []
        if editor is not None:
            self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable)
            self.setAcceptHoverEvents(True)
        else:
            self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)

    def paint(self, painter, option, widget=None) -> None:  # noqa: ANN001 - Qt signature
        _without_selection_box(option)
        super().paint(painter, option, widget)

    def _pen(self, selected: bool) -> QPen:
        pen = style.WALLS.pen(3.4 if selected else None)
        pen.setColor(style.SELECTION if selected else self._colour)
        return pen

    def shape(self) -> QPainterPath:
        path = QPainterPath(self.line().p1())
        path.lineTo(self.line().p2())
        stroker = QPainterPathStroker()
        stroker.setWidth(WALL_PICK_M)
        stroker.setCapStyle(Qt.PenCapStyle.RoundCap)
        return stroker.createStroke(path)

    def boundingRect(self) -> QRectF:
        return self.shape().boundingRect()

    def itemChange(self, change: QGraphicsItem.GraphicsItemChange, value: object) -> object:
        if change == QGraphicsItem.GraphicsItemChange.ItemSelectedHasChanged:
            on = bool(value)
            self.setPen(self._pen(on))
            _remove(self._ends)
            self._ends = []
            if on and self.editor is not None:
                self._ends = [Handle(self, self.line().p1()), Handle(self, self.line().p2())]
                _show(self, self._ends)
        elif change == QGraphicsItem.GraphicsItemChange.ItemSceneChange and value is None:
            _remove(self._ends)
            self._ends = []
        return super().itemChange(change, value)

    def hoverEnterEvent(self, event: QGraphicsSceneHoverEvent) -> None:
        self.setCursor(Qt.CursorShape.SizeAllCursor)
        super().hoverEnterEvent(event)

    def mousePressEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        if event.button() != Qt.MouseButton.LeftButton or self.editor is None:
            event.ignore()
            return
        super().mousePressEvent(event)
        event.accept()

    def _offset(self, event: QGraphicsSceneMouseEvent) -> tuple[float, float]:
        """The drag's offset in metres, snapped unless snapping is off."""
        d = event.scenePos() - event.buttonDownScenePos(Qt.MouseButton.LeftButton)
        snap = _snapping(self)
        if snap is None:
            return d.x(), d.y()
        ends = np.array([self._a, self._b], dtype=np.float64)
        return snap.wall_offset(self.wall_id, ends, d.x(), d.y(), event.modifiers())

    def mouseMoveEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        if self.editor is not None and _dragged(event):
            for h in self._ends:
                h.hide()
            self.setPos(QPointF(*self._offset(event)))

    def mouseReleaseEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        super().mouseReleaseEvent(event)
        if self.editor is None or event.button() != Qt.MouseButton.LeftButton:
            return
        dragged = _dragged(event)
        dx, dy = self._offset(event) if dragged else (0.0, 0.0)
        _snap_done(self)
        if not (dragged and self.editor.move_wall(self.wall_id, dx, dy)):
            self.reset_preview()

    def reset_preview(self) -> None:
        """Back to the model's line (an edit that changed nothing)."""
        self.setPos(0, 0)
        self.prepareGeometryChange()
        self.setLine(QLineF(QPointF(*self._a), QPointF(*self._b)))
        for h in self._ends:
            h.show()
            h.setPos(h.start)

    def snap_handle(
        self, handle: Handle, point: QPointF, modifiers: Qt.KeyboardModifier
    ) -> QPointF:
        """Where a dragged end grip lands."""
        snap = _snapping(self)
        if snap is None or handle not in self._ends:
            return point
        fixed = self._b if handle is self._ends[0] else self._a
        return snap.wall_end(self.wall_id, fixed, point, modifiers)

    def handle_moved(self, handle: Handle, scene_pos: QPointF) -> None:
        local = self.mapFromScene(scene_pos)
        line = self.line()
        if handle is self._ends[0]:
            line.setP1(local)
        else:
            line.setP2(local)
        self.prepareGeometryChange()
        self.setLine(line)

    def handle_released(self, handle: Handle, scene_pos: QPointF) -> None:
        if self.editor is not None:
            end = "a" if handle is self._ends[0] else "b"
            if not self.editor.move_wall_end(self.wall_id, end, scene_pos.x(), scene_pos.y()):
                self.reset_preview()


class DoorItem(MarkerItem):
    """A door's estimate: a square marker that a click selects (to edit its width and
    type in the attributes dock); it never moves (doors are evidence)."""

    def __init__(self, landmark_id: str, point: tuple[float, float], phi: float | None):
        super().__init__(
            point, "square", style.DOOR, style.rgba(255, 255, 255), size=8, phi=phi, width=1.2
        )
        self.landmark_id = landmark_id
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable)
        self.setAcceptedMouseButtons(Qt.MouseButton.LeftButton)
        self.setCursor(Qt.CursorShape.PointingHandCursor)

    def boundingRect(self) -> QRectF:
        r = self.size / 2 + 6  # room for the selection ring
        return super().boundingRect().united(QRectF(-r, -r, 2 * r, 2 * r))

    def paint(self, painter, option, widget=None) -> None:  # noqa: ANN001 - Qt signature
        _without_selection_box(option)
        super().paint(painter, option, widget)
        if self.isSelected():
            painter.setPen(QPen(style.SELECTION, 2.2))
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawEllipse(QPointF(0, 0), self.size / 2 + 4, self.size / 2 + 4)

    def itemChange(self, change: QGraphicsItem.GraphicsItemChange, value: object) -> object:
        if change == QGraphicsItem.GraphicsItemChange.ItemSelectedHasChanged:
            self.update()
        return super().itemChange(change, value)
