"""Direct edits from the canvas, turned into commands on the session's undo stack."""

from __future__ import annotations

from floored.app import edits
from floored.app.layers import MapScene
from floored.app.session import Session
from floored.commands import Command

MIN_MOVE = 1e-6
"""Metres; a drag shorter than this changes nothing and makes no undo step."""


class Editor:
    """The canvas items' :class:`~floored.app.edit_items.EditSink`."""

    def __init__(self, session: Session, scene: MapScene):
        self.session = session
        self.scene = scene

    def _push(self, command: Command) -> bool:
        return self.session.push(command)

    def move_room(self, room_id: str, dx: float, dy: float) -> bool:
        return abs(dx) + abs(dy) > MIN_MOVE and self._push(edits.move_room(room_id, dx, dy))

    def rotate_room(self, room_id: str, angle: float, cx: float, cy: float) -> bool:
        return abs(angle) > 1e-9 and self._push(edits.rotate_room(room_id, angle, cx, cy))

    def move_room_vertex(self, room_id: str, index: int, x: float, y: float) -> bool:
        return self._push(edits.move_room_vertex(room_id, index, x, y))

    def move_wall_end(self, wall_id: str, end: str, x: float, y: float) -> bool:
        return self._push(edits.move_wall_end(wall_id, end, x, y))

    def move_wall(self, wall_id: str, dx: float, dy: float) -> bool:
        return abs(dx) + abs(dy) > MIN_MOVE and self._push(edits.move_wall(wall_id, dx, dy))

    def delete_selected(self) -> bool:
        """Delete the selected room or wall; False when nothing is selected."""
        selected = self.scene.selected_element()
        if selected is None:
            return False
        kind, ident = selected
        command = edits.delete_room(ident) if kind == "room" else edits.delete_wall(ident)
        return self._push(command)
