"""Every export is read back before it is renamed into place.

Each check reads the bytes with a reader independent of the writer and raises
:class:`~floored.errors.OutputError` when they do not parse, so that a bug in an export
is an internal error (exit 1) and the old file stays: DXF by ezdxf's reader, SVG by
``xml.etree``, PNG by walking its chunks (signature, lengths, CRCs, the IEND chunk and
text chunks within Pillow's limit), the world file and the ROS YAML as ASCII lines.
"""

from __future__ import annotations

import io
import struct
import zlib
from xml.etree import ElementTree

from floored.errors import OutputError

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
MAX_TEXT_CHUNK = 1 << 20
"""Bytes of a PNG text chunk that Pillow still reads (its ``ImageFile.MAX_TEXT_CHUNK``)."""


def check_dxf(data: bytes) -> None:
    """The DXF reads back with ezdxf (its strict reader, not the recover mode)."""
    import ezdxf
    from ezdxf.lldxf.const import DXFError

    try:
        ezdxf.read(io.StringIO(data.decode("utf-8")))
    except (DXFError, UnicodeDecodeError, ValueError) as exc:
        raise OutputError(f"the DXF would not read back: {exc}") from None


def check_svg(data: bytes) -> None:
    """The SVG is well-formed XML whose root is an ``svg`` element."""
    try:
        root = ElementTree.fromstring(data)
    except ElementTree.ParseError as exc:
        raise OutputError(f"the SVG is not well-formed XML: {exc}") from None
    if not root.tag.endswith("svg"):
        raise OutputError(f"the SVG's root element is {root.tag!r}, not svg")


def check_png(data: bytes) -> None:
    """The PNG's chunks are whole, with right CRCs, an IHDR first and an IEND last, and
    no text chunk beyond :data:`MAX_TEXT_CHUNK`."""
    if not data.startswith(PNG_SIGNATURE):
        raise OutputError("the PNG has no PNG signature")
    at, first, last = len(PNG_SIGNATURE), None, None
    while at < len(data):
        if at + 12 > len(data):
            raise OutputError(f"the PNG is cut short at byte {at}")
        length, kind = struct.unpack(">I4s", data[at : at + 8])
        body = data[at + 8 : at + 8 + length]
        if len(body) != length or at + 12 + length > len(data):
            raise OutputError(f"the PNG's {kind!r} chunk is cut short")
        (crc,) = struct.unpack(">I", data[at + 8 + length : at + 12 + length])
        if zlib.crc32(kind + body) != crc:
            raise OutputError(f"the PNG's {kind!r} chunk has a wrong CRC")
        if kind in (b"tEXt", b"zTXt", b"iTXt") and length > MAX_TEXT_CHUNK:
            raise OutputError(f"the PNG's {kind!r} chunk of {length} bytes is too large")
        first = first or kind
        last = kind
        at += 12 + length
    if first != b"IHDR" or last != b"IEND":
        raise OutputError("the PNG does not start with IHDR and end with IEND")


def check_ascii_lines(data: bytes, what: str) -> None:
    """A small text sidecar (world file, YAML): printable ASCII lines."""
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError:
        raise OutputError(f"the {what} is not ASCII") from None
    if any(not line.isprintable() for line in text.splitlines()):
        raise OutputError(f"the {what} has a control character")
