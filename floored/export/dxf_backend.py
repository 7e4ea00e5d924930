"""DXF backend (ezdxf): an R2010 drawing in metres at true coordinates.

One layer per element kind (see :mod:`floored.export.layers`); hallways and rooms as
closed LWPOLYLINEs (a hallway's holes as their own closed polylines), circular rooms
as CIRCLEs; walls with thickness as the closed outline of each wall run on A-WALL with
a SOLID hatch on A-WALL-PATT (the plan's wall lines as LINEs on the unplotted
A-WALL-CNTR); doors as INSERTs of the block ``DOOR`` rotated to their wall and scaled to
their width; posters and other landmarks as POINTs; room labels as MTEXT, each with a
room tag: an INSERT of the block ``ROOM`` whose ATTRIBs NUMBER, NAME, USE and AREA (m²)
CAD's attribute extraction (AutoCAD DATAEXTRACTION, BricsCAD, ezdxf) turns into a room
schedule.

The tag's ATTRIBs are invisible and the MTEXT shows the same text: LibreCAD 2.2 (and
with it ``librecad dxf2pdf``) reads no ATTRIB entities, so visible attributes would
print nothing there, and visible attributes beside the MTEXT would print twice
elsewhere. (ATTDISP ON shows them in AutoCAD.)

Every entity carries the id of the map element it draws as XDATA of the application
``FLOORED`` (escaped by :func:`floored.export.text.dxf_string`). The sheet layout, title
block and print variables are set by :mod:`floored.export.dxf_plot`.

Speed: ezdxf builds the document's skeleton (header, tables, the DOOR, ROOM and TITLE
blocks, the layout and its viewport, the objects), but the map's entities, thousands on
a large floor, are written straight to DXF tags by :class:`EntityWriter`, with handles
from the document's own handle generator, and spliced into the ENTITIES section when the
file is written. Building ezdxf objects for them and exporting those took 1.5 s of CPU
for 500 rooms (2,000 ATTRIBs), against 0.1 s now; the tags are the ones ezdxf writes for
the same entities, group code for group code and in the same order (the same file but
for handle numbers), and the tests read every export back with ezdxf and audit it.
"""

from __future__ import annotations

import io
import math

import ezdxf
from ezdxf import const
from ezdxf.document import Drawing
from ezdxf.tools.text import escape_dxf_line_endings, split_mtext_string

from floored.export.backend import Backend
from floored.export.drawing import DOOR_WIDTH, Scene
from floored.export.dxf_plot import setup_plot
from floored.export.layers import LAYERS, LINETYPES, ROOM_TAG, WALL, WALL_PATT
from floored.export.primitives import Circle, Door, Line, Point, Polygon, Polyline, Text
from floored.export.sheet import TAG_MM, place_sheet
from floored.export.text import dxf_string

APPID = "FLOORED"
"""XDATA application name under which each entity records its map element's id."""
DOOR_BLOCK = "DOOR"
ROOM_BLOCK = "ROOM"
ROOM_TAGS = (
    ("NUMBER", "Room number"),
    ("NAME", "Room name"),
    ("USE", "Room use"),
    ("AREA", "Area (m2)"),
)
"""The ROOM block's attribute tags and prompts, in schedule order."""
POINT_SIZE = 0.3
"""Metres: how large CAD programs draw a POINT ($PDSIZE), with $PDMODE 34 (circle, cross)."""


ENTITIES_START = "  0\nSECTION\n  2\nENTITIES\n"
"""How ezdxf starts the ENTITIES section, after which the writer's entities go."""
_XY = " 10\n%r\n 20\n%r\n"
_XYZ = " 10\n%r\n 20\n%r\n 30\n0.0\n"


class EntityWriter:
    """Model space entities as DXF tag text, in the group codes and order ezdxf writes
    them (AutoCAD's R2010 reference): each entity's handle comes from ``doc``'s handle
    generator, so ezdxf's ``$HANDSEED`` and any later entity stay past them."""

    def __init__(self, doc: Drawing) -> None:
        self.owner: str = doc.modelspace().block_record_handle  # type: ignore[assignment]
        self.next_handle = doc.entitydb.handles.next
        self.chunks: list[str] = []
        self.handle = ""
        """The handle of the entity last started."""

    def head(self, kind: str, layer: str, owner: str | None = None) -> str:
        """``kind``'s start through its AcDbEntity group (new handle, owner, layer)."""
        self.handle = self.next_handle()
        return (
            f"  0\n{kind}\n  5\n{self.handle}\n330\n{owner or self.owner}\n"
            f"100\nAcDbEntity\n  8\n{layer}\n"
        )

    @staticmethod
    def xdata(source: str) -> str:
        """The XDATA naming the map element ``source``."""
        return f"1001\n{APPID}\n1000\n{dxf_string(source)}\n"

    @staticmethod
    def vertices(points: list[list[float]]) -> str:
        """Group 10/20 pairs, one per point, formatted as ezdxf formats floats."""
        flat = [float(v) for xy in points for v in xy]
        return (_XY * len(points)) % tuple(flat)

    def lwpolyline(self, layer: str, points: list[list[float]], closed: bool, source: str) -> None:
        self.chunks.append(
            self.head("LWPOLYLINE", layer)
            + f"100\nAcDbPolyline\n 90\n{len(points)}\n 70\n{int(closed)}\n"
            + self.vertices(points)
            + self.xdata(source)
        )

    def hatch(self, layer: str, rings: list[list[list[float]]], source: str) -> None:
        """A SOLID hatch whose first ring is the outer boundary, the others its holes."""
        paths = "".join(
            f" 92\n3\n 72\n0\n 73\n1\n 93\n{len(r)}\n" + self.vertices(r) + " 97\n0\n"
            for r in rings
        )
        self.chunks.append(
            self.head("HATCH", layer)
            + "100\nAcDbHatch\n 10\n0.0\n 20\n0.0\n 30\n0.0\n210\n0.0\n220\n0.0\n230\n1.0\n"
            + f"  2\nSOLID\n 70\n1\n 71\n0\n 91\n{len(rings)}\n"
            + paths
            + " 75\n0\n 76\n1\n 98\n0\n"
            + self.xdata(source)
        )

    def line(self, layer: str, a: tuple[float, float], b: tuple[float, float], source: str) -> None:
        ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])
        self.chunks.append(
            self.head("LINE", layer)
            + f"100\nAcDbLine\n 10\n{ax!r}\n 20\n{ay!r}\n 30\n0.0\n"
            + f" 11\n{bx!r}\n 21\n{by!r}\n 31\n0.0\n"
            + self.xdata(source)
        )

    def circle(self, layer: str, center: tuple[float, float], radius: float, source: str) -> None:
        self.chunks.append(
            self.head("CIRCLE", layer)
            + "100\nAcDbCircle\n"
            + _XYZ % (float(center[0]), float(center[1]))
            + f" 40\n{float(radius)!r}\n"
            + self.xdata(source)
        )

    def point(self, layer: str, at: tuple[float, float], source: str) -> None:
        self.chunks.append(
            self.head("POINT", layer)
            + "100\nAcDbPoint\n"
            + _XYZ % (float(at[0]), float(at[1]))
            + self.xdata(source)
        )

    def insert(
        self,
        layer: str,
        block: str,
        at: tuple[float, float],
        source: str,
        scale: float = 1.0,
        rotation: float = 0.0,
        attribs: bool = False,
    ) -> None:
        """An INSERT of ``block`` (41/42 and 50 only when not 1 and 0: ezdxf omits
        defaults); ``attribs`` marks ATTRIBs to follow (66, see :meth:`room_tag`)."""
        scale, rotation = float(scale), float(rotation)  # repr of a numpy float is no DXF
        self.chunks.append(
            self.head("INSERT", layer)
            + "100\nAcDbBlockReference\n"
            + (" 66\n1\n" if attribs else "")
            + f"  2\n{block}\n"
            + _XYZ % (float(at[0]), float(at[1]))
            + (f" 41\n{scale!r}\n 42\n{scale!r}\n" if scale != 1.0 else "")
            + (f" 50\n{rotation!r}\n" if rotation != 0.0 else "")
            + self.xdata(source)
        )

    def mtext(
        self, layer: str, at: tuple[float, float], height: float, text: str, source: str
    ) -> None:
        """Centred MTEXT; content longer than 250 characters in group 3 chunks, as ezdxf
        (and the DXF reference) splits it."""
        chunks = split_mtext_string(escape_dxf_line_endings(text), size=250) or [""]
        content = "".join(f"  3\n{c}\n" for c in chunks[:-1]) + f"  1\n{chunks[-1]}\n"
        self.chunks.append(
            self.head("MTEXT", layer)
            + "100\nAcDbMText\n"
            + _XYZ % (float(at[0]), float(at[1]))
            + f" 40\n{float(height)!r}\n 71\n5\n"
            + content
            + self.xdata(source)
        )

    def room_tag(self, layer: str, item: Text, k: float) -> None:
        """INSERT of ROOM, its invisible middle-centred ATTRIBs, SEQEND; handles are
        given in ezdxf's order (INSERT, SEQEND, ATTRIBs)."""
        x, y = float(item.at[0]), float(item.at[1])
        h = float(item.height)
        self.insert(layer, ROOM_BLOCK, item.at, item.source, scale=k, attribs=True)
        seqend = self.head("SEQEND", layer, owner=self.handle)
        values = dict(item.fields)
        parts = []
        for i, (tag, _prompt) in enumerate(ROOM_TAGS):
            ay = y + (1.5 - i) * 1.6 * h
            parts.append(
                self.head("ATTRIB", layer)
                + "100\nAcDbText\n"
                + _XYZ % (x, ay)
                + f" 40\n{h!r}\n  1\n{text_escape(values.get(tag, ''))}\n 72\n1\n"
                + f" 11\n{x!r}\n 21\n{ay!r}\n 31\n0.0\n"
                + f"100\nAcDbAttribute\n  2\n{tag}\n 70\n{const.ATTRIB_INVISIBLE}\n 74\n2\n"
            )
        self.chunks.append("".join(parts) + seqend)

    def text(self) -> str:
        """Everything written, in order."""
        return "".join(self.chunks)


class DxfBackend(Backend):
    """Builds the DXF: an ezdxf document for its skeleton and an :class:`EntityWriter`
    for the map's entities; :meth:`to_bytes` gives the file's content."""

    def __init__(self) -> None:
        self.doc: Drawing = new_document()
        self.msp = self.doc.modelspace()
        self.out = EntityWriter(self.doc)

    def begin(self, scene: Scene) -> None:
        self.scene = scene

    def draw_polygon(self, item: Polygon) -> None:
        rings = [item.exterior.tolist(), *(h.tolist() for h in item.holes)]
        for ring in rings:
            self.out.lwpolyline(item.layer, ring, True, item.source)
        if item.layer == WALL:  # a wall run: solid, as walls in section are drawn
            self.out.hatch(WALL_PATT, rings, item.source)

    def draw_polyline(self, item: Polyline) -> None:
        self.out.lwpolyline(item.layer, item.points.tolist(), item.closed, item.source)

    def draw_line(self, item: Line) -> None:
        self.out.line(item.layer, item.a, item.b, item.source)

    def draw_circle(self, item: Circle) -> None:
        self.out.circle(item.layer, item.center, item.radius, item.source)

    def draw_door(self, item: Door) -> None:
        k = item.width / DOOR_WIDTH
        rotation = math.degrees(item.angle) % 360.0
        self.out.insert(item.layer, DOOR_BLOCK, item.at, item.source, scale=k, rotation=rotation)

    def draw_point(self, item: Point) -> None:
        self.out.point(item.layer, item.at, item.source)

    def draw_text(self, item: Text) -> None:
        text = "\\P".join(mtext_escape(s) for s in item.lines)
        self.out.mtext(item.layer, item.at, item.height, text, item.source)
        if item.fields:
            # An INSERT of ROOM scaled so its 2.5 mm attributes are item.height tall.
            self.out.room_tag(ROOM_TAG, item, item.height / TAG_MM)

    def finish(self) -> None:
        """Set the extents to the sheet (the title block is drawn in model space), then the
        layout and print variables."""
        sheet = self.scene.sheet or place_sheet(self.scene.bounds, None)
        xmin, ymin = sheet.to_model(0.0, 0.0)
        xmax, ymax = sheet.to_model(sheet.width_mm, sheet.height_mm)
        self.msp.dxf.extmin = (xmin, ymin, 0.0)
        self.msp.dxf.extmax = (xmax, ymax, 0.0)
        self.msp.dxf.limmin = (xmin, ymin)
        self.msp.dxf.limmax = (xmax, ymax)
        self.doc.set_modelspace_vport(
            height=(ymax - ymin) * 1.05, center=((xmin + xmax) / 2, (ymin + ymax) / 2)
        )
        setup_plot(self.doc, sheet, self.scene.name, self.scene.north, mtext_escape)

    def to_bytes(self) -> bytes:
        """The DXF file, encoded as its version requires (UTF-8 for R2010): ezdxf's
        document with the writer's entities first in its ENTITIES section (before the
        title block's INSERT, as they were drawn)."""
        stream = io.StringIO()
        self.doc.write(stream)
        head, marker, tail = stream.getvalue().partition(ENTITIES_START)
        if not marker:  # pragma: no cover - ezdxf always writes an ENTITIES section
            raise RuntimeError("ezdxf wrote no ENTITIES section")
        return self.doc.encode(head + marker + self.out.text() + tail)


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
    add_room_block(doc)
    return doc


def add_room_block(doc: Drawing) -> None:
    """The block ``ROOM``, drawn in paper millimetres (an INSERT scales it by the plot
    scale): one invisible ATTDEF per :data:`ROOM_TAGS`, 2.5 mm tall, stacked about the
    origin."""
    block = doc.blocks.new(
        ROOM_BLOCK, base_point=(0, 0), dxfattribs={"description": "floored room tag"}
    )
    for i, (tag, prompt) in enumerate(ROOM_TAGS):
        at = (0.0, (1.5 - i) * 1.6 * TAG_MM)
        d = block.add_attdef(
            tag,
            at,
            "",
            height=TAG_MM,
            dxfattribs={"prompt": prompt, "flags": const.ATTRIB_INVISIBLE},
        )
        d.set_placement(at, align=ezdxf.enums.TextEntityAlignment.MIDDLE_CENTER)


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


def text_escape(s: str) -> str:
    """Text shown literally by TEXT and ATTRIB, in ASCII: characters beyond ASCII and the
    backslash as ``\\U+XXXX`` (as :func:`mtext_escape`), and ``%%`` (the start of TEXT's
    control codes such as ``%%d``) as ``%\\U+0025``."""
    s = s.replace("\\", "\\U+005C").replace("%%", "%\\U+0025")
    return "".join(
        c if ord(c) < 128 else f"\\U+{ord(c):04X}" if ord(c) < 0x10000 else "?" for c in s
    )
