"""Direct edits from the canvas, turned into commands on the session's undo stack."""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry import LineString

from floored.app import edits
from floored.app.layers import MapScene
from floored.app.session import Session
from floored.commands import Command, MacroCommand
from floored.geometry import ring_polygon
from floored.model import turn_points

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

    def _one_step(self, text: str, commands: list[Command]) -> bool:
        """Push one command as it is, several as one undo step."""
        if not commands:
            return False
        return self._push(commands[0] if len(commands) == 1 else MacroCommand(text, commands))

    def move_selected(self, dx: float, dy: float) -> bool:
        """Translate every selected room and wall by (dx, dy) metres, as one undo step;
        False when nothing is selected or the move is nil."""
        selected = self.scene.selected_elements()
        if not selected or abs(dx) + abs(dy) <= MIN_MOVE:
            return False
        commands = [
            edits.move_room(ident, dx, dy) if kind == "room" else edits.move_wall(ident, dx, dy)
            for kind, ident in selected
        ]
        return self._one_step(
            f"Move {len(commands)} elements by ({dx:+.2f}, {dy:+.2f}) m", commands
        )

    def selection_centroid(self) -> tuple[float, float] | None:
        """The centroid of the selection: of the selected rooms' areas, or, with walls
        only, of the walls' lengths; None when nothing is selected."""
        selected = self.scene.selected_elements()
        fmap = self.session.current_map()
        rooms = {r.id: r for r in fmap.rooms}
        walls = {w.id: w for w in fmap.walls}
        weighted: list[tuple[float, float, float]] = []
        for kind, ident in selected:
            if kind == "room" and ident in rooms:
                poly = ring_polygon(rooms[ident].polygon)
                c = poly.centroid
                weighted.append((poly.area, c.x, c.y))
        if not weighted:
            for kind, ident in selected:
                if kind == "wall" and ident in walls:
                    line = LineString([walls[ident].a, walls[ident].b])
                    c = line.centroid
                    weighted.append((line.length, c.x, c.y))
        total = sum(w for w, _, _ in weighted)
        if not weighted or total <= 0:
            return None
        return (
            sum(w * x for w, x, _ in weighted) / total,
            sum(w * y for w, _, y in weighted) / total,
        )

    def rotate_selected(self, degrees: float) -> bool:
        """Turn every selected room and wall by ``degrees`` counter-clockwise about the
        selection's centroid, as one undo step; False when nothing turns."""
        centre = self.selection_centroid()
        if centre is None or abs(degrees) < 1e-9:
            return False
        cx, cy = centre
        angle = math.radians(degrees)
        walls = {w.id: w for w in self.session.current_map().walls}
        commands: list[Command] = []
        for kind, ident in self.scene.selected_elements():
            if kind == "room":
                commands.append(edits.rotate_room(ident, angle, cx, cy))
            elif ident in walls:
                wall = walls[ident]
                ends = turn_points(np.array([wall.a, wall.b], dtype=np.float64), angle, centre)
                for end, (x, y) in zip(("a", "b"), ends, strict=True):
                    commands.append(edits.move_wall_end(ident, end, float(x), float(y)))
        text = f"Rotate the selection by {degrees:+.1f}° about ({cx:.2f}, {cy:.2f})"
        return self._one_step(text, commands)
