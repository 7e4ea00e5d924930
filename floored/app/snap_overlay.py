"""Snapping on the canvas: the :mod:`snapping` maths fed by the drags, and its marker.

The canvas items ask the scene's :class:`SnapController` where a dragged room, vertex
or wall end should land. The radius is :data:`RADIUS_PX` screen pixels turned into
metres at the view's scale; the grid is the minor grid the canvas draws. Holding Ctrl
(as in JOSM, where Ctrl keeps a dragged node from snapping) or Alt (as in iD) while
dragging turns snapping off for that drag; Edit > Snap (S) turns it off for good.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject, QPointF, Qt, Signal
from PySide6.QtGui import QColor

from floored.app.items import LayerRoot, MarkerItem
from floored.app.snapping import (
    Snapper,
    SnapTarget,
    nearest_vertex,
    vertex_right_angles,
    wall_right_angles,
)
from floored.model import FloorMap

RADIUS_PX = 10.0
"""Screen pixels within which a dragged point snaps (QGIS's default is 12, JOSM's 10)."""
MIN_GRID = 0.1
"""Metres; the grid never snaps finer than this (a survey is not more exact)."""
Z_SNAP = 97
"""Above the grips, so that the target shows under the dragged grip."""
COLOUR = QColor(230, 90, 0)
FREE = Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.AltModifier
"""Held while dragging: no snapping for this drag."""


class SnapController(QObject):
    """Where drags land, and the marker of the target they snapped to."""

    snapped = Signal(str)
    """A status text while a drag snaps ("Snapped to wall W3"); "" when it does not."""

    def __init__(
        self,
        plan: Callable[[], FloorMap],
        pixels_per_metre: Callable[[], float],
        grid: Callable[[], float],
        parent: QObject | None = None,
    ):
        super().__init__(parent)
        self._plan = plan
        self._ppm = pixels_per_metre
        self._grid = grid
        self.enabled = True
        self.root = LayerRoot("snap", Z_SNAP)
        self.target: SnapTarget | None = None
        """What the drag in progress snapped to, if anything."""
        self._cache: tuple[tuple[str, str, float], Snapper] | None = None

    def attach(self, scene) -> None:  # noqa: ANN001 - a MapScene (imports this module)
        """Draw the marker in ``scene`` and let its items find this controller."""
        scene.addItem(self.root)
        scene.snapping = self

    def invalidate(self) -> None:
        """The plan changed: build the targets anew on the next drag."""
        self._cache = None

    # -- what the items ask

    def active(self, modifiers: Qt.KeyboardModifier) -> bool:
        """Whether this drag snaps: snapping is on and neither Ctrl nor Alt is held."""
        return self.enabled and not (modifiers & FREE)

    def radius(self) -> float:
        """The snap radius in metres at the view's scale."""
        return RADIUS_PX / max(self._ppm(), 1e-9)

    def _snapper(self, kind: str, ident: str) -> Snapper:
        grid = max(MIN_GRID, self._grid())
        key = (kind, ident, grid)
        if self._cache is None or self._cache[0] != key:
            fmap = self._plan()
            self._cache = (
                key,
                Snapper(
                    fmap,
                    grid=grid,
                    skip_room=ident if kind == "room" else None,
                    skip_wall=ident if kind == "wall" else None,
                ),
            )
        return self._cache[1]

    def room_offset(
        self,
        room_id: str,
        polygon,  # noqa: ANN001 - an (n, 2) array
        dx: float,
        dy: float,
        grabbed: QPointF,
        modifiers: Qt.KeyboardModifier,
    ) -> tuple[float, float]:
        """Where a room dragged by (dx, dy) from ``grabbed`` lands."""
        if not self.active(modifiers):
            return self._show(None, dx, dy)
        anchor = nearest_vertex(polygon, grabbed.x(), grabbed.y())
        sx, sy, target = self._snapper("room", room_id).snap_offset(
            polygon, dx, dy, self.radius(), anchor
        )
        return self._show(target, sx, sy)

    def wall_offset(
        self,
        wall_id: str,
        ends,  # noqa: ANN001 - a (2, 2) array
        dx: float,
        dy: float,
        modifiers: Qt.KeyboardModifier,
    ) -> tuple[float, float]:
        """Where a whole wall dragged by (dx, dy) lands (one of its ends snaps)."""
        if not self.active(modifiers):
            return self._show(None, dx, dy)
        sx, sy, target = self._snapper("wall", wall_id).snap_offset(ends, dx, dy, self.radius())
        return self._show(target, sx, sy)

    def room_vertex(
        self,
        room_id: str,
        polygon,  # noqa: ANN001 - an (n, 2) array
        index: int,
        point: QPointF,
        modifiers: Qt.KeyboardModifier,
    ) -> QPointF:
        """Where a dragged room vertex lands (square to its neighbours' edges too)."""
        if not self.active(modifiers):
            self._show(None, 0, 0)
            return point
        target = self._snapper("room", room_id).snap_point(
            point.x(), point.y(), self.radius(), vertex_right_angles(polygon, index)
        )
        return self._point(target, point)

    def wall_end(
        self,
        wall_id: str,
        fixed: tuple[float, float],
        point: QPointF,
        modifiers: Qt.KeyboardModifier,
    ) -> QPointF:
        """Where a dragged wall end lands (square to the walls at its other end too)."""
        if not self.active(modifiers):
            self._show(None, 0, 0)
            return point
        angles = wall_right_angles(self._plan(), wall_id, fixed)
        target = self._snapper("wall", wall_id).snap_point(
            point.x(), point.y(), self.radius(), angles
        )
        return self._point(target, point)

    def done(self) -> None:
        """The drag ended: hide the marker."""
        self.target = None
        self.root.clear()
        self.snapped.emit("")

    # -- drawing

    def _point(self, target: SnapTarget | None, point: QPointF) -> QPointF:
        self._show(target, 0, 0)
        return QPointF(target.x, target.y) if target is not None else point

    def _show(self, target: SnapTarget | None, dx: float, dy: float) -> tuple[float, float]:
        """Draw the target (a ring, a square for points, a cross for the grid)."""
        changed = target != self.target
        self.target = target
        if changed:
            self.root.clear()
            if target is not None:
                symbol = {"vertex": "square", "wall end": "square", "grid": "plus"}.get(
                    target.kind, "ring"
                )
                MarkerItem(
                    (target.x, target.y), symbol, None, COLOUR, size=13, width=2.0
                ).setParentItem(self.root)
            self.snapped.emit(f"Snapped to {target.describe()}" if target is not None else "")
        return dx, dy
