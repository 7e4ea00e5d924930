"""CAD layers and drawing styles: one table that every export backend reads.

Layer names follow the US National CAD Standard (discipline ``A``, major group, minor
group), so a CAD user finds walls on ``A-WALL`` and room boundaries on ``A-AREA-ROOM``
as in any architectural drawing. Colours are AutoCAD Color Index (ACI) numbers for DXF
and RGB for the raster and SVG plan.
"""

from __future__ import annotations

from dataclasses import dataclass

RGB = tuple[int, int, int]


@dataclass(frozen=True)
class Layer:
    """A CAD layer: name, ACI colour, line type, line weight (1/100 mm), plotting state."""

    name: str
    description: str
    aci: int
    linetype: str = "CONTINUOUS"
    lineweight: int = 25
    on: bool = True
    plot: bool = True


WALL = "A-WALL"
WALL_PATT = "A-WALL-PATT"
WALL_CNTR = "A-WALL-CNTR"
DOOR = "A-DOOR"
HALL = "A-AREA-HALL"
ROOM = "A-AREA-ROOM"
TEXT = "A-ANNO-TEXT"
ROOM_TAG = "A-AREA-IDEN"
TITLE = "A-ANNO-TTLB"
LANDMARK = "A-ANNO-LMRK"
TRACE = "A-ANNO-TRCE"
NOPLOT = "G-ANNO-NPLT"

LAYERS: dict[str, Layer] = {
    layer.name: layer
    for layer in (
        Layer(WALL, "Walls: the outline of each wall run", aci=7, lineweight=35),
        Layer(WALL_PATT, "Walls: solid fill", aci=8, lineweight=0),
        Layer(
            WALL_CNTR,
            "The plan's wall lines (estimated wall faces); not plotted",
            aci=9,
            lineweight=13,
            on=False,
            plot=False,
        ),
        Layer(DOOR, "Doors: leaf and swing", aci=3, lineweight=25),
        Layer(HALL, "Hallway area boundaries", aci=8, linetype="DASHED", lineweight=18),
        Layer(ROOM, "Room area boundaries", aci=5, lineweight=25),
        Layer(TEXT, "Room labels: number, name and area", aci=7, lineweight=18),
        Layer(ROOM_TAG, "Room tags: ROOM blocks with the schedule's attributes", aci=7),
        Layer(TITLE, "Sheet frame, title block, north arrow and scale bar", aci=7),
        Layer(LANDMARK, "Posters and other landmarks", aci=6, lineweight=18),
        Layer(
            TRACE,
            "Crowdsourced walking traces",
            aci=30,
            linetype="DOT",
            lineweight=13,
            on=False,
            plot=False,
        ),
        Layer(NOPLOT, "Viewport frames; never plotted", aci=8, plot=False),
    )
}
"""Every layer floored writes, in drawing order; traces are off and not plotted."""

LINETYPES: dict[str, tuple[str, tuple[float, ...]]] = {
    "DASHED": ("Dashed __ __ __", (0.75, 0.5, -0.25)),
    "DOT": ("Dot . . . .", (0.2, 0.0, -0.2)),
}
"""Line type patterns in metres (ezdxf format: total length, then dash/gap lengths)."""


@dataclass(frozen=True)
class Style:
    """How the presentation plan strokes and fills a primitive (widths in metres)."""

    stroke: RGB | None = (0, 0, 0)
    width: float = 0.02
    fill: RGB | None = None
    dash: tuple[float, ...] | None = None


STYLES: dict[str, Style] = {
    HALL: Style(stroke=(150, 150, 150), width=0.03, fill=(232, 232, 232)),
    ROOM: Style(stroke=(90, 90, 90), width=0.04, fill=(252, 236, 200)),
    WALL: Style(stroke=(20, 20, 20), width=0.15),
    DOOR: Style(stroke=(0, 110, 60), width=0.03, fill=(255, 255, 255)),
    LANDMARK: Style(stroke=(150, 0, 150), width=0.03, fill=(220, 80, 220)),
    TEXT: Style(stroke=(30, 30, 30), width=0.0),
    TRACE: Style(stroke=(230, 120, 0), width=0.03, dash=(0.2, 0.2)),
}
"""The presentation plan's look per layer."""
