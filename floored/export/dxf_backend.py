"""DXF backend (ezdxf): an R2010 drawing in metres at true coordinates.

One layer per element kind (see :mod:`floored.export.layers`); hallways and rooms as
closed LWPOLYLINEs (a hallway's holes as their own closed polylines), circular rooms
as CIRCLEs, walls as LINEs, doors as INSERTs of the block ``DOOR`` rotated to their
wall, posters and other landmarks as POINTs, room labels as MTEXT. Every entity carries
the id of the map element it draws as XDATA of the application ``FLOORED`` (escaped
by :func:`floored.export.text.dxf_string`). The sheet
layout and print variables are set by :mod:`floored.export.dxf_plot`.
"""

from __future__ import annotations

import io
import math

import ezdxf
from ezdxf.document import Drawing
from ezdxf.entities import DXFGraphic
from ezdxf.enums import MTextEntityAlignment

from floored.export.backend import Backend
from floored.export.drawing import DOOR_WIDTH, Scene
from floored.export.dxf_plot import setup_plot
from floored.export.layers import LAYERS, LINETYPES
from floored.export.primitives import Circle, Door, Line, Point, Polygon, Polyline, Text
from floored.export.text import dxf_string

APPID = "FLOORED"
"""XDATA application name under which each entity records its map element's id."""
DOOR_BLOCK = "DOOR"
POINT_SIZE = 0.3
"""Metres: how large CAD programs draw a POINT ($PDSIZE), with $PDMODE 34 (circle, cross)."""


class DxfBackend(Backend):
    """Builds an ezdxf document; :meth:`to_bytes` gives the DXF file's content."""

    def __init__(self) -> None:
        self.doc: Drawing = new_document()
        self.msp = self.doc.modelspace()

    def begin(self, scene: Scene) -> None:
        self.scene = scene

    def _tag(self, entity: DXFGraphic, source: str) -> None:
        entity.set_xdata(APPID, [(1000, dxf_string(source))])

    def draw_polygon(self, item: Polygon) -> None:
        for ring in (item.exterior, *item.holes):
            e = self.msp.add_lwpolyline(ring.tolist(), close=True, dxfattribs={"layer": item.layer})
            self._tag(e, item.source)

    def draw_polyline(self, item: Polyline) -> None:
        e = self.msp.add_lwpolyline(
            item.points.tolist(), close=item.closed, dxfattribs={"layer": item.layer}
        )
        self._tag(e, item.source)

    def draw_line(self, item: Line) -> None:
        self._tag(self.msp.add_line(item.a, item.b, dxfattribs={"layer": item.layer}), item.source)

    def draw_circle(self, item: Circle) -> None:
        self._tag(
            self.msp.add_circle(item.center, item.radius, dxfattribs={"layer": item.layer}),
            item.source,
        )

    def draw_door(self, item: Door) -> None:
        k = item.width / DOOR_WIDTH
        e = self.msp.add_blockref(
            DOOR_BLOCK,
            item.at,
            dxfattribs={
                "layer": item.layer,
                "rotation": math.degrees(item.angle) % 360.0,
                "xscale": k,
                "yscale": k,
            },
        )
        self._tag(e, item.source)

    def draw_point(self, item: Point) -> None:
        self._tag(self.msp.add_point(item.at, dxfattribs={"layer": item.layer}), item.source)

    def draw_text(self, item: Text) -> None:
        text = "\\P".join(mtext_escape(s) for s in item.lines)
        e = self.msp.add_mtext(text, dxfattribs={"layer": item.layer, "char_height": item.height})
        e.set_location(item.at, attachment_point=MTextEntityAlignment.MIDDLE_CENTER)
        self._tag(e, item.source)

    def finish(self) -> None:
        bounds = self.scene.bounds or (0.0, 0.0, 1.0, 1.0)
        xmin, ymin, xmax, ymax = bounds
        self.msp.dxf.extmin = (xmin, ymin, 0.0)
        self.msp.dxf.extmax = (xmax, ymax, 0.0)
        self.msp.dxf.limmin = (xmin, ymin)
        self.msp.dxf.limmax = (xmax, ymax)
        self.doc.set_modelspace_vport(
            height=max(ymax - ymin, 1.0) * 1.1, center=((xmin + xmax) / 2, (ymin + ymax) / 2)
        )
        setup_plot(self.doc, bounds)

    def to_bytes(self) -> bytes:
        """The DXF file, encoded as its version requires (UTF-8 for R2010)."""
        stream = io.StringIO()
        self.doc.write(stream)
        return self.doc.encode(stream.getvalue())


def new_document() -> Drawing:
    """An empty R2010 metre drawing with floored's line types, layers and DOOR block."""
    doc = ezdxf.new("R2010", units=6)
    doc.header["$INSUNITS"] = 6  # metres
    doc.header["$MEASUREMENT"] = 1  # metric
    doc.header["$LUNITS"] = 2  # decimal
    doc.header["$LUPREC"] = 3  # millimetres
    doc.header["$AUNITS"] = 0  # decimal degrees
    doc.header["$LTSCALE"] = 1.0  # line type patterns are defined in metres
    doc.header["$PDMODE"] = 34
    doc.header["$PDSIZE"] = POINT_SIZE
    doc.appids.add(APPID)
    for name, (description, pattern) in LINETYPES.items():
        if name not in doc.linetypes:
            doc.linetypes.add(name, pattern=list(pattern), description=description)
    for layer in LAYERS.values():
        entry = doc.layers.add(
            layer.name, color=layer.aci, linetype=layer.linetype, lineweight=layer.lineweight
        )
        entry.description = layer.description
        entry.dxf.plot = int(layer.plot)
        if not layer.on:
            entry.off()
    add_door_block(doc)
    return doc


def add_door_block(doc: Drawing, width: float = DOOR_WIDTH) -> None:
    """The block ``DOOR``: the opening along x centred on the origin, hinge at
    (-width/2, 0), leaf open at 90 degrees into +y with its quarter-circle swing.

    Its entities are on layer 0 BYLAYER, so an INSERT draws them in its own layer's
    colour and line type (the usual CAD convention for blocks).
    """
    block = doc.blocks.new(
        DOOR_BLOCK, base_point=(0, 0), dxfattribs={"description": "floored door, 0.9 m leaf"}
    )
    h = width / 2
    block.add_line((-h, 0), (-h, width))
    block.add_arc(center=(-h, 0), radius=width, start_angle=0, end_angle=90)
    block.add_line((-h, 0), (h, 0), dxfattribs={"linetype": "DOT"})


def mtext_escape(s: str) -> str:
    """Text shown literally by MTEXT, in ASCII.

    Backslash and braces are MTEXT format codes, so they are escaped. Characters beyond
    ASCII (the ² of m²) become ``\\U+XXXX``: R2010 files are UTF-8, but GDAL decodes
    them with ``$DWGCODEPAGE`` (ANSI_1252) and showed "mÂ²"; the escape reads right in
    AutoCAD, LibreCAD, GDAL and ezdxf alike.
    """
    s = s.replace("\\", "\\\\").replace("{", "\\{").replace("}", "\\}")
    return "".join(
        c if ord(c) < 128 else f"\\U+{ord(c):04X}" if ord(c) < 0x10000 else "?" for c in s
    )
