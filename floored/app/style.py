"""The editor's look: one table of layer colours, pens and z-order, read by the canvas
items and by the legend, so what the legend shows is what the canvas draws."""

from __future__ import annotations

from dataclasses import dataclass

from PySide6.QtCore import Qt
from PySide6.QtGui import QBrush, QColor, QPen
from PySide6.QtWidgets import QLabel


@dataclass(frozen=True)
class LayerStyle:
    """How one canvas layer is drawn and listed in the legend."""

    key: str
    title: str
    z: float
    stroke: QColor
    fill: QColor | None = None
    width: float = 1.0
    dash: bool = False
    symbol: str = "area"  # area | line | dots | marker
    default_visible: bool = True

    def pen(self, width: float | None = None) -> QPen:
        """A cosmetic pen (constant width in pixels at every zoom)."""
        pen = QPen(self.stroke, width if width is not None else self.width)
        pen.setCosmetic(True)
        pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
        pen.setCapStyle(Qt.PenCapStyle.RoundCap)
        if self.dash:
            pen.setStyle(Qt.PenStyle.DashLine)
        return pen

    def brush(self) -> QBrush:
        """The fill brush, or no brush."""
        return QBrush(self.fill) if self.fill is not None else QBrush(Qt.BrushStyle.NoBrush)


def rgba(r: int, g: int, b: int, a: int = 255) -> QColor:
    """A QColor from 0-255 components."""
    return QColor(r, g, b, a)


BACKGROUND = rgba(250, 250, 248)
GRID_MINOR = rgba(236, 236, 232)
GRID_MAJOR = rgba(216, 216, 210)
TEXT = rgba(40, 40, 44)
HALO = rgba(255, 255, 255, 220)

HALLWAYS = LayerStyle(
    "hallways", "Hallways", 10, rgba(120, 150, 180), rgba(214, 228, 240), 1.2, symbol="area"
)
ROOMS = LayerStyle(
    "rooms", "Rooms", 20, rgba(170, 130, 70), rgba(250, 236, 208, 235), 1.2, symbol="area"
)
TRACES = LayerStyle("traces", "Traces", 30, rgba(30, 140, 125, 120), None, 1.0, symbol="line")
SAMPLES = LayerStyle("samples", "Particle samples", 40, rgba(92, 70, 190, 90), None, symbol="dots")
WALLS = LayerStyle("walls", "Walls", 50, rgba(34, 34, 38), None, 2.6, symbol="line")
TRUTH = LayerStyle(
    "truth", "Truth overlay", 55, rgba(30, 130, 60, 150), None, 1.0, dash=True, symbol="line"
)
LANDMARKS = LayerStyle(
    "landmarks",
    "Landmark estimates",
    60,
    rgba(60, 60, 70),
    rgba(230, 120, 40),
    1.0,
    symbol="marker",
)
CORNERS = LayerStyle(
    "corners", "Corners", 70, rgba(60, 60, 70), rgba(224, 155, 0), 1.0, symbol="marker"
)
PROPOSALS = LayerStyle(
    "proposals", "Proposals", 80, rgba(255, 127, 14, 200), None, 1.6, dash=True, symbol="line"
)
LABELS = LayerStyle("labels", "Labels", 85, TEXT, None, symbol="marker")

LAYERS: tuple[LayerStyle, ...] = (
    SAMPLES,
    TRACES,
    WALLS,
    HALLWAYS,
    ROOMS,
    LANDMARKS,
    CORNERS,
    TRUTH,
    PROPOSALS,
    LABELS,
)
"""Every layer, in the order the legend lists them."""

HIGHLIGHT = rgba(255, 90, 0)
HIGHLIGHT_FILL = rgba(255, 140, 40, 60)
SELECTION = rgba(0, 120, 215)
HANDLE_FILL = rgba(255, 255, 255)

DOOR = rgba(27, 138, 90)
POSTER = rgba(176, 58, 154)
OTHER = rgba(110, 110, 120)

STATE_COLOURS = {
    "pending": rgba(240, 120, 10, 190),
    "accepted": rgba(46, 157, 79, 150),
    "rejected": rgba(200, 69, 59, 130),
    "stale": rgba(120, 120, 120, 150),
    "proposed": rgba(224, 155, 0),
}
"""Proposal review states and corner statuses."""

PROBLEM_COLOURS = {"error": rgba(200, 30, 45), "warning": rgba(200, 130, 0)}
"""The validator's selected problem, by severity."""

Z_HIGHLIGHT = 90
Z_PROBLEM = 91
Z_HANDLES = 95


def details_label(object_name: str, min_height: int) -> QLabel:
    """The boxed, selectable rich-text pane under a list that shows its current item
    whole (the proposals' and the validator's)."""
    label = QLabel("")
    label.setObjectName(object_name)
    label.setWordWrap(True)
    label.setTextFormat(Qt.TextFormat.RichText)
    label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
    label.setStyleSheet(
        "QLabel { background: #f6f6f4; border: 1px solid #ddd; border-radius: 3px; padding: 4px; }"
    )
    label.setMinimumHeight(min_height)
    return label
