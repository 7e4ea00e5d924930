"""The backend side of the drawing walk: what a backend implements, and a recording one.

As in ezdxf's ``addons/drawing`` (frontend.py walks, backend.py draws), the walk in
:mod:`floored.export.drawing` knows the map and nothing about output formats, and a
backend knows one output format and nothing about the map.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from floored.export.primitives import Circle, Door, Line, Point, Polygon, Polyline, Primitive, Text

if TYPE_CHECKING:
    from floored.export.drawing import Scene


class Backend:
    """Receives a scene's primitives in drawing order; each method defaults to a no-op.

    ``begin`` comes first with the whole scene (extents, north, name), then one
    ``draw_*`` call per primitive, then ``finish``.
    """

    def begin(self, scene: Scene) -> None:
        """Start drawing ``scene``."""

    def draw_polygon(self, item: Polygon) -> None:
        """Draw a closed area with its holes."""

    def draw_polyline(self, item: Polyline) -> None:
        """Draw an open or closed chain of points."""

    def draw_line(self, item: Line) -> None:
        """Draw a straight segment."""

    def draw_circle(self, item: Circle) -> None:
        """Draw a circle (filled like an area)."""

    def draw_door(self, item: Door) -> None:
        """Draw a door symbol."""

    def draw_point(self, item: Point) -> None:
        """Draw a point feature."""

    def draw_text(self, item: Text) -> None:
        """Draw a text label."""

    def finish(self) -> None:
        """Drawing is complete."""


DISPATCH: dict[type, str] = {
    Polygon: "draw_polygon",
    Polyline: "draw_polyline",
    Line: "draw_line",
    Circle: "draw_circle",
    Door: "draw_door",
    Point: "draw_point",
    Text: "draw_text",
}
"""The backend method that draws each primitive type."""


def send(item: Primitive, backend: Backend) -> None:
    """Hand one primitive to the backend method for its type."""
    getattr(backend, DISPATCH[type(item)])(item)


class RecordingBackend(Backend):
    """Records every call, so tests can compare exactly what a walk emits."""

    def __init__(self) -> None:
        self.scene: Scene | None = None
        self.items: list[Primitive] = []
        self.finished = False

    def begin(self, scene: Scene) -> None:
        self.scene = scene

    def draw_polygon(self, item: Polygon) -> None:
        self.items.append(item)

    def draw_polyline(self, item: Polyline) -> None:
        self.items.append(item)

    def draw_line(self, item: Line) -> None:
        self.items.append(item)

    def draw_circle(self, item: Circle) -> None:
        self.items.append(item)

    def draw_door(self, item: Door) -> None:
        self.items.append(item)

    def draw_point(self, item: Point) -> None:
        self.items.append(item)

    def draw_text(self, item: Text) -> None:
        self.items.append(item)

    def finish(self) -> None:
        self.finished = True

    def of(self, kind: type, layer: str | None = None) -> list[Primitive]:
        """The recorded primitives of one type (and layer, when given)."""
        return [p for p in self.items if type(p) is kind and (layer is None or p.layer == layer)]

    def by_layer(self) -> dict[str, int]:
        """How many primitives each layer received."""
        counts: dict[str, int] = {}
        for p in self.items:
            counts[p.layer] = counts.get(p.layer, 0) + 1
        return counts
